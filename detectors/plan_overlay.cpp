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
  seen_cells_.clear();
}

void PlanOverlay::lift(int uav) {
  const std::optional<std::size_t> s = slot(uav);
  if (!s || !own_[*s]) return;
  own_[*s].reset();
  placed_.erase(uav);
  seen_cells_.clear();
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

void PlanOverlay::SeenCells::clear() {
  cells_ = 0;
  uavs_.clear();
  if (++stamp_ != 0) return;
  // Stamps wrapped round: no slot may keep an old one that matches.
  std::fill(slots_.begin(), slots_.end(), Slot{});
  stamp_ = 1;
}

void PlanOverlay::SeenCells::grow() {
  std::vector<Slot> old = std::move(slots_);
  slots_.assign(std::max<std::size_t>(64, 2 * old.size()), Slot{});
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& slot : old) {
    if (slot.stamp != stamp_) continue;
    std::size_t i = home(slot.key, mask);
    while (slots_[i].stamp == stamp_) i = (i + 1) & mask;
    slots_[i] = slot;
  }
}

template <class Fill>
void PlanOverlay::SeenCells::append(std::uint64_t key, std::vector<int>& out, Fill&& fill) {
  if (4 * (cells_ + 1) > 3 * slots_.size()) grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = home(key, mask);
  for (; slots_[i].stamp == stamp_; i = (i + 1) & mask)
    if (slots_[i].key == key) {
      const auto first = uavs_.begin() + static_cast<std::ptrdiff_t>(slots_[i].begin);
      out.insert(out.end(), first, first + slots_[i].count);
      return;
    }
  const std::size_t begin = out.size();
  fill(out);
  slots_[i] = Slot{key, stamp_, static_cast<std::uint32_t>(out.size() - begin), uavs_.size()};
  uavs_.insert(uavs_.end(), out.begin() + static_cast<std::ptrdiff_t>(begin), out.end());
  ++cells_;
}

void PlanOverlay::seen_in(const NearIndex::QueryCell& cell, std::vector<int>& out) const {
  const std::size_t begin = out.size();
  index_->near_index().append_cell(cell, out);
  // The index has the free UAVs where its plan has them: not seen.
  out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(begin), out.end(),
                           [&](int j) { return is_free(j); }),
            out.end());
  placed_.append_cell(cell, out);
}

std::vector<int> PlanOverlay::seen_near(int uav, const Trajectory4D& trajectory) const {
  const Envelope& e = *index_->swept_flight(uav).flight.envelope;
  std::vector<int> near;
  if (trajectory.empty() || e.empty()) return near;
  query_.clear();
  index_->near_index().query_cells(trajectory, e, 0.0, 0, query_);
  for (const NearIndex::QueryCell& cell : query_) {
    if (cell.from != cell.to) {
      seen_in(cell, near);  // a hover over many slices: looked up alone
      continue;
    }
    seen_cells_.append(cell.key, near, [&](std::vector<int>& out) { seen_in(cell, out); });
  }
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
