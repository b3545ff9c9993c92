// The `ceres` stage proper (optimizers/ceres/adapter.hpp): the module
// deconflict_ceres.so, the only code that includes Ceres' headers or links
// libceres. It links no deconflict library: it binds to the loading
// program's, and exports only its entry points.
#include "optimizers/ceres/internal.hpp"
#include "optimizers/ceres/adapter.hpp"

#include "detectors/exact.hpp"
#include "problems/uav_decoder.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <vector>

namespace deconflict {

// A Jet's value, for the branches of the decoders and of the surrogate
// (problems/scalar_path.hpp).
template <int N>
struct ScalarValue<ceres::Jet<double, N>> {
  static double of(const ceres::Jet<double, N>& v) { return v.a; }
};

namespace {

// A place, an offset or a velocity (the decoders' Place).
template <class T>
using Vec = Place<T>;

// ---------------------------------------------------------------------------
// How each UAV's trajectory follows from its block of x: the encoding's own
// decoder (problems/uav_decoder.hpp) for a variable UAV, run on double or on
// Jets; its nominal trajectory for any other.

struct UavModel {
  std::optional<UavDecoder> decoder;  // none: the UAV is fixed
  std::size_t offset = 0;             // first index of its block in x
  std::size_t size = 0;               // length of its block (0 when fixed)
  double eta = 0.0;
  double nominal_speed = 0.0;
  double speed_min = 0.0;
  double speed_max = 0.0;
  Trajectory4D nominal;
  std::size_t max_segments = 0;
  std::vector<Box> boxes;
};

// block: the UAV's block of x (unused for a fixed UAV).
template <class T>
void decode_path(const UavModel& u, const T* block, Path<T>& out) {
  out.clear();
  if (u.decoder) {
    PathSink<T> sink(out);
    decode_uav(*u.decoder, block, sink);
    return;
  }
  for (const Point4D& q : u.nominal.points()) out.push_back({T(q.t), lift<T>(q.p)});
}

using Models = std::vector<UavModel>;

UavModel base_model(const UavSpec& uav, const Trajectory4D& nominal) {
  UavModel u;
  u.eta = uav.eta;
  u.nominal_speed = uav.nominal_speed();
  u.speed_min = uav.speed_min;
  u.speed_max = uav.speed_max;
  u.boxes = uav.envelope.boxes();
  u.nominal = nominal;
  u.max_segments = nominal.segment_count();
  return u;
}

// Nothing when the encoding's decode is not templated on the scalar.
std::optional<Models> build_models(const Problem& problem) {
  const Scenario& sc = problem.scenario();
  const Solution nominal = nominal_plan(sc);
  Models models;
  for (std::size_t i = 0; i < sc.uavs.size(); ++i) models.push_back(base_model(sc.uavs[i], nominal.trajectories[i]));
  std::size_t dimension = 0;
  for (const UavDecoder& d : problem.encoding().uav_decoders()) {
    UavModel& u = models[static_cast<std::size_t>(d.uav)];
    u.offset = d.offset;
    u.size = d.size();
    u.max_segments = d.max_segments();
    u.decoder = d;
    dimension += u.size;
  }
  if (dimension != problem.dimension()) return std::nullopt;
  return models;
}

std::vector<Path<double>> decode_all(const Models& models, std::span<const double> x) {
  std::vector<Path<double>> paths(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) decode_path(models[i], x.data() + models[i].offset, paths[i]);
  return paths;
}

// ---------------------------------------------------------------------------
// The surrogate.

constexpr double kSmoothLength = 1e-6;  // m: |v| is smoothed as sqrt(|v|² + this²)
constexpr double kSmoothTime = 1e-6;    // s: likewise |t_n − e|
constexpr double kSpeedRoom = 1e-3;     // derived speeds are kept this fraction inside their bounds
constexpr double kLn3 = 1.0986122886681098;

template <class T>
T hinge(const T& v) {
  return value_of(v) > 0.0 ? v : T(0.0);
}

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

// Length, speed changes, derived speeds' bounds and ETA of one variable UAV,
// as residuals whose halved squares are the cost's own terms:
// sqrt(2·|seg|) per segment (|seg| ≥ kSmoothLength, so the root is smooth),
// sqrt(2k)·(u_j − u_{j−1}), sqrt(2W)·(excess of a derived speed), and
// sqrt(2·w_eta·|t_n − e|) (smoothed at 0).
class UavTerm {
 public:
  UavTerm(std::shared_ptr<const Models> models, std::size_t uav, const CostParams& cost, double weight)
      : models_(std::move(models)), uav_(uav), speed_scale_(std::sqrt(2.0 * cost.k)),
        eta_scale_(2.0 * cost.eta_weight), penalty_scale_(std::sqrt(2.0 * weight)) {}

