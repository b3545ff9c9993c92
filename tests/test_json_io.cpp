// Scenario and solution files (SPEC §2–3): exact round trips, one test per
// input the reader must refuse, and the atomic writer. Every test writes its
// own inputs into a fresh temporary directory.
#include "core/error.hpp"
#include "core/json_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace deconflict {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

class JsonIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("deconflict_test_json_io_" + std::to_string(::getpid()) + "_" + test);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

  static std::string read_text(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // The InputError message of reading `text` as the scenario file bad.json.
  std::string scenario_refusal(const std::string& text) {
    const std::string file = write_text("bad.json", text);
    try {
      read_scenario(file);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "read_scenario accepted:\n" << text;
    return {};
  }
  std::string scenario_refusal(const json& j) { return scenario_refusal(j.dump(1)); }

  // Checks a refusal is one line, starts with the file and holds `detail`.
  void expect_refusal(const std::string& message, const std::string& detail) const {
    EXPECT_THAT(message, StartsWith(path("bad.json") + ": "));
    EXPECT_THAT(message, HasSubstr(detail));
    EXPECT_THAT(message, Not(HasSubstr("\n")));
  }

  fs::path dir_;
};

json box_json(std::vector<double> center, std::vector<double> half_size) {
  return json{{"center", center}, {"half_size", half_size}};
}

// Two UAVs crossing at (5, 5): 8 m in 8 s each, v0 = 1 m/s within [0.3, 2].
json valid_scenario_json() {
  const json envelope = json::array({box_json({0, 0, 0}, {0.5, 0.5, 0.05}), box_json({0, 0, -0.2}, {0.15, 0.15, 0.2})});
  json a = {{"id", "A"},          {"start_time", 0.0}, {"waypoints", {{1, 5, 1.5}, {9, 5, 1.5}}},
            {"eta", 8.0},         {"speed_min", 0.3},  {"speed_max", 2.0},
            {"envelope", envelope}};
  json b = a;
  b["id"] = "B";
  b["waypoints"] = {{5, 1, 1.5}, {5, 9, 1.5}};
  return json{{"name", "crossing"},
              {"workspace", {{"min", {0, 0, 0}}, {"max", {10, 10, 3}}}},
              {"presence", "always"},
              {"cost", {{"k", 5.0}, {"eta_weight", 10.0}}},
              {"uavs", {a, b}}};
}

// Exercises every field: a two-box envelope, in_flight, non-default cost,
// start_time != 0, a 4-waypoint route and doubles with no short decimal form.
Scenario round_trip_scenario() {
  Scenario s;
  s.name = "round-trip";
  s.workspace = Workspace{Vec3(-5, -2.5, 0), Vec3(20, 15.1, 4.5)};
  s.presence = Presence::in_flight;
  s.cost = CostParams{2.5, 0.75};
  UavSpec a;
  a.id = "QR0";
  a.start_time = 3.25;
  a.waypoints = {Vec3(0.1, 0.2, 1.3), Vec3(3.7, 0.2, 1.3), Vec3(3.7, 4.1, 1.9), Vec3(10.0 / 3.0, 7.77, 2.2)};
  // Route 3.6 + 3.946 + 3.688 = 11.23 m over 14.6 - 3.25 = 11.35 s: 0.99 m/s.
  a.eta = 14.6;
  a.speed_min = 0.25;
  a.speed_max = 1.9;
  a.envelope = quadrotor_envelope();
  UavSpec b;
  b.id = "QR1";
  b.start_time = -1.5;
  // Route sqrt(24.8² + 17.4² + 4.3²) = 30.6 m over 21.5 s: 1.42 m/s.
  b.waypoints = {Vec3(19.9, 15, 4.4), Vec3(-4.9, -2.4, 0.1)};
  b.eta = 20.0;
  b.speed_min = 0.1 + 0.2;  // 0.30000000000000004
  b.speed_max = 2.0;
  b.envelope = Envelope({Box{Vec3(0.1, 0, -0.05), Vec3(0.3, 0.3, 0.1)}});
  s.uavs = {a, b};
  return s;
}

void expect_same_scenario(const Scenario& x, const Scenario& y) {
  EXPECT_EQ(x.name, y.name);
  EXPECT_EQ(x.workspace.min, y.workspace.min);
  EXPECT_EQ(x.workspace.max, y.workspace.max);
  EXPECT_EQ(x.presence, y.presence);
  EXPECT_EQ(x.cost.k, y.cost.k);
  EXPECT_EQ(x.cost.eta_weight, y.cost.eta_weight);
  ASSERT_EQ(x.uavs.size(), y.uavs.size());
  for (std::size_t i = 0; i < x.uavs.size(); ++i) {
    const UavSpec& u = x.uavs[i];
    const UavSpec& v = y.uavs[i];
    EXPECT_EQ(u.id, v.id);
    EXPECT_EQ(u.start_time, v.start_time);
    EXPECT_EQ(u.eta, v.eta);
    EXPECT_EQ(u.speed_min, v.speed_min);
    EXPECT_EQ(u.speed_max, v.speed_max);
    EXPECT_EQ(u.waypoints, v.waypoints);
    ASSERT_EQ(u.envelope.boxes().size(), v.envelope.boxes().size());
    for (std::size_t k = 0; k < u.envelope.boxes().size(); ++k) {
      EXPECT_EQ(u.envelope.boxes()[k].center, v.envelope.boxes()[k].center);
      EXPECT_EQ(u.envelope.boxes()[k].half_size, v.envelope.boxes()[k].half_size);
    }
  }
}

// ------------------------------------------------------------ round trips

TEST_F(JsonIo, ScenarioRoundTripIsExact) {
  const Scenario original = round_trip_scenario();
  const std::string file = path("scenario.json");
  write_scenario(file, original);
  expect_same_scenario(read_scenario(file), original);
  expect_same_scenario(scenario_from_json(scenario_to_json(original), "memory"), original);

  // Written like the shared examples: SPEC key order, indent 1, final newline.
  const std::string text = read_text(file);
  EXPECT_THAT(text, StartsWith("{\n \"name\": \"round-trip\",\n \"workspace\": {\n  \"min\": [\n   -5.0,"));
  EXPECT_EQ(text.back(), '\n');
  EXPECT_LT(text.find("\"presence\": \"in_flight\""), text.find("\"cost\""));
  EXPECT_LT(text.find("\"cost\""), text.find("\"uavs\""));
  EXPECT_EQ(listing(), std::vector<std::string>{"scenario.json"});
}

TEST_F(JsonIo, OptionalScenarioFieldsTakeTheirDefaults) {
  json j = valid_scenario_json();
  j.erase("name");
  j.erase("presence");
  j.erase("cost");
  j["uavs"][0].erase("start_time");
  j["uavs"][0]["x-colour"] = "red";  // the user's own annotations are ignored
  j["x-comment"] = {1, 2, 3};
  const std::string file = write_text("minimal-2.json", j.dump());
  const Scenario s = read_scenario(file);
  EXPECT_EQ(s.name, "minimal-2");  // the file's stem
  EXPECT_EQ(s.presence, Presence::always);
  EXPECT_EQ(s.cost.k, 5.0);
  EXPECT_EQ(s.cost.eta_weight, 10.0);
  EXPECT_EQ(s.uavs[0].start_time, 0.0);
  EXPECT_EQ(s.uavs[1].waypoints.back(), Vec3(5, 9, 1.5));

  // A partial cost object keeps the default of the field it leaves out.
  j["cost"] = {{"k", 1.5}};
  const Scenario partial = scenario_from_json(j, "memory");
  EXPECT_EQ(partial.cost.k, 1.5);
  EXPECT_EQ(partial.cost.eta_weight, 10.0);
}

SolutionRecord round_trip_record(const Scenario& s) {
  SolutionRecord r;
  r.solution = nominal_plan(s);
  // A hover of 0.7 s inserted into QR1's flight.
  Trajectory4D& b = r.solution.trajectories[1];
  b.points().insert(b.points().begin() + 1, Point4D{0.1, b.start()});
  r.feasible = true;
  r.on_time = false;
  r.cost = CostBreakdown{41.837, 0.1 + 0.2, 1.0 / 3.0, 0.0};
  r.conflicts = {Conflict{0, 1, 2.5, 3.75, 0.125}, Conflict{0, 1, 7.0 / 3.0, 9.1, 1e-7}};
  r.optimizer = "pso";
  r.seeder = "two-velocity";
  r.seed = 1234567890123LL;
  r.trace = {TraceEntry{0.0004, 1, 0, 1.0e6 + 38.5, false}, TraceEntry{0.25, 900, 12, 42.171, true}};
  r.extra = {{"stopped_by", "budget"}, {"budget", {{"evaluations", 5000}}}};
  return r;
}

TEST_F(JsonIo, SolutionRecordRoundTripKeepsEveryField) {
  const Scenario s = round_trip_scenario();
  const SolutionRecord r = round_trip_record(s);
  const std::string file = path("solution.json");
  write_solution(file, s, r);

  // Trajectories, through the reader.
  const Solution back = read_solution(file, s);
  ASSERT_EQ(back.trajectories.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& want = r.solution.trajectories[i].points();
    const auto& have = back.trajectories[i].points();
    ASSERT_EQ(have.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(have[k].t, want[k].t);
      EXPECT_EQ(have[k].p, want[k].p);
    }
  }

  // Everything else, as written.
  const json j = read_json_file(file);
  EXPECT_EQ(j.at("scenario"), "round-trip");
  EXPECT_EQ(j.at("feasible"), true);
  EXPECT_EQ(j.at("on_time"), false);
  EXPECT_EQ(j.at("cost").get<double>(), r.cost.total());
  EXPECT_EQ(j.at("cost_breakdown").at("length").get<double>(), 41.837);
  EXPECT_EQ(j.at("cost_breakdown").at("speed").get<double>(), 0.1 + 0.2);
  EXPECT_EQ(j.at("cost_breakdown").at("eta").get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j.at("cost_breakdown").at("collision").get<double>(), 0.0);
  EXPECT_EQ(j.at("uavs").at(0).at("id"), "QR0");
  EXPECT_EQ(j.at("uavs").at(1).at("id"), "QR1");
  ASSERT_EQ(j.at("conflicts").size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const json& e = j.at("conflicts").at(c);
    EXPECT_EQ(e.at("a"), "QR0");
    EXPECT_EQ(e.at("b"), "QR1");
    EXPECT_EQ(e.at("t_begin").get<double>(), r.conflicts[c].t_begin);
    EXPECT_EQ(e.at("t_end").get<double>(), r.conflicts[c].t_end);
    EXPECT_EQ(e.at("penetration").get<double>(), r.conflicts[c].penetration);
  }
  EXPECT_EQ(j.at("optimizer"), "pso");
  EXPECT_EQ(j.at("seeder"), "two-velocity");
  EXPECT_EQ(j.at("seed").get<long long>(), 1234567890123LL);
  ASSERT_EQ(j.at("trace").size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const json& e = j.at("trace").at(k);
    EXPECT_EQ(e.at("wall_s").get<double>(), r.trace[k].wall_s);
    EXPECT_EQ(e.at("evaluations").get<long long>(), r.trace[k].evaluations);
    EXPECT_EQ(e.at("iteration").get<long long>(), r.trace[k].iteration);
    EXPECT_EQ(e.at("cost").get<double>(), r.trace[k].cost);
    EXPECT_EQ(e.at("feasible").get<bool>(), r.trace[k].feasible);
  }
  EXPECT_EQ(j.at("stopped_by"), "budget");
  EXPECT_EQ(j.at("budget").at("evaluations"), 5000);

  // SPEC §3 key order, then the extra keys; indent 1, final newline.
  const std::string text = read_text(file);
  EXPECT_THAT(text, StartsWith("{\n \"scenario\": \"round-trip\",\n \"feasible\": true,\n"));
  EXPECT_EQ(text.back(), '\n');
  std::size_t previous = 0;
  for (const char* key : {"scenario", "feasible", "on_time", "cost", "cost_breakdown", "uavs", "conflicts",
                          "optimizer", "seeder", "seed", "trace", "budget", "stopped_by"}) {
    const std::size_t at = text.find(std::string("\n \"") + key + "\":");
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_GT(at, previous) << key;
    previous = at;
  }

  // The same in memory.
  const Solution again = solution_from_json(solution_to_json(s, r), s, "memory");
  EXPECT_EQ(again.trajectories[1].points()[1].t, 0.1);
}

TEST_F(JsonIo, SolutionEntriesMayComeInAnyOrderAndExtraFieldsAreIgnored) {
  const Scenario s = scenario_from_json(valid_scenario_json(), "memory");
  const json j = {{"cost", "not even a number"},
                  {"uavs",
                   {{{"id", "B"}, {"trajectory", {{0, 5, 1, 1.5}, {8, 5, 9, 1.5}}}, {"x-note", 1}},
                    {{"id", "A"}, {"trajectory", {{0, 1, 5, 1.5}, {4, 5, 5, 1.5}, {9, 9, 5, 1.5}}}}}}};
  const Solution sol = read_solution(write_text("sol.json", j.dump()), s);
  ASSERT_EQ(sol.trajectories.size(), 2u);
  EXPECT_EQ(sol.trajectories[0].size(), 3u);  // A, in scenario order
  EXPECT_EQ(sol.trajectories[0].end_time(), 9.0);
  EXPECT_EQ(sol.trajectories[1].end(), Vec3(5, 9, 1.5));
}

TEST_F(JsonIo, ConflictsAndCostToJson) {
  const Scenario s = scenario_from_json(valid_scenario_json(), "memory");
  const json c = conflicts_to_json(s, {Conflict{0, 1, 3.25, 4.5, 0.2}});
  EXPECT_EQ(c, json::parse(R"([{"a": "A", "b": "B", "t_begin": 3.25, "t_end": 4.5, "penetration": 0.2}])"));
  EXPECT_EQ(cost_to_json(CostBreakdown{1.5, 2.5, 3.5, 0.0}),
            json::parse(R"({"length": 1.5, "speed": 2.5, "eta": 3.5, "collision": 0.0})"));
}

// ------------------------------------------------- refused scenario files

TEST_F(JsonIo, RefusesMalformedJsonWithItsBytePosition) {
  // `{"name": "x",` is 13 bytes, the newline the 14th, ` "uavs": [` bytes
  // 15..24: the stray '}' is byte 25.
  const std::string message = scenario_refusal(std::string("{\"name\": \"x\",\n \"uavs\": [}"));
  expect_refusal(message, "malformed JSON at byte 25: parse error at line 2, column 11");
}

TEST_F(JsonIo, RefusesANumberTooLargeForADouble) {
  std::string text = valid_scenario_json().dump();
  text.replace(text.find("\"eta\":8.0"), 9, "\"eta\":1e999");
  expect_refusal(scenario_refusal(text), "malformed JSON: number overflow parsing '1e999'");
}

TEST_F(JsonIo, RefusesANonFiniteNumberGivenAsJsonValue) {
  json j = valid_scenario_json();
  j["uavs"][1]["speed_max"] = std::numeric_limits<double>::infinity();
  try {
    scenario_from_json(j, "generated");
    FAIL() << "accepted speed_max = inf";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "generated: uavs[1] (id \"B\"): speed_max: must be finite, got inf");
  }
}

