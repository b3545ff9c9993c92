#include "solver/result.hpp"

#include "core/cost.hpp"
#include "detectors/exact.hpp"

namespace deconflict {

std::string stop_message(StopReason reason, const Budget& budget) {
  std::string text;
  switch (reason) {
    case StopReason::evaluations:
      text = "the evaluation budget (";
      text += std::to_string(budget.evaluations.value_or(0));
      text += ") is spent";
      return text;
    case StopReason::iterations:
      text = "the iteration budget (";
      text += std::to_string(budget.iterations.value_or(0));
      text += ") is spent";
      return text;
    case StopReason::time:
      text = "the time budget (";
      text += format_number(budget.time_s.value_or(0.0));
      text += " s) is spent";
      return text;
    case StopReason::target:
      text = "the target cost (";
      text += format_number(budget.target_cost.value_or(0.0));
      text += ") is reached";
      return text;
    case StopReason::stopped: return "stopped by the observer or a signal";
    case StopReason::nothing_to_optimize: return "nothing to optimise: no UAV is a variable";
    case StopReason::finished: return "the optimizer ended on its own (converged, or nothing more to try)";
  }
  return "";
}

SolveResult assemble_result(const Scenario& sc, const SolveOptions& o, SolveSummary summary, RunOutcome outcome,
                            std::chrono::steady_clock::time_point t0) {
  SolveResult result;
  result.summary = std::move(summary);
  SolveSummary& s = result.summary;
  SolutionRecord& rec = result.record;
  rec.solution = std::move(outcome.plan);
  // The verdict is always the exact detector's, whichever one guided the search.
  rec.conflicts = outcome.conflicts ? std::move(*outcome.conflicts) : ExactDetector().report(sc, rec.solution);
  rec.cost = evaluate_cost(sc, rec.solution, conflict_severity(rec.conflicts));
  rec.feasible = rec.cost.collision == 0.0;
  rec.on_time = on_time(sc, rec.solution);
  rec.optimizer = o.optimizer;
  rec.seeder = std::move(outcome.seeder);
  rec.seed = static_cast<long long>(o.seed);
  rec.trace = std::move(outcome.trace);

  s.scenario = sc.name;
  s.conflicts_after = conflicting_pairs(rec.conflicts);
  s.evaluations = outcome.evaluations;
  s.iterations = outcome.iterations;
  s.first_feasible_s = outcome.first_feasible_s;
  s.stop = outcome.stop;
  s.stop_message = stop_message(s.stop, o.budget);
  s.stages = std::move(outcome.stages);
  s.wall_s = seconds_since(t0);

  rec.extra["encoding"] = o.encoding;
  rec.extra["detector"] = o.detector;
  rec.extra.update(solution_fields(result));
  return result;
}

}  // namespace deconflict
