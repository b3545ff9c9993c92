// The terms of the `ceres` stage's surrogate cost (optimizers/ceres/module.cpp),
// as Ceres residuals: each variable UAV's length, speed changes, speed
// bounds and ETA, and the separation barrier of a pair of UAVs.
#pragma once

#include "optimizers/ceres/closest_approach.hpp"

#include "core/scenario.hpp"

#include <cmath>
#include <memory>
#include <vector>

namespace deconflict::ceres_stage {

constexpr double kSmoothLength = 1e-6;  // m: |v| is smoothed as sqrt(|v|² + this²)
constexpr double kSmoothTime = 1e-6;    // s: likewise |t_n − e|
constexpr double kSpeedRoom = 1e-3;     // derived speeds are kept this fraction inside their bounds

template <class T>
T hinge(const T& v) {
  return value_of(v) > 0.0 ? v : T(0.0);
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

}  // namespace deconflict::ceres_stage
