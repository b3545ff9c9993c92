// The NLopt adapter: every offered algorithm keeps the anytime contract
// (feasible, never worse than its seed, the evaluation budget spent exactly,
// the same seed giving the same plan), honours time, iteration and observer
// stops, starts from the seeds, and refuses the algorithms it cannot run.
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/nlopt/adapter.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace deconflict {
namespace {

using test::random_scenario;
using test::same_trajectories;
using test::StopAt;

Scenario small_scenario() { return random_scenario(3, 0); }

SolveOptions options(const std::string& algorithm, long long evaluations) {
  SolveOptions o = test::solve_options("nlopt:" + algorithm, evaluations, 7);
  // The roundabout's seed leaves room to improve (27.27 against about 26.2);
  // the default seeder's vertical seed is within 0.06 of the optimum here.
  o.seeder = "roundabout";
  return o;
}

// The problem solve() builds for the scenario, every UAV a variable.
struct Fixture {
  std::shared_ptr<const Scenario> scenario = std::make_shared<const Scenario>(small_scenario());
  std::shared_ptr<const Detector> detector = std::make_shared<ExactDetector>();
  Problem problem = make_problem(scenario, detector, [] {
    ProblemSpec spec;
    spec.all_uavs = true;
    return spec;
  }());
};

TEST(Nlopt, EveryOfferedAlgorithmIsRegisteredOnce) {
  std::vector<std::string> registered;
  for (const OptimizerEntry& e : optimizer_registry())
    if (e.info.name.starts_with("nlopt:")) registered.push_back(e.info.name.substr(6));
  EXPECT_EQ(registered, nlopt_algorithms());
  // The derivative-free algorithms of NLopt 2.7.1 that take bounds, need
  // neither gradients nor constraints, are distinct and stay within a
  // budget (LN_NEWUOA_BOUND does not) and are safe in parallel runs (the
  // original DIRECT code is not): 5 local + 9 global.
  EXPECT_EQ(registered.size(), 14u);
  for (const char* name : {"LN_COBYLA", "LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_PRAXIS",
                           "GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH",
                           "GN_MLSL_LDS"})
    EXPECT_NE(std::find(registered.begin(), registered.end(), name), registered.end()) << name;
}

TEST(Nlopt, EveryAlgorithmIsFeasibleNoWorseThanItsSeedExactOnBudgetAndDeterministic) {
  const Scenario sc = small_scenario();
  int improved = 0;
  for (const std::string& algorithm : nlopt_algorithms()) {
    const SolveOptions o = options(algorithm, 1500);
    const SolveResult a = solve(sc, o);
    ASSERT_TRUE(a.summary.seed_cost.has_value()) << algorithm;
    EXPECT_TRUE(a.record.feasible) << algorithm;
    EXPECT_LE(a.record.cost.total(), *a.summary.seed_cost) << algorithm;
    // Restarts are on by default, so every algorithm spends the whole budget.
    EXPECT_EQ(a.summary.evaluations, 1500) << algorithm;
    const SolveResult b = solve(sc, o);
    EXPECT_TRUE(same_trajectories(a.record.solution, b.record.solution)) << algorithm;
    EXPECT_EQ(a.record.cost.total(), b.record.cost.total()) << algorithm;
    if (a.record.cost.total() < *a.summary.seed_cost - 0.1) ++improved;
  }
  // They search: all 14 improve on the seed by more than 0.1 at the time of
  // writing (the seed costs 27.27; the worst, PRAXIS, reaches 26.77).
  EXPECT_GE(improved, 13);
}

TEST(Nlopt, ADifferentSeedChangesARandomisedAlgorithm) {
  const Scenario sc = small_scenario();
  SolveOptions o = options("GN_CRS2_LM", 1500);
  const SolveResult a = solve(sc, o);
  o.seed = 8;
  const SolveResult b = solve(sc, o);
  EXPECT_NE(a.record.cost.total(), b.record.cost.total());
}

TEST(Nlopt, WithoutRestartsALocalRunEndsWhenItConverges) {
  const Scenario sc = small_scenario();
  SolveOptions o = options("LN_SBPLX", 1500);
  o.params["nlopt:LN_SBPLX"] = {{"restart", 0}, {"xtol_rel", 1e-2}};
  const SolveResult once = solve(sc, o);
  EXPECT_LT(once.summary.evaluations, 1500);
  EXPECT_GT(once.summary.evaluations, once.summary.seeds);  // it did run
  o.params["nlopt:LN_SBPLX"]["restart"] = 1;
  EXPECT_EQ(solve(sc, o).summary.evaluations, 1500);
}

TEST(Nlopt, ATimeBudgetIsHonouredAndSpent) {
  const Scenario sc = small_scenario();
  for (const char* algorithm : {"LN_BOBYQA", "GN_DIRECT_L", "GN_MLSL_LDS", "GN_ISRES"}) {
    SolveOptions o;
    o.optimizer = std::string("nlopt:") + algorithm;
    o.budget.time_s = 0.1;
    const SolveResult r = solve(sc, o);
    EXPECT_GE(r.summary.wall_s, 0.1) << algorithm;  // restarts use all of it
    EXPECT_LE(r.summary.wall_s, 0.15) << algorithm;
    EXPECT_TRUE(r.record.feasible) << algorithm;
  }
}

TEST(Nlopt, AnIterationIsDimensionPlusOneEvaluations) {
  const Fixture f;
  const auto n = static_cast<long long>(f.problem.dimension());
  ASSERT_GT(n, 0);
  for (const char* algorithm : {"LN_COBYLA", "GN_DIRECT", "GN_MLSL"}) {
    Budget budget;
    budget.iterations = 7;
    deconflict::Run run(f.problem, budget);
    NloptOptimizer(algorithm, {}, 1).run(run, {});
    EXPECT_EQ(run.iterations(), 7) << algorithm;
    // No seed was offered: every evaluation is the optimizer's, 7·(n + 1).
    EXPECT_EQ(run.evaluations(), 7 * (n + 1)) << algorithm;
  }
}

TEST(Nlopt, TheObserverStopsTheRunAtTheEndOfAnIteration) {
  const Fixture f;
  const auto n = static_cast<long long>(f.problem.dimension());
  StopAt observer(3);
  Budget budget;
  budget.evaluations = 100000;
  deconflict::Run run(f.problem, budget, &observer);
  NloptOptimizer("GN_ESCH", {}, 1).run(run, {});
  EXPECT_EQ(run.iterations(), 3);
  EXPECT_EQ(run.evaluations(), 3 * (n + 1));
}

TEST(Nlopt, TheFirstEvaluationIsTheFirstSeedWithAVector) {
  const Fixture f;
  const Bounds& b = f.problem.bounds();
  // Away from the centre (where DIRECT would start anyway) and from the
  // bounds (which BOBYQA keeps its first step inside): 30 % into each range.
  std::vector<double> x(b.size());
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = b.lower[d] + 0.3 * (b.upper[d] - b.lower[d]);
  const std::vector<Seed> seeds = {Seed{"no vector", f.problem.encoding().decode(x), std::nullopt, std::nullopt},
                                   Seed{"start", f.problem.encoding().decode(x), x, std::nullopt}};
  for (const std::string& algorithm : nlopt_algorithms()) {
    if (algorithm.find("DIRECT") != std::string::npos) continue;  // DIRECT starts from the centre
    Budget budget;
    budget.evaluations = 1;
    deconflict::Run run(f.problem, budget);  // the seeds are not offered: the one evaluation is NLopt's
    NloptOptimizer(algorithm, {}, 1).run(run, seeds);
    ASSERT_TRUE(run.best().x.has_value()) << algorithm;
    EXPECT_EQ(*run.best().x, x) << algorithm;
  }
}

TEST(Nlopt, TheIncumbentComesBeforeTheSeeds) {
  // In a chain the incumbent (the last stage's best) is where to go on from.
  const Fixture f;
  const Bounds& b = f.problem.bounds();
  std::vector<double> worse(b.size()), better(b.size());
  for (std::size_t d = 0; d < b.size(); ++d) {
    worse[d] = b.lower[d] + 0.3 * (b.upper[d] - b.lower[d]);
    better[d] = b.lower[d] + 0.7 * (b.upper[d] - b.lower[d]);
  }
  if (f.problem.evaluate(better).cost > f.problem.evaluate(worse).cost) std::swap(worse, better);
  ASSERT_LT(f.problem.evaluate(better).cost, f.problem.evaluate(worse).cost);
  for (const char* algorithm : {"LN_COBYLA", "LN_SBPLX", "GN_CRS2_LM"}) {
    Budget budget;
    budget.evaluations = 2;
    deconflict::Run run(f.problem, budget);
    run.offer(Seed{"incumbent", f.problem.encoding().decode(worse), worse, std::nullopt});
    // Starting from the seed would make `better` the incumbent in NLopt's one
    // evaluation; starting from the incumbent re-evaluates `worse`.
    NloptOptimizer(algorithm, {}, 1).run(run, {Seed{"seed", f.problem.encoding().decode(better), better, std::nullopt}});
    EXPECT_EQ(run.evaluations(), 2) << algorithm;
    EXPECT_EQ(*run.best().x, worse) << algorithm;
  }
}

TEST(Nlopt, UnknownAndUnsuitableAlgorithmsAreRefused) {
  EXPECT_THROW(make_optimizer("nlopt:LD_MMA", {}, 1), InputError);  // gradient-based
  EXPECT_THROW(make_optimizer("nlopt:NOSUCH", {}, 1), InputError);
  EXPECT_THROW(solve(small_scenario(), options("LD_MMA", 100)), InputError);
  const auto message = [](const std::string& algorithm) {
    try {
      NloptOptimizer(algorithm, {}, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("LD_MMA").find("gradients"), std::string::npos);
  EXPECT_NE(message("GD_STOGO").find("gradients"), std::string::npos);
  EXPECT_NE(message("LN_NEWUOA").find("bounds"), std::string::npos);
  EXPECT_NE(message("LN_AUGLAG").find("constraints"), std::string::npos);
  EXPECT_NE(message("GN_AGS").find("not compiled"), std::string::npos);
  EXPECT_NE(message("GN_DIRECT_NOSCAL").find("GN_DIRECT_L_NOSCAL"), std::string::npos);
  EXPECT_NE(message("NOSUCH").find("unknown"), std::string::npos);
}

TEST(Nlopt, ParametersAreCheckedAndOnlyWhereTheyApply) {
  ComponentParams p;
  p["nlopt:LN_SBPLX"]["population"] = 40;  // a local method has no population
  EXPECT_THROW(make_optimizer("nlopt:LN_SBPLX", p, 1), InputError);
  p.clear();
  p["nlopt:GN_CRS2_LM"]["population"] = 40;
  EXPECT_NO_THROW(make_optimizer("nlopt:GN_CRS2_LM", p, 1));
  p["nlopt:GN_CRS2_LM"]["step"] = 0;
  EXPECT_THROW(make_optimizer("nlopt:GN_CRS2_LM", p, 1), InputError);
  p.clear();
  p["nlopt:GN_MLSL"]["local"] = 5;  // five local optimizers: 0-4
  EXPECT_THROW(make_optimizer("nlopt:GN_MLSL", p, 1), InputError);
  // The order the `local` parameter documents; SBPLX (local = 0) the default.
  EXPECT_EQ(nlopt_local_algorithms(), (std::vector<std::string>{"LN_SBPLX", "LN_COBYLA", "LN_BOBYQA", "LN_NELDERMEAD",
                                                                "LN_PRAXIS"}));
  NloptParams bad;
  bad.restart_spread = 2;
  EXPECT_THROW(NloptOptimizer("LN_COBYLA", bad, 1), InputError);
}

TEST(Nlopt, APopulationSmallerThanASimplexIsAnInputError) {
  // CRS2 needs population >= dimension + 1; NLopt's refusal becomes an InputError.
  ComponentParams p;
  p["nlopt:GN_CRS2_LM"]["population"] = 2;
  const Fixture f;
  ASSERT_GT(f.problem.dimension(), 1u);
  Budget budget;
  budget.evaluations = 100;
  deconflict::Run run(f.problem, budget);
  EXPECT_THROW(make_optimizer("nlopt:GN_CRS2_LM", p, 1)->run(run, {}), InputError);
}

}  // namespace
}  // namespace deconflict
