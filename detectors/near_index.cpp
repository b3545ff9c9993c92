#include "detectors/near_index.hpp"

#include <stdexcept>

namespace deconflict {

namespace {

// A window of the layout's build holds about a sixteenth of the pieces, and
// at most 2^22 (one word each) unless one slice has more.
constexpr std::size_t kBuildWindows = 16;
constexpr std::size_t kBuildWindowMost = std::size_t{1} << 22;

Vec3 between(const Point4D& a, const Point4D& b, double t) {
  if (!(b.t > a.t)) return a.p;
  const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  return a.p + u * (b.p - a.p);
}

}  // namespace

template <class F>
void NearIndex::for_each_piece(const Trajectory4D& traj, F&& f, int first, int last) const {
  const std::vector<Point4D>& pts = traj.points();
  if (pts.empty()) return;
  const auto piece = [&](int k0, int k1, const Vec3& lo, const Vec3& hi) {
    if (k0 <= last && first <= k1) f(k0, k1, lo, hi);
  };
  if (scenario_->presence == Presence::always) {
    piece(0, slice_of(pts.front().t), pts.front().p, pts.front().p);
    piece(slice_of(pts.back().t), slices_ - 1, pts.back().p, pts.back().p);
  }
  if (pts.size() == 1) piece(slice_of(pts.front().t), slice_of(pts.front().t), pts.front().p, pts.front().p);
  for (std::size_t j = 0; j + 1 < pts.size(); ++j) {
    const Point4D& a = pts[j];
    const Point4D& b = pts[j + 1];
    const int k1 = std::min(slice_of(b.t), last);
    for (int k = std::max(slice_of(a.t), first); k <= k1; ++k) {
      const Vec3 p = between(a, b, std::max(a.t, slice_begin(k)));
      const Vec3 q = between(a, b, std::min(b.t, slice_end(k)));
      f(k, k, p.cwiseMin(q), p.cwiseMax(q));
    }
  }
}

template <class F>
void NearIndex::for_each_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, F&& f, int first,
                              int last) const {
  const Box& box = envelope.bounds();
  const double slack = 1e-6 + margin;
  for_each_piece(
      traj,
      [&](int k0, int k1, const Vec3& lo, const Vec3& hi) {
        const int ix0 = clamp_index((lo.x() + box.lo().x() - slack - x0_) / cell_, nx_);
        const int ix1 = clamp_index((hi.x() + box.hi().x() + slack - x0_) / cell_, nx_);
        const int iy0 = clamp_index((lo.y() + box.lo().y() - slack - y0_) / cell_, ny_);
        const int iy1 = clamp_index((hi.y() + box.hi().y() + slack - y0_) / cell_, ny_);
        for (int iy = iy0; iy <= iy1; ++iy)
          for (int ix = ix0; ix <= ix1; ++ix) f(k0, k1, ix, iy);
      },
      first, last);
}

NearIndex::NearIndex(const Scenario& scenario, const Solution& plan, double reach) : scenario_(&scenario) {
  const Workspace& ws = scenario.workspace;
  const auto n = static_cast<std::size_t>(scenario.size());
  if (n >= std::size_t{1} << CellTable::kUavBits) throw std::invalid_argument("NearIndex: too many UAVs");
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
  // First the hovers, and how many pieces each slice has (at most: a UAV's
  // piece may come twice where two segments meet).
  std::vector<std::size_t> count(static_cast<std::size_t>(slices_), 0);
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i) {
    const int uav = static_cast<int>(i);
    for_each_cell(plan.trajectories[i], scenario_->uavs[i].envelope, 0.0, [&](int k0, int k1, int ix, int iy) {
      if (k0 == k1) {
        ++count[static_cast<std::size_t>(k0)];
        return;
      }
      std::vector<Hover>& cell = base_hovers_[key(0, ix, iy)];
      const Hover h{uav, k0, k1};
      if (cell.empty() || cell.back().uav != uav || cell.back().k0 != k0 || cell.back().k1 != k1) cell.push_back(h);
    });
  }
  std::size_t total = 0;
  for (const std::size_t c : count) total += c;
  base_.reserve(total);
  const std::size_t most = std::clamp<std::size_t>(total / kBuildWindows, 1, kBuildWindowMost);
  // Then the pieces, a window of slices at a time.
  row_first_.assign(static_cast<std::size_t>(slices_) * static_cast<std::size_t>(ny_) + 1, 0);
  std::vector<std::uint64_t> window;
  for (int first = 0; first < slices_;) {
    int last = first;
    std::size_t pieces = count[static_cast<std::size_t>(first)];
    while (last + 1 < slices_ && pieces + count[static_cast<std::size_t>(last) + 1] <= most)
      pieces += count[static_cast<std::size_t>(++last)];
    window.clear();
    window.reserve(pieces);
    for (std::size_t i = 0; i < plan.trajectories.size(); ++i)
      for_each_cell(
          plan.trajectories[i], scenario_->uavs[i].envelope, 0.0,
          [&](int k0, int k1, int ix, int iy) {
            if (k0 == k1) window.push_back(CellTable::pack(key(k0, ix, iy), static_cast<int>(i)));
          },
          first, last);
    std::sort(window.begin(), window.end());
    window.erase(std::unique(window.begin(), window.end()), window.end());
    for (const std::uint64_t piece : window)
      ++row_first_[static_cast<std::size_t>(CellTable::key_of(piece) / static_cast<std::uint64_t>(nx_)) + 1];
    base_.insert(base_.end(), window.begin(), window.end());
    first = last + 1;
  }
  for (std::size_t r = 1; r < row_first_.size(); ++r) row_first_[r] += row_first_[r - 1];
}

