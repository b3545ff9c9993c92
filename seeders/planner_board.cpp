#include "seeders/planner_board.hpp"

#include <algorithm>
#include <limits>

namespace deconflict::planner {

Board::Board(const Scenario& scenario, Solution base, std::vector<int> seen)
    : scenario_(&scenario), fixed_arrival_(-std::numeric_limits<double>::infinity()), plan_(std::move(base)),
      seen_(std::move(seen)), seen_flag_(static_cast<std::size_t>(scenario.size()), 0) {
  for (const int j : seen_) {
    seen_flag_[static_cast<std::size_t>(j)] = 1;
    fixed_arrival_ = std::max(fixed_arrival_, plan_.trajectories[static_cast<std::size_t>(j)].end_time());
  }
}

Board::Board(const PlanIndex& index, std::vector<int> free)
    : scenario_(&index.scenario()), fixed_arrival_(index.latest_end_without(free)),
      overlay_(std::in_place, index, std::move(free)) {}

const Trajectory4D& Board::at(int i) const {
  if (overlay_) return overlay_->trajectory(i);
  return plan_.trajectories[static_cast<std::size_t>(i)];
}

bool Board::is_seen(int i) const {
  if (overlay_) return !overlay_->is_free(i) || overlay_->is_placed(i);
  return seen_flag_[static_cast<std::size_t>(i)] != 0;
}

void Board::place(int i, const Trajectory4D& t) {
  if (overlay_) {
    overlay_->place(i, t);
    return;
  }
  plan_.trajectories[static_cast<std::size_t>(i)] = t;
  if (seen_flag_[static_cast<std::size_t>(i)]) return;
  seen_flag_[static_cast<std::size_t>(i)] = 1;
  seen_.push_back(i);
}

void Board::lift(int i) {
  if (overlay_) {
    overlay_->lift(i);
    return;
  }
  if (!seen_flag_[static_cast<std::size_t>(i)]) return;
  seen_flag_[static_cast<std::size_t>(i)] = 0;
  seen_.erase(std::find(seen_.begin(), seen_.end(), i));
}

PairwiseChecker Board::checker(const Detector& detector, int i, long long* tally) const {
  if (overlay_) {
    PairwiseChecker checker(*scenario_, detector, i, &*overlay_);
    checker.tally_into(tally);
    return checker;
  }
  PairwiseChecker checker(*scenario_, detector, i);
  checker.tally_into(tally);
  for (const int j : seen_)
    if (j != i) checker.add_other(j, plan_.trajectories[static_cast<std::size_t>(j)]);
  return checker;
}

PairwiseChecker Board::checker_by_index(const Detector& detector, int i, long long* tally) const {
  if (overlay_) return checker(detector, i, tally);
  PairwiseChecker checker(*scenario_, detector, i);
  checker.tally_into(tally);
  for (int j = 0; j < scenario_->size(); ++j)
    if (j != i && seen_flag_[static_cast<std::size_t>(j)]) checker.add_other(j, plan_.trajectories[static_cast<std::size_t>(j)]);
  return checker;
}

void Board::meeting_times(const Detector& detector, int i, const Trajectory4D& trajectory, double& first,
                          double& last) const {
  if (overlay_) {
    for (const Conflict& c : overlay_->conflicts(i, trajectory)) {
      first = std::min(first, c.t_begin);
      last = std::max(last, c.t_end);
    }
    return;
  }
  std::vector<int> members;
  for (const int j : seen_)
    if (j != i) members.push_back(j);
  members.push_back(i);
  const Scenario sub = sub_scenario(*scenario_, members);
  Solution flown;
  for (std::size_t k = 0; k + 1 < members.size(); ++k)
    flown.trajectories.push_back(plan_.trajectories[static_cast<std::size_t>(members[k])]);
  flown.trajectories.push_back(trajectory);
  std::vector<char> active(members.size(), 0);
  active.back() = 1;
  for (const Conflict& c : detector.report_active(sub, flown, active)) {
    first = std::min(first, c.t_begin);
    last = std::max(last, c.t_end);
  }
}

double Board::latest_arrival_but(int i) const {
  double latest = -std::numeric_limits<double>::infinity();
  if (overlay_) {
    latest = fixed_arrival_;
    for (const int j : overlay_->free())
      if (j != i) latest = std::max(latest, overlay_->trajectory(j).end_time());
    return latest;
  }
  for (int j = 0; j < scenario_->size(); ++j)
    if (j != i) latest = std::max(latest, plan_.trajectories[static_cast<std::size_t>(j)].end_time());
  return latest;
}

Solution Board::whole() const {
  if (!overlay_) return plan_;
  Solution out = overlay_->index().plan();
  for (const int i : overlay_->free())
    if (overlay_->is_placed(i)) out.trajectories[static_cast<std::size_t>(i)] = overlay_->trajectory(i);
  return out;
}

}  // namespace deconflict::planner
