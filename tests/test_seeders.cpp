// Seeders: every seed is conflict-free under the exact detector and well
// formed by docs/FORMATS.md, checked here independently of core/cost.cpp (start and
// end, route waypoints in order, strictly increasing times, speed bounds on
// moving segments, workspace), on generated and hand-made scenarios.
#include "seeders/auto_seeds.hpp"
#include "seeders/catalog.hpp"
#include "seeders/identity.hpp"
#include "seeders/one_at_a_time.hpp"
#include "seeders/roundabout.hpp"
#include "seeders/seed_tools.hpp"
#include "seeders/two_velocity.hpp"
#include "seeders/vertical.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "problems/catalog.hpp"
#include "tests/seed_checks.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>

namespace deconflict {
namespace {

using test::expect_well_formed;
using test::near;
using test::quadrotor;
using test::same_trajectory;

const ExactDetector kDetector;

Scenario hand_made(const std::string& name, std::vector<UavSpec> uavs) {
  Scenario s;
  s.name = name;
  s.workspace = Workspace{Vec3(0, 0, 0), Vec3(10, 10, 3)};
  s.uavs = std::move(uavs);
  return s;
}

Scenario generated(const std::string& family, int uavs, int index) {
  FamilyOptions o = family_options(family, {{"uavs", uavs}});
  return generate_scenario(family, o, index);
}

// A UAV outside the nominal conflicts may change only when it had to: put
// back on its nominal trajectory, it would conflict with the seed.
void expect_only_needed_changes(const Scenario& scenario, const Solution& seed) {
  const Solution nominal = nominal_plan(scenario);
  const std::vector<int> in_conflict = conflicting_uavs(kDetector.report(scenario, nominal));
  for (int i = 0; i < scenario.size(); ++i) {
    const std::size_t si = static_cast<std::size_t>(i);
    if (std::binary_search(in_conflict.begin(), in_conflict.end(), i)) continue;
    if (same_trajectory(seed.trajectories[si], nominal.trajectories[si])) continue;
    Solution back = seed;
    back.trajectories[si] = nominal.trajectories[si];
    EXPECT_FALSE(kDetector.report_for(scenario, back, i).empty())
        << scenario.name << ": " << scenario.uavs[si].id << " changed without need";
  }
}

// The seed, checked: a one-line note, and when there is a solution it is
// conflict-free, well formed and changes only what it must.
SeedResult checked_seed(const Seeder& seeder, const Scenario& scenario) {
  SeedResult r = seeder.seed(scenario, kDetector);
  EXPECT_FALSE(r.note.empty());
  EXPECT_EQ(r.note.find('\n'), std::string::npos) << r.note;
  EXPECT_EQ(r.note.rfind(seeder.name() + ": ", 0), 0u) << r.note;
  if (!r.solution) return r;
  SCOPED_TRACE(seeder.name() + " on " + scenario.name + ": " + r.note);
  EXPECT_TRUE(kDetector.report(scenario, *r.solution).empty());
  expect_well_formed(scenario, *r.solution);
  expect_only_needed_changes(scenario, *r.solution);
  return r;
}

bool seeds(const Seeder& seeder, const Scenario& scenario) { return checked_seed(seeder, scenario).solution.has_value(); }

double cost_of(const Scenario& scenario, const Solution& solution) {
  return evaluate_cost(scenario, solution, kDetector.severity(scenario, solution)).total();
}

// Values checked against nothing, as a caller might build them: make_seeder
// must check them against its own specs.
ParamValues unchecked(const std::map<std::string, double>& values) {
  std::vector<ParamSpec> loose;
  for (const auto& [name, value] : values) loose.push_back({name, 0.0, -1e9, 1e9, "", false});
  return ParamValues(loose, values);
}

const Trajectory4D& traj(const Solution& s, int i) { return s.trajectories[static_cast<std::size_t>(i)]; }

// Every seeder of the catalog but `auto`, which is all of them in turn.
std::vector<std::unique_ptr<Seeder>> every_seeder() {
  std::vector<std::unique_ptr<Seeder>> out;
  for (const ComponentInfo& info : seeder_catalog())
    if (info.name != "auto") out.push_back(make_seeder(info.name));
  return out;
}

// The plans of `auto`, each checked as checked_seed() checks a seeder's.
std::vector<FoundPlan> checked_auto(const Scenario& scenario, std::string* note_out = nullptr) {
  std::string note;
  std::vector<FoundPlan> plans =
      run_seeders("auto", scenario, kDetector, {}, std::chrono::steady_clock::now(), std::nullopt, {}, note);
  EXPECT_EQ(note.find('\n'), std::string::npos) << note;
  for (const FoundPlan& plan : plans) {
    SCOPED_TRACE("auto's " + plan.seeder + " on " + scenario.name + ": " + note);
    EXPECT_TRUE(kDetector.report(scenario, plan.solution).empty());
    expect_well_formed(scenario, plan.solution);
    expect_only_needed_changes(scenario, plan.solution);
  }
  if (note_out != nullptr) *note_out = note;
  return plans;
}

bool auto_seeds(const Scenario& scenario) { return !checked_auto(scenario).empty(); }

// Two quadrotors swapping places along y = 5 at 1.5 m, 8 m in 8 s each.
Scenario head_on_swap() {
  return hand_made("swap", {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
                            quadrotor("B", {Vec3(9, 5, 1.5), Vec3(1, 5, 1.5)}, 8.0)});
}


// ---------------------------------------------------------------- generated

// Successes of two-velocity, roundabout and vertical on `random` (30
// scenarios per UAV count, seed 1) were 27/28/25/25, 27/28/25/25 and
// 29/30/29/29 for 2/3/4/5 UAVs when written; the floor is 22 of 30 for each, so a regression shows and a
// small change of the generator does not.
constexpr int kRandomPerCount = 30;
constexpr int kRandomFloor = 22;

class RandomScenarios : public ::testing::TestWithParam<int> {};

TEST_P(RandomScenarios, EverySeedIsFeasibleAndTheAlwaysSeedersAlwaysSucceed) {
  const OneAtATimeSeeder one;
  const TwoVelocitySeeder two;
  const RoundaboutSeeder ring;
  const VerticalSeeder vertical;
  const IdentitySeeder identity;
  int two_ok = 0;
  int ring_ok = 0;
  int vertical_ok = 0;
  for (int k = 0; k < kRandomPerCount; ++k) {
    const Scenario s = generated("random", GetParam(), k);
    // `random` keeps only scenarios whose nominal plan conflicts.
    EXPECT_FALSE(seeds(identity, s)) << s.name;
    EXPECT_TRUE(seeds(one, s)) << s.name << ": " << one.seed(s, kDetector).note;
    EXPECT_TRUE(auto_seeds(s)) << s.name;
    two_ok += seeds(two, s) ? 1 : 0;
    ring_ok += seeds(ring, s) ? 1 : 0;
    vertical_ok += seeds(vertical, s) ? 1 : 0;
  }
  EXPECT_GE(two_ok, kRandomFloor);
  EXPECT_GE(ring_ok, kRandomFloor);
  EXPECT_GE(vertical_ok, kRandomFloor);
}

INSTANTIATE_TEST_SUITE_P(Seeders, RandomScenarios, ::testing::Values(2, 3, 4, 5));

TEST(Seeders, AntipodalCircleOfEightIsSolvedOnTimeByTheRoundabout) {
  const Scenario s = generated("circle", 8, 0);
  const RoundaboutSeeder ring;
  const SeedResult r = checked_seed(ring, s);
  ASSERT_TRUE(r.solution) << r.note;
  // 8 m across at 1 m/s, bounds up to 2 m/s: the detour fits in the time.
  EXPECT_TRUE(on_time(s, *r.solution));
  EXPECT_TRUE(auto_seeds(s));
  // Every goal is another's start: taking turns needs the wait above the goal.
  const SeedResult turns = checked_seed(OneAtATimeSeeder(), s);
  ASSERT_TRUE(turns.solution) << turns.note;
  // One of each antipodal pair flies first and waits above its goal.
  EXPECT_NE(turns.note.find("4 wait(s)"), std::string::npos) << turns.note;
  // The first UAV fixed keeps its speed, but the rest of an 8-way swap cannot
  // be fitted by speeds alone: two-velocity says so.
  const SeedResult speeds = checked_seed(TwoVelocitySeeder(), s);
  EXPECT_FALSE(speeds.solution);
}

TEST(Seeders, HeadOnAndCrossingFamilies) {
  for (const std::string family : {"head-on", "crossing"}) {
    const Scenario s = generated(family, 4, 0);
    for (const auto& seeder : every_seeder()) {
      const SeedResult r = checked_seed(*seeder, s);
      const bool must = seeder->name() == "roundabout" || seeder->name() == "one-at-a-time";
      if (must) {
        EXPECT_TRUE(r.solution) << family << ": " << r.note;
      }
    }
    EXPECT_TRUE(auto_seeds(s)) << family;
  }
  // Head-on partners share a line in opposite directions: no change of speed
  // along it can avoid the meeting.
  EXPECT_FALSE(TwoVelocitySeeder().seed(generated("head-on", 4, 0), kDetector).solution);
  // Crossing routes meet at one point: one speed change each suffices.
  EXPECT_TRUE(seeds(TwoVelocitySeeder(), generated("crossing", 4, 0)));
}

TEST(Seeders, InFlightPresenceIsRespected) {
  for (const std::string family : {"circle", "crossing"}) {
    Scenario s = generated(family, 4, 0);
    s.presence = Presence::in_flight;
    EXPECT_TRUE(seeds(OneAtATimeSeeder(), s)) << family;
    EXPECT_TRUE(auto_seeds(s)) << family;
  }
}

// --------------------------------------------------------------- hand-made

// The shipped routes-2 example (examples/scenarios/routes-2.json): UAV0 flies
// a square's three sides at 1.5 m, 18 m in 18 s; UAV1 crosses it twice,
// south to north along x = 5 from y = 0.5 to 9.5 in 18 s, through an inner
// waypoint 0.1 m higher; they meet on UAV0's first leg at x = 5.
Scenario routes_2() {
  return hand_made("routes-2",
                   {quadrotor("UAV0", {Vec3(2, 2, 1.5), Vec3(8, 2, 1.5), Vec3(8, 8, 1.5), Vec3(2, 8, 1.5)}, 18.0),
                    quadrotor("UAV1", {Vec3(5, 0.5, 1.5), Vec3(5, 5, 1.6), Vec3(5, 9.5, 1.5)}, 18.004444)});
}

TEST(Seeders, MultiWaypointRoutesKeepEveryWaypoint) {
  const Scenario s = routes_2();
  // UAV1 crosses UAV0's first leg (y = 2) and its last (y = 8), both at x = 5,
  // at about t = 3 and t = 15: two conflicts 6 m apart.
  ASSERT_EQ(kDetector.report(s, nominal_plan(s)).size(), 2u);
  for (const auto& seeder : every_seeder()) {
    const SeedResult r = checked_seed(*seeder, s);  // waypoints checked in expect_well_formed
    // The roundabout's ring at their midpoint (5, 5) does not separate them.
    const bool must = seeder->name() != "identity" && seeder->name() != "roundabout";
    if (must) {
      EXPECT_TRUE(r.solution) << r.note;
    }
  }
  // One speed change cannot fit both crossings: UAV0 passes x = 5 at t = 3
  // and t = 15; a first speed that gets UAV1 across y = 2 before it (about
  // 0.75 m/s or more) and across y = 8 before it too leaves 1.1 m for more
  // than 7 s, below speed_min; so two-velocity waits at the start instead.
  const SeedResult two = TwoVelocitySeeder().seed(s, kDetector);
  ASSERT_TRUE(two.solution);
  EXPECT_NE(two.note.find("1 UAV(s) wait"), std::string::npos) << two.note;
}

TEST(Seeders, AUavNotInConflictKeepsItsNominalTrajectoryExactly) {
  Scenario s = head_on_swap();
  // Far from the swap, on its own lane: never near A or B.
  s.uavs.push_back(quadrotor("C", {Vec3(1, 9, 1.0), Vec3(9, 9.5, 2.0)}, 9.0));
  s.uavs.push_back(quadrotor("D", {Vec3(9, 1, 1.0), Vec3(2, 1, 2.5), Vec3(1, 1.5, 2.5)}, 10.0));
  for (const auto& seeder : every_seeder()) {
    const SeedResult r = checked_seed(*seeder, s);
    if (!r.solution) continue;
    EXPECT_TRUE(same_trajectory(traj(*r.solution, 2), nominal_trajectory(s.uavs[2]))) << seeder->name();
    EXPECT_TRUE(same_trajectory(traj(*r.solution, 3), nominal_trajectory(s.uavs[3]))) << seeder->name();
  }
}

// UAV1 starts right on UAV0's route and leaves it slowly northwards:
// UAV0 (1,5)->(9,5) at 2 m/s, UAV1 (5,5)->(5,9) at 0.5 m/s, both at 1.5 m.
// Nominally dx = |4 − 2t| < 1 for t in (1.5, 2.5) and dy = 0.5t < 1 for
// t < 2: a conflict on (1.5, 2).
Scenario leaves_first() {
  return hand_made("leaves-first", {quadrotor("UAV0", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 4.0),
                                    quadrotor("UAV1", {Vec3(5, 5, 1.5), Vec3(5, 9, 1.5)}, 8.0)});
}

TEST(OneAtATime, OrdersByWhoBlocksWhomNotByIndex) {
  const Scenario s = leaves_first();
  // Index order would fail: UAV0 first, flying through UAV1 parked at its start.
  Solution index_order = nominal_plan(s);
  index_order.trajectories[1] = Trajectory4D({{0, Vec3(5, 5, 1.5)}, {4, Vec3(5, 5, 1.5)}, {12, Vec3(5, 9, 1.5)}});
  ASSERT_FALSE(kDetector.report(s, index_order).empty());

  const SeedResult r = checked_seed(OneAtATimeSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_NE(r.note.find("order UAV1, UAV0"), std::string::npos) << r.note;
  // UAV1 first and unobstructed: exactly nominal. UAV0 waits until UAV1 has
  // arrived (t = 8), then flies its 8 m at 2 m/s: arrives at 12.
  EXPECT_TRUE(same_trajectory(traj(*r.solution, 1), nominal_trajectory(s.uavs[1])));
  EXPECT_TRUE(same_trajectory(traj(*r.solution, 0),
                              Trajectory4D({{0, Vec3(1, 5, 1.5)}, {8, Vec3(1, 5, 1.5)}, {12, Vec3(9, 5, 1.5)}})));
}

TEST(OneAtATime, HeadOnSwapLiftsOverTheParkedUavAndWaitsAboveItsGoal) {
  const Scenario s = head_on_swap();
  // Plain turns fail: A reaches its goal, B's start, while B is parked there.
  Solution plain = nominal_plan(s);
  plain.trajectories[1] = Trajectory4D({{0, Vec3(9, 5, 1.5)}, {8, Vec3(9, 5, 1.5)}, {16, Vec3(1, 5, 1.5)}});
  ASSERT_FALSE(kDetector.report(s, plain).empty());

  const SeedResult r = checked_seed(OneAtATimeSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  // A (first by index) climbs where its bounds come within 0.5 + 0.5 + 0.1
  // (lift margin) of B's at x = 9, i.e. at x = 7.9, after 6.9 s at 1 m/s; to
  // B's top 1.55 plus its own depth 0.4 plus 0.1: z = 2.05 (0.55 s); crosses
  // 1.1 m to above its goal (t = 8.55); waits there while B flies its 8 m
  // (8.55 to 16.55); descends 0.55 m (16.55 to 17.1).
  const std::vector<Point4D> expected_a{{0, Vec3(1, 5, 1.5)},     {6.9, Vec3(7.9, 5, 1.5)},  {7.45, Vec3(7.9, 5, 2.05)},
                                        {8.55, Vec3(9, 5, 2.05)}, {16.55, Vec3(9, 5, 2.05)}, {17.1, Vec3(9, 5, 1.5)}};
  const std::vector<Point4D>& a = traj(*r.solution, 0).points();
  ASSERT_EQ(a.size(), expected_a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].t, expected_a[k].t, 1e-9) << k;
    EXPECT_TRUE(near(a[k].p, expected_a[k].p)) << k << ": " << a[k].p.transpose();
  }
  const std::vector<Point4D>& b = traj(*r.solution, 1).points();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_NEAR(b[1].t, 8.55, 1e-9);
  EXPECT_NEAR(b[2].t, 16.55, 1e-9);
}

TEST(OneAtATime, AUavBroughtIntoConflictJoinsTheTurns) {
  // C, not in the nominal conflict of leaves_first, flies through UAV0's
  // start at (1, 5) at t = 6, after UAV0 would have left: nominally clear.
  // In turns UAV0 waits there until t = 8, so C must join the turns.
  Scenario s = leaves_first();
  s.uavs.push_back(quadrotor("C", {Vec3(1, 1, 1.5), Vec3(1, 9, 1.5)}, 12.0));  // at y = 5 at t = 6
  ASSERT_EQ(conflicting_uavs(kDetector.report(s, nominal_plan(s))), (std::vector<int>{0, 1}));
  const SeedResult r = checked_seed(OneAtATimeSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_FALSE(same_trajectory(traj(*r.solution, 2), nominal_trajectory(s.uavs[2])));
}

// ------------------------------------------------------------ two-velocity

TEST(TwoVelocity, TrajectoryOfATwoWaypointRouteIsThePapersVector) {
  // 10 m in 10 s (v0 = 1); change at s = 4 after u1 = 2 (t = 2), then the
  // remaining 6 m in 8 s: u2 = 0.75, arriving at 10.
  const UavSpec u = quadrotor("U", {Vec3(0, 0, 1), Vec3(10, 0, 1)}, 10.0);
  const Trajectory4D t = two_velocity_trajectory(u, 4.0, 2.0, 0.75);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t.points()[1].t, 2.0);
  EXPECT_TRUE(near(t.points()[1].p, Vec3(4, 0, 1)));
  EXPECT_EQ(t.end_time(), 10.0);
}

TEST(TwoVelocity, ChangePointLandsOnItsLegAndKeepsTheWaypoints) {
  // Legs of 4 m and 6 m (L = 10, 10 s); s = 6 at u1 = 1.5 is 2 m up the
  // second leg: corner at 4/1.5 = 2.667 s, change point (4, 2) at 6/1.5 = 4 s,
  // then 4 m at u2 = 4/6 until 10 s.
  const UavSpec u = quadrotor("U", {Vec3(0, 0, 1), Vec3(4, 0, 1), Vec3(4, 6, 1)}, 10.0);
  const Trajectory4D t = two_velocity_trajectory(u, 6.0, 1.5, 4.0 / 6.0);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t.points()[1].t, 4.0 / 1.5, 1e-12);
  EXPECT_TRUE(near(t.points()[1].p, Vec3(4, 0, 1)));
  EXPECT_NEAR(t.points()[2].t, 4.0, 1e-12);
  EXPECT_TRUE(near(t.points()[2].p, Vec3(4, 2, 1)));
  EXPECT_EQ(t.end_time(), 10.0);
  // A change point on a waypoint adds no point.
  EXPECT_EQ(two_velocity_trajectory(u, 4.0, 1.5, 6.0 / (10.0 - 4.0 / 1.5)).size(), 3u);
}

TEST(TwoVelocity, CrossingIsResolvedOnTimeByTheSecondUavAlone) {
  // A west->east and B south->north through (5, 5) at t = 4, 8 m in 8 s.
  const Scenario s = hand_made("cross", {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
                                         quadrotor("B", {Vec3(5, 1, 1.5), Vec3(5, 9, 1.5)}, 8.0)});
  const SeedResult r = checked_seed(TwoVelocitySeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(on_time(s, *r.solution));
  // Equal first conflicts: A (index 0) is fixed first, against nobody, and
  // keeps its speed; B changes speed once around it.
  EXPECT_EQ(speed_change_squared(s.uavs[0], traj(*r.solution, 0)), 0.0);
  EXPECT_GT(speed_change_squared(s.uavs[1], traj(*r.solution, 1)), 0.0);
  EXPECT_EQ(traj(*r.solution, 1).size(), 3u);  // start, change point, goal
  EXPECT_EQ(traj(*r.solution, 0).length(), 8.0);
}

TEST(TwoVelocity, GridParametersAreUsed) {
  // With one change point and two speeds (speed_min, speed_max, plus v0) the
  // cheapest conflict-free pair of the crossing is among three: fewer
  // candidates cannot cost less than the default grid's choice.
  const Scenario s = hand_made("cross", {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
                                         quadrotor("B", {Vec3(5, 1, 1.5), Vec3(5, 9, 1.5)}, 8.0)});
  TwoVelocityOptions coarse;
  coarse.grid_s = 1;
  coarse.grid_u = 2;
  const SeedResult fine = TwoVelocitySeeder().seed(s, kDetector);
  const SeedResult rough = checked_seed(TwoVelocitySeeder(coarse), s);
  ASSERT_TRUE(fine.solution && rough.solution);
  EXPECT_LE(cost_of(s, *fine.solution), cost_of(s, *rough.solution));
  EXPECT_NE(cost_of(s, *fine.solution), cost_of(s, *rough.solution));
}

// ---------------------------------------------------------------- vertical

TEST(Vertical, CrossesAtAnotherHeightOnTimeAlongTheSameGroundTrack) {
  // No single speed change, and no turn-taking on time, separates routes-2's
  // UAVs (UAV1 must pass y = 2 before t = 2 and y = 8 after t = 16);
  // crossing at another height does.
  const Scenario s = routes_2();
  const SeedResult speeds = TwoVelocitySeeder().seed(s, kDetector);
  ASSERT_TRUE(!speeds.solution || !on_time(s, *speeds.solution));
  const SeedResult r = checked_seed(VerticalSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(on_time(s, *r.solution));
  EXPECT_NE(r.note.find("order UAV0, UAV1"), std::string::npos) << r.note;
  // UAV0 is fixed first, against nobody: its nominal path, with a waypoint on
  // the line (the conflict legs' middle), at nominal speed throughout.
  EXPECT_EQ(speed_change_squared(s.uavs[0], traj(*r.solution, 0)), 0.0);
  EXPECT_NEAR(traj(*r.solution, 0).length(), 18.0, 1e-9);
  // UAV1: one waypoint per conflict leg, straight above the route (x = 5),
  // at the same height offset, and each route waypoint at its nominal time.
  const std::vector<Point4D>& q = traj(*r.solution, 1).points();
  ASSERT_EQ(q.size(), 5u);
  const double v0 = s.uavs[1].nominal_speed();
  EXPECT_NEAR(q[2].t, (Vec3(5, 5, 1.6) - Vec3(5, 0.5, 1.5)).norm() / v0, 1e-9);
  EXPECT_DOUBLE_EQ(q[1].p.x(), 5.0);
  EXPECT_DOUBLE_EQ(q[3].p.x(), 5.0);
  const double offset1 = q[1].p.z() - (1.5 + 0.1 * (q[1].p.y() - 0.5) / 4.5);  // above leg 0
  const double offset3 = q[3].p.z() - (1.6 - 0.1 * (q[3].p.y() - 5.0) / 4.5);  // above leg 1
  EXPECT_NEAR(offset1, offset3, 1e-9);
  EXPECT_GE(std::abs(offset1), 0.5 * 0.45 - 1e-9);  // at least one step: half the envelope's height
  // The default encoding (waypoint-speed, one waypoint in every conflict's
  // leg) holds the seed exactly: optimizers that need a vector start from it.
  const Problem problem = make_problem(std::make_shared<const Scenario>(s), std::make_shared<const ExactDetector>(),
                                       ProblemSpec{});
  const std::optional<std::vector<double>> x = problem.encoding().encode(*r.solution);
  ASSERT_TRUE(x.has_value());
  EXPECT_TRUE(same_plan(problem.encoding().decode(*x), *r.solution));
}

TEST(Vertical, SaysWhyWhenTheWorkspaceHasNoRoomAboveOrBelow) {
  Scenario s = routes_2();
  for (UavSpec& u : s.uavs)
    for (Vec3& w : u.waypoints) w.z() = 1.5;
  s.workspace = Workspace{Vec3(0, 0, 1.5), Vec3(10, 10, 1.5 + 1e-3)};
  const SeedResult r = checked_seed(VerticalSeeder(), s);
  EXPECT_FALSE(r.solution);
  EXPECT_NE(r.note.find("no height offset"), std::string::npos) << r.note;
}

TEST(Vertical, CrossingFlowsTakeCruiseLevelsOnTimeNearTheBound) {
  // 50 west->east and 50 south->north UAVs in trains: each leg crosses a
  // whole flow, so a single peak is back at the flow's height before the
  // flow is passed; a cruise level clears it.
  FamilyOptions o = family_options("grid", {{"uavs", 100}, {"size", 48.5}});
  const Scenario s = generate_scenario("grid", o, 0);
  const SeedResult r = checked_seed(VerticalSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(on_time(s, *r.solution));
  EXPECT_NE(r.note.find("on a cruise level"), std::string::npos) << r.note;
  double bound = 0.0;
  for (const UavSpec& u : s.uavs) bound += u.route_length();
  EXPECT_LE(cost_of(s, *r.solution), 1.01 * bound);
}

TEST(Vertical, LevelStepIsUsed) {
  // A finer step finds a smaller sufficient offset; the note says which.
  const Scenario s = routes_2();
  VerticalOptions coarse;
  coarse.level_step = 2.0;
  const SeedResult fine = checked_seed(VerticalSeeder(), s);
  const SeedResult rough = checked_seed(VerticalSeeder(coarse), s);
  ASSERT_TRUE(fine.solution && rough.solution);
  EXPECT_LT(cost_of(s, *fine.solution), cost_of(s, *rough.solution));
  EXPECT_NE(rough.note.find("largest height offset 0.9 m"), std::string::npos) << rough.note;
}

// -------------------------------------------------------------- roundabout

// A fake pass over four UAVs: 2 fails unless it goes first, then 3 fails
// unless it goes before 1.
GreedyPass fake_pass(const std::vector<int>& order) {
  const auto at = [&](int i) { return std::find(order.begin(), order.end(), i) - order.begin(); };
  if (at(2) != 0) return GreedyPass{std::nullopt, 2, "2 boxed in"};
  if (at(3) > at(1)) return GreedyPass{std::nullopt, 3, "3 boxed in"};
  return GreedyPass{Solution{}, -1, ""};
}

TEST(GreedyPasses, TheUavThatFailedGoesFirstUntilAPassCompletes) {
  std::vector<std::vector<int>> tried;
  const SeedResult r = greedy_passes(
      "fake", {0, 1, 2, 3},
      [&](const std::vector<int>& order) {
        tried.push_back(order);
        return fake_pass(order);
      },
      [](const std::vector<int>& order, Solution) {
        std::string ids;
        for (const int i : order) ids += (ids.empty() ? "" : ",") + std::to_string(i);
        return SeedResult{Solution{}, "fake: " + ids};
      });
  ASSERT_TRUE(r.solution.has_value());
  EXPECT_EQ(tried, (std::vector<std::vector<int>>{{0, 1, 2, 3}, {2, 0, 1, 3}, {3, 2, 0, 1}, {2, 3, 0, 1}}));
  EXPECT_EQ(r.note, "fake: 2,3,0,1");
}

TEST(GreedyPasses, StopsWhenTheUavThatFailedIsAlreadyFirstAndGivesTheFirstReason) {
  int passes = 0;
  const SeedResult r = greedy_passes(
      "fake", {0, 1, 2},
      [&](const std::vector<int>&) {
        ++passes;
        return GreedyPass{std::nullopt, 1, passes == 1 ? "first reason" : "later reason"};
      },
      [](const std::vector<int>&, Solution) { return SeedResult{Solution{}, "unexpected"}; });
  EXPECT_FALSE(r.solution.has_value());
  EXPECT_EQ(passes, 2);  // 1 moved to the front once, then it fails first
  EXPECT_EQ(r.note, "fake: first reason");
}

TEST(GreedyPasses, APassPlacesInOrderAgainstThoseFixedSoFarAndNamesThemWhenOneFails) {
  const Scenario s = test::random_scenario(4, 0);
  const Solution nominal = nominal_plan(s);
  std::map<int, std::vector<int>> fixed_when;
  const auto place = [&](int i, PairwiseChecker&, const Solution& plan, const std::vector<int>& fixed) {
    fixed_when[i] = fixed;
    EXPECT_TRUE(test::same_trajectory(plan.trajectories[static_cast<std::size_t>(i)],
                                      nominal.trajectories[static_cast<std::size_t>(i)]));
    return i == 0 ? std::nullopt : std::optional<Trajectory4D>(nominal.trajectories[static_cast<std::size_t>(i)]);
  };
  const GreedyPass failed = greedy_pass(s, ExactDetector(), nominal, {2, 3, 0}, {1}, "nothing", place);
  EXPECT_FALSE(failed.plan.has_value());
  EXPECT_EQ(failed.failed, 0);
  EXPECT_EQ(failed.why, s.uavs[0].id + ": nothing avoids " + id_list(s, {1, 2, 3}));
  EXPECT_EQ(fixed_when[2], (std::vector<int>{1}));
  EXPECT_EQ(fixed_when[3], (std::vector<int>{1, 2}));
  EXPECT_EQ(fixed_when[0], (std::vector<int>{1, 2, 3}));

  const GreedyPass done = greedy_pass(s, ExactDetector(), nominal, {3, 2}, {0, 1}, "nothing", place);
  ASSERT_TRUE(done.plan.has_value());
  EXPECT_TRUE(test::same_trajectories(*done.plan, nominal));
}

TEST(GreedyPasses, FixedUavsAreTheComplementOfTheVariables) {
  const Scenario s = test::random_scenario(5, 0);
  EXPECT_EQ(fixed_uavs(s, {1, 3}), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(fixed_uavs(s, {}), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Roundabout, HeadOnPairCirclesCounterClockwiseOutsideTheRing) {
  const Scenario s = head_on_swap();
  const SeedResult r = checked_seed(RoundaboutSeeder(), s);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(on_time(s, *r.solution));
  EXPECT_NE(r.note.find("at 1x"), std::string::npos) << r.note;
  // Ring at the conflict point (5, 5), radius √2·(0.5 + 0.5)·1.2 / (2 sin(π/2))
  // = 0.8485 m: every vertex is on or outside it.
  const double radius = std::sqrt(2.0) * 1.2 / 2.0;
  for (int i = 0; i < 2; ++i)
    for (const Point4D& p : traj(*r.solution, i).points())
      EXPECT_GE((p.p.head<2>() - Eigen::Vector2d(5, 5)).norm(), radius - 1e-9);
  // Counter-clockwise: the eastbound A passes south of the centre, B north.
  EXPECT_LT(traj(*r.solution, 0).position_at(4.0).y(), 5.0 - radius + 1e-9);
  EXPECT_GT(traj(*r.solution, 1).position_at(4.0).y(), 5.0 + radius - 1e-9);
}

TEST(Roundabout, SaysWhyWhenConflictsDoNotCluster) {
  // One component, two conflicts 7 m apart: A flies y = 5 east at 1 m/s
  // (x = 1.5 at t = 1, x = 8.5 at t = 8); B crosses x = 1.5 northwards at
  // 2 m/s, at y = 5 at t = 1; C leaves at t = 4 and crosses x = 8.5
  // southwards at 1 m/s, at y = 5 at t = 8. Centre (5, 5), spread 3.5 m.
  Scenario s = hand_made("spread", {quadrotor("A", {Vec3(0.5, 5, 1.5), Vec3(9.5, 5, 1.5)}, 9.0),
                                    quadrotor("B", {Vec3(1.5, 3, 1.5), Vec3(1.5, 9, 1.5)}, 3.0),
                                    quadrotor("C", {Vec3(8.5, 9, 1.5), Vec3(8.5, 1, 1.5)}, 12.0)});
  s.uavs[2].start_time = 4.0;
  const std::vector<Conflict> nominal = kDetector.report(s, nominal_plan(s));
  ASSERT_EQ(conflicting_uavs(nominal), (std::vector<int>{0, 1, 2}));
  const SeedResult r = checked_seed(RoundaboutSeeder(), s);
  EXPECT_FALSE(r.solution);
  EXPECT_NE(r.note.find("cluster_radius"), std::string::npos) << r.note;
}

// -------------------------------------------------------------------- auto

TEST(Auto, KeepsThePlanOfEverySeederItRunsInItsOrder) {
  std::vector<Scenario> cases{generated("crossing", 4, 0), generated("circle", 8, 0), routes_2(), leaves_first()};
  for (int k = 0; k < 6; ++k) cases.push_back(generated("random", 5, k));
  std::set<std::string> kept;
  for (const Scenario& s : cases) {
    std::string note;
    const std::vector<FoundPlan> plans = checked_auto(s, &note);
    ASSERT_FALSE(plans.empty()) << s.name;
    const std::vector<std::string>& order = auto_order(s.size());
    std::size_t at = 0;
    for (const FoundPlan& plan : plans) {
      kept.insert(plan.seeder);
      // In auto's order, and exactly the plan that seeder gives alone.
      while (at < order.size() && order[at] != plan.seeder) ++at;
      ASSERT_LT(at, order.size()) << plan.seeder << " out of order on " << s.name;
      const SeedResult alone = make_seeder(plan.seeder)->seed(s, kDetector);
      ASSERT_TRUE(alone.solution) << plan.seeder;
      for (int i = 0; i < s.size(); ++i)
        EXPECT_TRUE(same_trajectory(traj(plan.solution, i), traj(*alone.solution, i))) << plan.seeder << " " << s.name;
    }
    // A seeder that gives a plan alone is among the plans unless auto skipped it.
    for (const std::string& name : order) {
      const bool skipped = note.find(name + ": not run") != std::string::npos;
      const bool found = std::any_of(plans.begin(), plans.end(), [&](const FoundPlan& p) { return p.seeder == name; });
      if (!skipped) {
        EXPECT_EQ(found, make_seeder(name)->seed(s, kDetector).solution.has_value()) << name << " on " << s.name;
      }
    }
  }
  EXPECT_GE(kept.size(), 3u);  // the cases are chosen so that several seeders succeed
}

TEST(Auto, ConflictFreeScenarioGivesTheNominalPlan) {
  const Scenario s = hand_made("apart", {quadrotor("A", {Vec3(1, 1, 1.5), Vec3(9, 1, 1.5)}, 8.0),
                                         quadrotor("B", {Vec3(1, 9, 1.5), Vec3(9, 9, 1.5)}, 8.0)});
  for (const auto& seeder : every_seeder()) {
    const SeedResult r = checked_seed(*seeder, s);
    ASSERT_TRUE(r.solution) << seeder->name();
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(same_trajectory(traj(*r.solution, i), nominal_trajectory(s.uavs[i])));
  }
  // The nominal plan is the cheapest there is: auto stops at it.
  const std::vector<FoundPlan> plans = checked_auto(s);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans.front().seeder, "identity");
  EXPECT_FALSE(IdentitySeeder().seed(head_on_swap(), kDetector).solution);
}

// ------------------------------------------------------------- determinism

TEST(Seeders, SameInputGivesIdenticalOutput) {
  const std::vector<Scenario> cases{generated("random", 5, 3), generated("circle", 8, 0), routes_2()};
  for (const auto& seeder : every_seeder())
    for (const Scenario& s : cases) {
      const SeedResult a = seeder->seed(s, kDetector);
      const SeedResult b = make_seeder(seeder->name())->seed(s, kDetector);
      EXPECT_EQ(a.note, b.note);
      ASSERT_EQ(a.solution.has_value(), b.solution.has_value());
      if (!a.solution) continue;
      for (int i = 0; i < s.size(); ++i)
        EXPECT_TRUE(same_trajectory(traj(*a.solution, i), traj(*b.solution, i))) << seeder->name() << " " << s.name;
    }
}

// ----------------------------------------------------------------- catalog

TEST(SeederCatalog, NamesParametersAndErrors) {
  std::vector<std::string> names;
  for (const ComponentInfo& info : seeder_catalog()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.doc.empty());
    if (info.name != "auto") {
      EXPECT_EQ(make_seeder(info.name)->name(), info.name);
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"identity", "one-at-a-time", "two-velocity", "vertical", "roundabout",
                                            "priority", "auto"}));

  const std::unique_ptr<Seeder> tv = make_seeder("two-velocity", unchecked({{"grid_s", 5}, {"grid_u", 7}}));
  const auto* two = dynamic_cast<const TwoVelocitySeeder*>(tv.get());
  ASSERT_NE(two, nullptr);
  EXPECT_EQ(two->options().grid_s, 5);
  EXPECT_EQ(two->options().grid_u, 7);

  try {
    make_seeder("hover");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("identity, one-at-a-time, two-velocity, vertical, roundabout, priority, auto"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make_seeder("roundabout", unchecked({{"grid_s", 5}})), InputError);
  EXPECT_THROW(make_seeder("two-velocity", unchecked({{"grid_s", 0}})), InputError);
  EXPECT_THROW(make_seeder("two-velocity", unchecked({{"grid_u", 2.5}})), InputError);
  // auto takes every seeder's parameters, but is no Seeder: run_seeders() runs it.
  EXPECT_THROW(make_seeder("auto"), InputError);
  std::string note;
  EXPECT_FALSE(run_seeders("auto", routes_2(), kDetector, {{"grid_s", 5}, {"ring_margin", 0.5}, {"lift_margin", 0.2}},
                           std::chrono::steady_clock::now(), std::nullopt, {}, note)
                   .empty());
  EXPECT_THROW(run_seeders("auto", routes_2(), kDetector, {{"grid_z", 5}}, std::chrono::steady_clock::now(),
                           std::nullopt, {}, note),
               InputError);
  // Its description is the order run_seeders() follows.
  EXPECT_NE(component_of(seeder_catalog(), "seeder", "auto").doc.find(joined_names(auto_order(5))), std::string::npos);
}

}  // namespace
}  // namespace deconflict