  int residuals() const { return static_cast<int>(kPerSegment * model().max_segments + 1); }

  template <class T>
  bool operator()(T const* const* x, T* r) const {
    using std::sqrt;
    const UavModel& u = model();
    Path<T> path;
    decode_path(u, x[0], path);
    const std::size_t segments = path.size() - 1;
    T previous(u.nominal_speed);
    for (std::size_t j = 0; j < u.max_segments; ++j) {
      T* rj = r + kPerSegment * j;
      for (std::size_t k = 0; k < kPerSegment; ++k) rj[k] = T(0.0);
      if (j >= segments) continue;
      Vec<T> d;
      for (int a = 0; a < 3; ++a) d[a] = path[j + 1].p[a] - path[j].p[a];
      const T length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + kSmoothLength * kSmoothLength);
      // A hover has no speed: the smoothing is taken off again.
      const T speed = (length - kSmoothLength) / (path[j + 1].t - path[j].t);
      rj[0] = sqrt(2.0 * length);
      rj[1] = speed_scale_ * (speed - previous);
      previous = speed;
      if (path[j + 1].derived && value_of(length) - kSmoothLength > kHoverLength)
        rj[2] = penalty_scale_ * (hinge(speed - u.speed_max * (1.0 - kSpeedRoom)) +
                                  hinge(T(u.speed_min * (1.0 + kSpeedRoom)) - speed));
    }
    const T late = path.back().t - u.eta;
    r[kPerSegment * u.max_segments] = sqrt(eta_scale_ * sqrt(late * late + kSmoothTime * kSmoothTime));
    return true;
  }

 private:
  static constexpr std::size_t kPerSegment = 3;

  const UavModel& model() const { return (*models_)[uav_]; }

