// The structured families: circle, head-on, crossing, grid and sphere. Each
// is fixed by its options (no randomness), and built so its conflicts are
// known in advance; a request the geometry cannot meet is refused, never
// bent.
#include "generators/family_support.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace deconflict::generators {

namespace {

// Throws naming `family` unless every point is clear of the others' points.
void require_clear(const std::string& family, const FamilyOptions& options, const std::vector<Vec3>& points,
                   const std::vector<int>& owners, const std::string& advice) {
  ClearanceGrid clearance(options.envelope, options.margin);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!clearance.is_clear(points[i], owners[i]))
      throw InputError(family + ": " + std::to_string(options.uavs) + " UAVs do not fit in a " +
                       metres(options.size) + " square: " + advice);
    clearance.add(points[i], owners[i]);
  }
}

std::vector<int> identity_owners(int n) {
  std::vector<int> owners(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) owners[static_cast<std::size_t>(i)] = i;
  return owners;
}

}  // namespace

Scenario build_circle(const FamilyOptions& options, int index) {
  const std::string family = "circle";
  const Placement square = placement_for(family, options);
  check_altitude(family, square, options.altitude, "altitude");
  const double radius = 0.5 * std::min(square.width(), square.depth());
  const Vec3 centre(square.centre().x(), square.centre().y(), options.altitude);

  std::vector<Vec3> starts;
  std::vector<Vec3> goals;
  for (int i = 0; i < options.uavs; ++i) {
    const double heading = 2.0 * std::numbers::pi * i / options.uavs;
    const Vec3 offset(radius * std::cos(heading), radius * std::sin(heading), 0.0);
    starts.push_back(centre + offset);
    goals.push_back(centre - offset);
  }
  // Each goal is another UAV's start (for even N exactly), vacated at t = 0
  // and reached at the common eta, so starts and goals are checked apart.
  const std::string advice = "neighbouring places on the circle of radius " + metres(radius) +
                             " are closer than the envelopes allow; use a larger size or fewer UAVs";
  require_clear(family, options, starts, identity_owners(options.uavs), advice);
  require_clear(family, options, goals, identity_owners(options.uavs), advice);

  Scenario scenario = empty_scenario(family, options, index);
  const double eta = 2.0 * radius / options.speed;
  for (int i = 0; i < options.uavs; ++i)
    scenario.uavs.push_back(straight_uav(i, starts[static_cast<std::size_t>(i)], goals[static_cast<std::size_t>(i)],
                                         eta, options.envelope));
  return scenario;
}

Scenario build_head_on(const FamilyOptions& options, int index) {
  const std::string family = "head-on";
  if (options.uavs % 2 != 0)
    throw InputError(family + ": needs an even number of UAVs (pairs), got " + std::to_string(options.uavs));
  const Placement square = placement_for(family, options);
  check_altitude(family, square, options.altitude, "altitude");

  // Lanes at least the envelopes' reach apart never see each other, whatever
  // the UAVs' positions along them; only partners on one lane meet.
  const int lanes = options.uavs / 2;
  const double reach = horizontal_reach(options.envelope, options.margin);
  const double gap = lanes == 1 ? std::numeric_limits<double>::infinity() : square.depth() / (lanes - 1);
  if (gap < reach)
    throw InputError(family + ": " + std::to_string(options.uavs) + " UAVs need " + std::to_string(lanes) +
                     " lanes at least " + metres(reach) + " apart, a size of at least " +
                     metres((lanes - 1) * reach + (options.size - square.depth())) + "; got " + metres(options.size));

  Scenario scenario = empty_scenario(family, options, index);
  const double eta = square.width() / options.speed;
  for (int k = 0; k < lanes; ++k) {
    const double y = lanes == 1 ? square.centre().y() : square.lo.y() + k * gap;
    const Vec3 west(square.lo.x(), y, options.altitude);
    const Vec3 east(square.hi.x(), y, options.altitude);
    scenario.uavs.push_back(straight_uav(2 * k, west, east, eta, options.envelope));
    scenario.uavs.push_back(straight_uav(2 * k + 1, east, west, eta, options.envelope));
  }
  return scenario;
}

Scenario build_crossing(const FamilyOptions& options, int index) {
  const std::string family = "crossing";
  const Placement square = placement_for(family, options);
  check_altitude(family, square, options.altitude, "altitude");
  const Vec3 centre(square.centre().x(), square.centre().y(), options.altitude);

  // Headings spread over half a turn, so no two routes share a line; each
  // route runs from side to side of the square through the centre.
  std::vector<Vec3> directions;
  std::vector<double> reaches;  // distance from the centre to the square's side
  for (int i = 0; i < options.uavs; ++i) {
    const double heading = std::numbers::pi * i / options.uavs;
    const Vec3 u(std::cos(heading), std::sin(heading), 0.0);
    const double rx = std::abs(u.x()) > 0.0 ? 0.5 * square.width() / std::abs(u.x()) : std::numeric_limits<double>::infinity();
    const double ry = std::abs(u.y()) > 0.0 ? 0.5 * square.depth() / std::abs(u.y()) : std::numeric_limits<double>::infinity();
    directions.push_back(u);
    reaches.push_back(std::min(rx, ry));
  }
  const double shortest = *std::min_element(reaches.begin(), reaches.end());
  const double longest = *std::max_element(reaches.begin(), reaches.end());
  // Everyone reaches the centre at `meet`; longer routes fly faster.
  const double meet = shortest / options.speed;
  if (longest / meet > kGeneratedSpeedMax)
    throw InputError(family + ": with speed " + format_number(options.speed) + " m/s the longest route would need " +
                     format_number(longest / meet) + " m/s to reach the centre in time, above the bound of " +
                     format_number(kGeneratedSpeedMax) + " m/s; lower the speed");

  std::vector<Vec3> points;
  std::vector<int> owners;
  for (int i = 0; i < options.uavs; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    points.push_back(centre - reaches[s] * directions[s]);
    points.push_back(centre + reaches[s] * directions[s]);
    owners.insert(owners.end(), {i, i});
  }
  require_clear(family, options, points, owners,
                "the routes' ends on the square's sides are closer than the envelopes allow; use a larger size or "
                "fewer UAVs");

  Scenario scenario = empty_scenario(family, options, index);
  for (int i = 0; i < options.uavs; ++i) {
    const std::size_t s = static_cast<std::size_t>(2 * i);
    scenario.uavs.push_back(straight_uav(i, points[s], points[s + 1], 2.0 * meet, options.envelope));
  }
  return scenario;
}

