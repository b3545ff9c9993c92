// What a decoder templated on its scalar is written with, so that one
// decode serves two callers: the encoding itself on double, and code that
// needs derivatives on a number type that carries them (the Ceres stage, on
// ceres::Jet). Such a decoder branches on values only (value_of), so on
// double it computes exactly what a plain double decoder would, and on a
// derivative type the same values with their slopes. Nothing here depends
// on a derivative library: T needs arithmetic, sqrt and a ScalarValue.
#pragma once

#include "core/trajectory.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace deconflict {

// The value of a scalar, for branches. A number type with derivatives
// specialises it (the Ceres stage does for ceres::Jet).
template <class T>
struct ScalarValue;
template <>
struct ScalarValue<double> {
  static double of(double v) { return v; }
};
template <class T>
double value_of(const T& v) {
  return ScalarValue<T>::of(v);
}

// The shortest sector a decoder emits when a fixed time leaves it none: the
// sector's speed is then out of bounds and penalised; the arrival is not
// moved later to keep it in bounds.
inline constexpr double kMinSectorDuration = 1e-3;

template <class T>
using Place = std::array<T, 3>;

template <class T>
Place<T> lift(const Vec3& p) {
  return {T(p.x()), T(p.y()), T(p.z())};
}

// Summed in the order Eigen sums a Vec3's squared norm, so that on double
// this is (a - b).norm() to the bit.
template <class T>
T squared_distance(const Place<T>& a, const Place<T>& b) {
  const T dx = a[0] - b[0];
  const T dy = a[1] - b[1];
  const T dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

template <class T>
T distance(const Place<T>& a, const Place<T>& b) {
  using std::sqrt;
  return sqrt(squared_distance(a, b));
}

// A point of a decoded path. `derived` marks a point whose incoming sector's
// speed is no component of x but follows from a fixed time (a leg's or the
// route's end), so only the cost's speed penalty keeps it within bounds.
template <class T>
struct Knot {
  T t;
  Place<T> p;
  bool derived = false;
};

template <class T>
using Path = std::vector<Knot<T>>;

// A decoder writes one trajectory's points, in time order, into a sink:
// add() appends a point, replace_last() overwrites the last one. Two sinks:
// a Path of any scalar, and a Trajectory4D (double; the `derived` marks are
// dropped).
template <class T>
class PathSink {
 public:
  explicit PathSink(Path<T>& path) : path_(path) {}
  void add(const T& t, const Place<T>& p, bool derived) { path_.push_back({t, p, derived}); }
  void replace_last(const T& t, const Place<T>& p, bool derived) { path_.back() = {t, p, derived}; }

 private:
  Path<T>& path_;
};

class TrajectorySink {
 public:
  explicit TrajectorySink(Trajectory4D& trajectory) : points_(trajectory.points()) {}
  void add(double t, const Place<double>& p, bool /*derived*/) { points_.push_back({t, Vec3(p[0], p[1], p[2])}); }
  void replace_last(double t, const Place<double>& p, bool /*derived*/) {
    points_.back() = {t, Vec3(p[0], p[1], p[2])};
  }

 private:
  std::vector<Point4D>& points_;
};

}  // namespace deconflict
