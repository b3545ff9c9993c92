#include "seeders/priority_planner.hpp"

#include "core/cost.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace deconflict {

namespace {

constexpr const char* kName = "priority";
using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Shorter than this (m) is no stretch at all.
constexpr double kTiny = 1e-9;
// Candidates tested between two looks at the clock.
constexpr int kClockEvery = 32;
// Displacing placed UAVs: the candidates considered, the most UAVs one may
// displace, and how often one UAV may be displaced in a pass.
constexpr std::size_t kBumpCandidates = 48;
constexpr std::size_t kMaxVictims = 3;
constexpr int kMaxBumps = 3;

const UavSpec& uav_at(const Scenario& scenario, int i) { return scenario.uavs[static_cast<std::size_t>(i)]; }

// A path through every route waypoint, in order.
using Path = std::vector<Vec3>;

double path_length(const Path& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

// The stretch [in, out] (arc length from the leg's start) of one leg flown
// displaced, reached over `ramp` before it and left over `ramp` after it.
struct Window {
  double in = 0.0;
  double out = 0.0;
  double ramp = 0.0;
};

// Which windows a family of paths displaces.
enum class Stretch {
  whole_leg,  // every leg, ramps of one displacement at both ends
  exit,       // every leg, displaced straight up (or sideways) at its start and back at its end
  conflicts,  // the legs of the UAV's conflicts, around them
};

// Horizontal unit vector to the left of a leg (x if the leg is vertical).
Vec3 left_of(const Vec3& a, const Vec3& b) {
  const Vec3 d(b.x() - a.x(), b.y() - a.y(), 0.0);
  const double n = d.norm();
  return n > kTiny ? Vec3(-d.y() / n, d.x() / n, 0.0) : Vec3(1.0, 0.0, 0.0);
}

// The route with the window of each leg (if it has one) displaced by
// `amount`: up (vertical) or to the left of the leg (negative: down, right).
Path detoured(const UavSpec& uav, const std::vector<std::optional<Window>>& windows, double amount, bool vertical) {
  Path path{uav.waypoints.front()};
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    const Vec3& a = uav.waypoints[l];
    const Vec3& b = uav.waypoints[l + 1];
    const double leg = (b - a).norm();
    if (windows[l] && leg > kTiny) {
      const Window& w = *windows[l];
      const Vec3 e = (b - a) / leg;
      const Vec3 shift = vertical ? Vec3(0.0, 0.0, amount) : amount * left_of(a, b);
      const double s1 = std::max(0.0, w.in - w.ramp);
      const double s4 = std::min(leg, w.out + w.ramp);
      if (s1 > kTiny) path.push_back(a + s1 * e);
      path.push_back(a + w.in * e + shift);
      if (w.out > w.in + kTiny) path.push_back(a + w.out * e + shift);
      if (s4 < leg - kTiny) path.push_back(a + s4 * e);
    }
    path.push_back(b);
  }
  return path;
}

// Arc length along the route at which each leg starts (and the total last).
std::vector<double> leg_starts(const UavSpec& uav) {
  std::vector<double> starts{0.0};
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l)
    starts.push_back(starts.back() + (uav.waypoints[l + 1] - uav.waypoints[l]).norm());
  return starts;
}

// The windows of one family for displacement `amount`. `conflict` is the
// arc-length interval of the route (flown nominally) that meets others.
std::vector<std::optional<Window>> windows_of(const UavSpec& uav, Stretch stretch, double amount,
                                              const std::optional<std::pair<double, double>>& conflict, double margin,
                                              double slope) {
  const std::vector<double> starts = leg_starts(uav);
  const double ramp = slope * std::abs(amount);
  std::vector<std::optional<Window>> windows(uav.waypoints.size() - 1);
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    const double leg = starts[l + 1] - starts[l];
    if (stretch == Stretch::exit) {
      windows[l] = Window{0.0, leg, 0.0};
    } else if (stretch == Stretch::whole_leg) {
      windows[l] = leg > 2.0 * ramp ? Window{ramp, leg - ramp, ramp} : Window{0.5 * leg, 0.5 * leg, 0.5 * leg};
    } else if (conflict) {
      const double in = std::max(conflict->first - margin, starts[l]) - starts[l];
      const double out = std::min(conflict->second + margin, starts[l + 1]) - starts[l];
      if (in <= out) windows[l] = Window{in, out, ramp};
    }
  }
  return windows;
}

