// The anytime pipeline and the paper's PSO: never worse than the seed,
// feasible and on time, budgets honoured, the same seed giving the same
// result serially and in parallel, parameters checked.
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/pso.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace deconflict {
namespace {

using test::random_scenario;
using test::same_trajectories;

SolveOptions pso_options(long long evaluations) { return test::solve_options("pso", evaluations, 5); }

TEST(Solve, PsoIsNeverWorseThanItsSeedAndEndsConflictFreeAndOnTime) {
  int improved = 0;
  for (int uavs = 2; uavs <= 5; ++uavs)
    for (int k = 0; k < 5; ++k) {
      const Scenario sc = random_scenario(uavs, k);
      const SolveResult r = solve(sc, pso_options(3000));
      ASSERT_TRUE(r.summary.seed_cost.has_value()) << sc.name;
      EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
      EXPECT_TRUE(r.record.feasible) << sc.name;
      EXPECT_TRUE(r.record.conflicts.empty()) << sc.name;
      EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty()) << sc.name;
      if (r.record.cost.total() < *r.summary.seed_cost) ++improved;
      if (r.record.extra["improved_by"] == "pso") {
        EXPECT_TRUE(r.record.on_time) << sc.name;
      }
    }
  EXPECT_GE(improved, 10);  // PSO improves on most seeds within 3,000 evaluations
}

TEST(Solve, TheTraceOnlyImproves) {
  const SolveResult r = solve(random_scenario(4, 0), pso_options(2000));
  ASSERT_GE(r.record.trace.size(), 2u);
  EXPECT_EQ(r.record.trace.front().evaluations, 1);  // the seed: the first evaluation
  for (std::size_t k = 1; k < r.record.trace.size(); ++k) {
    EXPECT_LT(r.record.trace[k].cost, r.record.trace[k - 1].cost);
    EXPECT_GE(r.record.trace[k].evaluations, r.record.trace[k - 1].evaluations);
  }
  EXPECT_DOUBLE_EQ(r.record.trace.back().cost, r.record.cost.total());
}

TEST(Solve, SameSeedSameResultSerialAndParallel) {
  const Scenario sc = random_scenario(5, 1);
  SolveOptions o = pso_options(4000);
  const SolveResult a = test::expect_same_serially_and_in_parallel(sc, o);
  o.seed = 6;
  const SolveResult d = solve(sc, o);
  EXPECT_FALSE(same_trajectories(a.record.solution, d.record.solution));
}

TEST(Solve, EvaluationBudgetIsExact) {
  for (const long long budget : {1LL, 37LL, 1000LL, 1234LL}) {
    const SolveResult r = solve(random_scenario(3, 2), pso_options(budget));
    EXPECT_EQ(r.summary.evaluations, budget);
  }
}

TEST(Solve, IterationBudgetCountsSwarmUpdates) {
  SolveOptions o;
  o.optimizer = "pso";
  o.budget.iterations = 10;
  o.params["pso"]["swarm"] = 20;
  const SolveResult r = solve(random_scenario(3, 2), o);
  EXPECT_EQ(r.summary.iterations, 10);
  // The seeds, the initial swarm (iteration 0) and 10 updates of 20 particles.
  EXPECT_GE(r.summary.seeds, 1);
  EXPECT_EQ(r.summary.evaluations, r.summary.seeds + 20 + 20 * 10);
}

TEST(Solve, TimeBudgetIsHonouredWithinASmallMargin) {
  SolveOptions o;
  o.budget.time_s = 0.2;
  const SolveResult r = solve(random_scenario(5, 3), o);
  EXPECT_GE(r.summary.wall_s, 0.2);
  EXPECT_LT(r.summary.wall_s, 0.2 + 0.1);
}

TEST(Solve, TargetCostStopsTheRun) {
  const Scenario sc = random_scenario(3, 4);
  const SolveResult full = solve(sc, pso_options(3000));
  SolveOptions o = pso_options(3000);
  o.budget.target_cost = full.record.trace.front().cost - 1e-9;  // anything better than the seed
  const SolveResult r = solve(sc, o);
  EXPECT_LT(r.summary.evaluations, 3000);
  EXPECT_LE(r.record.cost.total(), *o.budget.target_cost);
}

// SolveOptions{} sets no limit: solve() runs the CLI's default budget
// (kDefaultIterations iterations, at most kDefaultTimeCap s) and returns;
// a target alone is no limit either, and gets the same iterations.
TEST(Solve, AnEmptyBudgetRunsTheDefaultOne) {
  const Scenario sc = random_scenario(4, 6);
  const SolveResult r = solve(sc, SolveOptions{});
  EXPECT_EQ(r.summary.iterations, kDefaultIterations);
  EXPECT_LT(r.summary.wall_s, kDefaultTimeCap);
  EXPECT_TRUE(r.record.feasible);
  SolveOptions target_only;
  target_only.budget.target_cost = 0.0;  // below any plan's cost: never reached
  EXPECT_EQ(solve(sc, target_only).summary.iterations, kDefaultIterations);
  EXPECT_EQ(with_default_limits(Budget{}).iterations, kDefaultIterations);
  EXPECT_EQ(with_default_limits(Budget{}).time_s, kDefaultTimeCap);
  Budget evaluations_only;
  evaluations_only.evaluations = 50;
  const Budget kept = with_default_limits(evaluations_only);
  EXPECT_EQ(kept.evaluations, 50);
  EXPECT_FALSE(kept.iterations.has_value());
  EXPECT_FALSE(kept.time_s.has_value());
}

TEST(Solve, OptimizerNoneReturnsTheSeedUnchanged) {
  const Scenario sc = random_scenario(4, 5);
  SolveOptions o;
  o.optimizer = "none";
  const SolveResult r = solve(sc, o);
  ASSERT_TRUE(r.summary.seed_cost.has_value());
  EXPECT_EQ(r.record.cost.total(), *r.summary.seed_cost);
  EXPECT_EQ(r.summary.evaluations, r.summary.seeds);  // one evaluation per seed, nothing more
  EXPECT_TRUE(r.record.feasible);
}

TEST(Solve, PsoVariantsAllImprove) {
  const Scenario sc = random_scenario(4, 6);
  const SolveResult plain = solve(sc, pso_options(3000));
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{{"ring", 2}, {"v_clamp", 0.2}}) {
    SolveOptions o = pso_options(3000);
    o.params["pso"][name] = value;
    const SolveResult r = solve(sc, o);
    EXPECT_TRUE(r.record.feasible) << name;
    EXPECT_LT(r.record.cost.total(), *r.summary.seed_cost) << name;
  }
  SolveOptions o = pso_options(3000);
  o.params["pso"] = {{"constriction", 1}, {"phi_p", 2.05}, {"phi_g", 2.05}};
  const SolveResult r = solve(sc, o);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
  EXPECT_LE(plain.record.cost.total(), *plain.summary.seed_cost);
}

