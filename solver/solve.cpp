#include "solver/solve.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "detectors/catalog.hpp"
#include "detectors/exact.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/auto_seeds.hpp"
#include "seeders/catalog.hpp"
#include "solver/decompose.hpp"
#include "solver/result.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>

namespace deconflict {

namespace {

// UAVs whose trajectory in `plan` is not their nominal one.
std::vector<int> changed_uavs(const Solution& plan, const Solution& nominal) {
  std::vector<int> changed;
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i) {
    const auto& a = plan.trajectories[i].points();
    const auto& b = nominal.trajectories[i].points();
    bool same = a.size() == b.size();
    for (std::size_t j = 0; same && j < a.size(); ++j) same = a[j].t == b[j].t && a[j].p == b[j].p;
    if (!same) changed.push_back(static_cast<int>(i));
  }
  return changed;
}

// Whether one of the optimizer's stages has the seeder's name.
bool shares_the_seeders_name(const SolveOptions& o) {
  const std::vector<std::string> stages = optimizer_stages(o.optimizer);
  return std::find(stages.begin(), stages.end(), o.seeder) != stages.end();
}

std::map<std::string, double> without(std::map<std::string, double> values, const std::vector<ParamSpec>& specs) {
  for (const ParamSpec& p : specs) values.erase(p.name);
  return values;
}

}  // namespace

ComponentParams optimizer_params(const SolveOptions& o) {
  ComponentParams params = o.params;
  const auto it = params.find(o.seeder);
  if (it != params.end() && shares_the_seeders_name(o))
    it->second = without(it->second, seeder_component(o.seeder).params);
  return params;
}

std::map<std::string, double> seeder_params(const SolveOptions& o) {
  const std::map<std::string, double>& values = params_for(o.params, o.seeder);
  if (values.empty() || !shares_the_seeders_name(o)) return values;
  for (const ComponentInfo& info : optimizer_catalog())
    if (info.name == o.seeder) return without(values, info.params);
  return values;
}

std::vector<Seed> find_seeds(const Scenario& sc, const Detector& detector, const SolveOptions& o,
                             std::chrono::steady_clock::time_point t0, std::string& note) {
  std::vector<Seed> seeds;
  std::function<bool()> stop;
  if (o.observer != nullptr) stop = [&o] { return o.observer->stop_requested(); };
  for (FoundPlan& plan :
       run_seeders(o.seeder, sc, detector, seeder_params(o), t0, o.budget.time_s, stop, note))
    seeds.push_back(Seed{std::move(plan.seeder), std::move(plan.solution), std::nullopt, plan.found_s});
  return seeds;
}

bool decomposes(const SolveOptions& o, int uavs) {
  if (o.decompose == "on") return true;
  if (o.decompose == "off") return false;
  return !o.all_uavs && uavs >= kDecomposeMinUavs;
}

int conflicting_pairs(const std::vector<Conflict>& conflicts) {
  int pairs = 0;
  for (std::size_t k = 0; k < conflicts.size(); ++k)
    if (k == 0 || conflicts[k].a != conflicts[k - 1].a || conflicts[k].b != conflicts[k - 1].b) ++pairs;
  return pairs;
}

void check_solve_options(const SolveOptions& o) {
  if (o.decompose != "auto" && o.decompose != "on" && o.decompose != "off")
    throw InputError("--decompose must be auto, on or off, got '" + o.decompose + "'");
  if (o.decompose == "on" && o.all_uavs)
    throw InputError("--all-uavs makes every UAV a variable of one problem: it needs --decompose off (or auto)");
  // Building every component checks its name and parameters; nothing runs.
  const std::vector<std::string> stages = optimizer_stages(o.optimizer);
  make_optimizer(o.optimizer, optimizer_params(o), o.seed);
  // Parts of lns_parts_from UAVs or more run lns, which reads its own
  // parameters (not under `auto`, which runs lns with its defaults).
  const bool lns_parts = o.lns_parts_from > 0 && o.optimizer != "none" && o.optimizer != "auto";
  if (lns_parts) make_optimizer("lns", o.params, o.seed);
  ParamValues(seeder_component(o.seeder).params, seeder_params(o), o.seeder);  // no catalogue copy
  params_of(encoding_catalog(), "encoding", o.encoding, params_for(o.params, o.encoding));
  params_of(detector_catalog(), "detector", o.detector, params_for(o.params, o.detector));
  for (const auto& [component, values] : o.params) {
    bool used = component == o.seeder || component == o.encoding || component == o.detector ||
                (component == "chain" && stages.size() > 1) || (component == "lns" && lns_parts);
    for (const std::string& stage : stages) used = used || component == stage;
    if (!used)
      throw InputError("--set " + component + ".…: '" + component +
                       "' is none of the chosen optimizer, seeder, encoding or detector (nor lns, with --lns-parts)");
  }
}

