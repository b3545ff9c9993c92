#include "detectors/broad_phase.hpp"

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

// Layout heuristics, tuned with bench/bench_detectors.cpp: a cell is about
// the area each UAV has to itself (never narrower than a few footprints) and
// a slice lasts about the time to cross a cell at the mean speed, so a moving
// piece spans a few cells and a cell holds a few pieces.
constexpr double kCellScale = 1.0;          // times sqrt(area per UAV)
constexpr double kMinCellFootprints = 2.0;  // cell >= this many envelope widths
constexpr double kSliceCells = 1.0;         // cells crossed per slice at mean speed
constexpr double kMaxSlices = 256;          // bounds memory for odd inputs
constexpr int kMaxCellsPerAxis = 4096;

// NaN and out-of-range values land in the border cells.
int clamp_index(double f, int n) {
  if (!(f > 0.0)) return 0;
  if (f >= n - 1) return n - 1;
  return static_cast<int>(f);  // f > 0: truncation is floor
}

// ceil(extent / cell) in [1, limit]; 1 for degenerate input.
int cells_along(double extent, double cell, double limit) {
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

Layout choose_layout(const Scenario& scenario, const Solution& solution, const std::vector<Aabb>& swept,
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

// Single precision, moved outwards by a millionth (far more than the 2^-24
// relative error of rounding to float): boxes in half the memory of doubles,
// and never a missed overlap.
float down(double x) { return static_cast<float>(x - 1e-6 * (std::abs(x) + 1.0)); }
float up(double x) { return static_cast<float>(x + 1e-6 * (std::abs(x) + 1.0)); }

// A box some UAV's envelope covers during [t0, t1], with the cells it spans.
// A moving piece is a stretch of one straight segment within one slice; a
// still piece (a hover) spans its whole hover, however many slices that is,
// and lives in a grid without time.
struct Piece {
  float lo[3];
  float hi[3];
  float t0;
  float t1;
  std::int32_t uav;
  std::int32_t slice;  // a moving piece's slice, kStill for a still piece
  // False when only the box is known (a malformed trajectory): p0 and v
  // are then meaningless.
  std::uint32_t moves_known;
  std::int16_t ix0, ix1, iy0, iy1;
  // The reference point at time t0 (as rounded above) and its velocity.
  Vec3 p0;
  Vec3 v;

  static constexpr std::int32_t kStill = -1;
};

// One UAV as the broad phase sees it.
struct Follow {
  const Trajectory4D* traj;
  const Envelope* envelope;
  TimeSpan window;  // where it exists
  int uav;
  bool followable;  // times increase: its motion can be followed
};

// Builds the pieces of every UAV.
class PieceMaker {
 public:
  explicit PieceMaker(const Layout& layout) : layout_(layout) {}

  // Every maximal stretch of the window during which the UAV does not move:
  // its hovers, and under Presence::always the waits before its start and
  // after its arrival. A trajectory whose times do not increase cannot be
  // followed: it gets one still piece, the box of all its points for its
  // whole window, and no moving ones.
  void add_still(const Follow& f, std::vector<Piece>& still) const {
    const std::vector<Point4D>& points = f.traj->points();
    if (!f.followable) {
      const Aabb box = detail::swept_bounds(*f.traj, *f.envelope);
      still.push_back(
          make(box.lo, box.hi, f.window.begin, f.window.end, f.uav, Piece::kStill, false, box.lo, Vec3::Zero()));
      return;
    }
    std::size_t i = 0;
    while (i < points.size()) {
      std::size_t j = i;
      while (j + 1 < points.size() && points[j + 1].p == points[i].p) ++j;
      // Points i..j are one place; before the first and after the last point
      // the UAV waits there too (the window says whether it exists then).
      const double from = std::max(f.window.begin, i == 0 ? f.window.begin : points[i].t);
      const double to = std::min(f.window.end, j + 1 == points.size() ? f.window.end : points[j].t);
      const Vec3& p = points[i].p;
      if (to > from)
        still.push_back(make(p + f.envelope->bounds().lo(), p + f.envelope->bounds().hi(), from, to, f.uav,
                             Piece::kStill, true, p, Vec3::Zero()));
      i = j + 1;
    }
  }

  // Every segment that moves during slice k, cut at the slice's boundaries.
  // Slices are independent: each finds its UAVs' first segment by bisection.
  void add_slice(const std::vector<Follow>& uavs, int k, std::vector<Piece>& moving) const {
    const double s0 = layout_.boundary(k);
    const double s1 = layout_.boundary(k + 1);
    for (const Follow& f : uavs) {
      if (f.window.end < s0 || f.window.begin > s1 || !f.followable) continue;
      const std::vector<Point4D>& points = f.traj->points();
      // The first segment that ends after s0: the ones before it lie in earlier slices.
      const auto first = std::upper_bound(points.begin(), points.end(), s0,
                                          [](double t, const Point4D& q) { return t < q.t; });
      std::size_t j = first == points.begin() ? 0 : static_cast<std::size_t>(first - points.begin()) - 1;
      for (; j + 1 < points.size(); ++j) {
        const Point4D& a = points[j];
        const Point4D& b = points[j + 1];
        if (a.t >= s1) break;  // starts after this slice
        const double from = std::max({f.window.begin, a.t, s0});
        const double to = std::min({f.window.end, b.t, s1});
        if (to > from && a.p != b.p) moving.push_back(segment_piece(f, j, from, to, k));
        if (b.t > s1) break;  // goes on into the next slice
      }
    }
  }

 private:
  // The piece of segment j (points j, j + 1) of f during [t0, t1].
  Piece segment_piece(const Follow& f, std::size_t j, double t0, double t1, int slice) const {
    const Point4D& a = f.traj->points()[j];
    const Point4D& b = f.traj->points()[j + 1];
    // Positions from the velocity differ from the exact detector's
    // interpolation by rounding only, far inside the prefilter slack.
    const Vec3 v = (b.p - a.p) * (1.0 / (b.t - a.t));
    const auto at = [&](double t) { return a.p + (t - a.t) * v; };
    const Vec3 start = at(t0);
    const Vec3 end = at(t1);
    Piece piece = make(start.cwiseMin(end) + f.envelope->bounds().lo(), start.cwiseMax(end) + f.envelope->bounds().hi(),
                       t0, t1, f.uav, slice, true, start, v);
    piece.p0 = at(piece.t0);  // where it is at the rounded start time
    return piece;
  }

  // The piece whose box is [lo, hi] (grown by the prefilter slack) during
  // [t0, t1].
  Piece make(const Vec3& lo, const Vec3& hi, double t0, double t1, int uav, int slice, bool moves_known, const Vec3& p0,
             const Vec3& v) const {
    Piece p;
    for (int k = 0; k < 3; ++k) {
      p.lo[k] = down(lo[k] - detail::kPrefilterSlack);
      p.hi[k] = up(hi[k] + detail::kPrefilterSlack);
    }
    p.t0 = down(t0);
    p.t1 = up(t1);
    p.uav = uav;
    p.slice = slice;
    p.moves_known = moves_known ? 1u : 0u;
    p.ix0 = static_cast<std::int16_t>(layout_.cell_x(p.lo[0]));
    p.ix1 = static_cast<std::int16_t>(layout_.cell_x(p.hi[0]));
    p.iy0 = static_cast<std::int16_t>(layout_.cell_y(p.lo[1]));
    p.iy1 = static_cast<std::int16_t>(layout_.cell_y(p.hi[1]));
    p.p0 = p0;
    p.v = v;
    return p;
  }

  const Layout& layout_;
};

// Whether the envelope bounds of two pieces' UAVs can overlap while both
// pieces last: each moves in a straight line (or not at all) then, so per
// axis the times within reach form one closed interval. Slack keeps it
// conservative; the pieces' times, rounded outwards, only widen the test.
bool may_meet(const Piece& p, const Piece& q, const std::vector<Box>& bounds) {
  if (p.moves_known == 0 || q.moves_known == 0) return true;
  const double t0 = std::max(p.t0, q.t0);
  const double t1 = std::min(p.t1, q.t1);
  if (t0 > t1) return false;
  const Box& ba = bounds[static_cast<std::size_t>(p.uav)];
  const Box& bb = bounds[static_cast<std::size_t>(q.uav)];
  const Vec3 d0 = (p.p0 + (t0 - p.t0) * p.v + ba.center) - (q.p0 + (t0 - q.t0) * q.v + bb.center);
  const Vec3 dv = p.v - q.v;
  const Vec3 h = ba.half_size + bb.half_size + Vec3::Constant(2.0 * detail::kPrefilterSlack);
  // First without divisions: on some axis the whole swept range is out of reach.
  const Vec3 d1 = d0 + (t1 - t0) * dv;
  for (int k = 0; k < 3; ++k)
    if (std::min(d0[k], d1[k]) > h[k] || std::max(d0[k], d1[k]) < -h[k]) return false;
  double lo = 0.0;
  double hi = t1 - t0;
  for (int k = 0; k < 3; ++k) {
    if (dv[k] == 0.0) {
      if (std::abs(d0[k]) > h[k]) return false;
      continue;
    }
    // One division per axis: the reciprocal's extra rounding moves the
    // times by an ulp, far inside the slack in h.
    const double inverse = 1.0 / dv[k];
    double x = (-h[k] - d0[k]) * inverse;
    double y = (h[k] - d0[k]) * inverse;
    if (x > y) std::swap(x, y);
    lo = std::max(lo, x);
    hi = std::min(hi, y);
    if (lo > hi) return false;
  }
  return true;
}

// Four floats compared lane by lane in one instruction where the target has
// one (GCC and Clang vector extensions; elsewhere lane by lane).
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));

