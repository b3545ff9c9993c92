// Cost of conflict detection: a full evaluation (the cost of core/cost.hpp
// with the detector's severity, kinematic checks included) at the paper's size
// (5 UAVs in a 10 m square, 2 segments each), at 50 and at 1,000 UAVs, for the
// exact and the sampled (0.1 s) detector on the same inputs; the 1,000-UAV
// full report with about 1 % of pairs in conflict; and the broad phase on and
// off at growing UAV counts, which sets kDefaultBroadPhaseMinUavs; and exact
// against sampled at 5 UAVs on longer missions.
//
// Inputs are built here (not by generators/, so that these figures do not move
// when the families do): each UAV crosses the square from one side to another
// through an intermediate waypoint near the middle, at a random altitude and
// nominal speed, everyone starting at t = 0 as in the paper. A benchmark cycles
// through several such inputs, so a figure is an average, not one lucky draw.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/cost.hpp"
#include "detectors/broad_phase.hpp"
#include "detectors/exact.hpp"
#include "detectors/sampled.hpp"
#include "problems/catalog.hpp"
#include "problems/incremental.hpp"

#include <tbb/global_control.h>

namespace deconflict {
namespace {

struct Input {
  Scenario scenario;
  Solution solution;
};

// A point on side `side` (0..3) of the square [0, size]², a fraction f along it.
Vec3 on_side(int side, double f, double size, double z) {
  switch (side) {
    case 0:
      return Vec3(f * size, 0.0, z);
    case 1:
      return Vec3(size, f * size, z);
    case 2:
      return Vec3((1.0 - f) * size, size, z);
    default:
      return Vec3(0.0, (1.0 - f) * size, z);
  }
}

// UAV i of an input: a quadrotor flying `waypoints` from t = 0 at `speed`
// (m/s, in [0.5, 1.5) as drawn).
UavSpec bench_uav(int i, std::vector<Vec3> waypoints, double speed) {
  UavSpec uav;
  uav.id = std::to_string(i);
  uav.waypoints = std::move(waypoints);
  uav.start_time = 0.0;
  uav.eta = uav.route_length() / speed;
  uav.envelope = quadrotor_envelope();
  return uav;
}

Input make_input(int uavs, double size, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> side(0, 3);
  std::uniform_int_distribution<int> other_side(1, 3);
  Input in;
  in.scenario.name = "bench";
  in.scenario.workspace = {Vec3(0, 0, 0), Vec3(size, size, 3.0)};
  for (int i = 0; i < uavs; ++i) {
    const int from_side = side(rng);
    const int to_side = (from_side + other_side(rng)) % 4;
    const Vec3 from = on_side(from_side, unit(rng), size, 1.0 + unit(rng));
    const Vec3 to = on_side(to_side, unit(rng), size, 1.0 + unit(rng));
    Vec3 via = 0.5 * (from + to) + 0.2 * size * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, 0.0);
    via = via.cwiseMax(Vec3::Zero()).cwiseMin(Vec3(size, size, 0.0));
    via.z() = 1.0 + unit(rng);
    in.scenario.uavs.push_back(bench_uav(i, {from, via, to}, 0.5 + unit(rng)));
  }
  in.solution = nominal_plan(in.scenario);
  return in;
}

std::vector<Input> make_inputs(int uavs, double size, int count) {
  std::vector<Input> inputs;
  for (int k = 0; k < count; ++k)
    inputs.push_back(make_input(uavs, size, 1000u * static_cast<unsigned>(uavs) + static_cast<unsigned>(k)));
  return inputs;
}

// Square sides: the paper's 10 m for 5 UAVs; for 50 the same area per UAV;
// for 1,000 the side that puts about 1 % of pairs in conflict.
double side_for(int uavs) {
  if (uavs <= 5) return 10.0;
  if (uavs <= 50) return 10.0 * std::sqrt(uavs / 5.0);
  return 300.0;
}

int inputs_for(int uavs) { return uavs <= 5 ? 64 : uavs <= 50 ? 16 : 4; }

const std::vector<Input>& inputs(int uavs) {
  // One set per size for the whole run, so exact and sampled see the same.
  static std::map<int, std::vector<Input>> cache;
  auto it = cache.find(uavs);
  if (it == cache.end()) it = cache.emplace(uavs, make_inputs(uavs, side_for(uavs), inputs_for(uavs))).first;
  return it->second;
}

// Share of pairs in conflict (%) over the inputs, for the counters.
double conflict_pair_percent(const std::vector<Input>& set) {
  const ExactDetector exact;
  double total = 0.0;
  for (const Input& in : set) {
    std::set<std::pair<int, int>> pairs;
    for (const Conflict& c : exact.report(in.scenario, in.solution)) pairs.emplace(c.a, c.b);
    const double n = in.scenario.size();
    total += 100.0 * static_cast<double>(pairs.size()) / (n * (n - 1) / 2);
  }
  return total / static_cast<double>(set.size());
}

// The broad phase runs its time slices in parallel on TBB; every figure is
// of one core unless a benchmark takes a `threads` argument (and then it is
// wall time), so that exact and sampled compare per core.
tbb::global_control threads_at_most(std::int64_t threads) {
  return tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
}

template <class D>
void evaluate(benchmark::State& state, const D& detector) {
  const tbb::global_control one = threads_at_most(1);
  const std::vector<Input>& set = inputs(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& in = set[k];
    const CostBreakdown cost = evaluate_cost(in.scenario, in.solution, detector.severity(in.scenario, in.solution));
    benchmark::DoNotOptimize(cost.collision);
    k = (k + 1) % set.size();
  }
  state.counters["conflict_pairs_pct"] = conflict_pair_percent(set);
}

void BM_DetectionEvaluateExact(benchmark::State& state) { evaluate(state, ExactDetector()); }
void BM_DetectionEvaluateSampled(benchmark::State& state) { evaluate(state, SampledDetector(0.1)); }

// The detector's severity on one core, cycling through the inputs.
template <class D>
void severity_loop(benchmark::State& state, const std::vector<Input>& set, const D& detector) {
  const tbb::global_control one = threads_at_most(1);
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& in = set[k];
    benchmark::DoNotOptimize(detector.severity(in.scenario, in.solution));
    k = (k + 1) % set.size();
  }
}

