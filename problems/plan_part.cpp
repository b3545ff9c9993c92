#include "problems/plan_part.hpp"

#include "core/solution.hpp"

#include <algorithm>
#include <limits>

namespace deconflict {

namespace {

// How far (m, horizontally) a part's plans may stray from its UAVs' routes
// and current trajectories: the sub-problem's workspace (all heights).
constexpr double kRegionMargin = 5.0;

}  // namespace

Workspace part_region(const Scenario& sc, const Solution& plan, const std::vector<int>& members) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  for (const int i : members) {
    for (const Vec3& p : sc.uavs[static_cast<std::size_t>(i)].waypoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (const Point4D& q : plan.trajectories[static_cast<std::size_t>(i)].points()) {
      lo = lo.cwiseMin(q.p);
      hi = hi.cwiseMax(q.p);
    }
  }
  const Vec3 grow(kRegionMargin, kRegionMargin, 0.0);
  Workspace w{(lo - grow).cwiseMax(sc.workspace.min), (hi + grow).cwiseMin(sc.workspace.max)};
  w.min.z() = sc.workspace.min.z();
  w.max.z() = sc.workspace.max.z();
  return w;
}

std::vector<int> uavs_over(const Scenario& sc, const Solution& plan, const Workspace& region,
                           const std::vector<int>& members) {
  // A member keeps its position inside the region; its envelope reaches this far beyond.
  Vec3 reach = Vec3::Zero();
  for (const int i : members) {
    const Box& b = sc.uavs[static_cast<std::size_t>(i)].envelope.bounds();
    reach = reach.cwiseMax(b.lo().cwiseAbs()).cwiseMax(b.hi().cwiseAbs());
  }
  const Vec3 lo = region.min - reach;
  const Vec3 hi = region.max + reach;
  std::vector<int> out;
  for (std::size_t j = 0; j < sc.uavs.size(); ++j) {
    if (std::binary_search(members.begin(), members.end(), static_cast<int>(j))) continue;
    const Box& env = sc.uavs[j].envelope.bounds();
    const std::vector<Point4D>& pts = plan.trajectories[j].points();
    bool over = false;
    // Each segment's extent, so that one crossing the region between two points outside it counts.
    for (std::size_t k = 0; k < pts.size() && !over; ++k) {
      const Vec3& a = pts[k].p;
      const Vec3& b = pts[std::min(k + 1, pts.size() - 1)].p;
      const Vec3 seg_lo = a.cwiseMin(b) + env.lo();
      const Vec3 seg_hi = a.cwiseMax(b) + env.hi();
      over = seg_lo.x() <= hi.x() && seg_hi.x() >= lo.x() && seg_lo.y() <= hi.y() && seg_hi.y() >= lo.y();
    }
    if (over) out.push_back(static_cast<int>(j));
  }
  return out;
}

namespace {

// A two-waypoint route flown at nominal speed, cut into equal sectors: the
// nominal trajectory as the encoding holds it.
Trajectory4D cut_nominal(const UavSpec& uav, int sectors) {
  Trajectory4D traj;
  for (int j = 0; j <= sectors; ++j) {
    const double u = static_cast<double>(j) / sectors;
    traj.push_back(uav.start_time + u * uav.duration(), uav.waypoints[0] + u * (uav.waypoints[1] - uav.waypoints[0]));
  }
  traj.points().back() = Point4D{uav.eta, uav.waypoints[1]};
  return traj;
}

}  // namespace

PlanPart make_plan_part(const Scenario& sc, const Solution& plan, const std::vector<int>& members,
                        const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base) {
  return make_plan_part(sc, plan, members, obstacles, base, part_region(sc, plan, members));
}

PlanPart make_plan_part(const Scenario& sc, const Solution& plan, const std::vector<int>& members,
                        const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base,
                        const Workspace& region) {
  Scenario sub;
  sub.name = sc.name;
  sub.presence = sc.presence;
  sub.cost = sc.cost;
  sub.workspace = region;
  sub.uavs.reserve(members.size() + obstacles.size());
  for (const int i : members) sub.uavs.push_back(sc.uavs[static_cast<std::size_t>(i)]);
  std::vector<FixedTrajectory> fixed;
  for (const int j : obstacles) {
    const Trajectory4D& traj = plan.trajectories[static_cast<std::size_t>(j)];
    UavSpec parked = sc.uavs[static_cast<std::size_t>(j)];
    const Vec3 at = traj.start().cwiseMax(sub.workspace.min).cwiseMin(sub.workspace.max);
    parked.waypoints = {at, at};
    parked.start_time = traj.start_time();
    parked.eta = traj.end_time() > traj.start_time() ? traj.end_time() : traj.start_time() + 1.0;
    sub.uavs.push_back(std::move(parked));
    fixed.push_back(FixedTrajectory{sc.uavs[static_cast<std::size_t>(j)].id, traj});
  }
  PlanPart p;
  p.members = members.size();
  p.obstacles = obstacles;
  p.parked = nominal_plan(sub);
  p.scenario = std::make_shared<const Scenario>(std::move(sub));
  p.detector = std::make_shared<const ObstacleDetector>(base, std::move(fixed));
  return p;
}

std::optional<std::vector<double>> nearest_vector(const PlanPart& sub, const Encoding& encoding, const Solution& seed,
                                                 int sectors) {
  for (std::size_t k = 0; k < sub.members; ++k)
    if (sub.scenario->uavs[k].waypoints.size() != 2) return std::nullopt;
  Solution plain = seed;
  for (std::size_t k = 0; k < sub.members; ++k) plain.trajectories[k] = cut_nominal(sub.scenario->uavs[k], sectors);
  return encoding.encode_preferring(seed, plain);
}

}  // namespace deconflict
