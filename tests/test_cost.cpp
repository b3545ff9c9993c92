// The cost of docs/FORMATS.md term by term, on trajectories whose figures are worked
// out by hand in the comments. Most speeds are chosen as exact binary
// fractions so the expected values can be compared exactly.
#include "core/conflict.hpp"
#include "core/cost.hpp"
#include "core/lower_bound.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <string>
#include <vector>

namespace deconflict {
namespace {

UavSpec make_uav(std::string id, std::vector<Vec3> route, double eta, double start_time = 0.0) {
  UavSpec uav;
  uav.id = std::move(id);
  uav.start_time = start_time;
  uav.waypoints = std::move(route);
  uav.eta = eta;
  uav.speed_min = 0.3;
  uav.speed_max = 2.0;
  uav.envelope = quadrotor_envelope();
  return uav;
}

Scenario make_scenario(std::vector<UavSpec> uavs, CostParams cost = {}) {
  Scenario s;
  s.name = "cost-test";
  s.workspace = Workspace{Vec3(-1, -1, 0), Vec3(20, 20, 5)};
  s.cost = cost;
  s.uavs = std::move(uavs);
  return s;
}

Trajectory4D make_trajectory(std::vector<Point4D> points) { return Trajectory4D(std::move(points)); }

Solution one(Trajectory4D traj) { return Solution{{std::move(traj)}}; }

// The UAV most tests fly: 10 m along x in 10 s, so v0 = 10 / (10 - 0) = 1 m/s.
UavSpec straight_uav() { return make_uav("A", {Vec3(0, 0, 1), Vec3(10, 0, 1)}, 10.0); }

void expect_terms_sum_to_total(const CostBreakdown& c) {
  EXPECT_DOUBLE_EQ(c.total(), c.length + c.speed + c.eta + c.collision);
}

TEST(Cost, StraightFlightAtNominalSpeedCostsItsLength) {
  const Scenario s = make_scenario({straight_uav()});
  const Trajectory4D traj = make_trajectory({{0, Vec3(0, 0, 1)}, {10, Vec3(10, 0, 1)}});
  // One segment at 10 m / 10 s = 1 m/s = v0: Δv² = (1 - 1)² = 0.
  EXPECT_EQ(speed_change_squared(s.uavs[0], traj), 0.0);
  EXPECT_EQ(trajectory_length(traj), 10.0);

  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.length, 10.0);
  EXPECT_EQ(c.speed, 0.0);
  EXPECT_EQ(c.eta, 0.0);  // arrives at t = 10 = eta
  EXPECT_EQ(c.collision, 0.0);
  EXPECT_EQ(c.total(), 10.0);
  EXPECT_TRUE(on_time(s, one(traj)));
  EXPECT_FALSE(kinematic_violations(s, one(traj)).any());

