// The best-known table of a suite (bench/suite/SUITE-best.json) and the
// solution files beside it (bench/suite/SUITE-best/NAME.sol.json): per
// instance the lowest cost any checked run found, the plan that has it,
// what found it (the configuration label, protocol, budget and seed), the
// effort spent on the instance (runs and CPU seconds per study), the lower
// bounds Σ route lengths and the stronger one of core/lower_bound.hpp, the
// gap between cost and bound and the status (optimal when they meet). The report measures every run's precision
// against it. `deconflict suite refresh-best` is the only way in: it takes
// a run's cost only after re-checking its solution file against the
// suite's own scenario (the exact detector, an all-pairs exact test, speed
// bounds, workspace, route, the cost), then writes the solution file and
// the table; `deconflict suite check-best` checks every entry against its
// file again, as a new best's submission is checked.
#pragma once

#include "core/json_io.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace deconflict {

// The runs a study made on one instance and the CPU seconds they took.
struct Effort {
  long long runs = 0;
  double cpu_s = 0.0;
};

struct BestKnown {
  std::string family;
  int uavs = 0;
  double lower_bound = 0.0;        // Σ route lengths
  double bound = 0.0;              // the strongest proven (core/lower_bound.hpp)
  int passing_pairs = 0;           // pairs that must pass each other, which it counts
  std::optional<double> cost;      // none found yet
  std::string config;              // the configuration label that found it
  std::string protocol;            // anytime or search
  nlohmann::json budget;           // the study's budget, as written
  long long seed = 0;
  std::string study;               // the study's name
  std::string solution;            // its solution file, relative to the table's folder
  std::map<std::string, Effort> effort;  // by study name, every study refresh-best read
};

struct BestTable {
  std::string suite;
  std::map<std::string, BestKnown> instances;  // by instance name
};

// Every instance of `suite` with its lower bounds and no cost yet.
BestTable empty_best_table(const std::string& suite);

nlohmann::json best_table_to_json(const BestTable& table);
// InputError "SOURCE: what" for a table that is not one of a known suite
// (unknown instance names included).
BestTable best_table_from_json(const nlohmann::json& j, const std::string& source);

// Where an instance's solution file goes, relative to the table's folder:
// "deconflict-v1-best/NAME.sol.json" beside "deconflict-v1-best.json".
std::string solution_entry_path(const std::string& table_path, const std::string& instance);

struct RefreshSummary {
  std::vector<std::string> improved;  // "NAME: OLD -> NEW (config, seed)"
  std::vector<std::string> filled;    // entries without a file given one by a run of the same cost
  int checked = 0;                    // solutions re-checked
  int considered = 0;                 // instances of the table the folder ran
  // The checked solution of every entry taken, by instance: what
  // write_best_table() puts beside the table.
  std::map<std::string, SolutionRecord> solutions;
};

// Takes from `study_dir` (a study folder with "solutions": true) every
// instance's cheapest feasible run that beats the table, or that ties an
// entry without a solution file, and records the study's effort on every
// instance it ran (runs.csv's rows and cpu_s). Each run taken is checked
// first (check_solution below); InputError, with the table unchanged, when
// one is missing or fails. `table_path` names the solution files.
RefreshSummary refresh_best(BestTable& table, const std::string& study_dir, const std::string& table_path);

// The solutions taken (each file written atomically into the table's
// solution folder), then the table itself: a table never names a file that
// is not there. Every other entry is checked against its file first; when
// one fails (an entry without a file among them), InputError and nothing
// is written.
void write_best_table(const BestTable& table, const std::string& table_path,
                      const std::map<std::string, SolutionRecord>& solutions);

// What is wrong with `solution` (empty: nothing) as a best-known plan of
// `scenario` costing `cost`: a conflict found by the exact detector or by
// the all-pairs exact test, a speed bound, the workspace or the route
// broken, or a cost differing from `cost` by more than 1e-9 relative.
std::string solution_problem(const Scenario& scenario, const Solution& solution, double cost);

// Every entry with a cost (but those named in `skip`) checked against its
// solution file as refresh-best checks a run (an entry without a file is
// one of them); one line per entry that fails, empty when all hold.
std::vector<std::string> check_best_table(const BestTable& table, const std::string& table_path,
                                          const std::set<std::string>& skip = {});

}  // namespace deconflict
