// Resolution by parts: the conflict graph's components, the detector of a
// sub-problem (fixed moving obstacles, no obstacle pair counted), the
// decomposed solve on generated swarms (conflict-free, on time, UAVs out of
// conflict untouched, the same result on one thread and on two), and a part
// that one-at-a-time cannot fit among its obstacles being merged with the
// one that blocks it.
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "detectors/obstacles.hpp"
#include "generators/families.hpp"
#include "seeders/seed_tools.hpp"
#include "solver/decompose.hpp"
#include "solver/parts.hpp"
#include "solver/pass_budget.hpp"
#include "solver/solve.hpp"
#include "solver/uav_sets.hpp"
#include "solver/whole_plan.hpp"
#include "tests/conflict_checks.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace deconflict {
namespace {

TEST(PassBudget, APassLeavesATenthForTheNextAndPartsShareByUavs) {
  Budget whole;
  whole.evaluations = 1000;
  whole.iterations = 7;
  const std::optional<PassShare> first = pass_share(whole, 0, std::nullopt, 10.0, false);
  ASSERT_TRUE(first.has_value());
  EXPECT_DOUBLE_EQ(*first->evaluations, 900.0);
  EXPECT_FALSE(wave_end(*first, 5.0).has_value());
  const std::optional<Budget> part = part_budget(whole, *first, std::nullopt, 2.0, 5.0, 2);
  ASSERT_TRUE(part.has_value());
  EXPECT_EQ(*part->evaluations, 180);
  EXPECT_EQ(*part->iterations, 7);
  EXPECT_FALSE(part->time_s.has_value());
  const std::optional<PassShare> last = pass_share(whole, 400, std::nullopt, 10.0, true);
  ASSERT_TRUE(last.has_value());
  EXPECT_DOUBLE_EQ(*last->evaluations, 600.0);
  EXPECT_FALSE(pass_share(whole, 1000, std::nullopt, 10.0, true).has_value());  // spent
  const std::optional<PassShare> thin = pass_share(whole, 995, std::nullopt, 100.0, true);
  ASSERT_TRUE(thin.has_value());
  EXPECT_FALSE(part_budget(whole, *thin, std::nullopt, 1.0, 100.0, 1).has_value());  // under one evaluation
}

TEST(PassBudget, WavesEndAtTheirShareOfThePassAndAnUnlimitedPartGetsThePapersRun) {
  Budget whole;
  const auto deadline = PassClock::now() + std::chrono::seconds(100);
  const std::optional<PassShare> share = pass_share(whole, 0, deadline, 4.0, false);
  ASSERT_TRUE(share.has_value() && share->end.has_value());
  EXPECT_FALSE(share->evaluations.has_value());
  EXPECT_NEAR(std::chrono::duration<double>(*share->end - share->start).count(), 90.0, 0.1);
  const std::optional<PassClock::time_point> half = wave_end(*share, 2.0);
  ASSERT_TRUE(half.has_value());
  EXPECT_NEAR(std::chrono::duration<double>(*half - share->start).count(), 45.0, 0.1);
  // A part of 1 of the wave's 2 UAVs on 2 threads: the wave's time left.
  const std::optional<Budget> part = part_budget(whole, *share, half, 2.0, 2.0, 1);
  ASSERT_TRUE(part.has_value() && part->time_s.has_value());
  EXPECT_NEAR(*part->time_s, 45.0, 0.5);
  // A part of most of its wave's UAVs: still not past the wave's end.
  const std::optional<Budget> most = part_budget(whole, *share, half, 2.0, 2.0, 2);
  ASSERT_TRUE(most.has_value() && most->time_s.has_value());
  EXPECT_NEAR(*most->time_s, 45.0, 0.5);
  const std::optional<Budget> unlimited = part_budget(whole, PassShare{}, std::nullopt, 1.0, 1.0, 1);
  ASSERT_TRUE(unlimited.has_value());
  EXPECT_EQ(*unlimited->iterations, 100);
}

using test::by_pair;
using test::expect_same_conflicts;
using test::same_trajectories;
using test::same_trajectory;

// A cube of side 1 m: two UAVs overlap while their centres are less than
// 1 m apart on every axis.
Envelope unit_cube() { return Envelope({Box{Vec3::Zero(), Vec3::Constant(0.5)}}); }

UavSpec straight(const std::string& id, const Vec3& from, const Vec3& to, double start, double eta) {
  UavSpec u;
  u.id = id;
  u.start_time = start;
  u.waypoints = {from, to};
  u.eta = eta;
  u.speed_min = 0.3;
  u.speed_max = 2.0;
  u.envelope = unit_cube();
  return u;
}

Scenario with_uavs(std::vector<UavSpec> uavs, const Vec3& max = Vec3(20, 20, 3)) {
  Scenario sc;
  sc.name = "hand";
  sc.workspace = Workspace{Vec3::Zero(), max};
  sc.uavs = std::move(uavs);
  return sc;
}

Scenario swarm(int uavs, int index = 0) {
  return generate_scenario("random",
                           family_options("random", {{"uavs", uavs}, {"seed", 3}, {"route_length", 20.0}}), index);
}

// The ids of every UAV some part of the decomposed run ever held.
std::set<std::string> ids_in_parts(const SolutionRecord& rec) {
  std::set<std::string> ids;
  for (const auto& entry : rec.extra.at("components"))
    for (const auto& id : entry.at("uavs")) ids.insert(id.get<std::string>());
  return ids;
}

SolveOptions by_parts(long long iterations) {
  SolveOptions o;
  o.optimizer = "pso";  // what these tests follow part by part
  o.decompose = "on";
  o.budget.iterations = iterations;
  o.seed = 7;
  return o;
}

TEST(Decompose, ComponentsAreTheConnectedPiecesOfTheConflictGraph) {
  // Edges 4-2, 0-2, 3-1 over 6 UAVs: {0, 2, 4} and {1, 3}; UAV 5 meets nobody.
  const std::vector<Conflict> conflicts{{2, 4, 0.0, 1.0, 0.1}, {0, 2, 3.0, 4.0, 0.1}, {1, 3, 1.0, 2.0, 0.1}};
  const std::vector<std::vector<int>> parts = conflict_components(6, conflicts);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(parts[1], (std::vector<int>{1, 3}));
  EXPECT_TRUE(conflict_components(6, {}).empty());
  EXPECT_THROW(conflict_components(3, {{1, 3, 0.0, 1.0, 0.1}}), InputError);
}

TEST(Decompose, PartSeedsDependOnTheUserSeedAndTheFirstUavOnly) {
  EXPECT_EQ(part_seed(1, 17), part_seed(1, 17));
  EXPECT_NE(part_seed(1, 17), part_seed(1, 18));
  EXPECT_NE(part_seed(1, 17), part_seed(2, 17));
}

// A flies east along y = 10 during [0, 10] at 1 m/s, at (t, 10); O, an
// obstacle, flies north along x = 5 at (5, 5 + t), so they are (t - 5,
// 5 - t) apart horizontally: both below 1 m for t in (4, 6), deepest (1 m,
// every axis) at t = 5. O2, a second obstacle, hovers at (5, 4.5): O is
// within 1 m of it while 0.5 + t < 1, i.e. before t = 0.5; A stays 5.5 m
// from it.
struct CrossingWithObstacles {
  Scenario sc = with_uavs({straight("A", {0, 10, 1}, {10, 10, 1}, 0, 10), straight("O", {5, 5, 1}, {5, 15, 1}, 0, 10),
                           straight("O2", {5, 4.5, 1}, {5, 4.5001, 1}, 0, 10)});
  std::shared_ptr<const ObstacleDetector> detector;
  Solution parked;  // what a sub-problem's solution says: the obstacles parked far away

