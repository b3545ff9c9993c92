// The broad phase's space-time grid (detectors/broad_phase.cpp): square cells
// over the plans' extent and time slices over their horizon, sized from the
// traffic's density and speed.
#pragma once

#include "core/scenario.hpp"
#include "detectors/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace deconflict::broad_phase_detail {

using detail::Aabb;
using detail::TimeSpan;

// Layout heuristics, tuned with bench/bench_detectors.cpp: a cell is about
// the area each UAV has to itself (never narrower than a few footprints) and
// a slice lasts about the time to cross a cell at the mean speed, so a moving
// piece spans a few cells and a cell holds a few pieces.
constexpr double kCellScale = 1.0;          // times sqrt(area per UAV)
constexpr double kMinCellFootprints = 2.0;  // cell >= this many envelope widths
constexpr double kSliceCells = 1.0;         // cells crossed per slice at mean speed
constexpr double kMaxSlices = 1 << 20;      // a slice's memory is reused by the next: no memory bound
constexpr int kSlicesPerBlock = 8;          // slices a worker takes at once, finding their movers once
constexpr int kMaxPartsPerSegment = 1024;   // pieces one segment is cut into within a slice, at most
constexpr int kMaxCellsPerAxis = 4096;

// NaN and out-of-range values land in the border cells.
inline int clamp_index(double f, int n) {
  if (!(f > 0.0)) return 0;
  if (f >= n - 1) return n - 1;
  return static_cast<int>(f);  // f > 0: truncation is floor
}

// ceil(extent / cell) in [1, limit]; 1 for degenerate input.
inline int cells_along(double extent, double cell, double limit) {
  const double n = std::ceil(extent / cell);
  if (!(n >= 1.0)) return 1;
  return static_cast<int>(std::min(n, limit));
}

struct Layout {
  double x0 = 0.0;
  double y0 = 0.0;
  double cell = 1.0;
  double inverse_cell = 1.0;
  int nx = 1;
  int ny = 1;
  double h0 = 0.0;
  double h1 = 0.0;
  int slices = 1;

  // Slice k covers [boundary(k), boundary(k + 1)]; the last ends exactly at h1.
  double boundary(int k) const { return k >= slices ? h1 : h0 + (h1 - h0) * k / slices; }
  int slice_near(double t) const { return clamp_index((t - h0) / (h1 - h0) * slices, slices); }
  int cell_x(double x) const { return clamp_index((x - x0) * inverse_cell, nx); }
  int cell_y(double y) const { return clamp_index((y - y0) * inverse_cell, ny); }
  std::size_t plane() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t xy(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  }
};

inline Layout choose_layout(const Scenario& scenario, const Solution& solution, const std::vector<Aabb>& swept,
                     const std::vector<int>& active, const Horizon& horizon) {
  Layout layout;
  layout.h0 = horizon.begin;
  layout.h1 = horizon.end;
  Vec3 lo = swept[static_cast<std::size_t>(active.front())].lo;
  Vec3 hi = swept[static_cast<std::size_t>(active.front())].hi;
  double footprint = 0.0;
  double speed = 0.0;
  int moving = 0;
  for (const int i : active) {
    const auto u = static_cast<std::size_t>(i);
    lo = lo.cwiseMin(swept[u].lo);
    hi = hi.cwiseMax(swept[u].hi);
    const Vec3& half = scenario.uavs[u].envelope.bounds().half_size;
    footprint += 2.0 * std::max(half.x(), half.y());
    const Trajectory4D& traj = solution.trajectories[u];
    const double duration = traj.end_time() - traj.start_time();
    if (duration > 0.0) {
      speed += traj.length() / duration;
      ++moving;
    }
  }
  const auto count = static_cast<double>(active.size());
  footprint /= count;
  if (moving > 0) speed /= moving;

  const double ex = hi.x() - lo.x();
  const double ey = hi.y() - lo.y();
  double cell = std::max(kMinCellFootprints * footprint, kCellScale * std::sqrt(ex * ey / count));
  cell = std::max({cell, ex / kMaxCellsPerAxis, ey / kMaxCellsPerAxis});
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  layout.x0 = lo.x();
  layout.y0 = lo.y();
  layout.cell = cell;
  layout.inverse_cell = 1.0 / cell;
  layout.nx = cells_along(ex, cell, kMaxCellsPerAxis);
  layout.ny = cells_along(ey, cell, kMaxCellsPerAxis);
  if (speed > 0.0) layout.slices = cells_along(horizon.end - horizon.begin, kSliceCells * cell / speed, kMaxSlices);
  return layout;
}

}  // namespace deconflict::broad_phase_detail