TEST_F(JsonIo, RefusesATopLevelThatIsNotAnObject) {
  expect_refusal(scenario_refusal(std::string("[1, 2]")), "must be a JSON object, got array");
}

TEST_F(JsonIo, RefusesARepeatedKey) {
  std::string text = valid_scenario_json().dump();
  text.replace(text.find("\"eta\":8.0"), 9, "\"eta\":8.0,\"eta\":9.0");
  expect_refusal(scenario_refusal(text), "duplicate key \"eta\"");
}

TEST_F(JsonIo, RefusesAMissingUavField) {
  json j = valid_scenario_json();
  j["uavs"][1].erase("speed_max");
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): speed_max: required field is missing");
}

TEST_F(JsonIo, RefusesAMissingIdNamingTheUavByIndex) {
  json j = valid_scenario_json();
  j["uavs"][1].erase("id");
  expect_refusal(scenario_refusal(j), ": uavs[1]: id: required field is missing");
}

TEST_F(JsonIo, RefusesAMissingWorkspace) {
  json j = valid_scenario_json();
  j.erase("workspace");
  expect_refusal(scenario_refusal(j), ": workspace: required field is missing");
}

TEST_F(JsonIo, RefusesAWronglyTypedField) {
  json j = valid_scenario_json();
  j["uavs"][1]["eta"] = "8";
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): eta: must be a number, got string");
}

