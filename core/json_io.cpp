#include "core/json_io.hpp"

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/number_text.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

namespace deconflict {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// ---------------------------------------------------------------- messages

// The CLI prints an InputError as one line, so nothing may break it.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

std::string system_message(int err) { return std::generic_category().message(err); }

std::string format_vec(const Vec3& v) {
  // Appended piece by piece: GCC 12 sees a false -Wrestrict in "[" + s + ...
  std::string text = "[";
  for (Eigen::Index a = 0; a < 3; ++a) {
    if (a > 0) text += ", ";
    text += format_number(v[a]);
  }
  text += "]";
  return text;
}

// A string as JSON writes it: quoted, escaped, safe to print on one line.
std::string json_quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }

std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

// nlohmann prefixes its messages with "[json.exception.parse_error.101] ".
std::string without_exception_tag(const std::string& what) {
  if (what.rfind("[json.exception.", 0) != 0) return what;
  const std::size_t end = what.find("] ");
  return end == std::string::npos ? what : what.substr(end + 2);
}

// Which file, and which part of it (e.g. `uavs[2] (id "QR2")`), a value
// comes from; fail() turns that into the one-line message of docs/FORMATS.md.
class Where {
 public:
  explicit Where(std::string source, std::string scope = {})
      : source_(std::move(source)), scope_(std::move(scope)) {}

  Where within(std::string scope) const { return Where(source_, std::move(scope)); }

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    std::string message = source_ + ": ";
    if (!scope_.empty()) message += scope_ + ": ";
    if (!field.empty()) message += field + ": ";
    throw InputError(one_line(message + reason));
  }

 private:
  std::string source_;
  std::string scope_;
};

// ------------------------------------------------------------ typed access

std::string got(const json& j) { return std::string("got ") + j.type_name(); }

const json& require(const json& object, const std::string& key, const std::string& field, const Where& where) {
  const auto it = object.find(key);
  if (it == object.end()) where.fail(field, "required field is missing");
  return *it;
}

