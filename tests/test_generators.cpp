// Scenario families: determinism, the geometry each family promises, the
// conflicts each one is built to have (checked with ExactDetector), and the
// refusals of requests that cannot be met.
#include "generators/families.hpp"
#include "generators/random_stream.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/solution.hpp"
#include "detectors/exact.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace deconflict {
namespace {

using test::input_error;
using Pair = std::pair<int, int>;

std::set<Pair> conflicting_pairs(const Scenario& scenario) {
  std::set<Pair> pairs;
  for (const Conflict& c : ExactDetector{}.report(scenario, nominal_plan(scenario))) pairs.insert({c.a, c.b});
  return pairs;
}

bool has_conflict(const Scenario& scenario) { return ExactDetector{}.any_conflict(scenario, nominal_plan(scenario)); }

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Written apart from the generators' own test: each box, grown by margin/2,
// as an interval per axis; envelopes touch when some pair of boxes overlaps
// on all three axes.
bool envelopes_touch(const Vec3& p, const Vec3& q, const Envelope& envelope, double margin) {
  for (const Box& a : envelope.boxes()) {
    for (const Box& b : envelope.boxes()) {
      bool overlap = true;
      for (int k = 0; k < 3; ++k) {
        const double a_lo = p[k] + a.center[k] - a.half_size[k] - margin / 2;
        const double a_hi = p[k] + a.center[k] + a.half_size[k] + margin / 2;
        const double b_lo = q[k] + b.center[k] - b.half_size[k] - margin / 2;
        const double b_hi = q[k] + b.center[k] + b.half_size[k] + margin / 2;
        overlap = overlap && a_lo < b_hi && b_lo < a_hi;
      }
      if (overlap) return true;
    }
  }
  return false;
}

// docs/FORMATS.md validity, plus what every family promises: two waypoints, leaving
// at 0, bounds 0.3-2 m/s, the envelope inside the workspace at both ends.
void expect_valid(const Scenario& s, double size) {
  ASSERT_GT(s.size(), 0);
  const bool loops = s.name.rfind("loops", 0) == 0;  // closed circuits
  EXPECT_EQ(s.presence, Presence::always);
  EXPECT_EQ(s.workspace.min, Vec3(0, 0, 0));
  EXPECT_EQ(s.workspace.max, Vec3(size, size, 3));
  for (int i = 0; i < s.size(); ++i) {
    const UavSpec& u = s.uavs[static_cast<std::size_t>(i)];
    EXPECT_EQ(u.id, "UAV" + std::to_string(i));
    if (loops) {
      ASSERT_GE(u.waypoints.size(), 15u) << u.id;
      EXPECT_EQ(u.waypoints.front(), u.waypoints.back()) << u.id;
    } else {
      ASSERT_EQ(u.waypoints.size(), 2u) << u.id;
    }
    EXPECT_EQ(u.start_time, 0.0) << u.id;
    EXPECT_GT(u.eta, u.start_time) << u.id;
    EXPECT_EQ(u.speed_min, 0.3) << u.id;
    EXPECT_EQ(u.speed_max, 2.0) << u.id;
    EXPECT_GE(u.nominal_speed(), u.speed_min - 1e-12) << u.id;
    EXPECT_LE(u.nominal_speed(), u.speed_max + 1e-12) << u.id;
    ASSERT_FALSE(u.envelope.empty()) << u.id;
    for (const Vec3& p : u.waypoints) {
      EXPECT_TRUE(s.workspace.contains(p)) << u.id;
      EXPECT_TRUE(s.workspace.contains(p + u.envelope.bounds().lo(), 1e-12)) << u.id;
      EXPECT_TRUE(s.workspace.contains(p + u.envelope.bounds().hi(), 1e-12)) << u.id;
    }
  }
}

void expect_identical(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.workspace.min, b.workspace.min);
  EXPECT_EQ(a.workspace.max, b.workspace.max);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.uavs.size(); ++i) {
    const UavSpec& u = a.uavs[i];
    const UavSpec& v = b.uavs[i];
    EXPECT_EQ(u.id, v.id);
    EXPECT_EQ(bits(u.start_time), bits(v.start_time));
    EXPECT_EQ(bits(u.eta), bits(v.eta)) << u.id;
    EXPECT_EQ(bits(u.speed_min), bits(v.speed_min));
    EXPECT_EQ(bits(u.speed_max), bits(v.speed_max));
    ASSERT_EQ(u.waypoints.size(), v.waypoints.size());
    for (std::size_t w = 0; w < u.waypoints.size(); ++w)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(u.waypoints[w][k]), bits(v.waypoints[w][k])) << u.id;
  }
}

