// Large-neighbourhood search (optimizers/lns.hpp): registered, it lowers
// the cost of a seed on a dense case, repairs an incumbent that has
// conflicts, starts without a seed, and gives the same result for the same
// seed on one thread and on two.
#include "optimizers/lns.hpp"

#include "optimizers/neighbourhood_repair.hpp"

#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/priority_planner.hpp"
#include "solver/solve.hpp"
#include "support.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <utility>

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

// Above auto.whole_variables the default pipeline is lns, run for run: the
// same seed gives the same plan; at or below it CMA-ES follows and the
// run has two stages.
TEST(Lns, AboveItsVariableLimitTheDefaultPipelineIsLnsRunForRun) {
  SolveOptions o = lns_for(60);
  o.seeder = "one-at-a-time";
  const SolveResult lns = solve(crossing12(), o);
  o.optimizer = "auto";
  o.params["auto"]["whole_variables"] = 3;
  const SolveResult above = solve(crossing12(), o);
  EXPECT_EQ(above.record.cost.total(), lns.record.cost.total());
  EXPECT_TRUE(above.summary.stages.empty());
  o.params.erase("auto");
  const SolveResult within = solve(crossing12(), o);
  ASSERT_EQ(within.summary.stages.size(), 2u);
  EXPECT_EQ(within.summary.stages[1].name, "pagmo:cmaes");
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

// The exact detector, counting the UAV pairs each call is asked about (a
// scenario of n UAVs: n(n-1)/2; with active flags: the pairs with an active
// UAV). Not an ExactDetector, so LNS tests every fixed UAV through it.
class PairCounter final : public Detector {
 public:
  std::string name() const override { return "counting"; }
  std::vector<Conflict> report(const Scenario& s, const Solution& x) const override {
    count(s, nullptr);
    return exact_.report(s, x);
  }
  bool any_conflict(const Scenario& s, const Solution& x) const override {
    count(s, nullptr);
    return exact_.any_conflict(s, x);
  }
  double severity(const Scenario& s, const Solution& x) const override {
    count(s, nullptr);
    return exact_.severity(s, x);
  }
  std::vector<Conflict> report_active(const Scenario& s, const Solution& x, const std::vector<char>& a) const override {
    count(s, &a);
    return exact_.report_active(s, x, a);
  }
  bool any_conflict_active(const Scenario& s, const Solution& x, const std::vector<char>& a) const override {
    count(s, &a);
    return exact_.any_conflict_active(s, x, a);
  }
  double severity_active(const Scenario& s, const Solution& x, const std::vector<char>& a) const override {
    count(s, &a);
    return exact_.severity_active(s, x, a);
  }
  long long pairs() const { return pairs_; }

 private:
  void count(const Scenario& s, const std::vector<char>* active) const {
    const long long n = s.size();
    long long idle = 0;
    if (active != nullptr)
      for (const char a : *active) idle += a == 0 ? 1 : 0;
    pairs_ += n * (n - 1) / 2 - idle * (idle - 1) / 2;
  }
  ExactDetector exact_;
  mutable std::atomic<long long> pairs_{0};
};

// Runs `optimizer` on the scenario under an evaluation budget from the
// priority planner's seed, on a counting detector: the run's evaluations
// and the pairs its detector was asked about.
std::pair<long long, long long> work_under(const Scenario& scenario, const std::string& optimizer,
                                           long long evaluations) {
  const auto s = std::make_shared<const Scenario>(scenario);
  const auto counter = std::make_shared<const PairCounter>();
  const Problem problem = make_problem(s, counter, ProblemSpec{});
  const SeedResult seed = PriorityPlannerSeeder().seed(*s, ExactDetector());
  Budget budget;
  budget.evaluations = evaluations;
  deconflict::Run run(problem, budget);
  run.offer(Seed{"priority", *seed.solution, std::nullopt, std::nullopt});
  const long long before = counter->pairs();
  make_optimizer(optimizer, {}, 1)->run(run, {});
  return {run.evaluations(), counter->pairs() - before};
}

TEST(Lns, AnEvaluationBudgetBoundsItsPlannersWorkAsItBoundsPsos) {
  // The planner's candidates are charged to the run (one evaluation per n
  // UAV units, optimizers/run.hpp): under an evaluation budget LNS stops
  // at it, and the UAV pairs its detector tested are of the order of
  // PSO's, which tests every pair once per evaluation (most of a repair's
  // work is building candidates, which the pairs do not show: here LNS
  // tests about 30 times fewer). Charging only the repaired plans judged,
  // it tested about 10^3 times more.
  const Scenario s = crossing12();
  constexpr long long kBudget = 3000;
  const auto [lns_evaluations, lns_pairs] = work_under(s, "lns", kBudget);
  const auto [pso_evaluations, pso_pairs] = work_under(s, "pso", kBudget);
  const long long batch = LnsParams{}.batch;
  EXPECT_LE(lns_evaluations, kBudget);
  EXPECT_GE(lns_evaluations, kBudget - batch);
  EXPECT_EQ(pso_evaluations, kBudget);
  EXPECT_LT(lns_pairs, 3 * pso_pairs) << "pso " << pso_pairs;
}

// Dense side-to-side traffic, solved as one problem so that LNS sees all
// of it (above the broad phase's threshold).
Scenario dense60() {
  return generate_scenario("random", family_options("random", {{"uavs", 60}, {"size", 40}, {"seed", 2}}), 0);
}

// The scenario solved by `o` with four repairs per iteration, in parallel
// on one thread and on two; the run that may not be parallel (a study's)
// repairs one after the other and must give the same.
std::pair<SolveResult, SolveResult> on_one_thread_and_two(const Scenario& s, SolveOptions o) {
  o.decompose = "off";
  o.params["lns"]["batch"] = 4;
  o.parallel = true;
  std::optional<SolveResult> one;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = solve(s, o);
  }
  SolveOptions serial = o;
  serial.parallel = false;
  EXPECT_TRUE(test::same_trajectories(one->record.solution, solve(s, serial).record.solution));
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  return {std::move(*one), solve(s, o)};
}