const json* find_field(const json& object, const std::string& key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void expect_object(const json& j, const std::string& field, const Where& where) {
  if (!j.is_object()) where.fail(field, "must be an object, " + got(j));
}

void expect_array(const json& j, const std::string& field, const Where& where) {
  if (!j.is_array()) where.fail(field, "must be an array, " + got(j));
}

double as_number(const json& j, const std::string& field, const Where& where) {
  if (!j.is_number()) where.fail(field, "must be a number, " + got(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) where.fail(field, "must be finite, got " + format_number(x));
  return x;
}

std::string as_string(const json& j, const std::string& field, const Where& where) {
  if (!j.is_string()) where.fail(field, "must be a string, " + got(j));
  return j.get<std::string>();
}

// A number within [-limit, limit] (core/limits.hpp).
double as_bounded(const json& j, const std::string& field, const Where& where, double limit) {
  const double x = as_number(j, field, where);
  if (std::abs(x) > limit)
    where.fail(field, "must be in [-" + format_number(limit) + ", " + format_number(limit) +
                          "] (the input limits), got " + format_number(x));
  return x;
}

Vec3 as_vec3(const json& j, const std::string& field, const Where& where, double limit) {
  if (!j.is_array() || j.size() != 3) {
    const std::string shape = j.is_array() ? "array of " + std::to_string(j.size()) : j.type_name();
    where.fail(field, "must be 3 numbers [x, y, z], got " + shape);
  }
  Vec3 v;
  for (std::size_t a = 0; a < 3; ++a)
    v[static_cast<Eigen::Index>(a)] = as_bounded(j[a], indexed(field, a), where, limit);
  return v;
}

// A misspelt field must not pass silently; "x-..." fields are the user's own
// annotations and are skipped.
void only_known_fields(const json& object, const std::string& scope, std::initializer_list<const char*> known,
                       const Where& where) {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (key.rfind("x-", 0) == 0) continue;
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    where.fail(scope.empty() ? key : scope + "." + key, "unknown field (known: " + list + "; x-... for notes)");
  }
}

// Ids and names: no control characters, bounded length (core/limits.hpp).
std::string as_name(const json& j, const std::string& field, const Where& where) {
  std::string text = as_string(j, field, where);
  if (const std::string problem = limits::name_problem(text); !problem.empty()) where.fail(field, problem);
  return text;
}

// A list of at most `most` entries.
void expect_at_most(const json& j, std::size_t most, const std::string& field, const Where& where) {
  if (j.size() > most)
    where.fail(field, "must hold at most " + std::to_string(most) + " entries (the input limits), got " +
                          std::to_string(j.size()));
}

double optional_number(const json& object, const std::string& key, const std::string& field, const Where& where,
                       double fallback) {
  const json* value = find_field(object, key);
  return value ? as_number(*value, field, where) : fallback;
}

// --------------------------------------------------------------- scenario

Workspace read_workspace(const json& j, const Where& where) {
  expect_object(j, "workspace", where);
  only_known_fields(j, "workspace", {"min", "max"}, where);
  Workspace ws;
  ws.min = as_vec3(require(j, "min", "workspace.min", where), "workspace.min", where, limits::kCoordinate);
  ws.max = as_vec3(require(j, "max", "workspace.max", where), "workspace.max", where, limits::kCoordinate);
  for (Eigen::Index a = 0; a < 3; ++a) {
    if (!(ws.min[a] < ws.max[a]))
      where.fail(indexed("workspace.min", static_cast<std::size_t>(a)),
                 "must be < workspace.max[" + std::to_string(a) + "] (" + format_number(ws.max[a]) + "), got " +
                     format_number(ws.min[a]));
  }
  return ws;
}

Presence read_presence(const json& j, const Where& where) {
  const std::string text = as_string(j, "presence", where);
  if (text == "always") return Presence::always;
  if (text == "in_flight") return Presence::in_flight;
  where.fail("presence", "must be \"always\" or \"in_flight\", got " + json_quoted(text));
}

CostParams read_cost(const json& j, const Where& where) {
  expect_object(j, "cost", where);
  only_known_fields(j, "cost", {"k", "eta_weight"}, where);
  CostParams cost;
  cost.k = optional_number(j, "k", "cost.k", where, cost.k);
  cost.eta_weight = optional_number(j, "eta_weight", "cost.eta_weight", where, cost.eta_weight);
  if (cost.k < 0 || cost.k > limits::kWeight)
    where.fail("cost.k", "must be in [0, " + format_number(limits::kWeight) + "], got " + format_number(cost.k));
  if (cost.eta_weight < 0 || cost.eta_weight > limits::kWeight)
    where.fail("cost.eta_weight", "must be in [0, " + format_number(limits::kWeight) + "], got " +
                                      format_number(cost.eta_weight));
  return cost;
}

Envelope read_envelope(const json& j, const Where& where) {
  expect_array(j, "envelope", where);
  if (j.empty()) where.fail("envelope", "must hold at least one box");
  expect_at_most(j, limits::kBoxes, "envelope", where);
  std::vector<Box> boxes;
  for (std::size_t b = 0; b < j.size(); ++b) {
    const std::string field = indexed("envelope", b);
    expect_object(j[b], field, where);
    only_known_fields(j[b], field, {"center", "half_size"}, where);
    Box box;
    box.center =
        as_vec3(require(j[b], "center", field + ".center", where), field + ".center", where, limits::kBoxExtent);
    box.half_size = as_vec3(require(j[b], "half_size", field + ".half_size", where), field + ".half_size", where,
                            limits::kBoxExtent);
    for (Eigen::Index a = 0; a < 3; ++a)
      if (!(box.half_size[a] >= limits::kMinHalfSize))
        where.fail(indexed(field + ".half_size", static_cast<std::size_t>(a)),
                   "must be >= " + format_number(limits::kMinHalfSize) + ", got " + format_number(box.half_size[a]));
    boxes.push_back(box);
  }
  return Envelope(std::move(boxes));
}

std::vector<Vec3> read_waypoints(const json& j, const Workspace& ws, const Where& where) {
  expect_array(j, "waypoints", where);
  if (j.size() < 2) where.fail("waypoints", "must hold at least 2 waypoints, got " + std::to_string(j.size()));
  expect_at_most(j, limits::kWaypoints, "waypoints", where);
  std::vector<Vec3> waypoints;
  for (std::size_t w = 0; w < j.size(); ++w) {
    const std::string field = indexed("waypoints", w);
    const Vec3 p = as_vec3(j[w], field, where, limits::kCoordinate);
    if (!ws.contains(p))
      where.fail(field, format_vec(p) + " is outside the workspace " + format_vec(ws.min) + " to " + format_vec(ws.max));
    waypoints.push_back(p);
  }
  return waypoints;
}

// The checks that need several fields at once.
void check_timing(const UavSpec& uav, const Where& where) {
  if (!(uav.speed_min > 0)) where.fail("speed_min", "must be > 0, got " + format_number(uav.speed_min));
  if (uav.speed_max > limits::kSpeed)
    where.fail("speed_max", "must be <= " + format_number(limits::kSpeed) + " (the input limits), got " +
                                format_number(uav.speed_max));
  if (uav.speed_min > uav.speed_max)
    where.fail("speed_min", "must be <= speed_max (" + format_number(uav.speed_max) + "), got " +
                                format_number(uav.speed_min));
  if (!(uav.eta > uav.start_time))
    where.fail("eta", "must be > start_time (" + format_number(uav.start_time) + "), got " + format_number(uav.eta));
  // The same relative slack as the cost's speed check, so a scenario whose
  // nominal plan sits exactly on a bound is accepted and that plan is feasible.
  const double v = uav.nominal_speed();
  if (v < uav.speed_min * (1.0 - kSpeedSlack) || v > uav.speed_max * (1.0 + kSpeedSlack))
    where.fail("eta", "cannot be met: nominal speed " + format_number(v) + " m/s (route " +
                          format_number(uav.route_length()) + " m in " + format_number(uav.duration()) +
                          " s) is outside [speed_min, speed_max] = [" + format_number(uav.speed_min) + ", " +
                          format_number(uav.speed_max) + "]");
}

UavSpec read_uav(const json& j, std::size_t index, const Workspace& ws, const Where& file) {
  const std::string scope = indexed("uavs", index);
  const Where anonymous = file.within(scope);
  expect_object(j, "", anonymous);
  UavSpec uav;
  uav.id = as_name(require(j, "id", "id", anonymous), "id", anonymous);
  if (uav.id.empty()) anonymous.fail("id", "must not be empty");
  const Where where = file.within(scope + " (id " + json_quoted(uav.id) + ")");
  only_known_fields(j, "", {"id", "start_time", "waypoints", "eta", "speed_min", "speed_max", "envelope"}, where);
  if (const json* start = find_field(j, "start_time")) uav.start_time = as_bounded(*start, "start_time", where, limits::kTime);
  uav.waypoints = read_waypoints(require(j, "waypoints", "waypoints", where), ws, where);
  uav.eta = as_bounded(require(j, "eta", "eta", where), "eta", where, limits::kTime);
  uav.speed_min = as_number(require(j, "speed_min", "speed_min", where), "speed_min", where);
  uav.speed_max = as_number(require(j, "speed_max", "speed_max", where), "speed_max", where);
  uav.envelope = read_envelope(require(j, "envelope", "envelope", where), where);
  check_timing(uav, where);
  return uav;
}

const char* presence_name(Presence p) { return p == Presence::in_flight ? "in_flight" : "always"; }

ordered_json vec_json(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json scenario_ordered(const Scenario& scenario) {
  ordered_json uavs = ordered_json::array();
  for (const UavSpec& uav : scenario.uavs) {
    ordered_json waypoints = ordered_json::array();
    for (const Vec3& p : uav.waypoints) waypoints.push_back(vec_json(p));
    ordered_json envelope = ordered_json::array();
    for (const Box& box : uav.envelope.boxes())
      envelope.push_back({{"center", vec_json(box.center)}, {"half_size", vec_json(box.half_size)}});
    uavs.push_back({{"id", uav.id},
                    {"start_time", uav.start_time},
                    {"waypoints", std::move(waypoints)},
                    {"eta", uav.eta},
                    {"speed_min", uav.speed_min},
                    {"speed_max", uav.speed_max},
                    {"envelope", std::move(envelope)}});
  }
  ordered_json j;
  j["name"] = scenario.name;
  j["workspace"] = {{"min", vec_json(scenario.workspace.min)}, {"max", vec_json(scenario.workspace.max)}};
  j["presence"] = presence_name(scenario.presence);
  j["cost"] = {{"k", scenario.cost.k}, {"eta_weight", scenario.cost.eta_weight}};
  j["uavs"] = std::move(uavs);
  return j;
}

// --------------------------------------------------------------- solution

Trajectory4D read_trajectory(const json& j, const Where& where) {
  expect_array(j, "trajectory", where);
  if (j.size() < 2) where.fail("trajectory", "must hold at least 2 points, got " + std::to_string(j.size()));
  expect_at_most(j, limits::kTrajectoryPoints, "trajectory", where);
  Trajectory4D traj;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string field = indexed("trajectory", k);
    const json& point = j[k];
    if (!point.is_array() || point.size() != 4) {
      const std::string shape = point.is_array() ? "array of " + std::to_string(point.size()) : point.type_name();
      where.fail(field, "must be 4 numbers [t, x, y, z], got " + shape);
    }
    const double t = as_bounded(point[0], indexed(field, 0), where, limits::kTime);
    const Vec3 p(as_bounded(point[1], indexed(field, 1), where, limits::kCoordinate),
                 as_bounded(point[2], indexed(field, 2), where, limits::kCoordinate),
                 as_bounded(point[3], indexed(field, 3), where, limits::kCoordinate));
    if (!traj.empty() && !(t > traj.end_time()))
      where.fail(indexed(field, 0), "time must be > the previous point's (" + format_number(traj.end_time()) +
                                        "), got " + format_number(t));
    // Faster than this, the squared speed changes of the cost could overflow.
    if (!traj.empty() && (p - traj.end()).norm() > limits::kSegmentSpeed * (t - traj.end_time()))
      where.fail(field, "reached at " + format_number((p - traj.end()).norm() / (t - traj.end_time())) +
                            " m/s from the previous point, beyond the input limits (" +
                            format_number(limits::kSegmentSpeed) + " m/s)");
    traj.push_back(t, p);
  }
  return traj;
}

ordered_json cost_ordered(const CostBreakdown& cost) {
  return {{"length", cost.length}, {"speed", cost.speed}, {"eta", cost.eta}, {"collision", cost.collision}};
}

ordered_json conflicts_ordered(const Scenario& scenario, const std::vector<Conflict>& conflicts) {
  ordered_json list = ordered_json::array();
  for (const Conflict& c : conflicts)
    list.push_back({{"a", scenario.uavs.at(static_cast<std::size_t>(c.a)).id},
                    {"b", scenario.uavs.at(static_cast<std::size_t>(c.b)).id},
                    {"t_begin", c.t_begin},
                    {"t_end", c.t_end},
                    {"penetration", c.penetration}});
  return list;
}

ordered_json solution_ordered(const Scenario& scenario, const SolutionRecord& record) {
  const std::vector<Trajectory4D>& trajectories = record.solution.trajectories;
  if (trajectories.size() != scenario.uavs.size())
    throw std::invalid_argument("solution_to_json: " + std::to_string(trajectories.size()) + " trajectories for " +
                                std::to_string(scenario.uavs.size()) + " UAVs");
  ordered_json uavs = ordered_json::array();
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    ordered_json points = ordered_json::array();
    for (const Point4D& q : trajectories[i].points()) points.push_back({q.t, q.p.x(), q.p.y(), q.p.z()});
    uavs.push_back({{"id", scenario.uavs[i].id}, {"trajectory", std::move(points)}});
  }
  ordered_json trace = ordered_json::array();
  for (const TraceEntry& e : record.trace)
    trace.push_back({{"wall_s", e.wall_s},
                     {"evaluations", e.evaluations},
                     {"iteration", e.iteration},
                     {"cost", e.cost},
                     {"feasible", e.feasible}});
  ordered_json j;
  j["scenario"] = scenario.name;
  j["feasible"] = record.feasible;
  j["on_time"] = record.on_time;
  j["cost"] = record.cost.total();
  j["cost_breakdown"] = cost_ordered(record.cost);
  j["uavs"] = std::move(uavs);
  j["conflicts"] = conflicts_ordered(scenario, record.conflicts);
  j["optimizer"] = record.optimizer;
  j["seeder"] = record.seeder;
  j["seed"] = record.seed;
  j["trace"] = std::move(trace);
  if (!record.extra.is_null() && !record.extra.is_object())
    throw std::invalid_argument("SolutionRecord::extra must be a JSON object");
  if (record.extra.is_object())
    for (const auto& [key, value] : record.extra.items()) j[key] = ordered_json(value);
  return j;
}

