#include "seeders/roundabout.hpp"

#include "core/cost.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>

namespace deconflict {

namespace {

constexpr const char* kName = "roundabout";
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A leg's ends must lie this much farther from the centre than the ring.
constexpr double kOutsideRing = 1.05;
// Ring radii tried, as multiples of the smallest that separates the members.
constexpr double kRadiusFactors[] = {1.0, 1.5, 2.0, 3.0};
// Rounds of moving a ring off leg ends and walls.
constexpr int kPlacementRounds = 4;

double wrap_angle(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

double circular_distance(double a, double b) {
  const double d = wrap_angle(a - b);
  return std::min(d, kTwoPi - d);
}

Vec3 radial(double phi) { return Vec3(std::cos(phi), std::sin(phi), 0.0); }
Vec3 tangent_ccw(double phi) { return Vec3(-std::sin(phi), std::cos(phi), 0.0); }
Vec3 flat(const Vec3& p) { return Vec3(p.x(), p.y(), 0.0); }

double path_length(const std::vector<Vec3>& points, std::size_t from, std::size_t to) {
  double total = 0.0;
  for (std::size_t k = from; k < to; ++k) total += (points[k + 1] - points[k]).norm();
  return total;
}

// How far an envelope's boxes reach from the reference point along x or y.
double horizontal_reach(const Envelope& envelope) {
  double reach = 0.0;
  for (const Box& b : envelope.boxes())
    for (int k = 0; k < 2; ++k) reach = std::max(reach, std::abs(b.center[k]) + b.half_size[k]);
  return reach;
}

// Connected components of the conflict graph, each sorted, ordered by their
// smallest member.
std::vector<std::vector<int>> components(int n, const std::vector<Conflict>& conflicts) {
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  for (const Conflict& c : conflicts) {
    const int ra = find(c.a);
    const int rb = find(c.b);
    if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::map<int, std::vector<int>> by_root;
  for (const int i : conflicting_uavs(conflicts)) by_root[find(i)].push_back(i);
  std::vector<std::vector<int>> out;
  for (auto& [root, members] : by_root) out.push_back(std::move(members));
  return out;
}

// A cluster of conflicts and, for each member, the time of its first one.
struct Cluster {
  std::vector<int> members;
  Vec3 centre = Vec3::Zero();  // horizontal; z unused
  std::map<int, double> first_conflict;
  double separation = 0.0;  // largest horizontal separation two members need (m)
};

std::optional<Cluster> make_cluster(const Scenario& scenario, const Solution& nominal,
                                    const std::vector<Conflict>& conflicts, std::vector<int> members,
                                    double cluster_radius, std::string& why) {
  Cluster cluster;
  cluster.members = std::move(members);
  std::vector<Vec3> points;
  for (const Conflict& c : conflicts) {
    if (!std::binary_search(cluster.members.begin(), cluster.members.end(), c.a)) continue;
    const double t = 0.5 * (c.t_begin + c.t_end);
    points.push_back(flat(0.5 * (nominal.trajectories[static_cast<std::size_t>(c.a)].position_at(t) +
                                 nominal.trajectories[static_cast<std::size_t>(c.b)].position_at(t))));
    for (const int i : {c.a, c.b}) {
      const auto it = cluster.first_conflict.find(i);
      if (it == cluster.first_conflict.end() || c.t_begin < it->second) cluster.first_conflict[i] = c.t_begin;
    }
  }
  for (const Vec3& p : points) cluster.centre += p;
  cluster.centre /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const Vec3& p : points) spread = std::max(spread, (p - cluster.centre).norm());
  if (spread > cluster_radius) {
    std::ostringstream out;
    out << "the conflicts of " << id_list(scenario, cluster.members) << " lie up to " << spread
        << " m from their centre, beyond cluster_radius " << cluster_radius << " m";
    why = out.str();
    return std::nullopt;
  }
  double reach = 0.0;
  for (const int i : cluster.members) reach = std::max(reach, horizontal_reach(uav_at(scenario, i).envelope));
  cluster.separation = 2.0 * reach;
  return cluster;
}

// The route leg (index of its end waypoint) a UAV flies at time t of its
// nominal plan.
std::size_t leg_at(const UavSpec& uav, double t) {
  const double along = uav.nominal_speed() * (t - uav.start_time);
  double walked = 0.0;
  std::size_t last = 1;
  for (std::size_t w = 1; w < uav.waypoints.size(); ++w) {
    const double leg = (uav.waypoints[w] - uav.waypoints[w - 1]).norm();
    if (leg == 0.0) continue;
    last = w;
    walked += leg;
    if (along < walked) return w;
  }
  return last;
}

// One UAV's way around a ring, before timing: its whole path, and where
// the ring-speed stretch (lead in, ring, lead out) begins and ends.
struct RingPath {
  int uav = 0;
  std::vector<Vec3> points;
  std::size_t lead_in = 0;   // index of the point where the ring speed begins
  std::size_t lead_out = 0;  // ... and ends
  double phi_in = 0.0;       // angle of the entry point on the ring
  double lead_in_length = 0.0;
  double pre_length = 0.0;   // start to lead_in
  double ring_length = 0.0;  // lead_in to lead_out
  double post_length = 0.0;  // lead_out to goal
};

std::optional<RingPath> ring_path(const Scenario& scenario, int i, std::size_t leg, const Vec3& centre, double radius,
                                  double arc_step, std::string& why) {
  const UavSpec& uav = uav_at(scenario, i);
  const Vec3& a = uav.waypoints[leg - 1];
  const Vec3& b = uav.waypoints[leg];
  const Vec3 ca = flat(a) - centre;
  const Vec3 cb = flat(b) - centre;
  const double da = ca.norm();
  const double db = cb.norm();
  if (da < kOutsideRing * radius || db < kOutsideRing * radius) {
    std::ostringstream out;
    out << uav.id << "'s leg ends within " << std::min(da, db) << " m of the ring's centre (radius " << radius
        << " m)";
    why = out.str();
    return std::nullopt;
  }
  // Counter-clockwise: enter where the tangent from a runs along the ring's
  // direction, leave where the ring's direction runs on to b.
  const double phi_in = std::atan2(ca.y(), ca.x()) + std::acos(radius / da);
  const double phi_out = std::atan2(cb.y(), cb.x()) - std::acos(radius / db);
  const double sweep = wrap_angle(phi_out - phi_in);
  const int pieces = std::max(1, static_cast<int>(std::ceil(sweep / arc_step - 1e-9)));
  const double step = sweep / pieces;

  const Vec3 entry = centre + radius * radial(phi_in);
  const Vec3 exit = centre + radius * radial(phi_out);
  const double lead_in = std::min(radius, 0.5 * std::sqrt(da * da - radius * radius));
  const double lead_out = std::min(radius, 0.5 * std::sqrt(db * db - radius * radius));
  // Horizontal path of the leg; vertices of the circumscribed polygon keep
  // every piece outside the ring.
  std::vector<Vec3> horizontal{flat(a), entry - lead_in * tangent_ccw(phi_in), entry};
  for (int j = 0; j < pieces; ++j)
    horizontal.push_back(centre + (radius / std::cos(0.5 * step)) * radial(phi_in + (j + 0.5) * step));
  horizontal.push_back(exit);
  horizontal.push_back(exit + lead_out * tangent_ccw(phi_out));
  horizontal.push_back(flat(b));
  const double total = path_length(horizontal, 0, horizontal.size() - 1);

  RingPath path;
  path.uav = i;
  path.phi_in = phi_in;
  path.lead_in_length = lead_in;
  for (std::size_t w = 0; w < leg; ++w) path.points.push_back(uav.waypoints[w]);
  double walked = 0.0;
  for (std::size_t k = 1; k + 1 < horizontal.size(); ++k) {
    walked += (horizontal[k] - horizontal[k - 1]).norm();
    const double z = a.z() + (b.z() - a.z()) * walked / total;
    path.points.push_back(Vec3(horizontal[k].x(), horizontal[k].y(), z));
  }
  for (std::size_t w = leg; w < uav.waypoints.size(); ++w) path.points.push_back(uav.waypoints[w]);
  path.lead_in = leg;                         // the point after a
  path.lead_out = leg + horizontal.size() - 3;  // the point before b
  path.pre_length = path_length(path.points, 0, path.lead_in);
  path.ring_length = path_length(path.points, path.lead_in, path.lead_out);
  path.post_length = path_length(path.points, path.lead_out, path.points.size() - 1);
  for (const Vec3& p : path.points)
    if (!scenario.workspace.contains(p)) {
      why = "a ring of radius " + std::to_string(radius) + " m leaves the workspace";
      return std::nullopt;
    }
  return path;
}

// The times of one UAV's way around the ring.
struct Timing {
  double earliest_entry = 0.0;   // at the ring (lead_in point + lead) flying speed_max before
  double preferred_entry = 0.0;  // when one common speed before and after the ring meets the eta
};

Timing timing_of(const UavSpec& uav, const RingPath& p, double ring_speed) {
  const double lead = p.lead_in_length / ring_speed;
  Timing t;
  t.earliest_entry = uav.start_time + p.pre_length / uav.speed_max + lead;
  const double outside = uav.duration() - p.ring_length / ring_speed;
  const double speed = outside > 0.0 ? std::clamp((p.pre_length + p.post_length) / outside, uav.speed_min,
                                                  uav.speed_max)
                                     : uav.speed_max;
  t.preferred_entry = std::max(t.earliest_entry, uav.start_time + p.pre_length / speed + lead);
  return t;
}

// The trajectory that reaches the ring's entry point at `entry`.
Trajectory4D timed_trajectory(const UavSpec& uav, const RingPath& p, double ring_speed, double entry) {
  const double lead_in_at = entry - p.lead_in_length / ring_speed;
  TrajectoryBuilder b(uav.start_time, p.points.front());
  const double before = lead_in_at - uav.start_time;
  double speed = std::min(p.pre_length / before, uav.speed_max);
  if (speed < uav.speed_min) {  // even the slowest flight would be early: wait at the start
    b.hover_until(lead_in_at - p.pre_length / uav.speed_min);
    speed = uav.speed_min;
  }
  for (std::size_t k = 1; k <= p.lead_in; ++k) b.fly_to(p.points[k], speed);
  for (std::size_t k = p.lead_in + 1; k <= p.lead_out; ++k) b.fly_to(p.points[k], ring_speed);
  const double left = uav.eta - b.time();
  speed = left > 0.0 ? std::min(p.post_length / left, uav.speed_max) : uav.speed_max;
  if (speed < uav.speed_min) {
    b.hover_until(uav.eta - p.post_length / uav.speed_min);
    speed = uav.speed_min;
  }
  for (std::size_t k = p.lead_out + 1; k < p.points.size(); ++k) b.fly_to(p.points[k], speed);
  Trajectory4D traj = b.build();
  if (std::abs(traj.end_time() - uav.eta) <= 1e-9 && traj.points()[traj.size() - 2].t < uav.eta)
    traj.points().back().t = uav.eta;
  return traj;
}

// Entry times on one ring: each member in order of preferred entry takes the
// first moment from then on at which its slot angle (entry angle minus the
// ring's turn since time 0) keeps `gap` from every slot already taken.
std::vector<double> slot_entries(const std::vector<RingPath>& paths, const std::vector<Timing>& timings,
                                 double omega, double gap) {
  const std::size_t n = paths.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return timings[x].preferred_entry < timings[y].preferred_entry;
  });
  std::vector<double> entries(n, 0.0);
  std::vector<double> slots;
  constexpr double kSlack = 1e-9;
  for (const std::size_t k : order) {
    const double base = timings[k].preferred_entry;
    const double slot0 = paths[k].phi_in - omega * base;
    std::vector<double> delays{0.0};
    for (const double s : slots) delays.push_back(wrap_angle(slot0 - (s - gap)) / omega);
    std::sort(delays.begin(), delays.end());
    double chosen = delays.back();
    for (const double d : delays) {
      const double slot = slot0 - omega * d;
      if (std::all_of(slots.begin(), slots.end(),
                      [&](double s) { return circular_distance(slot, s) >= gap - kSlack; })) {
        chosen = d;
        break;
      }
    }
    entries[k] = base + chosen;
    slots.push_back(slot0 - omega * chosen);
  }
  return entries;
}

// The trajectories of one cluster's members around a ring of `radius`.
std::optional<std::vector<std::pair<int, Trajectory4D>>> fly_ring(const Scenario& scenario, const Cluster& cluster,
                                                                  double radius, double margin, double arc_step,
                                                                  std::string& why) {
  const std::size_t n = cluster.members.size();
  const double outer = radius / std::cos(0.5 * arc_step);
  std::vector<std::size_t> legs;
  for (const int i : cluster.members) legs.push_back(leg_at(uav_at(scenario, i), cluster.first_conflict.at(i)));
  // The ring is moved off a member's leg end that lies inside it (a conflict
  // next to a start or goal), and inwards from a wall, a few times over.
  Vec3 centre = cluster.centre;
  for (int round = 0; round < kPlacementRounds; ++round) {
    for (std::size_t k = 0; k < cluster.members.size(); ++k) {
      const UavSpec& uav = uav_at(scenario, cluster.members[k]);
      for (const Vec3& end : {uav.waypoints[legs[k] - 1], uav.waypoints[legs[k]]}) {
        const Vec3 away = centre - flat(end);
        const double clear = kOutsideRing * radius * (1.0 + 1e-3);
        if (away.norm() >= clear) continue;
        const Vec3 leg = flat(uav.waypoints[legs[k]] - uav.waypoints[legs[k] - 1]);
        const Vec3 direction = away.norm() > 1e-9 ? away.normalized() : Vec3(-leg.y(), leg.x(), 0.0).normalized();
        centre = flat(end) + clear * direction;
      }
    }
    for (int k = 0; k < 2; ++k) {
      const double lo = scenario.workspace.min[k] + outer;
      const double hi = scenario.workspace.max[k] - outer;
      if (lo > hi) {
        why = "a ring of radius " + std::to_string(radius) + " m does not fit in the workspace";
        return std::nullopt;
      }
      centre[k] = std::clamp(centre[k], lo, hi);
    }
  }
  std::vector<RingPath> paths;
  for (const int i : cluster.members) {
    std::optional<RingPath> p = ring_path(scenario, i, legs[paths.size()], centre, radius, arc_step, why);
    if (!p) return std::nullopt;
    paths.push_back(std::move(*p));
  }
  // One ring speed for all: the median on-time speed, within every member's bounds.
  double low = 0.0;
  double high = std::numeric_limits<double>::infinity();
  std::vector<double> speeds;
  for (const RingPath& p : paths) {
    const UavSpec& uav = uav_at(scenario, p.uav);
    low = std::max(low, uav.speed_min);
    high = std::min(high, uav.speed_max);
    speeds.push_back((p.pre_length + p.ring_length + p.post_length) / uav.duration());
  }
  if (low > high) {
    why = "the speed bounds of " + id_list(scenario, cluster.members) + " share no ring speed";
    return std::nullopt;
  }
  std::sort(speeds.begin(), speeds.end());
  const double ring_speed = std::clamp(speeds[speeds.size() / 2], low, high);

  std::vector<Timing> timings;
  for (const RingPath& p : paths) timings.push_back(timing_of(uav_at(scenario, p.uav), p, ring_speed));
  const double needed = std::sqrt(2.0) * cluster.separation * (1.0 + margin);
  const double gap = 2.0 * std::asin(std::min(1.0, needed / (2.0 * radius)));
  const std::vector<double> entries = slot_entries(paths, timings, ring_speed / radius, gap);

  std::vector<std::pair<int, Trajectory4D>> out;
  for (std::size_t k = 0; k < n; ++k)
    out.emplace_back(paths[k].uav, timed_trajectory(uav_at(scenario, paths[k].uav), paths[k], ring_speed, entries[k]));
  return out;
}

// The smallest radius at which n members 2π/n apart on the ring keep their
// horizontal separation (a chord of √2 times it keeps it along x or y).
double base_radius(const Cluster& cluster, double margin) {
  const double n = static_cast<double>(std::max<std::size_t>(cluster.members.size(), 2));
  return std::sqrt(2.0) * cluster.separation * (1.0 + margin) / (2.0 * std::sin(kPi / n));
}

}  // namespace