bool same_waypoints(const Scenario& a, const Scenario& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.uavs.size(); ++i)
    if (a.uavs[i].waypoints != b.uavs[i].waypoints) return false;
  return true;
}

// Sides of the inner square [0.5, S-0.5]^2 a point lies on (0 south, 1 east,
// 2 north, 3 west); a corner lies on two. The quadrotor is 0.5 m from its
// centre to its side, so that square keeps the envelope inside the workspace.
std::set<int> sides_of(const Vec3& p, double size) {
  std::set<int> sides;
  if (p.y() == 0.5) sides.insert(0);
  if (p.x() == size - 0.5) sides.insert(1);
  if (p.y() == size - 0.5) sides.insert(2);
  if (p.x() == 0.5) sides.insert(3);
  return sides;
}

// Every start and goal clear of every other UAV's start and goal.
void expect_ends_clear(const Scenario& s, double margin) {
  for (std::size_t i = 0; i < s.uavs.size(); ++i)
    for (std::size_t j = i + 1; j < s.uavs.size(); ++j)
      for (const Vec3& p : {s.uavs[i].waypoints.front(), s.uavs[i].waypoints.back()})
        for (const Vec3& q : {s.uavs[j].waypoints.front(), s.uavs[j].waypoints.back()})
          EXPECT_FALSE(envelopes_touch(p, q, s.uavs[i].envelope, margin))
              << s.name << ": " << s.uavs[i].id << " and " << s.uavs[j].id;
}

FamilyOptions random_options(int uavs, double size, long long seed) {
  FamilyOptions o = family_options("random");
  o.uavs = uavs;
  o.size = size;
  o.seed = seed;
  return o;
}

TEST(Generators, SameOptionsAndIndexGiveTheSameScenarioBitForBit) {
  for (const ComponentInfo& family : family_catalog()) {
    const FamilyOptions options = family_options(family.name);
    const Scenario a = generate_scenario(family.name, options, 3);
    const Scenario b = generate_scenario(family.name, options, 3);
    expect_identical(a, b);
    EXPECT_EQ(scenario_to_json(a).dump(), scenario_to_json(b).dump()) << family.name;
  }
  // A later index drawn first does not disturb an earlier one: streams are
  // per (seed, index), not one stream consumed in order.
  const FamilyOptions options = random_options(5, 10, 1);
  const Scenario later = generate_scenario("random", options, 9);
  const Scenario first = generate_scenario("random", options, 2);
  expect_identical(first, generate_scenario("random", options, 2));
  expect_identical(later, generate_scenario("random", options, 9));
}

