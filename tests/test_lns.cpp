// Large-neighbourhood search (optimizers/lns.hpp): registered, it lowers
// the cost of a seed on a dense case, repairs an incumbent that has
// conflicts, starts without a seed, and gives the same result for the same
// seed on one thread and on two.
#include "optimizers/lns.hpp"

#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/priority_planner.hpp"
#include "solver/solve.hpp"
#include "support.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <memory>
#include <optional>

namespace deconflict {
namespace {

Scenario crossing12() {
  return generate_scenario("crossing", family_options("crossing", {{"uavs", 12}, {"size", 20}}), 0);
}

SolveOptions lns_for(long long iterations) {
  SolveOptions o;
  o.optimizer = "lns";
  o.budget.iterations = iterations;
  return o;
}

TEST(Lns, IsRegisteredAndLowersTheSeedsCost) {
  const SolveResult r = solve(crossing12(), lns_for(60));
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(ExactDetector().report(crossing12(), r.record.solution).empty());
  ASSERT_TRUE(r.summary.seed_cost.has_value());
  EXPECT_LT(r.record.cost.total(), *r.summary.seed_cost);
  EXPECT_EQ(r.record.extra.at("improved_by"), "lns");
}

TEST(Lns, RepairsAnIncumbentWithConflicts) {
  // The nominal plan (every pair in conflict) is the incumbent: repairs
  // free UAVs in conflicts until none is left.
  const auto s = std::make_shared<const Scenario>(crossing12());
  const Problem problem = make_problem(s, std::make_shared<const ExactDetector>(), ProblemSpec{});
  Budget budget;
  budget.iterations = 40;
  deconflict::Run run(problem, budget);
  run.offer(Seed{"nominal", nominal_plan(*s), std::nullopt, std::nullopt});
  ASSERT_FALSE(run.best().evaluation.feasible);
  make_optimizer("lns", {}, 1)->run(run, {});
  EXPECT_TRUE(run.best().evaluation.feasible);
  EXPECT_TRUE(ExactDetector().report(*s, run.best().solution).empty());
}

TEST(Lns, StartsWithoutASeed) {
  // Seeder identity gives nothing (the nominal plan conflicts): LNS first
  // places every variable from the nominal plan.
  SolveOptions o = lns_for(5);
  o.seeder = "identity";
  const Scenario s = crossing12();
  const SolveResult r = solve(s, o);
  EXPECT_EQ(r.summary.seeds, 0);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(ExactDetector().report(s, r.record.solution).empty());
}

TEST(Lns, SameSeedSameResultOnOneThreadAndOnTwo) {
  const Scenario s = crossing12();
  SolveOptions o = lns_for(30);
  o.parallel = true;
  double one = 0.0;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = solve(s, o).record.cost.total();
  }
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  EXPECT_EQ(solve(s, o).record.cost.total(), one);
}

// Dense side-to-side traffic, solved as one problem so that LNS sees all
// of it (above the broad phase's threshold).
Scenario dense60() {
  return generate_scenario("random", family_options("random", {{"uavs", 60}, {"size", 40}, {"seed", 2}}), 0);
}

TEST(Lns, ParallelRepairsOfDisjointNeighbourhoodsDoNotDependOnTheThreads) {
  const Scenario s = dense60();
  SolveOptions o = lns_for(25);
  o.decompose = "off";
  o.params["lns"]["batch"] = 4;
  std::optional<SolveResult> one;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = solve(s, o);
  }
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const SolveResult two = solve(s, o);
  EXPECT_TRUE(test::same_trajectories(one->record.solution, two.record.solution));
  EXPECT_EQ(one->record.cost.total(), two.record.cost.total());
  EXPECT_EQ(one->summary.evaluations, two.summary.evaluations);
  // Four repairs judged per iteration (the seeds' evaluations aside), and
  // the search got somewhere.
  EXPECT_GT(one->summary.evaluations, 25 * 3);
  ASSERT_TRUE(one->summary.seed_cost.has_value());
  EXPECT_LT(one->record.cost.total(), *one->summary.seed_cost);
  EXPECT_TRUE(ExactDetector().report(s, one->record.solution).empty());
}

TEST(Lns, TheIndexedRepairPlacesAsTheRepairThatTestsEveryUav) {
  // The planner looking fixed UAVs up in the plan index must choose what it
  // chooses testing each of them: the same plan, to the bit.
  // Repairs of the nominal plan, whose UAVs meet everywhere.
  const Scenario s = dense60();
  const Solution nominal = nominal_plan(s);
  const PlanIndex index(s, nominal);
  const ExactDetector exact;
  int changed = 0;
  for (int first = 0; first + 4 <= s.size(); first += 7) {
    const std::vector<int> uavs{first, first + 1, first + 2, first + 3};
    const std::optional<Solution> plain = replan_uavs(s, exact, nominal, uavs);
    const std::optional<Solution> indexed = replan_uavs(s, exact, nominal, uavs, {}, &index);
    ASSERT_EQ(plain.has_value(), indexed.has_value());
    if (!plain) continue;
    EXPECT_TRUE(test::same_trajectories(*plain, *indexed)) << "UAVs from " << first;
    if (!test::same_trajectories(*plain, nominal)) ++changed;
  }
  EXPECT_GT(changed, 2);
}

}  // namespace
}  // namespace deconflict
