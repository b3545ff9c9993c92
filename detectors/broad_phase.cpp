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
constexpr double kMaxSlices = 1 << 20;      // a slice's memory is reused by the next: no memory bound
constexpr int kSlicesPerBlock = 8;          // slices a worker takes at once, finding their movers once
constexpr int kMaxPartsPerSegment = 1024;   // pieces one segment is cut into within a slice, at most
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

// A box some UAV's envelope covers during [t0, t1], with the cells it spans.
// A moving piece is a stretch of one straight segment within one slice,
// never wider than two cells; a still piece (a hover) spans its whole
// hover, however many slices and cells that is, and lives in an index of
// its own.
struct Piece {
  Float4 lo;  // box low corner (x, y, z), then t0
  Float4 hi;  // box high corner, then t1
  // The centre of the envelope's bounds at time t0 (as rounded), its
  // velocity and the bounds' half size (rounded up).
  Vec3 c0;
  Vec3 v;
  float half[3];
  std::int32_t uav;
  // False when only the box is known (a malformed trajectory): p0 and v
  // are then meaningless.
  std::int32_t moves_known;
  std::int16_t ix0, ix1, iy0, iy1;

  float t0() const { return lo[3]; }
  float t1() const { return hi[3]; }
  // Closed tests of box and time, without branches: their outcome is close
  // to a coin toss, so evaluating everything beats mispredicting, and the
  // four lanes (x, y, z, t) of each side compare at once.
  bool boxes_meet(const Piece& o) const {
    return static_cast<bool>(static_cast<int>(all_less_equal(lo, o.hi)) & static_cast<int>(all_less_equal(o.lo, hi)) &
                             static_cast<int>(uav != o.uav));
  }
  // The same, for two pieces listed in several cells: true in one of them
  // only, the low corner of where their cell ranges meet.
  bool boxes_meet_in(const Piece& o, int ix, int iy) const {
    return static_cast<bool>(static_cast<int>(boxes_meet(o)) & static_cast<int>(ix == std::max(ix0, o.ix0)) &
                             static_cast<int>(iy == std::max(iy0, o.iy0)));
  }
};

// One UAV as the broad phase sees it.
struct Follow {
  const Trajectory4D* traj;
  const Envelope* envelope;
  TimeSpan window;  // where it exists
  TimeSpan moving;  // from the start of its first moving segment to the end of its last, within window
  int uav;
  bool followable;  // times increase: its motion can be followed
};

// The stretch [first moving point, last moving point] of a followable
// trajectory within `window` (empty when it never moves there).
TimeSpan moving_span(const Trajectory4D& traj, TimeSpan window) {
  const std::vector<Point4D>& points = traj.points();
  std::size_t first = 0;
  while (first + 1 < points.size() && points[first + 1].p == points[first].p) ++first;
  std::size_t last = points.size() - 1;
  while (last > first && points[last - 1].p == points[last].p) --last;
  if (first >= last) return TimeSpan{0.0, 0.0};
  return TimeSpan{std::max(window.begin, points[first].t), std::min(window.end, points[last].t)};
}

// A UAV moving during a block of slices, with its place in its trajectory:
// the first segment that may still reach the next slice.
struct Mover {
  const Follow* follow;
  // What the slices read of follow, copied here so that a slice reads its
  // movers in one sweep of memory.
  TimeSpan window;
  TimeSpan moving;
  Box bounds;  // the envelope's
  int uav;
  std::size_t segment;  // held below: the first that may still reach the next slice
  Point4D a;            // its start
  double end = 0.0;     // its end time
  Vec3 v;               // its velocity
  bool moves = false;   // its ends differ
  bool done = false;    // no segment is left

  Mover(const Follow& f, std::size_t j)
      : follow(&f), window(f.window), moving(f.moving), bounds(f.envelope->bounds()), uav(f.uav), segment(j) {
    load();
  }

  // Moves on to the next segment; false when there is none.
  bool next() {
    ++segment;
    load();
    return !done;
  }