  CrossingWithObstacles() {
    const Solution nominal = nominal_plan(sc);
    detector = std::make_shared<const ObstacleDetector>(
        std::make_shared<const ExactDetector>(),
        std::vector<FixedTrajectory>{{"O", nominal.trajectories[1]}, {"O2", nominal.trajectories[2]}});
    parked = nominal;
    parked.trajectories[1] = parked_at(Vec3(19, 19, 1), 0, 10);
    parked.trajectories[2] = parked_at(Vec3(19, 1, 1), 0, 10);
  }
};

TEST(Decompose, ObstaclesFlyTheirFixedTrajectoriesAndNeverConflictWithEachOther) {
  const CrossingWithObstacles c;
  // The plain detector sees O far away; O and O2 do meet (before t = 0.5).
  EXPECT_TRUE(ExactDetector().report(c.sc, c.parked).empty());
  const std::vector<Conflict> all = ExactDetector().report(c.sc, nominal_plan(c.sc));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].a, 1);
  EXPECT_EQ(all[1].b, 2);

  const std::vector<Conflict> seen = c.detector->report(c.sc, c.parked);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].a, 0);
  EXPECT_EQ(seen[0].b, 1);
  EXPECT_NEAR(seen[0].t_begin, 4.0, 1e-9);
  EXPECT_NEAR(seen[0].t_end, 6.0, 1e-9);
  EXPECT_NEAR(seen[0].penetration, 1.0, 1e-9);
  EXPECT_TRUE(c.detector->any_conflict(c.sc, c.parked));
  EXPECT_DOUBLE_EQ(c.detector->severity(c.sc, c.parked), conflict_severity(seen));
  EXPECT_EQ(c.detector->report_for(c.sc, c.parked, 1).size(), 1u);  // O's conflict with O2 is not reported
  EXPECT_TRUE(c.detector->report_for(c.sc, c.parked, 2).empty());
  EXPECT_TRUE(c.detector->is_obstacle("O2"));
  EXPECT_FALSE(c.detector->is_obstacle("A"));

  // A seeder's pair sub-scenario, in another order: recognised by id.
  Solution pair;
  pair.trajectories = {c.parked.trajectories[1], c.parked.trajectories[0]};
  const std::vector<Conflict> in_pair = c.detector->report(sub_scenario(c.sc, {1, 0}), pair);
  ASSERT_EQ(in_pair.size(), 1u);
  EXPECT_NEAR(in_pair[0].t_begin, 4.0, 1e-9);
  // Two obstacles alone: nothing of this sub-problem's.
  Solution obstacles;
  obstacles.trajectories = {c.parked.trajectories[1], c.parked.trajectories[2]};
  EXPECT_FALSE(c.detector->any_conflict(sub_scenario(c.sc, {1, 2}), obstacles));
}

