// `deconflict detect` and `deconflict evaluate`: read-only looks at a plan.
#include "apps/cli.hpp"
#include "core/cost.hpp"
#include "core/json_io.hpp"
#include "detectors/catalog.hpp"
#include "geo/geo_files.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace deconflict::cli {

namespace {

struct InspectOptions {
  std::string scenario;
  std::string solution;
  std::string detector = "exact";
  double step = 0.1;
  bool json = false;
};

void add_detector_options(CLI::App& cmd, InspectOptions& o) {
  cmd.add_option("--detector", o.detector, "conflict detector: exact (continuous time) or sampled")
      ->capture_default_str();
  cmd.add_option("--step", o.step, "time step of the sampled detector (s)")->capture_default_str();
}

std::unique_ptr<Detector> chosen_detector(const InspectOptions& o) {
  std::map<std::string, double> values;
  if (o.detector == "sampled") values["step"] = o.step;
  return make_detector(o.detector, params_of(detector_catalog(), "detector", o.detector, values));
}

void print_conflicts(const Scenario& sc, const std::vector<Conflict>& conflicts) {
  if (conflicts.empty()) {
    std::cout << "no conflicts\n";
    return;
  }
  int pairs = 0;
  for (std::size_t k = 0; k < conflicts.size(); ++k)
    if (k == 0 || conflicts[k].a != conflicts[k - 1].a || conflicts[k].b != conflicts[k - 1].b) ++pairs;
  std::cout << conflicts.size() << " conflict" << (conflicts.size() == 1 ? "" : "s") << " between " << pairs
            << " pair" << (pairs == 1 ? "" : "s") << ":\n";
  for (const Conflict& c : conflicts) {
    std::cout << "  " << std::left << std::setw(8) << sc.uavs[c.a].id << " " << std::setw(8) << sc.uavs[c.b].id
              << std::right << "  t = [" << fixed(c.t_begin) << ", " << fixed(c.t_end) << "] s  ("
              << fixed(c.duration()) << " s)  penetration " << fixed(c.penetration) << " m\n";
  }
}

int run_detect(const InspectOptions& o) {
  const ScenarioFile file = read_scenario_file(o.scenario);
  const Scenario& sc = file.scenario;
  const Solution plan = o.solution.empty() ? nominal_plan(sc) : read_solution_file(o.solution, file);
  const auto detector = chosen_detector(o);
  const std::vector<Conflict> conflicts = detector->report(sc, plan);
  if (o.json) {
    std::cout << nlohmann::json{{"conflicts", conflicts_to_json(sc, conflicts)}}.dump(1) << "\n";
    return kExitOk;
  }
  std::cout << "scenario " << sc.name << ": " << sc.size() << " UAVs, "
            << (o.solution.empty() ? "nominal plan" : "solution " + o.solution) << ", " << detector->name()
            << " detector\n";
  print_conflicts(sc, conflicts);
  return kExitOk;
}

int run_evaluate(const InspectOptions& o) {
  const ScenarioFile file = read_scenario_file(o.scenario);
  const Scenario& sc = file.scenario;
  const Solution sol = read_solution_file(o.solution, file);
  const auto detector = chosen_detector(o);
  const std::vector<Conflict> conflicts = detector->report(sc, sol);
  const CostBreakdown cost = evaluate_cost(sc, sol, conflict_severity(conflicts));
  const Violations broken = kinematic_violations(sc, sol);
  const bool feasible = cost.collision == 0.0;
  const bool punctual = on_time(sc, sol);
  if (o.json) {
    nlohmann::json j{{"feasible", feasible},
                     {"on_time", punctual},
                     {"cost", cost.total()},
                     {"cost_breakdown", cost_to_json(cost)},
                     {"conflicts", conflicts_to_json(sc, conflicts)},
                     {"violations",
                      {{"speed_excess", broken.speed_excess},
                       {"workspace_excess", broken.workspace_excess},
                       {"broken_invariants", broken.malformed}}}};
    std::cout << j.dump(1) << "\n";
    return kExitOk;
  }
  std::cout << "scenario " << sc.name << ", solution " << o.solution << "\n"
            << "  feasible   " << (feasible ? "yes" : "no") << "\n"
            << "  on time    " << (punctual ? "yes" : "no") << "\n"
            << "  cost       " << fixed(cost.total(), 4) << "\n"
            << "    length   " << fixed(cost.length, 4) << "\n"
            << "    speed    " << fixed(cost.speed, 4) << "\n"
            << "    eta      " << fixed(cost.eta, 4) << "\n"
            << "    collision " << fixed(cost.collision, 4) << "\n";
  // The collision term also counts what is not a conflict: say what it is.
  if (broken.speed_excess > 0) std::cout << "  speed outside the bounds by " << fixed(broken.speed_excess, 4) << " m/s in all\n";
  if (broken.workspace_excess > 0)
    std::cout << "  outside the workspace by " << fixed(broken.workspace_excess, 4) << " m in all\n";
  if (broken.malformed > 0)
    std::cout << "  " << broken.malformed << " broken invariant" << (broken.malformed == 1 ? "" : "s")
              << " (wrong start or end, a skipped route waypoint, a wrong start time)\n";
  print_conflicts(sc, conflicts);
  return kExitOk;
}

}  // namespace

void add_detect(CLI::App& app, Action& action) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "list the conflicts of the scenario's nominal plan (or of --solution), one per pair and interval");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md; .geojson: GeoJSON)")->required();
  cmd->add_option("--solution", o->solution, "a solution file to check instead of the nominal plan (.geojson: GeoJSON)");
  cmd->add_flag("--json", o->json, "print {\"conflicts\": [...]} as JSON on stdout");
  add_detector_options(*cmd, *o);
  cmd->callback([o, &action] { action = [o] { return run_detect(*o); }; });
}

void add_evaluate(CLI::App& app, Action& action) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand("evaluate", "cost breakdown, feasibility and conflicts of a solution");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md; .geojson: GeoJSON)")->required();
  cmd->add_option("SOLUTION", o->solution, "solution file (docs/FORMATS.md; .geojson: GeoJSON)")->required();
  cmd->add_flag("--json", o->json, "print feasible, on_time, cost, cost_breakdown and conflicts as JSON");
  add_detector_options(*cmd, *o);
  cmd->callback([o, &action] { action = [o] { return run_evaluate(*o); }; });
}

}  // namespace deconflict::cli