TEST(Generators, RandomStreamIsSplitMix64WithAFixedMappingToDoubles) {
  // First outputs of Vigna's reference splitmix64.c from state 0.
  RandomStream reference(0);
  EXPECT_EQ(reference.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(reference.next(), 0x6e789e6aa1b965f4ULL);
  // uniform01 is the top 53 bits as a fraction: 0xe220a8397b1dcdaf >> 11
  // over 2^53, about 0xe2 / 0x100 = 0.883.
  RandomStream mapped(0);
  const double u = mapped.uniform01();
  EXPECT_EQ(u, static_cast<double>(0xe220a8397b1dcdafULL >> 11) / 9007199254740992.0);
  EXPECT_NEAR(u, 0.8833, 1e-4);
  RandomStream dice(7);
  std::set<int> faces;
  for (int i = 0; i < 200; ++i) faces.insert(dice.below(3));
  EXPECT_EQ(faces, (std::set<int>{0, 1, 2}));
}

TEST(Generators, RandomScenarioIsPinnedAcrossBuilds) {
  // A change to the stream, its mapping or the order of draws changes every
  // batch ever generated; this pins random-5u-s1-000's first UAV (north side
  // to west side) so such a change cannot pass unnoticed.
  const UavSpec u = generate_scenario("random", family_options("random"), 0).uavs[0];
  EXPECT_EQ(u.waypoints[0], Vec3(0x1.4b7346746d2c3p+2, 0x1.3p+3, 0x1.230760766a39cp+1));
  EXPECT_EQ(u.waypoints[1], Vec3(0x1p-1, 0x1.46ed602615219p-1, 0x1.0425d92c52a87p+1));
  EXPECT_EQ(u.eta, 0x1.14f5028f055b4p+3);
}

TEST(Generators, SeedsAndIndicesGiveDifferentRandomScenarios) {
  const Scenario a = generate_scenario("random", random_options(5, 10, 1), 0);
  EXPECT_FALSE(same_waypoints(a, generate_scenario("random", random_options(5, 10, 2), 0)));
  EXPECT_FALSE(same_waypoints(a, generate_scenario("random", random_options(5, 10, 1), 1)));
}

TEST(Generators, NamesCarryFamilyUavsSeedAndIndex) {
  EXPECT_EQ(generate_scenario("random", random_options(5, 10, 1), 7).name, "random-5u-s1-007");
  EXPECT_EQ(generate_scenario("circle", family_options("circle"), 12).name, "circle-8u-s1-012");
}

TEST(Generators, RandomScenariosFollowThePaperAndAlwaysConflict) {
  for (int index = 0; index < 50; ++index) {
    const int uavs = 2 + index % 4;  // 2, 3, 4, 5 UAVs
    const Scenario s = generate_scenario("random", random_options(uavs, 10, 1), index);
    ASSERT_EQ(s.size(), uavs);
    expect_valid(s, 10);
    for (const UavSpec& u : s.uavs) {
      const std::set<int> from = sides_of(u.waypoints.front(), 10);
      const std::set<int> to = sides_of(u.waypoints.back(), 10);
      EXPECT_FALSE(from.empty()) << s.name << " " << u.id << " starts off the sides";
      EXPECT_FALSE(to.empty()) << s.name << " " << u.id << " ends off the sides";
      std::set<int> both = from;
      both.insert(to.begin(), to.end());
      EXPECT_GE(both.size(), 2u) << s.name << " " << u.id << " starts and ends on one side";
      for (const Vec3& p : u.waypoints) {
        EXPECT_GE(p.z(), 0.5);
        EXPECT_LE(p.z(), 2.5);
      }
      // eta = length / v with v drawn from [0.5, 1.5): the nominal speed
      // gives v back up to rounding.
      EXPECT_GE(u.nominal_speed(), 0.5 - 1e-12) << s.name << " " << u.id;
      EXPECT_LE(u.nominal_speed(), 1.5 + 1e-12) << s.name << " " << u.id;
    }
    expect_ends_clear(s, 0.1);
    EXPECT_TRUE(has_conflict(s)) << s.name;
  }
}

TEST(Generators, CrowdedRandomScenariosKeepEveryStartAndGoalClear) {
  // 40 UAVs put 80 ends on 36 m of sides: ends often share a stretch of side
  // and must then be apart in height (0.45 m between an arm and an airframe).
  for (int index = 0; index < 3; ++index) {
    const Scenario s = generate_scenario("random", random_options(40, 10, 5), index);
    expect_valid(s, 10);
    expect_ends_clear(s, 0.1);
  }
  FamilyOptions wide = random_options(20, 10, 5);
  wide.margin = 0.4;
  expect_ends_clear(generate_scenario("random", wide, 0), 0.4);
}

TEST(Generators, RandomSpeedRangeIsHonoured) {
  FamilyOptions options = random_options(5, 10, 3);
  options.nominal_speed_min = 1.9;
  options.nominal_speed_max = 2.0;
  for (int index = 0; index < 5; ++index)
    for (const UavSpec& u : generate_scenario("random", options, index).uavs) {
      EXPECT_GE(u.nominal_speed(), 1.9 - 1e-12);
      EXPECT_LE(u.nominal_speed(), 2.0 + 1e-12);
    }
}

TEST(Generators, TwoHundredRandomUavsOnA120mSquare) {
  const Scenario s = generate_scenario("random", random_options(200, 120, 1), 0);
  ASSERT_EQ(s.size(), 200);
  expect_valid(s, 120);
  expect_ends_clear(s, 0.1);
  EXPECT_TRUE(has_conflict(s));
}

TEST(Generators, CircleOfEightConflictsInAll28Pairs) {
  const Scenario s = generate_scenario("circle", family_options("circle"), 0);
  ASSERT_EQ(s.size(), 8);
  expect_valid(s, 10);
  // Radius 4.5 m about (5, 5): UAV0 flies (9.5, 5) -> (0.5, 5), 9 m at 1 m/s.
  EXPECT_NEAR(s.uavs[0].waypoints.front().x(), 9.5, 1e-12);
  EXPECT_NEAR(s.uavs[0].waypoints.back().x(), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.uavs[0].eta, 9.0);
  EXPECT_EQ(conflicting_pairs(s).size(), 28u);  // 8 * 7 / 2
}

TEST(Generators, HeadOnConflictsOnlyBetweenPartners) {
  FamilyOptions options = family_options("head-on");
  options.uavs = 6;
  const Scenario s = generate_scenario("head-on", options, 0);
  expect_valid(s, 10);
  // Three lanes spread over y in [0.5, 9.5]: 0.5, 5, 9.5.
  EXPECT_EQ(s.uavs[0].waypoints.front(), Vec3(0.5, 0.5, 1.5));
  EXPECT_EQ(s.uavs[3].waypoints.front(), Vec3(9.5, 5.0, 1.5));
  EXPECT_EQ(s.uavs[5].waypoints.back(), Vec3(0.5, 9.5, 1.5));
  EXPECT_EQ(conflicting_pairs(s), (std::set<Pair>{{0, 1}, {2, 3}, {4, 5}}));

  // Ten pairs need lanes 1.1 m apart (1 m envelope + 0.1 m margin): 9.9 m of
  // lanes plus the 1 m envelope fit on 11 m.
  options.uavs = 20;
  options.size = 11;
  const Scenario packed = generate_scenario("head-on", options, 0);
  std::set<Pair> partners;
  for (int k = 0; k < 10; ++k) partners.insert({2 * k, 2 * k + 1});
  EXPECT_EQ(conflicting_pairs(packed), partners);
}

TEST(Generators, CrossingRoutesAllMeetAtTheCentreTogether) {
  FamilyOptions options = family_options("crossing");
  options.uavs = 5;
  const Scenario s = generate_scenario("crossing", options, 0);
  expect_valid(s, 10);
  const Solution plan = nominal_plan(s);
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.uavs[i].eta, s.uavs[0].eta);
    const Vec3 middle = plan.trajectories[i].position_at(0.5 * s.uavs[i].eta);
    EXPECT_NEAR((middle - Vec3(5, 5, 1.5)).norm(), 0.0, 1e-9) << s.uavs[i].id;
  }
  // UAV0 heads east along y = 5 (4.5 m each side of the centre) at the base
  // speed 1 m/s, so all meet at t = 4.5 s and arrive at 9 s.
  EXPECT_DOUBLE_EQ(s.uavs[0].eta, 9.0);
  EXPECT_EQ(conflicting_pairs(s).size(), 10u);  // 5 * 4 / 2
}