TEST(Decompose, ExactActiveQueriesMatchTheFilteredReport) {
  // 20 active UAVs out of 60 (every pair with one tested directly) and 100 of
  // 200 (the broad phase over all, then filtered).
  for (const auto& [uavs, stride] : {std::pair<int, int>{60, 3}, std::pair<int, int>{200, 2}}) {
    const Scenario sc = swarm(uavs);
    const Solution nominal = nominal_plan(sc);
    const ExactDetector exact;
    std::vector<char> active(static_cast<std::size_t>(sc.size()), 0);
    for (std::size_t i = 0; i < active.size(); i += static_cast<std::size_t>(stride)) active[i] = 1;
    const std::vector<Conflict> fast = exact.report_active(sc, nominal, active);
    // The base class's default: the full report without inactive pairs.
    const std::vector<Conflict> filtered = exact.Detector::report_active(sc, nominal, active);
    SCOPED_TRACE(uavs);
    expect_same_conflicts(fast, filtered);
    EXPECT_FALSE(fast.empty()) << uavs;
    EXPECT_LT(fast.size(), exact.report(sc, nominal).size()) << uavs;
    EXPECT_DOUBLE_EQ(exact.severity_active(sc, nominal, active), conflict_severity(fast));
    EXPECT_EQ(exact.any_conflict_active(sc, nominal, active), !fast.empty());
    EXPECT_FALSE(exact.any_conflict_active(sc, nominal, std::vector<char>(active.size(), 0)));
  }
}

TEST(Decompose, OptionsChooseByPartsAboveTwelveUavs) {
  SolveOptions o;
  EXPECT_FALSE(decomposes(o, 12));
  EXPECT_TRUE(decomposes(o, 13));
  o.all_uavs = true;
  EXPECT_FALSE(decomposes(o, 500));
  o.all_uavs = false;
  o.decompose = "on";
  EXPECT_TRUE(decomposes(o, 2));
  o.decompose = "off";
  EXPECT_FALSE(decomposes(o, 500));
  o.decompose = "sometimes";
  EXPECT_THROW(check_solve_options(o), InputError);
  o.decompose = "on";
  o.all_uavs = true;
  EXPECT_THROW(check_solve_options(o), InputError);
}

