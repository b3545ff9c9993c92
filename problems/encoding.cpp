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
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!snap(i, x[i])) return false;
  return true;
}

bool Bounds::snap(std::size_t i, double& v) const {
  const double slack = 1e-9 * std::max({1.0, std::abs(lower[i]), std::abs(upper[i])});
  if (!(v >= lower[i] - slack && v <= upper[i] + slack)) return false;
  v = std::clamp(v, lower[i], upper[i]);
  return true;
}

bool same_flight(const Trajectory4D& a, const Trajectory4D& b, double tolerance) {
  const auto& pa = a.points();
  const auto& pb = b.points();
  if (pa.size() != pb.size()) return false;
  for (std::size_t j = 0; j < pa.size(); ++j)
    if (std::abs(pa[j].t - pb[j].t) > tolerance || (pa[j].p - pb[j].p).norm() > tolerance) return false;
  return true;
}

bool same_plan(const Solution& a, const Solution& b, double tolerance) {
  if (a.trajectories.size() != b.trajectories.size()) return false;
  for (std::size_t i = 0; i < a.trajectories.size(); ++i)
    if (!same_flight(a.trajectories[i], b.trajectories[i], tolerance)) return false;
  return true;
}

std::optional<std::vector<double>> Encoding::encode_preferring(const Solution& preferred,
                                                               const Solution& fallback) const {
  if (preferred.trajectories.size() != fallback.trajectories.size()) return std::nullopt;
  Solution mixed = fallback;
  for (const int i : variables()) {
    const auto u = static_cast<std::size_t>(i);
    Solution probe = fallback;
    probe.trajectories[u] = preferred.trajectories[u];
    if (encode(probe)) mixed.trajectories[u] = preferred.trajectories[u];
  }
  return encode(mixed);
}

namespace {

// Appends decoder d's block read off `trajectory` when it holds it.
bool append_block(const Bounds& bounds, const UavDecoder& d, const Trajectory4D& trajectory, const BlockReader& read,
                  std::size_t k, std::vector<double>& x, Trajectory4D& decoded) {
  const std::size_t begin = x.size();
  const auto undo = [&] {
    x.resize(begin);
    return false;
  };
  if (begin != d.offset || !read(k, trajectory.points(), x) || x.size() != begin + d.size()) return undo();
  for (std::size_t i = begin; i < x.size(); ++i)
    if (!bounds.snap(i, x[i])) return undo();
  decoded.points().clear();
  TrajectorySink sink(decoded);
  decode_uav(d, x.data() + begin, sink);
  return same_flight(decoded, trajectory) || undo();
}

}  // namespace

std::optional<std::vector<double>> encode_by_blocks(const Bounds& bounds, std::span<const UavDecoder> decoders,
                                                    const Solution& nominal, const Solution& preferred,
                                                    const Solution& fallback, const BlockReader& read) {
  const std::size_t n = nominal.trajectories.size();
  if (preferred.trajectories.size() != n || fallback.trajectories.size() != n) return std::nullopt;
  std::vector<double> x;
  x.reserve(bounds.size());
  Trajectory4D decoded;
  std::size_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (next < decoders.size() && decoders[next].uav == static_cast<int>(i)) {
      const UavDecoder& d = decoders[next];
      if (!append_block(bounds, d, preferred.trajectories[i], read, next, x, decoded) &&
          !append_block(bounds, d, fallback.trajectories[i], read, next, x, decoded))
        return std::nullopt;
      ++next;
    } else if (!same_flight(preferred.trajectories[i], nominal.trajectories[i]) &&
               !same_flight(fallback.trajectories[i], nominal.trajectories[i])) {
      return std::nullopt;
    }
  }
  if (next != decoders.size() || x.size() != bounds.size()) return std::nullopt;
  return x;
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
