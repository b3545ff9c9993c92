// Where two UAVs' boxes come closest along their paths, for the separation
// barrier of the `ceres` stage (optimizers/ceres/residuals.hpp): the hard
// separation of two boxes and its smooth lower bound, positions along a
// path, and the search for the instant of the least soft separation.
#pragma once

#include "optimizers/ceres/uav_models.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace deconflict::ceres_stage {

constexpr double kLn3 = 1.0986122886681098;

// A smooth lower bound of max over axes of (|d_a| − h_a), the separation of
// two boxes whose centres are d apart (positive iff they do not overlap):
// |d| is replaced by sqrt(d² + ε²) − ε ≤ |d| and the max by log-sum-exp
// minus its excess, which lies within `soft` below the max.
template <class T>
T soft_separation(const Vec<T>& d, const Vec3& h, double soft) {
  using std::exp;
  using std::log;
  using std::sqrt;
  const double eps = 0.1 * soft;
  Vec<T> z;
  for (int a = 0; a < 3; ++a) z[a] = sqrt(d[a] * d[a] + eps * eps) - eps - h[a];
  int top = 0;
  for (int a = 1; a < 3; ++a)
    if (value_of(z[a]) > value_of(z[top])) top = a;
  const double beta = kLn3 / soft;
  T sum(0.0);
  for (int a = 0; a < 3; ++a) sum += exp(beta * (z[a] - z[top]));
  return z[top] + log(sum) / beta - soft;
}

// Position at time t (a number, or a scalar that moves with x), hovering at
// the first and last point outside the path's span (Presence::always;
// callers handle in_flight).
template <class T, class S>
Vec<T> position_at(const Path<T>& p, const S& t) {
  if (value_of(t) <= value_of(p.front().t)) return p.front().p;
  if (value_of(t) >= value_of(p.back().t)) return p.back().p;
  std::size_t j = 0;
  while (j + 2 < p.size() && value_of(p[j + 1].t) <= value_of(t)) ++j;
  const T f = (T(t) - p[j].t) / (p[j + 1].t - p[j].t);
  Vec<T> q;
  for (int a = 0; a < 3; ++a) q[a] = p[j].p[a] + f * (p[j + 1].p[a] - p[j].p[a]);
  return q;
}

inline Path<double> values_of(const Path<double>& p) { return p; }
template <int N>
inline Path<double> values_of(const Path<ceres::Jet<double, N>>& p) {
  Path<double> v;
  for (const auto& k : p) v.push_back({k.t.a, {k.p[0].a, k.p[1].a, k.p[2].a}, k.derived});
  return v;
}

// A box of UAV a and a box of UAV b: the offset of their centres when both
// UAVs sit at the origin, and the sum of their half sizes. With the UAVs at
// qa and qb the boxes overlap iff |qa − qb + offset| < half on every axis.
struct BoxPair {
  Vec3 offset;
  Vec3 half;
};

inline std::vector<BoxPair> box_pairs(const UavModel& ua, const UavModel& ub) {
  std::vector<BoxPair> pairs;
  for (const Box& ba : ua.boxes)
    for (const Box& bb : ub.boxes) pairs.push_back({ba.center - bb.center, ba.half_size + bb.half_size});
  return pairs;
}

// max over axes of (|d_a| − h_a): positive iff two boxes d apart are apart.
inline double hard_separation(const Vec<double>& d, const Vec3& h) {
  return std::max({std::abs(d[0]) - h[0], std::abs(d[1]) - h[1], std::abs(d[2]) - h[2]});
}

template <class T>
Vec<T> offset_difference(const Vec<T>& qa, const Vec<T>& qb, const Vec3& offset) {
  return {qa[0] - qb[0] + offset[0], qa[1] - qb[1] + offset[1], qa[2] - qb[2] + offset[2]};
}

struct Interval {
  double begin;
  double end;
};

// The search for the soft closest approach: steps at most, the bracket
// around the hard one and the resolution, in softness-lengths of travel.
constexpr int kSearchSteps = 60;
constexpr double kBracket = 20.0;
constexpr double kResolution = 1e-3;

// Where a box pair is closest: the instant, the separation there, and
// whether the instant is a point of one of the paths (whose time moves with
// x, so the residual must follow it rather than stay at a fixed time).
struct Approach {
  double t = 0.0;
  double separation = std::numeric_limits<double>::infinity();
  int path = -1;  // 0: a point of a, 1: of b, -1: neither
  std::size_t knot = 0;
};

