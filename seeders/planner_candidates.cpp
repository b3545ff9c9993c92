#include "seeders/planner_candidates.hpp"

#include "core/cost.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>

namespace deconflict::planner {

namespace {

// Shorter than this (m) is no stretch at all.
constexpr double kTiny = 1e-9;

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

// Rings round a hub: radii in multiples of the envelope's width, pieces of
// the circumscribed polyline at most this angle, the most layers tried.
constexpr double kRingRadii[] = {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.5, 8.0};
constexpr double kRingStep = std::numbers::pi / 12.0;
constexpr int kRingLayers = 8;

Vec3 flat(const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); }

// Horizontal distance from h to the segment a-b.
double flat_distance(const Vec3& a, const Vec3& b, const Vec3& h) {
  const Vec3 ab = flat(b - a);
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp(flat(h - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return flat(a + u * (b - a) - h).norm();
}

// The point of the circle (hub h, radius r) where a line from p touches it
// and, going on along the circle, turns counter-clockwise (seen from
// above): `arriving` from p, or leaving towards p.
Vec3 tangent_point(const Vec3& p, const Vec3& h, double r, bool arriving) {
  const Vec3 d = flat(p - h);
  const double phi = std::atan2(d.y(), d.x());
  const double alpha = std::acos(std::clamp(r / d.norm(), -1.0, 1.0));
  for (const double side : {1.0, -1.0}) {
    const double theta = phi + side * alpha;
    const Vec3 t(h.x() + r * std::cos(theta), h.y() + r * std::sin(theta), 0.0);
    const Vec3 along(-std::sin(theta), std::cos(theta), 0.0);  // counter-clockwise
    const Vec3 line = arriving ? flat(t - p) : flat(p - t);
    if (line.dot(along) > 0.0) return t;
  }
  return Vec3(h.x() + r, h.y(), 0.0);  // not reached: p lies outside the circle
}

// The leg a-b flown round hub h counter-clockwise on the circle of radius
// r: a tangent in, the arc as a circumscribed polyline (never inside the
// circle), a tangent out. The ring at altitude `z`, reached over the way in
// and left over the way out, or (no z) the leg's altitude varying linearly
// along the way. Nothing when an end lies within the circle, the leg does
// not pass inside it, or the way round is more than half the circle.
std::optional<Path> ring_leg(const Vec3& a, const Vec3& b, const Vec3& h, double r, std::optional<double> z) {
  if (flat(a - h).norm() <= 1.05 * r || flat(b - h).norm() <= 1.05 * r || flat_distance(a, b, h) >= r)
    return std::nullopt;
  const Vec3 in = tangent_point(a, h, r, true);
  const Vec3 out = tangent_point(b, h, r, false);
  const double phi_in = std::atan2(in.y() - h.y(), in.x() - h.x());
  double turn = std::atan2(out.y() - h.y(), out.x() - h.x()) - phi_in;
  while (turn < 0.0) turn += 2.0 * std::numbers::pi;
  if (turn > std::numbers::pi) return std::nullopt;
  const int pieces = std::max(1, static_cast<int>(std::ceil(turn / kRingStep)));
  const double piece = turn / pieces;
  std::vector<Vec3> flat_path{flat(a), in};
  for (int k = 1; k <= pieces; ++k) {
    const double theta = phi_in + (k - 0.5) * piece;
    const double reach = r / std::cos(0.5 * piece);
    flat_path.emplace_back(h.x() + reach * std::cos(theta), h.y() + reach * std::sin(theta), 0.0);
  }
  flat_path.push_back(out);
  flat_path.push_back(flat(b));
  // Altitudes: by arc length over the whole way, or to z on the way in and
  // back on the way out.
  std::vector<double> along{0.0};
  for (std::size_t k = 1; k < flat_path.size(); ++k)
    along.push_back(along.back() + (flat_path[k] - flat_path[k - 1]).norm());
  const double total = along.back();
  const double reached = along[1];
  const double left = along[along.size() - 2];
  Path path;
  for (std::size_t k = 0; k < flat_path.size(); ++k) {
    double height = a.z() + (b.z() - a.z()) * (total > 0.0 ? along[k] / total : 0.0);
    if (z) {
      if (k == 0) height = a.z();
      else if (k + 1 == flat_path.size()) height = b.z();
      else if (along[k] <= reached) height = a.z() + (*z - a.z()) * along[k] / reached;
      else if (along[k] >= left) height = *z + (b.z() - *z) * (along[k] - left) / (total - left);
      else height = *z;
    }
    path.emplace_back(flat_path[k].x(), flat_path[k].y(), height);
  }
  return path;
}

// Cruise heights for rings: the envelope's height apart, from the lowest
// the workspace allows to the highest, at most kRingLayers of them.
std::vector<double> ring_layers(const Scenario& scenario, const Box& bounds) {
  const double low = scenario.workspace.min.z() - bounds.lo().z();
  const double high = scenario.workspace.max.z() - bounds.hi().z();
  const double step = 2.0 * bounds.half_size.z();
  std::vector<double> out;
  if (!(step > 0.0)) return out;
  for (double height = low + 0.5 * step; height <= high && static_cast<int>(out.size()) < kRingLayers; height += step)
    out.push_back(height);
  return out;
}

// The route with every leg that passes inside the circle round hub h (and
// meets others there, when the arc-length interval `conflict` is known)
// flown round it; nothing when no leg does.
std::optional<Path> ringed(const UavSpec& uav, const Vec3& h, double r, std::optional<double> z,
                           const std::optional<std::pair<double, double>>& conflict) {
  const std::vector<double> starts = leg_starts(uav);
  Path path{uav.waypoints.front()};
  bool any = false;
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    const bool meets = !conflict || (conflict->first <= starts[l + 1] && conflict->second >= starts[l]);
    std::optional<Path> round = meets ? ring_leg(uav.waypoints[l], uav.waypoints[l + 1], h, r, z) : std::nullopt;
    if (round) {
      path.insert(path.end(), round->begin() + 1, round->end());
      any = true;
    } else {
      path.push_back(uav.waypoints[l + 1]);
    }
  }
  if (!any) return std::nullopt;
  return path;
}

// The point of the route at arc length `arc`.
Vec3 route_point(const UavSpec& uav, double arc) {
  double left = arc;
  for (std::size_t l = 0; l + 1 < uav.waypoints.size(); ++l) {
    const Vec3 d = uav.waypoints[l + 1] - uav.waypoints[l];
    const double leg = d.norm();
    if (left <= leg && leg > 0.0) return uav.waypoints[l] + (left / leg) * d;
    left -= leg;
  }
  return uav.waypoints.back();
}

// The hub nearest (horizontally) to the middle of where the route meets
// others (its middle when that is not known), if one lies within `reach`
// of the route.
std::optional<Vec3> hub_for(const UavSpec& uav, const std::vector<Vec3>& hubs,
                            const std::optional<std::pair<double, double>>& conflict, double reach) {
  const double middle = conflict ? 0.5 * (conflict->first + conflict->second) : 0.5 * uav.route_length();
  const Vec3 at = route_point(uav, middle);
  std::optional<Vec3> best;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec3& h : hubs) {
    bool passes = false;
    for (std::size_t l = 0; l + 1 < uav.waypoints.size() && !passes; ++l)
      passes = flat_distance(uav.waypoints[l], uav.waypoints[l + 1], h) < reach;
    const double d = flat(h - at).norm();
    if (passes && d < nearest) {
      nearest = d;
      best = h;
    }
  }
  return best;
}

}  // namespace

