// The GA's and random search's own overhead, next to the ~1 µs an evaluation
// of 5 UAVs costs: one generation of breed() (selection, crossover,
// mutation, clipping) per child, for each operator pair; and whole runs of
// 5,000 evaluations of pso, ga and random on five-UAV random scenarios.
#include "generators/families.hpp"
#include "optimizers/ga.hpp"
#include "optimizers/ga_internal.hpp"
#include "solver/solve.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace deconflict;

Scenario five_uav_scenario(int index) {
  return generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), index);
}

// Args: crossover_op (0 SBX, 1 BLX-α), mutation_op (0 polynomial, 1 Gaussian).
// 40 individuals of 20 genes (5 UAVs of the paper's encoding: waypoint, speed).
void BM_GaBreedPerChild(benchmark::State& state) {
  GaParams p;
  p.crossover_op = static_cast<int>(state.range(0));
  p.mutation_op = static_cast<int>(state.range(1));
  const Ga ga(p, 1);
  constexpr std::size_t kDim = 20;
  const Bounds bounds{std::vector<double>(kDim, 0.0), std::vector<double>(kDim, 10.0)};
  std::mt19937_64 rng(3);
  std::vector<std::vector<double>> x(static_cast<std::size_t>(p.pop), std::vector<double>(kDim));
  std::vector<double> cost(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (double& g : x[i]) g = 10.0 * uniform01(rng);
    cost[i] = uniform01(rng);
  }
  std::vector<std::vector<double>> next;
  for (auto _ : state) {
    detail::ga_breed(ga.params(), x, cost, bounds, rng, next);
    benchmark::DoNotOptimize(next.back().back());
  }
  state.SetItemsProcessed(state.iterations() * (p.pop - p.elites));
}
BENCHMARK(BM_GaBreedPerChild)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kNanosecond);

// Arg: 0 = pso, 1 = ga, 2 = random; 5,000 evaluations, 20 scenarios cycled.
void BM_Solve5000Evaluations(benchmark::State& state) {
  static const char* const kNames[] = {"pso", "ga", "random"};
  std::vector<Scenario> scenarios;
  for (int k = 0; k < 20; ++k) scenarios.push_back(five_uav_scenario(k));
  SolveOptions o;
  o.optimizer = kNames[state.range(0)];
  o.budget.evaluations = 5000;
  std::size_t k = 0;
  for (auto _ : state) {
    const SolveResult r = solve(scenarios[k++ % scenarios.size()], o);
    benchmark::DoNotOptimize(r.record.cost.total());
  }
  state.SetLabel(o.optimizer);
}
BENCHMARK(BM_Solve5000Evaluations)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
