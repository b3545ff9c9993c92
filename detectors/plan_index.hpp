// An index of one plan's trajectories for judging changes to a few of its
// UAVs against all the others held fixed, in time that grows with the
// changed UAVs, the UAVs that fly near them and the plan's own conflicts,
// not with the plan's size: large-neighbourhood search judges thousands of
// such changes per incumbent. It holds every UAV's segment velocities and
// swept box, a space-time grid of the trajectories (detectors/near_index.hpp)
// and the plan's conflicts (one exact report, when it is built), so a
// change is tested only on the pairs it touches: the changed UAVs among
// themselves and against the fixed UAVs the grid finds near them. Under
// Presence::always a change can also move the plan's horizon, which
// lengthens or shortens the time two fixed UAVs stand at overlapping starts
// or goals; those few pairs are kept in a list and tested again then.
//
// The answers are those of the exact detector on the changed plan, conflict
// for conflict. apply() makes a change the indexed plan, in time that grows
// with the change (and the plan's conflicts). The queries are const and
// touch no shared state, so threads may share one index.
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/exact_pair.hpp"
#include "detectors/motion.hpp"
#include "detectors/near_index.hpp"

#include <cstddef>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace deconflict {

// UAV `uav` of the plan flies `trajectory` instead (not owned).
struct TrajectoryChange {
  int uav = 0;
  const Trajectory4D* trajectory = nullptr;
};

class PlanIndex {
 public:
  // One trajectory per UAV of `scenario`, which must outlive the index.
  // Costs one exact report of the whole plan.
  PlanIndex(const Scenario& scenario, Solution plan);
  // The same with the plan's conflicts known (ExactDetector().report(scenario,
  // plan), element by element): no report is made.
  PlanIndex(const Scenario& scenario, Solution plan, std::vector<Conflict> conflicts);

  const Scenario& scenario() const { return *scenario_; }
  const Solution& plan() const { return plan_; }
  // The plan's conflicts: ExactDetector().report(scenario, plan()).
  const std::vector<Conflict>& conflicts() const { return conflicts_; }

  // The UAVs `uav` has a conflict with in the plan, ascending.
  std::vector<int> partners(int uav) const;

  // ExactDetector().report(scenario, the plan with `changes`), element by
  // element. Each UAV at most once in `changes`.
  std::vector<Conflict> conflicts_with(std::span<const TrajectoryChange> changes) const;
  // conflict_severity(conflicts_with(changes)) up to the rounding of the
  // sum (exactly 0 without conflicts), in time that grows with the changed
  // UAVs' surroundings and conflicts only: the plan's other conflicts enter
  // through their total.
  double severity_with(std::span<const TrajectoryChange> changes) const;
  // The conflicts of conflicts_with(changes) that a changed UAV takes part
  // in, in report order.
  std::vector<Conflict> changed_conflicts(std::span<const TrajectoryChange> changes) const;

  // The UAVs of the plan, none of them `uav` nor in `ignored`, that
  // `trajectory` flown by `uav` conflicts with, each pair judged on its own
  // (as the two-UAV scenario of the pair, over the pair's own horizon: what
  // a seeder's pairwise check asks), in increasing index order; stops after
  // more than `limit` are found.
  std::vector<int> blockers(int uav, const Trajectory4D& trajectory, std::span<const int> ignored,
                            std::size_t limit) const;

  // The latest arrival in the plan among the UAVs not in `except`
  // (ascending), or -inf when there is none.
  double latest_end_without(const std::vector<int>& except) const;

  // UAV `uav` as a pairwise test sees it: its trajectory in the plan, its
  // segment velocities and its swept box.
  detail::SweptFlight swept_flight(int uav) const;

  // The other UAVs that fly through the grid cells `uav` flies through
  // (each cell about the area each UAV has, and some time), ascending.
  std::vector<int> near(int uav) const;
  // The space-time grid of the plan those lookups use, for callers that
  // want other margins (NearIndex::near); kept in step by apply().
  const NearIndex& near_index() const { return near_; }

  // The plan becomes the plan with `changes`; returns what
  // changed_conflicts(changes) would have, judged once for both.
  std::vector<Conflict> apply(std::span<const TrajectoryChange> changes);

