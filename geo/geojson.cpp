#include "geo/geojson.hpp"

#include "core/error.hpp"
#include "core/limits.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>

namespace deconflict {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Which file and which feature a value comes from, for the one-line message.
class Where {
 public:
  Where(std::string source, std::string scope) : source_(std::move(source)), scope_(std::move(scope)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    std::string message = source_ + ": ";
    if (!scope_.empty()) message += scope_ + ": ";
    if (!field.empty()) message += field + ": ";
    message += reason;
    // The CLI prints it as one line, so nothing (a file name, say) may break it.
    std::replace_if(message.begin(), message.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    throw InputError(message);
  }
  Where within(std::string scope) const { return Where(source_, std::move(scope)); }

 private:
  std::string source_;
  std::string scope_;
};

std::string got(const json& j) { return std::string("got ") + j.type_name(); }
std::string quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }
std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

const json* find(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json& require(const json& object, const char* key, const std::string& field, const Where& where) {
  const json* value = find(object, key);
  if (!value) where.fail(field, "required field is missing");
  return *value;
}

void expect_object(const json& j, const std::string& field, const Where& where) {
  if (!j.is_object()) where.fail(field, "must be an object, " + got(j));
}

void expect_type(const json& object, const char* type, const std::string& field, const Where& where) {
  const std::string name = field.empty() ? "type" : field + ".type";
  const json& value = require(object, "type", name, where);
  if (!value.is_string() || value.get<std::string>() != type)
    where.fail(name, std::string("must be \"") + type + "\", got " +
                         (value.is_string() ? quoted(value.get<std::string>()) : value.type_name()));
}

// As the scenario file: a misspelt member must not pass silently; "x-..."
// members are the user's notes.
void only_members(const json& object, const std::string& field, std::initializer_list<const char*> known,
                  const Where& where) {
  for (const auto& item : object.items()) {
    if (item.key().rfind("x-", 0) == 0) continue;
    if (std::find_if(known.begin(), known.end(), [&](const char* k) { return item.key() == k; }) != known.end())
      continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    where.fail(field.empty() ? item.key() : field + "." + item.key(),
               "unknown field (known: " + list + "; x-... for notes)");
  }
}

double finite_number(const json& j, const std::string& field, const Where& where) {
  if (!j.is_number()) where.fail(field, "must be a number, " + got(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) where.fail(field, "must be finite");
  return x;
}

// [longitude, latitude, height]: RFC 7946's order; the height is required,
// the flights being 3D.
GeoPoint read_position(const json& j, const std::string& field, const Where& where) {
  if (!j.is_array() || j.size() != 3)
    where.fail(field, "must be [longitude, latitude, height] (3 numbers), got " +
                          (j.is_array() ? "an array of " + std::to_string(j.size()) : std::string(j.type_name())));
  const GeoPoint g{finite_number(j[0], indexed(field, 0), where), finite_number(j[1], indexed(field, 1), where),
                   finite_number(j[2], indexed(field, 2), where)};
  if (std::abs(g.lon) > 180.0) where.fail(indexed(field, 0), "longitude must be in [-180, 180], got " + json(g.lon).dump());
  if (std::abs(g.lat) > 90.0) where.fail(indexed(field, 1), "latitude must be in [-90, 90], got " + json(g.lat).dump());
  if (std::abs(g.height) > limits::kCoordinate)
    where.fail(indexed(field, 2), "height must be in [-1e6, 1e6] m (the input limits), got " + json(g.height).dump());
  return g;
}

ordered_json position_json(const GeoPoint& g) { return ordered_json::array({g.lon, g.lat, g.height}); }
json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// A local point, refused beyond the input limits (far from the origin the
// tangent plane is no model of the flight anyway).
Vec3 local_point(const LocalFrame& frame, const GeoPoint& g, const std::string& field, const Where& where) {
  const Vec3 p = frame.to_local(g);
  if (p.cwiseAbs().maxCoeff() > limits::kCoordinate)
    where.fail(field, "is " + json(p.norm()).dump() +
                          " m from the origin, beyond the input limits (1e6 m on every axis of the local frame)");
  return p;
}

// The collection's own member, "deconflict": what is not a flight.
struct Header {
  std::optional<GeoPoint> origin;
  json scenario_fields = json::object();  // name, workspace, presence, cost: as the scenario file has them
  const json* envelope = nullptr;         // the flights' default envelope
  std::optional<std::string> scenario;    // a solution's scenario name
};

Header read_header(const json& root, const char* kind, const Where& file) {
  Header h;
  const json* member = find(root, "deconflict");
  if (!member) return h;
  expect_object(*member, "deconflict", file);
  const bool solution = std::string(kind) == "solution";
  if (solution)
    only_members(*member, "deconflict",
                 {"kind", "origin", "scenario", "feasible", "on_time", "cost", "cost_breakdown", "conflicts", "optimizer",
                  "seeder"},
                 file);
  else
    only_members(*member, "deconflict", {"kind", "origin", "name", "workspace", "presence", "cost", "envelope"}, file);
  if (const json* k = find(*member, "kind")) {
    if (!k->is_string() || k->get<std::string>() != kind)
      file.fail("deconflict.kind", std::string("must be \"") + kind + "\" here, got " +
                                       (k->is_string() ? quoted(k->get<std::string>()) : k->type_name()));
  }
  if (const json* o = find(*member, "origin")) h.origin = read_position(*o, "deconflict.origin", file);
  if (solution) {
    if (const json* s = find(*member, "scenario"); s && s->is_string()) h.scenario = s->get<std::string>();
    return h;
  }
  for (const char* key : {"name", "workspace", "presence", "cost"})
    if (const json* value = find(*member, key)) h.scenario_fields[key] = *value;
  h.envelope = find(*member, "envelope");
  return h;
}

// Only WGS84 longitude and latitude are read (RFC 7946); an older file may
// say so with a "crs" member, which is then checked.
void check_crs(const json& root, const Where& file) {
  const json* crs = find(root, "crs");
  if (!crs) return;
  const json* props = crs->is_object() ? find(*crs, "properties") : nullptr;
  const json* name = props && props->is_object() ? find(*props, "name") : nullptr;
  const std::string text = name && name->is_string() ? name->get<std::string>() : "";
  if (text != "urn:ogc:def:crs:OGC:1.3:CRS84" && text != "urn:ogc:def:crs:EPSG::4326" && text != "EPSG:4326")
    file.fail("crs", "must name WGS84 longitude/latitude (urn:ogc:def:crs:OGC:1.3:CRS84), got " +
                         (text.empty() ? std::string("none") : quoted(text)));
}

const json& features_of(const json& root, const char* kind, const Where& file) {
  if (!root.is_object()) file.fail("", "must be a GeoJSON FeatureCollection object, " + got(root));
  expect_type(root, "FeatureCollection", "", file);
  only_members(root, "", {"type", "features", "deconflict", "name", "crs", "bbox"}, file);
  check_crs(root, file);
  read_header(root, kind, file);  // checked before the flights, so a wrong kind is the message
  const json& features = require(root, "features", "features", file);
  if (!features.is_array()) file.fail("features", "must be an array, " + got(features));
  if (features.empty()) file.fail("features", "must hold at least one flight");
  if (features.size() > limits::kUavs)
    file.fail("features", "must hold at most " + std::to_string(limits::kUavs) + " flights (the input limits), got " +
                              std::to_string(features.size()));
  return features;
}

// One flight's Feature: its properties, its positions and where it is named.
struct FeatureParts {
  const json* properties;
  std::vector<GeoPoint> positions;
  Where where;
};

FeatureParts read_feature(const json& f, std::size_t i, const Where& file, std::size_t most_points) {
  const Where anonymous = file.within(indexed("features", i));
  expect_object(f, "", anonymous);
  expect_type(f, "Feature", "", anonymous);
  only_members(f, "", {"type", "geometry", "properties", "id", "bbox"}, anonymous);
  const json& properties = require(f, "properties", "properties", anonymous);
  expect_object(properties, "properties", anonymous);
  const json& id = require(properties, "id", "properties.id", anonymous);
  if (!id.is_string()) anonymous.fail("properties.id", "must be a string, " + got(id));
  const Where where = file.within(indexed("features", i) + " (id " + quoted(id.get<std::string>()) + ")");
  const json& geometry = require(f, "geometry", "geometry", where);
  if (geometry.is_null()) where.fail("geometry", "must be a LineString, got null");
  expect_object(geometry, "geometry", where);
  expect_type(geometry, "LineString", "geometry", where);
  const json& coordinates = require(geometry, "coordinates", "geometry.coordinates", where);
  if (!coordinates.is_array() || coordinates.size() < 2)
    where.fail("geometry.coordinates", "must hold at least 2 positions, got " +
                                           (coordinates.is_array() ? std::to_string(coordinates.size())
                                                                   : std::string(coordinates.type_name())));
  if (coordinates.size() > most_points)
    where.fail("geometry.coordinates", "must hold at most " + std::to_string(most_points) +
                                           " positions (the input limits), got " + std::to_string(coordinates.size()));
  FeatureParts parts{&properties, {}, where};
  for (std::size_t k = 0; k < coordinates.size(); ++k)
    parts.positions.push_back(read_position(coordinates[k], indexed("geometry.coordinates", k), where));
  return parts;
}

// The origin when the file gives none: the south-west corner of its
// positions, on the ellipsoid.
GeoPoint default_origin(const std::vector<FeatureParts>& flights) {
  GeoPoint corner{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.0};
  for (const FeatureParts& f : flights)
    for (const GeoPoint& g : f.positions) {
      corner.lon = std::min(corner.lon, g.lon);
      corner.lat = std::min(corner.lat, g.lat);
    }
  return corner;
}

// The workspace when the file gives none: the box around every waypoint
// grown by the largest envelope, so that each flight's envelope fits in it.
json default_workspace(const json& uavs, const Envelope& largest) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const json& uav : uavs)
    for (const json& w : uav["waypoints"]) {
      const Vec3 p(w[0].get<double>(), w[1].get<double>(), w[2].get<double>());
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const Vec3 reach = largest.bounds().center.cwiseAbs() + largest.bounds().half_size;
  return {{"min", vec_json(lo - reach)}, {"max", vec_json(hi + reach)}};
}

// The largest extent of any flight's envelope, read loosely (the scenario
// reader checks each one afterwards).
Envelope largest_envelope(const json& uavs) {
  Vec3 reach = Vec3::Zero();
  for (const json& uav : uavs) {
    const json& boxes = uav["envelope"];
    if (!boxes.is_array()) continue;
    for (const json& b : boxes) {
      if (!b.is_object() || !b.contains("center") || !b.contains("half_size")) continue;
      for (int a = 0; a < 3; ++a) {
        const json& c = b["center"];
        const json& h = b["half_size"];
        if (c.is_array() && h.is_array() && c.size() == 3 && h.size() == 3 && c[a].is_number() && h[a].is_number())
          reach[a] = std::max(reach[a], std::abs(c[a].get<double>()) + std::abs(h[a].get<double>()));
      }
    }
  }
  return Envelope({Box{Vec3::Zero(), reach}});
}

// Per flight: its own envelope, else the collection's.
const json& flight_envelope(const FeatureParts& f, const Header& h) {
  if (const json* own = find(*f.properties, "envelope")) return *own;
  if (h.envelope) return *h.envelope;
  f.where.fail("properties.envelope", "required field is missing (here or as deconflict.envelope for every flight)");
}

// Length of a polyline and the distance of a point to it.
double polyline_length(const std::vector<Vec3>& points) {
  double length = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
  return length;
}

double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Vec3 d = line[k] - line[k - 1];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - line[k - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (line[k - 1] + s * d)).norm());
  }
  return best;
}

}  // namespace