TEST(Solve, SpeedOnlyEncodingResolvesACrossingByTiming) {
  const Scenario sc = generate_scenario("crossing", family_options("crossing", {{"uavs", 2}}), 0);
  SolveOptions o = pso_options(3000);
  o.encoding = "speed-only";
  o.seeder = "two-velocity";  // keeps the paths too
  const SolveResult r = solve(sc, o);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_EQ(r.record.extra["improved_by"], "pso");
  for (std::size_t i = 0; i < sc.uavs.size(); ++i)  // the route's shape is kept: every point on the line
    for (const Point4D& q : r.record.solution.trajectories[i].points()) {
      const Vec3 a = sc.uavs[i].waypoints.front(), b = sc.uavs[i].waypoints.back();
      EXPECT_NEAR(((q.p - a).cross(b - a)).norm(), 0.0, 1e-9);
    }
}

TEST(Solve, AChainSplitsTheBudgetAndStartsFromTheBest) {
  const Scenario sc = random_scenario(4, 7);
  SolveOptions o = pso_options(3000);
  o.optimizer = "pso+pso";
  o.params["chain"]["share"] = 0.5;
  const SolveResult r = solve(sc, o);
  EXPECT_EQ(r.summary.evaluations, 3000);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
  // "seed+pso" is pso alone, from the seeds: the same run as "pso".
  o = pso_options(3000);
  const SolveResult plain = solve(sc, o);
  o.optimizer = "seed+pso";
  const SolveResult seeded = solve(sc, o);
  EXPECT_TRUE(same_trajectories(plain.record.solution, seeded.record.solution));
}

TEST(Solve, BadOptionsAreInputErrors) {
  const Scenario sc = random_scenario(2, 0);
  SolveOptions o;
  o.optimizer = "nosuch";
  EXPECT_THROW(solve(sc, o), InputError);
  o = SolveOptions{};
  o.params["pso"]["swarm"] = 1;  // below the range [2, ...]
  EXPECT_THROW(solve(sc, o), InputError);
  o = SolveOptions{};
  o.params["pso"]["nosuch"] = 1;
  EXPECT_THROW(solve(sc, o), InputError);
  o = SolveOptions{};
  o.params["ga"]["swarm"] = 1;  // not the chosen optimizer
  EXPECT_THROW(solve(sc, o), InputError);
  o = SolveOptions{};
  o.params["pso"]["constriction"] = 1;  // phi_p + phi_g = 1 < 4
  EXPECT_THROW(solve(sc, o), InputError);
  o = SolveOptions{};
  o.params["chain"]["share"] = 0.5;  // not a chain
  EXPECT_THROW(solve(sc, o), InputError);
  for (const char* bad : {"pso+", "+pso", "pso+nosuch", "seed", "chain"}) {
    o = SolveOptions{};
    o.optimizer = bad;
    EXPECT_THROW(solve(sc, o), InputError) << bad;
  }
}

}  // namespace
}  // namespace deconflict