TEST(Lns, ParallelRepairsOfDisjointNeighbourhoodsDoNotDependOnTheThreads) {
  const Scenario s = dense60();
  const auto [first, two] = on_one_thread_and_two(s, lns_for(25));
  const SolveResult* one = &first;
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

// The index of `name` among lns.inner's choices.
double inner(const std::string& name) {
  const std::vector<std::string> names = LnsParams::inner_choices();
  return static_cast<double>(std::find(names.begin(), names.end(), name) - names.begin());
}

// lns with `values` under 1,500 evaluations on dense60: the same run on one
// thread and on two, within the budget, conflict-free and below the seed.
void expect_the_same_on_any_threads(const std::map<std::string, double>& values) {
  SolveOptions o;
  o.optimizer = "lns";
  o.budget.evaluations = 1500;
  o.params["lns"] = values;
  const auto [first, two] = on_one_thread_and_two(dense60(), o);
  const SolveResult* one = &first;
  EXPECT_TRUE(test::same_trajectories(one->record.solution, two.record.solution));
  EXPECT_EQ(one->summary.evaluations, two.summary.evaluations);
  EXPECT_LE(one->summary.evaluations, 1500);
  ASSERT_TRUE(one->summary.seed_cost.has_value());
  EXPECT_LT(one->record.cost.total(), *one->summary.seed_cost);
  EXPECT_TRUE(ExactDetector().report(dense60(), one->record.solution).empty());
}

TEST(Lns, UnderAnEvaluationBudgetParallelRepairsDoNotDependOnTheThreads) {
  // Each repair's share of the work left is fixed before the repairs start,
  // so where a repair is cut does not depend on which thread ran it.
  expect_the_same_on_any_threads({{"inner", inner("planner")}});
}

TEST(Lns, AnInnerOptimizerKeepsTheBudgetAndDoesNotDependOnTheThreads) {
  // Each repair's inner run has its seed drawn in order and its share of
  // the evaluations fixed before the repairs start.
  expect_the_same_on_any_threads({{"inner", inner("pso")}, {"inner_evaluations", 60}});
}

TEST(Lns, TheInnerOptimizerLowersWhatThePlannerLeaves) {
  // On the crossing, PSO on each freed neighbourhood (from the planner's
  // repair and the incumbent) ends lower than the planner alone at the
  // same evaluation budget: the inner search is run and its result used.
  SolveOptions planner = lns_for(1000000);
  planner.budget.iterations.reset();
  planner.budget.evaluations = 100000;
  planner.lns_parts_from = 0;
  SolveOptions pso = planner;
  planner.params["lns"]["inner"] = inner("planner");
  pso.params["lns"]["inner"] = inner("pso");
  const SolveResult a = solve(crossing12(), planner);
  const SolveResult b = solve(crossing12(), pso);
  EXPECT_TRUE(b.record.feasible);
  EXPECT_LT(b.record.cost.total(), a.record.cost.total() - 0.2);
}

TEST(Lns, EachNeighbourhoodKindAloneSearchesOnItsOwn) {
  // kinds=random|worst|spatial draws every neighbourhood of that kind: each
  // lowers the seed's cost, and ends elsewhere than the adaptive choice.
  SolveOptions o = lns_for(40);
  const SolveResult adaptive = solve(crossing12(), o);
  for (const char* kind : {"random", "worst", "spatial"}) {
    const std::vector<std::string>& names = LnsParams::kind_choices();
    o.params["lns"]["kinds"] = static_cast<double>(std::find(names.begin(), names.end(), kind) - names.begin());
    const SolveResult r = solve(crossing12(), o);
    EXPECT_TRUE(r.record.feasible) << kind;
    ASSERT_TRUE(r.summary.seed_cost.has_value());
    EXPECT_LT(r.record.cost.total(), *r.summary.seed_cost) << kind;
    EXPECT_NE(r.record.cost.total(), adaptive.record.cost.total()) << kind;
  }
}

TEST(NeighbourhoodSearch, NeverEndsAboveAConflictFreeStartAndCountsItsWork) {
  // The neighbourhood's problem holds every UAV over its region as an
  // obstacle, so a plan it finds conflict-free is conflict-free in the
  // whole, and the rest of the cost does not change.
  const auto s = std::make_shared<const Scenario>(crossing12());
  const Problem problem = make_problem(s, std::make_shared<const ExactDetector>(), ProblemSpec{});
  const SeedResult seed = PriorityPlannerSeeder().seed(*s, ExactDetector());
  ASSERT_TRUE(seed.solution.has_value());
  const Solution& start = *seed.solution;
  const double before = problem.evaluate(start).cost;
  int lower = 0;
  for (const std::vector<int>& freed : {std::vector<int>{0, 3, 6, 9}, {1, 2, 7}, {4, 5, 10, 11}}) {
    long long work = 0;
    const std::optional<Solution> found = search_neighbourhood(problem, start, freed, {&start},
                                                               NeighbourhoodSearch{"pso", 400, std::nullopt, 5}, work);
    ASSERT_TRUE(found.has_value());
    const Evaluation e = problem.evaluate(*found);
    EXPECT_TRUE(e.feasible);
    EXPECT_LE(e.cost, before + 1e-9);
    lower += e.cost < before - 1e-6 ? 1 : 0;
    EXPECT_EQ(work, 3 * static_cast<long long>(freed.size()) * 400);
    for (int i = 0; i < s->size(); ++i) {
      if (std::find(freed.begin(), freed.end(), i) != freed.end()) continue;
      EXPECT_TRUE(test::same_trajectories(Solution{{found->trajectories[static_cast<std::size_t>(i)]}},
                                          Solution{{start.trajectories[static_cast<std::size_t>(i)]}}));
    }
  }
  EXPECT_GE(lower, 2);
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

// lns with `name` as its repair operator on the crossing, for 6 iterations
// (12 repairs) of 40 of the inner optimizer's evaluations each, run twice:
// the ways it breaks lns's contract (empty: none).
std::vector<std::string> inner_violations(const std::string& name) {
  SolveOptions o;
  o.optimizer = "lns";
  o.budget.iterations = 6;
  o.params["lns"] = {{"inner", inner(name)}, {"inner_evaluations", 40}};
  const Scenario s = crossing12();
  const SolveResult a = solve(s, o);
  const SolveResult b = solve(s, o);
  std::vector<std::string> broken;
  if (!a.record.feasible || !ExactDetector().report(s, a.record.solution).empty()) broken.push_back("not feasible");
  if (a.summary.iterations > 6) broken.push_back("over the iteration budget");
  if (a.record.cost.total() > *a.summary.seed_cost) broken.push_back("worse than its seed");
  if (!test::same_trajectories(a.record.solution, b.record.solution) || a.summary.evaluations != b.summary.evaluations)
    broken.push_back("not repeatable");
  return broken;
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string out;
  for (const char c : info.param) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

class EveryInner : public ::testing::TestWithParam<std::string> {};

// Every registered optimizer (but lns) is a repair operator of lns: the run
// stays feasible, within its budget, no worse than its seed, repeatable.
TEST_P(EveryInner, RepairsWithinTheBudgetRepeatably) {
  const std::vector<std::string> broken = inner_violations(GetParam());
  std::string all;
  for (const std::string& b : broken) all += b + "; ";
  EXPECT_TRUE(broken.empty()) << all;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryInner, ::testing::ValuesIn(LnsParams::inner_choices()), param_name);

// Small random steps around the best vector of the sub-problem, counting
// its runs; from a `device` when `unrepeatable` (a run its seed does not fix).
class Counting final : public Optimizer {
 public:
  Counting(std::string name, std::uint64_t seed, std::atomic<int>* runs, bool unrepeatable)
      : name_(std::move(name)), seed_(seed), runs_(runs), unrepeatable_(unrepeatable) {}
  std::string name() const override { return name_; }
  void run(Run& run, const std::vector<Seed>& /*seeds*/) const override {
    run.set_optimizer_name(name_);
    ++*runs_;
    if (!run.has_best() || !run.best().x) return;
    std::random_device device;
    std::mt19937_64 rng(unrepeatable_ ? device() : seed_);
    // Unrepeatable, it also stops after a number of steps drawn afresh, as
    // a run cut by the wall clock would.
    const long long steps = unrepeatable_ ? 1 + device() % 30 : std::numeric_limits<long long>::max();
    const Bounds& b = run.problem().bounds();
    for (long long k = 0; k < steps && !run.done(); ++k) {
      std::vector<double> x = *run.best().x;
      for (std::size_t d = 0; d < x.size(); ++d)
        x[d] = std::clamp(x[d] + 0.01 * (uniform01(rng) - 0.5) * (b.upper[d] - b.lower[d]), b.lower[d], b.upper[d]);
      run.evaluate(x);
      run.end_iteration();
    }
  }

 private:
  std::string name_;
  std::uint64_t seed_;
  std::atomic<int>* runs_;
  bool unrepeatable_;
};

TEST(InnerChecks, AnOptimizerRegisteredAtRunTimeRepairsAndABrokenOneIsSeen) {
  static std::atomic<int> runs{0};
  for (const bool unrepeatable : {false, true}) {
    const std::string name = unrepeatable ? "test:unrepeatable" : "test:counting";
    register_optimizer({{name, "test only", {}}, [name, unrepeatable](const ParamValues&, std::uint64_t seed) {
                          return std::make_unique<Counting>(name, seed, &runs, unrepeatable);
                        }});
    runs = 0;
    const std::vector<std::string> broken = inner_violations(name);
    unregister_optimizer(name);
    EXPECT_GE(runs.load(), 6) << name << ": lns did not run it";
    const bool seen = std::find(broken.begin(), broken.end(), "not repeatable") != broken.end();
    EXPECT_EQ(seen, unrepeatable) << name;
  }
}

}  // namespace
}  // namespace deconflict
