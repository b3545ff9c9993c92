// The cost of an incumbent plan with a few UAVs changed, as
// Problem::evaluate would give it for the changed plan (the same conflicts
// and feasibility, the cost up to the rounding of its sums), in time that
// grows with the changed UAVs and the UAVs near them, not with the plan's
// size: large-neighbourhood search judges its repairs this way. It keeps
// every UAV's cost terms and kinematic violations and the plan index
// (detectors/plan_index.hpp) of the incumbent; apply() moves to a new
// incumbent. For problems whose detector is the exact one (supports()).
#pragma once

#include "detectors/plan_index.hpp"
#include "problems/problem.hpp"

#include <span>
#include <vector>

namespace deconflict {

class IncrementalEvaluator {
 public:
  static bool supports(const Problem& problem);

  // `problem` must outlive this; `plan` has one trajectory per UAV.
  IncrementalEvaluator(const Problem& problem, Solution plan);

  const Solution& plan() const { return index_.plan(); }
  const PlanIndex& index() const { return index_; }
  // Problem::evaluate(plan()).
  const Evaluation& evaluation() const { return evaluation_; }
  // Problem::evaluate(plan() with `changes`). Each UAV at most once.
  Evaluation evaluate(std::span<const TrajectoryChange> changes) const;
  // plan() becomes the plan with `changes`.
  void apply(std::span<const TrajectoryChange> changes);

 private:
  struct Own {
    CostBreakdown cost;
    Violations violations;
  };
  Own own(int uav, const Trajectory4D& trajectory) const;
  // The totals over every UAV, and who has a kinematic violation, afresh.
  void sum_up();

  const Problem* problem_;
  PlanIndex index_;
  std::vector<Own> own_;
  CostBreakdown total_;               // Σ of own_[i].cost
  std::vector<int> violating_;        // UAVs with a kinematic violation, ascending
  Evaluation evaluation_;
};

}  // namespace deconflict
