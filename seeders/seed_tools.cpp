#include "seeders/seed_tools.hpp"

#include "core/cost.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

namespace deconflict {

std::vector<int> conflicting_uavs(const std::vector<Conflict>& conflicts) {
  std::set<int> uavs;
  for (const Conflict& c : conflicts) {
    uavs.insert(c.a);
    uavs.insert(c.b);
  }
  return {uavs.begin(), uavs.end()};
}

std::vector<int> earliest_conflict_order(const std::vector<Conflict>& conflicts) {
  std::map<int, double> first;
  for (const Conflict& c : conflicts)
    for (const int i : {c.a, c.b}) {
      const auto it = first.find(i);
      if (it == first.end() || c.t_begin < it->second) first[i] = c.t_begin;
    }
  std::vector<int> order = conflicting_uavs(conflicts);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return first.at(a) < first.at(b); });
  return order;
}

std::vector<int> fixed_uavs(const Scenario& scenario, const std::vector<int>& variables) {
  std::vector<int> out;
  for (int i = 0; i < scenario.size(); ++i)
    if (!std::binary_search(variables.begin(), variables.end(), i)) out.push_back(i);
  return out;
}

std::string id_list(const Scenario& scenario, const std::vector<int>& indices) {
  std::string out;
  for (const int i : indices) out += (out.empty() ? "" : ", ") + scenario.uavs[static_cast<std::size_t>(i)].id;
  return out;
}

TrajectoryBuilder::TrajectoryBuilder(double t0, const Vec3& p0) { points_.push_back(Point4D{t0, p0}); }

void TrajectoryBuilder::hover_until(double t) {
  if (t > time()) points_.push_back(Point4D{t, position()});
}

void TrajectoryBuilder::fly_to(const Vec3& p, double speed) {
  const double distance = (p - position()).norm();
  if (distance <= kMergeDistance) return;
  points_.push_back(Point4D{time() + distance / speed, p});
}

void TrajectoryBuilder::fly_to_at(const Vec3& p, double t) {
  if ((p - position()).norm() <= kMergeDistance) {
    hover_until(t);
    return;
  }
  points_.push_back(Point4D{t, p});
}

Trajectory4D fly_route(const UavSpec& uav, double t0, double speed) {
  TrajectoryBuilder b(t0, uav.waypoints.front());
  for (std::size_t w = 1; w < uav.waypoints.size(); ++w) b.fly_to(uav.waypoints[w], speed);
  // A route of one place still needs two points.
  if (b.build().size() == 1) b.hover_until(t0 + uav.duration());
  return b.build();
}

Trajectory4D parked_at(const Vec3& p, double t0, double t1) {
  return Trajectory4D({Point4D{t0, p}, Point4D{t1, p}});
}

Scenario sub_scenario(const Scenario& scenario, const std::vector<int>& indices) {
  Scenario sub;
  sub.name = scenario.name;
  sub.workspace = scenario.workspace;
  sub.presence = scenario.presence;
  sub.cost = scenario.cost;
  sub.uavs.reserve(indices.size());
  for (const int i : indices) sub.uavs.push_back(scenario.uavs[static_cast<std::size_t>(i)]);
  return sub;
}

bool pair_conflict(const Scenario& scenario, const Detector& detector, int i, const Trajectory4D& ti, int j,
                   const Trajectory4D& tj) {
  Solution pair;
  pair.trajectories = {ti, tj};
  return detector.any_conflict(sub_scenario(scenario, {i, j}), pair);
}

PairwiseChecker::PairwiseChecker(const Scenario& scenario, const Detector& detector, int subject)
    : scenario_(&scenario), detector_(&detector), subject_(subject) {}

PairwiseChecker::PairwiseChecker(const Scenario& scenario, const Detector& detector, int subject,
                                 const PlanOverlay* overlay)
    : scenario_(&scenario), detector_(&detector), subject_(subject), overlay_(overlay) {}