// ------------------------------------------------------------------ files

// Files are written like ../shared/examples: indent 1, final newline.
std::string file_text(const ordered_json& j) { return j.dump(1) + "\n"; }

// Reads straight into the string, doubling it as needed: a large zeroed
// buffer on the stack would cost a page fault per 4 KiB at every start.
std::string read_whole_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(one_line(path + ": cannot open: " + system_message(errno)));
  std::string content(4096, '\0');
  std::size_t size = 0;
  for (;;) {
    if (size == content.size()) content.resize(2 * size);
    const ssize_t n = ::read(fd, content.data() + size, content.size() - size);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw InputError(one_line(path + ": cannot read: " + system_message(err)));
    }
    size += static_cast<std::size_t>(n);
  }
  ::close(fd);
  content.resize(size);
  return content;
}

// nlohmann keeps the last of two equal keys silently; a scenario with two
// "eta" fields is ambiguous, so it is refused instead. The check rides on
// nlohmann's own DOM builder through its SAX interface: its callback
// parser would do the same, but it scans the enclosing array at the end of
// every object, which makes reading N UAVs quadratic (seconds at 100,000).
class DomRejectingDuplicateKeys : public nlohmann::detail::json_sax_dom_parser<json> {
 public:
  DomRejectingDuplicateKeys(json& result, const std::string& source)
      : json_sax_dom_parser<json>(result), source_(source) {}