// A path timed: hover at the start until `depart`, then fly it so as to pass
// arc length knots[k].first at time knots[k].second (the first knot (0,
// depart), the last (L, arrive)), then hover at the goal until `end` if it is
// later. Nothing when a moving segment breaks the speed bounds.
std::optional<Trajectory4D> timed(const UavSpec& uav, const Path& path, const std::vector<std::pair<double, double>>& knots,
                                  double end) {
  TrajectoryBuilder b(uav.start_time, path.front());
  b.hover_until(knots.front().second);
  const auto time_at = [&](double s) {
    std::size_t k = 1;
    while (k + 1 < knots.size() && knots[k].first < s) ++k;
    const auto& [s0, t0] = knots[k - 1];
    const auto& [s1, t1] = knots[k];
    return s1 > s0 ? t0 + (s - s0) / (s1 - s0) * (t1 - t0) : t1;
  };
  double arc = 0.0;
  std::size_t next_knot = 1;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double piece = (path[k] - path[k - 1]).norm();
    // Knots strictly inside this piece become points of their own.
    while (next_knot + 1 < knots.size() && knots[next_knot].first < arc + piece) {
      const double s = knots[next_knot].first;
      if (s > arc) b.fly_to_at(path[k - 1] + ((s - arc) / piece) * (path[k] - path[k - 1]), knots[next_knot].second);
      ++next_knot;
    }
    arc += piece;
    const double t = k + 1 == path.size() ? knots.back().second : time_at(arc);
    if (!(t > b.time()) && (path[k] - b.position()).norm() > TrajectoryBuilder::kMergeDistance) return std::nullopt;
    b.fly_to_at(path[k], t);
  }
  b.hover_until(end);
  if (b.size() == 1) b.hover_until(uav.eta);  // a route of one place
  Trajectory4D traj = b.build();
  if (!within_speed_bounds(uav, traj)) return std::nullopt;
  return traj;
}

// UAV i's share of J apart from the penalty.
double own_cost(const Scenario& scenario, int i, const Trajectory4D& traj) {
  const UavSpec& uav = uav_at(scenario, i);
  return trajectory_length(traj) + scenario.cost.k * speed_change_squared(uav, traj) +
         scenario.cost.eta_weight * std::abs(traj.end_time() - uav.eta);
}

bool same_points(const Trajectory4D& a, const Trajectory4D& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a.points()[k].t != b.points()[k].t || a.points()[k].p != b.points()[k].p) return false;
  return true;
}

struct Candidate {
  double cost = 0.0;
  Trajectory4D trajectory;
};

// Builds and prices the candidates of one UAV, counting them into *built;
// full once *built reaches `stop_at` (the planner's work is spent).
class Candidates {
 public:
  Candidates(const Scenario& scenario, int i, long long* built, long long stop_at)
      : scenario_(&scenario), i_(i), built_(built), stop_at_(stop_at) {}

  bool full() const { return *built_ >= stop_at_; }

  void add(const std::optional<Trajectory4D>& traj) {
    ++*built_;
    if (traj) list_.push_back(Candidate{own_cost(*scenario_, i_, *traj), *traj});
  }
  // Cheapest first; equal costs keep the order they were made in.
  std::vector<Candidate> sorted() {
    std::vector<std::size_t> rank(list_.size());
    std::iota(rank.begin(), rank.end(), std::size_t{0});
    std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return list_[a].cost < list_[b].cost; });
    std::vector<Candidate> out;
    out.reserve(list_.size());
    for (const std::size_t k : rank) out.push_back(std::move(list_[k]));
    return out;
  }

 private:
  const Scenario* scenario_;
  int i_;
  long long* built_;
  long long stop_at_;
  std::vector<Candidate> list_;
};

