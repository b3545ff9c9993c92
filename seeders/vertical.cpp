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
// The waypoint stays this fraction of its leg's duration away from the leg's
// ends, so both sectors have time to fly.
constexpr double kEdgeFraction = 0.05;

// One inserted waypoint: on route leg `leg`, reached at nominal time t,
// directly above or below where the nominal plan is then.
struct Lift {
  int leg = 0;
  double t = 0.0;
  Vec3 at;
  // The leg's conflicts span [lo, hi] (nominal times, within the leg), and
  // where the nominal plan is at time u on the leg.
  double lo = 0.0;
  double hi = 0.0;
  double t0 = 0.0;
  double t1 = 0.0;
  Vec3 a;
  Vec3 b;

  Vec3 nominal_at(double u) const { return a + ((u - t0) / (t1 - t0)) * (b - a); }
};

// A peak (one waypoint per conflict leg) or a cruise level (climb before
// the leg's first conflict, cruise through them, descend after the last).
enum class Shape { peak, cruise };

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
    Lift lift{leg, t, a + ((t - t0) / (t1 - t0)) * (b - a), lo, hi, t0, t1, a, b};
    if (!(lo <= hi)) lift.lo = lift.hi = t;
    lifts.push_back(lift);
  }
  return lifts;
}

// The route at nominal timing with each lift's waypoint dz higher; nullopt
// when a waypoint leaves the workspace or a sector its speed bounds.
// The cruise of one lift: climb to dz so as to be there when the leg's
// first conflict begins, cruise, and be back on the route's height when
// it is over. Ramps take long enough for the climb to stay within
// speed_max (with a quarter to spare), inside the leg. False when a point
// leaves the workspace.
bool add_cruise(const Scenario& scenario, const UavSpec& uav, const Lift& lift, double dz, TrajectoryBuilder& b) {
  const double v = (lift.b - lift.a).norm() / (lift.t1 - lift.t0);
  const double room = uav.speed_max * uav.speed_max - v * v;
  if (!(room > 0.0)) return false;
  const double ramp = 1.25 * std::abs(dz) / std::sqrt(room);
  const double climb = std::max(lift.t0, lift.lo - ramp);
  const double descend = std::min(lift.t1, lift.hi + ramp);
  double level_in = std::min(std::max(lift.lo, climb + ramp), lift.t1);
  double level_out = std::max(std::min(lift.hi, descend - ramp), lift.t0);
  if (level_in > level_out) level_in = level_out = 0.5 * (level_in + level_out);
  if (!(climb < level_in) || !(level_out < descend)) return false;
  const Vec3 up(0.0, 0.0, dz);
  if (!scenario.workspace.contains(lift.nominal_at(level_in) + up) ||
      !scenario.workspace.contains(lift.nominal_at(level_out) + up))
    return false;
  if (climb > lift.t0) b.fly_to_at(lift.nominal_at(climb), climb);
  b.fly_to_at(lift.nominal_at(level_in) + up, level_in);
  if (level_out > level_in) b.fly_to_at(lift.nominal_at(level_out) + up, level_out);
  if (descend < lift.t1) b.fly_to_at(lift.nominal_at(descend), descend);
  return true;
}

std::optional<Trajectory4D> lifted(const Scenario& scenario, int i, const std::vector<Lift>& lifts, double dz,
                                   Shape shape) {
  const UavSpec& uav = scenario.uavs[static_cast<std::size_t>(i)];
  const std::vector<double> times = nominal_waypoint_times(uav);
  TrajectoryBuilder b(uav.start_time, uav.waypoints.front());
  std::size_t next = 0;
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    if (next < lifts.size() && lifts[next].leg == static_cast<int>(l)) {
      if (shape == Shape::cruise && dz != 0.0) {
        if (!add_cruise(scenario, uav, lifts[next], dz, b)) return std::nullopt;
      } else {
        const Vec3 w = lifts[next].at + Vec3(0.0, 0.0, dz);
        if (!scenario.workspace.contains(w)) return std::nullopt;
        b.fly_to_at(w, lifts[next].t);
      }
      ++next;
    }
    b.fly_to_at(uav.waypoints[l + 1], times[l + 1]);
  }
  if (b.build().size() == 1) b.hover_until(uav.eta);  // a route of one place
  Trajectory4D traj = b.build();
  if (!within_speed_bounds(uav, traj)) return std::nullopt;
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

// The least of `levels` at which UAV i, lifted or lowered by it at one
// peak per conflict leg, is clear of the checker's others; failing that,
// the least cruise level. Its |offset| in `taken`, its shape in `cruised`.
std::optional<Trajectory4D> least_clear_level(const Scenario& scenario, const std::vector<Lift>& lifts,
                                              const std::vector<double>& levels, int i, PairwiseChecker& checker,
                                              double& taken, bool& cruised) {
  for (const Shape shape : {Shape::peak, Shape::cruise})
    for (const double dz : levels) {
      if (shape == Shape::cruise && dz == 0.0) continue;  // the peak's level 0 is the route
      std::optional<Trajectory4D> traj = lifted(scenario, i, lifts, dz, shape);
      if (traj && checker.clear(*traj)) {
        taken = std::abs(dz);
        cruised = shape == Shape::cruise;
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
  int cruises = 0;       // UAVs on a cruise level in the current pass
  const auto place = [&](int i, PairwiseChecker& checker, const Solution&, const std::vector<int>&) {
    double taken = 0.0;
    bool cruised = false;
    std::optional<Trajectory4D> traj =
        least_clear_level(scenario, lifts_of(scenario, conflicts, i), levels, i, checker, taken, cruised);
    highest = std::max(highest, taken);
    cruises += cruised ? 1 : 0;
    return traj;
  };
  return greedy_passes(
      kName, earliest_conflict_order(conflicts),
      [&](const std::vector<int>& order) {
        highest = 0.0;
        cruises = 0;
        return greedy_pass(scenario, detector, plan, order, not_variable,
                           "no height offset within the workspace and speed bounds", place);
      },
      [&](const std::vector<int>& order, Solution chosen) {
        std::ostringstream note;
        note << "order " << id_list(scenario, order) << "; largest height offset " << highest << " m";
        if (cruises > 0) note << "; " << cruises << " on a cruise level";
        return finish_seed(kName, scenario, detector, std::move(chosen), note.str());
      });
}

}  // namespace deconflict
