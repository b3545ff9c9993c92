#include "study/best_known.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/exact.hpp"
#include "generators/suite.hpp"
#include "study/csv.hpp"
#include "study/results.hpp"
#include "study/study.hpp"

#include <cmath>
#include <filesystem>
#include <set>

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

// One instance's cheapest feasible run of a study folder.
struct Candidate {
  long long run_id = 0;
  double cost = 0.0;
  std::string config;
  long long seed = 0;
};

std::map<std::string, Candidate> cheapest_runs(const std::string& dir, const BestTable& table) {
  TableNotes notes;
  const Table runs = read_table((fs::path(dir) / "runs.csv").string(), {}, notes);
  if (runs.header.empty()) throw InputError(dir + ": no runs.csv (not a study folder, or nothing has run)");
  const std::size_t problem = runs.column("problem"), config = runs.column("config"), seed = runs.column("seed"),
                    cost = runs.column("cost"), feasible = runs.column("feasible");
  std::map<std::string, Candidate> best;
  for (std::size_t r = 0; r < runs.rows.size(); ++r) {
    const auto fields = csv::split(runs.rows[r]);
    if (!fields || fields->size() != runs.header.size()) continue;
    const std::string& name = (*fields)[problem];
    if ((*fields)[feasible] != "1" || table.instances.count(name) == 0) continue;
    const auto c = csv::to_double((*fields)[cost]);
    const auto s = csv::to_integer((*fields)[seed]);
    if (!c || !s) continue;
    const auto it = best.find(name);
    if (it == best.end() || *c < it->second.cost) best[name] = Candidate{runs.ids[r], *c, (*fields)[config], *s};
  }
  return best;
}

// The cost of `candidate`'s solution file on the suite's own scenario, or
// InputError saying why it cannot be taken.
double checked_cost(const std::string& dir, const SuiteInstance& instance, const Candidate& candidate) {
  const std::string path = (fs::path(dir) / "solutions" / (std::to_string(candidate.run_id) + ".json")).string();
  const std::string what = instance.name + " (run " + std::to_string(candidate.run_id) + ", " + path + ")";
  if (!fs::is_regular_file(path))
    throw InputError(what + ": no solution file; run the study with \"solutions\": true");
  const json j = read_json_file(path);
  if (!j.contains("scenario") || j["scenario"] != instance.name)
    throw InputError(what + ": the solution is not one of scenario " + instance.name);
  const Scenario scenario = suite_scenario(instance);
  const Solution solution = solution_from_json(j, scenario, path);
  const std::vector<Conflict> conflicts = ExactDetector().report(scenario, solution);
  if (!conflicts.empty())
    throw InputError(what + ": the exact detector finds " + std::to_string(conflicts.size()) +
                     " conflict(s) in the solution; nothing taken");
  Violations v = kinematic_violations(scenario, solution);
  if (v.any()) throw InputError(what + ": the solution breaks a speed bound, the workspace or its route; nothing taken");
  const double cost = evaluate_cost(scenario, solution, v).total();
  if (std::fabs(cost - candidate.cost) > kCostTolerance * std::max(1.0, std::fabs(cost)))
    throw InputError(what + ": the solution costs " + csv::number(cost) + ", runs.csv says " +
                     csv::number(candidate.cost) + "; nothing taken");
  return cost;
}

std::string protocol_of_label(const std::string& label) {
  const ConfigName name = parse_config_name(label);
  const auto it = name.settings.find("protocol");
  return it == name.settings.end() ? "anytime" : it->second;
}

}  // namespace

BestTable empty_best_table(const std::string& suite) {
  BestTable table;
  table.suite = suite;
  for (const SuiteInstance& i : suite_instances(suite)) {
    BestKnown b;
    b.family = i.family;
    b.uavs = i.uavs;
    b.lower_bound = route_length_bound(suite_scenario(i));
    table.instances[i.name] = b;
  }
  return table;
}

json best_table_to_json(const BestTable& table) {
  json instances = json::object();
  for (const auto& [name, b] : table.instances) {
    json e = {{"family", b.family}, {"uavs", b.uavs}, {"lower_bound", b.lower_bound}};
    if (b.cost) {
      e["cost"] = *b.cost;
      e["config"] = b.config;
      e["protocol"] = b.protocol;
      e["budget"] = b.budget;
      e["seed"] = b.seed;
      e["study"] = b.study;
    }
    instances[name] = e;
  }
  return {{"suite", table.suite}, {"instances", instances}};
}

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
    if (!e.contains("cost")) continue;
    try {
      BestKnown& b = it->second;
      b.cost = e.at("cost").get<double>();
      b.config = e.at("config").get<std::string>();
      b.protocol = e.at("protocol").get<std::string>();
      b.budget = e.at("budget");
      b.seed = e.at("seed").get<long long>();
      b.study = e.at("study").get<std::string>();
    } catch (const json::exception& err) {
      fail(name + ": " + err.what());
    }
  }
  return table;
}

RefreshSummary refresh_best(BestTable& table, const std::string& study_dir) {
  const json study = read_json_file((fs::path(study_dir) / "study.json").string());
  const std::string study_name = study.value("name", fs::path(study_dir).filename().string());
  const json budget = study.value("budget", json::object());

  std::map<std::string, SuiteInstance> instances;
  for (const SuiteInstance& i : suite_instances(table.suite)) instances[i.name] = i;

  RefreshSummary summary;
  BestTable updated = table;
  for (const auto& [name, candidate] : cheapest_runs(study_dir, table)) {
    ++summary.considered;
    BestKnown& b = updated.instances.at(name);
    if (!better(candidate.cost, b.cost)) continue;
    const double cost = checked_cost(study_dir, instances.at(name), candidate);
    ++summary.checked;
    summary.improved.push_back(name + ": " + (b.cost ? csv::number(*b.cost) : std::string("none")) + " -> " +
                               csv::number(cost) + " (" + candidate.config + ", seed " +
                               std::to_string(candidate.seed) + ")");
    b.cost = cost;
    b.config = candidate.config;
    b.protocol = protocol_of_label(candidate.config);
    b.budget = budget;
    b.seed = candidate.seed;
    b.study = study_name;
  }
  table = std::move(updated);
  return summary;
}

}  // namespace deconflict
