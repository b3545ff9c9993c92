#include "solver/sub_problem.hpp"

#include "problems/catalog.hpp"

#include <algorithm>
#include <limits>

namespace deconflict {

namespace {

// How far (m, horizontally) a part's plans may stray from its UAVs' routes
// and current trajectories: the sub-problem's workspace (all heights).
constexpr double kRegionMargin = 5.0;

// The workspace of a part: its UAVs' routes and current trajectories,
// grown by kRegionMargin horizontally, at every height, within the whole's.
Workspace region_of(const Scenario& sc, const Solution& plan, const std::vector<int>& members) {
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

SubProblem make_sub_problem(const Scenario& sc, const Solution& plan, const std::vector<int>& members,
                            const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base) {
  Scenario sub;
  sub.name = sc.name;
  sub.presence = sc.presence;
  sub.cost = sc.cost;
  sub.workspace = region_of(sc, plan, members);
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
  SubProblem p;
  p.members = members.size();
  p.obstacles = obstacles;
  p.parked = nominal_plan(sub);
  p.scenario = std::make_shared<const Scenario>(std::move(sub));
  p.detector = std::make_shared<const ObstacleDetector>(base, std::move(fixed));
  return p;
}

int sectors_per_leg(const SolveOptions& o) {
  const ParamValues params = params_of(encoding_catalog(), "encoding", o.encoding, params_for(o.params, o.encoding));
  return static_cast<int>(o.encoding == "speed-only" ? params.get_int("sectors") : params.get_int("waypoints") + 1);
}


std::optional<std::vector<double>> nearest_vector(const SubProblem& sub, const Encoding& encoding, const Solution& seed,
                                                 int sectors) {
  for (std::size_t k = 0; k < sub.members; ++k)
    if (sub.scenario->uavs[k].waypoints.size() != 2) return std::nullopt;
  Solution plain = seed;
  for (std::size_t k = 0; k < sub.members; ++k) plain.trajectories[k] = cut_nominal(sub.scenario->uavs[k], sectors);
  Solution mixed = plain;
  for (std::size_t k = 0; k < sub.members; ++k) {
    Solution probe = plain;
    probe.trajectories[k] = seed.trajectories[k];
    if (encoding.encode(probe)) mixed.trajectories[k] = seed.trajectories[k];
  }
  return encoding.encode(mixed);
}

Problem make_part_problem(const SubProblem& sub, const SolveOptions& o) {
  ProblemSpec spec;
  spec.encoding = o.encoding;
  spec.params = params_for(o.params, o.encoding);
  for (std::size_t k = 0; k < sub.scenario->uavs.size(); ++k)
    (k < sub.members ? spec.extra : spec.fixed).push_back(static_cast<int>(k));
  return make_problem(sub.scenario, sub.detector, spec);
}

}  // namespace deconflict
