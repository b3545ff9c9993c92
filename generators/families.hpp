// Scenario families for `deconflict generate` and the study runner: named
// recipes that turn (options, index) into a Scenario. Generation is a pure
// function: the same family, options and index give the same scenario bit for
// bit on every run, because scenario k of a batch draws from its own random
// stream derived from (seed, k).
//
// Every family works in the square workspace [0,S]x[0,S]x[0,3] of side
// S = size, gives each UAV a straight two-waypoint
// route (loops: a closed circuit) with start_time 0, speed bounds [0.3, 2] m/s and the options'
// envelope, and places every start and goal so that the envelope lies inside
// the workspace. Families:
//   random    the paper's test set: starts and goals on different sides of the
//             square at random altitudes, random nominal speeds, every start
//             and goal clear of every other UAV's; kept only when the nominal
//             plan has a conflict. With route_length > 0, a swarm of local
//             missions instead: each start anywhere in the square, its goal
//             route_length away at a random heading.
//   circle    antipodal swap on a circle: every pair conflicts at the centre.
//   head-on   pairs flying at each other on parallel lanes: only partners
//             conflict.
//   crossing  routes through the centre at evenly spread headings, timed to
//             reach it together: every pair conflicts.
//   grid      west->east and south->north trains of UAVs on about sqrt(N)
//             lanes each way, conflicting at the lane crossings.
//   sphere    3D antipodal swap: starts spread evenly on a sphere squashed to
//             the workspace's height, each UAV flying through the centre to
//             the opposite point, all timed to meet there: every pair
//             conflicts, at every altitude.
//   loops     closed multi-waypoint circuits through shared corridors (the
//             paper's indoor experiment), from and back to a pad below.
//   urban     outdoor delivery traffic over a city (the exception to the
//             square [0,S]x[0,S]x[0,3] above): flights between vertiports
//             and customers' points, departures spread over a time window,
//             each climbing to a cruise level, cruising and descending,
//             presence in_flight (urban_family.cpp).
//
// Density. Without a size, `random` derives one from N that keeps the
// density of conflicts constant (see derived_size()).
// Only `random` and `loops` use the seed; the others are fixed by their options (the seed
// and index then only appear in the name).
#pragma once

#include "core/geometry.hpp"
#include "core/params.hpp"
#include "core/scenario.hpp"

#include <map>
#include <string>
#include <vector>

namespace deconflict {

// Speed bounds and ceiling every generated UAV and workspace gets.
inline constexpr double kGeneratedSpeedMin = 0.3;  // m/s
inline constexpr double kGeneratedSpeedMax = 2.0;  // m/s
inline constexpr double kGeneratedCeiling = 3.0;   // m, workspace top

// What a family is asked for. Each family reads only the fields its catalog
// entry lists (family_catalog()); the rest are ignored. The defaults here are
// those of `random`; family_options() applies each family's own defaults.
struct FamilyOptions {
  int uavs = 5;         // number of UAVs
  double size = 10.0;   // side S of the square workspace (m)
  long long seed = 1;   // batch seed; scenario k draws from a stream of (seed, k)

  // random: nominal speed of each UAV, uniform on [min, max) (m/s).
  double nominal_speed_min = 0.5;
  double nominal_speed_max = 1.5;
  // random: altitude of each start and goal, uniform on [min, max) (m).
  double altitude_min = 0.5;
  double altitude_max = 2.5;
  // random: scenarios drawn for one index before giving up on finding one
  // whose nominal plan has a conflict.
  int max_attempts = 1000;
  // random: 0 for the paper's side-to-side routes; otherwise the horizontal
  // length (m) of every route of a swarm of local missions.
  double route_length = 0.0;

  // circle, head-on, crossing, grid, sphere: the common nominal speed (m/s;
  // for crossing the speed of the shortest routes, longer ones fly faster in
  // proportion; for sphere that of the longest, across the equator, shorter
  // ones slower) and the common altitude (m; not sphere's).
  double speed = 1.0;
  double altitude = 1.5;
  // grid, loops: distance between neighbouring lanes and between the UAVs of one
  // lane's train (grid) (m).
  double spacing = 2.5;

  // Clearance kept between the envelopes of starts and goals, and between
  // lanes (m): two envelopes count as touching when their boxes, each grown
  // by margin/2 on every side, overlap.
  double margin = 0.1;
  Envelope envelope = quadrotor_envelope();

  // urban (urban_family.cpp has the model and what each default stands for).
  int hubs = 6;                   // vertiports and depots
  double hub_share = 0.5;         // chance that an end of a flight is a hub
  double window = 3600.0;         // departures uniform over [0, window] (s): N / window a second
  double headway = 30.0;          // s between two flights' uses of one pad or point
  double trip_min = 1500.0;       // horizontal origin-destination distance (m)
  double trip_max = 10000.0;
  double cruise_min = 45.0;       // cruise levels drawn uniform in this band (m)
  double cruise_max = 105.0;
  int layers = 0;                 // 0: any level in the band; k: k levels, chosen by heading (k sectors)
  double ceiling = 120.0;         // workspace top (m)
  double climb_slope = 0.25;      // climb and descent: metres up per metre along the ground
  double cruise_speed_min = 12.0;  // nominal speeds drawn uniform in this range (m/s)
  double cruise_speed_max = 20.0;
  double speed_min = 5.0;         // every flight's speed bounds (m/s)
  double speed_max = 25.0;
  double separation = 50.0;       // horizontal separation minimum (m): the envelope is a box that wide
  double vertical_separation = 15.0;  // vertical separation minimum (m): and that tall
};

// Every family with its one-line doc and parameters (defaults and ranges),
// for `deconflict list`. Parameter names are the FamilyOptions field names.
std::vector<ComponentInfo> family_catalog();

// The options of `family` with its defaults, overridden by `values` (keys are
// parameter names of the family's catalog entry, e.g. "uavs", "size", "seed",
// "speed"). InputError for an unknown family, an unknown key or a value out of
// its range.
FamilyOptions family_options(const std::string& family, const std::map<std::string, double>& values = {});

// The side (m) `random` gets when none is given, for a density of conflicts
// that does not change with N (each UAV meets about as many others):
//   side-to-side routes: the paper's 10 m up to 5 UAVs, 2 N m beyond. A
//     route crosses the square, so one UAV's conflicts grow as N / S
//     (measured: about 0.55 N / S conflicting pairs per UAV); N / S = 0.5,
//     the paper's, keeps them at about a quarter of a pair per UAV;
//   local missions (route_length L > 0): sqrt(N * kSwarmAreaPerUav * L / 20),
//     at least L + 2. A UAV meets those whose routes cross its own at the
//     same time, about N L / S^2 of them, so a constant area per UAV in
//     proportion to L keeps them constant: about a quarter of the UAVs are
//     in a conflict, in parts of 2 to 10, whatever N; 1,000 UAVs on 20 m
//     routes get the 300 m square of the large-swarm targets.
// family_options() applies it when `values` has no "size".
double derived_size(const FamilyOptions& options);
inline constexpr double kSwarmAreaPerUav = 90.0;  // m^2 per UAV, for 20 m routes

// Scenario `index` (>= 0) of a batch of `family` with `options`, named e.g.
// "random-5u-s1-007". InputError for an unknown family (naming the known
// ones), options outside the catalog ranges, or options the family cannot
// meet (too many UAVs for the size, say); never loops without bound.
Scenario generate_scenario(const std::string& family, const FamilyOptions& options, int index);

}  // namespace deconflict