GeoScenario geo_scenario_from_json(const json& j, const std::string& source) {
  const Where file(source, "");
  const json& features = features_of(j, "scenario", file);
  const Header header = read_header(j, "scenario", file);
  std::vector<FeatureParts> flights;
  flights.reserve(features.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    flights.push_back(read_feature(features[i], i, file, limits::kWaypoints));
    total += flights.back().positions.size();
    if (total > limits::kTotalWaypoints)
      file.fail("features", "must hold at most " + std::to_string(limits::kTotalWaypoints) +
                                " positions in all (the input limits)");
  }
  const GeoPoint origin = header.origin.value_or(default_origin(flights));
  const LocalFrame frame(origin);

  json uavs = json::array();
  for (const FeatureParts& f : flights) {
    const json& p = *f.properties;
    only_members(p, "properties", {"id", "start_time", "eta", "speed_min", "speed_max", "envelope"}, f.where);
    json uav = {{"id", p["id"]}};
    // The times are the plan: a flight without them has no ETA to keep.
    for (const char* key : {"start_time", "eta", "speed_min", "speed_max"})
      uav[key] = require(p, key, std::string("properties.") + key, f.where);
    json waypoints = json::array();
    for (std::size_t k = 0; k < f.positions.size(); ++k)
      waypoints.push_back(vec_json(local_point(frame, f.positions[k], indexed("geometry.coordinates", k), f.where)));
    uav["waypoints"] = std::move(waypoints);
    uav["envelope"] = flight_envelope(f, header);
    uavs.push_back(std::move(uav));
  }
  json scenario = header.scenario_fields;
  if (!scenario.contains("name") && j.contains("name")) scenario["name"] = j["name"];
  if (!scenario.contains("presence")) scenario["presence"] = "in_flight";
  if (!scenario.contains("workspace")) scenario["workspace"] = default_workspace(uavs, largest_envelope(uavs));
  scenario["uavs"] = std::move(uavs);
  return GeoScenario{scenario_from_json(scenario, source), origin};
}

