#include "generators/families.hpp"

#include "generators/family_support.hpp"

#include "core/error.hpp"
#include "core/params.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict {

namespace {

// One FamilyOptions field as a parameter: its spec (the default is taken
// from each family's defaults) and how to read and write it.
struct Field {
  ParamSpec spec;
  double (*get)(const FamilyOptions&);
  void (*set)(FamilyOptions&, double);
};

const std::vector<Field>& fields() {
  // 2^53: the largest seed a double (ParamValues, JSON) carries exactly.
  constexpr double kMaxSeed = 9007199254740992.0;
  static const std::vector<Field> table = {
      {{"uavs", 0, 2, 100000, "number of UAVs", true},
       [](const FamilyOptions& o) { return static_cast<double>(o.uavs); },
       [](FamilyOptions& o, double v) { o.uavs = static_cast<int>(v); }},
      {{"size", 0, 2, 100000, "side S of the square workspace [0,S]x[0,S]x[0,3] (m; urban: up to its ceiling)", false},
       [](const FamilyOptions& o) { return o.size; }, [](FamilyOptions& o, double v) { o.size = v; }},
      {{"seed", 0, 0, kMaxSeed, "batch seed: scenario k draws from a stream of (seed, k); named in every scenario",
        true},
       [](const FamilyOptions& o) { return static_cast<double>(o.seed); },
       [](FamilyOptions& o, double v) { o.seed = static_cast<long long>(v); }},
      {{"nominal_speed_min", 0, kGeneratedSpeedMin, kGeneratedSpeedMax, "lowest nominal speed drawn (m/s)", false},
       [](const FamilyOptions& o) { return o.nominal_speed_min; },
       [](FamilyOptions& o, double v) { o.nominal_speed_min = v; }},
      {{"nominal_speed_max", 0, kGeneratedSpeedMin, kGeneratedSpeedMax, "highest nominal speed drawn (m/s)", false},
       [](const FamilyOptions& o) { return o.nominal_speed_max; },
       [](FamilyOptions& o, double v) { o.nominal_speed_max = v; }},
      {{"altitude_min", 0, 0, kGeneratedCeiling, "lowest start/goal altitude drawn (m)", false},
       [](const FamilyOptions& o) { return o.altitude_min; }, [](FamilyOptions& o, double v) { o.altitude_min = v; }},
      {{"altitude_max", 0, 0, kGeneratedCeiling, "highest start/goal altitude drawn (m)", false},
       [](const FamilyOptions& o) { return o.altitude_max; }, [](FamilyOptions& o, double v) { o.altitude_max = v; }},
      {{"max_attempts", 0, 1, 1000000, "draws per scenario before giving up on one whose nominal plan has a conflict",
        true},
       [](const FamilyOptions& o) { return static_cast<double>(o.max_attempts); },
       [](FamilyOptions& o, double v) { o.max_attempts = static_cast<int>(v); }},
      {{"route_length", 0, 0, 100000,
        "0: the paper's side-to-side routes; otherwise every route's horizontal length (m), starts anywhere", false},
       [](const FamilyOptions& o) { return o.route_length; }, [](FamilyOptions& o, double v) { o.route_length = v; }},
      {{"speed", 0, kGeneratedSpeedMin, kGeneratedSpeedMax, "nominal speed of every UAV (m/s)", false},
       [](const FamilyOptions& o) { return o.speed; }, [](FamilyOptions& o, double v) { o.speed = v; }},
      {{"altitude", 0, 0, kGeneratedCeiling, "altitude of every UAV (m)", false},
       [](const FamilyOptions& o) { return o.altitude; }, [](FamilyOptions& o, double v) { o.altitude = v; }},
      {{"spacing", 0, 0.01, 1000, "distance between lanes and between the UAVs of a lane (m)", false},
       [](const FamilyOptions& o) { return o.spacing; }, [](FamilyOptions& o, double v) { o.spacing = v; }},
      {{"margin", 0, 0, 10, "clearance kept between the envelopes of starts and goals, and between lanes (m)", false},
       [](const FamilyOptions& o) { return o.margin; }, [](FamilyOptions& o, double v) { o.margin = v; }},
      {{"hubs", 0, 0, 1000, "urban: vertiports and depots, spread over the area", true},
       [](const FamilyOptions& o) { return static_cast<double>(o.hubs); },
       [](FamilyOptions& o, double v) { o.hubs = static_cast<int>(v); }},
      {{"hub_share", 0, 0, 1, "urban: chance that an end of a flight is a hub (else a random point of the area)", false},
       [](const FamilyOptions& o) { return o.hub_share; }, [](FamilyOptions& o, double v) { o.hub_share = v; }},
      {{"window", 0, 1, 1e6, "urban: departures uniform over [0, window] (s): uavs / window flights a second", false},
       [](const FamilyOptions& o) { return o.window; }, [](FamilyOptions& o, double v) { o.window = v; }},
      {{"headway", 0, 0, 3600, "urban: least time between two flights' uses of one pad or point (s)", false},
       [](const FamilyOptions& o) { return o.headway; }, [](FamilyOptions& o, double v) { o.headway = v; }},
      {{"trip_min", 0, 1, 1e6, "urban: shortest origin-destination distance along the ground (m)", false},
       [](const FamilyOptions& o) { return o.trip_min; }, [](FamilyOptions& o, double v) { o.trip_min = v; }},
      {{"trip_max", 0, 1, 1e6, "urban: longest origin-destination distance along the ground (m)", false},
       [](const FamilyOptions& o) { return o.trip_max; }, [](FamilyOptions& o, double v) { o.trip_max = v; }},
      {{"cruise_min", 0, 0, 1e4, "urban: lowest cruise level drawn (m above the ground)", false},
       [](const FamilyOptions& o) { return o.cruise_min; }, [](FamilyOptions& o, double v) { o.cruise_min = v; }},
      {{"cruise_max", 0, 0, 1e4, "urban: highest cruise level drawn (m above the ground)", false},
       [](const FamilyOptions& o) { return o.cruise_max; }, [](FamilyOptions& o, double v) { o.cruise_max = v; }},
      {{"layers", 0, 0, 36,
        "urban: 0 = cruise level uniform in the band; k = k levels spread over the band, a flight's chosen by "
        "its heading (k equal sectors from east, counter-clockwise), as in layered urban airspace designs",
        true},
       [](const FamilyOptions& o) { return static_cast<double>(o.layers); },
       [](FamilyOptions& o, double v) { o.layers = static_cast<int>(v); }},
      {{"ceiling", 0, 1, 1e4, "urban: top of the workspace (m above the ground)", false},
       [](const FamilyOptions& o) { return o.ceiling; }, [](FamilyOptions& o, double v) { o.ceiling = v; }},
      {{"climb_slope", 0, 0.01, 100, "urban: climb and descent gradient (m up per m along the ground)", false},
       [](const FamilyOptions& o) { return o.climb_slope; }, [](FamilyOptions& o, double v) { o.climb_slope = v; }},
      {{"cruise_speed_min", 0, 0.1, 1000, "urban: lowest nominal speed drawn (m/s)", false},
       [](const FamilyOptions& o) { return o.cruise_speed_min; },
       [](FamilyOptions& o, double v) { o.cruise_speed_min = v; }},
      {{"cruise_speed_max", 0, 0.1, 1000, "urban: highest nominal speed drawn (m/s)", false},
       [](const FamilyOptions& o) { return o.cruise_speed_max; },
       [](FamilyOptions& o, double v) { o.cruise_speed_max = v; }},
      {{"speed_min", 0, 0.1, 1000, "urban: every flight's lowest speed on a moving segment (m/s)", false},
       [](const FamilyOptions& o) { return o.speed_min; }, [](FamilyOptions& o, double v) { o.speed_min = v; }},
      {{"speed_max", 0, 0.1, 1000, "urban: every flight's highest speed (m/s)", false},
       [](const FamilyOptions& o) { return o.speed_max; }, [](FamilyOptions& o, double v) { o.speed_max = v; }},
      {{"separation", 0, 0.01, 1000, "urban: horizontal separation minimum (m): the envelope box's width", false},
       [](const FamilyOptions& o) { return o.separation; }, [](FamilyOptions& o, double v) { o.separation = v; }},
      {{"vertical_separation", 0, 0.01, 1000, "urban: vertical separation minimum (m): the envelope box's height",
        false},
       [](const FamilyOptions& o) { return o.vertical_separation; },
       [](FamilyOptions& o, double v) { o.vertical_separation = v; }},
  };
  return table;
}

struct Family {
  std::string name;
  std::string doc;
  Scenario (*build)(const FamilyOptions&, int);
  FamilyOptions defaults;
  std::vector<std::string> params;  // field names, in the order `list` shows them
};

FamilyOptions with(int uavs, double size) {
  FamilyOptions o;
  o.uavs = uavs;
  o.size = size;
  return o;
}

// A city-sized area (20 km square, about Vienna's 415 km^2) and an hour of
// 1,000 flights; urban_family.cpp says what the other defaults model.
FamilyOptions urban_defaults() {
  FamilyOptions o = with(1000, 20000.0);
  o.margin = 1.0;
  return o;
}

// Circuits at one altitude band, so that shared lanes mean conflicts.
FamilyOptions loops_defaults() {
  FamilyOptions o = with(5, 10.0);
  o.altitude_min = 1.2;
  o.altitude_max = 1.8;
  return o;
}

const std::vector<Family>& families() {
  static const std::vector<Family> table = {
      {"random",
       "the paper's test set: start and goal on different sides of the square at random altitudes, random nominal "
       "speed, starts and goals clear of each other; kept only when the nominal plan has a conflict",
       generators::build_random, FamilyOptions{},
       {"uavs", "size", "seed", "nominal_speed_min", "nominal_speed_max", "altitude_min", "altitude_max", "margin",
        "max_attempts", "route_length"}},
      {"circle", "antipodal swap on a circle centred in the square, one altitude and speed: every pair conflicts",
       generators::build_circle, with(8, 10.0), {"uavs", "size", "seed", "speed", "altitude", "margin"}},
      {"head-on",
       "N/2 pairs flying at each other on parallel lanes across the square: only partners conflict (N even)",
       generators::build_head_on, with(4, 10.0), {"uavs", "size", "seed", "speed", "altitude", "margin"}},
      {"crossing",
       "side-to-side routes through the square's centre at evenly spread headings, timed to reach it together: "
       "every pair conflicts",
       generators::build_crossing, with(4, 10.0), {"uavs", "size", "seed", "speed", "altitude", "margin"}},
      {"grid",
       "west->east and south->north trains on about sqrt(N) lanes each way, conflicting at the lane crossings",
       generators::build_grid, with(16, 20.0), {"uavs", "size", "seed", "speed", "altitude", "spacing", "margin"}},
      {"sphere",
       "3D antipodal swap: starts spread evenly on a sphere squashed to the workspace's height, each UAV flying "
       "through the centre to the opposite point, all meeting there: every pair conflicts, at every altitude",
       generators::build_sphere, with(12, 10.0), {"uavs", "size", "seed", "speed", "margin"}},
      {"loops",
       "closed circuits through shared corridors, like the paper's indoor experiment: rectangles on a lattice of "
       "lanes `spacing` apart, flown once from and back to a pad below the lanes, 15 or 19 waypoints each, "
       "random direction, start, altitude and nominal speed; kept only when the nominal plan has a conflict",
       generators::build_loops, loops_defaults(),
       {"uavs", "size", "seed", "nominal_speed_min", "nominal_speed_max", "altitude_min", "altitude_max", "spacing",
        "margin", "max_attempts"}},
      {"urban",
       "outdoor delivery traffic over a city: flights between hubs (vertiports, depots) and random points, "
       "departures uniform over a time window, each climbing to a cruise level in a band, cruising and "
       "descending; presence in_flight, box envelopes of the separation minima",
       generators::build_urban, urban_defaults(),
       {"uavs", "size", "seed", "hubs", "hub_share", "window", "headway", "trip_min", "trip_max", "cruise_min",
        "cruise_max", "layers", "ceiling", "climb_slope", "cruise_speed_min", "cruise_speed_max", "speed_min", "speed_max",
        "separation", "vertical_separation", "margin"}},
  };
  return table;
}

const Family& find_family(const std::string& name) {
  for (const Family& f : families())
    if (f.name == name) return f;
  throw InputError("unknown family '" + name + "' (known: " + joined_names(families()) + ")");
}

const Field& find_field(const Family& family, const std::string& name) {
  if (std::find(family.params.begin(), family.params.end(), name) != family.params.end())
    for (const Field& field : fields())
      if (field.spec.name == name) return field;
  throw InputError("family " + family.name + " has no parameter '" + name + "' (known: " +
                   joined_names(family.params) + ")");
}

ParamSpec spec_of(const Family& family, const Field& field) {
  ParamSpec spec = field.spec;
  spec.default_value = field.get(family.defaults);
  return spec;
}

}  // namespace