  bool start_object(std::size_t length) {
    open_objects_.emplace_back();
    return json_sax_dom_parser<json>::start_object(length);
  }
  bool end_object() {
    open_objects_.pop_back();
    return json_sax_dom_parser<json>::end_object();
  }
  bool key(std::string& name) {
    if (!open_objects_.back().insert(name).second)
      throw InputError(one_line(source_ + ": malformed JSON: duplicate key " + json_quoted(name)));
    return json_sax_dom_parser<json>::key(name);
  }

 private:
  const std::string& source_;
  std::vector<std::set<std::string>> open_objects_;
};

json parse_rejecting_duplicate_keys(const std::string& text, const std::string& source) {
  json result;
  DomRejectingDuplicateKeys builder(result, source);
  json::sax_parse(text, &builder);
  return result;
}

}  // namespace

// ------------------------------------------------------------ public API

Scenario scenario_from_json(const json& j, const std::string& source) {
  const Where file(source);
  if (!j.is_object()) file.fail("", "must be a JSON object, " + got(j));
  only_known_fields(j, "", {"name", "workspace", "presence", "cost", "uavs"}, file);
  Scenario scenario;
  const json* name = find_field(j, "name");
  scenario.name = name ? as_name(*name, "name", file) : std::filesystem::path(source).stem().string();
  if (!name)
    if (const std::string problem = limits::name_problem(scenario.name); !problem.empty())
      file.fail("name", "(taken from the file name) " + problem);
  scenario.workspace = read_workspace(require(j, "workspace", "workspace", file), file);
  if (const json* presence = find_field(j, "presence")) scenario.presence = read_presence(*presence, file);
  if (const json* cost = find_field(j, "cost")) scenario.cost = read_cost(*cost, file);

  const json& uavs = require(j, "uavs", "uavs", file);
  expect_array(uavs, "uavs", file);
  if (uavs.empty()) file.fail("uavs", "must hold at least one UAV");
  expect_at_most(uavs, limits::kUavs, "uavs", file);
  std::size_t total_waypoints = 0;
  for (const json& uav : uavs)
    if (const json* waypoints = uav.is_object() ? find_field(uav, "waypoints") : nullptr)
      total_waypoints += waypoints->is_array() ? waypoints->size() : 0;
  if (total_waypoints > limits::kTotalWaypoints)
    file.fail("uavs", "must hold at most " + std::to_string(limits::kTotalWaypoints) +
                          " waypoints in all (the input limits), got " + std::to_string(total_waypoints));
  std::unordered_map<std::string, std::size_t> first_with_id;
  for (std::size_t i = 0; i < uavs.size(); ++i) {
    UavSpec uav = read_uav(uavs[i], i, scenario.workspace, file);
    const auto [it, inserted] = first_with_id.emplace(uav.id, i);
    if (!inserted)
      file.within(indexed("uavs", i) + " (id " + json_quoted(uav.id) + ")")
          .fail("id", "duplicate of uavs[" + std::to_string(it->second) + "]");
    scenario.uavs.push_back(std::move(uav));
  }
  return scenario;
}

