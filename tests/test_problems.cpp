// Encodings and the Problem: decoding by hand, route waypoints kept, the ETA
// met exactly or penalised, encode/decode round trips, variable selection.
#include "core/cost.hpp"
#include "detectors/exact.hpp"
#include "problems/catalog.hpp"
#include "problems/speed_only.hpp"
#include "problems/waypoint_speed.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace deconflict {
namespace {

using test::quadrotor;

// Two UAVs crossing at (5, 5, 1.5) at t = 4: UAV0 west->east, UAV1 south->north, 1 m/s.
Scenario crossing() {
  Scenario sc;
  sc.name = "crossing";
  sc.workspace = {Vec3(0, 0, 0), Vec3(10, 10, 3)};
  sc.uavs = {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
             quadrotor("B", {Vec3(5, 1, 1.5), Vec3(5, 9, 1.5)}, 8.0)};
  return sc;
}

// One UAV on a 4-waypoint square route (legs of 6 m) and one crossing its second leg.
Scenario routes() {
  Scenario sc;
  sc.name = "routes";
  sc.workspace = {Vec3(0, 0, 0), Vec3(10, 10, 3)};
  UavSpec a;
  a.id = "A";
  a.waypoints = {{2, 2, 1.5}, {8, 2, 1.5}, {8, 8, 1.5}, {2, 8, 1.5}};
  a.eta = 18.0;  // 18 m at 1 m/s: at (8,2) at t=6, (8,8) at t=12
  a.envelope = quadrotor_envelope();
  // B leaves (5,5) at t = 6 at 1 m/s: at (8,5) at t = 9, just when A passes there.
  UavSpec b = quadrotor("B", {Vec3(5, 5, 1.5), Vec3(9.5, 5, 1.5)}, 10.5);
  b.start_time = 6.0;
  sc.uavs = {a, b};
  return sc;
}

TEST(WaypointSpeed, DecodesThePapersVectorByHand) {
  const Scenario sc = crossing();
  const WaypointSpeedEncoding enc(sc, {{0, 1}, {{0}, {0}}}, 1);
  ASSERT_EQ(enc.dimension(), 8u);
  // UAV A: waypoint (5, 6, 1.5) at 1 m/s. |(4,1,0)| = sqrt(17) = 4.1231056 s to get there;
  // the last sector, also sqrt(17) m long, gets the remaining 8 - sqrt(17) s.
  const std::vector<double> x = {5, 6, 1.5, 1.0, 5, 5, 2.5, 2.0};
  const Solution s = enc.decode(x);
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 3u);
  EXPECT_DOUBLE_EQ(a[0].t, 0.0);
  EXPECT_DOUBLE_EQ(a[1].t, std::sqrt(17.0));
  EXPECT_EQ(a[1].p, Vec3(5, 6, 1.5));
  EXPECT_DOUBLE_EQ(a[2].t, 8.0);  // the ETA, exactly
  EXPECT_NEAR(s.trajectories[0].segment_speed(1), std::sqrt(17.0) / (8.0 - std::sqrt(17.0)), 1e-12);
  // UAV B: (5,5,2.5) is sqrt(16+1) m from (5,1,1.5), at 2 m/s: t = sqrt(17)/2.
  EXPECT_DOUBLE_EQ(s.trajectories[1].points()[1].t, std::sqrt(17.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.trajectories[1].end_time(), 8.0);
  EXPECT_TRUE(on_time(sc, s));
}

TEST(WaypointSpeed, BoundsAreTheWorkspaceAndTheSpeedLimits) {
  const Scenario sc = crossing();
  const WaypointSpeedEncoding enc(sc, {{1}, {{0}}}, 2);
  const Bounds& b = enc.bounds();
  ASSERT_EQ(b.size(), 8u);  // 2 waypoints x 3 + 2 speeds
  EXPECT_EQ(b.lower[2], 0.0);
  EXPECT_EQ(b.upper[2], 3.0);
  EXPECT_EQ(b.upper[3], 10.0);
  EXPECT_EQ(b.lower[6], 0.3);
  EXPECT_EQ(b.upper[7], 2.0);
}

TEST(WaypointSpeed, AnImpossibleTimingIsPenalisedNotSilentlyLate) {
  const Scenario sc = crossing();
  const WaypointSpeedEncoding enc(sc, {{0}, {{0}}}, 1);
  // (1, 0, 0) is 4 + sqrt(... ) far: |(0,-5,-1.5)| = 5.22 m at 0.3 m/s = 17.4 s > eta 8.
  const std::vector<double> x = {1, 0, 0, 0.3};
  const Solution s = enc.decode(x);
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[2].t - a[1].t, kMinSectorDuration, 1e-12);  // the last sector gets no time ...
  const Violations v = kinematic_violations(sc, s);
  EXPECT_GT(v.speed_excess, 1000.0);  // ... so its speed is far out of bounds: penalised
  EXPECT_GT(collision_penalty(v), kCollisionBase);
}

