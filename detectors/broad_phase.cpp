#include "detectors/broad_phase.hpp"

#include "detectors/broad_phase_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "detectors/motion.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace deconflict {

namespace {

using detail::Aabb;
using detail::TimeSpan;
using namespace broad_phase_detail;

// What a worker keeps from call to call: rebuilt for every slice, so the
// memory is kept per thread (TBB's workers live as long as the process).
// Allocating it afresh each call cost about 1 MB of page faults per
// 1,000-UAV call, and a page fault costs microseconds in a virtual machine.
// Safe under TBB's work stealing because a block's body never waits, so no
// other block can start on the same thread while one holds the buffers.
struct SliceBuffers {
  std::vector<Mover> movers;
  std::vector<Piece> moving;
  std::vector<Piece> wide;
  SliceGrid grid;
};

SliceBuffers& slice_buffers() {
  thread_local SliceBuffers buffers;
  return buffers;
}

// The scene the slices share, read-only.
struct Scene {
  const Layout& layout;
  const PieceMaker& maker;
  const std::vector<Follow>& followed;
  const StillIndex& stills;
};

// Every two moving pieces of a slice whose boxes may overlap: those of one
// cell, and those of neighbouring cells, each neighbour pair looked at from
// one side only. Cells are in rows, so the east neighbour follows a cell
// and the three to the north are one stretch of the next row. Two boxes
// that overlap span a common cell, so a piece within its own column (row)
// cannot meet a piece whose low corner is east (north) of it.
void scan_moving(const Layout& layout, const SliceGrid& g, SliceScratch& w) {
  // Counted in locals, not in w, so that the hot loop keeps them in registers.
  std::size_t piece_pairs = 0;
  std::size_t motion_tests = 0;
  const auto against = [&](std::uint32_t a, std::uint32_t from, std::uint32_t to) {
    const SliceGrid::Bounds& mine = g.box[a];
    piece_pairs += to - from;
    for (std::uint32_t b = from; b < to; ++b)
      if (mine.meets(g.box[b])) consider(g.piece[a], g.piece[b], w.keys, motion_tests);
  };
  for (int iy = 0; iy < layout.ny; ++iy) {
    for (int ix = 0; ix < layout.nx; ++ix) {
      const std::size_t c = layout.xy(ix, iy);
      const std::uint32_t first = g.begin[c];
      const std::uint32_t last = g.begin[c + 1];
      if (first == last) continue;
      // This cell's later pieces and the east neighbour's, in one stretch.
      const std::uint32_t east = g.begin[ix + 1 < layout.nx ? c + 2 : c + 1];
      std::uint32_t north_first = 0;
      std::uint32_t north_last = 0;
      if (iy + 1 < layout.ny) {
        north_first = g.begin[layout.xy(std::max(ix - 1, 0), iy + 1)];
        north_last = g.begin[layout.xy(std::min(ix + 1, layout.nx - 1), iy + 1) + 1];
      }
      for (std::uint32_t a = first; a < last; ++a) {
        const Piece& p = g.piece[a];
        against(a, a + 1, p.ix1 > ix ? east : last);
        if (p.iy1 > iy) against(a, north_first, p.ix1 > ix ? north_last : g.begin[c + layout.nx + 1]);
      }
    }
  }
  w.counts.piece_pairs += piece_pairs;
  w.counts.motion_tests += motion_tests;
}

// Moving against moving, and moving against still, during slice k.
void scan_slice(const Scene& scene, int k, SliceBuffers& buffers, SliceScratch& w) {
  std::vector<Piece>& moving = buffers.moving;
  std::vector<Piece>& wide = buffers.wide;
  moving.clear();
  wide.clear();
  scene.maker.add_slice(buffers.movers, k, moving, wide);
  w.counts.pieces += moving.size() + wide.size();
  if (moving.empty() && wide.empty()) return;
  buffers.grid.build(moving, scene.layout);
  scan_moving(scene.layout, buffers.grid, w);
  std::size_t piece_pairs = 0;
  std::size_t motion_tests = 0;
  // Pieces wider than two cells (rare: envelopes wider than a cell) against
  // every other piece of the slice.
  for (std::size_t a = 0; a < wide.size(); ++a) {
    const auto test = [&](const Piece& q) {
      ++piece_pairs;
      if (wide[a].boxes_meet(q)) consider(wide[a], q, w.keys, motion_tests);
    };
    for (const Piece& q : moving) test(q);
    for (std::size_t b = a + 1; b < wide.size(); ++b) test(wide[b]);
  }
  // In cell order, so that the still index is read in order too.
  for (const std::vector<Piece>* list : {&buffers.grid.piece, &wide}) {
    for (const Piece& p : *list) {
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix)
          scene.stills.near(p, ix, iy, [&](const Piece& s) {
            ++piece_pairs;
            if (p.boxes_meet_in(s, ix, iy)) consider(p, s, w.keys, motion_tests);
          });
    }
  }
  w.counts.piece_pairs += piece_pairs;
  w.counts.motion_tests += motion_tests;
}