json scenario_to_json(const Scenario& scenario) { return json(scenario_ordered(scenario)); }

Scenario read_scenario(const std::string& path) { return scenario_from_json(read_json_file(path), path); }

void write_scenario(const std::string& path, const Scenario& scenario) {
  write_file_atomically(path, file_text(scenario_ordered(scenario)));
}

Solution solution_from_json(const json& j, const Scenario& scenario, const std::string& source) {
  const Where file(source);
  if (!j.is_object()) file.fail("", "must be a JSON object, " + got(j));
  // A solution judged against another scenario would be scored as nonsense.
  if (const json* name = find_field(j, "scenario"); name && name->is_string() && *name != scenario.name)
    file.fail("scenario", "the solution is for scenario " + json_quoted(name->get<std::string>()) + ", not " +
                              json_quoted(scenario.name));
  const json& uavs = require(j, "uavs", "uavs", file);
  expect_array(uavs, "uavs", file);

  std::unordered_map<std::string, std::size_t> scenario_index;
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) scenario_index.emplace(scenario.uavs[i].id, i);
  constexpr std::size_t kUnseen = static_cast<std::size_t>(-1);
  std::vector<std::size_t> entry_of(scenario.uavs.size(), kUnseen);  // solution entry holding each UAV

  Solution solution;
  solution.trajectories.resize(scenario.uavs.size());
  for (std::size_t k = 0; k < uavs.size(); ++k) {
    const std::string scope = indexed("uavs", k);
    const Where anonymous = file.within(scope);
    expect_object(uavs[k], "", anonymous);
    const std::string id = as_string(require(uavs[k], "id", "id", anonymous), "id", anonymous);
    const Where where = file.within(scope + " (id " + json_quoted(id) + ")");
    only_known_fields(uavs[k], "", {"id", "trajectory"}, where);
    const auto found = scenario_index.find(id);
    if (found == scenario_index.end()) where.fail("id", "no UAV of the scenario has this id");
    const std::size_t i = found->second;
    if (entry_of[i] != kUnseen) where.fail("id", "duplicate of uavs[" + std::to_string(entry_of[i]) + "]");
    entry_of[i] = k;
    solution.trajectories[i] = read_trajectory(require(uavs[k], "trajectory", "trajectory", where), where);
  }
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i)
    if (entry_of[i] == kUnseen)
      file.fail("uavs", "no trajectory for UAV " + json_quoted(scenario.uavs[i].id) + " (scenario uavs[" +
                            std::to_string(i) + "])");
  return solution;
}