// True when every lane of a is <= the same lane of b.
inline bool all_less_equal(const Float4& a, const Float4& b) {
  const Int4 m = a <= b;  // -1 where true, 0 where false
#if defined(__SSE__)
  return __builtin_ia32_movmskps(reinterpret_cast<Float4>(m)) == 0xf;
#else
  return (m[0] & m[1] & m[2] & m[3]) != 0;
#endif
}

// What the cell scan reads of a piece, copied into the grid so that a
// cell's pieces lie side by side in memory: its box and times as two
// 4-vectors (x, y, z, t), UAV, first cell and where the whole piece is (for
// the motion test).
struct Entry {
  Float4 lo;  // box low corner, then t0
  Float4 hi;  // box high corner, then t1
  std::int32_t uav;
  std::uint32_t piece;
  std::int16_t ix0, iy0;

  explicit Entry(const Piece& p, std::uint32_t index)
      : lo{p.lo[0], p.lo[1], p.lo[2], p.t0},
        hi{p.hi[0], p.hi[1], p.hi[2], p.t1},
        uav(p.uav),
        piece(index),
        ix0(p.ix0),
        iy0(p.iy0) {}
  Entry() = default;

  // Closed tests, without branches: their outcome is close to a coin toss,
  // so evaluating everything beats mispredicting, and the four lanes
  // (x, y, z, t) of each side compare at once. Two pieces sharing several
  // cells are looked at in one only: the cell at the low corner of where
  // their cell ranges meet.
  bool may_overlap(const Entry& o, int ix, int iy) const {
    return static_cast<bool>(static_cast<int>(all_less_equal(lo, o.hi)) & static_cast<int>(all_less_equal(o.lo, hi)) &
                             static_cast<int>(uav != o.uav) & static_cast<int>(ix == std::max(ix0, o.ix0)) &
                             static_cast<int>(iy == std::max(iy0, o.iy0)));
  }
};

