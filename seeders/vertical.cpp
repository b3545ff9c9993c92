#include "seeders/vertical.hpp"

#include "problems/catalog.hpp"
#include "problems/encoding.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace deconflict {

namespace {

constexpr const char* kName = "vertical";
// Relative slack on the speed bounds: rounding, not more.
constexpr double kBoundSlack = 1e-12;
// The waypoint stays this fraction of its leg's duration away from the leg's
// ends, so both sectors have time to fly.
constexpr double kEdgeFraction = 0.05;

// One inserted waypoint: on route leg `leg`, reached at nominal time t,
// directly above or below where the nominal plan is then.
struct Lift {
  int leg = 0;
  double t = 0.0;
  Vec3 at;
};

// Where UAV i's waypoints go: one per leg of its nominal conflicts, at the
// middle of the part of those conflicts that falls on the leg.
std::vector<Lift> lifts_of(const Scenario& scenario, const std::vector<Conflict>& conflicts, int i) {
  const UavSpec& uav = scenario.uavs[static_cast<std::size_t>(i)];
  const std::vector<double> times = nominal_waypoint_times(uav);
  std::vector<Lift> lifts;
  for (const int leg : conflict_legs(scenario, conflicts, i, true)) {
    const auto l = static_cast<std::size_t>(leg);
    const double t0 = times[l];
    const double t1 = times[l + 1];
    double lo = t1;
    double hi = t0;
    for (const Conflict& c : conflicts) {
      if ((c.a != i && c.b != i) || c.t_end < t0 || c.t_begin > t1) continue;
      lo = std::min(lo, std::max(c.t_begin, t0));
      hi = std::max(hi, std::min(c.t_end, t1));
    }
    const double edge = kEdgeFraction * (t1 - t0);
    const double t = std::clamp(lo <= hi ? 0.5 * (lo + hi) : 0.5 * (t0 + t1), t0 + edge, t1 - edge);
    const Vec3& a = uav.waypoints[l];
    const Vec3& b = uav.waypoints[l + 1];
    lifts.push_back(Lift{leg, t, a + ((t - t0) / (t1 - t0)) * (b - a)});
  }
  return lifts;
}

// The route at nominal timing with each lift's waypoint dz higher; nullopt
// when a waypoint leaves the workspace or a sector its speed bounds.
std::optional<Trajectory4D> lifted(const Scenario& scenario, int i, const std::vector<Lift>& lifts, double dz) {
  const UavSpec& uav = scenario.uavs[static_cast<std::size_t>(i)];
  const std::vector<double> times = nominal_waypoint_times(uav);
  TrajectoryBuilder b(uav.start_time, uav.waypoints.front());
  std::size_t next = 0;
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    if (next < lifts.size() && lifts[next].leg == static_cast<int>(l)) {
      const Vec3 w = lifts[next].at + Vec3(0.0, 0.0, dz);
      if (!scenario.workspace.contains(w)) return std::nullopt;
      b.fly_to_at(w, lifts[next].t);
      ++next;
    }
    b.fly_to_at(uav.waypoints[l + 1], times[l + 1]);
  }
  if (b.build().size() == 1) b.hover_until(uav.eta);  // a route of one place
  Trajectory4D traj = b.build();
  const std::vector<Point4D>& p = traj.points();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    const double distance = (p[j + 1].p - p[j].p).norm();
    if (distance == 0.0) continue;  // a hover
    const double speed = distance / (p[j + 1].t - p[j].t);
    if (speed < uav.speed_min * (1.0 - kBoundSlack) || speed > uav.speed_max * (1.0 + kBoundSlack))
      return std::nullopt;
  }
  return traj;
}

// 0, +s, −s, +2s, −2s, …: the least change first, up before down.
std::vector<double> offsets(const Scenario& scenario, const std::vector<int>& variables, const VerticalOptions& o) {
  double tallest = 0.0;
  for (const int i : variables)
    tallest = std::max(tallest, 2.0 * scenario.uavs[static_cast<std::size_t>(i)].envelope.bounds().half_size.z());
  const double step = o.level_step * tallest;
  std::vector<double> out{0.0};
  if (!(step > 0.0)) return out;
  for (int k = 1; k <= o.max_levels; ++k) out.insert(out.end(), {k * step, -k * step});
  return out;
}

// The least of `levels` at which UAV i, lifted or lowered by it, is clear of
// the checker's others; its |offset| in `taken`.
std::optional<Trajectory4D> least_clear_level(const Scenario& scenario, const std::vector<Lift>& lifts,
                                              const std::vector<double>& levels, int i, PairwiseChecker& checker,
                                              double& taken) {
  for (const double dz : levels) {
    std::optional<Trajectory4D> traj = lifted(scenario, i, lifts, dz);
    if (traj && checker.clear(*traj)) {
      taken = std::abs(dz);
      return traj;
    }
  }
  return std::nullopt;
}

}  // namespace

VerticalSeeder::VerticalSeeder(VerticalOptions options) : options_(options) {}

SeedResult VerticalSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  const Solution plan = nominal_plan(scenario);
  const std::vector<Conflict> conflicts = detector.report(scenario, plan);
  if (conflicts.empty()) return finish_seed(kName, scenario, detector, plan, "the nominal plan is conflict-free");

  const std::vector<int> variables = conflicting_uavs(conflicts);
  const std::vector<int> not_variable = fixed_uavs(scenario, variables);
  const std::vector<double> levels = offsets(scenario, variables, options_);
  double highest = 0.0;  // the largest |offset| taken in the current pass
  const auto place = [&](int i, PairwiseChecker& checker, const Solution&, const std::vector<int>&) {
    double taken = 0.0;
    std::optional<Trajectory4D> traj =
        least_clear_level(scenario, lifts_of(scenario, conflicts, i), levels, i, checker, taken);
    highest = std::max(highest, taken);
    return traj;
  };
  return greedy_passes(
      kName, earliest_conflict_order(conflicts),
      [&](const std::vector<int>& order) {
        highest = 0.0;
        return greedy_pass(scenario, detector, plan, order, not_variable,
                           "no height offset within the workspace and speed bounds", place);
      },
      [&](const std::vector<int>& order, Solution chosen) {
        std::ostringstream note;
        note << "order " << id_list(scenario, order) << "; largest height offset " << highest << " m";
        return finish_seed(kName, scenario, detector, std::move(chosen), note.str());
      });
}

}  // namespace deconflict
