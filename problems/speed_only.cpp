#include "problems/speed_only.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict {

SpeedOnlyEncoding::SpeedOnlyEncoding(Scenario scenario, std::vector<int> variables, int sectors_per_leg)
    : variables_(std::move(variables)), sectors_(sectors_per_leg) {
  if (sectors_ < 1) throw InputError("speed-only: sectors per leg must be at least 1");
  nominal_ = nominal_plan(scenario);
  for (const int i : variables_) {
    const UavSpec& uav = scenario.uavs[static_cast<std::size_t>(i)];
    decoders_.push_back({i, bounds_.size(), sectors_of(uav)});
    for (std::size_t s = 0; s < decoders_.back().size(); ++s) {
      bounds_.lower.push_back(uav.speed_min);
      bounds_.upper.push_back(uav.speed_max);
    }
  }
}

SpeedOnlyUav SpeedOnlyEncoding::sectors_of(const UavSpec& uav) const {
  SpeedOnlyUav u{uav.start_time, uav.eta, {uav.waypoints.front()}, {}};
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    const Vec3& a = uav.waypoints[l];
    const Vec3& b = uav.waypoints[l + 1];
    if ((b - a).norm() == 0.0) continue;
    for (int s = 1; s <= sectors_; ++s) {
      const Vec3 end = s == sectors_ ? b : Vec3(a + (b - a) * s / sectors_);
      u.lengths.push_back((end - u.places.back()).norm());
      u.places.push_back(end);
    }
  }
  return u;
}

void SpeedOnlyEncoding::decode_into(std::span<const double> x, Solution& out) const {
  decode_plan(decoders_, nominal_, x, out);
}

bool SpeedOnlyEncoding::extract_uav(std::size_t k, const std::vector<Point4D>& q, std::vector<double>& x) const {
  const UavDecoder& d = decoders_[k];
  if (q.size() != d.max_segments() + 1) return false;
  for (std::size_t s = 0; s < d.size(); ++s) x.push_back((q[s + 1].p - q[s].p).norm() / (q[s + 1].t - q[s].t));
  return true;
}

std::optional<std::vector<double>> SpeedOnlyEncoding::encode(const Solution& solution) const {
  if (solution.trajectories.size() != nominal_.trajectories.size()) return std::nullopt;
  std::vector<double> x;
  x.reserve(bounds_.size());
  for (std::size_t k = 0; k < decoders_.size(); ++k)
    if (!extract_uav(k, solution.trajectories[static_cast<std::size_t>(decoders_[k].uav)].points(), x))
      return std::nullopt;
  return reproducing(*this, std::move(x), solution);
}

std::optional<std::vector<double>> SpeedOnlyEncoding::encode_preferring(const Solution& preferred,
                                                                        const Solution& fallback) const {
  return encode_by_blocks(bounds_, decoders_, nominal_, preferred, fallback,
                          [this](std::size_t k, const std::vector<Point4D>& q, std::vector<double>& x) {
                            return extract_uav(k, q, x);
                          });
}

}  // namespace deconflict
