// The genetic algorithm and random search: never worse than the seed,
// feasible and on time, budgets exact, the same seed giving the same result
// serially and in parallel, seeds in the initial population, elitism, each
// operator doing what its formula says, parameters checked.
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/ga.hpp"
#include "optimizers/ga_internal.hpp"
#include "optimizers/pso.hpp"
#include "optimizers/random_search.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace deconflict {
namespace {

using test::random_scenario;
using test::same_trajectories;

SolveOptions options(const std::string& optimizer, long long evaluations) {
  return test::solve_options(optimizer, evaluations, 5);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A one-dimensional population x_i = i with cost c_i, for breed().
struct Population {
  std::vector<std::vector<double>> x;
  std::vector<double> cost;
};

Population line_population(std::vector<double> cost) {
  Population p;
  for (std::size_t i = 0; i < cost.size(); ++i) p.x.push_back({static_cast<double>(i)});
  p.cost = std::move(cost);
  return p;
}

Bounds box(std::size_t dim, double lower, double upper) {
  return Bounds{std::vector<double>(dim, lower), std::vector<double>(dim, upper)};
}

// ---------------------------------------------------------------- the GA, end to end

TEST(Ga, IsNeverWorseThanItsSeedFeasibleOnTimeAndSpendsTheBudgetExactly) {
  int improved = 0;
  for (int uavs = 2; uavs <= 5; ++uavs)
    for (int k = 0; k < 5; ++k) {
      const Scenario sc = random_scenario(uavs, k);
      const SolveResult r = solve(sc, options("ga", 3000));
      ASSERT_TRUE(r.summary.seed_cost.has_value()) << sc.name;
      EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
      EXPECT_TRUE(r.record.feasible) << sc.name;
      EXPECT_TRUE(ExactDetector().report(sc, r.record.solution).empty()) << sc.name;
      EXPECT_EQ(r.summary.evaluations, 3000) << sc.name;
      if (r.record.extra["improved_by"] == "ga") {
        EXPECT_TRUE(r.record.on_time) << sc.name;
        EXPECT_LT(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
        ++improved;
      }
    }
  EXPECT_GE(improved, 10);  // the GA improves on most of the 20 seeds within 3,000 evaluations
}

TEST(Ga, EvaluationBudgetIsExactAlsoInsideAGeneration) {
  // 1: the seed alone; 37: inside the initial population; 1234: inside a generation.
  for (const long long budget : {1LL, 37LL, 1000LL, 1234LL}) {
    const SolveResult r = solve(random_scenario(3, 2), options("ga", budget));
    EXPECT_EQ(r.summary.evaluations, budget);
  }
}

TEST(Ga, IterationBudgetCountsGenerationsAndElitesAreNotEvaluatedAgain) {
  SolveOptions o;
  o.optimizer = "ga";
  o.budget.iterations = 10;
  o.params["ga"] = {{"pop", 20}, {"elites", 3}};
  const SolveResult r = solve(random_scenario(3, 2), o);
  EXPECT_EQ(r.summary.iterations, 10);
  // The seeds, the initial population (generation 0) of 20, then 10
  // generations of 20 − 3 = 17 children each: seeds + 20 + 170.
  EXPECT_GE(r.summary.seeds, 1);
  EXPECT_EQ(r.summary.evaluations, r.summary.seeds + 20 + 17 * 10);
}

TEST(Ga, SameSeedSameResultSerialAndParallelOtherSeedOtherResult) {
  const Scenario sc = random_scenario(5, 1);
  SolveOptions o = options("ga", 4000);
  const SolveResult a = test::expect_same_serially_and_in_parallel(sc, o);
  ASSERT_EQ(a.record.extra["improved_by"], "ga");  // else the comparison was of seeds
  o.seed = 6;
  const SolveResult d = solve(sc, o);
  EXPECT_FALSE(same_trajectories(a.record.solution, d.record.solution));
}

// Records what the run reports at the end of each generation.
class GenerationLog final : public Observer {
 public:
  bool on_iteration(const IterationInfo& info) override {
    infos.push_back(info);
    return true;
  }
  std::vector<IterationInfo> infos;
};

TEST(Ga, EachGenerationIsOneBatchAndTheBestNeverGetsWorse) {
  GenerationLog log;
  SolveOptions o = options("ga", 2000);
  o.params["ga"] = {{"pop", 30}, {"elites", 2}};
  o.observer = &log;
  const SolveResult r = solve(random_scenario(4, 3), o);
  ASSERT_GE(log.infos.size(), 10u);
  for (std::size_t k = 1; k < log.infos.size(); ++k) {
    EXPECT_EQ(log.infos[k].iteration, log.infos[k - 1].iteration + 1);
    EXPECT_EQ(log.infos[k].evaluations - log.infos[k - 1].evaluations, 30 - 2);  // the 28 children
    EXPECT_LE(log.infos[k].best_cost, log.infos[k - 1].best_cost);
  }
  // 2000 = seeds + 30 + 28·g + rest (0 ≤ rest < 28): g complete generations.
  EXPECT_EQ(static_cast<long long>(log.infos.size()), (2000 - r.summary.seeds - 30) / 28);
}

TEST(Ga, EverySeedWithAVectorIsInTheInitialPopulation) {
  // A good feasible vector found by a PSO run of 3,000 evaluations; the GA's
  // initial population with it as a seed (not offered to the run, so only
  // the GA can bring it in) has it as its best, and without it, 10 uniform
  // individuals, something worse.
  const auto sc = std::make_shared<const Scenario>(random_scenario(2, 0));
  const Problem problem = make_problem(sc, std::make_shared<const ExactDetector>(), ProblemSpec{});
  Budget search;
  search.evaluations = 3000;
  deconflict::Run found(problem, search);  // qualified: gtest's Test::Run hides it
  Pso(PsoParams{}, 1).run(found, {});
  ASSERT_TRUE(found.best().evaluation.feasible);
  const Seed seed{"pso", found.best().solution, found.best().x, std::nullopt};

  Budget initial;
  initial.iterations = 0;  // the initial population only
  GaParams p;
  p.pop = 10;
  deconflict::Run with_seed(problem, initial);
  Ga(p, 3).run(with_seed, {seed});
  EXPECT_EQ(with_seed.evaluations(), 10);
  EXPECT_EQ(with_seed.best().evaluation.cost, found.best().evaluation.cost);
  EXPECT_EQ(with_seed.best().x, seed.x);
  deconflict::Run without(problem, initial);
  Ga(p, 3).run(without, {});
  EXPECT_EQ(without.evaluations(), 10);
  EXPECT_GT(without.best().evaluation.cost, found.best().evaluation.cost);
}

TEST(Ga, EveryOperatorVariantImprovesOnASeed) {
  const std::vector<std::map<std::string, double>> variants = {
      {{"crossover_op", 0}, {"mutation_op", 0}},
      {{"crossover_op", 0}, {"mutation_op", 1}},
      {{"crossover_op", 1}, {"mutation_op", 0}},
      {{"crossover_op", 1}, {"mutation_op", 1}, {"alpha", 0.3}, {"sigma", 0.05}},
  };
  for (const auto& variant : variants) {
    bool improved = false;
    for (int k = 0; k < 6 && !improved; ++k) {
      SolveOptions o = options("ga", 2000);
      o.params["ga"] = variant;
      const SolveResult r = solve(random_scenario(4, k), o);
      EXPECT_TRUE(r.record.feasible);
      EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
      improved = r.record.cost.total() < *r.summary.seed_cost;
    }
    EXPECT_TRUE(improved) << "crossover_op " << variant.at("crossover_op") << ", mutation_op "
                          << variant.at("mutation_op");
  }
}

TEST(Ga, BadParametersAreInputErrors) {
  const Scenario sc = random_scenario(2, 0);
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{{"pop", 1},
                                                                               {"tournament", 41},  // > pop 40
                                                                               {"tournament", 0},
                                                                               {"elites", 40},  // = pop: no child
                                                                               {"crossover", 1.5},
                                                                               {"mutation", -0.1},
                                                                               {"crossover_op", 2},
                                                                               {"mutation_op", 0.5}}) {
    SolveOptions o = options("ga", 100);
    o.params["ga"][name] = value;
    EXPECT_THROW(solve(sc, o), InputError) << name << " = " << value;
  }
  // The constructor checks a GaParams built in code too.
  GaParams p;
  p.pop = 1;
  EXPECT_THROW(Ga(p, 1), InputError);
  p = GaParams{};
  p.mutation = 2.0;
  EXPECT_THROW(Ga(p, 1), InputError);
  p = GaParams{};
  p.pop = 4;
  p.tournament = 5;
  EXPECT_THROW(Ga(p, 1), InputError);
  p.tournament = 4;
  EXPECT_NO_THROW(Ga(p, 1));
}

// ---------------------------------------------------------------- breed(), one generation

TEST(GaBreed, TheElitesComeFirstUnchangedInOrderOfCost) {
  GaParams p;
  p.pop = 5;
  p.elites = 2;
  p.mutation = 1.0;  // every child gene moves, so only elites can equal a parent by chance
  const Ga ga(p, 1);
  // x = 0..4 with costs 5, 1, 4, 1, 3: the two best are x = 1 and x = 3 (cost
  // 1 each, the lower index first).
  const Population pop = line_population({5, 1, 4, 1, 3});
  std::mt19937_64 rng(7);
  std::vector<std::vector<double>> next;
  detail::ga_breed(ga.params(), pop.x, pop.cost, box(1, 0, 4), rng, next);
  ASSERT_EQ(next.size(), 5u);
  EXPECT_EQ(next[0], std::vector<double>{1.0});
  EXPECT_EQ(next[1], std::vector<double>{3.0});
}

TEST(GaBreed, LargerTournamentsChooseBetterParents) {
  // 200 individuals x_i = i with cost i; no crossover, no mutation: each child
  // is a copy of its tournament's winner, the least of s uniform draws, whose
  // mean is about 200/(s + 1): 100 for s = 1, 40 for s = 4.
  std::vector<double> cost(200);
  for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = static_cast<double>(i);
  const Population pop = line_population(cost);
  const auto mean_child = [&pop](int tournament) {
    GaParams p;
    p.pop = 200;
    p.elites = 0;
    p.crossover = 0.0;
    p.mutation = 0.0;
    p.tournament = tournament;
    std::mt19937_64 rng(11);
    std::vector<std::vector<double>> next;
    detail::ga_breed(Ga(p, 1).params(), pop.x, pop.cost, box(1, 0, 199), rng, next);
    double sum = 0.0;
    for (const auto& child : next) {
      EXPECT_EQ(child[0], std::round(child[0]));  // a copy of a parent
      sum += child[0];
    }
    return sum / 200.0;
  };
  EXPECT_NEAR(mean_child(1), 100.0, 12.0);
  EXPECT_NEAR(mean_child(4), 40.0, 8.0);
}

TEST(GaBreed, SbxChildrenAreSymmetricAboutTheirParents) {
  // Two parents, 0 and 1 in every one of 8 genes, in bounds wide enough that
  // clipping never acts: every SBX pair sums to p1 + p2 ∈ {0, 1, 2} per gene.
  GaParams p;
  p.pop = 2;
  p.elites = 0;
  p.crossover = 1.0;
  p.mutation = 0.0;
  p.crossover_op = 0;
  const Ga ga(p, 1);
  const std::vector<std::vector<double>> x = {std::vector<double>(8, 0.0), std::vector<double>(8, 1.0)};
  const std::vector<double> cost = {1.0, 1.0};
  std::mt19937_64 rng(3);
  int crossed = 0;
  for (int round = 0; round < 50; ++round) {
    std::vector<std::vector<double>> next;
    detail::ga_breed(ga.params(), x, cost, box(8, -100, 100), rng, next);
    for (std::size_t d = 0; d < 8; ++d) {
      const double sum = next[0][d] + next[1][d];
      EXPECT_NEAR(sum, std::round(sum), 1e-12);
      if (next[0][d] != 0.0 && next[0][d] != 1.0) ++crossed;
    }
  }
  // Half of the pairs are of distinct parents, half of their genes crossed:
  // about 50·8/4 = 100 genes off the parents' values.
  EXPECT_GT(crossed, 60);
  EXPECT_LT(crossed, 140);
}

TEST(GaBreed, BlxChildrenStayInTheWidenedInterval) {
  // Parents 0 and 1 in every gene, alpha 0.5: children uniform in
  // [0 − 0.5, 1 + 0.5] (or equal to a parent when both parents are the same).
  GaParams p;
  p.pop = 2;
  p.elites = 0;
  p.crossover = 1.0;
  p.mutation = 0.0;
  p.crossover_op = 1;
  p.alpha = 0.5;
  const Ga ga(p, 1);
  const std::vector<std::vector<double>> x = {std::vector<double>(8, 0.0), std::vector<double>(8, 1.0)};
  std::mt19937_64 rng(3);
  int outside_parents = 0;
  for (int round = 0; round < 50; ++round) {
    std::vector<std::vector<double>> next;
    detail::ga_breed(ga.params(), x, {1.0, 1.0}, box(8, -100, 100), rng, next);
    for (const auto& child : next)
      for (const double g : child) {
        EXPECT_GE(g, -0.5);
        EXPECT_LE(g, 1.5);
        if (g < 0.0 || g > 1.0) ++outside_parents;
      }
  }
  // Of 800 genes, about half from distinct parents, of which half land
  // outside [0, 1] (0.5 of the interval's width 2): about 200.
  EXPECT_GT(outside_parents, 120);
  EXPECT_LT(outside_parents, 280);
}

// Mean |child − parent| and standard deviation of the mutation steps of one
// generation of 400 children of 10 genes, every gene mutated, parents all 0
// in bounds [−10, 10] (width 20).
struct Steps {
  double mean_abs = 0.0;
  double stddev = 0.0;
};

Steps mutation_steps(GaParams p) {
  p.pop = 400;
  p.elites = 0;
  p.crossover = 0.0;
  p.mutation = 1.0;
  const std::vector<std::vector<double>> x(400, std::vector<double>(10, 0.0));
  std::mt19937_64 rng(5);
  std::vector<std::vector<double>> next;
  detail::ga_breed(Ga(p, 1).params(), x, std::vector<double>(400, 1.0), box(10, -10, 10), rng, next);
  double abs_sum = 0.0, sq_sum = 0.0;
  for (const auto& child : next)
    for (const double g : child) {
      abs_sum += std::abs(g);
      sq_sum += g * g;
    }
  return {abs_sum / 4000.0, std::sqrt(sq_sum / 4000.0)};
}

TEST(GaBreed, PolynomialMutationStepsFollowTheDistributionIndex) {
  // |δ| = 1 − v^(1/(η+1)) for v uniform on [0, 1], so E|δ| = 1/(η + 2); the
  // step is δ·width: 20/22 ≈ 0.909 for η = 20, 20/7 ≈ 2.857 for η = 5.
  GaParams p;
  p.eta_m = 20.0;
  EXPECT_NEAR(mutation_steps(p).mean_abs, 20.0 / 22.0, 0.06);
  p.eta_m = 5.0;
  EXPECT_NEAR(mutation_steps(p).mean_abs, 20.0 / 7.0, 0.2);
}

TEST(GaBreed, GaussianMutationStepsHaveSigmaTimesTheWidth) {
  // σ = 0.1 of width 20: standard deviation 2 (clipping at ±10 = 5σ is negligible).
  GaParams p;
  p.mutation_op = 1;
  p.sigma = 0.1;
  EXPECT_NEAR(mutation_steps(p).stddev, 2.0, 0.1);
}

TEST(GaBreed, ChildrenAreClippedIntoTheBounds) {
  // Parents on the upper bound, Gaussian steps of a whole width: about half
  // of the genes would leave and are clipped onto the bound.
  GaParams p;
  p.pop = 50;
  p.elites = 0;
  p.mutation = 1.0;
  p.mutation_op = 1;
  p.sigma = 1.0;
  const std::vector<std::vector<double>> x(50, std::vector<double>(4, 10.0));
  std::mt19937_64 rng(9);
  std::vector<std::vector<double>> next;
  detail::ga_breed(Ga(p, 1).params(), x, std::vector<double>(50, 1.0), box(4, -10, 10), rng, next);
  int on_bound = 0;
  for (const auto& child : next)
    for (const double g : child) {
      EXPECT_GE(g, -10.0);
      EXPECT_LE(g, 10.0);
      if (g == 10.0) ++on_bound;
    }
  EXPECT_GT(on_bound, 70);  // of 200, about 100
  EXPECT_LT(on_bound, 130);
}

TEST(GaBreed, MutationProbabilityIsPerGene) {
  // No crossover, mutation 0.05: of 400·10 genes about 200 change.
  GaParams p;
  p.pop = 400;
  p.elites = 0;
  p.crossover = 0.0;
  p.mutation = 0.05;
  const std::vector<std::vector<double>> x(400, std::vector<double>(10, 0.0));
  std::mt19937_64 rng(5);
  std::vector<std::vector<double>> next;
  detail::ga_breed(Ga(p, 1).params(), x, std::vector<double>(400, 1.0), box(10, -10, 10), rng, next);
  int changed = 0;
  for (const auto& child : next)
    for (const double g : child) changed += g != 0.0 ? 1 : 0;
  EXPECT_GT(changed, 150);
  EXPECT_LT(changed, 250);
}

// ---------------------------------------------------------------- random search

TEST(RandomSearch, IsNeverWorseThanItsSeedAndSpendsTheBudgetExactly) {
  for (int uavs = 2; uavs <= 5; ++uavs)
    for (int k = 0; k < 3; ++k) {
      const Scenario sc = random_scenario(uavs, k);
      const SolveResult r = solve(sc, options("random", 1000));  // 1000 is no multiple of 64
      ASSERT_TRUE(r.summary.seed_cost.has_value()) << sc.name;
      EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
      EXPECT_TRUE(r.record.feasible) << sc.name;
      EXPECT_EQ(r.summary.evaluations, 1000) << sc.name;
    }
}

TEST(RandomSearch, IterationsAreBatches) {
  SolveOptions o;
  o.optimizer = "random";
  o.budget.iterations = 5;
  o.params["random"]["batch"] = 10;
  const SolveResult r = solve(random_scenario(3, 2), o);
  EXPECT_EQ(r.summary.iterations, 5);
  EXPECT_EQ(r.summary.evaluations, r.summary.seeds + 5 * 10);
}

TEST(RandomSearch, SameSeedSameResultSerialAndParallel) {
  const Scenario sc = random_scenario(2, 1);
  // The one-at-a-time seed is late, so random points improve on it and the
  // comparison is of random points, not of seeds.
  SolveOptions o = options("random", 3000);
  o.seeder = "one-at-a-time";
  const SolveResult a = test::expect_same_serially_and_in_parallel(sc, o);
  EXPECT_EQ(a.record.extra["improved_by"], "random");
}

TEST(RandomSearch, IsWorseThanPsoAndGaOnFiveUavs) {
  // Measured medians over these 10 scenarios at 3,000 evaluations, optimizer
  // seeds 1-8: pso 40.88-41.38, ga 40.97-41.40, random 42.32-43.24: the gap
  // is never under 0.9, so the comparison of medians is robust.
  std::vector<double> random, pso, ga;
  for (int k = 0; k < 10; ++k) {
    const Scenario sc = random_scenario(5, k);
    random.push_back(solve(sc, options("random", 3000)).record.cost.total());
    pso.push_back(solve(sc, options("pso", 3000)).record.cost.total());
    ga.push_back(solve(sc, options("ga", 3000)).record.cost.total());
  }
  EXPECT_LT(median(pso), median(random));
  EXPECT_LT(median(ga), median(random));
}

TEST(RandomSearch, BadBatchIsAnInputError) {
  SolveOptions o = options("random", 100);
  o.params["random"]["batch"] = 0;
  EXPECT_THROW(solve(random_scenario(2, 0), o), InputError);
  EXPECT_THROW(RandomSearch(RandomSearchParams{0}, 1), InputError);
}

}  // namespace
}  // namespace deconflict
