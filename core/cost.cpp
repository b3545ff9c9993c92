#include "core/cost.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict {

double conflict_severity(const std::vector<Conflict>& conflicts) {
  double total = 0.0;
  // 1 s added to the duration so that a deep but brief overlap still weighs.
  for (const Conflict& c : conflicts) total += c.penetration * (1.0 + c.duration());
  return total;
}

double trajectory_length(const Trajectory4D& traj) { return traj.length(); }

double speed_change_squared(const UavSpec& uav, const Trajectory4D& traj) {
  double previous = uav.nominal_speed();
  double total = 0.0;
  for (std::size_t j = 0; j < traj.segment_count(); ++j) {
    const double u = traj.segment_speed(j);
    total += (u - previous) * (u - previous);
    previous = u;
  }
  return total;
}

namespace {

bool same_place(const Vec3& a, const Vec3& b) { return (a - b).norm() <= kPositionTolerance; }

// Broken invariants of one trajectory against its UAV (0 when well formed).
double malformations(const UavSpec& uav, const Trajectory4D& traj) {
  if (traj.size() < 2) return 1.0;
  double broken = 0.0;
  if (!traj.times_increasing()) broken += 1.0;
  if (std::abs(traj.start_time() - uav.start_time) > kOnTimeTolerance) broken += 1.0;
  if (!same_place(traj.start(), uav.waypoints.front())) broken += 1.0;
  if (!same_place(traj.end(), uav.waypoints.back())) broken += 1.0;
  // Every inner route waypoint must be one of the points, in order.
  std::size_t k = 0;
  for (std::size_t w = 1; w + 1 < uav.waypoints.size(); ++w) {
    while (k < traj.size() && !same_place(traj.points()[k].p, uav.waypoints[w])) ++k;
    if (k == traj.size()) {
      broken += 1.0;
      break;
    }
  }
  return broken;
}

}  // namespace

Violations trajectory_violations(const Scenario& scenario, std::size_t i, const Trajectory4D& traj) {
  Violations v;
  const UavSpec& uav = scenario.uavs[i];
  v.malformed = malformations(uav, traj);
  if (traj.size() < 2 || !traj.times_increasing()) return v;
  for (std::size_t j = 0; j < traj.segment_count(); ++j) {
    // Decoding arithmetic can leave a hover's ends 1e-12 m apart; that is no
    // flight; docs/FORMATS.md states the same threshold.
    if (traj.segment_length(j) <= kHoverLength) continue;
    const double u = traj.segment_speed(j);
    // A relative slack of kSpeedSlack forgives rounding at a bound, never more.
    if (u < uav.speed_min * (1.0 - kSpeedSlack)) v.speed_excess += uav.speed_min - u;
    if (u > uav.speed_max * (1.0 + kSpeedSlack)) v.speed_excess += u - uav.speed_max;
  }
  for (const Point4D& q : traj.points()) v.workspace_excess += scenario.workspace.outside_distance(q.p);
  return v;
}

void add_violations(Violations& total, const Violations& part) {
  total.conflict_severity += part.conflict_severity;
  total.speed_excess += part.speed_excess;
  total.workspace_excess += part.workspace_excess;
  total.malformed += part.malformed;
}

Violations kinematic_violations(const Scenario& scenario, const Solution& solution) {
  Violations v;
  if (solution.trajectories.size() != scenario.uavs.size()) {
    v.malformed += 1.0;
    return v;
  }
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i)
    add_violations(v, trajectory_violations(scenario, i, solution.trajectories[i]));
  return v;
}

double collision_penalty(const Violations& v) {
  if (!v.any()) return 0.0;
  return kCollisionBase +
         kViolationWeight * (v.conflict_severity + v.speed_excess + v.workspace_excess + v.malformed);
}

CostBreakdown evaluate_cost(const Scenario& scenario, const Solution& solution, const Violations& v) {
  CostBreakdown c;
  const std::size_t n = std::min(scenario.uavs.size(), solution.trajectories.size());
  for (std::size_t i = 0; i < n; ++i) {
    const CostBreakdown own = trajectory_cost(scenario, i, solution.trajectories[i]);
    c.length += own.length;
    c.speed += own.speed;
    c.eta += own.eta;
  }
  c.collision = collision_penalty(v);
  return c;
}

CostBreakdown trajectory_cost(const Scenario& scenario, std::size_t i, const Trajectory4D& traj) {
  CostBreakdown c;
  if (traj.size() < 2 || !traj.times_increasing()) return c;
  const UavSpec& uav = scenario.uavs[i];
  c.length = traj.length();
  c.speed = scenario.cost.k * speed_change_squared(uav, traj);
  c.eta = scenario.cost.eta_weight * std::abs(traj.end_time() - uav.eta);
  return c;
}

CostBreakdown evaluate_cost(const Scenario& scenario, const Solution& solution, double conflict_severity) {
  Violations v = kinematic_violations(scenario, solution);
  v.conflict_severity = conflict_severity;
  return evaluate_cost(scenario, solution, v);
}

bool on_time(const Scenario& scenario, const Solution& solution) {
  if (solution.trajectories.size() != scenario.uavs.size()) return false;
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    const Trajectory4D& traj = solution.trajectories[i];
    if (traj.empty() || std::abs(traj.end_time() - scenario.uavs[i].eta) > kOnTimeTolerance) return false;
  }
  return true;
}

}  // namespace deconflict