// n lanes each way, each holding a train of up to m UAVs `spacing` apart.
// West->east UAV (lane k, place p) and south->north UAV (lane j, place q) are
// at crossing (j, k) together exactly when j - k = p - q; with spacing above
// twice the envelope's width (the default 2.5 m for the 1 m quadrotor) no
// other pair ever comes near, closer spacings add near misses as conflicts.
Scenario build_grid(const FamilyOptions& options, int index) {
  const std::string family = "grid";
  const Placement square = placement_for(family, options);
  check_altitude(family, square, options.altitude, "altitude");
  const double reach = horizontal_reach(options.envelope, options.margin);
  if (options.spacing < reach)
    throw InputError(family + ": spacing " + metres(options.spacing) + " is below the envelopes' clearance of " +
                     metres(reach));

  const int lanes = std::max(1, static_cast<int>(std::lround(std::sqrt(options.uavs))));
  const int train = (options.uavs + 2 * lanes - 1) / (2 * lanes);
  const double g = options.spacing;
  // Trains start in a strip of `train` places along the west (south) side and
  // end in one along the east (north) side; the lanes lie between the strips.
  const double side = std::min(square.width(), square.depth());
  const double needed = (2 * train + lanes - 1) * g;
  if (side < needed)
    throw InputError(family + ": " + std::to_string(options.uavs) + " UAVs (" + std::to_string(lanes) +
                     " lanes each way, trains of " + std::to_string(train) + ") need a size of at least " +
                     metres(needed + (options.size - side)) + " with spacing " + metres(g) + "; got " +
                     metres(options.size));
  const double travel = side - (train - 1) * g;
  const double eta = travel / options.speed;

  Scenario scenario = empty_scenario(family, options, index);
  for (int i = 0; i < options.uavs; ++i) {
    const int lane = i % (2 * lanes);
    const int place = i / (2 * lanes);
    const double across = 0.5 * side + (lane % lanes - 0.5 * (lanes - 1)) * g;
    const double along = place * g;
    const bool eastward = lane < lanes;
    const Vec3 start = eastward ? Vec3(square.lo.x() + along, square.lo.y() + across, options.altitude)
                                : Vec3(square.lo.x() + across, square.lo.y() + along, options.altitude);
    const Vec3 goal = start + (eastward ? Vec3(travel, 0.0, 0.0) : Vec3(0.0, travel, 0.0));
    scenario.uavs.push_back(straight_uav(i, start, goal, eta, options.envelope));
  }
  return scenario;
}

}  // namespace deconflict::generators

namespace deconflict::generators {

// Starts on a Fibonacci lattice of the sphere (heights evenly spaced, each
// point a golden angle further round than the last, so neighbours are about
// equally far apart for any N), squashed to the ellipsoid inscribed in the
// inner box of [0,S]^2 x [0,3]; goals are the antipodal points. Every UAV
// passes the centre at the same instant, flying its diameter at the speed
// that takes: `speed` across the equator, slower towards the poles.
Scenario build_sphere(const FamilyOptions& options, int index) {
  const std::string family = "sphere";
  const Placement inner = placement_for(family, options);
  const Vec3 radii(0.5 * inner.width(), 0.5 * inner.depth(), 0.5 * (inner.hi.z() - inner.lo.z()));
  const Vec3 centre = inner.centre();
  const double meet = std::max(radii.x(), radii.y()) / options.speed;

  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> starts;
  std::vector<Vec3> goals;
  std::vector<double> speeds;
  for (int i = 0; i < options.uavs; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / options.uavs;
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    const Vec3 offset = Vec3(ring * std::cos(phi), ring * std::sin(phi), z).cwiseProduct(radii);
    starts.push_back(centre + offset);
    goals.push_back(centre - offset);
    speeds.push_back(offset.norm() / meet);
  }
  const double slowest = *std::min_element(speeds.begin(), speeds.end());
  if (slowest < kGeneratedSpeedMin)
    throw InputError(family + ": with speed " + format_number(options.speed) +
                     " m/s the UAVs nearest the poles would fly " + format_number(slowest) +
                     " m/s, below the bound of " + format_number(kGeneratedSpeedMin) + " m/s; raise the speed or use fewer UAVs");
  const std::string advice = "neighbouring places on the sphere are closer than the envelopes allow; use a larger "
                             "size or fewer UAVs";
  require_clear(family, options, starts, identity_owners(options.uavs), advice);
  require_clear(family, options, goals, identity_owners(options.uavs), advice);

  Scenario scenario = empty_scenario(family, options, index);
  for (int i = 0; i < options.uavs; ++i)
    scenario.uavs.push_back(straight_uav(i, starts[static_cast<std::size_t>(i)], goals[static_cast<std::size_t>(i)],
                                         2.0 * meet, options.envelope));
  return scenario;
}

}  // namespace deconflict::generators
