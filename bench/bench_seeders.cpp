// Time to a first feasible solution: each seeder on the paper's size (5
// UAVs, `random` family, 10 m square) and on the 8-UAV antipodal `circle`.
// Each iteration seeds the next of 30 pre-generated scenarios (generation is
// outside the timed loop), so the figure is a mean over them; a failed seed
// counts its time too, and the counter `ok` gives the share of successes.
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "seeders/auto_seeds.hpp"
#include "seeders/catalog.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr int kScenarios = 30;

std::vector<deconflict::Scenario> scenarios(const std::string& family, int uavs) {
  deconflict::FamilyOptions options = deconflict::family_options(family, {{"uavs", uavs}});
  std::vector<deconflict::Scenario> out;
  // The structured families do not depend on the index: one scenario will do.
  const int count = family == "random" ? kScenarios : 1;
  for (int k = 0; k < count; ++k) out.push_back(deconflict::generate_scenario(family, options, k));
  return out;
}

void run_seeder(benchmark::State& state, const std::string& seeder_name, const std::string& family, int uavs) {
  const std::vector<deconflict::Scenario> batch = scenarios(family, uavs);
  const deconflict::ExactDetector detector;
  // `auto` is every seeder in turn, each plan kept; the others are one Seeder.
  const std::unique_ptr<deconflict::Seeder> seeder =
      seeder_name == "auto" ? nullptr : deconflict::make_seeder(seeder_name);
  std::size_t k = 0;
  long long ok = 0;
  long long runs = 0;
  for (auto _ : state) {
    bool found = false;
    if (seeder) {
      const deconflict::SeedResult r = seeder->seed(batch[k], detector);
      benchmark::DoNotOptimize(r.solution);
      found = r.solution.has_value();
    } else {
      std::string note;
      const std::vector<deconflict::FoundPlan> plans = deconflict::run_seeders(
          "auto", batch[k], detector, {}, std::chrono::steady_clock::now(), std::nullopt, {}, note);
      benchmark::DoNotOptimize(plans);
      found = !plans.empty();
    }
    ok += found ? 1 : 0;
    ++runs;
    k = (k + 1) % batch.size();
  }
  state.counters["ok"] = runs > 0 ? static_cast<double>(ok) / static_cast<double>(runs) : 0.0;
}

void BM_SeedRandom5(benchmark::State& state, const std::string& seeder) { run_seeder(state, seeder, "random", 5); }
void BM_SeedCircle8(benchmark::State& state, const std::string& seeder) { run_seeder(state, seeder, "circle", 8); }

}  // namespace

BENCHMARK_CAPTURE(BM_SeedRandom5, identity, std::string("identity"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedRandom5, one_at_a_time, std::string("one-at-a-time"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedRandom5, two_velocity, std::string("two-velocity"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedRandom5, roundabout, std::string("roundabout"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedRandom5, auto, std::string("auto"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedCircle8, one_at_a_time, std::string("one-at-a-time"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedCircle8, two_velocity, std::string("two-velocity"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedCircle8, roundabout, std::string("roundabout"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SeedCircle8, auto, std::string("auto"))->Unit(benchmark::kMicrosecond);