// Detection alone (severity), to separate the detectors from the cost terms.
template <class D>
void detect(benchmark::State& state, const D& detector) {
  severity_loop(state, inputs(static_cast<int>(state.range(0))), detector);
}

void BM_DetectionSeverityExact(benchmark::State& state) { detect(state, ExactDetector()); }
void BM_DetectionSeveritySampled(benchmark::State& state) { detect(state, SampledDetector(0.1)); }

// Exact against sampled as the missions get longer: 5 UAVs on squares of
// side 10 m (the paper's), 20, 40 and 80 m, so each flies about 1, 2, 4 and 8
// times as long. Sampling a pair costs per sample, the exact walk per
// breakpoint (two segments each, whatever the length); but the broad phase
// hands the sampled detector only the pairs that come near each other, and
// on a larger square fewer do. Counters: samples_per_pair, (time the pair
// exists together) / step averaged over all pairs, and conflict_pairs_pct.
const std::vector<Input>& inputs_on_side(double side) {
  static std::map<double, std::vector<Input>> cache;
  auto it = cache.find(side);
  if (it == cache.end()) it = cache.emplace(side, make_inputs(5, side, 64)).first;
  return it->second;
}

double samples_per_pair(const std::vector<Input>& set, double step) {
  double total = 0.0;
  long long pairs = 0;
  for (const Input& in : set) {
    const auto& t = in.solution.trajectories;
    for (std::size_t a = 0; a < t.size(); ++a)
      for (std::size_t b = a + 1; b < t.size(); ++b, ++pairs)
        total += (std::max(t[a].end_time(), t[b].end_time()) - std::min(t[a].start_time(), t[b].start_time())) / step;
  }
  return total / static_cast<double>(pairs);
}

template <class D>
void detect_on_side(benchmark::State& state, const D& detector) {
  const std::vector<Input>& set = inputs_on_side(static_cast<double>(state.range(0)));
  severity_loop(state, set, detector);
  state.counters["conflict_pairs_pct"] = conflict_pair_percent(set);
  state.counters["samples_per_pair"] = samples_per_pair(set, 0.1);
}

void BM_DetectionMissionExact(benchmark::State& state) { detect_on_side(state, ExactDetector()); }
void BM_DetectionMissionSampled(benchmark::State& state) { detect_on_side(state, SampledDetector(0.1)); }

