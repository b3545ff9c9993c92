#include "seeders/one_at_a_time.hpp"

#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <sstream>

namespace deconflict {

namespace {

constexpr const char* kName = "one-at-a-time";
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A UAV standing still where a mover might meet it.
struct Obstacle {
  int uav = 0;
  Vec3 at = Vec3::Zero();
  // Pass on the other side than the one needing the least climb: set when
  // that side left a conflict (the climb or descent at a leg's end).
  bool flipped = false;
};

bool same_obstacle(const Obstacle& x, const Obstacle& y) { return x.uav == y.uav && x.at == y.at; }

// An open interval of the leg parameter s (0 at the leg's start, 1 at its end).
struct Interval {
  double lo = -kInfinity;
  double hi = kInfinity;

  bool empty() const { return !(lo < hi); }
};

// Where along a -> b the mover's envelope bounds overlap the obstacle's
// bounds grown by margin, on the first `axes` axes (2: horizontally, 3: in
// space). Bounding boxes are conservative: lifting clears every box.
Interval leg_overlap(const Vec3& a, const Vec3& b, const Box& mover, const Box& obstacle, const Vec3& at,
                     double margin, int axes) {
  Interval s;
  for (int k = 0; k < axes; ++k) {
    const double offset = a[k] + mover.center[k] - (at[k] + obstacle.center[k]);
    const double slope = b[k] - a[k];
    const double reach = mover.half_size[k] + obstacle.half_size[k] + margin;
    if (slope == 0.0) {
      if (std::abs(offset) >= reach) return Interval{0.0, 0.0};
      continue;
    }
    const double s1 = (-reach - offset) / slope;
    const double s2 = (reach - offset) / slope;
    s.lo = std::max(s.lo, std::min(s1, s2));
    s.hi = std::min(s.hi, std::max(s1, s2));
  }
  s.lo = std::max(s.lo, 0.0);
  s.hi = std::min(s.hi, 1.0);
  return s;
}

// A stretch of a leg flown at another altitude, above or below the obstacles
// it crosses.
struct Lift {
  double s0 = 0.0;
  double s1 = 0.0;
  double z_over = -kInfinity;  // lowest altitude clearing every obstacle from above
  double z_under = kInfinity;  // highest altitude clearing every obstacle from below
  bool flipped = false;        // some obstacle asks for the other side
};

// The lifts of leg a -> b: one per run of overlapping obstacles.
std::vector<Lift> leg_lifts(const Scenario& scenario, const UavSpec& mover, const Vec3& a, const Vec3& b,
                            const std::vector<Obstacle>& obstacles, double margin) {
  const Box& mb = mover.envelope.bounds();
  std::vector<Lift> lifts;
  for (const Obstacle& o : obstacles) {
    const Box& ob = uav_at(scenario, o.uav).envelope.bounds();
    if (leg_overlap(a, b, mb, ob, o.at, margin, 3).empty()) continue;  // this leg does not meet it
    const Interval across = leg_overlap(a, b, mb, ob, o.at, margin, 2);
    Lift lift;
    lift.s0 = across.lo;
    lift.s1 = across.hi;
    // Mover's lowest box face above the obstacle's highest, and vice versa.
    lift.z_over = o.at.z() + ob.center.z() + ob.half_size.z() - mb.center.z() + mb.half_size.z() + margin;
    lift.z_under = o.at.z() + ob.center.z() - ob.half_size.z() - mb.center.z() - mb.half_size.z() - margin;
    lift.flipped = o.flipped;
    lifts.push_back(lift);
  }
  std::sort(lifts.begin(), lifts.end(), [](const Lift& x, const Lift& y) { return x.s0 < y.s0; });
  std::vector<Lift> merged;
  for (const Lift& lift : lifts) {
    if (!merged.empty() && lift.s0 <= merged.back().s1) {
      Lift& last = merged.back();
      last.s1 = std::max(last.s1, lift.s1);
      last.z_over = std::max(last.z_over, lift.z_over);
      last.z_under = std::min(last.z_under, lift.z_under);
      last.flipped = last.flipped || lift.flipped;
    } else {
      merged.push_back(lift);
    }
  }
  return merged;
}

// The mover's route with a climb, cross and descent over (or under) each run
// of obstacles; every route waypoint stays on it. Empty with `why` set when
// the workspace has no room above or below.
std::optional<std::vector<Vec3>> lifted_path(const Scenario& scenario, int mover,
                                             const std::vector<Obstacle>& obstacles, double margin,
                                             std::string& why) {
  const UavSpec& uav = uav_at(scenario, mover);
  std::vector<Vec3> path{uav.waypoints.front()};
  for (std::size_t w = 1; w < uav.waypoints.size(); ++w) {
    const Vec3& a = uav.waypoints[w - 1];
    const Vec3& b = uav.waypoints[w];
    for (const Lift& lift : leg_lifts(scenario, uav, a, b, obstacles, margin)) {
      const bool over_fits = lift.z_over <= scenario.workspace.max.z();
      const bool under_fits = lift.z_under >= scenario.workspace.min.z();
      if (!over_fits && !under_fits) {
        why = "no room in the workspace to lift " + uav.id + " over or under a parked UAV";
        return std::nullopt;
      }
      // The side needing the least climb from the leg's altitude there,
      // which also keeps a climb or descent at a leg's end on the side that
      // end is on.
      const double z_here = a.z() + 0.5 * (lift.s0 + lift.s1) * (b.z() - a.z());
      bool over = std::abs(lift.z_over - z_here) <= std::abs(z_here - lift.z_under) + 1e-9;
      if (lift.flipped) over = !over;
      if (over && !over_fits) over = false;
      if (!over && !under_fits) over = true;
      const double z = over ? lift.z_over : lift.z_under;
      const Vec3 enter = a + lift.s0 * (b - a);
      const Vec3 leave = a + lift.s1 * (b - a);
      path.push_back(enter);
      path.push_back(Vec3(enter.x(), enter.y(), z));
      path.push_back(Vec3(leave.x(), leave.y(), z));
      path.push_back(leave);
    }
    path.push_back(b);
  }
  return path;
}

// Which parked UAVs each mover's nominal route meets, from the detector on
// two-UAV probes. Indexed by position in the mover list: [a * m + b].
struct Dependencies {
  std::size_t m = 0;
  std::vector<char> passes_start;   // a's route meets b parked at its start
  std::vector<char> passes_goal;    // a's route meets b parked at its goal
  std::vector<char> goal_on_start;  // a parked at its goal meets b parked at its start