TEST_F(JsonIo, RefusesAWaypointWithTwoCoordinates) {
  json j = valid_scenario_json();
  j["uavs"][0]["waypoints"][1] = {9, 5};
  expect_refusal(scenario_refusal(j), "uavs[0] (id \"A\"): waypoints[1]: must be 3 numbers [x, y, z], got array of 2");
}

TEST_F(JsonIo, RefusesDuplicateIds) {
  json j = valid_scenario_json();
  j["uavs"][1]["id"] = "A";
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"A\"): id: duplicate of uavs[0]");
}

TEST_F(JsonIo, RefusesAScenarioWithoutUavs) {
  json j = valid_scenario_json();
  j["uavs"] = json::array();
  expect_refusal(scenario_refusal(j), ": uavs: must hold at least one UAV");
}

TEST_F(JsonIo, RefusesFewerThanTwoWaypoints) {
  json j = valid_scenario_json();
  j["uavs"][1]["waypoints"] = {{5, 1, 1.5}};
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): waypoints: must hold at least 2 waypoints, got 1");
}

TEST_F(JsonIo, RefusesANegativeSpeedMin) {
  json j = valid_scenario_json();
  j["uavs"][1]["speed_min"] = -1;
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): speed_min: must be > 0, got -1");
}

TEST_F(JsonIo, RefusesAZeroSpeedMin) {
  json j = valid_scenario_json();
  j["uavs"][1]["speed_min"] = 0;
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): speed_min: must be > 0, got 0");
}