// Pieces by (x, y) cell: cell c holds entries [begin[c], begin[c + 1]).
struct Grid {
  std::vector<std::uint32_t> begin;
  std::vector<Entry> entry;

  void build(const std::vector<Piece>& pieces, const Layout& layout) {
    const std::size_t cells = layout.plane();
    begin.assign(cells + 1, 0);
    for (const Piece& p : pieces)
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) ++begin[layout.xy(ix, iy)];
    for (std::size_t c = 0; c < cells; ++c) begin[c + 1] += begin[c];
    entry.resize(begin[cells]);
    for (std::size_t q = pieces.size(); q-- > 0;) {
      const Piece& p = pieces[q];
      const Entry e(p, static_cast<std::uint32_t>(q));
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) entry[--begin[layout.xy(ix, iy)]] = e;
    }
  }
};

// Candidate pairs as (a << 32 | b) keys, a < b, in any order and repeated.
using PairKeys = std::vector<std::uint64_t>;

void add_pair(PairKeys& keys, int a, int b) {
  if (a > b) std::swap(a, b);
  keys.push_back((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b));
}

struct Counts {
  std::size_t pieces = 0;
  std::size_t piece_pairs = 0;
  std::size_t motion_tests = 0;
};

// What one worker gathers over the slices it takes during one call.
struct SliceScratch {
  PairKeys keys;
  Counts counts;
};

// The pieces and grid of one slice: rebuilt for every slice, so the memory
// is kept per thread from call to call (TBB's workers live as long as the
// process). Allocating it afresh each call cost about 1 MB of page faults per
// 1,000-UAV call, and a page fault costs microseconds in a virtual machine.
// Safe under TBB's work stealing because a slice's body never waits, so no
// other slice can start on the same thread while one holds the buffers.
struct SliceBuffers {
  std::vector<Piece> moving;
  Grid grid;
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
  const std::vector<Piece>& still;
  // Per slice, the still pieces whose times reach it (one slice more each
  // way for the rounding of slice_near).
  const std::vector<std::vector<std::uint32_t>>& still_in_slice;
  const std::vector<Box>& bounds;
};