  // The nominal plan is that same flight.
  const CostBreakdown nominal = evaluate_cost(s, nominal_plan(s), 0.0);
  EXPECT_EQ(nominal.total(), 10.0);
}

TEST(Cost, SplittingASegmentAtConstantSpeedAddsNothing) {
  // Around a 3-4-5 triangle: 3 + 4 + 5 = 12 m in 12 s, v0 = 1 m/s.
  const UavSpec uav =
      make_uav("T", {Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(3, 4, 1), Vec3(0, 0, 1)}, 12.0);
  const Scenario s = make_scenario({uav});
  const Trajectory4D whole = make_trajectory(
      {{0, Vec3(0, 0, 1)}, {3, Vec3(3, 0, 1)}, {7, Vec3(3, 4, 1)}, {12, Vec3(0, 0, 1)}});
  // The hypotenuse split at its midpoint (1.5, 2): 2.5 m in 2.5 s twice.
  const Trajectory4D split = make_trajectory({{0, Vec3(0, 0, 1)},
                                              {3, Vec3(3, 0, 1)},
                                              {7, Vec3(3, 4, 1)},
                                              {9.5, Vec3(1.5, 2, 1)},
                                              {12, Vec3(0, 0, 1)}});
  // Every segment at 1 m/s = v0: Δv² = 0 either way; L = 3 + 4 + 2.5 + 2.5 = 12.
  EXPECT_EQ(speed_change_squared(uav, whole), 0.0);
  EXPECT_EQ(speed_change_squared(uav, split), 0.0);

  const CostBreakdown a = evaluate_cost(s, one(whole), 0.0);
  const CostBreakdown b = evaluate_cost(s, one(split), 0.0);
  EXPECT_EQ(a.length, 12.0);
  EXPECT_EQ(b.length, 12.0);
  EXPECT_EQ(b.speed, 0.0);
  EXPECT_EQ(b.collision, 0.0);
  EXPECT_EQ(a.total(), b.total());
}

TEST(Cost, HoverInTheMiddleCostsTheStopAndTheRestart) {
  const UavSpec uav = straight_uav();  // v0 = 1 m/s
  const Scenario s = make_scenario({uav});
  // 5 m in 4 s (1.25 m/s), hover 2 s, 5 m in 4 s (1.25 m/s): arrives at 10.
  const Trajectory4D traj = make_trajectory(
      {{0, Vec3(0, 0, 1)}, {4, Vec3(5, 0, 1)}, {6, Vec3(5, 0, 1)}, {10, Vec3(10, 0, 1)}});
  ASSERT_TRUE(traj.is_hover(1));
  // Δv² = (1.25 - 1)² + (0 - 1.25)² + (1.25 - 0)² = 0.0625 + 1.5625 + 1.5625 = 3.1875.
  EXPECT_EQ(speed_change_squared(uav, traj), 3.1875);

  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.length, 10.0);
  EXPECT_EQ(c.speed, 5.0 * 3.1875);  // k = 5: 15.9375
  EXPECT_EQ(c.eta, 0.0);
  // A hover's speed 0 is below speed_min = 0.3, yet a hover is no violation.
  EXPECT_EQ(c.collision, 0.0);
  EXPECT_EQ(c.total(), 10.0 + 15.9375);
}

TEST(Cost, LateArrivalCostsEtaWeightPerSecond) {
  const UavSpec uav = straight_uav();
  const Scenario s = make_scenario({uav});  // eta_weight = 10 by default
  // 10 m in 16 s: 0.625 m/s, 6 s late.
  const Trajectory4D traj = make_trajectory({{0, Vec3(0, 0, 1)}, {16, Vec3(10, 0, 1)}});
  // Δv² = (0.625 - 1)² = 0.140625.
  EXPECT_EQ(speed_change_squared(uav, traj), 0.140625);

  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.length, 10.0);
  EXPECT_EQ(c.speed, 5.0 * 0.140625);  // 0.703125
  EXPECT_EQ(c.eta, 10.0 * 6.0);       // w_eta · lateness = 60
  EXPECT_EQ(c.collision, 0.0);        // 0.625 m/s is within [0.3, 2]
  EXPECT_FALSE(on_time(s, one(traj)));
  expect_terms_sum_to_total(c);
}

TEST(Cost, EarlyArrivalCostsLikeLateness) {
  const UavSpec uav = straight_uav();
  const Scenario s = make_scenario({uav}, CostParams{2.0, 4.0});  // k = 2, w_eta = 4
  // 10 m in 8 s: 1.25 m/s, 2 s early.
  const Trajectory4D traj = make_trajectory({{0, Vec3(0, 0, 1)}, {8, Vec3(10, 0, 1)}});
  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.speed, 2.0 * 0.0625);  // k · (1.25 - 1)²
  EXPECT_EQ(c.eta, 4.0 * 2.0);       // w_eta · |8 - 10|
  EXPECT_EQ(c.collision, 0.0);
  EXPECT_FALSE(on_time(s, one(traj)));
}

TEST(Cost, OnTimeAllowsOneMicrosecond) {
  const Scenario s = make_scenario({straight_uav()});
  const auto arriving_at = [](double t) {
    return one(make_trajectory({{0, Vec3(0, 0, 1)}, {t, Vec3(10, 0, 1)}}));
  };
  EXPECT_TRUE(on_time(s, arriving_at(10.0 + 0.5e-6)));
  EXPECT_TRUE(on_time(s, arriving_at(10.0 - 0.5e-6)));
  EXPECT_FALSE(on_time(s, arriving_at(10.0 + 2e-6)));
  EXPECT_FALSE(on_time(s, Solution{}));  // no trajectory for the UAV
}

