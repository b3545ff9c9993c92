// The whole plan of a resolution by parts: its costs and lateness by UAV,
// and what lies near a part in it (solver/whole_plan.hpp).
#include "solver/whole_plan.hpp"

#include "core/cost.hpp"
#include "solver/uav_sets.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <utility>

namespace deconflict::decompose_detail {

namespace {

// A UAV whose current trajectory comes this close (m, horizontally) to a
// part's, in the same time slice or the next one either side, is one of its
// obstacles: room for the detours and delays a seed or an optimizer makes.
// Anything beyond is caught when the plan is checked against the whole.
constexpr double kObstacleMargin = 3.0;
constexpr int kObstacleSlop = 1;

}  // namespace

WholePlan::WholePlan(const Scenario& scenario) : sc_(scenario), plan_(nominal_plan(sc_)) {
  terms_.resize(static_cast<std::size_t>(sc_.size()));
  late_.assign(static_cast<std::size_t>(sc_.size()), 0);  // the nominal plan is on time
  for (int i = 0; i < sc_.size(); ++i)
    terms_[static_cast<std::size_t>(i)] = own_cost(i, plan_.trajectories[static_cast<std::size_t>(i)]);
  nominal_conflicts_ = exact_.report(sc_, plan_);
}

double WholePlan::own_cost(int i, const Trajectory4D& traj) const {
  const UavSpec& uav = sc_.uavs[static_cast<std::size_t>(i)];
  return trajectory_length(traj) + sc_.cost.k * speed_change_squared(uav, traj) +
         sc_.cost.eta_weight * std::abs(traj.end_time() - uav.eta);
}

double WholePlan::own_costs() const { return std::accumulate(terms_.begin(), terms_.end(), 0.0); }

std::vector<Conflict> WholePlan::conflicts() const {
  return nominal() ? nominal_conflicts_ : exact_.report(sc_, plan_);
}

double WholePlan::severity() const {
  return nominal() ? conflict_severity(nominal_conflicts_) : exact_.severity(sc_, plan_);
}

void WholePlan::index_plan() { plan_index_.emplace(sc_, plan_, conflicts()); }

// The plan index's grid when there is one, so that the whole plan is
// indexed once; otherwise a grid of its own, built at its first use from the
// whole plan as it is then (parts of a wave may ask at once) and kept in
// step with it from then on: a run whose parts all fail alone never builds
// it.
const NearIndex& WholePlan::index() const {
  if (plan_index_) return plan_index_->near_index();
  std::call_once(index_built_, [this] { index_.emplace(sc_, plan_, kObstacleMargin); });
  return *index_;
}

std::vector<int> WholePlan::obstacles_of(const std::vector<int>& members, const std::vector<int>& extra) const {
  std::vector<int> near = extra;
  for (const int i : members)
    index().near(plan_.trajectories[static_cast<std::size_t>(i)], sc_.uavs[static_cast<std::size_t>(i)].envelope,
                 kObstacleMargin, kObstacleSlop, near);
  near = sorted_unique(std::move(near));
  near.erase(std::remove_if(near.begin(), near.end(), [&](int j) { return contains(members, j); }), near.end());
  return near;
}

std::vector<int> WholePlan::near_plan(const std::vector<int>& members, const OwnPlan& plan) const {
  std::vector<int> near;
  for (std::size_t k = 0; k < plan.size(); ++k)
    index().near(plan[k], sc_.uavs[static_cast<std::size_t>(members[k])].envelope, kObstacleMargin, kObstacleSlop,
                 near);
  return sorted_unique(std::move(near));
}

std::vector<Conflict> WholePlan::misfits(const std::vector<int>& members, const OwnPlan& plan,
                                         std::optional<PlanIndex::Judged>* judged) const {
  if (plan_index_) return misfits_by_plan_index(members, plan, judged);
  std::vector<int> others;
  for (std::size_t k = 0; k < plan.size(); ++k)
    index().near(plan[k], sc_.uavs[static_cast<std::size_t>(members[k])].envelope, 0.0, 0, others);
  others = sorted_unique(std::move(others));
  others.erase(std::remove_if(others.begin(), others.end(), [&](int j) { return contains(members, j); }),
               others.end());
  Scenario local;
  local.name = sc_.name;
  local.presence = sc_.presence;
  local.workspace = sc_.workspace;
  Solution flown;
  std::vector<int> global;
  for (std::size_t k = 0; k < members.size(); ++k) {
    local.uavs.push_back(sc_.uavs[static_cast<std::size_t>(members[k])]);
    flown.trajectories.push_back(plan[k]);
    global.push_back(members[k]);
  }
  for (const int j : others) {
    local.uavs.push_back(sc_.uavs[static_cast<std::size_t>(j)]);
    flown.trajectories.push_back(plan_.trajectories[static_cast<std::size_t>(j)]);
    global.push_back(j);
  }
  std::vector<char> mine(local.uavs.size(), 0);
  std::fill(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(members.size()), 1);
  std::vector<Conflict> found = exact_.report_active(local, flown, mine);
  const auto own = [&](int k) { return static_cast<std::size_t>(k) < members.size(); };
  found.erase(std::remove_if(found.begin(), found.end(), [&](const Conflict& c) { return own(c.a) && own(c.b); }),
              found.end());
  for (Conflict& c : found) {
    c.a = global[static_cast<std::size_t>(c.a)];
    c.b = global[static_cast<std::size_t>(c.b)];
    if (c.a > c.b) std::swap(c.a, c.b);
  }
  return found;
}

namespace {

// The members flying `plan`, as a change of the plan index's plan.
std::vector<TrajectoryChange> changes_of(const std::vector<int>& members, const OwnPlan& plan) {
  std::vector<TrajectoryChange> changes;
  for (std::size_t k = 0; k < plan.size(); ++k) changes.push_back(TrajectoryChange{members[k], &plan[k]});
  return changes;
}

}  // namespace

// misfits() as the plan index gives them: its conflicts of the changed plan
// that a member takes part in, without those among members.
std::vector<Conflict> WholePlan::misfits_by_plan_index(const std::vector<int>& members, const OwnPlan& plan,
                                                       std::optional<PlanIndex::Judged>* judged) const {
  PlanIndex::Judged judgement = plan_index_->judge(changes_of(members, plan));
  std::vector<Conflict> found = judgement.changed_conflicts();
  if (judged != nullptr) *judged = std::move(judgement);
  found.erase(std::remove_if(found.begin(), found.end(),
                             [&](const Conflict& c) { return contains(members, c.a) && contains(members, c.b); }),
              found.end());
  return found;
}

std::vector<Conflict> WholePlan::accept(const std::vector<int>& members, const OwnPlan& plan,
                                        std::optional<PlanIndex::Judged> judged) {
  std::vector<Conflict> met;
  if (plan_index_) {
    const std::vector<TrajectoryChange> changes = changes_of(members, plan);
    met = judged ? plan_index_->apply(changes, std::move(*judged)) : plan_index_->apply(changes);
  }
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const int i = members[k];
    plan_.trajectories[static_cast<std::size_t>(i)] = plan[k];
    ++changes_;
    if (index_) index_->replace(i, plan[k]);
    terms_[static_cast<std::size_t>(i)] = own_cost(i, plan[k]);
    const char late = std::abs(plan[k].end_time() - sc_.uavs[static_cast<std::size_t>(i)].eta) > kOnTimeTolerance;
    late_count_ += late - late_[static_cast<std::size_t>(i)];
    late_[static_cast<std::size_t>(i)] = late;
  }
  return met;
}

}  // namespace deconflict::decompose_detail