// The places a UAV's paths go: the route, then each family's displacements,
// least first, up before down and left before right.
std::vector<Path> paths_of(const Scenario& scenario, int i, const PriorityOptions& o,
                           const std::optional<std::pair<double, double>>& conflict, int levels, int offsets) {
  const UavSpec& uav = uav_at(scenario, i);
  const Box& bounds = uav.envelope.bounds();
  const double dz = o.level_step * 2.0 * bounds.half_size.z();
  const double dxy = o.offset_step * 2.0 * std::max(bounds.half_size.x(), bounds.half_size.y());
  const double margin = 2.0 * std::max(bounds.half_size.x(), bounds.half_size.y());
  std::vector<Path> paths{uav.waypoints};
  const auto inside = [&](const Path& p) {
    return std::all_of(p.begin(), p.end(), [&](const Vec3& q) { return scenario.workspace.contains(q); });
  };
  const auto family = [&](Stretch stretch, bool vertical, double step, int count) {
    if (!(step > 0.0)) return;
    if (stretch == Stretch::conflicts && !conflict) return;
    for (int k = 1; k <= count; ++k)
      for (const double amount : {k * step, -k * step}) {
        Path p = detoured(uav, windows_of(uav, stretch, amount, conflict, margin, o.ramp), amount, vertical);
        if (inside(p)) paths.push_back(std::move(p));
      }
  };
  family(Stretch::conflicts, true, dz, levels);
  family(Stretch::whole_leg, true, dz, levels);
  family(Stretch::exit, true, dz, levels);
  family(Stretch::conflicts, false, dxy, offsets);
  family(Stretch::whole_leg, false, dxy, offsets);
  family(Stretch::exit, false, dxy, offsets);
  return paths;
}

// Candidates that arrive at the ETA.
void on_time_candidates(const Scenario& scenario, int i, const std::vector<Path>& paths, const PriorityOptions& o,
                        Candidates& out) {
  const UavSpec& uav = uav_at(scenario, i);
  const double s = uav.start_time;
  const double e = uav.eta;
  const double duration = e - s;
  for (const Path& path : paths) {
    if (out.full()) return;
    const double length = path_length(path);
    out.add(timed(uav, path, {{0.0, s}, {length, e}}, e));
    const double slack = duration - length / uav.speed_max;
    if (slack > 0.0)
      for (int j = 1; j <= o.delays; ++j) {
        const double delay = slack * j / o.delays;
        out.add(timed(uav, path, {{0.0, s + delay}, {length, e}}, e));  // later departure, faster
        out.add(timed(uav, path, {{0.0, s}, {length, e - delay}}, e));  // earlier arrival, hover at the goal
      }
    const double v = length / duration;
    std::vector<double> first_speeds{0.5 * (uav.speed_min + v), 0.5 * (v + uav.speed_max)};
    for (const double shift : o.fine_speeds) {
      first_speeds.push_back(v * (1.0 - shift));
      first_speeds.push_back(v * (1.0 + shift));
    }
    for (const double f : {0.25, 0.5, 0.75})
      for (const double u1 : first_speeds) {
        const double split = s + f * length / u1;
        if (split < e) out.add(timed(uav, path, {{0.0, s}, {f * length, split}, {length, e}}, e));
      }
  }
}

// Candidates that leave later than they can arrive on time: departures on a
// grid reaching past `all_arrived` (every UAV placed has arrived), and that
// instant itself (the sequential turn), at nominal and at top speed.
void late_candidates(const Scenario& scenario, int i, const std::vector<Path>& paths, const PriorityOptions& o,
                     double all_arrived, Candidates& out) {
  const UavSpec& uav = uav_at(scenario, i);
  const double s = uav.start_time;
  const double reach = std::max(all_arrived - s, 0.0) + uav.duration();
  std::vector<double> delays;
  for (int j = 1; j <= o.late_steps; ++j) delays.push_back(reach * j / o.late_steps);
  if (all_arrived > s) delays.push_back(all_arrived - s);
  const double cruise = std::clamp(uav.nominal_speed(), uav.speed_min, uav.speed_max);
  for (const Path& path : paths) {
    if (out.full()) return;
    const double length = path_length(path);
    for (const double delay : delays)
      for (const double speed : {cruise, uav.speed_max}) {
        const double arrive = s + delay + length / speed;
        out.add(timed(uav, path, {{0.0, s + delay}, {length, arrive}}, uav.eta));
      }
  }
}

// The arc-length interval of the UAV's route, flown nominally, between the
// instants first and last (none when first > last).
std::optional<std::pair<double, double>> arc_between(const UavSpec& uav, double first, double last) {
  if (!(first <= last)) return std::nullopt;
  const double v = uav.nominal_speed();
  const double length = uav.route_length();
  const auto arc = [&](double t) { return std::clamp((t - uav.start_time) * v, 0.0, length); };
  return std::make_pair(arc(first), arc(last));
}