void expect_resolved(const Scenario& sc, const SolveResult& r) {
  EXPECT_TRUE(r.record.feasible) << sc.name;
  EXPECT_TRUE(r.record.on_time) << sc.name;
  EXPECT_TRUE(r.record.conflicts.empty()) << sc.name;
  // Checked again from scratch, apart from what the record says.
  EXPECT_TRUE(ExactDetector(0).report(sc, r.record.solution).empty()) << sc.name;
  const CostBreakdown cost = evaluate_cost(sc, r.record.solution, 0.0);
  EXPECT_EQ(cost.collision, 0.0) << sc.name;
  EXPECT_TRUE(on_time(sc, r.record.solution)) << sc.name;
  EXPECT_NEAR(cost.total(), r.record.cost.total(), 1e-6 * cost.total()) << sc.name;
  ASSERT_TRUE(r.summary.seed_cost.has_value()) << sc.name;
  EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
  ASSERT_TRUE(r.summary.first_feasible_s.has_value()) << sc.name;
  EXPECT_LE(*r.summary.first_feasible_s, r.summary.wall_s) << sc.name;
  // The anytime record of the whole: feasible from its first entry, improving.
  ASSERT_FALSE(r.record.trace.empty()) << sc.name;
  EXPECT_TRUE(r.record.trace.front().feasible) << sc.name;
  for (std::size_t k = 1; k < r.record.trace.size(); ++k)
    EXPECT_LT(r.record.trace[k].cost, r.record.trace[k - 1].cost) << sc.name;
  EXPECT_NEAR(r.record.trace.back().cost, r.record.cost.total(), 1e-9 * r.record.cost.total()) << sc.name;
}

TEST(Decompose, FiftyAndTwoHundredUavSwarmsEndConflictFreeAndOnTime) {
  for (const int uavs : {50, 200}) {
    const Scenario sc = swarm(uavs);
    ASSERT_GT(ExactDetector().report(sc, nominal_plan(sc)).size(), 5u) << sc.name;
    const SolveResult r = solve(sc, by_parts(30));
    expect_resolved(sc, r);
    EXPECT_GE(r.summary.components, 3) << sc.name;
    EXPECT_EQ(r.record.extra.at("decompose"), true);
  }
}

TEST(Decompose, UavsInNoConflictKeepTheirNominalTrajectoryExactly) {
  const Scenario sc = swarm(200, 1);
  const SolveResult r = solve(sc, by_parts(10));
  const std::set<std::string> touched = ids_in_parts(r.record);
  const Solution nominal = nominal_plan(sc);
  int untouched = 0;
  for (int i = 0; i < sc.size(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (touched.count(sc.uavs[u].id) != 0) continue;
    ++untouched;
    EXPECT_TRUE(same_trajectory(r.record.solution.trajectories[u], nominal.trajectories[u])) << sc.uavs[u].id;
  }
  // About a quarter of a swarm at this density is in a conflict.
  EXPECT_GT(untouched, sc.size() / 2);
  // And every UAV in a nominal conflict was in some part.
  for (const Conflict& c : ExactDetector().report(sc, nominal)) {
    EXPECT_EQ(touched.count(sc.uavs[static_cast<std::size_t>(c.a)].id), 1u);
    EXPECT_EQ(touched.count(sc.uavs[static_cast<std::size_t>(c.b)].id), 1u);
  }
}

SolveResult on_threads(std::size_t threads, const Scenario& sc, const SolveOptions& o) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return solve(sc, o);
}

Scenario dense_forty() {
  return generate_scenario(
      "random", family_options("random", {{"uavs", 40}, {"size", 40}, {"seed", 4}, {"route_length", 20.0}}), 1);
}

TEST(Decompose, TheSameSeedGivesTheSameSolutionOnOneThreadAndOnTwo) {
  // A swarm at the size law's density, and a dense one whose parts merge,
  // split and regroup.
  for (const auto& [sc, by_evaluations] :
       {std::pair<Scenario, bool>{swarm(120, 2), false}, std::pair<Scenario, bool>{swarm(120, 2), true},
        std::pair<Scenario, bool>{dense_forty(), false}}) {
    SolveOptions o = by_parts(8);
    // Seeds the optimizers improve on a lot, so that the plan depends on
    // every draw (the default's vertical seeds are often near the optimum).
    o.seeder = "two-velocity";
    if (by_evaluations) {
      o.budget.iterations.reset();
      o.budget.evaluations = 20000;
    }
    const SolveResult one = on_threads(1, sc, o);
    const SolveResult two = on_threads(2, sc, o);
    EXPECT_TRUE(same_trajectories(one.record.solution, two.record.solution));
    EXPECT_EQ(one.record.cost.total(), two.record.cost.total());
    EXPECT_EQ(one.summary.evaluations, two.summary.evaluations);
    EXPECT_EQ(one.summary.components, two.summary.components);
    if (by_evaluations) {
      EXPECT_LE(one.summary.evaluations, 20000);
    }
    // Another seed is another result (the parts' optimizers draw from it).
    o.seed = 8;
    EXPECT_FALSE(same_trajectories(one.record.solution, on_threads(2, sc, o).record.solution));
  }
}

