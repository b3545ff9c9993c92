#include "study/best_known.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/lower_bound.hpp"
#include "detectors/exact.hpp"
#include "generators/suite.hpp"
#include "study/csv.hpp"
#include "study/rows.hpp"
#include "study/spec.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

namespace deconflict {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A cost read back from runs.csv or recomputed from a solution file may
// differ from the other by rounding only.
constexpr double kCostTolerance = 1e-9;

bool better(double candidate, const std::optional<double>& known) {
  return !known || candidate < *known - kCostTolerance * std::max(1.0, std::fabs(*known));
}

// One instance's cheapest feasible run of a study folder, and the study's
// effort on every instance it ran.
struct Candidate {
  long long run_id = 0;
  double cost = 0.0;
  std::string config;
  long long seed = 0;
};

struct FolderRuns {
  std::map<std::string, Candidate> cheapest;
  std::map<std::string, Effort> effort;
};

FolderRuns folder_runs(const std::string& dir, const BestTable& table) {
  TableNotes notes;
  const Table runs = read_table((fs::path(dir) / "runs.csv").string(), {}, notes);
  if (runs.header.empty()) throw InputError(dir + ": no runs.csv (not a study folder, or nothing has run)");
  const std::size_t problem = runs.column("problem"), config = runs.column("config"), seed = runs.column("seed"),
                    cost = runs.column("cost"), feasible = runs.column("feasible"), cpu = runs.column("cpu_s");
  FolderRuns out;
  for (std::size_t r = 0; r < runs.rows.size(); ++r) {
    const auto fields = csv::split(runs.rows[r]);
    if (!fields || fields->size() != runs.header.size()) continue;
    const std::string& name = (*fields)[problem];
    if (table.instances.count(name) == 0) continue;
    Effort& effort = out.effort[name];
    ++effort.runs;
    effort.cpu_s += csv::to_double((*fields)[cpu]).value_or(0.0);
    if ((*fields)[feasible] != "1") continue;
    const auto c = csv::to_double((*fields)[cost]);
    const auto s = csv::to_integer((*fields)[seed]);
    if (!c || !s) continue;
    const auto it = out.cheapest.find(name);
    if (it == out.cheapest.end() || *c < it->second.cost) out.cheapest[name] = Candidate{runs.ids[r], *c, (*fields)[config], *s};
  }
  return out;
}

bool same_cost(double a, double b) { return std::fabs(a - b) <= kCostTolerance * std::max(1.0, std::fabs(b)); }

// Pairs in conflict by the exact test of every pair, no broad phase: a
// second opinion beside the detector the solver uses.
int all_pairs_conflicts(const Scenario& scenario, const Solution& solution) {
  return static_cast<int>(ExactDetector(std::numeric_limits<int>::max()).report(scenario, solution).size());
}

// `candidate`'s solution file on the suite's own scenario, checked; or
// InputError saying why it cannot be taken.
SolutionRecord checked_solution(const std::string& dir, const SuiteInstance& instance, const Candidate& candidate) {
  const std::string path = (fs::path(dir) / "solutions" / (std::to_string(candidate.run_id) + ".json")).string();
  const std::string what = instance.name + " (run " + std::to_string(candidate.run_id) + ", " + path + ")";
  if (!fs::is_regular_file(path))
    throw InputError(what + ": no solution file; run the study with \"solutions\": true");
  const json j = read_json_file(path);
  if (!j.contains("scenario") || j["scenario"] != instance.name)
    throw InputError(what + ": the solution is not one of scenario " + instance.name);
  const Scenario scenario = suite_scenario(instance);
  const Solution solution = solution_from_json(j, scenario, path);
  if (const std::string problem = solution_problem(scenario, solution, candidate.cost); !problem.empty())
    throw InputError(what + ": " + problem + "; nothing taken");
  SolutionRecord record;
  record.solution = solution;
  record.feasible = true;
  record.on_time = on_time(scenario, solution);
  Violations none;
  record.cost = evaluate_cost(scenario, solution, none);
  record.optimizer = j.value("optimizer", "");
  record.seeder = j.value("seeder", "");
  record.seed = candidate.seed;
  return record;
}

std::string protocol_of_label(const std::string& label) {
  const ConfigName name = parse_config_name(label);
  const auto it = name.settings.find("protocol");
  return it == name.settings.end() ? "anytime" : it->second;
}

// The table's folder, where its solution paths start.
fs::path table_folder(const std::string& table_path) { return fs::path(table_path).parent_path(); }

}  // namespace

