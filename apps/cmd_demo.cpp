// `deconflict demo`: the main job on built-in scenarios — generated random
// (2–5 UAVs), circle, head-on and crossing cases, plus any scenario files
// given — solved with the chosen optimizer, one table row each.
#include "apps/cli.hpp"
#include "cli/progress.hpp"
#include "cli/solve_options.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "generators/families.hpp"
#include "solver/solve.hpp"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

namespace deconflict::cli {

namespace {

struct DemoOptions {
  std::vector<std::string> scenarios;
  std::string out;
  std::vector<std::string> sets;
  std::optional<double> time_s;
  std::optional<long long> evaluations;
  std::optional<long long> iterations;
  std::optional<double> target;
  SolveOptions solve;
};

Scenario built_in(const std::string& family, int uavs, double size) {
  return generate_scenario(family, family_options(family, {{"uavs", uavs}, {"size", size}}), 0);
}

std::vector<Scenario> demo_scenarios(const DemoOptions& o) {
  std::vector<Scenario> list;
  for (int n = 2; n <= 5; ++n) list.push_back(built_in("random", n, 10.0));
  list.push_back(built_in("circle", 8, 10.0));
  list.push_back(built_in("head-on", 4, 10.0));
  list.push_back(built_in("crossing", 4, 10.0));
  for (const std::string& path : o.scenarios) list.push_back(read_scenario(path));
  return list;
}

void print_row(const std::vector<std::string>& cells) {
  const int widths[] = {-24, 5, 9, 8, 11, 11, 9, 14};
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int w = widths[k];
    std::cout << (w < 0 ? std::left : std::right) << std::setw(std::abs(w)) << cells[k] << "  ";
  }
  std::cout << std::right << "\n";
}

int run_demo(DemoOptions& o) {
  apply_sets(o.sets, o.solve);
  o.solve.budget = make_budget(o.time_s, o.evaluations, o.iterations, o.target);
  check_solve_options(o.solve);
  const std::vector<Scenario> scenarios = demo_scenarios(o);  // all read before any work
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw InputError(o.out + ": cannot create directory: " + ec.message());
  }
  std::cout << "optimizer " << o.solve.optimizer << ", seeder " << o.solve.seeder << ", seed " << o.solve.seed
            << "\n\n";
  print_row({"scenario", "UAVs", "conflicts", "after", "seed cost", "final cost", "time ms", "result"});
  int unsolved = 0;
  const InterruptGuard interrupt;
  for (const Scenario& sc : scenarios) {
    ProgressObserver progress(false);
    o.solve.observer = &progress;
    const SolveResult r = solve(sc, o.solve);
    const SolutionRecord& rec = r.record;
    if (!rec.feasible) ++unsolved;
    print_row({sc.name, std::to_string(sc.size()), std::to_string(r.summary.conflicts_before),
               std::to_string(r.summary.conflicts_after),
               r.summary.seed_cost ? fixed(*r.summary.seed_cost, 2) : "-", fixed(rec.cost.total(), 2),
               fixed(r.summary.wall_s * 1e3, 1),
               rec.feasible ? (rec.on_time ? "ok, on time" : "ok, late") : "NOT feasible"});
    if (!o.out.empty())
      write_solution((std::filesystem::path(o.out) / (sc.name + ".sol.json")).string(), sc, rec);
    if (InterruptGuard::interrupted()) break;
  }
  std::cout << "\n" << scenarios.size() - static_cast<std::size_t>(unsolved) << " of " << scenarios.size()
            << " scenarios conflict-free" << (o.out.empty() ? "" : "; solutions in " + o.out) << "\n";
  return unsolved == 0 ? kExitOk : kExitNoFeasible;
}

}  // namespace

void add_demo(CLI::App& app, Action& action) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "solve the built-in scenarios (random 2-5 UAVs, circle 8, head-on 4, crossing 4) and print a table");
  cmd->add_option("--scenario", o->scenarios, "further scenario files to solve, repeatable");
  cmd->add_option("--out", o->out, "folder to write each solution into (default: none written)");
  cmd->add_option("--set", o->sets, "parameter COMPONENT.KEY=VALUE, repeatable");
  add_solve_options(*cmd, o->solve);
  add_budget_options(*cmd, o->time_s, o->evaluations, o->iterations, o->target);
  cmd->callback([o, &action] { action = [o] { return run_demo(*o); }; });
}

}  // namespace deconflict::cli
