#include "core/lower_bound.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace deconflict {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Lines closer than this (relative to the workspace) count as one.
constexpr double kCollinear = 1e-9;
// Rounding slack taken off every extra, so that a bound never exceeds what
// exact arithmetic would give.
constexpr double kSlack = 1e-9;

// The (at most) two largest boxes of an envelope: keeping only some boxes
// can only let more offsets pass, so the distance stays a lower bound.
std::vector<Box> largest_boxes(const Envelope& e) {
  std::vector<Box> boxes = e.boxes();
  std::stable_sort(boxes.begin(), boxes.end(),
                   [](const Box& x, const Box& y) { return x.half_size.prod() > y.half_size.prod(); });
  if (boxes.size() > 2) boxes.resize(2);
  return boxes;
}

// A half-plane n·x >= b of the offsets across the line, x in the plane's basis.
struct HalfPlane {
  double nx = 0.0, ny = 0.0, b = 0.0;
  bool holds(double x, double y) const { return nx * x + ny * y >= b - 1e-12; }
};

// The least |x| over the intersection of `planes` (infinity when empty):
// the origin, the foot of the origin on an edge's line or a vertex.
double least_norm(const std::vector<HalfPlane>& planes) {
  const auto feasible = [&](double x, double y) {
    return std::all_of(planes.begin(), planes.end(), [&](const HalfPlane& p) { return p.holds(x, y); });
  };
  if (feasible(0.0, 0.0)) return 0.0;
  double best = kInfinity;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const HalfPlane& p = planes[i];
    const double n2 = p.nx * p.nx + p.ny * p.ny;
    if (n2 > 0.0) {
      const double x = p.b * p.nx / n2, y = p.b * p.ny / n2;
      if (feasible(x, y)) best = std::min(best, std::hypot(x, y));
    }
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      const HalfPlane& q = planes[j];
      const double det = p.nx * q.ny - p.ny * q.nx;
      if (std::abs(det) < 1e-15) continue;
      const double x = (p.b * q.ny - p.ny * q.b) / det, y = (p.nx * q.b - p.b * q.nx) / det;
      if (feasible(x, y)) best = std::min(best, std::hypot(x, y));
    }
  }
  return best;
}

// An orthonormal pair spanning the plane across `u`.
std::pair<Vec3, Vec3> across(const Vec3& u) {
  const Vec3 seed = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (seed - seed.dot(u) * u).normalized();
  return {e1, u.cross(e1)};
}

// A straight route's line: a point on it and its unit direction.
struct Line {
  Vec3 from, to, u;
  double length = 0.0;
};

std::optional<Line> straight(const UavSpec& uav) {
  if (uav.waypoints.size() != 2) return std::nullopt;
  const Vec3 d = uav.waypoints[1] - uav.waypoints[0];
  if (!(d.norm() > 0.0)) return std::nullopt;
  return Line{uav.waypoints[0], uav.waypoints[1], d / d.norm(), d.norm()};
}

double distance_to_line(const Vec3& p, const Line& l) {
  const Vec3 d = p - l.from;
  return (d - d.dot(l.u) * l.u).norm();
}

// How far apart two lines may be inside the workspace (`reach` its
// diagonal), if they are one line up to rounding; none otherwise.
std::optional<double> same_line(const Line& a, const Line& b, double reach) {
  const double apart = std::max({distance_to_line(b.from, a), distance_to_line(b.to, a), distance_to_line(a.from, b),
                                 distance_to_line(a.to, b)});
  const double angle = a.u.cross(b.u).norm();
  const double drift = apart + angle * reach;
  if (drift > kCollinear * std::max(1.0, reach)) return std::nullopt;
  return drift;
}

// UAV i's least share of J when its path passes at `h` from its route's
// line: at least sqrt(R^2 + 4 h^2) long (A to a point at h from line AB to
// B), arriving no sooner than that length at top speed.
double share_at(const UavSpec& uav, double eta_weight, double h) {
  const double length = std::sqrt(uav.route_length() * uav.route_length() + 4.0 * h * h);
  return length + eta_weight * std::max(0.0, length / uav.speed_max - uav.duration());
}