TEST_F(JsonIo, RefusesSpeedMinAboveSpeedMax) {
  json j = valid_scenario_json();
  j["uavs"][1]["speed_min"] = 2.5;
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): speed_min: must be <= speed_max (2), got 2.5");
}

TEST_F(JsonIo, RefusesAnEtaNotAfterTheStartTime) {
  json j = valid_scenario_json();
  j["uavs"][1]["start_time"] = 8.0;
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): eta: must be > start_time (8), got 8");
}

TEST_F(JsonIo, RefusesAnEtaTooSoonToMeet) {
  json j = valid_scenario_json();
  j["uavs"][1]["eta"] = 2.0;  // 8 m in 2 s: 4 m/s > speed_max 2
  expect_refusal(scenario_refusal(j),
                 "uavs[1] (id \"B\"): eta: cannot be met: nominal speed 4 m/s (route 8 m in 2 s) is outside "
                 "[speed_min, speed_max] = [0.3, 2]");
}

TEST_F(JsonIo, RefusesAnEtaTooLateToMeet) {
  json j = valid_scenario_json();
  j["uavs"][0]["start_time"] = 2.0;
  j["uavs"][0]["eta"] = 42.0;  // 8 m in 40 s: 0.2 m/s < speed_min 0.3
  expect_refusal(scenario_refusal(j),
                 "uavs[0] (id \"A\"): eta: cannot be met: nominal speed 0.2 m/s (route 8 m in 40 s)");
}

