#include "core/scenario.hpp"

namespace deconflict {

double UavSpec::route_length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) length += (waypoints[i] - waypoints[i - 1]).norm();
  return length;
}

bool Workspace::contains(const Vec3& p, double tolerance) const {
  return (p.array() >= min.array() - tolerance).all() && (p.array() <= max.array() + tolerance).all();
}

double Workspace::outside_distance(const Vec3& p) const {
  const Vec3 below = (min - p).cwiseMax(0.0);
  const Vec3 above = (p - max).cwiseMax(0.0);
  return (below + above).norm();
}

}  // namespace deconflict
