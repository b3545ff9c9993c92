// The pieces the broad phase (detectors/broad_phase.cpp) cuts trajectories
// into, one per UAV, slice and stretch of motion, as single-precision boxes
// in space and time, and the test of whether two pieces' motions may meet.
#pragma once

#include "detectors/broad_phase_layout.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace deconflict::broad_phase_detail {

// Single precision, moved outwards by a millionth (far more than the 2^-24
// relative error of rounding to float): boxes in half the memory of doubles,
// and never a missed overlap.
inline float down(double x) { return static_cast<float>(x - 1e-6 * (std::abs(x) + 1.0)); }
inline float up(double x) { return static_cast<float>(x + 1e-6 * (std::abs(x) + 1.0)); }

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
inline TimeSpan moving_span(const Trajectory4D& traj, TimeSpan window) {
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
inline bool may_meet(const Piece& p, const Piece& q) {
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

}  // namespace deconflict::broad_phase_detail