// Incremental evaluation (problems/incremental.hpp): the cost of a plan in
// which `uavs` random UAVs (arg 1) fly a detour through a point up to 2 m off
// their mid-flight, against the rest held fixed, with the plan index built
// once beforehand (per incumbent, as large-neighbourhood search uses it);
// compare with BM_DetectionEvaluateExact, the full evaluation. Counter:
// conflict_share, the neighbourhoods whose plan has a conflict.
void BM_DetectionIncrementalExact(benchmark::State& state) {
  const tbb::global_control one = threads_at_most(1);
  const std::vector<Input>& set = inputs(static_cast<int>(state.range(0)));
  const auto size = static_cast<std::size_t>(state.range(1));
  struct Case {
    std::unique_ptr<Problem> problem;
    std::unique_ptr<IncrementalEvaluator> evaluator;
    std::vector<std::vector<Trajectory4D>> trajectories;
    std::vector<std::vector<TrajectoryChange>> changes;
  };
  std::vector<Case> cases(set.size());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> off(-2.0, 2.0);
  for (std::size_t c = 0; c < set.size(); ++c) {
    Case& k = cases[c];
    k.problem = std::make_unique<Problem>(make_problem(std::make_shared<const Scenario>(set[c].scenario),
                                                       std::make_shared<ExactDetector>(), ProblemSpec{}));
    k.evaluator = std::make_unique<IncrementalEvaluator>(*k.problem, set[c].solution);
    const int n = set[c].scenario.size();
    k.trajectories.resize(64);
    k.changes.resize(64);
    for (std::size_t m = 0; m < 64; ++m) {
      std::vector<int> uavs;
      while (uavs.size() < size) {
        const int i = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
        if (std::find(uavs.begin(), uavs.end(), i) == uavs.end()) uavs.push_back(i);
      }
      for (const int i : uavs) {
        const Trajectory4D& t = set[c].solution.trajectories[static_cast<std::size_t>(i)];
        Trajectory4D detour;
        detour.push_back(t.start_time(), t.start());
        const double tm = 0.5 * (t.start_time() + t.end_time());
        detour.push_back(tm, t.position_at(tm) + Vec3(off(rng), off(rng), 0.0));
        for (std::size_t j = 1; j < t.size(); ++j)
          if (t.points()[j].t > tm) detour.push_back(t.points()[j].t, t.points()[j].p);
        k.trajectories[m].push_back(std::move(detour));
      }
      for (std::size_t j = 0; j < uavs.size(); ++j) k.changes[m].push_back({uavs[j], &k.trajectories[m][j]});
    }
  }
  std::size_t c = 0;
  std::size_t m = 0;
  long long conflicting = 0;
  for (auto _ : state) {
    const Evaluation e = cases[c].evaluator->evaluate(cases[c].changes[m]);
    conflicting += e.feasible ? 0 : 1;
    benchmark::DoNotOptimize(e.cost);
    if (++m == 64) {
      m = 0;
      c = (c + 1) % cases.size();
    }
  }
  state.counters["conflict_share"] = static_cast<double>(conflicting) / static_cast<double>(state.iterations());
}

void BM_DetectionAnyConflictExact(benchmark::State& state) {
  const std::vector<Input>& set = inputs(static_cast<int>(state.range(0)));
  const ExactDetector exact;
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& in = set[k];
    benchmark::DoNotOptimize(exact.any_conflict(in.scenario, in.solution));
    k = (k + 1) % set.size();
  }
}

// The full report (every pair, maximal intervals, penetrations); arg
// grid = 0 tests all pairs instead, to show what the broad phase saves.
void BM_DetectionReportExact(benchmark::State& state) {
  const tbb::global_control limit = threads_at_most(state.range(2));
  const std::vector<Input>& set = inputs(static_cast<int>(state.range(0)));
  const ExactDetector exact(state.range(1) != 0 ? kDefaultBroadPhaseMinUavs : INT_MAX);
  std::size_t k = 0;
  std::size_t conflicts = 0;
  for (auto _ : state) {
    const Input& in = set[k];
    const std::vector<Conflict> r = exact.report(in.scenario, in.solution);
    conflicts += r.size();
    benchmark::DoNotOptimize(r.data());
    k = (k + 1) % set.size();
  }
  state.counters["conflicts"] = static_cast<double>(conflicts) / static_cast<double>(state.iterations());
  state.counters["conflict_pairs_pct"] = conflict_pair_percent(set);
  BroadPhaseStats stats;
  broad_phase_pairs(set[0].scenario, set[0].solution, &stats);
  state.counters["candidates"] = static_cast<double>(stats.candidates);
  state.counters["pieces"] = static_cast<double>(stats.pieces);
}