TEST(Decompose, APartLeftLateIsMadeOnTimeUavByUavAndWithWhatBlocksIt) {
  // 40 UAVs on a 40 m square, denser than the size law: three components
  // whose seeds do not fit grow into one part of 25 UAVs, seeded by
  // one-at-a-time (taking turns, so late; `auto` would give the planner's
  // on-time seed); PSO cannot undo that for 25 UAVs at once, but UAV by UAV
  // (with the UAVs in their way) it can. (lns, which big parts get by
  // default, makes the joint run on time: see the next test.)
  const Scenario sc = dense_forty();
  SolveOptions o = by_parts(30);
  o.seeder = "one-at-a-time";
  o.lns_parts_from = 0;
  const SolveResult r = solve(sc, o);
  expect_resolved(sc, r);
  bool late_joint_run = false;
  int singles = 0;
  for (const auto& entry : r.record.extra.at("components")) {
    if (entry.at("phase") != "optimize") continue;
    late_joint_run = late_joint_run || (entry.at("uavs").size() >= 20 && !entry.at("accepted").get<bool>());
    singles += entry.at("uavs").size() == 1 && entry.at("accepted").get<bool>() ? 1 : 0;
  }
  EXPECT_TRUE(late_joint_run);
  EXPECT_GE(singles, 10);
  EXPECT_LT(r.record.cost.total(), 0.1 * *r.summary.seed_cost);  // the seed is tens of thousands late
}

TEST(Decompose, ABigPartGoesToLnsWhichMakesItOnTimeAtOnce) {
  const Scenario sc = dense_forty();
  SolveOptions o = by_parts(30);
  o.seeder = "one-at-a-time";
  const SolveResult r = solve(sc, o);
  expect_resolved(sc, r);
  bool joint_run_accepted = false;
  for (const auto& entry : r.record.extra.at("components"))
    if (entry.at("phase") == "optimize" && entry.at("uavs").size() >= 20)
      joint_run_accepted = joint_run_accepted || entry.at("accepted").get<bool>();
  EXPECT_TRUE(joint_run_accepted);
  EXPECT_LT(r.record.cost.total(), 0.1 * *r.summary.seed_cost);
}

TEST(Decompose, ANominalPlanWithoutConflictIsReturnedAsItIs) {
  const Scenario sc = with_uavs({straight("A", {1, 1, 1}, {9, 1, 1}, 0, 8), straight("B", {1, 9, 1}, {9, 9, 1}, 0, 8)});
  const SolveResult r = solve(sc, by_parts(10));
  EXPECT_TRUE(same_trajectories(r.record.solution, nominal_plan(sc)));
  EXPECT_TRUE(r.record.feasible);
  EXPECT_EQ(r.summary.components, 0);
  EXPECT_TRUE(r.record.extra.at("components").empty());
}

TEST(Decompose, ByPartsAndMonolithicBothResolveAPaperScenario) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 2}}), 0);
  SolveOptions o = by_parts(20);
  const SolveResult parts = solve(sc, o);
  o.decompose = "off";
  const SolveResult whole = solve(sc, o);
  EXPECT_TRUE(parts.record.feasible);
  EXPECT_TRUE(whole.record.feasible);
  EXPECT_GE(parts.summary.components, 1);
  EXPECT_EQ(whole.summary.components, 0);
}

// A1 and A2 swap ends along y = 5 (head on at x = 6, t = 5). C, in no
// conflict, flies north along x = 6 during [6, 10.5] and then hovers at
// (6, 5), on their corridor: the nominal plan never meets it (both have
// passed x = 6 at t = 5), but one-at-a-time makes one of them fly late
// through x = 6, into C. Among its obstacles the pair has no one-at-a-time
// plan; alone it has one, which meets C: C is the blocking neighbour, and
// the part merged with it (C then takes its turn too) has a plan.
std::vector<UavSpec> blocked_pair() {
  return {straight("A1", {1, 5, 1.5}, {11, 5, 1.5}, 0, 10), straight("A2", {11, 5, 1.5}, {1, 5, 1.5}, 0, 10),
          straight("C", {6, 0.5, 1.5}, {6, 5, 1.5}, 6, 10.5)};
}