void NearIndex::append_base(int slice, int ix, int iy, std::vector<int>& out) const {
  const std::size_t row = static_cast<std::size_t>(slice) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(iy);
  const std::uint64_t k = key(slice, ix, iy);
  const auto last = base_.begin() + static_cast<std::ptrdiff_t>(row_first_[row + 1]);
  auto it = std::lower_bound(base_.begin() + static_cast<std::ptrdiff_t>(row_first_[row]), last, CellTable::pack(k, 0));
  for (; it != last && CellTable::key_of(*it) == k; ++it) {
    const int uav = CellTable::uav_of(*it);
    if (!moved_[static_cast<std::size_t>(uav)]) out.push_back(uav);
  }
}

void NearIndex::replace(int uav, const Trajectory4D& trajectory) {
  moved_[static_cast<std::size_t>(uav)] = 1;
  moved_layer_.put_on(*this, uav, trajectory);
}

void NearIndex::rebuild(const Solution& plan) {
  // The old layout goes first: the new one is built in its place.
  std::vector<std::uint64_t>().swap(base_);
  base_hovers_.clear();
  moved_layer_ = Layer();
  moved_.assign(moved_.size(), 0);
  build(plan);
}

template <class F>
void NearIndex::for_each_query_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, int slop,
                                    F&& f) const {
  for_each_cell(traj, envelope, margin, [&](int k0, int k1, int ix, int iy) {
    const int from = std::max(0, k0 - slop);
    f(QueryCell{from, std::min(slices_ - 1, k1 + slop), ix, iy, key(from, ix, iy)});
  });
}

void NearIndex::query_cells(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                            std::vector<QueryCell>& out) const {
  for_each_query_cell(trajectory, envelope, margin, slop, [&](const QueryCell& c) { out.push_back(c); });
}

void NearIndex::append_cell(const QueryCell& c, std::vector<int>& out) const {
  for (int s = c.from; s <= c.to; ++s) append_base(s, c.ix, c.iy, out);
  if (!moved_layer_.empty()) moved_layer_.append(*this, c, out);
  const auto it = base_hovers_.find(key(0, c.ix, c.iy));
  if (it == base_hovers_.end()) return;
  for (const Hover& h : it->second)
    if (h.k0 <= c.to && c.from <= h.k1 && !moved_[static_cast<std::size_t>(h.uav)]) out.push_back(h.uav);
}

void NearIndex::near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                     std::vector<int>& out) const {
  for_each_query_cell(trajectory, envelope, margin, slop, [&](const QueryCell& c) { append_cell(c, out); });
}

void NearIndex::Layer::put_on(const NearIndex& layout, int uav, const Trajectory4D& trajectory) {
  erase_on(layout, uav);
  const Envelope& envelope = layout.scenario_->uavs[static_cast<std::size_t>(uav)].envelope;
  layout.for_each_cell(trajectory, envelope, 0.0, [&](int k0, int k1, int ix, int iy) {
    if (k0 == k1) {
      cells_.insert(layout.key(k0, ix, iy), uav);
      return;
    }
    std::vector<Hover>& cell = hovers_[layout.key(0, ix, iy)];
    const Hover h{uav, k0, k1};
    if (cell.empty() || cell.back().uav != uav || cell.back().k0 != k0 || cell.back().k1 != k1) cell.push_back(h);
  });
  flown_.emplace(uav, trajectory);
}

void NearIndex::Layer::erase_on(const NearIndex& layout, int uav) {
  const auto found = flown_.find(uav);
  if (found == flown_.end()) return;
  const Envelope& envelope = layout.scenario_->uavs[static_cast<std::size_t>(uav)].envelope;
  layout.for_each_cell(found->second, envelope, 0.0, [&](int k0, int k1, int ix, int iy) {
    if (k0 == k1) {
      cells_.erase(layout.key(k0, ix, iy), uav);
      return;
    }
    const auto it = hovers_.find(layout.key(0, ix, iy));
    if (it == hovers_.end()) return;
    std::erase_if(it->second, [uav](const Hover& h) { return h.uav == uav; });
    if (it->second.empty()) hovers_.erase(it);
  });
  flown_.erase(found);
}

void NearIndex::Layer::append(const NearIndex& layout, const QueryCell& c, std::vector<int>& out) const {
  if (!cells_.empty())
    for (int s = c.from; s <= c.to; ++s) cells_.append(layout.key(s, c.ix, c.iy), out);
  if (hovers_.empty()) return;
  const auto it = hovers_.find(layout.key(0, c.ix, c.iy));
  if (it == hovers_.end()) return;
  for (const Hover& h : it->second)
    if (h.k0 <= c.to && c.from <= h.k1) out.push_back(h.uav);
}

void NearIndex::Layer::near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                            std::vector<int>& out) const {
  if (empty()) return;
  layout_->for_each_query_cell(trajectory, envelope, margin, slop,
                               [&](const QueryCell& c) { append(*layout_, c, out); });
}

}  // namespace deconflict