// The rate of change of soft_separation(d, h, soft) when the offset d moves
// at velocity v.
inline double soft_slope(const Vec<double>& d, const Vec<double>& v, const Vec3& h, double soft) {
  const double eps = 0.1 * soft;
  const double beta = kLn3 / soft;
  Vec<double> z;
  Vec<double> dz;
  for (int a = 0; a < 3; ++a) {
    const double root = std::sqrt(d[a] * d[a] + eps * eps);
    z[a] = root - eps - h[a];
    dz[a] = d[a] * v[a] / root;
  }
  const double top = std::max({z[0], z[1], z[2]});
  double sum = 0.0;
  double slope = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double w = std::exp(beta * (z[a] - top));
    sum += w;
    slope += w * dz[a];
  }
  return slope / sum;
}

// The offset between a box pair of two paths at an instant.
struct RelativeMotion {
  const Path<double>& a;
  const Path<double>& b;
  const Vec3& offset;
  Vec<double> at(double t) const { return offset_difference(position_at(a, t), position_at(b, t), offset); }
};

// lo, hi and every point of either path between them, in time order: the
// cuts between which the relative motion is linear.
inline std::vector<Approach> cuts_of(const Path<double>& pa, const Path<double>& pb, double lo, double hi) {
  std::vector<Approach> cuts{{lo}, {hi}};
  for (int which = 0; which < 2; ++which) {
    const Path<double>& p = which == 0 ? pa : pb;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p[k].t > lo && p[k].t < hi) cuts.push_back({p[k].t, 0.0, which, k});
  }
  std::sort(cuts.begin(), cuts.end(), [](const Approach& x, const Approach& y) { return x.t < y.t; });
  return cuts;
}

// The least hard separation and where: on piece c (between cuts c and
// c + 1), or at cut c (at_cut).
struct HardMinimum {
  double separation = std::numeric_limits<double>::infinity();
  double t = 0.0;
  std::size_t piece = 0;
  bool at_cut = true;
};

// The hard separation is convex and piecewise linear on each piece, least at
// an end, at a zero of an axis offset or where two axes' terms cross.
inline HardMinimum hard_minimum(const std::vector<Approach>& cuts, const RelativeMotion& motion, const Vec3& half,
                         double lo) {
  HardMinimum m;
  m.t = lo;
  const auto consider = [&](double value, double t, std::size_t c, bool cut) {
    if (value < m.separation) {
      m.separation = value;
      m.t = t;
      m.piece = c;
      m.at_cut = cut;
    }
  };
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double t0 = cuts[c].t;
    const double t1 = cuts[c + 1].t;
    const Vec<double> d0 = motion.at(t0);
    const Vec<double> d1 = motion.at(t1);
    consider(hard_separation(d0, half), t0, c, true);
    consider(hard_separation(d1, half), t1, c + 1, true);
    if (!(t1 > t0)) continue;
    Vec<double> v;
    for (int a = 0; a < 3; ++a) v[a] = d1[a] - d0[a];
    const auto inside = [&](double s) {
      if (s > 0.0 && s < 1.0)
        consider(hard_separation({d0[0] + s * v[0], d0[1] + s * v[1], d0[2] + s * v[2]}, half), t0 + s * (t1 - t0),
                 c, false);
    };
    for (int a = 0; a < 3; ++a)
      if (v[a] != 0.0) inside(-d0[a] / v[a]);
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        for (const double sa : {-1.0, 1.0})
          for (const double sb : {-1.0, 1.0}) {
            // sa·d_a(s) − h_a = sb·d_b(s) − h_b, d(s) = d0 + s·v
            const double slope = sa * v[a] - sb * v[b];
            if (slope != 0.0) inside((half[a] - half[b] - sa * d0[a] + sb * d0[b]) / slope);
          }
  }
  return m;
}

