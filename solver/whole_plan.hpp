// The whole plan of a resolution by parts (solver/decompose.hpp): every
// UAV's current trajectory, its own cost there and whether it arrives late,
// the nominal plan's conflicts, and the indexes that find the UAVs near a
// part's trajectories and the conflicts a new plan of a part would have with
// everybody else. It starts nominal and changes only by accept().
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/exact.hpp"
#include "detectors/near_index.hpp"
#include "detectors/plan_index.hpp"

#include <mutex>
#include <optional>
#include <vector>

namespace deconflict::decompose_detail {

// A part's UAVs' trajectories, in the order of its members.
using OwnPlan = std::vector<Trajectory4D>;

class WholePlan {
 public:
  // The nominal plan, its conflicts detected once (exactly).
  explicit WholePlan(const Scenario& scenario);

  const Scenario& scenario() const { return sc_; }
  const Solution& plan() const { return plan_; }
  const Trajectory4D& trajectory(int i) const { return plan_.trajectories[static_cast<std::size_t>(i)]; }

  // UAV i's share of J apart from the penalty: L_i + k Δv_i² + w_eta |t_n − e_i|.
  double own_cost(int i, const Trajectory4D& traj) const;
  // UAV i's own cost in the plan.
  double term(int i) const { return terms_[static_cast<std::size_t>(i)]; }
  // The sum of every UAV's own cost in the plan.
  double own_costs() const;
  bool late(int i) const { return late_[static_cast<std::size_t>(i)] != 0; }
  int late_count() const { return late_count_; }

  // No trajectory of the nominal plan replaced yet.
  bool nominal() const { return changes_ == 0; }
  const std::vector<Conflict>& nominal_conflicts() const { return nominal_conflicts_; }
  // The plan's conflicts, by the exact detector.
  std::vector<Conflict> conflicts() const;
  // Their severity, the collision penalty's measure.
  double severity() const;

  // The plan index the planner places parts with (plans_on_whole_plan()),
  // built on the plan as it is and kept in step with it from then on.
  void index_plan();
  bool has_plan_index() const { return plan_index_.has_value(); }
  const PlanIndex& plan_index() const { return *plan_index_; }

  // The obstacles of a part of `members`: UAVs near their current
  // trajectories, and `extra` (those earlier plans met).
  std::vector<int> obstacles_of(const std::vector<int>& members, const std::vector<int>& extra) const;
  // UAVs near a plan of a part (for obstacles to add when it did not fit).
  std::vector<int> near_plan(const std::vector<int>& members, const OwnPlan& plan) const;
  // Conflicts (scenario indices, a < b) of `members` flying `plan` with
  // every other UAV of the whole plan: the exact verdict, over the UAVs the
  // index puts near the plan (no conflict is missed). Conflicts among the
  // part's own UAVs are its sub-problem's business (judged by the chosen
  // detector). With a plan index, *judged (when given) keeps its judgement
  // of the change, for accept() to apply without judging it again.
  std::vector<Conflict> misfits(const std::vector<int>& members, const OwnPlan& plan,
                                std::optional<PlanIndex::Judged>* judged = nullptr) const;

  // A part's plan into the whole plan; with a plan index, returns the
  // conflicts its UAVs now have there (misfits(), whose judgement of the
  // change `judged` is when there is one).
  std::vector<Conflict> accept(const std::vector<int>& members, const OwnPlan& plan,
                               std::optional<PlanIndex::Judged> judged = std::nullopt);

 private:
  const NearIndex& index() const;
  std::vector<Conflict> misfits_by_plan_index(const std::vector<int>& members, const OwnPlan& plan,
                                              std::optional<PlanIndex::Judged>* judged) const;

  const Scenario& sc_;
  ExactDetector exact_;
  Solution plan_;
  // The exact report of the nominal plan, which is the whole plan's as long
  // as no part's plan was accepted (nominal()): a dense input whose budget
  // ends before any part is seeded is detected once, not three times.
  std::vector<Conflict> nominal_conflicts_;
  long long changes_ = 0;  // trajectories of plan_ replaced
  std::vector<double> terms_;  // each UAV's own cost in plan_
  std::vector<char> late_;     // each UAV's arrival in plan_ is off its eta
  int late_count_ = 0;
  // See index(); a budget spent by the nominal detection never pays for it.
  mutable std::optional<NearIndex> index_;
  mutable std::once_flag index_built_;
  // The whole plan's conflicts and trajectories as the planner looks them
  // up when it places a part against the whole plan, built with the
  // near-index and kept in step with plan_.
  std::optional<PlanIndex> plan_index_;
};

}  // namespace deconflict::decompose_detail
