// Large swarms: how resolution by parts scales with the number of UAVs at a
// constant density of conflicts. For each UAV count, `count` scenarios of
// the `random` family (local missions of --route-length m on the square its
// size law gives, or --size), each solved under the given budget; one CSV
// row per run on stdout or appended to --out: time to the first
// conflict-free plan, time to the budget's end, cost, conflicts before and
// after, the parts, and the process's peak memory so far (getrusage
// ru_maxrss, which only grows: run one UAV count per process to read it per
// count, as deconflict_tools.swarm_plot does). Paths of the generated scenarios
// and solutions go to --keep when given, for checking them apart.
#include "cli/solve_options.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "solver/decompose.hpp"
#include "solver/solve.hpp"

#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace {

using namespace deconflict;

struct StudyOptions {
  std::vector<int> uavs{10, 40, 200, 1000};
  double route_length = 20.0;
  std::optional<double> size;
  int count = 1;
  long long seed = 1;
  std::optional<double> time_s;
  std::optional<long long> evaluations;
  std::optional<long long> iterations;
  int threads = 0;  // 0: TBB's default
  std::string out;
  std::string keep;
  bool header = true;
  SolveOptions solve;
};

double peak_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string number(double v) {
  std::ostringstream out;
  out.precision(8);
  out << v;
  return out.str();
}

constexpr const char* kHeader =
    "uavs,size,route_length,index,scenario,threads,decompose,in_conflict,conflicts_before,components,parts,"
    "largest_part,generate_s,first_feasible_s,first_on_time_s,total_s,feasible,on_time,seed_cost,cost,conflicts_after,evaluations,"
    "peak_mib";

int largest_part(const SolutionRecord& rec) {
  std::size_t largest = 0;
  if (rec.extra.contains("components"))
    for (const auto& entry : rec.extra["components"])
      if (entry.value("accepted", false)) largest = std::max(largest, entry["uavs"].size());
  return static_cast<int>(largest);
}

int in_conflict(const std::vector<std::vector<int>>& components) {
  int n = 0;
  for (const auto& part : components) n += static_cast<int>(part.size());
  return n;
}

int run(const StudyOptions& o) {
  std::optional<tbb::global_control> threads;
  if (o.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
  SolveOptions solve = o.solve;
  solve.budget = cli::make_budget(o.time_s, o.evaluations, o.iterations, std::nullopt);
  check_solve_options(solve);

  std::ofstream file;
  if (!o.out.empty()) {
    const bool fresh = !std::filesystem::exists(o.out) || std::filesystem::file_size(o.out) == 0;
    file.open(o.out, std::ios::app);
    if (!file) throw InputError(o.out + ": cannot open for writing");
    if (fresh && o.header) file << kHeader << "\n";
  } else if (o.header) {
    std::cout << kHeader << "\n";
  }
  std::ostream& csv = o.out.empty() ? std::cout : file;
  if (!o.keep.empty()) std::filesystem::create_directories(o.keep);

  for (const int n : o.uavs) {
    std::map<std::string, double> values{{"uavs", n}, {"seed", static_cast<double>(o.seed)},
                                         {"route_length", o.route_length}};
    if (o.size) values["size"] = *o.size;
    const FamilyOptions family = family_options("random", values);
    for (int k = 0; k < o.count; ++k) {
      const auto g0 = std::chrono::steady_clock::now();
      const Scenario sc = generate_scenario("random", family, k);
      const double generate_s = seconds_since(g0);
      const std::vector<std::vector<int>> components =
          conflict_components(sc.size(), ExactDetector().report(sc, nominal_plan(sc)));
      const SolveResult r = deconflict::solve(sc, solve);
      const SolutionRecord& rec = r.record;
      if (!o.keep.empty()) {
        const std::filesystem::path dir(o.keep);
        write_scenario((dir / (sc.name + ".json")).string(), sc);
        write_solution((dir / (sc.name + ".sol.json")).string(), sc, rec);
      }
      const std::size_t threads_used = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
      csv << n << "," << number(family.size) << "," << number(o.route_length) << "," << k << "," << sc.name << ","
          << threads_used << "," << solve.decompose << "," << in_conflict(components) << ","
          << r.summary.conflicts_before << "," << components.size() << ","
          << r.summary.components << "," << largest_part(rec) << "," << number(generate_s) << ","
          << (r.summary.first_feasible_s ? number(*r.summary.first_feasible_s) : "") << ","
          << (rec.extra.contains("first_on_time_s") ? number(rec.extra["first_on_time_s"].get<double>()) : "") << ","
          << number(r.summary.wall_s) << "," << (rec.feasible ? 1 : 0) << "," << (rec.on_time ? 1 : 0) << ","
          << (r.summary.seed_cost ? number(*r.summary.seed_cost) : "") << "," << number(rec.cost.total()) << ","
          << r.summary.conflicts_after << "," << r.summary.evaluations << "," << number(peak_mib()) << std::endl;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  StudyOptions o;
  CLI::App app{"deconflict_swarm_study: resolution by parts against the number of UAVs at constant density"};
  app.add_option("--uavs", o.uavs, "UAV counts")->delimiter(',')->capture_default_str();
  app.add_option("--route-length", o.route_length, "route length of the local missions (m); 0: side to side")
      ->capture_default_str();
  app.add_option("--size", o.size, "side of the square (default: derived from N at constant density)");
  app.add_option("--count", o.count, "scenarios per UAV count")->capture_default_str();
  app.add_option("--scenario-seed", o.seed, "seed of the generated scenarios")->capture_default_str();
  app.add_option("--time", o.time_s, "wall-time budget per run (s)");
  app.add_option("--evaluations", o.evaluations, "evaluation budget per run");
  app.add_option("--iterations", o.iterations, "iteration budget per run (each part's)");
  app.add_option("--threads", o.threads, "TBB threads (0: all)")->capture_default_str();
  app.add_option("--out", o.out, "CSV file to append to (default: stdout)");
  app.add_option("--keep", o.keep, "folder to write every scenario and its solution into");
  app.add_flag("!--no-header", o.header, "no CSV header line");
  app.add_option("--decompose", o.solve.decompose, "auto, on or off")->capture_default_str();
  app.add_option("--optimizer", o.solve.optimizer, "optimizer")->capture_default_str();
  app.add_option("--seeder", o.solve.seeder, "seeder")->capture_default_str();
  app.add_option("--seed", o.solve.seed, "solver seed")->capture_default_str();
  try {
    app.parse(argc, argv);
    return run(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
