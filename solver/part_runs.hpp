// One run of one part of a resolution by parts (solver/decompose.hpp), on
// one thread against the whole plan as it stands: its seeding (placed by the
// planner against the whole plan itself, or the seeders among its
// obstacles, or alone to find what blocks it) and its optimisation. A run
// reads the whole plan and the part and changes neither: what it gave is
// applied afterwards, in a fixed order.
#pragma once

#include "core/anytime.hpp"
#include "detectors/detector.hpp"
#include "optimizers/optimizer.hpp"
#include "problems/plan_part.hpp"
#include "solver/parts.hpp"
#include "solver/solve.hpp"
#include "solver/whole_plan.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::decompose_detail {

using Clock = std::chrono::steady_clock;

// When the solve started and when its time budget ends.
struct SolveClock {
  Clock::time_point t0;
  std::optional<Clock::time_point> deadline;

  // Starting now, with `budget`'s time limit.
  explicit SolveClock(const Budget& budget);
  double elapsed() const;
  bool out_of_time() const { return deadline && Clock::now() >= *deadline; }
};

// What one run of a part gave.
struct PartRun {
  std::vector<int> members;     // the part's UAVs when it ran
  std::optional<OwnPlan> plan;  // its UAVs' trajectories, feasible among its obstacles
  double cost = std::numeric_limits<double>::infinity();
  std::string origin;
  long long evaluations = 0;
  long long iterations = 0;
  std::vector<std::pair<std::string, OwnPlan>> seeds;  // every feasible seed, for the optimizer later
  std::vector<int> blockers;  // no plan: the obstacles its plan alone meets
  std::vector<int> left_out;  // placed on the whole plan: members the planner found no place for, ascending
  bool out_of_time = false;   // the deadline ended that placement
  bool one_pass = false;      // placed against the whole plan in one pass that leaves out
  std::vector<int> obstacles;
  std::string note;
  double start_s = 0.0;
  double end_s = 0.0;
  bool skipped = false;  // not run: the time budget was spent before its turn
  std::optional<StopReason> stop;  // why its optimizer's run ended
};

// The planner seeds parts against the whole plan itself, every other UAV on
// its current trajectory: its candidates are tested against the UAVs the
// plan index finds near them, and no sub-problem is built.
bool plans_on_whole_plan(const SolveOptions& options);

class PartRunner {
 public:
  // `shared`: the caller's optimizer for every part, or null to build one
  // per run. A run ends when `stop` is set, at the deadline or when the
  // user's observer asks. All must outlive the runner.
  PartRunner(const WholePlan& whole, const SolveOptions& options, const Optimizer* shared, const SolveClock& clock,
             std::shared_ptr<const Detector> base, const std::atomic<bool>& stop);

  // Seeds the part among its obstacles. With an evaluation budget it
  // evaluates at most `quota` seeds, and past it only until one fits (the
  // first plan of a part, like a monolithic run's first seed, is always
  // taken); past the time budget it does not run.
  PartRun seed(const Part& part, std::optional<long long> quota) const;
  // The optimizer on the part among `obstacles` under `budget`, from its
  // current plan and the seeds it kept; `attempt` is the pass (part_seed()).
  PartRun optimize(const Part& part, const std::vector<int>& obstacles, const Budget& budget, int attempt) const;

 private:
  struct Alone;

  Scenario alone_scenario(const std::vector<int>& members, const Workspace& region) const;
  bool place_on_whole_plan(const Part& part, PartRun& out) const;
  template <class Consider>
  void blocked(const PlanPart& sub, const Alone& alone, PartRun& out, Consider&& consider) const;
  std::string optimizer_for(const Part& part) const;

  const WholePlan& whole_;
  const Scenario& sc_;
  const SolveOptions& o_;
  const Optimizer* shared_;
  const SolveClock& clock_;
  std::shared_ptr<const Detector> base_;
  const std::atomic<bool>& stop_;
};

}  // namespace deconflict::decompose_detail
