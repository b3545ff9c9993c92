#include "seeders/planner_orders.hpp"

#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace deconflict::planner {

namespace {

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

// Who must have left before whom to take turns: lands[a] holds the b (as
// positions in `uavs`) whose start UAV a's goal overlaps (a lands where b
// waits, so b must leave first).
std::vector<std::vector<std::size_t>> landing_on(const Scenario& scenario, const std::vector<int>& uavs) {
  const std::size_t m = uavs.size();
  std::vector<std::vector<std::size_t>> lands(m);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      const UavSpec& ua = uav_at(scenario, uavs[a]);
      const UavSpec& ub = uav_at(scenario, uavs[b]);
      if (a != b && standing_overlap(ua, ua.waypoints.back(), ub, ub.waypoints.front())) lands[a].push_back(b);
    }
  return lands;
}

// Positions in order of finishing a depth-first search over `edges` from
// each unvisited start, iteratively (parts may hold a thousand UAVs).
std::vector<std::size_t> finish_order(const std::vector<std::vector<std::size_t>>& edges) {
  const std::size_t m = edges.size();
  std::vector<char> seen(m, 0);
  std::vector<std::size_t> out;
  std::vector<std::pair<std::size_t, std::size_t>> stack;  // (node, next edge)
  for (std::size_t root = 0; root < m; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    stack.emplace_back(root, 0);
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next < edges[node].size()) {
        const std::size_t to = edges[node][next++];
        if (!seen[to]) {
          seen[to] = 1;
          stack.emplace_back(to, 0);
        }
      } else {
        out.push_back(node);
        stack.pop_back();
      }
    }
  }
  return out;
}

// The flight groups of `uavs` (positions in it): UAVs on a cycle of "lands
// where the other waits" (two exchanging places, say) can fly in no order
// one at a time, so they take their turn together. The strongly connected
// components of that relation (Kosaraju), numbered from 0.
std::vector<int> flight_groups(const std::vector<std::vector<std::size_t>>& lands) {
  const std::size_t m = lands.size();
  std::vector<std::vector<std::size_t>> reversed(m);
  for (std::size_t a = 0; a < m; ++a)
    for (const std::size_t b : lands[a]) reversed[b].push_back(a);
  const std::vector<std::size_t> finished = finish_order(lands);
  std::vector<int> group(m, -1);
  int groups = 0;
  std::vector<std::size_t> stack;
  for (auto it = finished.rbegin(); it != finished.rend(); ++it) {
    if (group[*it] >= 0) continue;
    group[*it] = groups;
    stack.push_back(*it);
    while (!stack.empty()) {
      const std::size_t node = stack.back();
      stack.pop_back();
      for (const std::size_t from : reversed[node])
        if (group[from] < 0) {
          group[from] = groups;
          stack.push_back(from);
        }
    }
    ++groups;
  }
  return group;
}

}  // namespace

std::vector<int> slack_order(const Scenario& scenario, std::vector<int> uavs) {
  const auto slack = [&](int i) {
    const UavSpec& u = uav_at(scenario, i);
    return u.duration() - u.route_length() / u.speed_max;
  };
  std::stable_sort(uavs.begin(), uavs.end(), [&](int a, int b) { return slack(a) < slack(b); });
  return uavs;
}

std::vector<int> turn_order(const Scenario& scenario, const std::vector<int>& order, std::vector<int>& group) {
  const std::size_t m = order.size();
  const std::vector<std::vector<std::size_t>> lands = landing_on(scenario, order);
  const std::vector<int> own = flight_groups(lands);
  group.assign(static_cast<std::size_t>(scenario.size()), -1);
  for (std::size_t k = 0; k < m; ++k) group[static_cast<std::size_t>(order[k])] = own[k];
  // A group waits while one of its members lands where a UAV of another
  // group still waits.
  const int groups = 1 + *std::max_element(own.begin(), own.end());
  std::vector<int> waiting(static_cast<std::size_t>(groups), 0);
  std::vector<std::vector<std::size_t>> landing_here(m);  // landing_here[b]: the a that land where b waits
  for (std::size_t a = 0; a < m; ++a)
    for (const std::size_t b : lands[a]) {
      landing_here[b].push_back(a);
      if (own[a] != own[b]) ++waiting[static_cast<std::size_t>(own[a])];
    }
  std::vector<char> done(static_cast<std::size_t>(groups), 0);
  std::vector<int> out;
  while (out.size() < m) {
    std::size_t next = m;
    for (std::size_t k = 0; k < m && next == m; ++k)
      if (!done[static_cast<std::size_t>(own[k])] && waiting[static_cast<std::size_t>(own[k])] == 0) next = k;
    for (std::size_t k = 0; k < m && next == m; ++k)
      if (!done[static_cast<std::size_t>(own[k])]) next = k;  // not reached: the groups' relation has no cycle
    const int g = own[next];
    done[static_cast<std::size_t>(g)] = 1;
    for (std::size_t k = 0; k < m; ++k) {
      if (own[k] != g) continue;
      out.push_back(order[k]);
      for (const std::size_t a : landing_here[k])
        if (own[a] != g) --waiting[static_cast<std::size_t>(own[a])];
    }
  }
  return out;
}

}  // namespace deconflict::planner