// The first and last instants at which UAV i, flying `nominal`, meets the
// UAVs of `placed` (their trajectories in plan), folded into [first, last].
void meeting_times(const Scenario& scenario, const Detector& detector, const Solution& plan,
                   const std::vector<int>& placed, int i, const Trajectory4D& nominal, double& first, double& last) {
  std::vector<int> members = placed;
  members.push_back(i);
  const Scenario sub = sub_scenario(scenario, members);
  Solution flown;
  for (const int j : placed) flown.trajectories.push_back(plan.trajectories[static_cast<std::size_t>(j)]);
  flown.trajectories.push_back(nominal);
  std::vector<char> active(members.size(), 0);
  active.back() = 1;
  for (const Conflict& c : detector.report_active(sub, flown, active)) {
    first = std::min(first, c.t_begin);
    last = std::max(last, c.t_end);
  }
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Least time to spare first, ties by index.
std::vector<int> slack_order(const Scenario& scenario, std::vector<int> uavs) {
  const auto slack = [&](int i) {
    const UavSpec& u = uav_at(scenario, i);
    return u.duration() - u.route_length() / u.speed_max;
  };
  std::stable_sort(uavs.begin(), uavs.end(), [&](int a, int b) { return slack(a) < slack(b); });
  return uavs;
}

// Whether UAV a standing at pa and UAV b standing at pb overlap (some box
// of one strictly overlaps some box of the other on every axis).
bool standing_overlap(const UavSpec& a, const Vec3& pa, const UavSpec& b, const Vec3& pb) {
  for (const Box& x : a.envelope.boxes())
    for (const Box& y : b.envelope.boxes()) {
      const Vec3 d = (pa + x.center) - (pb + y.center);
      const Vec3 h = x.half_size + y.half_size;
      if (std::abs(d.x()) < h.x() && std::abs(d.y()) < h.y() && std::abs(d.z()) < h.z()) return true;
    }
  return false;
}

// `order` (a priority order) made to respect what taking turns needs: a
// UAV whose goal overlaps another's start flies after that one has left.
// Kahn's algorithm, taking the earliest UAV of `order` that is free; on a
// cycle, the earliest one left.
std::vector<int> turn_order(const Scenario& scenario, const std::vector<int>& order) {
  const std::size_t m = order.size();
  std::vector<std::vector<std::size_t>> after(m);  // after[k]: those that must wait for k
  std::vector<int> waiting_for(m, 0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      if (a == b) continue;
      const UavSpec& ua = uav_at(scenario, order[a]);
      const UavSpec& ub = uav_at(scenario, order[b]);
      if (standing_overlap(ua, ua.waypoints.back(), ub, ub.waypoints.front())) {  // a lands where b starts
        after[b].push_back(a);
        ++waiting_for[a];
      }
    }
  std::vector<char> done(m, 0);
  std::vector<int> out;
  for (std::size_t step = 0; step < m; ++step) {
    std::size_t next = m;
    for (std::size_t k = 0; k < m && next == m; ++k)
      if (!done[k] && waiting_for[k] == 0) next = k;
    for (std::size_t k = 0; k < m && next == m; ++k)
      if (!done[k]) next = k;
    done[next] = 1;
    out.push_back(order[next]);
    for (const std::size_t w : after[next]) --waiting_for[w];
  }
  return out;
}

struct Pass {
  std::optional<Solution> plan;
  int failed = -1;   // the UAV that found no clear candidate
  int blocker = -1;  // what blocked its last candidate
  bool out_of_time = false;
};

class Planner {
 public:
  Planner(const Scenario& scenario, const Detector& detector, const PriorityOptions& options)
      : sc_(scenario), detector_(detector), o_(options), nominal_(nominal_plan(scenario)), base_(nominal_) {}

  // The UAVs of `uavs` planned again in that order against every other UAV
  // of `plan`, which keep their trajectories; those looked up in `index`
  // (of `plan`) when there is one.
  std::optional<Solution> replan(const Solution& plan, const std::vector<int>& uavs, const PlanIndex* index) {
    base_ = plan;
    freed_ = sorted(uavs);
    index_ = index;
    fixed_ = fixed_uavs(sc_, freed_);
    const Pass result = run_pass(uavs, false);
    if (!result.plan) return std::nullopt;
    return improved(*result.plan, uavs);
  }

  // The work done so far (PriorityOptions::max_work): a candidate built
  // one unit, a candidate tested two.
  long long work() const { return built_ + 2 * checks_; }

  SeedResult run() {
    const std::vector<Conflict> conflicts = detector_.report(sc_, nominal_);
    if (conflicts.empty()) return finish_seed(kName, sc_, detector_, nominal_, "the nominal plan is conflict-free");
    const std::vector<int> variables = conflicting_uavs(conflicts);
    fixed_ = fixed_uavs(sc_, variables);
    far_ = 1.0;
    for (const UavSpec& u : sc_.uavs) far_ = std::max(far_, u.eta);
    for (const int i : variables) far_ += 2.0 * uav_at(sc_, i).duration();

    std::vector<int> first_order = slack_order(sc_, variables);
    std::vector<int> order = first_order;
    std::string why;
    const int passes = 2 * std::max(o_.max_orders, 1);
    for (int pass = 0; pass < passes; ++pass) {
      const bool sequential = pass >= passes / 2;
      if (pass == passes / 2) order = turn_order(sc_, first_order);
      const Pass result = run_pass(order, sequential);
      if (result.plan) return finish(improved(*result.plan, order), pass, sequential);
      if (result.out_of_time) {
        std::ostringstream note;
        note << "the time budget ran out in pass " << pass + 1 << (why.empty() ? "" : " (" + why + ")");
        return seed_failure(kName, note.str());
      }
      std::ostringstream failure;
      failure << uav_at(sc_, result.failed).id << " finds no clear candidate"
              << (result.blocker >= 0 ? ", the last blocked by " + uav_at(sc_, result.blocker).id : "");
      if (why.empty() || sequential) why = failure.str();
      if (!reorder(order, first_order, result, sequential)) {
        if (sequential) break;
        pass = passes / 2 - 1;  // no free order left to try: the sequential passes
      }
    }
    return seed_failure(kName, why + " in every order tried, free and sequential");
  }

 private:
  // The order of the next pass after `failed`: a UAV not in conflict that
  // blocked it becomes a variable, placed first (it was boxing the other
  // in); in a sequential pass, a later UAV whose parked start blocked it
  // goes just before it; otherwise the UAV that failed goes first. False
  // when nothing changes (it failed while first).
  bool reorder(std::vector<int>& order, std::vector<int>& first_order, const Pass& failed, bool sequential) {
    const int b = failed.blocker;
    const auto fixed_at = std::find(fixed_.begin(), fixed_.end(), b);
    if (b >= 0 && fixed_at != fixed_.end()) {
      fixed_.erase(fixed_at);
      order.insert(order.begin(), b);
      first_order.insert(first_order.begin(), b);
      return true;
    }
    const auto f = std::find(order.begin(), order.end(), failed.failed);
    const auto at_b = std::find(order.begin(), order.end(), b);
    if (sequential && at_b != order.end() && at_b > f) {
      std::rotate(f, at_b, at_b + 1);
      return true;
    }
    if (f == order.begin()) return false;
    std::rotate(order.begin(), f, f + 1);
    return true;
  }

  // The deadline passed or the work allowed is done.
  bool past_deadline() const { return out_of_work() || (o_.deadline && Clock::now() >= *o_.deadline); }
  bool out_of_work() const { return o_.max_work && work() >= *o_.max_work; }
  // Where building candidates stops: the work left, all of it in candidates.
  long long built_stop() const {
    return o_.max_work ? *o_.max_work - 2 * checks_ : std::numeric_limits<long long>::max();
  }

  Pass run_pass(const std::vector<int>& order, bool sequential) const {
    Pass pass;
    Solution plan = base_;
    std::vector<int> placed = fixed_;
    std::vector<int> queue = order;
    std::vector<int> bumped(static_cast<std::size_t>(sc_.size()), 0);
    int bumps_left = 4 * static_cast<int>(order.size());
    double all_arrived = -kInfinity;
    for (const int f : fixed_) all_arrived = std::max(all_arrived, plan.trajectories[static_cast<std::size_t>(f)].end_time());
    for (std::size_t k = 0; k < queue.size(); ++k) {
      if (past_deadline()) {
        pass.out_of_time = true;
        return pass;
      }
      const int i = queue[k];
      PairwiseChecker checker = checker_for(plan, i, placed);
      if (sequential)
        for (std::size_t later = k + 1; later < queue.size(); ++later) {
          const UavSpec& u = uav_at(sc_, queue[later]);
          checker.add_other(queue[later], parked_at(u.waypoints.front(), u.start_time, far_));
        }
      const Trajectory4D& nominal = nominal_.trajectories[static_cast<std::size_t>(i)];
      if (checker.clear(nominal)) {
        all_arrived = std::max(all_arrived, nominal.end_time());
        plan.trajectories[static_cast<std::size_t>(i)] = nominal;
        placed.push_back(i);
        continue;
      }
      const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, placed, i, nominal);
      std::optional<Trajectory4D> chosen = place(i, checker, conflict, all_arrived, pass);
      if (pass.out_of_time) return pass;
      if (!chosen && !sequential && bumps_left > 0) {
        // Placed anyway where it displaces the fewest UAVs placed before it
        // (each at most kMaxBumps times); they are planned again later.
        std::vector<int> victims;
        chosen = bumping(i, checker, conflict, all_arrived, bumped, victims);
        for (const int v : victims) {
          placed.erase(std::find(placed.begin(), placed.end(), v));
          ++bumped[static_cast<std::size_t>(v)];
          --bumps_left;
          queue.push_back(v);
        }
      }
      if (!chosen) {
        pass.failed = i;
        pass.blocker = checker.last_blocker();
        return pass;
      }
      all_arrived = std::max(all_arrived, chosen->end_time());
      plan.trajectories[static_cast<std::size_t>(i)] = std::move(*chosen);
      placed.push_back(i);
    }
    pass.plan = std::move(plan);
    return pass;
  }

  std::vector<Candidate> on_time_list(int i, const std::optional<std::pair<double, double>>& conflict) const {
    Candidates list(sc_, i, &built_, built_stop());
    on_time_candidates(sc_, i, paths_of(sc_, i, o_, conflict, o_.levels, o_.offsets), o_, list);
    return list.sorted();
  }

  std::vector<Candidate> late_list(int i, const std::optional<std::pair<double, double>>& conflict,
                                   double all_arrived) const {
    Candidates list(sc_, i, &built_, built_stop());
    late_candidates(sc_, i, paths_of(sc_, i, o_, conflict, std::min(o_.levels, 3), std::min(o_.offsets, 2)), o_,
                    all_arrived, list);
    return list.sorted();
  }

  // The cheapest clear candidate of UAV i: the nominal trajectory, then the
  // on-time ones, then the late ones.
  std::optional<Trajectory4D> place(int i, PairwiseChecker& checker,
                                    const std::optional<std::pair<double, double>>& conflict, double all_arrived,
                                    Pass& pass) const {
    const Trajectory4D& nominal = nominal_.trajectories[static_cast<std::size_t>(i)];
    if (checker.clear(nominal)) return nominal;
    if (std::optional<Trajectory4D> t = first_clear(on_time_list(i, conflict), checker, pass)) return t;
    if (pass.out_of_time) return std::nullopt;
    return first_clear(late_list(i, conflict, all_arrived), checker, pass);
  }

  // Among the cheapest on-time candidates, then the cheapest late ones, the
  // one that conflicts with the fewest others, all of them variables that
  // may still be displaced (fewest first, then cheapest); those in `victims`.
  std::optional<Trajectory4D> bumping(int i, PairwiseChecker& checker,
                                      const std::optional<std::pair<double, double>>& conflict, double all_arrived,
                                      const std::vector<int>& bumped, std::vector<int>& victims,
                                      bool on_time_only = false) const {
    std::optional<Trajectory4D> best;
    std::size_t fewest = kMaxVictims + 1;
    std::vector<std::vector<Candidate>> lists{on_time_list(i, conflict)};
    if (!on_time_only) lists.push_back(late_list(i, conflict, all_arrived));
    for (std::vector<Candidate>& list : lists) {
      const std::size_t tried = std::min(list.size(), kBumpCandidates);
      for (std::size_t k = 0; k < tried && fewest > 1 && !out_of_work(); ++k) {
        std::vector<int> met = checker.blockers(list[k].trajectory, fewest - 1);
        if (met.size() >= fewest) continue;
        const bool movable = std::all_of(met.begin(), met.end(), [&](int j) {
          return std::find(fixed_.begin(), fixed_.end(), j) == fixed_.end() &&
                 bumped[static_cast<std::size_t>(j)] < kMaxBumps;
        });
        if (!movable) continue;
        fewest = met.size();
        victims = std::move(met);
        best = std::move(list[k].trajectory);
      }
      if (best) break;
    }
    if (!best) victims.clear();
    return best;
  }

  std::optional<Trajectory4D> first_clear(std::vector<Candidate> candidates, PairwiseChecker& checker,
                                          Pass& pass) const {
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (out_of_work() || (k % kClockEvery == kClockEvery - 1 && past_deadline())) {
        pass.out_of_time = true;
        return std::nullopt;
      }
      if (checker.clear(candidates[k].trajectory)) return std::move(candidates[k].trajectory);
    }
    return std::nullopt;
  }

  // The variables' share of J.
  double plan_cost(const Solution& plan, const std::vector<int>& variables) const {
    double total = 0.0;
    for (const int i : variables) total += own_cost(sc_, i, plan.trajectories[static_cast<std::size_t>(i)]);
    return total;
  }

  std::vector<int> late_in(const Solution& plan, const std::vector<int>& order) const {
    std::vector<int> late;
    for (const int i : order)
      if (plan.trajectories[static_cast<std::size_t>(i)].end_time() - uav_at(sc_, i).eta > kOnTimeTolerance)
        late.push_back(i);
    return late;
  }

  // A complete plan with late UAVs made better, as far as the deadline
  // allows: free passes with the late UAVs first (kept when cheaper), then
  // each late UAV planned again against all the others as they are (kept
  // when cheaper: the trajectory it has is clear of them, so a plan is
  // never lost), then on time where it displaces a few others.
  Solution improved(Solution best, std::vector<int> order) const {
    double best_cost = plan_cost(best, order);
    for (int round = 0; round < o_.max_orders && !past_deadline(); ++round) {
      const std::vector<int> late = late_in(best, order);
      if (late.empty()) break;
      std::stable_partition(order.begin(), order.end(),
                            [&](int i) { return std::find(late.begin(), late.end(), i) != late.end(); });
      const Pass result = run_pass(order, false);
      if (!result.plan) break;
      const double cost = plan_cost(*result.plan, order);
      if (cost >= best_cost) break;
      best = *result.plan;
      best_cost = cost;
    }
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      replan_alone(best, i);
    }
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      repair_late(best, i);
    }
    return best;
  }

  // A checker for UAV i against every other UAV of plan (their indices in `others`).
  PairwiseChecker checker_against_all(const Solution& plan, int i, std::vector<int>& others) const {
    for (int j = 0; j < sc_.size(); ++j)
      if (j != i) others.push_back(j);
    return checker_for(plan, i, others);
  }

  bool is_freed(int j) const { return std::binary_search(freed_.begin(), freed_.end(), j); }

  // A checker for UAV i against the UAVs of `placed` (their trajectories in
  // plan): with an index, the UAVs not freed are its plan's, looked up
  // there, and only the freed ones are held one by one.
  PairwiseChecker checker_for(const Solution& plan, int i, const std::vector<int>& placed) const {
    PairwiseChecker checker = index_ != nullptr ? PairwiseChecker(sc_, detector_, i, index_, &freed_)
                                                : PairwiseChecker(sc_, detector_, i);
    checker.tally_into(&checks_);
    for (const int j : placed)
      if (j != i && (index_ == nullptr || is_freed(j))) checker.add_other(j, plan.trajectories[static_cast<std::size_t>(j)]);
    return checker;
  }

  // The arc-length interval of UAV i's route, flown nominally, in which it
  // meets the UAVs of `placed` (their trajectories in plan), if it does.
  std::optional<std::pair<double, double>> conflict_arc(const Solution& plan, const std::vector<int>& placed, int i,
                                                        const Trajectory4D& nominal) const {
    double first = kInfinity;
    double last = -kInfinity;
    ++checks_;  // the nominal trajectory tested against the placed UAVs
    if (index_ == nullptr) {
      meeting_times(sc_, detector_, plan, placed, i, nominal, first, last);
      return arc_between(uav_at(sc_, i), first, last);
    }
    std::vector<int> freed_placed;
    for (const int j : placed)
      if (j != i && is_freed(j)) freed_placed.push_back(j);
    if (!freed_placed.empty()) meeting_times(sc_, detector_, plan, freed_placed, i, nominal, first, last);
    const TrajectoryChange change{i, &nominal};
    for (const Conflict& c : index_->changed_conflicts({&change, 1})) {
      if ((c.a != i && c.b != i) || is_freed(c.a == i ? c.b : c.a)) continue;
      first = std::min(first, c.t_begin);
      last = std::max(last, c.t_end);
    }
    return arc_between(uav_at(sc_, i), first, last);
  }

  // Late UAV i on time where it displaces a few others, which are planned
  // again around it; kept when the UAVs involved cost less in all.
  void repair_late(Solution& plan, int i) const {
    const auto ui = static_cast<std::size_t>(i);
    std::vector<int> others;
    PairwiseChecker checker = checker_against_all(plan, i, others);
    const std::optional<std::pair<double, double>> conflict =
        conflict_arc(plan, others, i, nominal_.trajectories[ui]);
    std::vector<int> victims;
    const std::vector<int> none(static_cast<std::size_t>(sc_.size()), 0);
    std::optional<Trajectory4D> on_time = bumping(i, checker, conflict, -kInfinity, none, victims, true);
    if (!on_time || victims.empty()) return;
    Solution trial = plan;
    trial.trajectories[ui] = std::move(*on_time);
    double before = own_cost(sc_, i, plan.trajectories[ui]);
    double after = own_cost(sc_, i, trial.trajectories[ui]);
    for (const int v : victims) {
      const auto uv = static_cast<std::size_t>(v);
      before += own_cost(sc_, v, plan.trajectories[uv]);
      std::optional<Trajectory4D> t = place_among_all(trial, v);
      if (!t) return;
      after += own_cost(sc_, v, *t);
      trial.trajectories[uv] = std::move(*t);
    }
    if (after < before) plan = std::move(trial);
  }

  // UAV i placed anew against every other UAV's trajectory in plan.
  std::optional<Trajectory4D> place_among_all(const Solution& plan, int i) const {
    std::vector<int> others;
    PairwiseChecker checker = checker_against_all(plan, i, others);
    double all_arrived = -kInfinity;
    for (const int j : others) all_arrived = std::max(all_arrived, plan.trajectories[static_cast<std::size_t>(j)].end_time());
    Pass pass;
    const std::optional<std::pair<double, double>> conflict =
        conflict_arc(plan, others, i, nominal_.trajectories[static_cast<std::size_t>(i)]);
    return place(i, checker, conflict, all_arrived, pass);
  }

  // UAV i planned again against every other UAV's trajectory in plan, kept
  // when it costs less.
  void replan_alone(Solution& plan, int i) const {
    const auto ui = static_cast<std::size_t>(i);
    std::optional<Trajectory4D> t = place_among_all(plan, i);
    if (t && own_cost(sc_, i, *t) < own_cost(sc_, i, plan.trajectories[ui])) plan.trajectories[ui] = std::move(*t);
  }

  SeedResult finish(Solution plan, int pass, bool sequential) const {
    int changed = 0;
    int late = 0;
    double latest = 0.0;
    for (int i = 0; i < sc_.size(); ++i) {
      const Trajectory4D& t = plan.trajectories[static_cast<std::size_t>(i)];
      const Trajectory4D& n = nominal_.trajectories[static_cast<std::size_t>(i)];
      if (!same_points(t, n)) ++changed;
      const double lateness = t.end_time() - uav_at(sc_, i).eta;
      if (lateness > kOnTimeTolerance) {
        ++late;
        latest = std::max(latest, lateness);
      }
    }
    std::ostringstream note;
    note << "pass " << pass + 1 << (sequential ? " (sequential)" : "") << "; " << changed << " UAV(s) re-planned, "
         << late << " late";
    if (late > 0) note << " (latest " << latest << " s after its eta)";
    return finish_seed(kName, sc_, detector_, std::move(plan), note.str());
  }

  const Scenario& sc_;
  const Detector& detector_;
  const PriorityOptions& o_;
  const Solution nominal_;
  Solution base_;  // what the UAVs not being placed fly
  std::vector<int> fixed_;
  std::vector<int> freed_;             // a repair's UAVs, ascending
  const PlanIndex* index_ = nullptr;  // a repair's index of base_
  double far_ = 1.0;  // after every plan this seeder can make: the end of a parked start
  mutable long long built_ = 0;   // candidates built and priced
  mutable long long checks_ = 0;  // candidates tested against the UAVs they must avoid
};

}  // namespace

PriorityPlannerSeeder::PriorityPlannerSeeder(PriorityOptions options) : options_(options) {}

std::optional<Solution> replan_uavs(const Scenario& scenario, const Detector& detector, const Solution& plan,
                                    const std::vector<int>& uavs, const PriorityOptions& options,
                                    const PlanIndex* index, long long* work) {
  Planner planner(scenario, detector, options);
  std::optional<Solution> out = planner.replan(plan, uavs, index);
  if (work != nullptr) *work += planner.work();
  return out;
}

SeedResult PriorityPlannerSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  return Planner(scenario, detector, options_).run();
}

}  // namespace deconflict