  bool at(const std::vector<char>& v, std::size_t a, std::size_t b) const { return v[a * m + b] != 0; }
  // k must fly before c: c passes k's start (k must have left) or k passes
  // c's goal (c must not have arrived yet).
  bool must_precede(std::size_t k, std::size_t c) const { return at(passes_start, c, k) || at(passes_goal, k, c); }
  // ... and no lift can cure it: c's goal itself meets k's start.
  bool hard(std::size_t k, std::size_t c) const { return at(goal_on_start, c, k); }
};

Dependencies probe_dependencies(const Scenario& scenario, const Detector& detector, const std::vector<int>& movers) {
  Dependencies d;
  d.m = movers.size();
  d.passes_start.assign(d.m * d.m, 0);
  d.passes_goal.assign(d.m * d.m, 0);
  d.goal_on_start.assign(d.m * d.m, 0);
  for (std::size_t a = 0; a < d.m; ++a) {
    const UavSpec& ua = uav_at(scenario, movers[a]);
    const Trajectory4D route = fly_route(ua, 0.0, ua.nominal_speed());
    const double span = route.end_time();
    for (std::size_t b = 0; b < d.m; ++b) {
      if (a == b) continue;
      const UavSpec& ub = uav_at(scenario, movers[b]);
      const bool start = pair_conflict(scenario, detector, movers[a], route, movers[b],
                                       parked_at(ub.waypoints.front(), 0.0, span));
      d.passes_start[a * d.m + b] = start;
      d.passes_goal[a * d.m + b] = pair_conflict(scenario, detector, movers[a], route, movers[b],
                                                 parked_at(ub.waypoints.back(), 0.0, span));
      // A goal on another's start is also a route (which ends there) meeting it.
      if (start)
        d.goal_on_start[a * d.m + b] =
            pair_conflict(scenario, detector, movers[a], parked_at(ua.waypoints.back(), 0.0, 1.0), movers[b],
                          parked_at(ub.waypoints.front(), 0.0, 1.0));
    }
  }
  return d;
}

// One step of the turns: a mover's flight, or the landing of a mover that
// waited above its goal for the UAV parked there to leave.
struct Step {
  std::size_t mover = 0;  // position in the mover list
  bool landing = false;
};

struct Schedule {
  std::vector<Step> steps;
  std::vector<std::size_t> position;  // of each mover's flight among the flights
  std::vector<char> deferred;         // lands only after the UAV parked on its goal has left
  std::vector<std::size_t> blocker;   // ... which is this one
};

// Flights in order from the precedence graph: Kahn's algorithm with ties by
// index; on a cycle, the mover with the fewest unmet precedences that no lift
// can cure, then the fewest unmet ones overall, then the lowest index. A
// mover whose goal lies on the start of one still waiting (a swap) flies,
// lifted, to above its goal and waits there; that one flies next, and the
// waiting mover lands right after. Empty when a mover's goal lies on the
// starts of two waiting UAVs.
std::optional<Schedule> schedule_turns(const Dependencies& d) {
  Schedule s;
  s.position.assign(d.m, 0);
  s.deferred.assign(d.m, 0);
  std::vector<char> done(d.m, 0);
  s.blocker.assign(d.m, d.m);
  std::size_t forced = d.m;
  for (std::size_t flights = 0; flights < d.m; ++flights) {
    std::size_t next = forced;
    if (next == d.m) {
      std::pair<int, int> best_key{0, 0};
      for (std::size_t c = 0; c < d.m; ++c) {
        if (done[c]) continue;
        std::pair<int, int> key{0, 0};
        for (std::size_t k = 0; k < d.m; ++k) {
          if (k == c || done[k] || !d.must_precede(k, c)) continue;
          (d.hard(k, c) ? key.first : key.second) += 1;
        }
        if (next == d.m || key < best_key) {
          next = c;
          best_key = key;
        }
      }
    }
    forced = d.m;
    for (std::size_t k = 0; k < d.m; ++k) {
      if (k == next || done[k] || !d.must_precede(k, next) || !d.hard(k, next)) continue;
      if (forced != d.m) return std::nullopt;
      forced = k;
    }
    if (forced != d.m) {
      s.deferred[next] = 1;
      s.blocker[next] = forced;
    }
    s.position[next] = flights;
    s.steps.push_back(Step{next, false});
    done[next] = 1;
    for (std::size_t w = 0; w < d.m; ++w)
      if (s.blocker[w] == next) s.steps.push_back(Step{w, true});
  }
  return s;
}

// The parked UAVs mover c meets because of the order: those gone before it
// whose goal it passes, those still waiting whose start it passes.
std::vector<Obstacle> order_obstacles(const Scenario& scenario, const Dependencies& d,
                                      const std::vector<int>& movers, const Schedule& s, std::size_t c) {
  std::vector<Obstacle> obstacles;
  for (std::size_t k = 0; k < d.m; ++k) {
    if (k == c) continue;
    const UavSpec& uk = uav_at(scenario, movers[k]);
    // A mover waiting above its goal for c to leave is not on its goal.
    const bool waits_for_c = s.deferred[k] && s.blocker[k] == c;
    if (s.position[k] < s.position[c] && d.at(d.passes_goal, c, k) && !waits_for_c)
      obstacles.push_back(Obstacle{movers[k], uk.waypoints.back()});
    if (s.position[k] > s.position[c] && d.at(d.passes_start, c, k))
      obstacles.push_back(Obstacle{movers[k], uk.waypoints.front()});
  }
  return obstacles;
}

// The plan of one schedule, with the times each mover moves.
struct Turns {
  Solution plan;
  std::vector<std::vector<std::pair<double, double>>> moving;  // by scenario index
  double latest_lateness = 0.0;

