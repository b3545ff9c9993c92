// Budgets and the anytime record. A Budget may combine any of wall time,
// evaluations, iterations and a target cost; whichever is reached first ends
// the run. The trace holds one entry each time the best solution so far
// improves (docs/FORMATS.md "trace"). Every time in them is in seconds on
// the steady clock from the start of the run.
#pragma once

#include <chrono>
#include <optional>
#include <vector>

namespace deconflict {

struct Budget {
  std::optional<double> time_s;
  std::optional<long long> evaluations;
  std::optional<long long> iterations;
  std::optional<double> target_cost;

  bool unlimited() const { return !time_s && !evaluations && !iterations && !target_cost; }
};

struct TraceEntry {
  double wall_s = 0.0;
  long long evaluations = 0;
  long long iteration = 0;
  double cost = 0.0;
  bool feasible = false;
};

using Trace = std::vector<TraceEntry>;

// Seconds on the steady clock since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace deconflict