std::vector<ComponentInfo> family_catalog() {
  std::vector<ComponentInfo> catalog;
  for (const Family& family : families()) {
    ComponentInfo info{family.name, family.doc, {}};
    for (const std::string& name : family.params) info.params.push_back(spec_of(family, find_field(family, name)));
    catalog.push_back(std::move(info));
  }
  return catalog;
}

double derived_size(const FamilyOptions& options) {
  constexpr double kPaperSize = 10.0;
  constexpr int kPaperUavs = 5;
  constexpr double kSwarmRoute = 20.0;  // m: the route length kSwarmAreaPerUav is measured for
  if (options.route_length > 0.0) {
    const double side = std::sqrt(options.uavs * kSwarmAreaPerUav * options.route_length / kSwarmRoute);
    // Never so small that a route cannot fit across the square.
    return std::max(side, options.route_length + 2.0);
  }
  // Capped at the largest size the family accepts, so every UAV count that
  // `list` allows gives a scenario.
  constexpr double kLargestSize = 100000.0;
  return options.uavs <= kPaperUavs ? kPaperSize : std::min(kLargestSize, kPaperSize * options.uavs / kPaperUavs);
}

FamilyOptions family_options(const std::string& family_name, const std::map<std::string, double>& values) {
  const Family& family = find_family(family_name);
  FamilyOptions options = family.defaults;
  for (const auto& [name, value] : values) {
    const Field& field = find_field(family, name);
    check_param(family.name, field.spec, value);
    field.set(options, value);
  }
  if (family.name == "random" && values.find("size") == values.end()) options.size = derived_size(options);
  return options;
}

Scenario generate_scenario(const std::string& family_name, const FamilyOptions& options, int index) {
  const Family& family = find_family(family_name);
  for (const std::string& name : family.params) {
    const Field& field = find_field(family, name);
    check_param(family.name, field.spec, field.get(options));
  }
  if (index < 0) throw InputError(family.name + ": scenario index " + std::to_string(index) + " is negative");
  if (options.envelope.empty()) throw InputError(family.name + ": the UAV envelope has no boxes");
  return family.build(options, index);
}

}  // namespace deconflict