BestTable empty_best_table(const std::string& suite) {
  BestTable table;
  table.suite = suite;
  for (const SuiteInstance& i : suite_instances(suite)) {
    BestKnown b;
    b.family = i.family;
    b.uavs = i.uavs;
    const LowerBound bound = lower_bound(suite_scenario(i));
    b.lower_bound = bound.route_lengths;
    b.bound = bound.total();
    b.passing_pairs = bound.pairs;
    table.instances[i.name] = b;
  }
  return table;
}

json best_table_to_json(const BestTable& table) {
  json instances = json::object();
  for (const auto& [name, b] : table.instances) {
    json e = {{"family", b.family}, {"uavs", b.uavs}, {"lower_bound", b.lower_bound}, {"bound", b.bound},
              {"bound_passing_pairs", b.passing_pairs}};
    if (b.cost) {
      e["gap"] = (*b.cost - b.bound) / b.bound;
      e["status"] = *b.cost <= b.bound * (1.0 + kCostTolerance) ? "optimal" : "open";
      e["cost"] = *b.cost;
      e["config"] = b.config;
      e["protocol"] = b.protocol;
      e["budget"] = b.budget;
      e["seed"] = b.seed;
      e["study"] = b.study;
      if (!b.solution.empty()) e["solution"] = b.solution;
    }
    if (!b.effort.empty()) {
      json studies = json::object();
      double cpu_s = 0.0;
      long long runs = 0;
      for (const auto& [study, effort] : b.effort) {
        studies[study] = {{"runs", effort.runs}, {"cpu_s", effort.cpu_s}};
        cpu_s += effort.cpu_s;
        runs += effort.runs;
      }
      e["effort"] = {{"runs", runs}, {"cpu_s", cpu_s}, {"studies", studies}};
    }
    instances[name] = e;
  }
  return {{"suite", table.suite}, {"instances", instances}};
}

namespace {

std::map<std::string, Effort> effort_from_json(const json& e) {
  std::map<std::string, Effort> out;
  for (const auto& [study, x] : e.at("studies").items())
    out[study] = Effort{x.at("runs").get<long long>(), x.at("cpu_s").get<double>()};
  return out;
}

}  // namespace

BestTable best_table_from_json(const json& j, const std::string& source) {
  const auto fail = [&](const std::string& why) -> void { throw InputError(source + ": " + why); };
  if (!j.is_object() || !j.contains("suite") || !j["suite"].is_string() || !j.contains("instances") ||
      !j["instances"].is_object())
    fail("not a best-known table (needs \"suite\" and \"instances\")");
  BestTable table;
  try {
    table = empty_best_table(j["suite"].get<std::string>());
  } catch (const InputError& e) {
    fail(e.what());
  }
  for (const auto& [name, e] : j["instances"].items()) {
    const auto it = table.instances.find(name);
    if (it == table.instances.end()) fail("instance '" + name + "' is not one of suite " + table.suite);
    if (!e.is_object()) fail(name + ": must be an object");
    try {
      BestKnown& b = it->second;
      if (e.contains("effort")) b.effort = effort_from_json(e["effort"]);
      if (!e.contains("cost")) continue;
      b.cost = e.at("cost").get<double>();
      b.config = e.at("config").get<std::string>();
      b.protocol = e.at("protocol").get<std::string>();
      b.budget = e.at("budget");
      b.seed = e.at("seed").get<long long>();
      b.study = e.at("study").get<std::string>();
      b.solution = e.value("solution", "");
    } catch (const json::exception& err) {
      fail(name + ": " + err.what());
    }
  }
  return table;
}

std::string solution_entry_path(const std::string& table_path, const std::string& instance) {
  const fs::path table(table_path);
  return (fs::path(table.stem().string()) / (instance + ".sol.json")).generic_string();
}

std::string solution_problem(const Scenario& scenario, const Solution& solution, double cost) {
  const std::vector<Conflict> conflicts = ExactDetector().report(scenario, solution);
  if (!conflicts.empty())
    return "the exact detector finds " + std::to_string(conflicts.size()) + " conflict(s) in the solution";
  if (const int pairs = all_pairs_conflicts(scenario, solution); pairs > 0)
    return "the all-pairs exact test finds " + std::to_string(pairs) + " conflict(s) in the solution";
  Violations v = kinematic_violations(scenario, solution);
  if (v.any()) return "the solution breaks a speed bound, the workspace or its route";
  const double found = evaluate_cost(scenario, solution, v).total();
  if (!same_cost(found, cost))
    return "the solution costs " + csv::number(found) + ", not " + csv::number(cost);
  return "";
}