TEST(Cost, SpeedAboveMaxIsPenalisedByTheExcess) {
  const UavSpec uav = straight_uav();  // speed_max = 2
  const Scenario s = make_scenario({uav});
  // 5 m in 2 s (2.5 m/s, 0.5 over), then 5 m in 8 s (0.625 m/s).
  const Trajectory4D traj =
      make_trajectory({{0, Vec3(0, 0, 1)}, {2, Vec3(5, 0, 1)}, {10, Vec3(10, 0, 1)}});
  const Violations v = kinematic_violations(s, one(traj));
  EXPECT_EQ(v.speed_excess, 0.5);
  EXPECT_EQ(v.workspace_excess, 0.0);
  EXPECT_EQ(v.malformed, 0.0);

  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 0.5);  // 1e6 + 500
  // Δv² = (2.5 - 1)² + (0.625 - 2.5)² = 2.25 + 3.515625 = 5.765625.
  EXPECT_EQ(c.speed, 5.0 * 5.765625);
  EXPECT_EQ(c.length, 10.0);
  EXPECT_EQ(c.eta, 0.0);
  EXPECT_EQ(c.total(), 10.0 + 28.828125 + 1000500.0);
}

TEST(Cost, SpeedBelowMinIsPenalisedByTheShortfall) {
  UavSpec uav = straight_uav();
  uav.speed_min = 0.5;
  const Scenario s = make_scenario({uav});
  // 1 m in 4 s (0.25 m/s, 0.25 under 0.5), then 9 m in 6 s (1.5 m/s).
  const Trajectory4D traj =
      make_trajectory({{0, Vec3(0, 0, 1)}, {4, Vec3(1, 0, 1)}, {10, Vec3(10, 0, 1)}});
  EXPECT_EQ(kinematic_violations(s, one(traj)).speed_excess, 0.25);
  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 0.25);  // 1e6 + 250
  expect_terms_sum_to_total(c);
}

TEST(Cost, SpeedExactlyOnABoundIsFeasible) {
  UavSpec uav = make_uav("A", {Vec3(0, 0, 1), Vec3(10, 0, 1)}, 5.0);  // v0 = 2 = speed_max
  uav.speed_min = 2.0;                                                  // and = speed_min
  const Scenario s = make_scenario({uav});
  const CostBreakdown c = evaluate_cost(s, nominal_plan(s), 0.0);
  EXPECT_EQ(c.collision, 0.0);
}

TEST(Cost, PointOutsideTheWorkspaceIsPenalisedByItsDistance) {
  Scenario s = make_scenario({make_uav("A", {Vec3(0, 0, 1), Vec3(6, 0, 1)}, 10.0)});  // v0 = 0.6
  s.workspace.max.y() = 3.0;
  // A 3-4-5 detour through (3, 4, 1), 1 m beyond y = 3: 5 m in 5 s twice.
  const Trajectory4D traj =
      make_trajectory({{0, Vec3(0, 0, 1)}, {5, Vec3(3, 4, 1)}, {10, Vec3(6, 0, 1)}});
  const Violations v = kinematic_violations(s, one(traj));
  EXPECT_EQ(v.workspace_excess, 1.0);
  EXPECT_EQ(v.speed_excess, 0.0);
  EXPECT_EQ(v.malformed, 0.0);

  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 1.0);
  EXPECT_EQ(c.length, 10.0);
  // Δv² = (1 - 0.6)² + (1 - 1)² = 0.16.
  EXPECT_NEAR(c.speed, 5.0 * 0.16, 1e-12);
}

TEST(Cost, SkippingARouteWaypointIsMalformed) {
  const UavSpec uav = make_uav("A", {Vec3(0, 0, 1), Vec3(5, 0, 1), Vec3(10, 0, 1)}, 10.0);
  const Scenario s = make_scenario({uav});
  // Flies straight over (5, 0, 1) but does not keep it as one of its points.
  const Trajectory4D traj = make_trajectory({{0, Vec3(0, 0, 1)}, {10, Vec3(10, 0, 1)}});
  EXPECT_EQ(kinematic_violations(s, one(traj)).malformed, 1.0);
  const CostBreakdown c = evaluate_cost(s, one(traj), 0.0);
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 1.0);
  EXPECT_EQ(c.speed, 0.0);  // still 1 m/s = v0 throughout

  // Keeping it makes the same flight feasible.
  const Trajectory4D kept =
      make_trajectory({{0, Vec3(0, 0, 1)}, {5, Vec3(5, 0, 1)}, {10, Vec3(10, 0, 1)}});
  EXPECT_EQ(evaluate_cost(s, one(kept), 0.0).collision, 0.0);
}