SolveOptions one_at_a_time_only() {
  SolveOptions o;
  o.decompose = "on";
  o.seeder = "one-at-a-time";
  o.optimizer = "none";
  return o;
}

std::vector<std::string> ids_of(const nlohmann::json& entry) {
  std::vector<std::string> ids;
  for (const auto& id : entry.at("uavs")) ids.push_back(id.get<std::string>());
  return ids;
}

TEST(Decompose, APartOneAtATimeCannotFitIsMergedWithTheUavBlockingIt) {
  const Scenario sc = with_uavs(blocked_pair(), Vec3(12, 12, 3));
  // Only A1 and A2 conflict in the nominal plan.
  ASSERT_EQ(conflict_components(sc.size(), ExactDetector().report(sc, nominal_plan(sc))),
            (std::vector<std::vector<int>>{{0, 1}}));
  const SolveResult r = solve(sc, one_at_a_time_only());
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty());
  const nlohmann::json& parts = r.record.extra.at("components");
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(ids_of(parts[0]), (std::vector<std::string>{"A1", "A2"}));
  EXPECT_FALSE(parts[0].at("accepted").get<bool>());
  EXPECT_EQ(parts[0].at("note"), "blocked: merged with C");
  EXPECT_EQ(ids_of(parts[1]), (std::vector<std::string>{"A1", "A2", "C"}));
  EXPECT_TRUE(parts[1].at("accepted").get<bool>());
  EXPECT_EQ(r.summary.components, 1);
}

TEST(Decompose, APartBlockedByAnotherPartsUavIsMergedWithThatPart) {
  // D crosses C's path at (6, 1.5) at t = 7, 3.5 m from the corridor: the
  // nominal plan has two parts, {A1, A2} and {C, D}, solved in one wave;
  // the pair is blocked by C, so both parts become one.
  std::vector<UavSpec> uavs = blocked_pair();
  uavs.push_back(straight("D", {3, 1.5, 1.5}, {9, 1.5, 1.5}, 4, 10));
  const Scenario sc = with_uavs(uavs, Vec3(12, 12, 3));
  ASSERT_EQ(conflict_components(sc.size(), ExactDetector().report(sc, nominal_plan(sc))),
            (std::vector<std::vector<int>>{{0, 1}, {2, 3}}));
  const SolveResult r = solve(sc, one_at_a_time_only());
  EXPECT_TRUE(r.record.feasible);
  const nlohmann::json& parts = r.record.extra.at("components");
  ASSERT_FALSE(parts.empty());
  EXPECT_EQ(parts.front().at("note"), "blocked: merged with C");
  EXPECT_EQ(ids_of(parts.back()), (std::vector<std::string>{"A1", "A2", "C", "D"}));
  EXPECT_TRUE(parts.back().at("accepted").get<bool>());
  EXPECT_EQ(r.summary.components, 1);
}

SolveOptions priority_only() {
  SolveOptions o = one_at_a_time_only();
  o.seeder = "priority";
  return o;
}

TEST(Decompose, ThePlannerFitsAPartAmongObstaclesThatMoveWithoutMerging) {
  // The part {A1, A2} of the case above, where one-at-a-time needs C merged
  // in: the planner takes C as the moving obstacle it is and fits the pair
  // around it (C keeps its nominal trajectory).
  const Scenario sc = with_uavs(blocked_pair(), Vec3(12, 12, 3));
  const SolveResult r = solve(sc, priority_only());
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty());
  const nlohmann::json& parts = r.record.extra.at("components");
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(ids_of(parts[0]), (std::vector<std::string>{"A1", "A2"}));
  EXPECT_TRUE(parts[0].at("accepted").get<bool>());
  EXPECT_TRUE(same_trajectory(r.record.solution.trajectories[2], nominal_trajectory(sc.uavs[2])));
}

TEST(Decompose, WithThePlannerPartsWhoseObstaclesAreReplannedStaySeparate) {
  // Both parts change their UAVs, so each part's obstacles (C for the pair,
  // A1 and A2 for {C, D}) move differently from what the other part saw:
  // accepted plans are re-checked against the whole, and none is merged.
  std::vector<UavSpec> uavs = blocked_pair();
  uavs.push_back(straight("D", {3, 1.5, 1.5}, {9, 1.5, 1.5}, 4, 10));
  const Scenario sc = with_uavs(uavs, Vec3(12, 12, 3));
  const SolveResult r = solve(sc, priority_only());
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty());
  for (const auto& part : r.record.extra.at("components"))
    EXPECT_LE(part.at("uavs").size(), 2u) << part.dump();
  EXPECT_EQ(r.summary.components, 2);
}

