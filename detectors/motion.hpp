// What every detector needs to follow UAVs through time: the span a pair is
// checked over under the scenario's presence rule, a forward-only cursor that
// gives a trajectory's position at non-decreasing times without searching,
// swept bounding boxes for prefilters, and a small buffer that keeps the hot
// loop off the heap for small inputs. Internal to detectors/.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/geometry.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "core/trajectory.hpp"

namespace deconflict::detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Slack added to prefilter boxes so that rounding (positions interpolated at
// different times by the prefilter and by the exact test) can never make a
// prefilter reject a pair the exact test would accept. Far below any
// separation that matters, far above the rounding of coordinates < 1e6 m.
inline constexpr double kPrefilterSlack = 1e-6;

// A closed time span; empty unless end > begin (an instant cannot hold an
// open overlap interval of positive length, so it is no conflict).
struct TimeSpan {
  double begin = 0.0;
  double end = 0.0;

  bool empty() const { return !(end > begin); }
};

// Where a UAV exists: the global horizon under Presence::always (it hovers at
// its first and last point outside its own span), its own [t_0, t_n] under
// Presence::in_flight.
inline TimeSpan presence_span(const Trajectory4D& traj, Presence presence, const Horizon& horizon) {
  if (presence == Presence::always) return {horizon.begin, horizon.end};
  return {traj.start_time(), traj.end_time()};
}

// The span over which a pair is checked: both UAVs exist throughout it.
inline TimeSpan pair_span(const Trajectory4D& a, const Trajectory4D& b, Presence presence, const Horizon& horizon) {
  if (presence == Presence::always) return {horizon.begin, horizon.end};
  return {std::max(a.start_time(), b.start_time()), std::min(a.end_time(), b.end_time())};
}

// Position along a trajectory for query times that never decrease, so a walk
// over many times costs O(points + queries) instead of a search per query.
// Before the first point and after the last it clamps (the hover of
// Presence::always; under in_flight callers never ask there). velocity[j] is
// the velocity on segment j (see Velocities), so no query divides.
class Cursor {
 public:
  Cursor(const Trajectory4D& traj, const Vec3* velocity)
      : points_(traj.points().data()), velocity_(velocity), count_(traj.size()) {}

  Vec3 at(double t) {
    while (next_ < count_ && points_[next_].t <= t) ++next_;
    if (next_ == 0) return points_[0].p;
    if (next_ == count_) return points_[count_ - 1].p;
    // points_[next_ - 1].t <= t < points_[next_].t: a segment of positive
    // duration even for malformed (non-increasing) time stamps.
    const Point4D& a = points_[next_ - 1];
    return a.p + (t - a.t) * velocity_[next_ - 1];
  }

  // Time of the first point strictly after the last query (infinity if none).
  double next_time() const { return next_ < count_ ? points_[next_].t : kInfinity; }

 private:
  const Point4D* points_;
  const Vec3* velocity_;
  std::size_t count_;
  std::size_t next_ = 0;
};

// An axis-aligned box by its corners.
struct Aabb {
  Vec3 lo;
  Vec3 hi;

  // Closed test: used only by prefilters, which must never reject a strict
  // overlap.
  bool overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
};

// Every position the envelope can take along the whole trajectory, hovers at
// both ends included (they sit at the first and last point).
inline Aabb swept_bounds(const Trajectory4D& traj, const Envelope& envelope) {
  Vec3 lo = traj.points().front().p;
  Vec3 hi = lo;
  for (const Point4D& q : traj.points()) {
    lo = lo.cwiseMin(q.p);
    hi = hi.cwiseMax(q.p);
  }
  const Vec3 slack = Vec3::Constant(kPrefilterSlack);
  return {lo + envelope.bounds().lo() - slack, hi + envelope.bounds().hi() + slack};
}

// n elements of T on the stack when n <= N, on the heap otherwise: the hot
// loop (a few UAVs, two-box envelopes) never allocates.
template <class T, std::size_t N>
class InlineBuffer {
 public:
  explicit InlineBuffer(std::size_t n) : size_(n) {
    if (n > N) {
      heap_.resize(n);
      data_ = heap_.data();
    } else {
      data_ = inline_.data();
    }
  }
  InlineBuffer(const InlineBuffer&) = delete;
  InlineBuffer& operator=(const InlineBuffer&) = delete;

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  std::size_t size() const { return size_; }

 private:
  std::array<T, N> inline_;
  std::vector<T> heap_;
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

// The velocity from a to b; zero for a segment without positive duration,
// which no cursor uses. Every walk computes it this way, so that two
// detectors agree to the last bit.
inline Vec3 segment_velocity(const Point4D& a, const Point4D& b) {
  const double dt = b.t - a.t;
  return dt > 0.0 ? Vec3((b.p - a.p) * (1.0 / dt)) : Vec3::Zero();
}

// The velocity of every segment of the first n trajectories, worked out once
// per call (on the stack for small inputs) so that cursors never divide. A
// segment without positive duration, which no cursor uses, gets zero.
class Velocities {
 public:
  Velocities(const Solution& solution, std::size_t n) : offset_(n + 1), velocity_(total_segments(solution, n)) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      offset_[i] = k;
      const std::vector<Point4D>& points = solution.trajectories[i].points();
      for (std::size_t j = 0; j + 1 < points.size(); ++j) {
        velocity_[k++] = segment_velocity(points[j], points[j + 1]);
      }
    }
    offset_[n] = k;
  }

  const Vec3* of(std::size_t i) const { return &velocity_[offset_[i]]; }

 private:
  static std::size_t total_segments(const Solution& solution, std::size_t n) {
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) total += solution.trajectories[i].segment_count();
    return total;
  }

  InlineBuffer<std::size_t, 33> offset_;
  InlineBuffer<Vec3, 64> velocity_;
};

// The UAVs a detector can check: those with a trajectory and an envelope.
// Solutions with fewer trajectories than UAVs are checked on the common part.
inline std::size_t checked_count(const Scenario& scenario, const Solution& solution) {
  return std::min(scenario.uavs.size(), solution.trajectories.size());
}
inline bool checkable(const Scenario& scenario, const Solution& solution, std::size_t i) {
  return !solution.trajectories[i].empty() && !scenario.uavs[i].envelope.empty();
}

}  // namespace deconflict::detail
