#include "solver/solve.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "detectors/bounded.hpp"
#include "detectors/catalog.hpp"
#include "detectors/exact.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"
#include "solver/decompose.hpp"

#include <chrono>
#include <functional>
#include <memory>

namespace deconflict {

namespace {

const std::map<std::string, double>& params_for(const SolveOptions& o, const std::string& component) {
  static const std::map<std::string, double> kNone;
  const auto it = o.params.find(component);
  return it == o.params.end() ? kNone : it->second;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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

// The seeders `auto` tries, fastest first so that the first feasible plan
// comes early: every success becomes a seed (and a special particle).
// Below kPriorityFirstUavs UAVs (the paper's cases) the prioritized planner
// comes last and runs only when no seed so far is on time, so wherever the
// others give an on-time seed the seeds are theirs alone. From
// kPriorityFirstUavs on it goes first, then vertical (cruise levels for
// crossing flows) and roundabout (circles); two-velocity's greedy passes
// and one-at-a-time's turns cost much on hundreds of UAVs (and fail where
// the planner is needed), so two-velocity runs only while no seed is on
// time, one-at-a-time only while there is no seed at all.
const std::vector<std::string> kAutoOrder = {"identity", "one-at-a-time", "vertical", "roundabout",
                                              "two-velocity", "priority"};
const std::vector<std::string> kAutoOrderDense = {"identity", "priority", "vertical", "roundabout", "two-velocity",
                                                   "one-at-a-time"};
constexpr int kPriorityFirstUavs = 13;

// Only the parameters of `auto` that this candidate knows.
std::map<std::string, double> known_params(const std::string& seeder, const std::map<std::string, double>& all) {
  std::map<std::string, double> known;
  for (const ComponentInfo& info : seeder_catalog())
    if (info.name == seeder)
      for (const ParamSpec& p : info.params)
        if (const auto it = all.find(p.name); it != all.end()) known.insert(*it);
  return known;
}

}  // namespace

std::vector<Seed> find_seeds(const Scenario& sc, const Detector& detector, const SolveOptions& o,
                             std::chrono::steady_clock::time_point t0, std::string& note) {
  const bool automatic = o.seeder == "auto";
  const std::vector<std::string>& order = sc.size() >= kPriorityFirstUavs ? kAutoOrderDense : kAutoOrder;
  const std::vector<std::string> names = automatic ? order : std::vector<std::string>{o.seeder};
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (o.budget.time_s)
    deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(*o.budget.time_s));
  std::vector<Seed> seeds;
  const bool dense = sc.size() >= kPriorityFirstUavs;
  bool have_on_time = false;
  // Every seeder's detector calls end at the budget: a seeder's work then
  // stops within one call.
  std::function<bool()> stop;
  if (o.observer != nullptr) stop = [&o] { return o.observer->stop_requested(); };
  const BoundedDetector bounded(detector, deadline, stop);
  for (const std::string& name : names) {
    // Past the time budget no further seeder starts, seed in hand or not.
    if (deadline && std::chrono::steady_clock::now() >= *deadline && name != names.front()) {
      note += (note.empty() ? "" : "; ") + name + ": not run (time budget spent)";
      continue;
    }
    const bool optional = dense ? name == "two-velocity" || name == "one-at-a-time" : name == "priority";
    if (automatic && have_on_time && optional) {
      note += "; " + name + ": not run (an on-time seed is in hand)";
      continue;
    }
    // One-at-a-time is always late, and slowest on large problems: on dense
    // ones any seed in hand (the planner's, late for a few UAVs) is better.
    if (automatic && dense && name == "one-at-a-time" && !seeds.empty()) {
      note += "; " + name + ": not run (a seed is in hand)";
      continue;
    }
    const std::map<std::string, double> given = params_for(o, o.seeder);
    const auto seeder = make_seeder(
        name, params_of(seeder_catalog(), "seeder", name, automatic ? known_params(name, given) : given), deadline);
    SeedResult r;
    try {
      r = seeder->seed(sc, bounded);
    } catch (const BudgetSpent&) {
      r.note = name + ": stopped at the time budget or by a stop";
    }
    note += (note.empty() ? "" : "; ") + (r.solution ? name + ": ok" : r.note);
    if (r.solution) {
      have_on_time = have_on_time || on_time(sc, *r.solution);
      seeds.push_back(Seed{name, std::move(*r.solution), std::nullopt, seconds_since(t0)});
    }
    // The nominal plan is the cheapest plan there is: nothing else can beat it.
    if (automatic && name == "identity" && !seeds.empty()) break;
  }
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
  make_optimizer(o.optimizer, o.params, o.seed);
  params_of(seeder_catalog(), "seeder", o.seeder, params_for(o, o.seeder));
  params_of(encoding_catalog(), "encoding", o.encoding, params_for(o, o.encoding));
  params_of(detector_catalog(), "detector", o.detector, params_for(o, o.detector));
  for (const auto& [component, values] : o.params) {
    bool used = component == o.seeder || component == o.encoding || component == o.detector ||
                (component == "chain" && stages.size() > 1);
    for (const std::string& stage : stages) used = used || component == stage;
    if (!used)
      throw InputError("--set " + component + ".…: '" + component +
                       "' is none of the chosen optimizer, seeder, encoding or detector");
  }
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
  return solve(scenario, o, *make_optimizer(o.optimizer, o.params, o.seed));
}

PreparedProblem prepare_problem(const Scenario& scenario, const SolveOptions& o,
                                std::chrono::steady_clock::time_point t0) {
  auto sc = std::make_shared<const Scenario>(scenario);
  std::shared_ptr<const Detector> detector =
      make_detector(o.detector, params_of(detector_catalog(), "detector", o.detector, params_for(o, o.detector)));
  Solution nominal = nominal_plan(*sc);
  std::vector<Conflict> nominal_conflicts = detector->report(*sc, nominal);
  std::string note;
  std::vector<Seed> seeds = find_seeds(*sc, *detector, o, t0, note);
  const double seed_s = seconds_since(t0);

  ProblemSpec spec;
  spec.encoding = o.encoding;
  spec.params = params_for(o, o.encoding);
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

  // Neither a seed nor a single evaluation: the nominal plan is reported.
  result.record = checked_record(sc, run.has_best() ? run.best().solution : prepared.nominal);
  SolutionRecord& rec = result.record;
  rec.optimizer = o.optimizer;
  rec.seeder = seeds.empty() ? "" : o.seeder;
  rec.seed = static_cast<long long>(o.seed);
  rec.trace = run.trace();
  rec.extra["encoding"] = o.encoding;
  rec.extra["detector"] = o.detector;
  rec.extra["variables"] = summary.variables;
  rec.extra["evaluations"] = run.evaluations();
  rec.extra["iterations"] = run.iterations();
  rec.extra["improved_by"] = run.has_best() ? run.best().origin : "";
  rec.extra["seed_origin"] = summary.seed_origin;
  if (!summary.seed_note.empty()) rec.extra["seeder_note"] = summary.seed_note;

  summary.conflicts_after = conflicting_pairs(rec.conflicts);
  summary.evaluations = run.evaluations();
  summary.iterations = run.iterations();
  summary.first_feasible_s = run.first_feasible_s();
  summary.total_s = seconds_since(t0);
  rec.extra["wall_s"] = summary.total_s;
  return result;
}

}  // namespace deconflict