TEST(Decompose, DenseSideToSideTrafficIsConflictFreeFromItsSeeds) {
  // The paper's family at 50 UAVs on half the density-preserving side,
  // resolved by parts with the default seeders and no optimizer.
  const Scenario sc =
      generate_scenario("random", family_options("random", {{"uavs", 50}, {"size", 15.8}, {"seed", 1}}), 0);
  SolveOptions o;
  o.optimizer = "none";
  const SolveResult r = solve(sc, o);
  EXPECT_TRUE(r.record.feasible) << r.summary.seed_note;
  EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty());
  EXPECT_GE(r.summary.components, 1);
}

}  // namespace
}  // namespace deconflict

namespace deconflict {
namespace {

// The paper's side-to-side traffic at 300 UAVs: every part is seeded, the
// smallest first, by the planner against the whole plan, before any part
// is optimised, and the whole is conflict-free from the seeding on.
TEST(Decompose, EveryPartIsSeededSmallestFirstBeforeAnyIsOptimised) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 300}, {"seed", 1}}), 0);
  SolveOptions o = by_parts(5);
  const SolveResult r = solve(sc, o);
  ASSERT_TRUE(r.record.feasible) << r.summary.seed_note;
  EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty());
  std::size_t last_size = 0;
  bool optimising = false;
  int seeds = 0;
  int sizes = 0;
  for (const auto& entry : r.record.extra.at("components")) {
    const std::string phase = entry.at("phase").get<std::string>();
    if (phase == "optimize") {
      optimising = true;
      continue;
    }
    EXPECT_FALSE(optimising) << "a part was seeded after optimisation began";
    const std::size_t size = entry.at("uavs").size();
    EXPECT_GE(size, last_size);
    sizes += size != last_size ? 1 : 0;
    last_size = size;
    EXPECT_EQ(entry.value("origin", ""), "priority (whole plan)");
    ++seeds;
  }
  EXPECT_TRUE(optimising);
  EXPECT_GE(seeds, 10);
  EXPECT_GE(sizes, 3);  // parts of several sizes, in order
}

// The budget caps the seeding too: a swarm whose parts take far longer to
// seed than the budget ends soon after it, saying which parts it left.
TEST(Decompose, TheTimeBudgetEndsTheSeedingOfManyParts) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 1000}, {"seed", 1}}), 0);
  SolveOptions o;
  o.decompose = "on";
  o.optimizer = "none";
  o.budget.time_s = 0.02;
  const SolveResult r = solve(sc, o);
  EXPECT_NE(r.summary.seed_note.find("parts not seeded before the budget ended"), std::string::npos)
      << r.summary.seed_note;
  EXPECT_FALSE(r.record.feasible);
  // Seeding all of them takes about 1 s on one core; the bound is generous
  // for a loaded machine.
  EXPECT_LT(r.summary.wall_s, 0.02 + 0.8);
}

// An evaluation budget holds across the parts: each gets its share, and a
// part whose share is under one evaluation waits instead of taking one. (A
// budget under the number of parts cannot hold: each part's first plan is
// always taken, as a monolithic run's first seed is.)
TEST(Decompose, AnEvaluationBudgetHoldsAcrossParts) {
  for (const long long budget : {15LL, 30LL, 300LL}) {
    const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 40}, {"size", 40.0}}), 1);
    SolveOptions o;
    o.decompose = "on";
    o.budget.evaluations = budget;
    const SolveResult r = solve(sc, o);
    EXPECT_TRUE(r.record.feasible);
    EXPECT_LE(r.summary.evaluations, budget);
    EXPECT_GE(r.summary.evaluations, budget * 6 / 10);
  }
}


// The pieces the resolution by parts is made of (solver/whole_plan.hpp,
// solver/parts.hpp), on a swarm whose nominal plan has several components.
using decompose_detail::contains;
using decompose_detail::OwnPlan;
using decompose_detail::Parts;
using decompose_detail::WholePlan;

// UAV i's current trajectory in `whole`, `delay` seconds later throughout.
Trajectory4D delayed(const WholePlan& whole, int i, double delay) {
  Trajectory4D t = whole.trajectory(i);
  for (Point4D& p : t.points()) p.t += delay;
  return t;
}

double terms_of(const WholePlan& whole, const std::vector<int>& uavs) {
  double sum = 0.0;
  for (const int i : uavs) sum += whole.term(i);
  return sum;
}

