#include "detectors/plan_overlay.hpp"

#include <algorithm>
#include <stdexcept>

namespace deconflict {

namespace {

std::vector<Vec3> velocities_of(const Trajectory4D& traj) {
  std::vector<Vec3> out;
  const std::vector<Point4D>& p = traj.points();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) out.push_back(detail::segment_velocity(p[j], p[j + 1]));
  return out;
}

}  // namespace

PlanOverlay::PlanOverlay(const PlanIndex& index, std::vector<int> free)
    : index_(&index), free_(std::move(free)), placed_(index.near_index()) {
  std::sort(free_.begin(), free_.end());
  free_.erase(std::unique(free_.begin(), free_.end()), free_.end());
  own_.resize(free_.size());
}

std::optional<std::size_t> PlanOverlay::slot(int uav) const {
  const auto it = std::lower_bound(free_.begin(), free_.end(), uav);
  if (it == free_.end() || *it != uav) return std::nullopt;
  return static_cast<std::size_t>(it - free_.begin());
}

bool PlanOverlay::is_placed(int uav) const {
  const std::optional<std::size_t> s = slot(uav);
  return s && own_[*s].has_value();
}

const Trajectory4D& PlanOverlay::trajectory(int uav) const {
  const std::optional<std::size_t> s = slot(uav);
  if (s && own_[*s]) return own_[*s]->trajectory;
  return index_->plan().trajectories[static_cast<std::size_t>(uav)];
}

void PlanOverlay::place(int uav, const Trajectory4D& trajectory) {
  const std::optional<std::size_t> s = slot(uav);
  if (!s) throw std::invalid_argument("PlanOverlay: only a free UAV is placed");
  const Envelope& e = *index_->swept_flight(uav).flight.envelope;
  Own own{trajectory, velocities_of(trajectory),
          trajectory.empty() || e.empty() ? detail::Aabb{} : detail::swept_bounds(trajectory, e)};
  own_[*s] = std::move(own);
  placed_.put(uav, trajectory);
}

void PlanOverlay::lift(int uav) {
  const std::optional<std::size_t> s = slot(uav);
  if (!s || !own_[*s]) return;
  own_[*s].reset();
  placed_.erase(uav);
}

void PlanOverlay::lift_all() {
  for (const int uav : free_) lift(uav);
}

detail::SweptFlight PlanOverlay::seen_flight(int uav) const {
  const std::optional<std::size_t> s = slot(uav);
  if (!s || !own_[*s]) return index_->swept_flight(uav);
  const Own& own = *own_[*s];
  detail::SweptFlight f = index_->swept_flight(uav);
  f.flight.trajectory = &own.trajectory;
  f.flight.velocity = own.velocity.data();
  f.swept = own.swept;
  return f;
}

detail::SweptFlight PlanOverlay::flight_of(int uav, const Trajectory4D& trajectory,
                                           const std::vector<Vec3>& velocity) const {
  detail::SweptFlight f = index_->swept_flight(uav);
  const Envelope& e = *f.flight.envelope;
  f.flight.trajectory = &trajectory;
  f.flight.velocity = velocity.data();
  f.swept = trajectory.empty() || e.empty() ? detail::Aabb{} : detail::swept_bounds(trajectory, e);
  return f;
}

std::vector<int> PlanOverlay::seen_near(int uav, const Trajectory4D& trajectory) const {
  const Envelope& e = *index_->swept_flight(uav).flight.envelope;
  std::vector<int> near;
  if (trajectory.empty() || e.empty()) return near;
  index_->near_index().near(trajectory, e, 0.0, 0, near);
  // The index has the free UAVs where its plan has them: not seen.
  std::erase_if(near, [&](int j) { return is_free(j); });
  placed_.near(trajectory, e, 0.0, 0, near);
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  std::erase(near, uav);
  return near;
}

std::vector<int> PlanOverlay::blockers(int uav, const Trajectory4D& trajectory, std::span<const int> skip,
                                       std::size_t limit) const {
  std::vector<int> out;
  const std::vector<Vec3> velocity = velocities_of(trajectory);
  const detail::SweptFlight mine = flight_of(uav, trajectory, velocity);
  const Presence presence = index_->scenario().presence;
  for (const int j : seen_near(uav, trajectory)) {
    if (std::find(skip.begin(), skip.end(), j) != skip.end()) continue;
    if (!detail::own_pair_conflicts(seen_flight(j), mine, presence)) continue;
    out.push_back(j);
    if (out.size() > limit) break;
  }
  return out;
}

std::vector<Conflict> PlanOverlay::conflicts(int uav, const Trajectory4D& trajectory) const {
  std::vector<Conflict> out;
  const std::vector<Vec3> velocity = velocities_of(trajectory);
  const detail::SweptFlight mine = flight_of(uav, trajectory, velocity);
  const Presence presence = index_->scenario().presence;
  for (const int j : seen_near(uav, trajectory)) detail::own_pair_report(seen_flight(j), mine, presence, out);
  return out;
}

bool PlanOverlay::conflicts_with(int other, int uav, const Trajectory4D& trajectory) const {
  const std::vector<Vec3> velocity = velocities_of(trajectory);
  return detail::own_pair_conflicts(seen_flight(other), flight_of(uav, trajectory, velocity),
                                    index_->scenario().presence);
}

}  // namespace deconflict