  bool moving_at(int i, double t) const {
    for (const auto& [t0, t1] : moving[static_cast<std::size_t>(i)])
      if (t0 <= t && t <= t1) return true;
    return false;
  }
};

std::optional<Turns> fly_turns(const Scenario& scenario, const std::vector<int>& movers, const Schedule& schedule,
                               const std::vector<std::vector<Obstacle>>& obstacles, double margin, std::string& why) {
  Turns turns;
  turns.plan = nominal_plan(scenario);
  turns.moving.assign(scenario.uavs.size(), {});
  std::vector<std::optional<TrajectoryBuilder>> builders(movers.size());
  std::vector<char> exactly_nominal(movers.size(), 0);
  double free_at = -kInfinity;
  for (const Step& step : schedule.steps) {
    const int c = movers[step.mover];
    const std::size_t ci = static_cast<std::size_t>(c);
    const UavSpec& uav = uav_at(scenario, c);
    const double speed = uav.nominal_speed();
    if (step.landing) {
      TrajectoryBuilder& b = *builders[step.mover];
      b.hover_until(free_at);
      const double t0 = b.time();
      b.fly_to(uav.waypoints.back(), speed);
      turns.moving[ci].emplace_back(t0, b.time());
      free_at = b.time();
      continue;
    }
    const double depart = std::max(uav.start_time, free_at);
    const bool deferred = schedule.deferred[step.mover] != 0;
    if (!deferred && obstacles[ci].empty() && depart == uav.start_time) {
      // First in line and unobstructed: exactly nominal.
      exactly_nominal[step.mover] = 1;
      turns.moving[ci].emplace_back(depart, uav.eta);
      free_at = uav.eta;
      continue;
    }
    const std::optional<std::vector<Vec3>> path = lifted_path(scenario, c, obstacles[ci], margin, why);
    if (!path) return std::nullopt;
    TrajectoryBuilder& b = builders[step.mover].emplace(uav.start_time, uav.waypoints.front());
    b.hover_until(depart);
    // A deferred mover stops above its goal: its path ends with the descent.
    std::size_t end = path->size();
    if (deferred)
      while (end > 1 && ((*path)[end - 1] - uav.waypoints.back()).norm() <= TrajectoryBuilder::kMergeDistance) --end;
    for (std::size_t k = 1; k < end; ++k) b.fly_to((*path)[k], speed);
    if (!deferred && b.build().size() == 1) b.hover_until(depart + uav.duration());  // a route of one place
    turns.moving[ci].emplace_back(depart, b.time());
    free_at = b.time();
  }
  for (std::size_t k = 0; k < movers.size(); ++k) {
    const std::size_t ci = static_cast<std::size_t>(movers[k]);
    if (!exactly_nominal[k]) turns.plan.trajectories[ci] = builders[k]->build();
    turns.latest_lateness =
        std::max(turns.latest_lateness, turns.plan.trajectories[ci].end_time() - scenario.uavs[ci].eta);
  }
  return turns;
}

// For each conflict left among movers, adds the UAV standing still (parked,
// or waiting above its goal) as one more obstacle for the one moving. False
// with `why` set when that cannot help.
bool add_repairs(const Scenario& scenario, const std::vector<Conflict>& conflicts, const Turns& turns,
                 std::vector<std::vector<Obstacle>>& obstacles, std::string& why) {
  bool added = false;
  for (const Conflict& c : conflicts) {
    const double t = 0.5 * (c.t_begin + c.t_end);
    int mover = -1;
    int still = -1;
    if (turns.moving_at(c.a, t) && !turns.moving_at(c.b, t)) {
      mover = c.a;
      still = c.b;
    } else if (turns.moving_at(c.b, t) && !turns.moving_at(c.a, t)) {
      mover = c.b;
      still = c.a;
    } else {
      why = uav_at(scenario, c.a).id + " and " + uav_at(scenario, c.b).id + " meet while both stand still";
      return false;
    }
    const Obstacle o{still, turns.plan.trajectories[static_cast<std::size_t>(still)].position_at(t)};
    std::vector<Obstacle>& list = obstacles[static_cast<std::size_t>(mover)];
    const auto known = std::find_if(list.begin(), list.end(), [&](const Obstacle& x) { return same_obstacle(x, o); });
    if (known != list.end() && !known->flipped) {
      known->flipped = true;  // try the other side
      added = true;
      continue;
    }
    if (known != list.end()) {
      why = "lifting " + uav_at(scenario, mover).id + " over " + uav_at(scenario, still).id +
            " does not clear it (a route waypoint or endpoint inside its envelope)";
      return false;
    }
    list.push_back(o);
    added = true;
  }
  return added;
}

std::string describe(const Scenario& scenario, const std::vector<int>& movers, const Schedule& schedule,
                     const std::vector<std::vector<Obstacle>>& obstacles, const Turns& turns) {
  std::ostringstream out;
  std::vector<int> order(movers.size());
  for (std::size_t k = 0; k < movers.size(); ++k) order[schedule.position[k]] = movers[k];
  out << "order " << id_list(scenario, order);
  int lifts = 0;
  for (const auto& list : obstacles) lifts += static_cast<int>(list.size());
  if (lifts > 0) out << "; " << lifts << " lift(s) over standing UAVs";
  int waits = 0;
  for (const char w : schedule.deferred) waits += w;
  if (waits > 0) out << "; " << waits << " wait(s) above a goal";
  out << "; latest arrival " << turns.latest_lateness << " s after its eta";
  return out.str();
}

}  // namespace

OneAtATimeSeeder::OneAtATimeSeeder(OneAtATimeOptions options) : options_(options) {}

SeedResult OneAtATimeSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  const Solution nominal = nominal_plan(scenario);
  std::vector<int> movers = conflicting_uavs(detector.report(scenario, nominal));
  const std::vector<int> in_nominal_conflict = movers;
  if (movers.empty()) return finish_seed(kName, scenario, detector, nominal, "the nominal plan is conflict-free");