ordered_json geo_scenario_to_json(const Scenario& scenario, const GeoPoint& origin) {
  const LocalFrame frame(origin);
  const ordered_json local = ordered_json(scenario_to_json(scenario));
  const ordered_json& common_envelope = local["uavs"].at(0)["envelope"];
  ordered_json features = ordered_json::array();
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    const UavSpec& uav = scenario.uavs[i];
    ordered_json coordinates = ordered_json::array();
    for (const Vec3& p : uav.waypoints) coordinates.push_back(position_json(frame.to_geo(p)));
    ordered_json properties = {{"id", uav.id},         {"start_time", uav.start_time}, {"eta", uav.eta},
                               {"speed_min", uav.speed_min}, {"speed_max", uav.speed_max}};
    const ordered_json& envelope = local["uavs"][i]["envelope"];
    if (envelope != common_envelope) properties["envelope"] = envelope;
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(coordinates)}}},
                        {"properties", std::move(properties)}});
  }
  ordered_json header = {{"kind", "scenario"},
                         {"origin", position_json(origin)},
                         {"name", local["name"]},
                         {"workspace", local["workspace"]},
                         {"presence", local["presence"]},
                         {"cost", local["cost"]},
                         {"envelope", common_envelope}};
  return ordered_json{{"type", "FeatureCollection"}, {"deconflict", std::move(header)},
                      {"features", std::move(features)}};
}

