#include "detectors/near_index.hpp"

namespace deconflict {

namespace {

Vec3 between(const Point4D& a, const Point4D& b, double t) {
  if (!(b.t > a.t)) return a.p;
  const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  return a.p + u * (b.p - a.p);
}

}  // namespace

template <class F>
void NearIndex::for_each_piece(const Trajectory4D& traj, F&& f) const {
  const std::vector<Point4D>& pts = traj.points();
  if (pts.empty()) return;
  if (scenario_->presence == Presence::always) {
    f(0, slice_of(pts.front().t), pts.front().p, pts.front().p);
    f(slice_of(pts.back().t), slices_ - 1, pts.back().p, pts.back().p);
  }
  if (pts.size() == 1) f(slice_of(pts.front().t), slice_of(pts.front().t), pts.front().p, pts.front().p);
  for (std::size_t j = 0; j + 1 < pts.size(); ++j) {
    const Point4D& a = pts[j];
    const Point4D& b = pts[j + 1];
    for (int k = slice_of(a.t); k <= slice_of(b.t); ++k) {
      const Vec3 p = between(a, b, std::max(a.t, slice_begin(k)));
      const Vec3 q = between(a, b, std::min(b.t, slice_end(k)));
      f(k, k, p.cwiseMin(q), p.cwiseMax(q));
    }
  }
}

template <class F>
void NearIndex::for_each_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, F&& f) const {
  const Box& box = envelope.bounds();
  const double slack = 1e-6 + margin;
  for_each_piece(traj, [&](int k0, int k1, const Vec3& lo, const Vec3& hi) {
    const int ix0 = clamp_index((lo.x() + box.lo().x() - slack - x0_) / cell_, nx_);
    const int ix1 = clamp_index((hi.x() + box.hi().x() + slack - x0_) / cell_, nx_);
    const int iy0 = clamp_index((lo.y() + box.lo().y() - slack - y0_) / cell_, ny_);
    const int iy1 = clamp_index((hi.y() + box.hi().y() + slack - y0_) / cell_, ny_);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) f(k0, k1, ix, iy);
  });
}

NearIndex::NearIndex(const Scenario& scenario, const Solution& plan, double reach) : scenario_(&scenario) {
  const Workspace& ws = scenario.workspace;
  const auto n = static_cast<std::size_t>(scenario.size());
  double footprint = 0.0;
  double speed = 0.0;
  int moving = 0;
  for (const UavSpec& uav : scenario.uavs) {
    const Vec3& half = uav.envelope.bounds().half_size;
    footprint = std::max(footprint, 2.0 * std::max(half.x(), half.y()));
    if (uav.nominal_speed() > 0.0) {
      speed += uav.nominal_speed();
      ++moving;
    }
  }
  // A cell is about the area each UAV has, and never narrower than the
  // reach of an obstacle query, so a query looks at a few cells only.
  const double area = (ws.max.x() - ws.min.x()) * (ws.max.y() - ws.min.y());
  cell_ = std::max({std::sqrt(area / static_cast<double>(std::max<std::size_t>(n, 1))),
                    2.0 * (footprint + reach), 1e-3});
  x0_ = ws.min.x();
  y0_ = ws.min.y();
  nx_ = cells_along(ws.max.x() - x0_, cell_);
  ny_ = cells_along(ws.max.y() - y0_, cell_);
  const Horizon h = horizon_of(plan);
  if (h.end > h.begin) {
    // A slice lasts about the time to cross a cell at the mean speed.
    const double mean_speed = moving > 0 ? speed / moving : 1.0;
    h0_ = h.begin;
    slices_ = cells_along(h.end - h.begin, cell_ / std::max(mean_speed, 1e-3));
    slice_ = (h.end - h.begin) / slices_;
  }
  moved_.assign(n, 0);
  build(plan);
}

void NearIndex::build(const Solution& plan) {
  std::vector<std::pair<std::uint64_t, int>> pieces;
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i) {
    const int uav = static_cast<int>(i);
    for_each_cell(plan.trajectories[i], scenario_->uavs[i].envelope, 0.0, [&](int k0, int k1, int ix, int iy) {
      if (k0 == k1) {
        pieces.emplace_back(key(k0, ix, iy), uav);
        return;
      }
      std::vector<Hover>& cell = base_hovers_[key(0, ix, iy)];
      const Hover h{uav, k0, k1};
      if (cell.empty() || cell.back().uav != uav || cell.back().k0 != k0 || cell.back().k1 != k1) cell.push_back(h);
    });
  }
  std::sort(pieces.begin(), pieces.end());
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  base_uavs_.reserve(pieces.size());
  const std::uint64_t per_slice = static_cast<std::uint64_t>(nx_) * static_cast<std::uint64_t>(ny_);
  slice_first_.assign(static_cast<std::size_t>(slices_) + 1, 0);
  for (const auto& [k, uav] : pieces) {
    if (base_keys_.empty() || base_keys_.back() != k) {
      base_keys_.push_back(k);
      base_begin_.push_back(base_uavs_.size());
      ++slice_first_[static_cast<std::size_t>(k / per_slice) + 1];
    }
    base_uavs_.push_back(uav);
  }
  base_begin_.push_back(base_uavs_.size());
  for (std::size_t k = 1; k < slice_first_.size(); ++k) slice_first_[k] += slice_first_[k - 1];
}