TEST_F(JsonIo, AcceptsANominalSpeedExactlyOnItsBound) {
  json j = valid_scenario_json();
  j["uavs"][1]["eta"] = 4.0;  // 8 m in 4 s = 2 m/s = speed_max
  EXPECT_EQ(scenario_from_json(j, "memory").uavs[1].nominal_speed(), 2.0);
}

TEST_F(JsonIo, RefusesAnEnvelopeWithoutBoxes) {
  json j = valid_scenario_json();
  j["uavs"][1]["envelope"] = json::array();
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): envelope: must hold at least one box");
}

TEST_F(JsonIo, RefusesAnEmptyBox) {
  json j = valid_scenario_json();
  j["uavs"][1]["envelope"][1]["half_size"][2] = 0;
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): envelope[1].half_size[2]: must be >= 1e-06, got 0");
}

TEST_F(JsonIo, RefusesANegativeBox) {
  json j = valid_scenario_json();
  j["uavs"][0]["envelope"][0]["half_size"][0] = -0.5;
  expect_refusal(scenario_refusal(j), "uavs[0] (id \"A\"): envelope[0].half_size[0]: must be >= 1e-06, got -0.5");
}

TEST_F(JsonIo, RefusesAWaypointOutsideTheWorkspace) {
  json j = valid_scenario_json();
  j["uavs"][1]["waypoints"][1] = {5, 11, 1.5};
  expect_refusal(scenario_refusal(j),
                 "uavs[1] (id \"B\"): waypoints[1]: [5, 11, 1.5] is outside the workspace [0, 0, 0] to [10, 10, 3]");
}