Solution read_solution(const std::string& path, const Scenario& scenario) {
  return solution_from_json(read_json_file(path), scenario, path);
}

json conflicts_to_json(const Scenario& scenario, const std::vector<Conflict>& conflicts) {
  return json(conflicts_ordered(scenario, conflicts));
}

json cost_to_json(const CostBreakdown& cost) { return json(cost_ordered(cost)); }

json solution_to_json(const Scenario& scenario, const SolutionRecord& record) {
  return json(solution_ordered(scenario, record));
}

std::string solution_file_text(const Scenario& scenario, const SolutionRecord& record) {
  return file_text(solution_ordered(scenario, record));
}

void write_solution(const std::string& path, const Scenario& scenario, const SolutionRecord& record) {
  write_file_atomically(path, solution_file_text(scenario, record));
}

json read_json_file(const std::string& path) {
  const std::string text = read_whole_file(path);
  // The parser stops at a NUL byte and would ignore what follows it.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(one_line(path + ": malformed JSON at byte " + std::to_string(nul) + ": a NUL byte"));
  try {
    return parse_rejecting_duplicate_keys(text, path);
  } catch (const json::parse_error& e) {
    throw InputError(one_line(path + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                              without_exception_tag(e.what())));
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
    throw InputError(one_line(path + ": malformed JSON: " + without_exception_tag(e.what())));
  }
}

}  // namespace deconflict