RoundaboutSeeder::RoundaboutSeeder(RoundaboutOptions options) : options_(options) {}

SeedResult RoundaboutSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  const Solution nominal = nominal_plan(scenario);
  const std::vector<Conflict> conflicts = detector.report(scenario, nominal);
  if (conflicts.empty()) return finish_seed(kName, scenario, detector, nominal, "the nominal plan is conflict-free");

  std::vector<Cluster> clusters;
  for (std::vector<int>& members : components(scenario.size(), conflicts)) {
    std::string why;
    std::optional<Cluster> c = make_cluster(scenario, nominal, conflicts, std::move(members),
                                            options_.cluster_radius, why);
    if (!c) return seed_failure(kName, why);
    clusters.push_back(std::move(*c));
  }

  const double arc_step = options_.arc_step_deg * kPi / 180.0;
  std::optional<Solution> best;
  double best_cost = std::numeric_limits<double>::infinity();
  double best_factor = 0.0;
  std::string why;        // of the smallest radius: the most telling
  for (const double factor : kRadiusFactors) {
    std::string why_here;
    Solution plan = nominal;
    bool built = true;
    for (const Cluster& cluster : clusters) {
      const auto ring = fly_ring(scenario, cluster, factor * base_radius(cluster, options_.ring_margin),
                                 options_.ring_margin, arc_step, why_here);
      if (!ring) {
        built = false;
        break;
      }
      for (const auto& [i, traj] : *ring) plan.trajectories[static_cast<std::size_t>(i)] = traj;
    }
    if (!built) {
      if (why.empty()) why = why_here;
      continue;
    }
    const std::vector<Conflict> left = detector.report(scenario, plan);
    if (!left.empty()) {
      std::ostringstream out;
      out << "at " << factor << "x the smallest ring radius, " << uav_at(scenario, left.front().a).id << " and "
          << uav_at(scenario, left.front().b).id << " still conflict at t=" << left.front().t_begin;
      if (why.empty()) why = out.str();
      continue;
    }
    const double cost = evaluate_cost(scenario, plan, 0.0).total();
    why.clear();
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(plan);
      best_factor = factor;
    }
  }
  if (!best) return seed_failure(kName, why);
  std::ostringstream note;
  note << clusters.size() << " ring(s) at " << best_factor << "x the smallest radius";
  return finish_seed(kName, scenario, detector, std::move(*best), note.str());
}

}  // namespace deconflict
