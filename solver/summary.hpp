// What a finished resolution reports beside its plan, and its only two
// forms: summary_json(), the object `solve --json` prints and the Python
// module's SolveResult.summary is, from which the solution file's own
// fields and a study's runs.csv columns are taken under the same names; and
// summary_text(), the lines `solve` prints. So every place that reports a
// run says the same things under the same names (docs/FORMATS.md).
#pragma once

#include "core/json_io.hpp"
#include "optimizers/run.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace deconflict {

struct SolveSummary {
  std::string scenario;             // the scenario's name
  int uavs = 0;
  int variables = 0;                // UAVs the optimizer could change
  int conflicts_before = 0;         // conflicting pairs of the nominal plan
  int conflicts_after = 0;          // conflicting pairs of the result
  int components = 0;               // sub-problems solved by parts (0: monolithic)
  int seeds = 0;                    // seeders that gave a plan
  std::optional<double> seed_cost;  // the best seed's
  std::string seed_origin;          // which seeder gave it
  std::string seed_note;            // what each seeder did (the key seeder_note)
  double seed_s = 0.0;              // wall time spent seeding
  long long evaluations = 0;
  long long iterations = 0;
  std::optional<double> first_feasible_s;
  double wall_s = 0.0;                      // the whole resolution, seeding included
  StopReason stop = StopReason::finished;  // why the optimisation ended
  std::string stop_message;                // the same in words, with the limit
  std::vector<StageUse> stages;  // what each stage of a chain used (empty for one optimizer, and by parts)
};

struct SolveResult {
  SolutionRecord record;
  SolveSummary summary;
};

// The summary and the plan's verdict as one object: scenario, out,
// optimizer, seeder, cost, breakdown, feasible, on_time, uavs, variables,
// conflicts_before, conflicts_after, components, seeds, seed_cost,
// seed_origin, seeder_note, seed_s, evaluations, iterations, improvements,
// first_feasible_s, wall_s, stop {reason, message} and, for a chain only,
// stages. `out` is the solution file written (null when none was); a
// missing value (no seed, never feasible) is null.
nlohmann::json summary_json(const SolveResult& result, const std::optional<std::string>& out = std::nullopt);

// The summary as `solve` prints it, one line each: the scenario and its
// conflicts, the seed, the result and its cost terms, the verdicts and the
// counters, each stage of a chain, why the run stopped and, when `written`
// is given, where the solution went.
std::string summary_text(const SolveResult& result, const std::optional<std::string>& written = std::nullopt);

// What a solution file holds of the summary, under the same names:
// variables, evaluations, iterations, seed_origin, seeder_note (when a
// seeder said something), stop, stages (for a chain) and wall_s.
nlohmann::json solution_fields(const SolveResult& result);

}  // namespace deconflict
