// `deconflict solve`: resolve a scenario's conflicts anytime-style and write
// the best solution found, also when the budget or Ctrl-C ends the run.
#include "apps/cli.hpp"
#include "cli/progress.hpp"
#include "cli/solve_options.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/params.hpp"
#include "geo/geo_files.hpp"
#include "solver/solve.hpp"
#include "solver/summary.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace deconflict::cli {

namespace {

struct SolveCliOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  std::optional<double> time_s;
  std::optional<long long> evaluations;
  std::optional<long long> iterations;
  std::optional<double> target;
  bool quiet = false;
  bool json = false;
  std::optional<std::string> origin;
  SolveOptions solve;
};

// A GeoJSON scenario's solution is GeoJSON too, so it opens where the scenario did.
std::string default_out(const std::string& scenario) {
  return std::filesystem::path(scenario).stem().string() + (is_geojson_path(scenario) ? ".sol.geojson" : ".sol.json");
}

}  // namespace

namespace {

int run_solve(SolveCliOptions& o) {
  if (o.json && o.out == "-") throw InputError("--json and --out - both write to standard output: choose one");
  apply_sets(o.sets, o.solve);
  o.solve.budget = make_budget(o.time_s, o.evaluations, o.iterations, o.target);
  check_solve_options(o.solve);
  const std::optional<GeoPoint> origin =
      o.origin ? std::optional<GeoPoint>(parse_origin(*o.origin, "--origin")) : std::nullopt;
  const ScenarioFile file = read_scenario_file(o.scenario);
  const Scenario& sc = file.scenario;
  const std::string out = o.out.empty() ? default_out(o.scenario) : o.out;
  ProgressObserver progress(!o.quiet && !o.json);
  const InterruptGuard interrupt;  // Ctrl-C stops the run; the best so far is still written
  o.solve.observer = &progress;
  const SolveResult result = solve(sc, o.solve);
  progress.finish();
  if (out == "-") {  // the solution is the output; the summary goes to stderr
    std::cout << solution_file_text(sc, result.record) << std::flush;
    if (!o.quiet) std::cerr << summary_text(result, "standard output");
  } else {
    write_solution_file(out, sc, result.record, origin_for(file, origin));
    if (o.json)
      std::cout << summary_json(result, out).dump() << "\n";
    else if (!o.quiet)
      std::cout << summary_text(result, out);
  }
  return result.record.feasible ? kExitOk : kExitNoFeasible;
}

}  // namespace

void add_solve(CLI::App& app, Action& action) {
  auto o = std::make_shared<SolveCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "solve", "resolve the conflicts anytime-style and write a solution file (default budget: 100 iterations, "
               "at most 10 s)");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md; .geojson: GeoJSON)")->required();
  cmd->add_option("--out", o->out,
                  "solution file to write, GeoJSON when it ends in .geojson (default: SCENARIO's stem + .sol.json, "
                  "or .sol.geojson for a GeoJSON scenario, here; - for standard output)");
  cmd->add_option("--origin", o->origin,
                  "LON,LAT[,HEIGHT]: where a JSON scenario's local origin is, for a GeoJSON --out (default: a GeoJSON "
                  "scenario's own origin, else Seville, -5.9845,37.3891,0)");
  cmd->add_option("--set", o->sets, "parameter COMPONENT.KEY=VALUE, repeatable (e.g. pso.swarm=40)");
  cmd->add_flag("--quiet", o->quiet, "no progress line and no summary");
  cmd->add_flag("--json", o->json, "the summary as one JSON object on standard output, nothing else (docs/FORMATS.md)");
  add_solve_options(*cmd, o->solve);
  add_budget_options(*cmd, o->time_s, o->evaluations, o->iterations, o->target);
  cmd->callback([o, &action] { action = [o] { return run_solve(*o); }; });
}

}  // namespace deconflict::cli