void PairwiseChecker::add_other(int index, const Trajectory4D& trajectory) {
  Pair pair;
  pair.other = index;
  pair.scenario = sub_scenario(*scenario_, {index, subject_});
  pair.solution.trajectories = {trajectory, Trajectory4D()};
  pairs_.push_back(std::move(pair));
}

bool PairwiseChecker::clear(const Trajectory4D& candidate) {
  if (tally_ != nullptr) ++*tally_;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    Pair& pair = pairs_[k];
    pair.solution.trajectories[1] = candidate;
    if (detector_->any_conflict(pair.scenario, pair.solution)) {
      last_blocker_ = pair.other;
      // Move to front: the next candidate is most likely blocked by it too.
      std::rotate(pairs_.begin(), pairs_.begin() + static_cast<std::ptrdiff_t>(k),
                  pairs_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      return false;
    }
  }
  if (overlay_ != nullptr) {
    const std::vector<int> met = overlay_->blockers(subject_, candidate, held_, 0);
    if (!met.empty()) {
      // Held from now on, first: the next candidate is most likely blocked by it too.
      hold(met.front());
      last_blocker_ = met.front();
      return false;
    }
  }
  last_blocker_ = -1;
  return true;
}

void PairwiseChecker::hold(int other) {
  add_other(other, overlay_->trajectory(other));
  std::rotate(pairs_.begin(), pairs_.end() - 1, pairs_.end());
  held_.push_back(other);
}

std::vector<int> PairwiseChecker::blockers(const Trajectory4D& candidate, std::size_t limit) {
  if (tally_ != nullptr) ++*tally_;
  std::vector<int> found;
  for (Pair& pair : pairs_) {
    pair.solution.trajectories[1] = candidate;
    if (!detector_->any_conflict(pair.scenario, pair.solution)) continue;
    found.push_back(pair.other);
    if (found.size() > limit) return found;
  }
  if (overlay_ != nullptr) {
    const std::vector<int> met = overlay_->blockers(subject_, candidate, held_, limit - found.size());
    found.insert(found.end(), met.begin(), met.end());
  }
  return found;
}

SeedResult finish_seed(const std::string& seeder, const Scenario& scenario, const Detector& detector, Solution plan,
                       const std::string& note) {
  const Violations v = kinematic_violations(scenario, plan);
  if (v.any()) {
    std::ostringstream out;
    out << "internal error: plan is malformed (speed excess " << v.speed_excess << " m/s, outside workspace "
        << v.workspace_excess << " m, broken invariants " << v.malformed << ")";
    return seed_failure(seeder, out.str());
  }
  const std::vector<Conflict> conflicts = detector.report(scenario, plan);
  if (!conflicts.empty()) {
    const Conflict& c = conflicts.front();
    std::ostringstream out;
    out << conflicts.size() << " conflict(s) remain, first " << scenario.uavs[static_cast<std::size_t>(c.a)].id
        << "-" << scenario.uavs[static_cast<std::size_t>(c.b)].id << " at t=" << c.t_begin;
    return seed_failure(seeder, out.str());
  }
  return SeedResult{std::move(plan), seeder + ": " + note};
}

SeedResult seed_failure(const std::string& seeder, const std::string& reason) {
  return SeedResult{std::nullopt, seeder + ": " + reason};
}

bool within_speed_bounds(const UavSpec& uav, const Trajectory4D& traj) {
  constexpr double kBoundSlack = 1e-12;
  const std::vector<Point4D>& p = traj.points();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    const double distance = (p[j + 1].p - p[j].p).norm();
    if (distance == 0.0) continue;  // a hover
    const double speed = distance / (p[j + 1].t - p[j].t);
    if (!(speed >= uav.speed_min * (1.0 - kBoundSlack) && speed <= uav.speed_max * (1.0 + kBoundSlack))) return false;
  }
  return true;
}

}  // namespace deconflict
