// The benchmark suite: its instances are fixed (the same scenario bit for
// bit on every run, pinned so that a change to a generator is noticed and
// becomes a new suite version), graded by family and UAV count, and subsets
// are checked. Also the loops family it brings.
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/solution.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "core/lower_bound.hpp"
#include "generators/suite.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

namespace {

using namespace deconflict;
using ::testing::HasSubstr;

std::vector<SuiteInstance> small_instances() { return suite_instances("deconflict-v1", SuiteSubset{{}, {5, 6, 10}}); }

TEST(Suite, V1HasEveryFamilyAtEveryGradedCountThreeTimes) {
  const std::vector<SuiteInstance> all = suite_instances("deconflict-v1");
  std::map<std::pair<std::string, int>, int> cells;
  std::set<std::string> names;
  for (const SuiteInstance& i : all) {
    ++cells[{i.family, i.uavs}];
    EXPECT_TRUE(names.insert(i.name).second) << i.name;
    EXPECT_EQ(i.name, i.family + "-" + std::to_string(i.uavs) + "u-i" + std::to_string(i.index));
  }
  EXPECT_EQ(all.size(), 120u);
  for (const std::string f : {"random", "random-dense", "loops", "circle", "sphere", "crossing", "grid", "head-on"})
    for (const int n : {f == std::string("head-on") ? 6 : 5, 10, 20, 40, 80}) EXPECT_EQ((cells[{f, n}]), 3) << f << n;
}

// v2 is v1 unchanged, then the outdoor cells: the best-known costs of v1's
// instances stay attached to the same scenarios under the same names.
TEST(Suite, V2IsV1UnchangedThenUrbanAtOneAndTenThousandFlights) {
  const std::vector<SuiteInstance> v1 = suite_instances("deconflict-v1");
  const std::vector<SuiteInstance> v2 = suite_instances("deconflict-v2");
  ASSERT_EQ(v2.size(), v1.size() + 6);
  for (std::size_t i = 0; i < v1.size(); ++i) {
    EXPECT_EQ(v2[i].name, v1[i].name);
    EXPECT_EQ(v2[i].generator, v1[i].generator);
    EXPECT_EQ(v2[i].options, v1[i].options);
    EXPECT_EQ(v2[i].index, v1[i].index);
  }
  const std::vector<SuiteInstance> urban = suite_instances("deconflict-v2", SuiteSubset{{"urban"}, {}});
  ASSERT_EQ(urban.size(), 6u);
  EXPECT_EQ(urban.front().name, "urban-1000u-i0");
  EXPECT_EQ(urban.back().name, "urban-10000u-i2");
  const Scenario s = suite_scenario(urban.front());
  EXPECT_EQ(s.name, "urban-1000u-i0");
  EXPECT_EQ(s.size(), 1000);
  EXPECT_EQ(s.presence, Presence::in_flight);
  EXPECT_NE(scenario_to_json(s).dump(), scenario_to_json(suite_scenario(urban[1])).dump());
  EXPECT_THROW(suite_instances("deconflict-v1", SuiteSubset{{"urban"}, {}}), InputError);
}

TEST(Suite, InstancesAreTheSameFilesTwiceAndConflict) {
  for (const SuiteInstance& i : small_instances()) {
    const Scenario a = suite_scenario(i), b = suite_scenario(i);
    EXPECT_EQ(scenario_to_json(a).dump(), scenario_to_json(b).dump()) << i.name;
    EXPECT_EQ(a.name, i.name);
    EXPECT_EQ(a.size(), i.uavs);
    EXPECT_TRUE(ExactDetector().any_conflict(a, nominal_plan(a))) << i.name;
  }
}

// The sum of every small instance's route lengths, pinned: a change to any
// generator that moves a waypoint of the suite fails here, and must come as
// a new suite version (the best-known table belongs to these scenarios).
TEST(Suite, V1InstancesArePinned) {
  double sum = 0.0;
  double weighted = 0.0;
  int k = 0;
  for (const SuiteInstance& i : small_instances()) {
    const double bound = lower_bound(suite_scenario(i)).route_lengths;
    sum += bound;
    weighted += bound * ++k;
  }
  EXPECT_NEAR(sum, 4649.939141703639, 1e-6);
  EXPECT_NEAR(weighted, 120122.27986139093, 1e-6);
}

TEST(Suite, CellsOfAStructuredFamilyDiffer) {
  const auto cell = suite_instances("deconflict-v1", SuiteSubset{{"circle"}, {10}});
  ASSERT_EQ(cell.size(), 3u);
  EXPECT_NE(scenario_to_json(suite_scenario(cell[0])).dump(), scenario_to_json(suite_scenario(cell[1])).dump());
  EXPECT_NE(lower_bound(suite_scenario(cell[0])).route_lengths, lower_bound(suite_scenario(cell[2])).route_lengths);
}

TEST(Suite, SubsetsAreCheckedAgainstTheSuite) {
  const auto loops = suite_instances("deconflict-v1", SuiteSubset{{"loops", "grid"}, {20}});
  ASSERT_EQ(loops.size(), 6u);
  EXPECT_EQ(loops.front().name, "loops-20u-i0");
  auto refusal = [](const std::string& suite, const SuiteSubset& s) {
    try {
      suite_instances(suite, s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_THAT(refusal("deconflict-v0", {}), HasSubstr("unknown suite 'deconflict-v0' (known: deconflict-v1, deconflict-v2)"));
  EXPECT_THAT(refusal("deconflict-v1", {{"spiral"}, {}}), HasSubstr("no family 'spiral'"));
  EXPECT_THAT(refusal("deconflict-v1", {{"head-on"}, {5}}), HasSubstr("no instance with 5 UAVs"));
}

TEST(Suite, RouteLengthBoundIsTheSumOfRouteLengths) {
  Scenario s = suite_scenario(suite_instances("deconflict-v1", SuiteSubset{{"head-on"}, {6}}).front());
  double sum = 0.0;
  for (const UavSpec& u : s.uavs) sum += (u.waypoints.back() - u.waypoints.front()).norm();
  EXPECT_NEAR(lower_bound(s).route_lengths, sum, 1e-9);
}

TEST(LoopsFamily, ClosedCircuitsOfFifteenOrNineteenWaypointsOnSharedLanesFromAPad) {
  const FamilyOptions o = family_options("loops", {{"uavs", 10}, {"size", 15}, {"seed", 3}});
  const Scenario s = generate_scenario("loops", o, 0);
  ASSERT_EQ(s.size(), 10);
  for (const UavSpec& u : s.uavs) {
    EXPECT_TRUE(u.waypoints.size() == 15 || u.waypoints.size() == 19) << u.id << " " << u.waypoints.size();
    EXPECT_EQ(u.waypoints.front(), u.waypoints.back()) << u.id;
    EXPECT_NEAR(u.waypoints.front().z(), 0.4, 1e-12) << u.id;  // the pad: the envelope reaches 0.4 m down
    EXPECT_GE(u.waypoints[1].z(), o.altitude_min) << u.id;
    EXPECT_GE(u.nominal_speed(), o.nominal_speed_min - 1e-12);
    EXPECT_LE(u.nominal_speed(), o.nominal_speed_max + 1e-12);
    EXPECT_EQ(u.waypoints[1].x(), u.waypoints[0].x());  // straight up from the pad
    EXPECT_EQ(u.waypoints[1].y(), u.waypoints[0].y());
    for (std::size_t k = 1; k + 2 < u.waypoints.size(); ++k) {  // along one lane: x or y kept
      const Vec3 d = u.waypoints[k + 1] - u.waypoints[k];
      EXPECT_TRUE(d.x() == 0.0 || d.y() == 0.0) << u.id << " leg " << k;
      EXPECT_EQ(d.z(), 0.0);
    }
  }
  EXPECT_TRUE(ExactDetector().any_conflict(s, nominal_plan(s)));
  EXPECT_EQ(scenario_to_json(s).dump(), scenario_to_json(generate_scenario("loops", o, 0)).dump());
  EXPECT_NE(scenario_to_json(s).dump(), scenario_to_json(generate_scenario("loops", o, 1)).dump());
}

TEST(LoopsFamily, RefusesASquareWithoutTwoLanes) {
  EXPECT_THROW(generate_scenario("loops", family_options("loops", {{"size", 3}}), 0), InputError);
}

}  // namespace