TEST(WaypointSpeed, KeepsEveryRouteWaypointAndItsNominalTime) {
  const Scenario sc = routes();
  const WaypointSpeedEncoding enc(sc, {{0}, {{1}}}, 1);  // reshape leg (8,2) -> (8,8)
  const std::vector<double> x = {7, 5, 2.0, 1.5};
  const Solution s = enc.decode(x);
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a[1].p, Vec3(8, 2, 1.5));
  EXPECT_DOUBLE_EQ(a[1].t, 6.0);
  EXPECT_EQ(a[2].p, Vec3(7, 5, 2.0));
  EXPECT_EQ(a[3].p, Vec3(8, 8, 1.5));
  EXPECT_DOUBLE_EQ(a[3].t, 12.0);  // the leg ends when the nominal plan reached (8,8)
  EXPECT_EQ(a[4].p, Vec3(2, 8, 1.5));
  EXPECT_DOUBLE_EQ(a[4].t, 18.0);
  EXPECT_EQ(kinematic_violations(sc, s).malformed, 0.0);
  // UAV B is no variable: its nominal trajectory, exactly.
  EXPECT_EQ(s.trajectories[1].points().size(), 2u);
  EXPECT_EQ(s.trajectories[1].points()[1].t, 10.5);
}

TEST(WaypointSpeed, EncodeInvertsDecode) {
  const Scenario sc = routes();
  const WaypointSpeedEncoding enc(sc, {{0, 1}, {{1, 2}, {0}}}, 2);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(enc.dimension());
    for (std::size_t d = 0; d < x.size(); ++d)
      x[d] = enc.bounds().lower[d] +
             (enc.bounds().upper[d] - enc.bounds().lower[d]) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const auto back = enc.encode(enc.decode(x));
    ASSERT_TRUE(back.has_value()) << "trial " << trial;
    for (std::size_t d = 0; d < x.size(); ++d) EXPECT_NEAR((*back)[d], x[d], 1e-9);
  }
}

TEST(WaypointSpeed, CannotHoldAHover) {
  const Scenario sc = crossing();
  const WaypointSpeedEncoding enc(sc, {{0, 1}, {{0}, {0}}}, 1);
  Solution s = nominal_plan(sc);
  Trajectory4D hover;
  hover.push_back(0.0, sc.uavs[0].waypoints[0]);
  hover.push_back(2.0, sc.uavs[0].waypoints[0]);
  hover.push_back(8.0, sc.uavs[0].waypoints[1]);
  s.trajectories[0] = hover;  // hovering is a segment at speed 0, outside [0.3, 2]
  EXPECT_FALSE(enc.encode(s).has_value());
}

// Six UAVs on straight routes across the square, UAV 5 not a variable.
Scenario six_routes() {
  Scenario sc;
  sc.name = "six";
  sc.workspace = {Vec3(0, 0, 0), Vec3(10, 10, 3)};
  for (int k = 0; k < 6; ++k) {
    std::string id = "U";
    id += std::to_string(k);  // not "U" + ...: GCC 12's -Wrestrict misfires on it
    sc.uavs.push_back(quadrotor(id, {Vec3(1, 1 + k, 1.5), Vec3(9, 9 - k, 1.5)}, 10.0));
  }
  return sc;
}

// A random x within the encoding's bounds.
std::vector<double> draw(const Encoding& enc, std::mt19937_64& rng) {
  std::vector<double> x(enc.dimension());
  for (std::size_t d = 0; d < x.size(); ++d)
    x[d] = enc.bounds().lower[d] +
           (enc.bounds().upper[d] - enc.bounds().lower[d]) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return x;
}

// A hover at the start: a segment at speed 0, which no block holds (as no
// block holds a late arrival).
Trajectory4D hovering(const UavSpec& uav) {
  Trajectory4D t;
  t.push_back(0.0, uav.waypoints[0]);
  t.push_back(2.0, uav.waypoints[0]);
  t.push_back(uav.eta, uav.waypoints[1]);
  return t;
}