TEST(Cost, RouteWaypointsOutOfOrderAreMalformed) {
  const UavSpec uav =
      make_uav("A", {Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(6, 0, 1), Vec3(9, 0, 1)}, 9.0);
  const Scenario s = make_scenario({uav});
  // Visits (6,0,1) then (3,0,1): after (3,0,1) no later point is (6,0,1).
  const Trajectory4D traj = make_trajectory(
      {{0, Vec3(0, 0, 1)}, {6, Vec3(6, 0, 1)}, {9, Vec3(3, 0, 1)}, {15, Vec3(9, 0, 1)}});
  EXPECT_EQ(kinematic_violations(s, one(traj)).malformed, 1.0);
}

TEST(Cost, WrongStartOrEndIsMalformed) {
  const Scenario s = make_scenario({straight_uav()});
  const auto malformed = [&s](std::vector<Point4D> points) {
    return kinematic_violations(s, one(make_trajectory(std::move(points)))).malformed;
  };
  EXPECT_EQ(malformed({{0, Vec3(1, 0, 1)}, {10, Vec3(10, 0, 1)}}), 1.0);    // starts 1 m off p_0
  EXPECT_EQ(malformed({{0.5, Vec3(0, 0, 1)}, {10, Vec3(10, 0, 1)}}), 1.0);  // starts after start_time
  EXPECT_EQ(malformed({{0, Vec3(0, 0, 1)}, {10, Vec3(9, 0, 1)}}), 1.0);     // ends 1 m short of p_m
  EXPECT_EQ(malformed({{0, Vec3(1, 0, 1)}, {10, Vec3(9, 0, 1)}}), 2.0);     // both ends off
  EXPECT_EQ(malformed({{0, Vec3(0, 0, 1)}}), 1.0);                          // a single point

  const CostBreakdown c =
      evaluate_cost(s, one(make_trajectory({{0, Vec3(1, 0, 1)}, {10, Vec3(10, 0, 1)}})), 0.0);
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 1.0);
  // A solution without the UAV's trajectory at all is malformed too.
  EXPECT_EQ(kinematic_violations(s, Solution{}).malformed, 1.0);
  EXPECT_GE(evaluate_cost(s, Solution{}, 0.0).collision, kCollisionBase);
}

TEST(Cost, ConflictSeverityGrowsWithDepthAndDuration) {
  // penetration · (1 + duration): 0.1 · (1 + 2) + 0.2 · (1 + 0.5) = 0.3 + 0.3 = 0.6.
  const std::vector<Conflict> conflicts = {Conflict{0, 1, 2.0, 4.0, 0.1}, Conflict{0, 2, 0.0, 0.5, 0.2}};
  EXPECT_NEAR(conflict_severity(conflicts), 0.6, 1e-15);
  EXPECT_EQ(conflict_severity({}), 0.0);
}

TEST(Cost, ConflictMakesCollisionPositiveAndTermsSumToTotal) {
  const UavSpec a = straight_uav();                                          // 10 m, v0 = 1
  const UavSpec b = make_uav("B", {Vec3(0, 5, 1), Vec3(6, 5, 1)}, 8.0);      // 6 m, v0 = 0.75
  const Scenario s = make_scenario({a, b});
  Solution solution = nominal_plan(s);
  solution.trajectories[1] = make_trajectory({{0, Vec3(0, 5, 1)}, {6, Vec3(6, 5, 1)}});  // 1 m/s, 2 s early

  const CostBreakdown c = evaluate_cost(s, solution, 0.25);
  EXPECT_EQ(c.length, 16.0);                           // 10 + 6
  EXPECT_EQ(c.speed, 5.0 * 0.0625);                    // A: 0; B: (1 - 0.75)² = 0.0625
  EXPECT_EQ(c.eta, 10.0 * 2.0);                        // B arrives 2 s before its eta
  EXPECT_EQ(c.collision, kCollisionBase + kViolationWeight * 0.25);  // 1e6 + 250
  EXPECT_EQ(c.total(), 16.0 + 0.3125 + 20.0 + 1000250.0);
  expect_terms_sum_to_total(c);

  // The Violations overload adds every kind of violation on one slope.
  Violations v;
  v.conflict_severity = 0.25;
  v.speed_excess = 0.5;
  v.workspace_excess = 2.0;
  v.malformed = 1.0;
  EXPECT_EQ(collision_penalty(v), kCollisionBase + kViolationWeight * 3.75);
  EXPECT_EQ(evaluate_cost(s, solution, v).collision, kCollisionBase + kViolationWeight * 3.75);
}