double path_length(const Path& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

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
  // Round the hub nearest to where the route meets others, at the leg's
  // own altitude and, with cruise levels, at each layer's.
  const std::optional<Vec3> hub = hub_for(uav, o.hubs, conflict, kRingRadii[std::size(kRingRadii) - 1] * margin);
  if (!hub) return paths;
  std::vector<std::optional<double>> heights{std::nullopt};
  if (levels > 0)
    for (const double z : ring_layers(scenario, bounds)) heights.emplace_back(z);
  for (const double factor : kRingRadii)
    for (const std::optional<double>& z : heights)
      if (std::optional<Path> p = ringed(uav, *hub, factor * margin, z, conflict); p && inside(*p))
        paths.push_back(std::move(*p));
  return paths;
}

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

void late_candidates(const Scenario& scenario, int i, const std::vector<Path>& paths, const PriorityOptions& o,
                     double all_arrived, Candidates& out) {
  const UavSpec& uav = uav_at(scenario, i);
  const double s = uav.start_time;
  const double reach = std::max(all_arrived - s, 0.0) + uav.duration();
  // Small delays first (a few per cent of the flight: what a rigid UAV
  // going round a hub needs), then the grid up to after every arrival.
  constexpr std::size_t kSmall = 4;
  std::vector<double> delays;
  for (const double share : {0.02, 0.05, 0.1, 0.2}) delays.push_back(share * uav.duration());
  for (int j = 1; j <= o.late_steps; ++j) delays.push_back(reach * j / o.late_steps);
  if (all_arrived > s) delays.push_back(all_arrived - s);
  const double cruise = std::clamp(uav.nominal_speed(), uav.speed_min, uav.speed_max);
  for (const Path& path : paths) {
    if (out.full()) return;
    const double length = path_length(path);
    const double on_time = std::min(uav.speed_max, length / uav.duration());
    for (std::size_t d = 0; d < delays.size(); ++d) {
      const double delay = delays[d];
      for (const double speed : {cruise, uav.speed_max}) {
        const double arrive = s + delay + length / speed;
        out.add(timed(uav, path, {{0.0, s + delay}, {length, arrive}}, uav.eta));
      }
      const double slow_arrival = uav.eta + delay;
      if (length / (slow_arrival - s) >= uav.speed_min)
        out.add(timed(uav, path, {{0.0, s}, {length, slow_arrival}}, uav.eta));
      // Slower up to a point, then at the speed that would have been on
      // time: the place there is passed `delay` later, at two speed
      // changes; for the small delays only (the others come from waiting).
      if (d >= kSmall) continue;
      for (const double f : {0.25, 0.5, 0.75}) {
        const double split = s + f * length / on_time + delay;
        out.add(timed(uav, path, {{0.0, s}, {f * length, split}, {length, split + (1.0 - f) * length / on_time}},
                      uav.eta));
      }
    }
  }
}