// Moving against moving and still against moving during slice k.
void scan_slice(const Scene& scene, int k, SliceScratch& w) {
  const Layout& layout = scene.layout;
  SliceBuffers& buffers = slice_buffers();
  std::vector<Piece>& moving = buffers.moving;
  moving.clear();
  scene.maker.add_slice(scene.followed, k, moving);
  w.counts.pieces += moving.size();
  if (moving.empty()) return;
  buffers.grid.build(moving, layout);
  const Grid& g = buffers.grid;
  // Counted in locals, not in w, so that the hot loop keeps them in registers.
  std::size_t piece_pairs = 0;
  std::size_t motion_tests = 0;
  const auto consider = [&](const Entry& e, const Piece& p, const Entry& f, const Piece& q, int ix, int iy) {
    ++piece_pairs;
    if (!e.may_overlap(f, ix, iy)) return;
    ++motion_tests;
    if (may_meet(p, q, scene.bounds)) add_pair(w.keys, p.uav, q.uav);
  };
  for (int iy = 0; iy < layout.ny; ++iy) {
    for (int ix = 0; ix < layout.nx; ++ix) {
      const std::size_t c = layout.xy(ix, iy);
      const std::uint32_t end = g.begin[c + 1];
      for (std::uint32_t a = g.begin[c]; a + 1 < end; ++a) {
        const Entry& e = g.entry[a];
        for (std::uint32_t b = a + 1; b < end; ++b) {
          const Entry& f = g.entry[b];
          consider(e, moving[e.piece], f, moving[f.piece], ix, iy);
        }
      }
    }
  }
  for (const std::uint32_t s : scene.still_in_slice[static_cast<std::size_t>(k)]) {
    const Piece& p = scene.still[s];
    const Entry e(p, s);
    for (int iy = p.iy0; iy <= p.iy1; ++iy) {
      for (int ix = p.ix0; ix <= p.ix1; ++ix) {
        const std::size_t c = layout.xy(ix, iy);
        for (std::uint32_t b = g.begin[c]; b < g.begin[c + 1]; ++b) {
          const Entry& f = g.entry[b];
          consider(e, p, f, moving[f.piece], ix, iy);
        }
      }
    }
  }
  w.counts.piece_pairs += piece_pairs;
  w.counts.motion_tests += motion_tests;
}

// Still against still, per cell.
void scan_still(const Scene& scene, SliceScratch& w) {
  Grid g;
  g.build(scene.still, scene.layout);
  for (int iy = 0; iy < scene.layout.ny; ++iy) {
    for (int ix = 0; ix < scene.layout.nx; ++ix) {
      const std::size_t c = scene.layout.xy(ix, iy);
      for (std::uint32_t a = g.begin[c]; a + 1 < g.begin[c + 1]; ++a) {
        for (std::uint32_t b = a + 1; b < g.begin[c + 1]; ++b) {
          const Entry& e = g.entry[a];
          const Entry& f = g.entry[b];
          ++w.counts.piece_pairs;
          if (!e.may_overlap(f, ix, iy)) continue;
          ++w.counts.motion_tests;
          if (may_meet(scene.still[e.piece], scene.still[f.piece], scene.bounds)) add_pair(w.keys, e.uav, f.uav);
        }
      }
    }
  }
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
  std::vector<Box> bounds(n);
  std::vector<int> active;
  for (std::size_t i = 0; i < n; ++i) {
    if (!detail::checkable(scenario, solution, i)) continue;
    swept[i] = detail::swept_bounds(solution.trajectories[i], scenario.uavs[i].envelope);
    bounds[i] = scenario.uavs[i].envelope.bounds();
    active.push_back(static_cast<int>(i));
  }
  if (active.size() < 2) return {};
  const Layout layout = choose_layout(scenario, solution, swept, active, horizon);

  std::vector<Follow> followed;
  for (const int i : active) {
    const auto u = static_cast<std::size_t>(i);
    const TimeSpan window = detail::presence_span(solution.trajectories[u], scenario.presence, horizon);
    if (window.empty()) continue;
    followed.push_back({&solution.trajectories[u], &scenario.uavs[u].envelope, window, i,
                        solution.trajectories[u].times_increasing()});
  }
  const PieceMaker maker(layout);
  std::vector<Piece> still;
  for (const Follow& f : followed) maker.add_still(f, still);
  std::vector<std::vector<std::uint32_t>> still_in_slice(static_cast<std::size_t>(layout.slices));
  for (std::size_t s = 0; s < still.size(); ++s) {
    const int k0 = std::max(0, layout.slice_near(still[s].t0) - 1);
    const int k1 = std::min(layout.slices - 1, layout.slice_near(still[s].t1) + 1);
    for (int k = k0; k <= k1; ++k) still_in_slice[static_cast<std::size_t>(k)].push_back(static_cast<std::uint32_t>(s));
  }
  const Scene scene{layout, maker, followed, still, still_in_slice, bounds};

  // Slices are independent: they run in parallel, each worker keeping its
  // own pieces, grid and keys. The result does not depend on which worker
  // took which slice.
  tbb::enumerable_thread_specific<SliceScratch> workers;
  tbb::parallel_for(tbb::blocked_range<int>(0, layout.slices), [&](const tbb::blocked_range<int>& range) {
    SliceScratch& w = workers.local();
    for (int k = range.begin(); k < range.end(); ++k) scan_slice(scene, k, w);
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