TEST_F(JsonIo, RefusesAMisspeltFieldAnywhere) {
  json j = valid_scenario_json();
  j["uavs"][0]["start_tim"] = 5;
  expect_refusal(scenario_refusal(j), "uavs[0] (id \"A\"): start_tim: unknown field");
  j = valid_scenario_json();
  j["presense"] = "in_flight";
  expect_refusal(scenario_refusal(j), ": presense: unknown field");
  j = valid_scenario_json();
  j["workspace"]["maxx"] = {1, 1, 1};
  expect_refusal(scenario_refusal(j), ": workspace.maxx: unknown field");
  j = valid_scenario_json();
  j["uavs"][1]["envelope"][0]["centre"] = {0, 0, 0};
  expect_refusal(scenario_refusal(j), "uavs[1] (id \"B\"): envelope[0].centre: unknown field");
}

TEST_F(JsonIo, RefusesNumbersBeyondTheInputLimits) {
  json j = valid_scenario_json();
  j["uavs"][0]["envelope"].push_back({{"center", {0, 0, 1e16}}, {"half_size", {0.005, 0.005, 0.005}}});
  expect_refusal(scenario_refusal(j), "envelope[2].center[2]: must be in [-1000, 1000] (the input limits), got 1e+16");
  j = valid_scenario_json();
  j["uavs"][0]["start_time"] = -1e300;
  expect_refusal(scenario_refusal(j), "start_time: must be in [-1e+07, 1e+07]");
  j = valid_scenario_json();
  j["workspace"]["max"] = {1e308, 10, 3};
  expect_refusal(scenario_refusal(j), "workspace.max[0]: must be in [-1e+06, 1e+06]");
  j = valid_scenario_json();
  j["uavs"][0]["speed_max"] = 1e9;
  expect_refusal(scenario_refusal(j), "speed_max: must be <= 1000");
}

TEST_F(JsonIo, RefusesANulByteAndWhatFollowsIt) {
  const std::string text = valid_scenario_json().dump();
  const std::string file = write_text("nul.json", text + std::string(1, '\0') + "{\"uavs\": 7}");
  try {
    read_scenario(file);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a NUL byte"));
  }
}

TEST_F(JsonIo, RefusesAnUnknownPresence) {
  json j = valid_scenario_json();
  j["presence"] = "sometimes";
  expect_refusal(scenario_refusal(j), ": presence: must be \"always\" or \"in_flight\", got \"sometimes\"");
}

TEST_F(JsonIo, RefusesANegativeK) {
  json j = valid_scenario_json();
  j["cost"]["k"] = -0.5;
  expect_refusal(scenario_refusal(j), ": cost.k: must be in [0, 1e+06], got -0.5");
}

TEST_F(JsonIo, RefusesANegativeEtaWeight) {
  json j = valid_scenario_json();
  j["cost"]["eta_weight"] = -10;
  expect_refusal(scenario_refusal(j), ": cost.eta_weight: must be in [0, 1e+06], got -10");
}

TEST_F(JsonIo, RefusesAWorkspaceWithoutVolume) {
  json j = valid_scenario_json();
  j["workspace"]["min"][2] = 3;  // = max[2]
  expect_refusal(scenario_refusal(j), ": workspace.min[2]: must be < workspace.max[2] (3), got 3");
}

TEST_F(JsonIo, RefusesAFileThatCannotBeOpened) {
  const std::string missing = path("nowhere.json");
  try {
    read_scenario(missing);
    FAIL() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open: No such file or directory");
  }
}

// ------------------------------------------------- refused solution files