void NearIndex::append_base(std::uint64_t k, int slice, std::vector<int>& out) const {
  const auto first = base_keys_.begin() + static_cast<std::ptrdiff_t>(slice_first_[static_cast<std::size_t>(slice)]);
  const auto last = base_keys_.begin() + static_cast<std::ptrdiff_t>(slice_first_[static_cast<std::size_t>(slice) + 1]);
  const auto it = std::lower_bound(first, last, k);
  if (it == last || *it != k) return;
  const auto j = static_cast<std::size_t>(it - base_keys_.begin());
  for (std::size_t e = base_begin_[j]; e < base_begin_[j + 1]; ++e)
    if (!moved_[static_cast<std::size_t>(base_uavs_[e])]) out.push_back(base_uavs_[e]);
}

void NearIndex::replace(int uav, const Trajectory4D& trajectory) {
  moved_[static_cast<std::size_t>(uav)] = 1;
  moved_layer_.put_on(*this, uav, trajectory);
}

template <class F>
void NearIndex::for_each_query_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, int slop,
                                    F&& f) const {
  for_each_cell(traj, envelope, margin, [&](int k0, int k1, int ix, int iy) {
    f(std::max(0, k0 - slop), std::min(slices_ - 1, k1 + slop), ix, iy);
  });
}

void NearIndex::near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                     std::vector<int>& out) const {
  for_each_query_cell(trajectory, envelope, margin, slop, [&](int from, int to, int ix, int iy) {
    for (int s = from; s <= to; ++s) append_base(key(s, ix, iy), s, out);
    if (!moved_layer_.empty()) moved_layer_.append(*this, from, to, ix, iy, out);
    const auto it = base_hovers_.find(key(0, ix, iy));
    if (it == base_hovers_.end()) return;
    for (const Hover& h : it->second)
      if (h.k0 <= to && from <= h.k1 && !moved_[static_cast<std::size_t>(h.uav)]) out.push_back(h.uav);
  });
}

void NearIndex::Layer::put_on(const NearIndex& layout, int uav, const Trajectory4D& trajectory) {
  erase(uav);
  Keys& keys = keys_[uav];
  const Envelope& envelope = layout.scenario_->uavs[static_cast<std::size_t>(uav)].envelope;
  layout.for_each_cell(trajectory, envelope, 0.0, [&](int k0, int k1, int ix, int iy) {
    if (k0 == k1) {
      keys.cells.push_back(layout.key(k0, ix, iy));
      return;
    }
    const std::uint64_t k = layout.key(0, ix, iy);
    std::vector<Hover>& cell = hovers_[k];
    const Hover h{uav, k0, k1};
    if (cell.empty() || cell.back().uav != uav || cell.back().k0 != k0 || cell.back().k1 != k1) cell.push_back(h);
    keys.hovers.push_back(k);
  });
  for (std::vector<std::uint64_t>* list : {&keys.cells, &keys.hovers}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  for (const std::uint64_t k : keys.cells) cells_[k].push_back(uav);
}

void NearIndex::Layer::erase(int uav) {
  const auto found = keys_.find(uav);
  if (found == keys_.end()) return;
  for (const std::uint64_t k : found->second.cells) {
    const auto it = cells_.find(k);
    std::erase(it->second, uav);
    if (it->second.empty()) cells_.erase(it);
  }
  for (const std::uint64_t k : found->second.hovers) {
    const auto it = hovers_.find(k);
    std::erase_if(it->second, [uav](const Hover& h) { return h.uav == uav; });
    if (it->second.empty()) hovers_.erase(it);
  }
  keys_.erase(found);
}

void NearIndex::Layer::append(const NearIndex& layout, int from, int to, int ix, int iy,
                              std::vector<int>& out) const {
  if (!cells_.empty())
    for (int s = from; s <= to; ++s) {
      const auto it = cells_.find(layout.key(s, ix, iy));
      if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
  if (hovers_.empty()) return;
  const auto it = hovers_.find(layout.key(0, ix, iy));
  if (it == hovers_.end()) return;
  for (const Hover& h : it->second)
    if (h.k0 <= to && from <= h.k1) out.push_back(h.uav);
}

void NearIndex::Layer::near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                            std::vector<int>& out) const {
  if (empty()) return;
  layout_->for_each_query_cell(trajectory, envelope, margin, slop,
                               [&](int from, int to, int ix, int iy) { append(*layout_, from, to, ix, iy, out); });
}

}  // namespace deconflict
