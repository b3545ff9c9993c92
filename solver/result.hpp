// The result of a finished resolution, assembled the same way whether it
// ran as one problem (solve.cpp) or by parts (decompose.cpp): the plan
// judged by the exact detector, its cost, the run's counters and trace, and
// why it stopped.
#pragma once

#include "solver/solve.hpp"

#include <chrono>
#include <optional>
#include <string>

namespace deconflict {

// What a resolution hands over once its optimisation has ended.
struct RunOutcome {
  Solution plan;
  Trace trace;
  long long evaluations = 0;
  long long iterations = 0;
  std::optional<double> first_feasible_s;
  StopReason stop = StopReason::finished;
  std::vector<StageUse> stages;  // a chain's stages in order (empty otherwise)
  std::string seeder;  // the record's seeder: empty when no seed was found
  // The exact detector's report of `plan`, when the caller has it already;
  // otherwise assemble_result() detects it.
  std::optional<std::vector<Conflict>> conflicts;
};

// The sentence for a stop reason under a budget: "the evaluation budget
// (2000) is spent", ...
std::string stop_message(StopReason reason, const Budget& budget);

// The record and summary of `outcome` on `scenario`: `summary` holds what
// the resolution knows of its seeding and variables; the rest (scenario,
// conflicts after, counters, stop, wall time from t0) is filled in here, and
// the record's extra fields common to both resolutions are set, the
// summary's among them (solution_fields()).
SolveResult assemble_result(const Scenario& scenario, const SolveOptions& options, SolveSummary summary,
                            RunOutcome outcome, std::chrono::steady_clock::time_point t0);

}  // namespace deconflict
