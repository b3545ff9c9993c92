// The `urban` family: determinism, the shape of every flight (climb, cruise
// in the band, descent, on the ground at both ends), the departure window,
// the pads' headway, conflicts in its nominal plan and the refusals of
// requests it cannot meet.
#include "generators/families.hpp"

#include "core/json_io.hpp"
#include "core/solution.hpp"
#include "detectors/exact.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

namespace deconflict {
namespace {

using ::testing::HasSubstr;
using test::input_error;

FamilyOptions urban(std::map<std::string, double> values) { return family_options("urban", values); }

Scenario urban_scenario(int uavs, int index = 0, std::map<std::string, double> values = {}) {
  values["uavs"] = uavs;
  return generate_scenario("urban", urban(values), index);
}

TEST(Urban, SameOptionsAndIndexGiveTheSameScenarioBitForBit) {
  const Scenario a = urban_scenario(300, 2);
  const Scenario b = urban_scenario(300, 2);
  EXPECT_EQ(scenario_to_json(a).dump(), scenario_to_json(b).dump());
  EXPECT_NE(scenario_to_json(a).dump(), scenario_to_json(urban_scenario(300, 3)).dump());
  EXPECT_NE(scenario_to_json(a).dump(), scenario_to_json(urban_scenario(300, 2, {{"seed", 2}})).dump());
}

// The stream is ours (generators/random_stream.hpp), so these hold on every
// platform; a change here is a new suite version, not a fix.
TEST(Urban, PinnedInstance) {
  const Scenario s = urban_scenario(50, 0);
  ASSERT_EQ(s.size(), 50);
  EXPECT_EQ(s.name, "urban-50u-s1-000");
  EXPECT_EQ(scenario_to_json(s)["uavs"][0].dump(),
            R"({"envelope":[{"center":[0.0,0.0,0.0],"half_size":[25.0,25.0,7.5]}],"eta":320.0634821219321,)"
            R"("id":"F0","speed_max":25.0,"speed_min":5.0,"start_time":9.339845827399351,"waypoints":)"
            R"([[8825.100985356756,14899.31693499205,7.5],[9005.952064562975,15022.753529597747,62.2401279558158],)"
            R"([11722.307346286641,16876.75211886154,62.2401279558158],[11903.15842549286,17000.188713467236,7.5]]})");
}

TEST(Urban, FlightsClimbCruiseInTheBandAndDescendToTheGround) {
  const FamilyOptions o = urban({});
  const Scenario s = urban_scenario(500);
  EXPECT_EQ(s.presence, Presence::in_flight);
  EXPECT_EQ(s.workspace.max, Vec3(o.size, o.size, o.ceiling));
  const double ground = 0.5 * o.vertical_separation;
  for (const UavSpec& u : s.uavs) {
    ASSERT_EQ(u.waypoints.size(), 4u) << u.id;
    EXPECT_DOUBLE_EQ(u.waypoints[0].z(), ground) << u.id;
    EXPECT_DOUBLE_EQ(u.waypoints[3].z(), ground) << u.id;
    const double level = u.waypoints[1].z();
    EXPECT_EQ(level, u.waypoints[2].z()) << u.id;
    EXPECT_GE(level, o.cruise_min);
    EXPECT_LE(level, o.cruise_max);
    const double climb = (u.waypoints[1] - u.waypoints[0]).head<2>().norm();
    const double descent = (u.waypoints[3] - u.waypoints[2]).head<2>().norm();
    EXPECT_NEAR((level - ground) / climb, o.climb_slope, 1e-9) << u.id;
    EXPECT_NEAR((level - ground) / descent, o.climb_slope, 1e-9) << u.id;
    // Straight along the ground: the cruise continues the climb's heading.
    const Vec3 d0 = (u.waypoints[1] - u.waypoints[0]).normalized();
    const Vec3 d1 = (u.waypoints[2] - u.waypoints[1]).normalized();
    EXPECT_NEAR(d0.x() * d1.y() - d0.y() * d1.x(), 0.0, 1e-9) << u.id;
    EXPECT_GT(d0.head<2>().dot(d1.head<2>()), 0.0) << u.id;
    const double trip = (u.waypoints[3] - u.waypoints[0]).head<2>().norm();
    EXPECT_GE(trip, 0.5 * o.trip_min) << u.id;  // pads lie a little off their hub's centre
    EXPECT_GE(u.nominal_speed(), o.cruise_speed_min * (1 - 1e-12));
    EXPECT_LE(u.nominal_speed(), o.cruise_speed_max * (1 + 1e-12));
    EXPECT_EQ(u.speed_min, o.speed_min);
    EXPECT_EQ(u.speed_max, o.speed_max);
    EXPECT_EQ(u.envelope.bounds().half_size, Vec3(0.5 * o.separation, 0.5 * o.separation, ground));
    for (const Vec3& p : u.waypoints) {
      EXPECT_TRUE(s.workspace.contains(p + u.envelope.bounds().hi())) << u.id;
      EXPECT_TRUE(s.workspace.contains(p + u.envelope.bounds().lo())) << u.id;
    }
  }
}

TEST(Urban, LayersPutEachHeadingSectorOnItsOwnLevel) {
  const Scenario s = urban_scenario(400, 0, {{"layers", 4}});
  const double levels[] = {45.0, 65.0, 85.0, 105.0};
  int used[4] = {0, 0, 0, 0};
  for (const UavSpec& u : s.uavs) {
    const Vec3 d = u.waypoints[3] - u.waypoints[0];
    const double turn = std::atan2(d.y(), d.x()) < 0 ? std::atan2(d.y(), d.x()) + 2 * std::numbers::pi : std::atan2(d.y(), d.x());
    const int sector = static_cast<int>(turn / (std::numbers::pi / 2));
    EXPECT_NEAR(u.waypoints[1].z(), levels[sector], 1e-9) << u.id;
    ++used[sector];
  }
  for (const int n : used) EXPECT_GT(n, 50);
}

TEST(Urban, DeparturesAreOrderedAndSpreadOverTheWindow) {
  const Scenario s = urban_scenario(2000, 0, {{"window", 7200}});
  int first_half = 0;
  for (int i = 0; i < s.size(); ++i) {
    const double t = s.uavs[static_cast<std::size_t>(i)].start_time;
    EXPECT_EQ(s.uavs[static_cast<std::size_t>(i)].id, std::string("F").append(std::to_string(i)));
    EXPECT_GE(t, 0.0);
    EXPECT_LT(t, 7200.0);
    if (i > 0) {
      EXPECT_GE(t, s.uavs[static_cast<std::size_t>(i - 1)].start_time);
    }
    first_half += t < 3600.0;
  }
  // Uniform: 1000 expected, sd 22.
  EXPECT_NEAR(first_half, 1000, 120);
}

// Written apart from the generator: no two ground events (a departure at its
// start time, an arrival at its ETA) of different flights within the headway
// where their envelopes overlap, checked over every pair.
TEST(Urban, NoTwoFlightsUseOnePlaceWithinTheHeadway) {
  const Scenario s = urban_scenario(1500, 0, {{"hubs", 2}, {"hub_share", 0.9}, {"window", 600}});
  const FamilyOptions o = urban({});
  struct Event {
    Vec3 p;
    double t;
    std::size_t flight;
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    events.push_back({s.uavs[i].waypoints.front(), s.uavs[i].start_time, i});
    events.push_back({s.uavs[i].waypoints.back(), s.uavs[i].eta, i});
  }
  int shared_hub_places = 0;
  for (std::size_t a = 0; a < events.size(); ++a)
    for (std::size_t b = a + 1; b < events.size(); ++b) {
      if (events[a].flight == events[b].flight) continue;
      const Vec3 gap = (events[a].p - events[b].p).cwiseAbs();
      const bool overlap = gap.x() < o.separation && gap.y() < o.separation;
      if (!overlap) continue;
      shared_hub_places += gap.norm() == 0.0;
      EXPECT_GE(std::abs(events[a].t - events[b].t), o.headway)
          << s.uavs[events[a].flight].id << " and " << s.uavs[events[b].flight].id;
    }
  // Two hubs at 2.5 flights a second: the pads are used again and again.
  EXPECT_GT(shared_hub_places, 1000);
}

TEST(Urban, HubShareDecidesWhereFlightsStart) {
  const auto at_pads = [](const Scenario& s) {
    // Pads are shared, customers' points (almost surely) not.
    std::map<std::pair<double, double>, int> uses;
    for (const UavSpec& u : s.uavs) ++uses[{u.waypoints.front().x(), u.waypoints.front().y()}];
    int shared = 0;
    for (const auto& [place, n] : uses) shared += n > 1 ? n : 0;
    return shared;
  };
  EXPECT_EQ(at_pads(urban_scenario(400, 0, {{"hub_share", 0.0}})), 0);
  EXPECT_GT(at_pads(urban_scenario(400, 0, {{"hub_share", 1.0}, {"window", 3600}})), 300);
}

TEST(Urban, AnHourOfAThousandFlightsHasConflictsInItsNominalPlan) {
  const Scenario s = urban_scenario(1000);
  EXPECT_TRUE(ExactDetector{}.any_conflict(s, nominal_plan(s)));
}

TEST(Urban, RefusesRequestsItCannotMeet) {
  EXPECT_THAT(input_error("urban", urban({{"trip_min", 5000}, {"trip_max", 4000}})),
              HasSubstr("trip_min is above trip_max"));
  EXPECT_THAT(input_error("urban", urban({{"cruise_max", 115}})), HasSubstr("cruise band"));
  EXPECT_THAT(input_error("urban", urban({{"cruise_speed_max", 30}})), HasSubstr("within the speed bounds"));
  EXPECT_THAT(input_error("urban", urban({{"trip_min", 500}})), HasSubstr("shorter than a climb and a descent"));
  EXPECT_THAT(input_error("urban", urban({{"hubs", 40}, {"size", 5000}})), HasSubstr("cannot place 40 hubs"));
  // A day's traffic through one hub with pads that may not be reused for an hour.
  EXPECT_THAT(input_error("urban", urban({{"uavs", 3000}, {"hubs", 2}, {"hub_share", 1}, {"size", 3000}, {"headway", 3600}})),
              HasSubstr("needs more pads than its area holds"));
  EXPECT_THROW(family_options("urban", {{"hub_share", 1.5}}), InputError);
}

}  // namespace
}  // namespace deconflict