TEST(DecomposeParts, APlansMisfitsAreTheSameByTheNearIndexAndByThePlanIndex) {
  const Scenario sc = swarm(60);
  const WholePlan near(sc);
  WholePlan indexed(sc);
  indexed.index_plan();
  std::size_t found = 0;
  for (const std::vector<int>& members : conflict_components(sc.size(), near.nominal_conflicts())) {
    OwnPlan plan;
    for (const int i : members) plan.push_back(delayed(near, i, 2.0));
    const std::vector<Conflict> by_near = near.misfits(members, plan);
    expect_same_conflicts(by_pair(by_near), by_pair(indexed.misfits(members, plan)));
    for (const Conflict& c : by_near) EXPECT_FALSE(contains(members, c.a) && contains(members, c.b));
    found += by_near.size();
  }
  EXPECT_GT(found, 0u);  // the delayed plans meet somebody
}

TEST(DecomposeParts, AnAcceptedPlanChangesTheWholePlansCostsAndLateness) {
  const Scenario sc = swarm(60);
  WholePlan whole(sc);
  EXPECT_TRUE(whole.nominal());
  EXPECT_EQ(whole.late_count(), 0);
  const Trajectory4D nominal = whole.trajectory(0);
  const Trajectory4D late = delayed(whole, 0, 2.0);
  whole.accept({0}, {late});
  EXPECT_FALSE(whole.nominal());
  EXPECT_TRUE(same_trajectory(whole.trajectory(0), late));
  EXPECT_TRUE(whole.late(0));
  EXPECT_EQ(whole.late_count(), 1);
  EXPECT_DOUBLE_EQ(whole.term(0), whole.own_cost(0, late));
  double sum = 0.0;
  for (int i = 0; i < sc.size(); ++i) sum += whole.own_cost(i, whole.trajectory(i));
  EXPECT_DOUBLE_EQ(whole.own_costs(), sum);
  expect_same_conflicts(whole.conflicts(), ExactDetector().report(sc, whole.plan()));
  whole.accept({0}, {nominal});
  EXPECT_FALSE(whole.late(0));
  EXPECT_EQ(whole.late_count(), 0);
}

TEST(DecomposeParts, JoinsAndSplitsMoveUavsAndTheirCostsBetweenParts) {
  const Scenario sc = swarm(60);
  WholePlan whole(sc);
  Parts parts(whole);
  ASSERT_GE(parts.size(), 2);
  for (int p = 0; p < 2; ++p) {
    parts[p].accepted = true;
    parts[p].cost = terms_of(whole, parts[p].members);
  }
  const std::vector<int> first = parts[0].members;
  const std::vector<int> second = parts[1].members;
  // A UAV of part 0 joins part 1: the two are one, kept as the part with
  // the smaller first UAV (part 0: components come by their first UAV).
  EXPECT_EQ(parts.join(1, first.front()), 0);
  EXPECT_FALSE(parts[1].alive);
  std::vector<int> both = first;
  both.insert(both.end(), second.begin(), second.end());
  std::sort(both.begin(), both.end());
  EXPECT_EQ(parts[0].members, both);
  // A UAV in no part (not in those two, nor waiting like every other) is
  // taken in, with its cost.
  int loose = 0;
  while (contains(both, loose) || parts.waiting(loose)) ++loose;
  const double before = parts[0].cost;
  EXPECT_EQ(parts.join(0, loose), 0);
  EXPECT_DOUBLE_EQ(parts[0].cost, before + whole.term(loose));
  // A member made late leaves in a part of its own, and takes its cost along.
  const int member = second.front();
  whole.accept({member}, {delayed(whole, member, 2.0)});
  parts[0].cost = terms_of(whole, parts[0].members);
  EXPECT_TRUE(parts.has_late(0));
  const double whole_part = parts[0].cost;
  const std::vector<int> singles = parts.split_late(0);
  ASSERT_EQ(singles.size(), 1u);
  EXPECT_EQ(parts[singles[0]].members, std::vector<int>{member});
  EXPECT_DOUBLE_EQ(parts[singles[0]].cost, whole.term(member));
  EXPECT_DOUBLE_EQ(parts[0].cost, whole_part - whole.term(member));
  EXPECT_FALSE(contains(parts[0].members, member));
  EXPECT_FALSE(parts.has_late(0));
}

}  // namespace
}  // namespace deconflict