TEST(Generators, GridConflictsAtTheCrossingsTheTrainsShare) {
  const Scenario s = generate_scenario("grid", family_options("grid"), 0);
  ASSERT_EQ(s.size(), 16);
  expect_valid(s, 20);
  // 16 UAVs: 4 lanes each way, trains of 2. Eastward (lane k, place p) meets
  // northward (lane j, place q) exactly when j - k = p - q:
  // p = q: 4 + 4 pairs; p - q = 1: j = k + 1, 3 pairs; p - q = -1: 3 pairs.
  const std::set<Pair> pairs = conflicting_pairs(s);
  EXPECT_EQ(pairs.size(), 14u);
  for (const auto& [a, b] : pairs) {
    const bool a_east = s.uavs[static_cast<std::size_t>(a)].waypoints.back().x() >
                        s.uavs[static_cast<std::size_t>(a)].waypoints.front().x();
    const bool b_east = s.uavs[static_cast<std::size_t>(b)].waypoints.back().x() >
                        s.uavs[static_cast<std::size_t>(b)].waypoints.front().x();
    EXPECT_NE(a_east, b_east) << a << " and " << b << " fly the same way";
  }
  // 36 UAVs: 6 lanes each way, trains of 3. For d = p - q the (p, q) pairs
  // number 3 - |d| and the (j, k) crossings 6 - |d|:
  // d = 0: 3 * 6 = 18; d = +-1: 2 * (2 * 5) = 20; d = +-2: 2 * (1 * 4) = 8.
  FamilyOptions larger = family_options("grid");
  larger.uavs = 36;
  larger.size = 30;
  EXPECT_EQ(conflicting_pairs(generate_scenario("grid", larger, 0)).size(), 46u);
}

