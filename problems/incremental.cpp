#include "problems/incremental.hpp"

#include "detectors/exact.hpp"

#include <algorithm>

namespace deconflict {

bool IncrementalEvaluator::supports(const Problem& problem) {
  return dynamic_cast<const ExactDetector*>(&problem.detector()) != nullptr;
}

IncrementalEvaluator::IncrementalEvaluator(const Problem& problem, Solution plan)
    : problem_(&problem), index_(problem.scenario(), std::move(plan)) {
  own_.reserve(index_.plan().trajectories.size());
  for (std::size_t i = 0; i < index_.plan().trajectories.size(); ++i)
    own_.push_back(own(static_cast<int>(i), index_.plan().trajectories[i]));
  sum_up();
}

IncrementalEvaluator::Own IncrementalEvaluator::own(int uav, const Trajectory4D& trajectory) const {
  const auto u = static_cast<std::size_t>(uav);
  return Own{trajectory_cost(problem_->scenario(), u, trajectory),
             trajectory_violations(problem_->scenario(), u, trajectory)};
}

void IncrementalEvaluator::sum_up() {
  total_ = CostBreakdown{};
  violating_.clear();
  for (std::size_t i = 0; i < own_.size(); ++i) {
    total_.length += own_[i].cost.length;
    total_.speed += own_[i].cost.speed;
    total_.eta += own_[i].cost.eta;
    if (own_[i].violations.any()) violating_.push_back(static_cast<int>(i));
  }
  evaluation_ = evaluate({});
}

Evaluation IncrementalEvaluator::evaluate(std::span<const TrajectoryChange> changes) const {
  CostBreakdown c = total_;
  Violations v;
  const auto changed = [&](int i) {
    return std::any_of(changes.begin(), changes.end(), [i](const TrajectoryChange& ch) { return ch.uav == i; });
  };
  // Violations are summed over the few UAVs that have one, so that a plan
  // without any gets exact zeros.
  for (const int i : violating_)
    if (!changed(i)) add_violations(v, own_[static_cast<std::size_t>(i)].violations);
  for (const TrajectoryChange& ch : changes) {
    const Own& before = own_[static_cast<std::size_t>(ch.uav)];
    const Own after = own(ch.uav, *ch.trajectory);
    c.length += after.cost.length - before.cost.length;
    c.speed += after.cost.speed - before.cost.speed;
    c.eta += after.cost.eta - before.cost.eta;
    add_violations(v, after.violations);
  }
  // As Problem::evaluate: a malformed plan has no geometry to check.
  if (v.malformed == 0.0) v.conflict_severity = conflict_severity(index_.conflicts_with(changes));
  c.collision = collision_penalty(v);
  Evaluation e;
  e.breakdown = c;
  e.cost = c.total();
  e.feasible = c.collision == 0.0;
  return e;
}

void IncrementalEvaluator::apply(std::span<const TrajectoryChange> changes) {
  for (const TrajectoryChange& ch : changes) own_[static_cast<std::size_t>(ch.uav)] = own(ch.uav, *ch.trajectory);
  index_.apply(changes);
  sum_up();
}

}  // namespace deconflict