// The broad phase alone on the 1,000-UAV inputs.
void BM_DetectionBroadPhase(benchmark::State& state) {
  const tbb::global_control limit = threads_at_most(state.range(1));
  const std::vector<Input>& set = inputs(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  BroadPhaseStats stats;
  for (auto _ : state) {
    const Input& in = set[k];
    const std::vector<std::pair<int, int>> pairs = broad_phase_pairs(in.scenario, in.solution, &stats);
    benchmark::DoNotOptimize(pairs.data());
    k = (k + 1) % set.size();
  }
  state.counters["candidates"] = static_cast<double>(stats.candidates);
  state.counters["pieces"] = static_cast<double>(stats.pieces);
  state.counters["cell_m"] = stats.cell_size;
  state.counters["piece_pairs"] = static_cast<double>(stats.piece_pairs);
  state.counters["motion_tests"] = static_cast<double>(stats.motion_tests);
  state.counters["slice_s"] = stats.slice_duration;
}

// The broad phase forced on (arg grid = 1) or off (0), at the 50-UAV
// density: where the lines cross is kDefaultBroadPhaseMinUavs for the exact
// detector, kDefaultSampledBroadPhaseMinUavs for the sampled one.
template <class D>
void threshold(benchmark::State& state, const D& detector) {
  const int uavs = static_cast<int>(state.range(0));
  severity_loop(state, make_inputs(uavs, 10.0 * std::sqrt(uavs / 5.0), 8), detector);
}

void BM_DetectionThreshold(benchmark::State& state) {
  threshold(state, ExactDetector(state.range(1) != 0 ? 0 : INT_MAX));
}
void BM_DetectionSampledThreshold(benchmark::State& state) {
  threshold(state, SampledDetector(0.1, state.range(1) != 0 ? 0 : INT_MAX));
}

// The paper's traffic at city scale: N UAVs on an N-metre square (the
// density of `generate random --uavs 100000`, capped at a 100 km square),
// each crossing from one side to another in a straight line at 0.5-1.5 m/s,
// all starting at t = 0, waiting at their starts and goals on the sides
// (presence `always`), quadrotor envelope. Built here, like the inputs
// above; one input per N, made once. Counters: conflicts, candidates and
// pieces per call, and the time per UAV (items_per_second).
Input crossing_input(int uavs) {
  const double size = uavs;
  std::mt19937_64 rng(7u + static_cast<unsigned>(uavs));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> side(0, 3);
  std::uniform_int_distribution<int> other_side(1, 3);
  Input in;
  in.scenario.name = "crossing";
  in.scenario.workspace = {Vec3(0, 0, 0), Vec3(size, size, 3.0)};
  for (int i = 0; i < uavs; ++i) {
    const int from_side = side(rng);
    const Vec3 from = on_side(from_side, unit(rng), size, 0.5 + 2.0 * unit(rng));
    const Vec3 to = on_side((from_side + other_side(rng)) % 4, unit(rng), size, 0.5 + 2.0 * unit(rng));
    in.scenario.uavs.push_back(bench_uav(i, {from, to}, 0.5 + unit(rng)));
  }
  in.solution = nominal_plan(in.scenario);
  return in;
}

void BM_DetectionCrossing(benchmark::State& state) {
  const tbb::global_control limit = threads_at_most(state.range(1));
  static std::map<int, Input> cache;
  const int uavs = static_cast<int>(state.range(0));
  auto it = cache.find(uavs);
  if (it == cache.end()) it = cache.emplace(uavs, crossing_input(uavs)).first;
  const Input& in = it->second;
  const ExactDetector exact;
  std::size_t conflicts = 0;
  for (auto _ : state) {
    const std::vector<Conflict> r = exact.report(in.scenario, in.solution);
    conflicts = r.size();
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * uavs);
  state.counters["conflicts"] = static_cast<double>(conflicts);
  BroadPhaseStats stats;
  broad_phase_pairs(in.scenario, in.solution, &stats);
  state.counters["candidates"] = static_cast<double>(stats.candidates);
  state.counters["pieces"] = static_cast<double>(stats.pieces);
}

}  // namespace
}  // namespace deconflict

BENCHMARK(deconflict::BM_DetectionEvaluateExact)
    ->ArgName("uavs")
    ->Arg(5)
    ->Arg(50)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionEvaluateSampled)
    ->ArgName("uavs")
    ->Arg(5)
    ->Arg(50)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionSeverityExact)->ArgName("uavs")->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionSeveritySampled)->ArgName("uavs")->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionMissionExact)
    ->ArgName("side")
    ->ArgsProduct({{10, 20, 40, 80}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionMissionSampled)
    ->ArgName("side")
    ->ArgsProduct({{10, 20, 40, 80}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionIncrementalExact)
    ->ArgNames({"uavs", "changed"})
    ->Args({1000, 5})
    ->Args({1000, 1})
    ->Args({50, 5})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionAnyConflictExact)->ArgName("uavs")->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionReportExact)
    ->ArgNames({"uavs", "grid", "threads"})
    ->Args({1000, 1, 1})
    ->Args({1000, 1, 2})
    ->Args({1000, 0, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(deconflict::BM_DetectionCrossing)
    ->ArgNames({"uavs", "threads"})
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(deconflict::BM_DetectionBroadPhase)
    ->ArgNames({"uavs", "threads"})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(deconflict::BM_DetectionThreshold)
    ->ArgNames({"uavs", "grid"})
    ->ArgsProduct({{16, 32, 48, 56, 64, 96, 128}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(deconflict::BM_DetectionSampledThreshold)
    ->ArgNames({"uavs", "grid"})
    ->ArgsProduct({{2, 3, 4, 5, 8, 16}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