  std::shared_ptr<const Models> models_;
  std::size_t uav_;
  double speed_scale_;
  double eta_scale_;
  double penalty_scale_;
};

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

Path<double> values_of(const Path<double>& p) { return p; }
template <int N>
Path<double> values_of(const Path<ceres::Jet<double, N>>& p) {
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

std::vector<BoxPair> box_pairs(const UavModel& ua, const UavModel& ub) {
  std::vector<BoxPair> pairs;
  for (const Box& ba : ua.boxes)
    for (const Box& bb : ub.boxes) pairs.push_back({ba.center - bb.center, ba.half_size + bb.half_size});
  return pairs;
}

// max over axes of (|d_a| − h_a): positive iff two boxes d apart are apart.
double hard_separation(const Vec<double>& d, const Vec3& h) {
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
double soft_slope(const Vec<double>& d, const Vec<double>& v, const Vec3& h, double soft) {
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
std::vector<Approach> cuts_of(const Path<double>& pa, const Path<double>& pb, double lo, double hi) {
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
HardMinimum hard_minimum(const std::vector<Approach>& cuts, const RelativeMotion& motion, const Vec3& half,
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
Approach soft_minimum(const std::vector<Approach>& cuts, std::size_t c, const RelativeMotion& motion, const Vec3& half,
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
Approach closest_approach(const Path<double>& pa, const Path<double>& pb, const BoxPair& bp, double lo, double hi,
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
Interval common_span(const Path<double>& pa, const Path<double>& pb, Presence presence) {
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

// The separation barrier, as a residual: ½r² = μ/(2s²) with μ = margin³, so
// that where the cost pulls with a slope of about 1 (a metre of path per
// metre) the barrier holds the pair about `margin` apart. A hinge penalty
// would be flat until crossed, so the descent would learn of a pair only
// after running into it; the barrier's slope warns it of every pair that is
// close. Below kBarrierFloor·margin the residual goes on along its tangent,
// so a conflicting start or trial step has a finite cost that falls as the
// pair separates.
constexpr double kBarrierFloor = 0.05;
constexpr double kSoftness = 0.1;  // soft_separation's smoothing, as a fraction of the margin

template <class T>
T barrier(const T& s, double margin) {
  const double root_mu = margin * std::sqrt(margin);
  const double floor = kBarrierFloor * margin;
  if (value_of(s) > floor) return root_mu / s;
  return root_mu * (2.0 * floor - s) / (floor * floor);
}

// For UAVs a and b, one barrier residual per box pair and time window, on
// the least soft separation within the window. The instant of that minimum
// is found anew at every evaluation and held fixed for the derivatives: at
// an interior minimum the slope in time is zero, so (Danskin) this is the
// derivative of the minimum itself; a minimum at a point of a path follows
// that point's time. At least one of the two UAVs is variable; blocks come
// in order a, b.
class PairTerm {
 public:
  PairTerm(std::shared_ptr<const Models> models, std::size_t a, std::size_t b, std::vector<Interval> windows,
           const SeparationSpec& spec)
      : models_(std::move(models)), a_(a), b_(b), windows_(std::move(windows)),
        pairs_(box_pairs((*models_)[a_], (*models_)[b_])), spec_(spec) {}

  int residuals() const { return static_cast<int>(windows_.size() * pairs_.size()); }

  template <class T>
  bool operator()(T const* const* x, T* r) const {
    const UavModel& ua = (*models_)[a_];
    const UavModel& ub = (*models_)[b_];
    std::size_t block = 0;
    Path<T> pa;
    Path<T> pb;
    decode_path(ua, ua.size > 0 ? x[block++] : nullptr, pa);
    decode_path(ub, ub.size > 0 ? x[block++] : nullptr, pb);
    const Path<double> va = values_of(pa);
    const Path<double> vb = values_of(pb);
    const Interval span = common_span(va, vb, spec_.presence);
    for (const Interval& w : windows_) {
      const double lo = std::max(w.begin, span.begin);
      const double hi = std::min(w.end, span.end);
      for (const BoxPair& bp : pairs_) {
        *r = T(0.0);
        if (lo <= hi) {
          const Vec<T> d = difference_at(pa, pb, closest_approach(va, vb, bp, lo, hi, kSoftness * spec_.margin), bp);
          *r = barrier(soft_separation(d, bp.half, kSoftness * spec_.margin), spec_.margin);
        }
        ++r;
      }
    }
    return true;
  }

 private:
  std::shared_ptr<const Models> models_;
  std::size_t a_;
  std::size_t b_;
  std::vector<Interval> windows_;
  std::vector<BoxPair> pairs_;
  SeparationSpec spec_;
};

// ---------------------------------------------------------------------------
// The time windows of a pair.

constexpr double kScanStep = 0.05;  // s between the instants at which nearness is checked
constexpr int kMaxScan = 20000;

// [begin, end] cut into windows so that each time a and b come within p.near
// of each other (widened by p.window) is a window of its own, and so is each
// stretch between: separate approaches get residuals of their own, and an
// approach that appears while polishing is still watched.
std::vector<Interval> pair_windows(const UavModel& ua, const Path<double>& pa, const UavModel& ub,
                                   const Path<double>& pb, double begin, double end, const CeresParams& p) {
  const double span = end - begin;
  const int steps = std::clamp(static_cast<int>(std::ceil(span / kScanStep)), 1, kMaxScan);
  const std::vector<BoxPair> pairs = box_pairs(ua, ub);
  std::vector<Interval> near;
  for (int s = 0; s <= steps; ++s) {
    const double t = begin + span * s / steps;
    const Vec<double> qa = position_at(pa, t);
    const Vec<double> qb = position_at(pb, t);
    double closest = std::numeric_limits<double>::infinity();
    for (const BoxPair& bp : pairs)
      closest = std::min(closest, hard_separation(offset_difference(qa, qb, bp.offset), bp.half));
    if (closest >= p.near) continue;
    const Interval w{t - span / steps - p.window, t + span / steps + p.window};
    if (!near.empty() && w.begin <= near.back().end)
      near.back().end = w.end;
    else
      near.push_back(w);
  }
  // The first and last windows reach out for ever, so lateness cannot move
  // anything out of sight.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Interval> windows;
  double from = -inf;
  for (const Interval& w : near) {
    if (w.begin > from) windows.push_back({from, w.begin});
    windows.push_back({std::max(from, w.begin), w.end});
    from = w.end;
  }
  windows.push_back({from, inf});
  return windows;
}

// ---------------------------------------------------------------------------
// One solve: L-BFGS (Ceres' GradientProblemSolver) on the surrogate, in
// variables θ with x = lo + (hi − lo)·(1 + sin θ)/2, so every iterate is
// within the bounds.

constexpr int kStride = 4;  // derivatives per pass: one waypoint and its speed
constexpr double kTolerance = 1e-12;
constexpr double kClearanceShare = 0.5;
constexpr double kLeastMargin = 1e-7;  // m: below this the barrier's softness reaches rounding
// A start on a bound is moved this fraction of the half width inside, where
// sin has a slope, so the component can still leave the bound.
constexpr double kBoundNudge = 1e-6;

// One term of the surrogate and where its parameter blocks start in x.
struct Term {
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<std::size_t> offsets;
};

class Surrogate final : public ceres::FirstOrderFunction {
 public:
  Surrogate(std::vector<Term> terms, const Bounds& bounds) : terms_(std::move(terms)), bounds_(bounds) {}

  void to_x(const double* theta, std::vector<double>& x) const {
    x.resize(bounds_.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      x[k] = bounds_.lower[k] + (bounds_.upper[k] - bounds_.lower[k]) * 0.5 * (1.0 + std::sin(theta[k]));
  }

  std::vector<double> to_theta(const std::vector<double>& x) const {
    std::vector<double> theta(x.size(), 0.0);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double width = bounds_.upper[k] - bounds_.lower[k];
      if (!(width > 0.0)) continue;
      const double unit = 2.0 * (x[k] - bounds_.lower[k]) / width - 1.0;
      theta[k] = std::asin(std::clamp(unit, -1.0 + kBoundNudge, 1.0 - kBoundNudge));
    }
    return theta;
  }

  // ½Σr² over the terms and its gradient, by the chain rule through x(θ).
  bool Evaluate(const double* theta, double* cost, double* gradient) const override {
    std::vector<double>& x = scratch_x_;
    to_x(theta, x);
    std::vector<double>& g = scratch_g_;
    g.assign(x.size(), 0.0);
    *cost = 0.0;
    for (const Term& term : terms_) {
      const std::vector<int>& sizes = term.cost->parameter_block_sizes();
      std::vector<const double*> blocks;
      for (const std::size_t offset : term.offsets) blocks.push_back(x.data() + offset);
      residuals_.resize(static_cast<std::size_t>(term.cost->num_residuals()));
      jacobians_.resize(sizes.size());
      std::vector<double*> jacobian_ptrs;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        jacobians_[b].resize(residuals_.size() * static_cast<std::size_t>(sizes[b]));
        jacobian_ptrs.push_back(jacobians_[b].data());
      }
      if (!term.cost->Evaluate(blocks.data(), residuals_.data(), gradient ? jacobian_ptrs.data() : nullptr))
        return false;
      for (const double r : residuals_) *cost += 0.5 * r * r;
      if (!gradient) continue;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        const auto size = static_cast<std::size_t>(sizes[b]);
        for (std::size_t i = 0; i < residuals_.size(); ++i)
          for (std::size_t c = 0; c < size; ++c) g[term.offsets[b] + c] += jacobians_[b][i * size + c] * residuals_[i];
      }
    }
    if (gradient)
      for (std::size_t k = 0; k < x.size(); ++k)
        gradient[k] = g[k] * (bounds_.upper[k] - bounds_.lower[k]) * 0.5 * std::cos(theta[k]);
    return std::isfinite(*cost);
  }

  int NumParameters() const override { return static_cast<int>(bounds_.size()); }

 private:
  std::vector<Term> terms_;
  const Bounds& bounds_;
  // Evaluate() is const for Ceres; these only spare allocations.
  mutable std::vector<double> scratch_x_;
  mutable std::vector<double> scratch_g_;
  mutable std::vector<double> residuals_;
  mutable std::vector<std::vector<double>> jacobians_;
};

template <class Functor>
Term make_term(Functor* functor, const Models& models, std::initializer_list<std::size_t> uavs) {
  auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<Functor, kStride>>(functor);
  Term term;
  for (const std::size_t i : uavs)
    if (models[i].size > 0) {
      cost->AddParameterBlock(static_cast<int>(models[i].size));
      term.offsets.push_back(models[i].offset);
    }
  cost->SetNumResiduals(functor->residuals());
  term.cost = std::move(cost);
  return term;
}

// The least hard separation of any box pair of a and b in their windows.
double pair_clearance(const UavModel& ua, const Path<double>& pa, const UavModel& ub, const Path<double>& pb,
                      const std::vector<Interval>& windows, Presence presence) {
  const Interval span = common_span(pa, pb, presence);
  double clearance = std::numeric_limits<double>::infinity();
  for (const Interval& w : windows) {
    const double lo = std::max(w.begin, span.begin);
    const double hi = std::min(w.end, span.end);
    if (lo > hi) continue;
    for (const BoxPair& bp : box_pairs(ua, ub)) {
      double hard = 0.0;
      closest_approach(pa, pb, bp, lo, hi, 1.0, &hard);
      clearance = std::min(clearance, hard);
    }
  }
  return clearance;
}

// The surrogate's terms around x: one per variable UAV, one per pair with a
// variable UAV, its windows cut where the pair is near in the solution of x.
// The barrier's margin is at most kClearanceShare of the closest approach of
// x: a barrier wider than the gap x already keeps would only push it apart.
std::vector<Term> surrogate_terms(const std::shared_ptr<const Models>& models, std::span<const double> x,
                                  const Scenario& sc, double margin, const CeresParams& p) {
  std::vector<Term> terms;
  for (std::size_t i = 0; i < models->size(); ++i)
    if ((*models)[i].size > 0) terms.push_back(make_term(new UavTerm(models, i, sc.cost, p.weight), *models, {i}));
  const std::vector<Path<double>> paths = decode_all(*models, x);
  double begin = std::numeric_limits<double>::infinity();
  double end = -begin;
  for (const Path<double>& path : paths) {
    begin = std::min(begin, path.front().t);
    end = std::max(end, path.back().t);
  }
  struct Watched {
    std::size_t a;
    std::size_t b;
    std::vector<Interval> windows;
  };
  std::vector<Watched> watched;
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < models->size(); ++a)
    for (std::size_t b = a + 1; b < models->size(); ++b) {
      const UavModel& ua = (*models)[a];
      const UavModel& ub = (*models)[b];
      if ((ua.size == 0 && ub.size == 0) || ua.boxes.empty() || ub.boxes.empty()) continue;
      watched.push_back({a, b, pair_windows(ua, paths[a], ub, paths[b], begin, end, p)});
      clearance = std::min(clearance, pair_clearance(ua, paths[a], ub, paths[b], watched.back().windows, sc.presence));
    }
  if (clearance > 0.0) margin = std::max(kLeastMargin, std::min(margin, kClearanceShare * clearance));
  const SeparationSpec spec{margin, sc.presence};
  for (Watched& w : watched)
    terms.push_back(make_term(new PairTerm(models, w.a, w.b, std::move(w.windows), spec), *models, {w.a, w.b}));
  return terms;
}

// Hands iterates to the Run: only conflict-free ones (by the exact
// detector, whichever detector the problem uses) while the incumbent is
// feasible, since nothing else can be accepted. Each is one evaluation.
class Offerer {
 public:
  // The start was judged already.
  Offerer(Run& run, std::vector<double> start) : run_(run), last_(std::move(start)) {}

  void offer(const std::vector<double>& x) {
    if (x == last_) return;
    last_ = x;
    run_.problem().encoding().decode_into(x, scratch_);
    conflict_free_ = !exact_.any_conflict(run_.problem().scenario(), scratch_);
    if (conflict_free_ || !run_.best().evaluation.feasible) run_.evaluate(x);
  }
  bool conflict_free() const { return conflict_free_; }

 private:
  Run& run_;
  std::vector<double> last_;
  Solution scratch_;
  ExactDetector exact_;
  bool conflict_free_ = true;
};

// Offers every accepted iterate (the anytime trace shows the polish as it
// goes) and stops Ceres once the run is done.
class OfferIterates final : public ceres::IterationCallback {
 public:
  OfferIterates(Run& run, Offerer& offerer, const Surrogate& surrogate, const std::vector<double>& theta)
      : run_(run), offerer_(offerer), surrogate_(surrogate), theta_(theta) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0 && summary.step_is_successful) {
      surrogate_.to_x(theta_.data(), x_);
      offerer_.offer(x_);
    }
    return run_.done() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  Run& run_;
  Offerer& offerer_;
  const Surrogate& surrogate_;
  const std::vector<double>& theta_;
  std::vector<double> x_;
};

// Polishes from x with the given margin; true when the last iterate offered
// was conflict-free (or nothing was offered).
bool polish_once(Run& run, const std::shared_ptr<const Models>& models, const std::vector<double>& x,
                 double margin, const CeresParams& p) {
  ceres::GradientProblemSolver::Options options;
  options.logging_type = ceres::SILENT;
  // Each accepted step costs at most one evaluation of the true cost.
  options.max_num_iterations = static_cast<int>(std::min<long long>(p.iterations, run.evaluations_left()));
  if (const auto& limit = run.budget().time_s) options.max_solver_time_in_seconds = *limit - run.elapsed();
  if (options.max_num_iterations <= 0 || options.max_solver_time_in_seconds <= 0.0) return true;
  // Ceres' defaults stop a creeping descent along a barrier long before it
  // arrives; the true cost, not these tolerances, decides what is kept.
  options.function_tolerance = kTolerance;
  options.parameter_tolerance = kTolerance;
  options.update_state_every_iteration = true;

  const Bounds& bounds = run.problem().bounds();
  auto* surrogate = new Surrogate(surrogate_terms(models, x, run.problem().scenario(), margin, p), bounds);
  const ceres::GradientProblem problem(surrogate);  // owns surrogate
  std::vector<double> theta = surrogate->to_theta(x);
  std::vector<double> start;
  surrogate->to_x(theta.data(), start);
  Offerer offerer(run, x);
  offerer.offer(start);  // the nudged start, if a bound moved it
  OfferIterates callback(run, offerer, *surrogate, theta);
  options.callbacks.push_back(&callback);

  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, theta.data(), &summary);
  // A step accepted in the iteration that converged gets no callback.
  std::vector<double> last;
  surrogate->to_x(theta.data(), last);
  offerer.offer(last);
  return offerer.conflict_free();
}

// Below this relative gain a solve counts as a miss: the scheme has converged.
constexpr double kMinGain = 1e-7;

// The stage on a run whose problem has variables (CeresPolish::run).
void polish(Run& run, const std::vector<Seed>& seeds, const CeresParams& p) {
  std::optional<Models> models = build_models(run.problem());
  if (!models) return;  // an encoding without a templated decode
  const auto shared = std::make_shared<const Models>(std::move(*models));

  std::vector<double> start;
  if (run.best().x) {
    start = *run.best().x;
  } else {
    for (const Seed& seed : seeds)
      if (seed.x) {
        start = *seed.x;
        break;
      }
  }
  if (start.empty()) return;  // nothing to polish

  double margin = p.margin;
  int misses = 0;
  while (!run.done()) {
    const double before = run.best().evaluation.cost;
    const bool conflict_free = polish_once(run, shared, start, margin, p);
    run.end_iteration();
    const double after = run.best().evaluation.cost;
    if (after < before && run.best().x) start = *run.best().x;
    if (after < before - kMinGain * std::abs(before)) {
      misses = 0;
      margin = std::max(p.min_margin, margin * p.shrink);
      continue;
    }
    if (++misses >= p.patience) break;
    // A conflicting result asks for more room; a clean one that did not win
    // may have been held back by the margin.
    margin = conflict_free ? std::max(p.min_margin, margin * p.shrink) : margin / p.shrink;
  }
}

// What the surrogate's terms decode, on the Jets Ceres differentiates them
// with (each component of x seeds one derivative), reduced to values.
std::optional<Solution> decode(const Problem& problem, std::span<const double> x) {
  const std::optional<Models> models = build_models(problem);
  if (!models || x.size() != problem.dimension()) return std::nullopt;
  using Jet = ceres::Jet<double, kStride>;
  std::vector<Jet> jets;
  for (std::size_t k = 0; k < x.size(); ++k) jets.emplace_back(x[k], static_cast<int>(k % kStride));
  Solution s;
  for (const UavModel& u : *models) {
    Path<Jet> path;
    decode_path(u, jets.data() + u.offset, path);
    Trajectory4D traj;
    for (const Knot<double>& k : values_of(path)) traj.push_back(k.t, Vec3(k.p[0], k.p[1], k.p[2]));
    s.trajectories.push_back(std::move(traj));
  }
  return s;
}

}  // namespace

}  // namespace deconflict

// The module's entry points, looked up by name (optimizers/ceres/internal.hpp);
// everything else in the module is hidden.
#define DECONFLICT_MODULE_ENTRY extern "C" __attribute__((visibility("default")))

DECONFLICT_MODULE_ENTRY void deconflict_ceres_run(deconflict::Run& run, const std::vector<deconflict::Seed>& seeds,
                                                  const deconflict::CeresParams& params) {
  deconflict::polish(run, seeds, params);
}

DECONFLICT_MODULE_ENTRY std::optional<deconflict::Solution> deconflict_ceres_decode(const deconflict::Problem& problem,
                                                                                    std::span<const double> x) {
  return deconflict::decode(problem, x);
}
