// Evaluating one batch of 64 vectors of a 5-UAV problem (random family,
// seed 1, scenario 0, the problem solve() builds), serial and on TBB: the
// C++ side of the Python module's Problem.evaluate target.
// deconflict_tools.bench_python runs this and the same batch from Python in turns
// and prints the ratio; the counter cost_sum shows both saw the same batch.
#include "generators/families.hpp"
#include "solver/solve.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

// x[k][d] = lower + u (upper - lower), u = frac((k D + d + 1) / golden ratio):
// spread over the box, and the same batch in C++ and Python bit for bit.
std::vector<std::vector<double>> golden_batch(const deconflict::Bounds& b, std::size_t rows) {
  std::vector<std::vector<double>> xs(rows, std::vector<double>(b.size()));
  for (std::size_t k = 0; k < rows; ++k)
    for (std::size_t d = 0; d < b.size(); ++d) {
      const double u = std::fmod(static_cast<double>(k * b.size() + d + 1) * 0.6180339887498949, 1.0);
      xs[k][d] = b.lower[d] + u * (b.upper[d] - b.lower[d]);
    }
  return xs;
}

void BM_ProblemEvaluateBatch64(benchmark::State& state) {
  using namespace deconflict;
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), 0);
  const PreparedProblem prepared = prepare_problem(sc, SolveOptions{});
  const std::vector<std::vector<double>> xs = golden_batch(prepared.problem.bounds(), 64);
  std::vector<Evaluation> out(xs.size());
  for (auto _ : state) {
    prepared.problem.evaluate_batch(xs, out, state.range(0) == 1);
    benchmark::DoNotOptimize(out.data());
  }
  double sum = 0.0;
  for (const Evaluation& e : out) sum += e.cost;
  state.counters["cost_sum"] = sum;
  state.counters["dimension"] = static_cast<double>(prepared.problem.dimension());
}

}  // namespace

BENCHMARK(BM_ProblemEvaluateBatch64)->ArgName("parallel")->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMicrosecond);
