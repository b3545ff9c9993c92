// Cost of reading a scenario file: the `random` family at the sizes of the
// city-scale benchmarks (1,000 to 100,000 UAVs at the density of
// `generate random --uavs N`), written once, read back each iteration.
// Per UAV the figure should stay flat as N grows: a reader that rescans
// what it has read (as nlohmann's callback parser does at every object's
// end) shows here as a cost per UAV rising with N.
#include "core/json_io.hpp"
#include "generators/families.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

void BM_ReadScenario(benchmark::State& state) {
  const auto uavs = static_cast<double>(state.range(0));
  const deconflict::FamilyOptions options = deconflict::family_options("random", {{"uavs", uavs}});
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("deconflict-bench-read-" + std::to_string(state.range(0)) + ".json"))
                               .string();
  deconflict::write_scenario(path, deconflict::generate_scenario("random", options, 0));
  for (auto _ : state) {
    const deconflict::Scenario scenario = deconflict::read_scenario(path);
    benchmark::DoNotOptimize(scenario.uavs.data());
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["us_per_uav"] = benchmark::Counter(static_cast<double>(state.range(0)),
                                                    benchmark::Counter::kIsIterationInvariantRate |
                                                        benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_ReadScenario)->ArgName("uavs")->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
