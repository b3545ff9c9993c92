// Our PSO against pagmo's (pagmo:pso, through the adapter) on the same
// 5-UAV random scenarios of the paper's size, in the same run:
//   BM_PagmoCost      the cost each reaches in 5,000 evaluations (counters:
//                     mean cost, mean seed cost, share feasible), over
//                     10 scenarios x 3 optimizer seeds, through solve().
//   BM_PagmoEvalTime  CPU time per evaluation of each optimizer (its run()
//                     / its evaluations) against the bare cost function,
//                     Problem::evaluate in a loop over the very vectors that
//                     optimizer evaluated (`bare_ns`), and where the
//                     difference goes: the same vectors through the Run alone
//                     (`run_ns`: the framework's bookkeeping) and through the
//                     pagmo problem the adapter gives pagmo (`adapter_ns`:
//                     pagmo::problem::fitness, the adapter, the Run). What is
//                     left of `ns_per_eval` is the algorithm's own work (its
//                     random numbers and vector arithmetic).
// The vectors are recorded in a first, untimed run through an encoding that
// logs each decode (the timed run, with the same seed, evaluates the same
// ones); the log also holds the decodes the Run does for each improvement,
// so the replays evaluate slightly more vectors than the optimizer did, and
// every figure is per vector evaluated.
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/pagmo/internal.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"
#include "solver/solve.hpp"

#include <benchmark/benchmark.h>

#include <ctime>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace deconflict;

constexpr int kScenarios = 10;
constexpr long long kEvaluations = 5000;
const std::vector<std::string> kOptimizers = {"pso", "pagmo:pso"};

std::vector<Scenario> paper_scenarios() {
  std::vector<Scenario> out;
  for (int k = 0; k < kScenarios; ++k)
    out.push_back(generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), k));
  return out;
}

