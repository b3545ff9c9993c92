// Reading and writing the files of docs/FORMATS.md. Readers validate every
// rule and input limit it lists and throw InputError with one line naming
// the file, the UAV, the field and the reason. Writers go through
// write_file_atomically (core/atomic_file.hpp), so a reader never sees a
// half-written file. Files are written with their keys in the order of
// docs/FORMATS.md, indent 1 and a final newline; doubles print round-trip
// exact.
#pragma once

#include "core/anytime.hpp"
#include "core/atomic_file.hpp"
#include "core/conflict.hpp"
#include "core/cost.hpp"
#include "core/number_text.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace deconflict {

// Everything a solution file holds besides the trajectories.
struct SolutionRecord {
  Solution solution;
  bool feasible = false;
  bool on_time = false;
  CostBreakdown cost;
  std::vector<Conflict> conflicts;
  std::string optimizer;
  std::string seeder;
  long long seed = 0;
  Trace trace;
  nlohmann::json extra = nlohmann::json::object();  // further fields, written as they are
};

Scenario scenario_from_json(const nlohmann::json& j, const std::string& source);
nlohmann::json scenario_to_json(const Scenario& scenario);
Scenario read_scenario(const std::string& path);
void write_scenario(const std::string& path, const Scenario& scenario);

// Reads the trajectories of a solution file, matched to the scenario by id.
// Every scenario UAV must appear once; the other fields (cost, feasible...)
// are ignored: the caller recomputes them.
Solution solution_from_json(const nlohmann::json& j, const Scenario& scenario, const std::string& source);
Solution read_solution(const std::string& path, const Scenario& scenario);

nlohmann::json conflicts_to_json(const Scenario& scenario, const std::vector<Conflict>& conflicts);
nlohmann::json cost_to_json(const CostBreakdown& cost);
// docs/FORMATS.md fields, then every key of record.extra (which replaces a standard
// key of the same name, as json::update would).
nlohmann::json solution_to_json(const Scenario& scenario, const SolutionRecord& record);
void write_solution(const std::string& path, const Scenario& scenario, const SolutionRecord& record);
// What write_solution writes, for standard output.
std::string solution_file_text(const Scenario& scenario, const SolutionRecord& record);

// Parses a JSON file, InputError naming the file on failure (also for a
// number too large for a double and for an object with a repeated key).
nlohmann::json read_json_file(const std::string& path);

}  // namespace deconflict