std::optional<std::pair<double, double>> arc_between(const UavSpec& uav, double first, double last) {
  if (!(first <= last)) return std::nullopt;
  const double v = uav.nominal_speed();
  const double length = uav.route_length();
  const auto arc = [&](double t) { return std::clamp((t - uav.start_time) * v, 0.0, length); };
  return std::make_pair(arc(first), arc(last));
}

std::vector<Vec3> conflict_hubs(const Scenario& scenario, const Solution& plan, const std::vector<Conflict>& conflicts) {
  constexpr int kMaxHubs = 8;
  constexpr std::size_t kMinUavs = 3;
  double width = 0.0;
  for (const UavSpec& u : scenario.uavs)
    width = std::max(width, 2.0 * std::max(u.envelope.bounds().half_size.x(), u.envelope.bounds().half_size.y()));
  const double reach = 1.5 * width;
  if (!(reach > 0.0)) return {};
  struct Place {
    Vec3 p;
    int a, b;
  };
  std::vector<Place> places;
  for (const Conflict& c : conflicts) {
    const double t = 0.5 * (c.t_begin + c.t_end);
    const Vec3 pa = plan.trajectories[static_cast<std::size_t>(c.a)].position_at(t);
    const Vec3 pb = plan.trajectories[static_cast<std::size_t>(c.b)].position_at(t);
    places.push_back({0.5 * (pa + pb), c.a, c.b});
  }
  // Places by grid cell of side `reach`, so that a place's neighbours are
  // in the 27 cells round its own.
  const auto cell_of = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / reach)),
                                    static_cast<long long>(std::floor(p.y() / reach)),
                                    static_cast<long long>(std::floor(p.z() / reach))};
  };
  std::map<std::array<long long, 3>, std::vector<std::size_t>> cells;
  for (std::size_t k = 0; k < places.size(); ++k) cells[cell_of(places[k].p)].push_back(k);
  std::vector<char> taken(places.size(), 0);
  const auto near = [&](std::size_t k) {
    std::vector<std::size_t> out;
    const auto c = cell_of(places[k].p);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (const std::size_t j : it->second)
            if (!taken[j] && (places[j].p - places[k].p).norm() <= reach) out.push_back(j);
        }
    return out;
  };
  std::vector<Vec3> hubs;
  while (static_cast<int>(hubs.size()) < kMaxHubs) {
    std::size_t densest = places.size();
    std::size_t most = 0;
    for (std::size_t k = 0; k < places.size(); ++k) {
      if (taken[k]) continue;
      const std::size_t n = near(k).size();
      if (n > most) {
        most = n;
        densest = k;
      }
    }
    if (densest == places.size()) break;
    const std::vector<std::size_t> members = near(densest);
    std::vector<int> uavs;
    Vec3 centre = Vec3::Zero();
    for (const std::size_t j : members) {
      centre += places[j].p;
      uavs.push_back(places[j].a);
      uavs.push_back(places[j].b);
    }
    std::sort(uavs.begin(), uavs.end());
    if (static_cast<std::size_t>(std::unique(uavs.begin(), uavs.end()) - uavs.begin()) < kMinUavs) break;
    centre /= static_cast<double>(members.size());
    hubs.push_back(centre);
    for (std::size_t k = 0; k < places.size(); ++k)
      if ((places[k].p - centre).norm() <= 2.0 * reach) taken[k] = 1;
  }
  return hubs;
}

}  // namespace deconflict::planner
