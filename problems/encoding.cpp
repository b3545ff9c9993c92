#include "problems/encoding.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict {

bool Bounds::contains(std::span<const double> x) const {
  if (x.size() != lower.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= lower[i] && x[i] <= upper[i])) return false;
  return true;
}

bool Bounds::snap(std::vector<double>& x) const {
  if (x.size() != lower.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double slack = 1e-9 * std::max({1.0, std::abs(lower[i]), std::abs(upper[i])});
    if (!(x[i] >= lower[i] - slack && x[i] <= upper[i] + slack)) return false;
    x[i] = std::clamp(x[i], lower[i], upper[i]);
  }
  return true;
}

bool same_plan(const Solution& a, const Solution& b, double tolerance) {
  if (a.trajectories.size() != b.trajectories.size()) return false;
  for (std::size_t i = 0; i < a.trajectories.size(); ++i) {
    const auto& pa = a.trajectories[i].points();
    const auto& pb = b.trajectories[i].points();
    if (pa.size() != pb.size()) return false;
    for (std::size_t j = 0; j < pa.size(); ++j)
      if (std::abs(pa[j].t - pb[j].t) > tolerance || (pa[j].p - pb[j].p).norm() > tolerance) return false;
  }
  return true;
}

std::optional<std::vector<double>> reproducing(const Encoding& encoding, std::vector<double> x,
                                               const Solution& solution) {
  if (!encoding.bounds().snap(x)) return std::nullopt;
  if (!same_plan(encoding.decode(x), solution)) return std::nullopt;
  return x;
}

std::vector<double> nominal_waypoint_times(const UavSpec& uav) {
  const double v = uav.nominal_speed();
  std::vector<double> times(uav.waypoints.size(), uav.start_time);
  for (std::size_t i = 1; i < uav.waypoints.size(); ++i)
    times[i] = times[i - 1] + (uav.waypoints[i] - uav.waypoints[i - 1]).norm() / v;
  times.back() = uav.eta;  // exact arrival, no rounding drift
  return times;
}

}  // namespace deconflict