TEST(Cost, FeasibleSolutionHasCollisionExactlyZero) {
  const Scenario s = make_scenario({straight_uav(), make_uav("B", {Vec3(0, 5, 1), Vec3(6, 5, 1)}, 8.0),
                                    make_uav("C", {Vec3(1, 1, 2), Vec3(4, 5, 2), Vec3(4, 9, 2)}, 9.0)});
  const CostBreakdown c = evaluate_cost(s, nominal_plan(s), 0.0);
  EXPECT_EQ(c.collision, 0.0);
  EXPECT_FALSE(kinematic_violations(s, nominal_plan(s)).any());
  EXPECT_EQ(collision_penalty(Violations{}), 0.0);
  // Even the faintest violation lifts the cost above every sensible feasible one.
  Violations faint;
  faint.speed_excess = 1e-9;
  EXPECT_GE(collision_penalty(faint), kCollisionBase);
}

// Two quadrotors level along x must be 0.45 m apart in height (the arm
// below the frame), 1 m sideways, or 0.65 m and 0.1 m at once; along z
// (one above the other) 1 m across.
TEST(LowerBound, PassingDistanceOfTwoQuadrotors) {
  const Envelope q = quadrotor_envelope();
  EXPECT_NEAR(passing_distance(q, q, Vec3::UnitX()), 0.45, 1e-12);
  EXPECT_NEAR(passing_distance(q, q, Vec3::UnitZ()), 1.0, 1e-12);
  EXPECT_NEAR(passing_distance(q, q, Vec3(1, 1, 0).normalized()), 0.45, 1e-12);
}

// A head-on pair on one lane must pass: the least extra is both climbing
// or side-stepping half the passing distance at mid-route, 2 (sqrt(R^2 +
// g^2) - R) for equal routes R; a pair crossing at an angle, or two flying
// the same way one behind the other, adds nothing (timing can part them).
TEST(LowerBound, PairsThatMustPassEachOtherOnOneLineAddWhatPassingCosts) {
  const double r = 10.0, g = 0.45;
  const Scenario head_on = make_scenario({make_uav("A", {Vec3(0, 5, 2), Vec3(10, 5, 2)}, 10.0),
                                          make_uav("B", {Vec3(10, 5, 2), Vec3(0, 5, 2)}, 10.0)});
  const LowerBound b = lower_bound(head_on);
  EXPECT_DOUBLE_EQ(b.route_lengths, 2 * r);
  EXPECT_EQ(b.pairs, 1);
  EXPECT_NEAR(b.passing, 2.0 * (std::sqrt(r * r + g * g) - r), 1e-7);
  // With no time to spare the longer path is late too: more.
  Scenario rigid = head_on;
  for (UavSpec& u : rigid.uavs) u.eta = r / u.speed_max;
  EXPECT_GT(lower_bound(rigid).passing, 5.0 * b.passing);

  const Scenario crossing = make_scenario({make_uav("A", {Vec3(0, 5, 2), Vec3(10, 5, 2)}, 10.0),
                                           make_uav("B", {Vec3(5, 0, 2), Vec3(5, 10, 2)}, 10.0)});
  EXPECT_EQ(lower_bound(crossing).pairs, 0);
  const Scenario following = make_scenario({make_uav("A", {Vec3(0, 5, 2), Vec3(8, 5, 2)}, 10.0),
                                            make_uav("B", {Vec3(2, 5, 2), Vec3(10, 5, 2)}, 10.0)});
  EXPECT_EQ(lower_bound(following).pairs, 0);
  // Absent outside their flights, the two need not meet.
  Scenario in_flight = head_on;
  in_flight.presence = Presence::in_flight;
  EXPECT_EQ(lower_bound(in_flight).pairs, 0);
}

}  // namespace
}  // namespace deconflict