 private:
  // How a change alters the plan's conflicts: the pairs it touches (the
  // changed UAVs' and, under Presence::always, fixed pairs whose standing
  // time follows the horizon) tested afresh.
  struct Delta {
    std::vector<Conflict> tested;      // their conflicts now, unsorted
    std::vector<std::size_t> dropped;  // their conflicts before: indices into conflicts_, ascending
  };

 public:
  // A change judged once: changed_conflicts() of it, and what apply()
  // needs to make it the plan without judging it again, as long as the
  // plan has not changed since.
  class Judged {
   public:
    const std::vector<Conflict>& changed_conflicts() const { return changed_; }

   private:
    friend class PlanIndex;
    Delta delta_;
    std::vector<Conflict> changed_;
    std::size_t version_ = 0;
  };
  Judged judge(std::span<const TrajectoryChange> changes) const;
  // apply(changes) of a change judge() judged (throws std::logic_error when
  // the plan changed since).
  std::vector<Conflict> apply(std::span<const TrajectoryChange> changes, Judged judged);

 private:
  // A UAV as a pair test sees it.
  struct Flying {
    const Trajectory4D* trajectory;
    const Vec3* velocity;
    detail::Aabb swept;
  };
  // Where each UAV stands at its start and at its goal, on a grid of the
  // envelopes' size, to find pairs that stand overlapping (Presence::always).
  class StandGrid {
   public:
    StandGrid() = default;
    explicit StandGrid(double cell) : cell_(cell) {}
    void insert(int uav, const detail::Aabb& box);
    void erase(int uav, const detail::Aabb& box);
    // Appends the UAVs whose boxes share a cell with `box`.
    void near(const detail::Aabb& box, std::vector<int>& out) const;

   private:
    template <class F>
    void for_each_cell(const detail::Aabb& box, F&& f) const;
    double cell_ = 1.0;
    std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  };

  Delta delta(std::span<const TrajectoryChange> changes) const;
  // The plan's conflicts after the change d was made of.
  std::vector<Conflict> merged(Delta d) const;
  // Those of `conflicts` a changed UAV takes part in, in report order.
  static std::vector<Conflict> changed_only(std::vector<Conflict> conflicts, std::span<const TrajectoryChange> changes);
  // conflicts_ becomes `conflicts`, with what is derived from it.
  void set_conflicts(std::vector<Conflict> conflicts);
  // A change of at least kWholeReportFrom UAVs and 1/kWholeReportShare of
  // the plan's, judged by one exact report of the new plan.
  bool judged_whole(std::span<const TrajectoryChange> changes) const;

  Flying flying(int uav) const;
  // The plan's horizon without the UAVs in `changed` (sorted), and with
  // their new trajectories.
  Horizon horizon_with(std::span<const TrajectoryChange> changes, const std::vector<int>& changed) const;
  detail::Aabb stand_box(int uav, const Vec3& at) const;
  // The other UAVs that stand overlapping uav at its start (goal).
  std::vector<int> standing_partners(int uav, bool goal) const;
  // `in_order`: its start and end go into starts_ and ends_ in order;
  // otherwise at their ends, for the caller to sort once (an index of a
  // whole plan: one sorted insert per UAV moves most of the list each time).
  void index_uav(int uav, bool in_order);
  void unindex_uav(int uav);

  const Scenario* scenario_;
  Solution plan_;
  std::vector<std::vector<Vec3>> velocity_;
  std::vector<detail::Aabb> swept_;
  NearIndex near_;
  std::vector<Conflict> conflicts_;
  std::vector<std::vector<std::size_t>> conflicts_of_;  // per UAV: indices into conflicts_
  double severity_ = 0.0;                               // conflict_severity(conflicts_)
  std::vector<std::pair<double, int>> starts_;  // (start time, UAV), ascending
  std::vector<std::pair<double, int>> ends_;    // (end time, UAV), ascending
  Horizon horizon_;
  // Presence::always only: pairs (a < b) standing overlapping at their
  // starts, at their goals.
  StandGrid start_grid_;
  StandGrid goal_grid_;
  std::vector<std::pair<int, int>> start_clashes_;
  std::vector<std::pair<int, int>> goal_clashes_;
  std::size_t version_ = 0;  // changes applied
};

}  // namespace deconflict