  // Each round either succeeds, fails, or adds UAVs that the turns brought
  // into a conflict; there are at most N UAVs to add.
  for (int round = 0; round <= scenario.size(); ++round) {
    const Dependencies d = probe_dependencies(scenario, detector, movers);
    const std::optional<Schedule> schedule = schedule_turns(d);
    if (!schedule)
      return seed_failure(kName, "no turn order works: among " + id_list(scenario, movers) +
                                     ", a goal lies on the starts of two UAVs that must leave first");
    std::vector<std::vector<Obstacle>> obstacles(scenario.uavs.size());
    for (std::size_t c = 0; c < d.m; ++c)
      obstacles[static_cast<std::size_t>(movers[c])] = order_obstacles(scenario, d, movers, *schedule, c);

    std::vector<int> newcomers;
    for (int repair = 0; repair <= options_.max_repairs; ++repair) {
      std::string why;
      const std::optional<Turns> turns = fly_turns(scenario, movers, *schedule, obstacles, options_.lift_margin, why);
      if (!turns) return seed_failure(kName, why);
      const std::vector<Conflict> conflicts = detector.report(scenario, turns->plan);
      if (conflicts.empty()) {
        Solution plan = turns->plan;
        // A UAV that joined the turns in an earlier round may no longer need to.
        for (const int i : movers) {
          if (std::binary_search(in_nominal_conflict.begin(), in_nominal_conflict.end(), i)) continue;
          Solution back = plan;
          back.trajectories[static_cast<std::size_t>(i)] = nominal.trajectories[static_cast<std::size_t>(i)];
          if (detector.report_for(scenario, back, i).empty()) plan = std::move(back);
        }
        return finish_seed(kName, scenario, detector, std::move(plan),
                           describe(scenario, movers, *schedule, obstacles, *turns));
      }
      for (const int i : conflicting_uavs(conflicts))
        if (!std::binary_search(movers.begin(), movers.end(), i)) newcomers.push_back(i);
      if (!newcomers.empty()) break;
      if (!add_repairs(scenario, conflicts, *turns, obstacles, why)) return seed_failure(kName, why);
    }
    if (newcomers.empty())
      return seed_failure(kName, "conflicts remain after " + std::to_string(options_.max_repairs) + " repairs");
    movers.insert(movers.end(), newcomers.begin(), newcomers.end());
    std::sort(movers.begin(), movers.end());
  }
  return seed_failure(kName, "turns keep bringing new UAVs into conflict");
}

}  // namespace deconflict