RefreshSummary refresh_best(BestTable& table, const std::string& study_dir, const std::string& table_path) {
  const json study = read_json_file((fs::path(study_dir) / "study.json").string());
  const std::string study_name = study.value("name", fs::path(study_dir).filename().string());
  const json budget = study.value("budget", json::object());

  std::map<std::string, SuiteInstance> instances;
  for (const SuiteInstance& i : suite_instances(table.suite)) instances[i.name] = i;

  RefreshSummary summary;
  BestTable updated = table;
  const FolderRuns runs = folder_runs(study_dir, table);
  for (const auto& [name, effort] : runs.effort) updated.instances.at(name).effort[study_name] = effort;
  for (const auto& [name, candidate] : runs.cheapest) {
    ++summary.considered;
    BestKnown& b = updated.instances.at(name);
    const bool fills = b.cost && b.solution.empty() && same_cost(candidate.cost, *b.cost);
    if (!better(candidate.cost, b.cost) && !fills) continue;
    SolutionRecord record = checked_solution(study_dir, instances.at(name), candidate);
    ++summary.checked;
    const std::string line = name + ": " + (b.cost ? csv::number(*b.cost) : std::string("none")) + " -> " +
                             csv::number(record.cost.total()) + " (" + candidate.config + ", seed " +
                             std::to_string(candidate.seed) + ")";
    (fills ? summary.filled : summary.improved).push_back(line);
    b.cost = record.cost.total();
    b.config = candidate.config;
    b.protocol = protocol_of_label(candidate.config);
    b.budget = budget;
    b.seed = candidate.seed;
    b.study = study_name;
    b.solution = solution_entry_path(table_path, name);
    record.extra = {{"config", b.config}, {"protocol", b.protocol}, {"budget", budget}, {"study", study_name}};
    summary.solutions[name] = std::move(record);
  }
  table = std::move(updated);
  return summary;
}

void write_best_table(const BestTable& table, const std::string& table_path,
                      const std::map<std::string, SolutionRecord>& solutions) {
  std::set<std::string> taken;
  for (const auto& [name, record] : solutions) taken.insert(name);
  if (const std::vector<std::string> problems = check_best_table(table, table_path, taken); !problems.empty())
    throw InputError(table_path + ": " + std::to_string(problems.size()) +
                     " entries would fail suite check-best (the first: " + problems.front() + "); nothing written");
  std::map<std::string, SuiteInstance> instances;
  for (const SuiteInstance& i : suite_instances(table.suite)) instances[i.name] = i;
  const fs::path folder = table_folder(table_path);
  for (const auto& [name, record] : solutions) {
    const fs::path path = folder / table.instances.at(name).solution;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw InputError(path.parent_path().string() + ": cannot create directory: " + ec.message());
    write_solution(path.string(), suite_scenario(instances.at(name)), record);
  }
  write_file_atomically(table_path, best_table_to_json(table).dump(1) + "\n");
}

std::vector<std::string> check_best_table(const BestTable& table, const std::string& table_path,
                                          const std::set<std::string>& skip) {
  std::map<std::string, SuiteInstance> instances;
  for (const SuiteInstance& i : suite_instances(table.suite)) instances[i.name] = i;
  std::vector<std::string> problems;
  for (const auto& [name, b] : table.instances) {
    if (!b.cost || skip.count(name) != 0) continue;
    if (b.solution.empty()) {
      problems.push_back(name + ": no solution file");
      continue;
    }
    const std::string path = (table_folder(table_path) / b.solution).string();
    try {
      const Scenario scenario = suite_scenario(instances.at(name));
      const json j = read_json_file(path);
      if (!j.contains("scenario") || j["scenario"] != name) throw InputError("the solution is not one of " + name);
      const std::string problem = solution_problem(scenario, solution_from_json(j, scenario, path), *b.cost);
      if (!problem.empty()) problems.push_back(name + " (" + path + "): " + problem);
    } catch (const InputError& e) {
      problems.push_back(name + " (" + path + "): " + e.what());
    }
  }
  return problems;
}

}  // namespace deconflict
