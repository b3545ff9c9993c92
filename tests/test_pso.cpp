// The PSO's registered configurations and the chains' budget: the tuned
// default leaves a seed the paper's swarm stays on, the paper's
// configuration repeats the former default to the bit, the textbook
// baseline takes no seed particle, and a chain spends its whole evaluation
// budget and records what each stage used.
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/chain.hpp"
#include "optimizers/pso.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace deconflict {
namespace {

using test::random_scenario;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

using test::solve_options;

TEST(Pso, LeavesTheSeedOnTheEightUavCircle) {
  // Every pair conflicts and no seed is a vector of the encoding, so the
  // swarm must find its own way below the roundabout seed (81.60). The
  // paper's configuration never does: 81.60, 77.82 and 81.60 for seeds 1-3;
  // without its budget-aware parts the default ends at 75.89 (seeds 1-5).
  const Scenario sc = generate_scenario("circle", family_options("circle", {{"uavs", 8}}), 0);
  std::vector<double> costs;
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const SolveResult r = solve(sc, solve_options("pso", 10000, seed));
    ASSERT_TRUE(r.summary.seed_cost.has_value());
    EXPECT_TRUE(r.record.feasible);
    costs.push_back(r.record.cost.total());
  }
  EXPECT_LE(median(costs), 75.0);
}

TEST(Pso, ThePaperConfigurationIsTheFormerDefaultToTheBit) {
  // Costs of the former default `pso` (the paper's Algorithm 1 with ω 0.8,
  // swarm 40), 3,000 evaluations, seed 5, on these scenarios.
  const std::vector<std::pair<int, double>> former = {
      {0, 43.184234051410947}, {1, 41.501684845426091}, {2, 40.378604225925152}, {3, 31.2618466671961}};
  for (const auto& [index, cost] : former) {
    const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), index);
    EXPECT_EQ(solve(sc, solve_options("pso:paper", 3000, 5)).record.cost.total(), cost) << index;
  }
  const Scenario circle = generate_scenario("circle", family_options("circle", {{"uavs", 8}}), 0);
  EXPECT_EQ(solve(circle, solve_options("pso:paper", 10000, 2)).record.cost.total(), 77.819990007147638);
}

TEST(Pso, TheTextbookBaselineTakesNoSeedParticle) {
  // A good vector, not offered to the run: only a swarm that takes it as a
  // particle has it in its initial swarm.
  const auto sc = std::make_shared<const Scenario>(random_scenario(3, 0));
  const Problem problem = make_problem(sc, std::make_shared<const ExactDetector>(), ProblemSpec{});
  Budget search;
  search.evaluations = 3000;
  deconflict::Run found(problem, search);  // qualified: gtest's Test::Run hides it
  make_optimizer("pso", {}, 1)->run(found, {});
  const Seed seed{"pso", found.best().solution, found.best().x, std::nullopt};

  Budget initial;
  initial.iterations = 0;  // the initial swarm only
  for (const char* name : {"pso", "pso:paper", "pso:textbook"}) {
    deconflict::Run run(problem, initial);
    make_optimizer(name, {}, 3)->run(run, {seed});
    if (std::string(name) == "pso:textbook") {
      EXPECT_GT(run.best().evaluation.cost, found.best().evaluation.cost) << name;
    } else {
      EXPECT_EQ(run.best().evaluation.cost, found.best().evaluation.cost) << name;
    }
  }
}

TEST(Pso, EachConfigurationRecordsItsOwnName) {
  const Scenario sc = random_scenario(4, 1);
  for (const char* name : {"pso", "pso:paper", "pso:textbook"}) {
    const SolveResult r = solve(sc, solve_options(name, 3000, 1));
    ASSERT_LT(r.record.cost.total(), *r.summary.seed_cost) << name;
    EXPECT_EQ(r.record.extra["improved_by"], name);
  }
}

TEST(Chain, SpendsItsWholeEvaluationBudget) {
  // Ceres stops once it has converged; the chain then runs again on what is
  // left. Before, pso+ceres stopped at 4,001-4,320 of 5,000.
  for (int index = 0; index < 3; ++index) {
    const SolveResult r = solve(random_scenario(5, index), solve_options("pso+ceres", 5000, 1));
    EXPECT_GE(r.summary.evaluations, 5000 - 40) << index;  // within one batch of the swarm (40)
    EXPECT_LE(r.summary.evaluations, 5000) << index;
  }
}

TEST(Chain, RecordsWhatEachStageUsed) {
  const auto sc = std::make_shared<const Scenario>(random_scenario(5, 1));
  const Problem problem = make_problem(sc, std::make_shared<const ExactDetector>(), ProblemSpec{});
  Budget budget;
  budget.evaluations = 5000;
  deconflict::Run run(problem, budget);
  make_optimizer("pso+ceres", {}, 1)->run(run, {});
  const std::vector<StageUse>& stages = run.stages();
  ASSERT_GE(stages.size(), 2u);
  long long evaluations = 0;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    EXPECT_EQ(stages[k].name, k % 2 == 0 ? "pso" : "ceres") << k;
    EXPECT_GE(stages[k].wall_s, 0.0) << k;
    if (k > 0) {
      EXPECT_LE(stages[k].best_cost, stages[k - 1].best_cost) << k;  // the best so far never worsens
    }
    evaluations += stages[k].evaluations;
  }
  EXPECT_EQ(stages.back().best_cost, run.best().evaluation.cost);
  EXPECT_EQ(evaluations, run.evaluations());
  EXPECT_EQ(stages[0].evaluations, 4000);  // share 0.8 of the budget
  EXPECT_GE(run.evaluations(), 5000 - 40);
}

// A stop (a signal, through the observer) ends even the first iteration of
// a huge swarm within a chunk of particles, not after all of them. Asked for
// once the seed is in, so that the seeding is not stopped too.
struct StopAfterTheSeed : Observer {
  bool seeded = false;
  void on_improvement(const TraceEntry&) override { seeded = true; }
  bool stop_requested() const override { return seeded; }
};

TEST(Pso, AStopEndsAHugeSwarmWithinAChunk) {
  const Scenario sc = random_scenario(5, 1);
  SolveOptions o = solve_options("pso", 1'000'000, 1);
  o.params["pso"]["swarm"] = 100000;
  StopAfterTheSeed stop;
  o.observer = &stop;
  const SolveResult r = solve(sc, o);
  EXPECT_TRUE(r.record.feasible);  // the seed
  EXPECT_LE(r.summary.evaluations, 2 * 256);
}

}  // namespace
}  // namespace deconflict