std::shared_ptr<const Detector> chosen_detector(const SolveOptions& o) {
  return make_detector(o.detector, params_of(detector_catalog(), "detector", o.detector, params_for(o.params, o.detector)));
}

Budget with_default_limits(Budget b) {
  if (!b.time_s && !b.evaluations && !b.iterations) {
    b.iterations = kDefaultIterations;
    b.time_s = kDefaultTimeCap;
  }
  return b;
}

namespace {

SolveOptions with_default_budget(SolveOptions o) {
  o.budget = with_default_limits(o.budget);
  return o;
}

}  // namespace

SolveResult solve(const Scenario& scenario, const SolveOptions& options) {
  check_solve_options(options);
  const SolveOptions o = with_default_budget(options);
  // By parts, each part builds its own optimizer with its own seed.
  if (decomposes(o, scenario.size())) return solve_decomposed(scenario, o, nullptr);
  return solve(scenario, o, *make_optimizer(o.optimizer, optimizer_params(o), o.seed));
}

PreparedProblem prepare_problem(const Scenario& scenario, const SolveOptions& o,
                                std::chrono::steady_clock::time_point t0) {
  auto sc = std::make_shared<const Scenario>(scenario);
  const std::shared_ptr<const Detector> detector = chosen_detector(o);
  Solution nominal = nominal_plan(*sc);
  std::vector<Conflict> nominal_conflicts = detector->report(*sc, nominal);
  std::string note;
  std::vector<Seed> seeds = find_seeds(*sc, *detector, o, t0, note);
  const double seed_s = seconds_since(t0);

  ProblemSpec spec;
  spec.encoding = o.encoding;
  spec.params = params_for(o.params, o.encoding);
  spec.all_uavs = o.all_uavs;
  for (const Seed& s : seeds) {
    const std::vector<int> moved = changed_uavs(s.solution, nominal);
    spec.extra.insert(spec.extra.end(), moved.begin(), moved.end());
  }
  Problem problem = make_problem(sc, detector, spec);
  for (Seed& s : seeds) s.x = problem.encoding().encode(s.solution);
  return PreparedProblem{std::move(nominal), std::move(nominal_conflicts), std::move(seeds), std::move(note), seed_s,
                         std::move(problem)};
}

SolutionRecord checked_record(const Scenario& scenario, Solution plan) {
  SolutionRecord rec;
  rec.solution = std::move(plan);
  rec.conflicts = ExactDetector().report(scenario, rec.solution);
  rec.cost = evaluate_cost(scenario, rec.solution, conflict_severity(rec.conflicts));
  rec.feasible = rec.cost.collision == 0.0;
  rec.on_time = on_time(scenario, rec.solution);
  return rec;
}

SolveResult solve(const Scenario& scenario, const SolveOptions& options, const Optimizer& optimizer) {
  const SolveOptions o = with_default_budget(options);
  if (decomposes(o, scenario.size())) return solve_decomposed(scenario, o, &optimizer);
  const auto t0 = std::chrono::steady_clock::now();
  PreparedProblem prepared = prepare_problem(scenario, o, t0);
  const Problem& problem = prepared.problem;
  const Scenario& sc = problem.scenario();
  std::vector<Seed>& seeds = prepared.seeds;
  SolveResult result;
  SolveSummary& summary = result.summary;
  summary.uavs = sc.size();
  summary.conflicts_before = conflicting_pairs(prepared.nominal_conflicts);
  summary.seed_note = std::move(prepared.seed_note);
  summary.seed_s = prepared.seed_s;
  summary.seeds = static_cast<int>(seeds.size());
  summary.variables = static_cast<int>(problem.encoding().variables().size());

  Run run(problem, o.budget, o.observer, o.parallel, t0);
  for (const Seed& s : seeds) run.offer(s);
  if (run.has_best()) {
    summary.seed_cost = run.best().evaluation.cost;
    summary.seed_origin = run.best().origin;
  }
  optimizer.run(run, seeds);

  RunOutcome outcome;
  // Neither a seed nor a single evaluation: report the nominal plan.
  outcome.plan = run.has_best() ? run.best().solution : prepared.nominal;
  outcome.trace = run.trace();
  outcome.evaluations = run.evaluations();
  outcome.iterations = run.iterations();
  outcome.first_feasible_s = run.first_feasible_s();
  outcome.stop = summary.variables == 0 ? StopReason::nothing_to_optimize : run.stop_reason();
  outcome.stages = run.stages();
  outcome.seeder = seeds.empty() ? "" : o.seeder;
  const std::string improved_by = run.has_best() ? run.best().origin : "";
  SolveResult assembled = assemble_result(sc, o, std::move(summary), std::move(outcome), t0);
  assembled.record.extra["improved_by"] = improved_by;
  return assembled;
}

}  // namespace deconflict