 private:
  void load() {
    const std::vector<Point4D>& points = follow->traj->points();
    done = segment + 1 >= points.size();
    if (done) return;
    a = points[segment];
    const Point4D& b = points[segment + 1];
    end = b.t;
    moves = a.p != b.p;
    // Positions from the velocity differ from the exact detector's
    // interpolation by rounding only, far inside the prefilter slack.
    v = moves ? Vec3((b.p - a.p) * (1.0 / (b.t - a.t))) : Vec3::Zero();
  }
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
          make(box.lo, box.hi, f.window.begin, f.window.end, f.uav, false, f.envelope->bounds(), box.lo, Vec3::Zero()));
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
      const Box& box = f.envelope->bounds();
      if (to > from)
        still.push_back(
            make(p + box.lo(), p + box.hi(), from, to, f.uav, true, box, p, Vec3::Zero()));
      i = j + 1;
    }
  }

  // The movers of slices k0..k1 - 1: the UAVs whose moving span meets
  // them, each at the first segment that ends after the block starts.
  void movers(const std::vector<Follow>& uavs, int k0, int k1, std::vector<Mover>& out) const {
    const double s0 = layout_.boundary(k0);
    const double s1 = layout_.boundary(k1);
    out.clear();
    for (const Follow& f : uavs) {
      if (f.moving.empty() || f.moving.end < s0 || f.moving.begin > s1) continue;
      const std::vector<Point4D>& points = f.traj->points();
      const auto first = std::upper_bound(points.begin(), points.end(), s0,
                                          [](double t, const Point4D& q) { return t < q.t; });
      out.emplace_back(f, first == points.begin() ? 0 : static_cast<std::size_t>(first - points.begin()) - 1);
    }
  }

  // Every segment of the movers that moves during slice k, cut at the
  // slice's boundaries and into pieces at most two cells wide (`wide`
  // takes the few that are wider all the same: envelopes wider than a
  // cell). Slices must come in increasing order, each mover keeping its
  // place for the next.
  void add_slice(std::vector<Mover>& uavs, int k, std::vector<Piece>& moving, std::vector<Piece>& wide) const {
    const double s0 = layout_.boundary(k);
    const double s1 = layout_.boundary(k + 1);
    for (Mover& m : uavs) {
      if (m.done || m.moving.end < s0 || m.moving.begin > s1) continue;
      while (m.a.t < s1) {  // else it starts after this slice
        const double from = std::max({m.window.begin, m.a.t, s0});
        const double to = std::min({m.window.end, m.end, s1});
        if (to > from && m.moves) add_segment(m, from, to, moving, wide);
        if (m.end > s1 || !m.next()) break;  // goes on into the next slice, or was the last
      }
    }
  }

 private:
  // The segment m holds during [t0, t1]: one piece when it spans at most
  // two cells along x and y, else as many equal pieces as keep each within
  // a cell's width less its envelope.
  void add_segment(const Mover& m, double t0, double t1, std::vector<Piece>& moving, std::vector<Piece>& wide) const {
    const Piece whole = segment_piece(m, t0, t1);
    if (fits(whole)) {
      moving.push_back(whole);
      return;
    }
    const Box& box = m.bounds;
    const double travel = std::max(std::abs(m.v.x()), std::abs(m.v.y())) * (t1 - t0);
    // What a piece may travel: a cell less its envelope and rounding.
    const double room = layout_.cell - 2.0 * std::max(box.half_size.x(), box.half_size.y()) -
                        8e-6 * (std::abs(m.a.p.x()) + std::abs(m.a.p.y()) + travel + 1.0);
    const double parts = room > 0.0 ? std::floor(travel / room) + 1.0 : 1.0;
    const int n = static_cast<int>(std::clamp(parts, 2.0, static_cast<double>(kMaxPartsPerSegment)));
    for (int i = 0; i < n; ++i) {
      const double from = i == 0 ? t0 : t0 + (t1 - t0) * i / n;
      const double to = i + 1 == n ? t1 : t0 + (t1 - t0) * (i + 1) / n;
      add_piece(segment_piece(m, from, to), moving, wide);
    }
  }

  static bool fits(const Piece& piece) { return piece.ix1 - piece.ix0 <= 1 && piece.iy1 - piece.iy0 <= 1; }

  static void add_piece(const Piece& piece, std::vector<Piece>& moving, std::vector<Piece>& wide) {
    (fits(piece) ? moving : wide).push_back(piece);
  }

  // The piece of the segment from a at velocity v during [t0, t1].
  Piece segment_piece(const Mover& m, double t0, double t1) const {
    const auto at = [&](double t) { return m.a.p + (t - m.a.t) * m.v; };
    const Vec3 start = at(t0);
    const Vec3 end = at(t1);
    Piece piece = make(start.cwiseMin(end) + m.bounds.lo(), start.cwiseMax(end) + m.bounds.hi(), t0, t1, m.uav, true,
                       m.bounds, start, m.v);
    piece.c0 = at(piece.t0()) + m.bounds.center;  // where it is at the rounded start time
    return piece;
  }

  // The piece whose box is [lo, hi] (grown by the prefilter slack) during
  // [t0, t1].
  Piece make(const Vec3& lo, const Vec3& hi, double t0, double t1, int uav, bool moves_known, const Box& bounds,
             const Vec3& p0, const Vec3& v) const {
    Piece p;
    for (int k = 0; k < 3; ++k) {
      p.lo[k] = down(lo[k] - detail::kPrefilterSlack);
      p.hi[k] = up(hi[k] + detail::kPrefilterSlack);
    }
    p.lo[3] = down(t0);
    p.hi[3] = up(t1);
    p.uav = uav;
    p.moves_known = moves_known ? 1 : 0;
    p.ix0 = static_cast<std::int16_t>(layout_.cell_x(p.lo[0]));
    p.ix1 = static_cast<std::int16_t>(layout_.cell_x(p.hi[0]));
    p.iy0 = static_cast<std::int16_t>(layout_.cell_y(p.lo[1]));
    p.iy1 = static_cast<std::int16_t>(layout_.cell_y(p.hi[1]));
    p.c0 = p0 + bounds.center;
    p.v = v;
    for (int k = 0; k < 3; ++k) p.half[k] = up(bounds.half_size[k]);
    return p;
  }

  const Layout& layout_;
};