// encode_preferring of an encoding answers as the default, UAV by UAV with
// encode() of the whole plan: preferred trajectories where a block holds
// them, fallback ones elsewhere, nothing when neither holds a UAV's.
void expect_preferring_as_the_default(const Encoding& enc, const Scenario& sc) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Solution preferred = enc.decode(draw(enc, rng));
    const Solution fallback = enc.decode(draw(enc, rng));
    for (std::size_t i = 0; i < sc.uavs.size(); ++i) {
      const auto roll = rng() & 3;
      if (roll == 0) preferred.trajectories[i] = hovering(sc.uavs[i]);
      if (roll == 1) preferred.trajectories[i].points().back().t += 1.0;  // late: the shape, not the timing
    }
    const auto fast = enc.encode_preferring(preferred, fallback);
    const auto slow = enc.Encoding::encode_preferring(preferred, fallback);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << enc.name() << " trial " << trial;
    ASSERT_TRUE(fast.has_value()) << enc.name() << " trial " << trial;
    EXPECT_EQ(*fast, *slow) << enc.name() << " trial " << trial;
    Solution both_hover = fallback;
    both_hover.trajectories[2] = hovering(sc.uavs[2]);
    Solution hover_too = preferred;
    hover_too.trajectories[2] = both_hover.trajectories[2];
    EXPECT_FALSE(enc.encode_preferring(hover_too, both_hover).has_value()) << enc.name();
    EXPECT_FALSE(enc.Encoding::encode_preferring(hover_too, both_hover).has_value()) << enc.name();
  }
}

TEST(Encodings, EncodePreferringAnswersAsEncodingTheMixedPlan) {
  const Scenario sc = six_routes();
  const std::vector<int> variables{0, 1, 2, 3, 4};
  expect_preferring_as_the_default(WaypointSpeedEncoding(sc, {variables, {{0}, {0}, {0}, {0}, {0}}}, 2), sc);
  expect_preferring_as_the_default(SpeedOnlyEncoding(sc, variables, 3), sc);
}

TEST(SpeedOnly, SplitsLegsIntoSectorsAndMeetsTheEta) {
  const Scenario sc = crossing();
  const SpeedOnlyEncoding enc(sc, {0}, 2);
  ASSERT_EQ(enc.dimension(), 1u);  // two sectors, the last one's speed follows from the ETA
  const Solution s = enc.decode(std::vector<double>{2.0});
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[1].p, Vec3(5, 5, 1.5));
  EXPECT_DOUBLE_EQ(a[1].t, 2.0);   // 4 m at 2 m/s
  EXPECT_DOUBLE_EQ(a[2].t, 8.0);   // 4 m in the remaining 6 s
  EXPECT_NEAR(s.trajectories[0].segment_speed(1), 4.0 / 6.0, 1e-12);
  const auto back = enc.encode(s);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR((*back)[0], 2.0, 1e-12);
}

TEST(SpeedOnly, KeepsTheRouteAsItIs) {
  const Scenario sc = routes();
  const SpeedOnlyEncoding enc(sc, {0}, 1);
  ASSERT_EQ(enc.dimension(), 2u);  // 3 legs, the last one's speed follows from the ETA
  // 6 m at 2 m/s (t=3), 6 m at 1.5 m/s (t=7), then 6 m in the 11 s left.
  const Solution s = enc.decode(std::vector<double>{2.0, 1.5});
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[1].t, 3.0);
  EXPECT_DOUBLE_EQ(a[2].t, 7.0);
  EXPECT_DOUBLE_EQ(a[3].t, 18.0);
  for (std::size_t w = 0; w < 4; ++w) EXPECT_EQ(a[w].p, sc.uavs[0].waypoints[w]);
}

TEST(WaypointSpeed, ReshapesTwoLegsOfOneRoute) {
  const Scenario sc = routes();
  const WaypointSpeedEncoding enc(sc, {{0}, {{0, 2}}}, 1);
  ASSERT_EQ(enc.dimension(), 8u);
  // Leg 0: (5,3,1.5) at 1 m/s: sqrt(9+1) = 3.1623 s; then (8,2) at its nominal t = 6.
  // Leg 2: from (8,8) at t = 12 to (5,9,1.5) at 2 m/s: sqrt(9+1)/2 s; then (2,8) at t = 18.
  const Solution s = enc.decode(std::vector<double>{5, 3, 1.5, 1.0, 5, 9, 1.5, 2.0});
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 6u);
  EXPECT_DOUBLE_EQ(a[1].t, std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(a[2].t, 6.0);
  EXPECT_DOUBLE_EQ(a[3].t, 12.0);
  EXPECT_DOUBLE_EQ(a[4].t, 12.0 + std::sqrt(10.0) / 2.0);
  EXPECT_DOUBLE_EQ(a[5].t, 18.0);
  const auto back = enc.encode(s);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR((*back)[7], 2.0, 1e-12);
}

