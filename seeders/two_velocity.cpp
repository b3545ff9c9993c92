#include "seeders/two_velocity.hpp"

#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace deconflict {

namespace {

constexpr const char* kName = "two-velocity";
// A change point this close to a route waypoint is that waypoint (m); an
// arrival this close to the eta is the eta (s).
constexpr double kSnap = 1e-9;
// Relative slack on the speed bounds when judging u2: rounding, not more.
constexpr double kBoundSlack = 1e-12;

// One (s, u1) pair of the grid with its u2 and speed cost.
struct Candidate {
  double s = 0.0;
  double u1 = 0.0;
  double u2 = 0.0;
  double cost = 0.0;
  double off_centre = 0.0;  // |s − L/2|: among equal costs, the change point nearest mid-route
};

// Every valid pair of the grid, cheapest first.
std::vector<Candidate> candidates(const UavSpec& uav, const TwoVelocityOptions& o, double k) {
  const double length = uav.route_length();
  const double duration = uav.duration();
  const double v0 = uav.nominal_speed();
  std::vector<double> speeds;
  for (int l = 0; l < o.grid_u; ++l)
    speeds.push_back(uav.speed_min + (uav.speed_max - uav.speed_min) * l / std::max(1, o.grid_u - 1));
  speeds.push_back(v0);
  std::vector<Candidate> out;
  for (int j = 1; j <= o.grid_s; ++j) {
    const double s = length * j / (o.grid_s + 1);
    for (const double u1 : speeds) {
      const double rest = duration - s / u1;
      if (!(rest > 0.0)) continue;
      const double u2 = (length - s) / rest;
      if (u2 < uav.speed_min * (1.0 - kBoundSlack) || u2 > uav.speed_max * (1.0 + kBoundSlack)) continue;
      const double cost = k * ((u1 - v0) * (u1 - v0) + (u2 - u1) * (u2 - u1));
      out.push_back(Candidate{s, u1, u2, cost, std::abs(s - 0.5 * length)});
    }
  }
  // Stable: equal keys keep grid order, so the choice is deterministic.
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.off_centre < b.off_centre;
  });
  return out;
}

// Hovers at the start until `depart`, then flies the route at nominal speed.
Trajectory4D wait_then_fly(const UavSpec& uav, double depart) {
  TrajectoryBuilder b(uav.start_time, uav.waypoints.front());
  b.hover_until(depart);
  for (std::size_t w = 1; w < uav.waypoints.size(); ++w) b.fly_to(uav.waypoints[w], uav.nominal_speed());
  if (b.build().size() == 1) b.hover_until(depart + uav.duration());
  return b.build();
}

// Departure times to try for a UAV that no pair fits: steps of
// wait_step·D, and the arrival of each fixed UAV, up to one step after the
// last of them has arrived (later than that nothing changes any more).
std::vector<double> departures(const UavSpec& uav, const std::vector<double>& arrivals, double wait_step) {
  double last = uav.start_time;
  for (const double t : arrivals) last = std::max(last, t);
  // At most kMaxDepartures steps, however long the others take.
  constexpr double kMaxDepartures = 1000.0;
  const double step = std::max({wait_step * uav.duration(), (last - uav.start_time) / kMaxDepartures, 1e-3});
  std::vector<double> out;
  for (double t = uav.start_time + step; t <= last + step; t += step) out.push_back(t);
  for (const double t : arrivals)
    if (t > uav.start_time) out.push_back(t);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// What a two-velocity pass took, for the note.
struct Taken {
  int waited = 0;
  double worst_cost = 0.0;
};

// UAV i's trajectory clear of the checker's others: the first clear
// (change point, speeds) pair nearest nominal, else a wait at its start until
// one of the fixed UAVs has arrived and then the nominal flight.
std::optional<Trajectory4D> place_uav(const Scenario& scenario, const TwoVelocityOptions& options, int i,
                                      PairwiseChecker& checker, const Solution& plan, const std::vector<int>& fixed,
                                      Taken& taken) {
  const UavSpec& uav = uav_at(scenario, i);
  for (const Candidate& c : candidates(uav, options, scenario.cost.k)) {
    Trajectory4D traj = two_velocity_trajectory(uav, c.s, c.u1, c.u2);
    if (checker.clear(traj)) {
      taken.worst_cost = std::max(taken.worst_cost, c.cost);
      return traj;
    }
  }
  std::vector<double> arrivals;
  for (const int f : fixed) arrivals.push_back(plan.trajectories[static_cast<std::size_t>(f)].end_time());
  for (const double depart : departures(uav, arrivals, options.wait_step)) {
    Trajectory4D traj = wait_then_fly(uav, depart);
    if (checker.clear(traj)) {
      ++taken.waited;
      return traj;
    }
  }
  return std::nullopt;
}

}  // namespace

Trajectory4D two_velocity_trajectory(const UavSpec& uav, double s, double u1, double u2) {
  const double length = uav.route_length();
  s = std::clamp(s, 0.0, length);
  TrajectoryBuilder b(uav.start_time, uav.waypoints.front());
  double walked = 0.0;
  bool changed = s <= kSnap;
  for (std::size_t w = 1; w < uav.waypoints.size(); ++w) {
    const Vec3& a = uav.waypoints[w - 1];
    const Vec3& p = uav.waypoints[w];
    const double leg = (p - a).norm();
    if (leg == 0.0) continue;
    if (!changed && walked + leg > s + kSnap) {
      if (s - walked > kSnap) b.fly_to(a + ((s - walked) / leg) * (p - a), u1);
      changed = true;
    }
    b.fly_to(p, changed ? u2 : u1);
    walked += leg;
    if (!changed && std::abs(walked - s) <= kSnap) changed = true;
  }
  if (b.build().size() == 1) b.hover_until(uav.eta);  // a route of one place
  Trajectory4D traj = b.build();
  if (std::abs(traj.end_time() - uav.eta) <= kSnap && traj.size() >= 2 &&
      traj.points()[traj.size() - 2].t < uav.eta)
    traj.points().back().t = uav.eta;
  return traj;
}

TwoVelocitySeeder::TwoVelocitySeeder(TwoVelocityOptions options) : options_(options) {}

SeedResult TwoVelocitySeeder::seed(const Scenario& scenario, const Detector& detector) const {
  const Solution plan = nominal_plan(scenario);
  const std::vector<Conflict> conflicts = detector.report(scenario, plan);
  if (conflicts.empty()) return finish_seed(kName, scenario, detector, plan, "the nominal plan is conflict-free");

  const std::vector<int> not_variable = fixed_uavs(scenario, conflicting_uavs(conflicts));
  Taken taken;  // in the current pass
  const auto place = [&](int i, PairwiseChecker& checker, const Solution& so_far, const std::vector<int>& fixed) {
    return place_uav(scenario, options_, i, checker, so_far, fixed, taken);
  };
  return greedy_passes(
      kName, earliest_conflict_order(conflicts),
      [&](const std::vector<int>& order) {
        taken = Taken{};
        return greedy_pass(scenario, detector, plan, order, not_variable, "no speed pair and no departure time", place);
      },
      [&](const std::vector<int>& order, Solution chosen) {
        std::ostringstream note;
        note << "order " << id_list(scenario, order) << "; largest speed cost " << taken.worst_cost;
        if (taken.waited > 0) note << "; " << taken.waited << " UAV(s) wait at their start";
        return finish_seed(kName, scenario, detector, std::move(chosen), note.str());
      });
}

}  // namespace deconflict