class JsonIoSolution : public JsonIo {
 protected:
  // The InputError message of reading `uavs` as the solution file bad.json.
  std::string solution_refusal(const json& uavs) {
    const Scenario s = scenario_from_json(valid_scenario_json(), "memory");
    const std::string file = write_text("bad.json", json{{"uavs", uavs}}.dump());
    try {
      read_solution(file, s);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "read_solution accepted: " << uavs.dump();
    return {};
  }

  static json entry(const std::string& id, json trajectory) { return {{"id", id}, {"trajectory", trajectory}}; }
  static json a_entry() { return entry("A", {{0, 1, 5, 1.5}, {8, 9, 5, 1.5}}); }
  static json b_entry() { return entry("B", {{0, 5, 1, 1.5}, {8, 5, 9, 1.5}}); }
};

TEST_F(JsonIoSolution, AcceptsTheValidBaseline) {
  const Scenario s = scenario_from_json(valid_scenario_json(), "memory");
  const std::string file = write_text("good.json", json{{"uavs", {a_entry(), b_entry()}}}.dump());
  EXPECT_EQ(read_solution(file, s).trajectories.size(), 2u);
}

TEST_F(JsonIoSolution, RefusesAScenarioUavMissingFromTheSolution) {
  expect_refusal(solution_refusal(json::array({a_entry()})), ": uavs: no trajectory for UAV \"B\" (scenario uavs[1])");
}

TEST_F(JsonIoSolution, RefusesAnUnknownId) {
  expect_refusal(solution_refusal({a_entry(), b_entry(), entry("C", {{0, 1, 1, 1}, {1, 2, 2, 2}})}),
                 ": uavs[2] (id \"C\"): id: no UAV of the scenario has this id");
}

TEST_F(JsonIoSolution, RefusesAUavGivenTwice) {
  expect_refusal(solution_refusal({a_entry(), b_entry(), a_entry()}), ": uavs[2] (id \"A\"): id: duplicate of uavs[0]");
}

TEST_F(JsonIoSolution, RefusesAPointOfThreeNumbers) {
  expect_refusal(solution_refusal({a_entry(), entry("B", {{0, 5, 1, 1.5}, {5, 9, 1.5}})}),
                 ": uavs[1] (id \"B\"): trajectory[1]: must be 4 numbers [t, x, y, z], got array of 3");
}

TEST_F(JsonIoSolution, RefusesAPointWithANonNumber) {
  expect_refusal(solution_refusal({a_entry(), entry("B", {{0, 5, 1, 1.5}, {8, "5", 9, 1.5}})}),
                 ": uavs[1] (id \"B\"): trajectory[1][1]: must be a number, got string");
}

TEST_F(JsonIoSolution, RefusesANonFinitePoint) {
  const Scenario s = scenario_from_json(valid_scenario_json(), "memory");
  const json j = {{"uavs", {a_entry(), entry("B", {{0, 5, 1, 1.5}, {8, 5, std::nan(""), 1.5}})}}};
  try {
    solution_from_json(j, s, "generated");
    FAIL() << "accepted a NaN coordinate";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "generated: uavs[1] (id \"B\"): trajectory[1][2]: must be finite, got nan");
  }
}

TEST_F(JsonIoSolution, RefusesASinglePointTrajectory) {
  expect_refusal(solution_refusal({a_entry(), entry("B", {{0, 5, 1, 1.5}})}),
                 ": uavs[1] (id \"B\"): trajectory: must hold at least 2 points, got 1");
}

TEST_F(JsonIoSolution, RefusesTimesNotStrictlyIncreasing) {
  expect_refusal(solution_refusal({entry("A", {{0, 1, 5, 1.5}, {4, 5, 5, 1.5}, {4, 9, 5, 1.5}}), b_entry()}),
                 ": uavs[0] (id \"A\"): trajectory[2][0]: time must be > the previous point's (4), got 4");
}

// ------------------------------------------------------- atomic writer

TEST_F(JsonIo, AtomicWriteReplacesAnExistingFileWhole) {
  const std::string file = write_text("out.json", std::string(10000, 'x') + "\n");
  write_file_atomically(file, "{}\n");
  EXPECT_EQ(read_text(file), "{}\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"out.json"});  // no temporary left
}

TEST_F(JsonIo, AtomicWriteIntoAMissingDirectoryThrowsAndCreatesNothing) {
  const std::string file = path("missing/out.json");
  try {
    write_file_atomically(file, "{}\n");
    FAIL() << "wrote into a missing directory";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file + ": cannot write: No such file or directory");
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(JsonIo, FailedRenameRemovesTheTemporary) {
  // The temporary is written, but renaming a file over a directory fails.
  fs::create_directories(path("taken"));
  try {
    write_file_atomically(path("taken"), "{}\n");
    FAIL() << "replaced a directory";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(path("taken") + ": cannot write: "));
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"taken"});
  EXPECT_TRUE(fs::is_directory(path("taken")));
}

TEST_F(JsonIo, FailedScenarioWriteKeepsTheOldFile) {
  const std::string file = write_text("keep.json", "old\n");
  Scenario s = round_trip_scenario();
  s.name = "\xff";  // not UTF-8: the JSON text cannot be produced
  EXPECT_ANY_THROW(write_scenario(file, s));
  EXPECT_EQ(read_text(file), "old\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.json"});
}

}  // namespace
}  // namespace deconflict