void BM_PagmoCost(benchmark::State& state) {
  const std::string optimizer = kOptimizers[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(optimizer);
  const std::vector<Scenario> scenarios = paper_scenarios();
  double cost = 0.0, seed_cost = 0.0;
  long long feasible = 0, runs = 0;
  for (auto _ : state)
    for (const Scenario& sc : scenarios)
      for (const std::uint64_t seed : {1, 2, 3}) {
        SolveOptions o;
        o.optimizer = optimizer;
        o.budget.evaluations = kEvaluations;
        o.seed = seed;
        const SolveResult r = solve(sc, o);
        cost += r.record.cost.total();
        seed_cost += r.summary.seed_cost.value_or(0.0);
        feasible += r.record.feasible ? 1 : 0;
        ++runs;
      }
  const auto n = static_cast<double>(runs);
  state.counters["cost"] = cost / n;
  state.counters["seed_cost"] = seed_cost / n;
  state.counters["feasible"] = static_cast<double>(feasible) / n;
}
BENCHMARK(BM_PagmoCost)->DenseRange(0, 1)->Iterations(1)->Unit(benchmark::kMillisecond);

// Forwards to the problem's own encoding and logs every vector decoded.
class RecordingEncoding final : public Encoding {
 public:
  RecordingEncoding(const Encoding& inner, std::vector<std::vector<double>>& log) : inner_(inner), log_(log) {}
  std::string name() const override { return inner_.name(); }
  const Bounds& bounds() const override { return inner_.bounds(); }
  const std::vector<int>& variables() const override { return inner_.variables(); }
  void decode_into(std::span<const double> x, Solution& out) const override {
    log_.emplace_back(x.begin(), x.end());
    inner_.decode_into(x, out);
  }
  std::optional<std::vector<double>> encode(const Solution& solution) const override { return inner_.encode(solution); }

 private:
  const Encoding& inner_;
  std::vector<std::vector<double>>& log_;
};

// What solve() builds before the optimizer runs: the seeds of `auto` (each
// seeder that succeeds; identity never does, every scenario of the family
// has a conflict), the problem over the UAVs in conflict and those a seed
// moved, and each seed's vector.
struct Prepared {
  std::shared_ptr<const Scenario> scenario;
  std::shared_ptr<const Detector> detector;
  std::vector<Seed> seeds;
  Problem problem;
};

Prepared prepare(const Scenario& s) {
  auto sc = std::make_shared<const Scenario>(s);
  std::shared_ptr<const Detector> detector = std::make_shared<const ExactDetector>();
  const Solution nominal = nominal_plan(*sc);
  std::vector<Seed> seeds;
  ProblemSpec spec;
  for (const std::string name : {"one-at-a-time", "roundabout", "two-velocity"}) {
    SeedResult r = make_seeder(name)->seed(*sc, *detector);
    if (!r.solution) continue;
    for (std::size_t i = 0; i < nominal.trajectories.size(); ++i)
      if (!same_plan(Solution{{r.solution->trajectories[i]}}, Solution{{nominal.trajectories[i]}}))
        spec.extra.push_back(static_cast<int>(i));
    seeds.push_back(Seed{name, std::move(*r.solution), std::nullopt, std::nullopt});
  }
  Problem problem = make_problem(sc, detector, spec);
  for (Seed& seed : seeds) seed.x = problem.encoding().encode(seed.solution);
  return {sc, detector, std::move(seeds), std::move(problem)};
}

// CPU time of this thread: the machine is shared, and a wall clock would
// count the time other processes hold the core.
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timed {
  double seconds = 0.0;
  long long evaluations = 0;  // the optimizer's (not the seeds' offers)
  double best = 0.0;
};

Timed run_optimizer(const Problem& problem, const std::vector<Seed>& seeds, const std::string& optimizer) {
  Budget budget;
  budget.evaluations = kEvaluations;
  Run run(problem, budget);
  for (const Seed& seed : seeds) run.offer(seed);
  const long long offered = run.evaluations();
  const auto opt = make_optimizer(optimizer, {}, 1);
  const double t0 = thread_seconds();
  opt->run(run, seeds);
  const double t1 = thread_seconds();
  return {t1 - t0, run.evaluations() - offered, run.best().evaluation.cost};
}

// CPU seconds of f().
template <class F>
double cpu_seconds(F&& f) {
  const double t0 = thread_seconds();
  f();
  return thread_seconds() - t0;
}

Budget evaluations_budget(std::size_t n) {
  Budget b;
  b.evaluations = static_cast<long long>(n);
  return b;
}

void BM_PagmoEvalTime(benchmark::State& state) {
  const std::string optimizer = kOptimizers[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(optimizer);
  std::vector<Prepared> prepared;
  for (const Scenario& sc : paper_scenarios()) prepared.push_back(prepare(sc));
  double optimizer_s = 0.0, bare_s = 0.0, run_s = 0.0, adapter_s = 0.0;
  long long evaluations = 0, replayed = 0;
  for (auto _ : state) {
    double iteration_s = 0.0;
    for (const Prepared& p : prepared) {
      std::vector<std::vector<double>> xs;
      const Problem recording(p.scenario, std::make_shared<const RecordingEncoding>(p.problem.encoding(), xs),
                              p.detector);
      const Timed recorded = run_optimizer(recording, p.seeds, optimizer);
      const Timed timed = run_optimizer(p.problem, p.seeds, optimizer);
      if (timed.evaluations != recorded.evaluations || timed.best != recorded.best) {
        state.SkipWithError("the timed run did not repeat the recorded one");
        return;
      }
      Solution scratch;
      bare_s += cpu_seconds([&] {
        for (const std::vector<double>& x : xs) benchmark::DoNotOptimize(p.problem.evaluate(x, scratch).cost);
      });
      Run replay(p.problem, evaluations_budget(xs.size()));
      run_s += cpu_seconds([&] {
        for (const std::vector<double>& x : xs) benchmark::DoNotOptimize(replay.evaluate(x));
      });
      Run through_pagmo(p.problem, evaluations_budget(xs.size()));
      adapter_s += cpu_seconds([&] { benchmark::DoNotOptimize(detail::evaluate_through_pagmo(through_pagmo, xs)); });
      optimizer_s += timed.seconds;
      evaluations += timed.evaluations;
      replayed += static_cast<long long>(xs.size());
      iteration_s += timed.seconds;
    }
    state.SetIterationTime(iteration_s);
  }
  const double per_eval_ns = 1e9 * optimizer_s / static_cast<double>(evaluations);
  const auto per_vector_ns = [&](double seconds) { return 1e9 * seconds / static_cast<double>(replayed); };
  const double bare_ns = per_vector_ns(bare_s);
  state.counters["ns_per_eval"] = per_eval_ns;
  state.counters["bare_ns"] = bare_ns;
  state.counters["run_ns"] = per_vector_ns(run_s);
  state.counters["adapter_ns"] = per_vector_ns(adapter_s);
  state.counters["overhead_pct"] = 100.0 * (per_eval_ns / bare_ns - 1.0);
  state.counters["run_overhead_pct"] = 100.0 * (per_vector_ns(run_s) / bare_ns - 1.0);
  state.counters["adapter_overhead_pct"] = 100.0 * (per_vector_ns(adapter_s) / bare_ns - 1.0);
}
BENCHMARK(BM_PagmoEvalTime)->DenseRange(0, 1)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