// The soft minimum on piece c (cuts[c] to cuts[c + 1], c + 1 a cut): where
// the slope changes sign, by the Illinois variant of regula falsi (the slope
// is monotone on a piece), starting from a bracket around hard_t when it
// holds the turn.
inline Approach soft_minimum(const std::vector<Approach>& cuts, std::size_t c, const RelativeMotion& motion, const Vec3& half,
                      double soft, double hard_t) {
  const double t0 = cuts[c].t;
  const double t1 = cuts[c + 1].t;
  const Vec<double> d0 = motion.at(t0);
  const Vec<double> d1 = motion.at(t1);
  Vec<double> v{0.0, 0.0, 0.0};
  if (t1 > t0)
    for (int a = 0; a < 3; ++a) v[a] = (d1[a] - d0[a]) / (t1 - t0);
  const auto offset = [&](double t) {
    return Vec<double>{d0[0] + (t - t0) * v[0], d0[1] + (t - t0) * v[1], d0[2] + (t - t0) * v[2]};
  };
  const auto slope = [&](double t) { return soft_slope(offset(t), v, half, soft); };
  Approach found{t0, 0.0, cuts[c].path, cuts[c].knot};  // rising from the start: least there
  double left = t0;
  double right = t1;
  double slope_left = slope(left);
  double slope_right = slope(right);
  // The soft function turns within a few softness-lengths of travel of
  // the hard kink: start from that bracket when it holds the turn.
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double reach = kBracket * soft / std::max(speed, 1e-12);
  const double resolution = kResolution * soft / std::max(speed, 1e-12);
  if (slope_left < 0.0 && slope_right > 0.0 && hard_t > t0 - reach && hard_t < t1 + reach) {
    const double a = std::max(t0, hard_t - reach);
    const double b = std::min(t1, hard_t + reach);
    const double slope_a = slope(a);
    const double slope_b = slope(b);
    if (slope_a < 0.0 && slope_b > 0.0) {
      left = a;
      right = b;
      slope_left = slope_a;
      slope_right = slope_b;
    }
  }
  if (t1 > t0 && slope_left < 0.0 && slope_right <= 0.0) {
    found = {t1, 0.0, cuts[c + 1].path, cuts[c + 1].knot};
  } else if (t1 > t0 && slope_left < 0.0) {
    int kept = 0;  // which side the last two steps kept: -1 left, +1 right
    double t = left;
    for (int k = 0; k < kSearchSteps && right - left > resolution; ++k) {
      t = std::clamp(right - slope_right * (right - left) / (slope_right - slope_left), left, right);
      const double st = slope(t);
      if (st == 0.0) break;
      if (st < 0.0) {
        left = t;
        slope_left = st;
        if (kept == -1) slope_right *= 0.5;
        kept = -1;
      } else {
        right = t;
        slope_right = st;
        if (kept == 1) slope_left *= 0.5;
        kept = 1;
      }
    }
    found = {t};
  }
  found.separation = soft_separation(offset(found.t), half, soft);
  return found;
}

// The instant in [lo, hi] at which the box pair's soft separation is least.
// Between consecutive points of the two paths (the cuts) the relative
// motion is linear and the soft separation convex in time, so each piece has
// one minimum: where its slope vanishes, or an end. The hard separation
// says which piece to search: the soft one lies within a fraction of the
// softness of it (the piece holding it, or both pieces beside the cut
// holding it). An end that is a point of a path is reported as such, since
// its time moves with x. hard_min, when given, receives the least hard
// separation.
inline Approach closest_approach(const Path<double>& pa, const Path<double>& pb, const BoxPair& bp, double lo, double hi,
                          double soft, double* hard_min = nullptr) {
  const std::vector<Approach> cuts = cuts_of(pa, pb, lo, hi);
  const RelativeMotion motion{pa, pb, bp.offset};
  const HardMinimum hard = hard_minimum(cuts, motion, bp.half, lo);
  if (hard_min) *hard_min = hard.separation;
  Approach best;
  const auto search = [&](std::size_t c) {
    if (c + 1 >= cuts.size()) return;
    const Approach found = soft_minimum(cuts, c, motion, bp.half, soft, hard.t);
    if (found.separation < best.separation) best = found;
  };
  if (hard.at_cut && hard.piece > 0) search(hard.piece - 1);
  search(hard.piece);
  return best;
}

struct SeparationSpec {
  double margin = 0.0;
  Presence presence = Presence::always;
};

// The time span in which two paths' UAVs are checked: where both exist, and
// beyond both paths' ends nothing moves any more.
inline Interval common_span(const Path<double>& pa, const Path<double>& pb, Presence presence) {
  if (presence == Presence::always)
    return {std::min(pa.front().t, pb.front().t), std::max(pa.back().t, pb.back().t)};
  return {std::max(pa.front().t, pb.front().t), std::min(pa.back().t, pb.back().t)};
}

// The offset of box pair bp at approach c: at a point of one path, the
// instant is that point's time, which moves with x.
template <class T>
Vec<T> difference_at(const Path<T>& pa, const Path<T>& pb, const Approach& c, const BoxPair& bp) {
  if (c.path == 0) return offset_difference(pa[c.knot].p, position_at(pb, pa[c.knot].t), bp.offset);
  if (c.path == 1) return offset_difference(position_at(pa, pb[c.knot].t), pb[c.knot].p, bp.offset);
  return offset_difference(position_at(pa, c.t), position_at(pb, c.t), bp.offset);
}

}  // namespace deconflict::ceres_stage