TEST(Generators, EveryFamilyDefaultIsValidAndConflicts) {
  for (const ComponentInfo& family : family_catalog()) {
    if (family.name == "urban") continue;  // outdoor, not the square of 3 m: tests/test_urban.cpp
    const FamilyOptions options = family_options(family.name);
    const Scenario s = generate_scenario(family.name, options, 0);
    expect_valid(s, options.size);
    EXPECT_TRUE(has_conflict(s)) << family.name;
    // The scenario reader's own docs/FORMATS.md checks accept what we write.
    EXPECT_NO_THROW(scenario_from_json(scenario_to_json(s), family.name)) << family.name;
  }
}

TEST(Generators, CatalogListsFamiliesWithTheirParameters) {
  std::vector<std::string> names;
  for (const ComponentInfo& family : family_catalog()) {
    names.push_back(family.name);
    EXPECT_FALSE(family.doc.empty());
    ASSERT_GE(family.params.size(), 3u);
    EXPECT_EQ(family.params[0].name, "uavs");
    EXPECT_EQ(family.params[1].name, "size");
    EXPECT_EQ(family.params[2].name, "seed");
    for (const ParamSpec& p : family.params) {
      EXPECT_LE(p.min, p.default_value) << family.name << "." << p.name;
      EXPECT_LE(p.default_value, p.max) << family.name << "." << p.name;
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"random", "circle", "head-on", "crossing", "grid", "sphere", "loops", "urban"}));
  const ComponentInfo random = family_catalog().front();
  EXPECT_EQ(random.params[0].default_value, 5);
  EXPECT_EQ(random.params[1].default_value, 10);
  EXPECT_EQ(random.params[3].name, "nominal_speed_min");
  EXPECT_EQ(random.params[3].default_value, 0.5);
  EXPECT_EQ(random.params[4].default_value, 1.5);
}

