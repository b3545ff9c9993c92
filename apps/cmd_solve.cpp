// `deconflict solve`: resolve a scenario's conflicts anytime-style and write
// the best solution found, also when the budget or Ctrl-C ends the run.
#include "apps/cli.hpp"
#include "apps/progress.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/params.hpp"
#include "solver/solve.hpp"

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
  SolveOptions solve;
};

std::string default_out(const std::string& scenario) {
  return std::filesystem::path(scenario).stem().string() + ".sol.json";
}

}  // namespace

namespace {

int run_solve(SolveCliOptions& o) {
  if (o.json && o.out == "-") throw InputError("--json and --out - both write to standard output: choose one");
  apply_sets(o.sets, o.solve);
  o.solve.budget = make_budget(o.time_s, o.evaluations, o.iterations, o.target);
  check_solve_options(o.solve);
  const Scenario sc = read_scenario(o.scenario);
  const std::string out = o.out.empty() ? default_out(o.scenario) : o.out;
  ProgressObserver progress(!o.quiet && !o.json);
  const InterruptGuard interrupt;  // Ctrl-C stops the run; the best so far is still written
  o.solve.observer = &progress;
  const SolveResult result = solve(sc, o.solve);
  progress.finish();
  if (out == "-") {  // the solution is the output; the summary goes to stderr
    std::cout << solution_file_text(sc, result.record) << std::flush;
    if (!o.quiet) print_solve_summary(std::cerr, sc, result, "standard output");
  } else {
    write_solution(out, sc, result.record);
    if (o.json)
      std::cout << solve_summary_json(sc, result, out).dump() << "\n";
    else if (!o.quiet)
      print_solve_summary(std::cout, sc, result, out);
  }
  return result.record.feasible ? kExitOk : kExitNoFeasible;
}

}  // namespace

void add_solve(CLI::App& app, Action& action) {
  auto o = std::make_shared<SolveCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "solve", "resolve the conflicts anytime-style and write a solution file (default budget: 100 iterations, "
               "at most 10 s)");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md)")->required();
  cmd->add_option("--out", o->out, "solution file to write (default: SCENARIO's stem + .sol.json, here; - for standard output)");
  cmd->add_option("--set", o->sets, "parameter COMPONENT.KEY=VALUE, repeatable (e.g. pso.swarm=40)");
  cmd->add_flag("--quiet", o->quiet, "no progress line and no summary");
  cmd->add_flag("--json", o->json, "the summary as one JSON object on standard output, nothing else (docs/FORMATS.md)");
  add_solve_options(*cmd, o->solve);
  add_budget_options(*cmd, o->time_s, o->evaluations, o->iterations, o->target);
  cmd->callback([o, &action] { action = [o] { return run_solve(*o); }; });
}

}  // namespace deconflict::cli