Solution geo_solution_from_json(const json& j, const Scenario& scenario, const GeoPoint& origin,
                                const std::string& source) {
  const Where file(source, "");
  const json& features = features_of(j, "solution", file);
  const Header header = read_header(j, "solution", file);
  // A solution is drawn in the frame of the scenario it solves.
  const LocalFrame frame(header.origin.value_or(origin));
  json uavs = json::array();
  for (std::size_t i = 0; i < features.size(); ++i) {
    const FeatureParts f = read_feature(features[i], i, file, limits::kTrajectoryPoints);
    const json& p = *f.properties;
    only_members(p, "properties",
                 {"id", "times", "start_time", "eta", "arrival", "delay_s", "route_length_m", "length_m",
                  "extra_length_m", "max_deviation_m", "conflicts"},
                 f.where);
    const json& times = require(p, "times", "properties.times", f.where);
    if (!times.is_array() || times.size() != f.positions.size())
      f.where.fail("properties.times", "must hold one time per position (" + std::to_string(f.positions.size()) +
                                           "), got " +
                                           (times.is_array() ? std::to_string(times.size()) : std::string(times.type_name())));
    json trajectory = json::array();
    for (std::size_t k = 0; k < f.positions.size(); ++k) {
      const Vec3 q = local_point(frame, f.positions[k], indexed("geometry.coordinates", k), f.where);
      trajectory.push_back({times[k], q.x(), q.y(), q.z()});
    }
    uavs.push_back({{"id", p["id"]}, {"trajectory", std::move(trajectory)}});
  }
  json solution = {{"uavs", std::move(uavs)}};
  if (header.scenario) solution["scenario"] = *header.scenario;
  return solution_from_json(solution, scenario, source);
}