// Slices k0..k1 - 1 in turn, their movers found once.
void scan_block(const Scene& scene, int k0, int k1, SliceScratch& w) {
  SliceBuffers& buffers = slice_buffers();
  scene.maker.movers(scene.followed, k0, k1, buffers.movers);
  for (int k = k0; k < k1; ++k) scan_slice(scene, k, buffers, w);
}

// Still against still, per cell.
void scan_still(const Scene& scene, SliceScratch& w) {
  scene.stills.for_each_close_pair([&](const Piece& p, const Piece& q, int ix, int iy) {
    ++w.counts.piece_pairs;
    if (p.boxes_meet_in(q, ix, iy)) consider(p, q, w.keys, w.counts.motion_tests);
  });
}

// The pairs of every worker's keys, bucketed by their smaller UAV, then
// deduplicated and sorted: the same whatever order the slices ran in.
std::vector<std::pair<int, int>> sorted_unique(std::size_t n, const std::vector<const PairKeys*>& parts) {
  std::vector<std::size_t> count(n + 1, 0);
  for (const PairKeys* keys : parts)
    for (const std::uint64_t key : *keys) ++count[(key >> 32) + 1];
  for (std::size_t a = 0; a < n; ++a) count[a + 1] += count[a];
  std::vector<int> partners(count[n]);
  std::vector<std::size_t> fill(count.begin(), count.end() - 1);
  for (const PairKeys* keys : parts)
    for (const std::uint64_t key : *keys) partners[fill[key >> 32]++] = static_cast<int>(key & 0xffffffffu);
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> stamp(n, -1);
  std::vector<int> mine;
  for (std::size_t a = 0; a < n; ++a) {
    mine.clear();
    const int ia = static_cast<int>(a);
    for (std::size_t k = count[a]; k < count[a + 1]; ++k) {
      const int b = partners[k];
      if (stamp[static_cast<std::size_t>(b)] == ia) continue;
      stamp[static_cast<std::size_t>(b)] = ia;
      mine.push_back(b);
    }
    std::sort(mine.begin(), mine.end());
    for (const int b : mine) pairs.emplace_back(ia, b);
  }
  return pairs;
}

}  // namespace

std::vector<std::pair<int, int>> broad_phase_pairs(const Scenario& scenario, const Solution& solution,
                                                   BroadPhaseStats* stats) {
  const std::size_t n = detail::checked_count(scenario, solution);
  const Horizon horizon = horizon_of(solution);
  if (n < 2 || !(horizon.end > horizon.begin)) return {};

  std::vector<Aabb> swept(n);
  std::vector<int> active;
  for (std::size_t i = 0; i < n; ++i) {
    if (!detail::checkable(scenario, solution, i)) continue;
    swept[i] = detail::swept_bounds(solution.trajectories[i], scenario.uavs[i].envelope);
    active.push_back(static_cast<int>(i));
  }
  if (active.size() < 2) return {};
  const Layout layout = choose_layout(scenario, solution, swept, active, horizon);

  std::vector<Follow> followed;
  for (const int i : active) {
    const auto u = static_cast<std::size_t>(i);
    const TimeSpan window = detail::presence_span(solution.trajectories[u], scenario.presence, horizon);
    if (window.empty()) continue;
    const bool followable = solution.trajectories[u].times_increasing();
    followed.push_back({&solution.trajectories[u], &scenario.uavs[u].envelope, window,
                        followable ? moving_span(solution.trajectories[u], window) : TimeSpan{}, i, followable});
  }
  const PieceMaker maker(layout);
  std::vector<Piece> still;
  for (const Follow& f : followed) maker.add_still(f, still);
  const StillIndex stills(still, layout);
  const Scene scene{layout, maker, followed, stills};

  // Blocks of slices are independent: they run in parallel, each worker
  // keeping its own pieces, grid and keys. The result does not depend on
  // which worker took which block.
  tbb::enumerable_thread_specific<SliceScratch> workers;
  const int blocks = (layout.slices + kSlicesPerBlock - 1) / kSlicesPerBlock;
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& range) {
    SliceScratch& w = workers.local();
    for (int b = range.begin(); b < range.end(); ++b)
      scan_block(scene, b * kSlicesPerBlock, std::min(layout.slices, (b + 1) * kSlicesPerBlock), w);
  });
  SliceScratch& first = workers.local();
  scan_still(scene, first);

  std::vector<const PairKeys*> parts;
  Counts counts;
  for (const SliceScratch& w : workers) {
    parts.push_back(&w.keys);
    counts.pieces += w.counts.pieces;
    counts.piece_pairs += w.counts.piece_pairs;
    counts.motion_tests += w.counts.motion_tests;
  }
  std::vector<std::pair<int, int>> pairs = sorted_unique(n, parts);
  if (stats != nullptr) {
    stats->cell_size = layout.cell;
    stats->slice_duration = (layout.h1 - layout.h0) / layout.slices;
    stats->cells = layout.plane() * static_cast<std::size_t>(layout.slices + 1);
    stats->pieces = counts.pieces + still.size();
    stats->candidates = pairs.size();
    stats->piece_pairs = counts.piece_pairs;
    stats->motion_tests = counts.motion_tests;
  }
  return pairs;
}

}  // namespace deconflict
