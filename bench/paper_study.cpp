// The paper's simulation study on its own terms (Alejo et al. 2014, §4):
// `count` generated random scenarios for each UAV count, each solved by the
// chosen optimizer under the given budget, recording the best cost after
// every iteration. Writes runs.csv (one row per run) and iterations.csv (one
// row per run and iteration) into --out; deconflict_tools.paper_report turns them
// into the paper's Tables 1-4 and Fig. 7. Runs go in parallel over scenarios
// (--jobs), each single-threaded so wall times stay comparable.
#include "cli/solve_options.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "generators/families.hpp"
#include "solver/solve.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

namespace {

using namespace deconflict;

struct IterationRow {
  long long iteration;
  double wall_s;
  long long evaluations;
  double best_cost;
};

// Records the best cost after every iteration.
class Recorder final : public Observer {
 public:
  bool on_iteration(const IterationInfo& info) override {
    rows.push_back({info.iteration, info.wall_s, info.evaluations, info.best_cost});
    return true;
  }
  std::vector<IterationRow> rows;
};

struct RunRow {
  int uavs = 0;
  int index = 0;
  std::string scenario;
  SolveResult result;
  std::vector<IterationRow> iterations;
};

std::string csv_number(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

// When the optimizer first beat the seeds: the first trace entry after the
// seeds' evaluations; empty when it never did.
std::string first_improvement(const Trace& trace, int seeds) {
  for (const TraceEntry& e : trace)
    if (e.evaluations > seeds) return csv_number(e.wall_s);
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deconflict_paper_study: the paper's simulation study (Tables 1-4, Fig. 7)"};
  std::vector<int> uav_counts{2, 3, 4, 5};
  int count = 200;
  long long scenario_seed = 1;
  std::string out = "paper-study";
  std::vector<std::string> sets;
  std::optional<double> time_s;
  std::optional<long long> evaluations, iterations;
  std::optional<double> target;
  int jobs = 2;
  int repeats = 1;
  SolveOptions solve_options;
  app.add_option("--uavs", uav_counts, "UAV counts")->delimiter(',')->capture_default_str();
  app.add_option("--count", count, "scenarios per UAV count")->capture_default_str();
  app.add_option("--scenario-seed", scenario_seed, "seed of the generated scenario set")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--set", sets, "parameter COMPONENT.KEY=VALUE, repeatable");
  app.add_option("--jobs", jobs, "runs in parallel")->capture_default_str();
  app.add_option("--repeats", repeats, "runs per scenario with seeds seed, seed+1, ...")->capture_default_str();
  cli::add_solve_options(app, solve_options);
  cli::add_budget_options(app, time_s, evaluations, iterations, target);
  CLI11_PARSE(app, argc, argv);
  try {
    cli::apply_sets(sets, solve_options);
    solve_options.budget = cli::make_budget(time_s, evaluations, iterations, target);
    check_solve_options(solve_options);
    if (count < 1 || jobs < 1 || repeats < 1) throw InputError("--count, --jobs and --repeats must be at least 1");
    std::vector<RunRow> runs;
    for (const int n : uav_counts)
      for (int k = 0; k < count; ++k)
        for (int r = 0; r < repeats; ++r) runs.push_back(RunRow{n, k, "", {}, {}});
    std::filesystem::create_directories(out);
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(jobs));
    std::atomic<int> done{0};
    std::mutex print;
    const auto base_seed = solve_options.seed;
    tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t k) {
      RunRow& row = runs[k];
      const Scenario sc = generate_scenario(
          "random", family_options("random", {{"uavs", row.uavs}, {"seed", static_cast<double>(scenario_seed)}}),
          row.index);
      SolveOptions o = solve_options;
      o.seed = base_seed + k % static_cast<std::size_t>(repeats);
      Recorder recorder;
      o.observer = &recorder;
      row.scenario = sc.name;
      row.result = solve(sc, o);
      row.iterations = std::move(recorder.rows);
      const int finished = ++done;
      if (finished % 50 == 0 || finished == static_cast<int>(runs.size())) {
        const std::lock_guard<std::mutex> lock(print);
        std::cerr << "\r" << finished << "/" << runs.size() << " runs" << std::flush;
      }
    });
    std::cerr << "\n";
    std::ostringstream runs_csv, iter_csv;
    runs_csv << "uavs,index,scenario,seed,seed_cost,first_feasible_s,seed_s,cost,feasible,on_time,evaluations,"
                "iterations,wall_s,first_improvement_s\n";
    iter_csv << "uavs,index,seed,iteration,wall_s,evaluations,best_cost\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const RunRow& r = runs[k];
      const SolveSummary& s = r.result.summary;
      const SolutionRecord& rec = r.result.record;
      runs_csv << r.uavs << "," << r.index << "," << r.scenario << "," << rec.seed << ","
               << (s.seed_cost ? csv_number(*s.seed_cost) : "") << ","
               << (s.first_feasible_s ? csv_number(*s.first_feasible_s) : "") << "," << csv_number(s.seed_s) << ","
               << csv_number(rec.cost.total()) << "," << rec.feasible << "," << rec.on_time << "," << s.evaluations
               << "," << s.iterations << "," << csv_number(s.wall_s) << "," << first_improvement(rec.trace, s.seeds)
               << "\n";
      for (const IterationRow& it : r.iterations)
        iter_csv << r.uavs << "," << r.index << "," << rec.seed << "," << it.iteration << "," << csv_number(it.wall_s)
                 << "," << it.evaluations << "," << csv_number(it.best_cost) << "\n";
    }
    write_file_atomically((std::filesystem::path(out) / "runs.csv").string(), runs_csv.str());
    write_file_atomically((std::filesystem::path(out) / "iterations.csv").string(), iter_csv.str());
    std::cout << "wrote " << out << "/runs.csv and " << out << "/iterations.csv\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "deconflict_paper_study: " << e.what() << "\n";
    return 2;
  }
}