TEST(WaypointSpeed, LatenessOfOneLegCarriesOverAndIsPenalised) {
  const Scenario sc = routes();
  const WaypointSpeedEncoding enc(sc, {{0}, {{0}}}, 1);
  // (2,9,1.5) is 7 m from (2,2) at 0.5 m/s: 14 s, past the leg's end at t = 6.
  const Solution s = enc.decode(std::vector<double>{2, 9, 1.5, 0.5});
  const auto& a = s.trajectories[0].points();
  ASSERT_EQ(a.size(), 5u);
  EXPECT_NEAR(a[2].t, 14.0 + kMinSectorDuration, 1e-12);
  EXPECT_NEAR(a[4].t, 18.0 + (14.0 + kMinSectorDuration - 6.0), 1e-9);  // late by as much
  EXPECT_FALSE(on_time(sc, s));
  EXPECT_GT(kinematic_violations(sc, s).speed_excess, 0.0);
}

TEST(ProblemSpec, OnlyUavsInConflictAreVariables) {
  Scenario sc = crossing();
  sc.uavs.push_back(quadrotor("C", {Vec3(1, 9, 2.5), Vec3(9, 9, 2.5)}, 8.0));  // far from both
  const std::vector<Conflict> conflicts = ExactDetector().report(sc, nominal_plan(sc));
  ProblemSpec spec;
  EXPECT_EQ(variable_uavs(sc, conflicts, spec), (std::vector<int>{0, 1}));
  spec.extra = {2};
  EXPECT_EQ(variable_uavs(sc, conflicts, spec), (std::vector<int>{0, 1, 2}));
  spec.extra = {};
  spec.all_uavs = true;
  EXPECT_EQ(variable_uavs(sc, conflicts, spec), (std::vector<int>{0, 1, 2}));
}

TEST(ProblemSpec, TheReshapedLegIsTheLegOfTheFirstConflict) {
  const Scenario sc = routes();
  const std::vector<Conflict> conflicts = ExactDetector().report(sc, nominal_plan(sc));
  ASSERT_FALSE(conflicts.empty());
  // A at (8, t-4) and B at (t-1, 5) for t in [6, 10.5]: |dx| = |9-t| < 1 and |dy| = |t-9| < 1
  // from t = 8, on A's second leg (it turned the corner at t = 6).
  EXPECT_EQ(conflict_legs(sc, conflicts, 0, false), std::vector<int>{1});
  EXPECT_EQ(conflict_legs(sc, conflicts, 1, false), std::vector<int>{0});
  EXPECT_EQ(conflict_legs(sc, conflicts, 0, true), std::vector<int>{1});
}

TEST(Problem, BatchInParallelEqualsSerial) {
  const auto sc = std::make_shared<const Scenario>(crossing());
  const Problem p = make_problem(sc, std::make_shared<ExactDetector>(), ProblemSpec{});
  std::mt19937_64 rng(3);
  std::vector<std::vector<double>> xs(200, std::vector<double>(p.dimension()));
  for (auto& x : xs)
    for (std::size_t d = 0; d < x.size(); ++d)
      x[d] = p.bounds().lower[d] + (p.bounds().upper[d] - p.bounds().lower[d]) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  std::vector<Evaluation> serial(xs.size()), parallel(xs.size());
  p.evaluate_batch(xs, serial, false);
  p.evaluate_batch(xs, parallel, true);
  int feasible = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    EXPECT_EQ(serial[k].cost, parallel[k].cost);
    feasible += serial[k].feasible ? 1 : 0;
  }
  EXPECT_GT(feasible, 0);  // random waypoints both solve and cause conflicts
  EXPECT_LT(feasible, 200);
}

TEST(Problem, NominalPlanOfTheCrossingIsInfeasible) {
  const auto sc = std::make_shared<const Scenario>(crossing());
  const Problem p = make_problem(sc, std::make_shared<ExactDetector>(), ProblemSpec{});
  const Evaluation e = p.evaluate(nominal_plan(*sc));
  EXPECT_FALSE(e.feasible);
  EXPECT_GT(e.cost, kCollisionBase);
  EXPECT_DOUBLE_EQ(e.breakdown.length, 16.0);
}

}  // namespace
}  // namespace deconflict
