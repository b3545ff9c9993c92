// The plan index and the incremental evaluation against the full ones:
// random plans (dense random traffic, some UAVs landing on one another's
// goals so that the plan's horizon matters), random neighbourhoods changed
// in random ways that make and remove conflicts, move the horizon and
// break speed bounds; the conflicts must be the exact detector's, element
// by element, the verdict the same and the cost equal to rounding, before
// and after the index moves to a changed plan.
#include "core/cost.hpp"
#include "detectors/exact.hpp"
#include "detectors/plan_index.hpp"
#include "generators/families.hpp"
#include "problems/catalog.hpp"
#include "problems/incremental.hpp"
#include "seeders/priority_planner.hpp"
#include "seeders/seed_tools.hpp"
#include "tests/conflict_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <memory>
#include <random>

namespace deconflict {
namespace {

using Engine = std::mt19937_64;
using test::expect_same_conflicts;

double uniform(Engine& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Dense side-to-side traffic; UAV 2k + 1 lands where UAV 2k does for the
// first few k, so their parked envelopes overlap whenever both have arrived.
Scenario dense_scenario(int uavs, double size, Presence presence) {
  Scenario sc = generate_scenario("random", family_options("random", {{"uavs", uavs}, {"size", size}, {"seed", 3}}), 0);
  for (int k = 0; k < 3; ++k) {
    UavSpec& u = sc.uavs[static_cast<std::size_t>(2 * k + 1)];
    u.waypoints.back() = sc.uavs[static_cast<std::size_t>(2 * k)].waypoints.back() + Vec3(0.05, 0.0, 0.0);
  }
  sc.presence = presence;
  return sc;
}

// A changed trajectory for UAV i, now flying `current`: one of the
// nominal, the whole flight later (a longer horizon), sooner and faster
// (a shorter one), a detour through a random point, or through where
// another UAV is at that time (a conflict made on purpose).
Trajectory4D perturbed(const Scenario& sc, const Solution& plan, int i, Engine& rng) {
  const UavSpec& u = sc.uavs[static_cast<std::size_t>(i)];
  const Trajectory4D& current = plan.trajectories[static_cast<std::size_t>(i)];
  const int kind = static_cast<int>(rng() % 5);
  if (kind == 0) return nominal_trajectory(u);
  if (kind == 1 || kind == 2) {
    const double factor = kind == 1 ? uniform(rng, 1.0, 1.6) : uniform(rng, 0.6, 1.0);
    const double delay = kind == 1 ? uniform(rng, 0.0, 20.0) : 0.0;
    Trajectory4D t;
    const double t0 = current.start_time();
    if (delay > 0.0) t.push_back(t0, current.start());
    for (const Point4D& q : current.points()) t.push_back(t0 + delay + (q.t - t0) * factor, q.p);
    return t;
  }
  Trajectory4D t;
  const std::vector<Point4D>& p = current.points();
  const std::size_t j = rng() % (p.size() - 1);
  const double tm = 0.5 * (p[j].t + p[j + 1].t);
  Vec3 via = 0.5 * (p[j].p + p[j + 1].p) + Vec3(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -1, 1));
  if (kind == 4) via = plan.trajectories[rng() % plan.trajectories.size()].position_at(tm);
  for (std::size_t k = 0; k < p.size(); ++k) {
    t.push_back(p[k].t, p[k].p);
    if (k == j && tm > p[j].t && tm < p[j + 1].t) t.push_back(tm, via);
  }
  return t;
}

Solution with(Solution plan, const std::vector<int>& uavs, const std::vector<Trajectory4D>& trajectories) {
  for (std::size_t k = 0; k < uavs.size(); ++k) plan.trajectories[static_cast<std::size_t>(uavs[k])] = trajectories[k];
  return plan;
}

std::vector<int> draw_uavs(int n, std::size_t k, Engine& rng) {
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(k);
  return all;
}

struct Tally {
  int with_conflicts = 0;
  int without = 0;
  int horizon_moved = 0;
};

// Many neighbourhoods of 1 to 6 UAVs of a random plan, each checked
// against the full evaluation; every fourth one then becomes the plan.
Tally check_random_changes(const Scenario& scenario, int rounds, unsigned seed) {
  Engine rng(seed);
  const auto sc = std::make_shared<const Scenario>(scenario);
  const ExactDetector exact;
  const Problem problem = make_problem(sc, std::make_shared<ExactDetector>(), ProblemSpec{});
  Solution start = nominal_plan(*sc);
  for (const int i : draw_uavs(sc->size(), 10, rng))
    start.trajectories[static_cast<std::size_t>(i)] = perturbed(*sc, start, i, rng);
  IncrementalEvaluator evaluator(problem, start);
  expect_same_conflicts(evaluator.index().conflicts(), exact.report(*sc, start));
  Tally tally;
  for (int round = 0; round < rounds; ++round) {
    const Solution& plan = evaluator.plan();
    const std::vector<int> uavs = draw_uavs(sc->size(), 1 + rng() % 6, rng);
    std::vector<Trajectory4D> trajectories;
    for (const int i : uavs) trajectories.push_back(perturbed(*sc, plan, i, rng));
    std::vector<TrajectoryChange> changes;
    for (std::size_t k = 0; k < uavs.size(); ++k) changes.push_back({uavs[k], &trajectories[k]});
    const Solution changed = with(plan, uavs, trajectories);

    const std::vector<Conflict> want = exact.report(*sc, changed);
    expect_same_conflicts(evaluator.index().conflicts_with(changes), want);
    const double severity = evaluator.index().severity_with(changes);
    EXPECT_NEAR(severity, conflict_severity(want), 1e-9 * std::max(1.0, conflict_severity(want)));
    EXPECT_EQ(severity == 0.0, want.empty());
    std::vector<Conflict> theirs = want;
    std::erase_if(theirs, [&](const Conflict& c) {
      return std::find(uavs.begin(), uavs.end(), c.a) == uavs.end() &&
             std::find(uavs.begin(), uavs.end(), c.b) == uavs.end();
    });
    expect_same_conflicts(evaluator.index().changed_conflicts(changes), theirs);
    const Evaluation full = problem.evaluate(changed);
    const Evaluation fast = evaluator.evaluate(changes);
    EXPECT_EQ(fast.feasible, full.feasible);
    EXPECT_NEAR(fast.cost, full.cost, 1e-9 * std::max(1.0, std::abs(full.cost)));
    EXPECT_NEAR(fast.breakdown.length, full.breakdown.length, 1e-9 * std::max(1.0, full.breakdown.length));
    if (testing::Test::HasFailure()) return tally;
    (want.empty() ? tally.without : tally.with_conflicts) += 1;
    const Horizon before = horizon_of(plan);
    const Horizon after = horizon_of(changed);
    if (before.begin != after.begin || before.end != after.end) ++tally.horizon_moved;
    if (round % 4 == 3) {
      evaluator.apply(changes);
      expect_same_conflicts(evaluator.index().conflicts(), want);
      EXPECT_NEAR(evaluator.evaluation().cost, full.cost, 1e-9 * std::max(1.0, std::abs(full.cost)));
    }
  }
  return tally;
}

TEST(PlanIndex, ChangesGiveTheExactDetectorsConflictsUnderBothPresenceRules) {
  for (const Presence presence : {Presence::always, Presence::in_flight}) {
    const Tally t = check_random_changes(dense_scenario(60, 30.0, presence), 300, 5);
    // The draws must have exercised both verdicts and moved the horizon.
    EXPECT_GT(t.with_conflicts, 20);
    EXPECT_GT(t.horizon_moved, 10);
  }
}

TEST(PlanIndex, LargePlansWithTheBroadPhaseAgreeToo) {
  const Tally t = check_random_changes(dense_scenario(300, 120.0, Presence::always), 120, 9);
  EXPECT_GT(t.with_conflicts, 10);
}

// A change of most of a large plan (as when a large part's placement is
// taken) is judged by a report of the whole new plan: the same conflicts,
// and then the same answers to small changes, under both presence rules.
TEST(PlanIndex, AChangeOfMostOfALargePlanGivesTheSameConflicts) {
  for (const Presence presence : {Presence::always, Presence::in_flight}) {
    const Scenario sc = dense_scenario(2400, 1200.0, presence);
    Engine rng(11);
    const ExactDetector exact;
    PlanIndex index(sc, nominal_plan(sc));
    const std::vector<int> uavs = draw_uavs(sc.size(), 1500, rng);
    std::vector<Trajectory4D> trajectories;
    for (const int i : uavs) trajectories.push_back(perturbed(sc, index.plan(), i, rng));
    std::vector<TrajectoryChange> changes;
    for (std::size_t k = 0; k < uavs.size(); ++k) changes.push_back({uavs[k], &trajectories[k]});
    const std::vector<Conflict> theirs = index.changed_conflicts(changes);
    const Solution changed = with(index.plan(), uavs, trajectories);
    const std::vector<Conflict> want = exact.report(sc, changed);
    ASSERT_GT(want.size(), 100u);
    expect_same_conflicts(index.apply(changes), theirs);
    expect_same_conflicts(index.conflicts(), want);
    const std::vector<int> few = draw_uavs(sc.size(), 4, rng);
    std::vector<Trajectory4D> moved;
    for (const int i : few) moved.push_back(perturbed(sc, index.plan(), i, rng));
    std::vector<TrajectoryChange> small;
    for (std::size_t k = 0; k < few.size(); ++k) small.push_back({few[k], &moved[k]});
    expect_same_conflicts(index.conflicts_with(small), exact.report(sc, with(changed, few, moved)));
  }
}

// A change judged once (what the resolution by parts does: its misfits,
// then the same change taken) is applied as the exact detector sees the
// changed plan; a judgement made before the plan changed is refused.
TEST(PlanIndex, AJudgedChangeIsAppliedAsTheExactDetectorSeesIt) {
  const Scenario sc = dense_scenario(60, 30.0, Presence::always);
  const ExactDetector exact;
  Engine rng(23);
  PlanIndex index(sc, nominal_plan(sc));
  int met = 0;
  for (int round = 0; round < 40; ++round) {
    const std::vector<int> uavs = draw_uavs(sc.size(), 1 + rng() % 5, rng);
    std::vector<Trajectory4D> trajectories;
    for (const int i : uavs) trajectories.push_back(perturbed(sc, index.plan(), i, rng));
    std::vector<TrajectoryChange> changes;
    for (std::size_t k = 0; k < uavs.size(); ++k) changes.push_back({uavs[k], &trajectories[k]});
    const Solution changed = with(index.plan(), uavs, trajectories);
    const std::vector<Conflict> want = exact.report(sc, changed);
    std::vector<Conflict> theirs = want;
    std::erase_if(theirs, [&](const Conflict& c) {
      return std::find(uavs.begin(), uavs.end(), c.a) == uavs.end() &&
             std::find(uavs.begin(), uavs.end(), c.b) == uavs.end();
    });
    PlanIndex::Judged judgement = index.judge(changes);
    expect_same_conflicts(judgement.changed_conflicts(), theirs);
    expect_same_conflicts(index.apply(changes, std::move(judgement)), theirs);
    expect_same_conflicts(index.conflicts(), want);
    if (testing::Test::HasFailure()) return;
    met += theirs.empty() ? 0 : 1;
  }
  EXPECT_GT(met, 10);
  const std::vector<int> one = draw_uavs(sc.size(), 1, rng);
  const Trajectory4D moved = perturbed(sc, index.plan(), one.front(), rng);
  const TrajectoryChange change{one.front(), &moved};
  PlanIndex::Judged stale = index.judge({&change, 1});
  index.apply({&change, 1});
  EXPECT_THROW(index.apply({&change, 1}, std::move(stale)), std::logic_error);
}

TEST(PlanIndex, ConflictFreeNeighbourhoodsOfAConflictFreePlanAreFound) {
  // A plan without conflicts (the planner's seed of dense traffic), changed
  // back and forth: the verdict must come out clear and conflicting both.
  Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 40}, {"size", 40.0}, {"seed", 4}}), 0);
  const auto shared = std::make_shared<const Scenario>(sc);
  const Problem problem = make_problem(shared, std::make_shared<ExactDetector>(), ProblemSpec{});
  const SeedResult seed = PriorityPlannerSeeder().seed(sc, ExactDetector());
  ASSERT_TRUE(seed.solution.has_value());
  const Solution nominal = *seed.solution;
  ASSERT_TRUE(ExactDetector().report(sc, nominal).empty());
  IncrementalEvaluator evaluator(problem, nominal);
  EXPECT_TRUE(evaluator.evaluation().feasible);
  // UAV 0 flown through UAV 1's position at mid-flight: a conflict.
  const Trajectory4D& t1 = nominal.trajectories[1];
  const double tm = 0.5 * (t1.start_time() + t1.end_time());
  Trajectory4D crossing;
  const Trajectory4D& t0 = nominal.trajectories[0];
  crossing.push_back(t0.start_time(), t0.start());
  crossing.push_back(tm, t1.position_at(tm));
  crossing.push_back(t0.end_time() + 100.0, t0.end());
  const TrajectoryChange bad{0, &crossing};
  const Evaluation e = evaluator.evaluate({&bad, 1});
  EXPECT_FALSE(e.feasible);
  EXPECT_FALSE(problem.evaluate(with(nominal, {0}, {crossing})).feasible);
  const TrajectoryChange back{0, &t0};
  EXPECT_TRUE(evaluator.evaluate({&back, 1}).feasible);
  EXPECT_EQ(evaluator.evaluate({&back, 1}).cost, evaluator.evaluation().cost);
}

TEST(PlanIndex, BlockersAreThePairwiseConflictsWithTheUnchangedUavs) {
  const Scenario sc = dense_scenario(60, 30.0, Presence::always);
  const PlanIndex index(sc, nominal_plan(sc));
  const ExactDetector exact;
  Engine rng(17);
  int found = 0;
  for (int round = 0; round < 60; ++round) {
    const int i = static_cast<int>(rng() % 60);
    const Trajectory4D candidate = perturbed(sc, index.plan(), i, rng);
    const std::vector<int> ignored = draw_uavs(60, 5, rng);
    std::vector<int> want;
    for (int j = 0; j < sc.size(); ++j) {
      if (j == i || std::find(ignored.begin(), ignored.end(), j) != ignored.end()) continue;
      const Scenario pair = sub_scenario(sc, {j, i});
      Solution flown;
      flown.trajectories = {index.plan().trajectories[static_cast<std::size_t>(j)], candidate};
      if (exact.any_conflict(pair, flown)) want.push_back(j);
    }
    EXPECT_EQ(index.blockers(i, candidate, ignored, 1000), want);
    found += static_cast<int>(want.size());
  }
  EXPECT_GT(found, 30);
}

}  // namespace
}  // namespace deconflict