ordered_json geo_solution_to_json(const Scenario& scenario, const SolutionRecord& record, const GeoPoint& origin) {
  const LocalFrame frame(origin);
  std::vector<int> conflicts(scenario.uavs.size(), 0);
  for (const Conflict& c : record.conflicts) {
    ++conflicts.at(static_cast<std::size_t>(c.a));
    ++conflicts.at(static_cast<std::size_t>(c.b));
  }
  ordered_json features = ordered_json::array();
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    const UavSpec& uav = scenario.uavs[i];
    const Trajectory4D& trajectory = record.solution.trajectories.at(i);
    ordered_json coordinates = ordered_json::array();
    ordered_json times = ordered_json::array();
    std::vector<Vec3> flown;
    double deviation = 0.0;
    for (const Point4D& q : trajectory.points()) {
      coordinates.push_back(position_json(frame.to_geo(q.p)));
      times.push_back(q.t);
      flown.push_back(q.p);
      deviation = std::max(deviation, distance_to_polyline(q.p, uav.waypoints));
    }
    const double route = uav.route_length();
    const double length = polyline_length(flown);
    features.push_back(
        {{"type", "Feature"},
         {"geometry", {{"type", "LineString"}, {"coordinates", std::move(coordinates)}}},
         {"properties",
          {{"id", uav.id},
           {"times", std::move(times)},
           {"start_time", uav.start_time},
           {"eta", uav.eta},
           {"arrival", trajectory.end_time()},
           {"delay_s", trajectory.end_time() - uav.eta},
           {"route_length_m", route},
           {"length_m", length},
           {"extra_length_m", length - route},
           {"max_deviation_m", deviation},
           {"conflicts", conflicts[i]}}}});
  }
  ordered_json header = {{"kind", "solution"},
                         {"origin", position_json(origin)},
                         {"scenario", scenario.name},
                         {"feasible", record.feasible},
                         {"on_time", record.on_time},
                         {"cost", record.cost.total()},
                         {"cost_breakdown", ordered_json(cost_to_json(record.cost))},
                         {"conflicts", record.conflicts.size()}};
  // A converted solution has no run behind it to name.
  if (!record.optimizer.empty()) header["optimizer"] = record.optimizer;
  if (!record.seeder.empty()) header["seeder"] = record.seeder;
  return ordered_json{{"type", "FeatureCollection"}, {"deconflict", std::move(header)},
                      {"features", std::move(features)}};
}

}  // namespace deconflict