// The least J_a + J_b - R_a - R_b over h_a + h_b = g, h >= 0: both shares
// grow with h and are convex, so a ternary search finds it.
double pair_extra(const UavSpec& a, const UavSpec& b, double eta_weight, double g) {
  const auto total = [&](double ha) { return share_at(a, eta_weight, ha) + share_at(b, eta_weight, g - ha); };
  double lo = 0.0, hi = g;
  for (int k = 0; k < 200; ++k) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (total(m1) <= total(m2)) hi = m2;
    else lo = m1;
  }
  const double least = std::min({total(lo), total(hi), total(0.5 * (lo + hi))});
  const double extra = least - a.route_length() - b.route_length();
  return std::max(0.0, extra - kSlack * (a.route_length() + b.route_length()));
}

// Whether the order of a and b along `u` is the other way round at the end
// than at the start (each waits at its start before it leaves and at its
// goal after it lands): then at some instant they are level along u.
bool swap_order(const Line& a, const Line& b) {
  const double before = a.u.dot(a.from - b.from);
  const double after = a.u.dot(a.to - b.to);
  return before * after < 0.0;
}

}  // namespace

double passing_distance(const Envelope& a, const Envelope& b, const Vec3& direction) {
  const auto [e1, e2] = across(direction);
  std::vector<std::array<HalfPlane, 6>> options;  // per pair of boxes: separated on an axis, on a side
  for (const Box& p : largest_boxes(a))
    for (const Box& q : largest_boxes(b)) {
      const Vec3 o = p.center - q.center;
      const Vec3 h = p.half_size + q.half_size;
      std::array<HalfPlane, 6> sides;
      for (int i = 0; i < 3; ++i)
        for (const int s : {1, -1})
          sides[static_cast<std::size_t>(2 * i + (s > 0 ? 0 : 1))] = {s * e1[i], s * e2[i], h[i] - s * o[i]};
      options.push_back(sides);
    }
  // Every pair of boxes apart on some axis: one side per pair, every choice.
  double best = kInfinity;
  std::vector<std::size_t> pick(options.size(), 0);
  while (true) {
    std::vector<HalfPlane> planes;
    bool possible = true;
    for (std::size_t k = 0; k < options.size() && possible; ++k) {
      const HalfPlane& p = options[k][pick[k]];
      if (p.nx == 0.0 && p.ny == 0.0) possible = p.b <= 0.0;  // an axis along the line: met or never
      else planes.push_back(p);
    }
    if (possible) best = std::min(best, least_norm(planes));
    std::size_t k = 0;
    while (k < pick.size() && ++pick[k] == 6) pick[k++] = 0;
    if (k == pick.size()) break;
  }
  return best;
}

LowerBound lower_bound(const Scenario& scenario) {
  LowerBound out;
  for (const UavSpec& u : scenario.uavs) out.route_lengths += u.route_length();
  // Outside its flight a UAV absent (in_flight) is no obstacle: then two may
  // pass "through" each other by not being there; the argument needs them.
  if (scenario.presence != Presence::always) return out;
  const double reach = (scenario.workspace.max - scenario.workspace.min).norm();
  struct Pair {
    double extra;
    std::size_t a, b;
  };
  std::vector<Pair> pairs;
  const std::size_t n = scenario.uavs.size();
  std::vector<std::optional<Line>> lines(n);
  for (std::size_t i = 0; i < n; ++i) lines[i] = straight(scenario.uavs[i]);
  for (std::size_t a = 0; a < n; ++a) {
    if (!lines[a]) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!lines[b]) continue;
      const std::optional<double> drift = same_line(*lines[a], *lines[b], reach);
      if (!drift || !swap_order(*lines[a], *lines[b])) continue;
      const double g = passing_distance(scenario.uavs[a].envelope, scenario.uavs[b].envelope, lines[a]->u) - *drift;
      if (!(g > 0.0) || !std::isfinite(g)) continue;
      const double extra = pair_extra(scenario.uavs[a], scenario.uavs[b], scenario.cost.eta_weight, g);
      if (extra > 0.0) pairs.push_back({extra, a, b});
    }
  }
  // Disjoint pairs, the largest extras first: any matching is a bound.
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.extra > y.extra; });
  std::vector<char> used(n, 0);
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    used[p.a] = used[p.b] = 1;
    out.passing += p.extra;
    ++out.pairs;
  }
  return out;
}

}  // namespace deconflict
