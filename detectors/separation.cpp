#include "detectors/separation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include "detectors/motion.hpp"

namespace deconflict {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where a UAV's envelope is at each instant: its position, or NaN where it is
// absent under Presence::in_flight.
std::vector<Vec3> positions_over(const Trajectory4D& traj, Presence presence, const Horizon& horizon,
                                 const std::vector<double>& times) {
  const detail::TimeSpan span = detail::presence_span(traj, presence, horizon);
  std::vector<Vec3> out;
  out.reserve(times.size());
  for (const double t : times)
    out.push_back(t < span.begin || t > span.end ? Vec3::Constant(kNaN) : traj.position_at(t));
  return out;
}

// Integer cells of a uniform grid, packed into one key; coordinates are
// bounded (core/limits.hpp), and the cell is never smaller than the data's
// span over 2^19, so each index fits in 21 bits.
class CellGrid {
 public:
  explicit CellGrid(double cell) : inverse_(1.0 / cell) {}

  std::int64_t cell_of(double x) const { return static_cast<std::int64_t>(std::floor(x * inverse_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t kOffset = std::int64_t{1} << 20;
    return (static_cast<std::uint64_t>(x + kOffset) << 42) | (static_cast<std::uint64_t>(y + kOffset) << 21) |
           static_cast<std::uint64_t>(z + kOffset);
  }

 private:
  double inverse_;
};

std::uint64_t pair_key(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

}  // namespace

double envelope_margin(const Vec3& pa, const Envelope& a, const Vec3& pb, const Envelope& b) {
  double least = std::numeric_limits<double>::infinity();
  for (const Box& x : a.boxes())
    for (const Box& y : b.boxes()) {
      const Vec3 gap = ((pa + x.center) - (pb + y.center)).cwiseAbs() - (x.half_size + y.half_size);
      least = std::min(least, gap.maxCoeff());
    }
  return least;
}

MarginSeries margin_series(const Scenario& scenario, const Solution& solution, const std::vector<double>& times,
                           double reach, std::size_t keep) {
  const int n = static_cast<int>(detail::checked_count(scenario, solution));
  const Horizon horizon = horizon_of(solution);
  std::vector<std::vector<Vec3>> where(n);
  std::vector<int> checked;
  double largest_half = 0.0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (int i = 0; i < n; ++i) {
    if (!detail::checkable(scenario, solution, i)) continue;
    checked.push_back(i);
    where[i] = positions_over(solution.trajectories[i], scenario.presence, horizon, times);
    largest_half = std::max(largest_half, scenario.uavs[i].envelope.bounds().half_size.maxCoeff());
    for (const Point4D& q : solution.trajectories[i].points()) {
      lo = lo.cwiseMin(q.p);
      hi = hi.cwiseMax(q.p);
    }
  }
  const double span = checked.empty() ? 1.0 : (hi - lo).maxCoeff() + 4.0 * largest_half;
  // Bounding boxes less than `reach` apart on every axis have centres less
  // than a cell apart on every axis: they sit in neighbouring cells.
  const CellGrid grid(std::max({2.0 * largest_half + reach, span / (1 << 19), 1e-9}));

  MarginSeries out;
  out.times = times;
  out.worst.assign(times.size(), reach);
  out.worst_a.assign(times.size(), -1);
  out.worst_b.assign(times.size(), -1);
  std::unordered_map<std::uint64_t, double> least;
  std::vector<std::pair<std::uint64_t, int>> cells;
  for (std::size_t s = 0; s < times.size(); ++s) {
    cells.clear();
    for (const int i : checked) {
      const Vec3 c = where[i][s] + scenario.uavs[i].envelope.bounds().center;
      if (!c.allFinite()) continue;
      cells.emplace_back(CellGrid::key(grid.cell_of(c.x()), grid.cell_of(c.y()), grid.cell_of(c.z())), i);
    }
    std::sort(cells.begin(), cells.end());
    for (const auto& [unused, i] : cells) {
      const Vec3 c = where[i][s] + scenario.uavs[i].envelope.bounds().center;
      const std::int64_t cx = grid.cell_of(c.x()), cy = grid.cell_of(c.y()), cz = grid.cell_of(c.z());
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const std::uint64_t k = CellGrid::key(cx + dx, cy + dy, cz + dz);
            auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, 0));
            for (; it != cells.end() && it->first == k; ++it) {
              const int j = it->second;
              if (j <= i) continue;
              const double m = envelope_margin(where[i][s], scenario.uavs[i].envelope, where[j][s],
                                               scenario.uavs[j].envelope);
              if (!(m < reach)) continue;
              auto [entry, inserted] = least.try_emplace(pair_key(i, j), m);
              if (!inserted) entry->second = std::min(entry->second, m);
              if (m < out.worst[s]) {
                out.worst[s] = m;
                out.worst_a[s] = i;
                out.worst_b[s] = j;
              }
            }
          }
    }
  }

  std::vector<std::pair<double, std::uint64_t>> ranked;
  ranked.reserve(least.size());
  for (const auto& [k, m] : least) ranked.emplace_back(m, k);
  std::sort(ranked.begin(), ranked.end());
  if (ranked.size() > keep) ranked.resize(keep);
  for (const auto& [m, k] : ranked) {
    PairMargins p;
    p.a = static_cast<int>(k >> 32);
    p.b = static_cast<int>(k & 0xffffffffu);
    p.least = m;
    p.margin.reserve(times.size());
    for (std::size_t s = 0; s < times.size(); ++s) {
      const Vec3& pa = where[p.a][s];
      const Vec3& pb = where[p.b][s];
      p.margin.push_back(pa.allFinite() && pb.allFinite()
                             ? envelope_margin(pa, scenario.uavs[p.a].envelope, pb, scenario.uavs[p.b].envelope)
                             : kNaN);
    }
    out.closest.push_back(std::move(p));
  }
  return out;
}

std::vector<double> margin_sample_times(const Solution& solution, std::size_t samples,
                                        const std::vector<std::pair<double, double>>& intervals) {
  const Horizon h = horizon_of(solution);
  std::vector<double> times;
  const std::size_t n = std::max<std::size_t>(samples, 2);
  for (std::size_t k = 0; k < n; ++k)
    times.push_back(h.begin + (h.end - h.begin) * static_cast<double>(k) / static_cast<double>(n - 1));
  for (const auto& [begin, end] : intervals) {
    times.push_back(begin);
    times.push_back(0.5 * (begin + end));
    times.push_back(end);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace deconflict
