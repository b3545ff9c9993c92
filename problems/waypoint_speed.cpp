#include "problems/waypoint_speed.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict {

namespace {

bool empty_leg(const UavSpec& uav, std::size_t leg) { return uav.waypoints[leg + 1] == uav.waypoints[leg]; }

}  // namespace

WaypointSpeedEncoding::WaypointSpeedEncoding(Scenario scenario, EncodingLayout layout, int waypoints_per_leg)
    : scenario_(std::move(scenario)), layout_(std::move(layout)), m_(waypoints_per_leg) {
  if (m_ < 1) throw InputError("waypoint-speed: waypoints per leg must be at least 1");
  if (layout_.legs.size() != layout_.variables.size())
    throw InputError("waypoint-speed: one list of legs per variable UAV is needed");
  nominal_ = nominal_plan(scenario_);
  const Workspace& ws = scenario_.workspace;
  for (std::size_t k = 0; k < layout_.variables.size(); ++k) {
    const UavSpec& uav = scenario_.uavs[static_cast<std::size_t>(layout_.variables[k])];
    std::vector<int>& legs = layout_.legs[k];
    std::sort(legs.begin(), legs.end());
    legs.erase(std::unique(legs.begin(), legs.end()), legs.end());
    decoders_.push_back({layout_.variables[k], bounds_.size(),
                         WaypointSpeedUav{uav.waypoints, nominal_waypoint_times(uav), legs, m_}});
    for (const int leg : legs) {
      if (leg < 0 || leg + 1 >= static_cast<int>(uav.waypoints.size()) || empty_leg(uav, static_cast<std::size_t>(leg)))
        throw InputError("waypoint-speed: UAV " + uav.id + " has no leg " + std::to_string(leg) + " to reshape");
      for (int w = 0; w < m_; ++w)
        for (int axis = 0; axis < 3; ++axis) {
          bounds_.lower.push_back(ws.min[axis]);
          bounds_.upper.push_back(ws.max[axis]);
        }
      for (int w = 0; w < m_; ++w) {
        bounds_.lower.push_back(uav.speed_min);
        bounds_.upper.push_back(uav.speed_max);
      }
    }
  }
}

void WaypointSpeedEncoding::decode_into(std::span<const double> x, Solution& out) const {
  decode_plan(decoders_, nominal_, x, out);
}

bool WaypointSpeedEncoding::extract_uav(std::size_t k, const std::vector<Point4D>& pts, std::vector<double>& x) const {
  const UavSpec& uav = scenario_.uavs[static_cast<std::size_t>(layout_.variables[k])];
  const std::vector<int>& legs = layout_.legs[k];
  std::size_t at = 0;  // index of the point where the current leg starts
  std::size_t next = 0;
  for (std::size_t leg = 0; leg + 1 < uav.waypoints.size(); ++leg) {
    if (next < legs.size() && legs[next] == static_cast<int>(leg)) {
      if (at + static_cast<std::size_t>(m_) + 1 >= pts.size() + 1) return false;
      std::vector<double> speeds;
      for (std::size_t w = 1; w <= static_cast<std::size_t>(m_); ++w) {
        if (at + w >= pts.size()) return false;
        const Point4D& q = pts[at + w];
        const Point4D& prev = pts[at + w - 1];
        x.insert(x.end(), {q.p.x(), q.p.y(), q.p.z()});
        speeds.push_back((q.p - prev.p).norm() / (q.t - prev.t));
      }
      x.insert(x.end(), speeds.begin(), speeds.end());
      at += static_cast<std::size_t>(m_) + 1;
      ++next;
    } else if (!empty_leg(uav, leg)) {
      ++at;
    }
  }
  return true;
}

std::optional<std::vector<double>> WaypointSpeedEncoding::encode(const Solution& solution) const {
  if (solution.trajectories.size() != nominal_.trajectories.size()) return std::nullopt;
  std::vector<double> x;
  x.reserve(bounds_.size());
  for (std::size_t k = 0; k < layout_.variables.size(); ++k)
    if (!extract_uav(k, solution.trajectories[static_cast<std::size_t>(layout_.variables[k])].points(), x))
      return std::nullopt;
  return reproducing(*this, std::move(x), solution);
}

std::optional<std::vector<double>> WaypointSpeedEncoding::encode_preferring(const Solution& preferred,
                                                                            const Solution& fallback) const {
  return encode_by_blocks(bounds_, decoders_, nominal_, preferred, fallback,
                          [this](std::size_t k, const std::vector<Point4D>& pts, std::vector<double>& x) {
                            return extract_uav(k, pts, x);
                          });
}

}  // namespace deconflict
