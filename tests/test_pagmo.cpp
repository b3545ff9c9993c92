// The pagmo2 adapter: every pagmo:* optimizer on a small random scenario is
// feasible, never worse than its seed, within its budgets (evaluations
// exactly, time within 50 ms) and the same for the same seed, serially and
// in parallel; the seeds are in the initial population; iterations count
// pagmo's generations inside its one long evolve() call; a budget ending
// inside a generation ends the run there; a cmaes stopped by its own
// tolerance restarts once; bad parameter combinations are refused before any
// work.
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/pagmo/adapter.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

namespace deconflict {
namespace {

using test::random_scenario;
using test::same_trajectories;
using test::StopAt;

// Every algorithm the adapter offers (without the "pagmo:" prefix).
const std::vector<std::string> kAlgorithms = {
    "cmaes", "xnes", "de", "sade", "de1220", "pso", "pso_gen", "sga", "gaco", "bee_colony", "simulated_annealing",
    "gwo",   "sea",  "ihs"};

SolveOptions options(const std::string& algorithm, long long evaluations) {
  return test::solve_options("pagmo:" + algorithm, evaluations, 7);
}

std::unique_ptr<Optimizer> pagmo(const std::string& algorithm, const std::map<std::string, double>& params = {},
                                 std::uint64_t seed = 3) {
  return make_optimizer("pagmo:" + algorithm, {{"pagmo:" + algorithm, params}}, seed);
}

long long default_pop(const std::string& algorithm) {
  for (const OptimizerEntry& e : pagmo_entries())
    if (e.info.name == "pagmo:" + algorithm)
      for (const ParamSpec& p : e.info.params)
        if (p.name == "pop") return static_cast<long long>(p.default_value);
  ADD_FAILURE() << algorithm << " has no pop parameter";
  return 0;
}

// A 3-UAV problem over every UAV and a feasible seed with its vector; no
// uniform random vector of it is feasible, so only the seed brings a
// feasible cost into a population.
struct SeededProblem {
  std::shared_ptr<const Scenario> scenario;
  Problem problem;
  Seed seed;
  Evaluation seed_evaluation;
};

// UAVs whose trajectory in plan differs from the nominal one.
std::vector<int> changed_uavs(const Solution& plan, const Solution& nominal) {
  std::vector<int> changed;
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i)
    if (!same_plan(Solution{{plan.trajectories[i]}}, Solution{{nominal.trajectories[i]}}))
      changed.push_back(static_cast<int>(i));
  return changed;
}

// The first 3-UAV scenario whose two-velocity seed the encoding can hold
// (waypoint-speed holds a seed only when it moved every UAV in conflict),
// with the problem over the UAVs in conflict, as solve() builds it.
SeededProblem seeded_problem() {
  for (int index = 0; index < 20; ++index) {
    auto sc = std::make_shared<const Scenario>(random_scenario(3, index));
    SolveOptions none;
    none.optimizer = "none";
    none.seeder = "two-velocity";
    const Solution plan = solve(*sc, none).record.solution;
    ProblemSpec spec;
    spec.extra = changed_uavs(plan, nominal_plan(*sc));
    Problem problem = make_problem(sc, std::make_shared<const ExactDetector>(), spec);
    const std::optional<std::vector<double>> x = problem.encoding().encode(plan);
    if (!x) continue;
    const Evaluation e = problem.evaluate(*x);
    if (e.feasible) return {sc, std::move(problem), Seed{"two-velocity", plan, x, std::nullopt}, e};
  }
  throw std::runtime_error("no 3-UAV scenario with an encodable feasible seed");
}

class EveryPagmoAlgorithm : public testing::TestWithParam<std::string> {};

TEST_P(EveryPagmoAlgorithm, IsFeasibleNoWorseThanItsSeedAndSpendsTheBudgetExactly) {
  const Scenario sc = random_scenario(3, 0);
  const SolveResult r = solve(sc, options(GetParam(), 1500));
  ASSERT_TRUE(r.summary.seed_cost.has_value());
  EXPECT_TRUE(r.record.feasible);
  EXPECT_TRUE(r.record.conflicts.empty());
  EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
  // Never above the budget; and every evaluation is used, because a budget
  // ending inside a generation ends the run there.
  EXPECT_EQ(r.summary.evaluations, 1500);
  // The trace is the run's: it starts with the seed and only improves.
  ASSERT_FALSE(r.record.trace.empty());
  EXPECT_EQ(r.record.trace.front().evaluations, 1);
  for (std::size_t k = 1; k < r.record.trace.size(); ++k) EXPECT_LT(r.record.trace[k].cost, r.record.trace[k - 1].cost);
}

TEST_P(EveryPagmoAlgorithm, SameSeedSameResultSeriallyAndInParallel) {
  const Scenario sc = random_scenario(3, 1);
  test::expect_same_serially_and_in_parallel(sc, options(GetParam(), 1500));
}

TEST_P(EveryPagmoAlgorithm, HonoursATimeBudgetWithin50ms) {
  SolveOptions o;
  o.optimizer = "pagmo:" + GetParam();
  o.budget.time_s = 0.1;
  const SolveResult r = solve(random_scenario(3, 2), o);
  EXPECT_GE(r.summary.wall_s, 0.1);  // it keeps improving until the time is up
  EXPECT_LT(r.summary.wall_s, 0.1 + 0.05);
  EXPECT_TRUE(r.record.feasible);
}

TEST_P(EveryPagmoAlgorithm, TheSeedIsInTheInitialPopulation) {
  // The seed is not offered to the run, so only the initial population can
  // hold it, and the budget is that population alone (generation 0).
  const SeededProblem s = seeded_problem();
  const long long pop = default_pop(GetParam());
  Budget budget;
  budget.evaluations = pop;
  deconflict::Run run(s.problem, budget);
  pagmo(GetParam())->run(run, {s.seed});
  EXPECT_EQ(run.evaluations(), pop);
  EXPECT_EQ(run.iterations(), 0);
  EXPECT_LE(run.best().evaluation.cost, s.seed_evaluation.cost);
  EXPECT_TRUE(run.best().evaluation.feasible);
  // Without the seed the same population has nothing feasible.
  deconflict::Run unseeded(s.problem, budget);
  pagmo(GetParam())->run(unseeded, {});
  EXPECT_FALSE(unseeded.best().evaluation.feasible);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, EveryPagmoAlgorithm, testing::ValuesIn(kAlgorithms),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(Pagmo, EveryAlgorithmIsRegisteredWithItsPopulationSize) {
  EXPECT_EQ(pagmo_entries().size(), kAlgorithms.size());
  for (const std::string& a : kAlgorithms) {
    EXPECT_EQ(optimizer_stages("pagmo:" + a), std::vector<std::string>{"pagmo:" + a});
    EXPECT_EQ(pagmo(a)->name(), "pagmo:" + a);
    EXPECT_GE(default_pop(a), 1) << a;
  }
}

TEST(Pagmo, IterationsAreGenerations) {
  // No seed is offered, so every evaluation is the optimizer's: the initial
  // population (iteration 0), then three generations.
  const SeededProblem s = seeded_problem();
  const auto dim = static_cast<long long>(s.problem.dimension());
  struct Case {
    std::string algorithm;
    std::map<std::string, double> params;
    long long evaluations;
  };
  const std::vector<Case> cases = {
      {"de", {{"pop", 20}}, 20 + 3 * 20},              // one trial vector per individual
      {"pso_gen", {{"pop", 10}}, 10 + 3 * 10},         // one batch per generation
      {"cmaes", {{"pop", 8}}, 8 + 3 * 8},              // lambda = pop samples
      {"gwo", {{"pop", 20}}, 20 + 3 * 20},             // every wolf moves once
      {"bee_colony", {{"pop", 20}}, 20 + 3 * 2 * 20},  // employed + onlooker bees
      {"sea", {{"pop", 20}}, 20 + 3 * 1},              // one mutant per generation
      {"ihs", {{"pop", 10}}, 10 + 3 * 1},              // one new harmony per generation
      {"xnes", {{"pop", 8}}, 8 + 3 * 8},
      {"sade", {{"pop", 10}}, 10 + 3 * 10},
      {"de1220", {{"pop", 10}}, 10 + 3 * 10},
      {"pso", {{"pop", 10}}, 10 + 3 * 10},  // each particle as it moves
      {"sga", {{"pop", 10}}, 10 + 3 * 10},
      {"gaco", {{"pop", 10}, {"ker", 5}}, 10 + 3 * 10},                         // one batch of ants per generation
      {"simulated_annealing", {{"pop", 4}, {"bin_size", 5}}, 4 + 3 * 5 * dim},  // one temperature = bin·dim moves
  };
  for (const Case& c : cases) {
    Budget budget;
    budget.iterations = 3;
    deconflict::Run run(s.problem, budget);
    pagmo(c.algorithm, c.params)->run(run, {s.seed});
    EXPECT_EQ(run.iterations(), 3) << c.algorithm;
    EXPECT_EQ(run.evaluations(), c.evaluations) << c.algorithm;
  }
}

TEST(Pagmo, ABudgetEndingInsideAGenerationEndsTheRunThere) {
  // 20 initial + 20 (generation 1, a full iteration) + 10 of generation 2.
  const SeededProblem s = seeded_problem();
  for (const std::string a : {"de", "gwo", "pso_gen"}) {
    Budget budget;
    budget.evaluations = 50;
    deconflict::Run run(s.problem, budget);
    pagmo(a, {{"pop", 20}})->run(run, {s.seed});
    EXPECT_EQ(run.evaluations(), 50) << a;
    EXPECT_EQ(run.iterations(), 1) << a;
  }
}

TEST(Pagmo, TheObserverStopsTheRunAfterAGeneration) {
  const SeededProblem s = seeded_problem();
  for (const std::string a : {"sade", "gwo"}) {
    StopAt stop(2);
    deconflict::Run run(s.problem, Budget{}, &stop);  // no budget: only the observer ends it
    pagmo(a, {{"pop", 10}})->run(run, {s.seed});
    EXPECT_EQ(run.iterations(), 2) << a;
    EXPECT_EQ(run.evaluations(), 10 + 2 * 10) << a;
  }
}

TEST(Pagmo, ConvergedCmaesRestartsOnceThenStops) {
  // xtol = 1e6 exceeds every step, so cmaes stops before sampling: the
  // adapter restarts it from the best individual and 7 new random points
  // (one iteration), and when the fresh start stops too, the run ends with
  // budget left.
  const SeededProblem s = seeded_problem();
  Budget budget;
  budget.evaluations = 1000;
  deconflict::Run run(s.problem, budget);
  pagmo("cmaes", {{"pop", 8}, {"xtol", 1e6}})->run(run, {s.seed});
  EXPECT_EQ(run.evaluations(), 8 + 7);
  EXPECT_EQ(run.iterations(), 1);
  EXPECT_LE(run.best().evaluation.cost, s.seed_evaluation.cost);
}

TEST(Pagmo, ExtraSeedsBeyondThePopulationAreLeftOut) {
  // Three copies of the seed in a population of two: both individuals are
  // the seed, and the budget of one generation is spent as usual.
  const SeededProblem s = seeded_problem();
  Budget budget;
  budget.iterations = 1;
  deconflict::Run run(s.problem, budget);
  pagmo("bee_colony", {{"pop", 2}})->run(run, {s.seed, s.seed, s.seed});
  EXPECT_EQ(run.evaluations(), 2 + 2 * 2);
  EXPECT_LE(run.best().evaluation.cost, s.seed_evaluation.cost);
}

TEST(Pagmo, BadCombinationsAreInputErrorsBeforeAnyWork) {
  EXPECT_THROW(pagmo("gaco", {{"pop", 20}, {"ker", 30}}), InputError);
  EXPECT_THROW(pagmo("sga", {{"pop", 10}, {"param_s", 11}}), InputError);
  EXPECT_THROW(pagmo("sga", {{"pop", 9}, {"crossover", 3}}), InputError);
  EXPECT_THROW(pagmo("pso", {{"pop", 10}, {"neighb_param", 11}}), InputError);
  EXPECT_NO_THROW(pagmo("pso", {{"pop", 10}, {"neighb_param", 11}, {"neighb_type", 1}}));
  EXPECT_THROW(pagmo("cmaes", {{"pop", 4}}), InputError);  // below the range: cmaes needs 5
  EXPECT_THROW(pagmo("sade", {{"pop", 6}}), InputError);
  EXPECT_THROW(pagmo("de", {{"F", 1.5}}), InputError);
  EXPECT_THROW(make_pagmo_optimizer("nosuch", {}, 1), InputError);
  // pagmo's own refusal, in one line without its file and line.
  try {
    pagmo("simulated_annealing", {{"Ts", 1}, {"Tf", 2}});
    ADD_FAILURE() << "Tf > Ts was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("pagmo:simulated_annealing: The final temperature", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(Pagmo, AChainStartsTheNextStageFromPagmosBest) {
  const Scenario sc = random_scenario(3, 3);
  SolveOptions o = options("de", 2000);
  o.optimizer = "pagmo:de+pagmo:cmaes";
  const SolveResult r = solve(sc, o);
  EXPECT_EQ(r.summary.evaluations, 2000);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
}

}  // namespace
}  // namespace deconflict