// Whether the envelope bounds of two pieces' UAVs can overlap while both
// pieces last: each moves in a straight line (or not at all) then, so per
// axis the times within reach form one closed interval. Slack keeps it
// conservative; the pieces' times, rounded outwards, only widen the test.
bool may_meet(const Piece& p, const Piece& q) {
  if (p.moves_known == 0 || q.moves_known == 0) return true;
  const double t0 = std::max(p.t0(), q.t0());
  const double t1 = std::min(p.t1(), q.t1());
  if (t0 > t1) return false;
  const Vec3 d0 = (p.c0 + (t0 - p.t0()) * p.v) - (q.c0 + (t0 - q.t0()) * q.v);
  const Vec3 dv = p.v - q.v;
  const Vec3 h(static_cast<double>(p.half[0]) + q.half[0] + 2.0 * detail::kPrefilterSlack,
               static_cast<double>(p.half[1]) + q.half[1] + 2.0 * detail::kPrefilterSlack,
               static_cast<double>(p.half[2]) + q.half[2] + 2.0 * detail::kPrefilterSlack);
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

// Two pieces whose boxes and times meet: a candidate pair when their
// motion says they may meet too.
inline void consider(const Piece& p, const Piece& q, PairKeys& keys, std::size_t& motion_tests) {
  if (p.uav == q.uav) return;
  ++motion_tests;
  if (may_meet(p, q)) add_pair(keys, p.uav, q.uav);
}

// The moving pieces of one slice by the cell of their low corner: cell c
// holds piece[begin[c], begin[c + 1]), with their boxes side by side in
// box[] for the scan. A piece spans at most two cells along x and y, so two
// whose boxes overlap are in the same cell or in neighbouring ones.
struct SliceGrid {
  struct Bounds {
    Float4 lo;
    Float4 hi;
    // Closed tests of box and time, without branches: their outcome is
    // close to a coin toss, so evaluating everything beats mispredicting.
    bool meets(const Bounds& o) const {
      return static_cast<bool>(static_cast<int>(all_less_equal(lo, o.hi)) & static_cast<int>(all_less_equal(o.lo, hi)));
    }
  };
  std::vector<std::uint32_t> begin;
  std::vector<Piece> piece;
  std::vector<Bounds> box;

  void build(const std::vector<Piece>& pieces, const Layout& layout) {
    const std::size_t cells = layout.plane();
    begin.assign(cells + 1, 0);
    for (const Piece& p : pieces) ++begin[layout.xy(p.ix0, p.iy0) + 1];
    for (std::size_t c = 0; c < cells; ++c) begin[c + 1] += begin[c];
    piece.resize(pieces.size());
    box.resize(pieces.size());
    for (const Piece& p : pieces) {
      const std::uint32_t at = begin[layout.xy(p.ix0, p.iy0)]++;
      piece[at] = p;
      box[at] = Bounds{p.lo, p.hi};
    }
    for (std::size_t c = cells; c > 0; --c) begin[c] = begin[c - 1];
    begin[0] = 0;
  }
};

// Still pieces by (x, y) cell, each in every cell its box spans, and each
// cell's sorted by the low end of their boxes along the axis on which the
// cell's stills spread most (the side of the square along which UAVs wait
// at their starts and goals, say), with the box around them all: a moving
// piece is cut to the time it spends in that box, and what it can meet
// there is one stretch of the sorted pieces.
class StillIndex {
 public:
  StillIndex(const std::vector<Piece>& still, const Layout& layout) : layout_(layout) {
    std::vector<std::uint32_t> begin(layout.plane() + 1, 0);
    for (const Piece& p : still)
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) ++begin[layout.xy(ix, iy) + 1];
    for (std::size_t c = 0; c < layout.plane(); ++c) begin[c + 1] += begin[c];
    piece_.resize(begin.back());
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (const Piece& p : still)
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) piece_[fill[layout.xy(ix, iy)]++] = p;
    cell_.assign(layout.plane(), -1);
    for (std::size_t c = 0; c < layout.plane(); ++c)
      if (begin[c] < begin[c + 1]) add_cell(c, begin[c], begin[c + 1]);
  }

  // Calls f(still) for every still piece of cell (ix, iy) that may meet
  // moving piece p while p is within the cell's box of stills.
  template <class F>
  void near(const Piece& p, int ix, int iy, F&& f) const {
    const std::int32_t id = cell_[layout_.xy(ix, iy)];
    if (id < 0) return;
    const Cell& cell = cells_[static_cast<std::size_t>(id)];
    float lo = 0.0f;
    float hi = 0.0f;
    if (!reach_along(p, cell, lo, hi)) return;
    const int axis = cell.axis;
    const auto begin = piece_.begin() + cell.first;
    const auto end = piece_.begin() + cell.last;
    auto it =
        std::lower_bound(begin, end, lo - cell.widest, [axis](const Piece& s, float x) { return s.lo[axis] < x; });
    for (; it != end && it->lo[axis] <= hi; ++it) f(*it);
  }

  // Calls f(a, b, ix, iy) for every two still pieces of cell (ix, iy) whose
  // boxes overlap along the cell's axis.
  template <class F>
  void for_each_close_pair(F&& f) const {
    for (const Cell& cell : cells_) {
      const int axis = cell.axis;
      for (std::uint32_t a = cell.first; a + 1 < cell.last; ++a)
        for (std::uint32_t b = a + 1; b < cell.last && piece_[b].lo[axis] <= piece_[a].hi[axis]; ++b)
          f(piece_[a], piece_[b], cell.ix, cell.iy);
    }
  }

 private:
  struct Cell {
    std::uint32_t first = 0;
    std::uint32_t last = 0;
    Float4 lo{};  // the box of its pieces' boxes and times
    Float4 hi{};
    int ix = 0;
    int iy = 0;
    int axis = 0;
    float widest = 0.0f;  // the widest piece along axis
  };

  void add_cell(std::size_t c, std::uint32_t first, std::uint32_t last) {
    Cell cell;
    cell.ix = static_cast<int>(c % static_cast<std::size_t>(layout_.nx));
    cell.iy = static_cast<int>(c / static_cast<std::size_t>(layout_.nx));
    cell.first = first;
    cell.last = last;
    cell.lo = piece_[first].lo;
    cell.hi = piece_[first].hi;
    for (std::uint32_t e = first + 1; e < last; ++e) {
      cell.lo = cell.lo < piece_[e].lo ? cell.lo : piece_[e].lo;
      cell.hi = cell.hi > piece_[e].hi ? cell.hi : piece_[e].hi;
    }
    cell.axis = cell.hi[1] - cell.lo[1] > cell.hi[0] - cell.lo[0] ? 1 : 0;
    const int axis = cell.axis;
    std::sort(piece_.begin() + first, piece_.begin() + last,
              [axis](const Piece& p, const Piece& q) { return p.lo[axis] < q.lo[axis]; });
    for (std::uint32_t e = first; e < last; ++e)
      cell.widest = std::max(cell.widest, piece_[e].hi[axis] - piece_[e].lo[axis]);
    cell_[c] = static_cast<std::int32_t>(cells_.size());
    cells_.push_back(cell);
  }

  // Where along the cell's axis p's box can be while it is inside the
  // cell's box of stills: p's reference point moves in a straight line, so
  // on each axis p's box is within reach during one closed time range.
  // False when it never is. Rounding moves the ends by far less than the
  // prefilter slack they are widened by.
  static bool reach_along(const Piece& p, const Cell& cell, float& lo, float& hi) {
    double t0 = std::max(p.t0(), cell.lo[3]);
    double t1 = std::min(p.t1(), cell.hi[3]);
    if (t0 > t1) return false;
    const double slack = 2.0 * detail::kPrefilterSlack;
    for (int k = 0; k < 3; ++k) {
      // p's box on axis k at time t: c0 + v (t - p.t0) -+ (half + slack);
      // it reaches the cell's [lo, hi] while v (t - p.t0) lies in [below, above].
      const double reach = static_cast<double>(p.half[k]) + slack;
      const double below = static_cast<double>(cell.lo[k]) - reach - p.c0[k];
      const double above = static_cast<double>(cell.hi[k]) + reach - p.c0[k];
      if (p.v[k] == 0.0) {
        if (above < 0.0 || below > 0.0) return false;
        continue;
      }
      double x = p.t0() + below / p.v[k];
      double y = p.t0() + above / p.v[k];
      if (x > y) std::swap(x, y);
      t0 = std::max(t0, x);
      t1 = std::min(t1, y);
      if (t0 > t1) return false;
    }
    const int axis = cell.axis;
    const double a = p.c0[axis] + p.v[axis] * (t0 - p.t0());
    const double b = p.c0[axis] + p.v[axis] * (t1 - p.t0());
    const double reach = static_cast<double>(p.half[axis]) + 2.0 * slack;
    lo = down(std::min(a, b) - reach);
    hi = up(std::max(a, b) + reach);
    return true;
  }

  const Layout& layout_;
  std::vector<Piece> piece_;
  std::vector<std::int32_t> cell_;  // per (x, y) cell, its index in cells_, -1 without stills
  std::vector<Cell> cells_;
};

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