TEST(Generators, FamilyOptionsApplyDefaultsAndCheckValues) {
  EXPECT_EQ(family_options("circle").uavs, 8);
  EXPECT_EQ(family_options("grid").size, 20);
  const FamilyOptions set = family_options("random", {{"uavs", 3}, {"seed", 42}, {"nominal_speed_max", 1.0}});
  EXPECT_EQ(set.uavs, 3);
  EXPECT_EQ(set.seed, 42);
  EXPECT_EQ(set.nominal_speed_max, 1.0);
  EXPECT_THROW(family_options("random", {{"speed", 1.0}}), InputError);  // circle's knob, not random's
  EXPECT_THROW(family_options("random", {{"uavs", 2.5}}), InputError);
  EXPECT_THROW(family_options("random", {{"nominal_speed_max", 2.5}}), InputError);
  EXPECT_THROW(family_options("nope"), InputError);
}

TEST(Generators, RefusesUnknownFamiliesAndImpossibleOptions) {
  const std::string unknown = input_error("spiral", FamilyOptions{});
  EXPECT_NE(unknown.find("unknown family 'spiral'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("random, circle, head-on, crossing, grid"), std::string::npos) << unknown;

  FamilyOptions odd = family_options("head-on");
  odd.uavs = 5;
  EXPECT_NE(input_error("head-on", odd).find("even"), std::string::npos);

  // 400 ends cannot fit on the 36 m of a 10 m square's sides.
  const std::string crowded = input_error("random", random_options(200, 10, 1));
  EXPECT_NE(crowded.find("too many"), std::string::npos) << crowded;

  FamilyOptions circle = family_options("circle");
  circle.uavs = 60;  // neighbours 2 * 4.5 * sin(3 deg) = 0.47 m apart
  EXPECT_NE(input_error("circle", circle).find("do not fit"), std::string::npos);

  FamilyOptions lanes = family_options("head-on");
  lanes.uavs = 22;  // 11 lanes over 9 m: 0.9 m apart, under 1.1 m
  EXPECT_NE(input_error("head-on", lanes).find("lanes"), std::string::npos);

  FamilyOptions grid = family_options("grid");
  grid.uavs = 100;  // 10 lanes, trains of 5: (2*5 + 9) * 2.5 = 47.5 m of lanes > 19 m, + 1 m envelope
  EXPECT_NE(input_error("grid", grid).find("size of at least 48.5 m"), std::string::npos) << input_error("grid", grid);

  FamilyOptions fast = family_options("crossing");
  fast.speed = 1.5;  // the diagonal routes would need 1.5 * sqrt(2) = 2.12 m/s
  EXPECT_NE(input_error("crossing", fast).find("lower the speed"), std::string::npos);

  FamilyOptions high = family_options("circle");
  high.altitude = 2.99;  // the airframe box would reach 3.04 m
  EXPECT_NE(input_error("circle", high).find("altitude"), std::string::npos);

  FamilyOptions one = random_options(1, 10, 1);
  EXPECT_NE(input_error("random", one).find("uavs"), std::string::npos);
  EXPECT_FALSE(input_error("random", random_options(5, 10, 1), -1).empty());

  FamilyOptions reversed = random_options(5, 10, 1);
  reversed.nominal_speed_min = 1.5;
  reversed.nominal_speed_max = 0.5;
  EXPECT_FALSE(input_error("random", reversed).empty());
}

TEST(Generators, RandomGivesUpWhenConflictsAreTooRare) {
  // Two UAVs on a 2 km square almost never meet; one attempt is not enough.
  FamilyOptions sparse = random_options(2, 2000, 1);
  sparse.max_attempts = 1;
  const std::string message = input_error("random", sparse);
  EXPECT_NE(message.find("max_attempts"), std::string::npos) << message;
}

}  // namespace
}  // namespace deconflict
