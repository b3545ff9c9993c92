#include "optimizers/neighbourhood_repair.hpp"

#include "optimizers/registry.hpp"
#include "problems/plan_part.hpp"
#include "problems/waypoint_speed.hpp"

#include <algorithm>

namespace deconflict {

namespace {

constexpr int kMaxWaypoints = 8;  // the encoding's own limit
constexpr long long kUnitsPerUav = 3;

int corners(const Trajectory4D& t) { return static_cast<int>(t.points().size()) - 2; }

// The same flight with `m` corners: midpoints (in time) of the longest
// segments inserted. A segment is flown at constant speed, so the path,
// its timing and its cost do not change.
Trajectory4D with_corners(Trajectory4D t, int m) {
  std::vector<Point4D>& pts = t.points();
  while (corners(t) < m && pts.size() >= 2) {
    std::size_t longest = 0;
    for (std::size_t k = 1; k + 1 < pts.size(); ++k)
      if ((pts[k + 1].p - pts[k].p).squaredNorm() > (pts[longest + 1].p - pts[longest].p).squaredNorm()) longest = k;
    const Point4D mid{0.5 * (pts[longest].t + pts[longest + 1].t), 0.5 * (pts[longest].p + pts[longest + 1].p)};
    pts.insert(pts.begin() + static_cast<std::ptrdiff_t>(longest) + 1, mid);
  }
  return t;
}

// The smallest box holding both workspaces.
Workspace hull(const Workspace& a, const Workspace& b) { return {a.min.cwiseMin(b.min), a.max.cwiseMax(b.max)}; }

}  // namespace

std::optional<Solution> search_neighbourhood(const Problem& problem, const Solution& plan, std::vector<int> freed,
                                             const std::vector<const Solution*>& starts,
                                             const NeighbourhoodSearch& search, long long& work) {
  const Scenario& sc = problem.scenario();
  std::sort(freed.begin(), freed.end());
  for (const int i : freed)
    if (sc.uavs[static_cast<std::size_t>(i)].waypoints.size() != 2) return std::nullopt;
  std::optional<double> time_left;
  if (search.deadline) {
    time_left = std::chrono::duration<double>(*search.deadline - std::chrono::steady_clock::now()).count();
    if (*time_left <= 0) return std::nullopt;
  }
  int m = 1;
  Workspace region = part_region(sc, plan, freed);
  for (const Solution* start : starts) {
    for (const int i : freed) m = std::max(m, corners(start->trajectories[static_cast<std::size_t>(i)]));
    region = hull(region, part_region(sc, *start, freed));
  }
  m = std::min(m, kMaxWaypoints);

  const std::vector<int> obstacles = uavs_over(sc, plan, region, freed);
  const PlanPart sub = make_plan_part(sc, plan, freed, obstacles, problem.shared_detector(), region);
  EncodingLayout layout;
  for (std::size_t k = 0; k < freed.size(); ++k) {
    layout.variables.push_back(static_cast<int>(k));
    layout.legs.push_back({0});
  }
  const auto encoding = std::make_shared<const WaypointSpeedEncoding>(*sub.scenario, layout, m);
  const Problem local(sub.scenario, encoding, sub.detector);

  std::vector<Seed> seeds;
  bool held = false;
  for (const Solution* start : starts) {
    std::vector<Trajectory4D> own;
    for (const int i : freed) own.push_back(with_corners(start->trajectories[static_cast<std::size_t>(i)], m));
    Solution s = sub.with(own);
    std::optional<std::vector<double>> x = encoding->encode(s);
    held = held || x.has_value();
    if (!x) x = nearest_vector(sub, *encoding, s, m + 1);
    seeds.push_back(Seed{"lns", std::move(s), std::move(x), std::nullopt});
  }
  // A late or waiting UAV in every start: the search would begin from
  // routes the planner had to leave, which rarely beats its repair.
  if (!held) return std::nullopt;
  Run run(local, Budget{time_left, search.evaluations, std::nullopt, std::nullopt});
  for (const Seed& seed : seeds) run.offer(seed);
  make_optimizer(search.optimizer, {}, search.seed)->run(run, seeds);
  work += kUnitsPerUav * static_cast<long long>(freed.size()) * run.evaluations();

  Solution out = plan;
  const std::vector<Trajectory4D> own = sub.own(run.best().solution);
  for (std::size_t k = 0; k < freed.size(); ++k) out.trajectories[static_cast<std::size_t>(freed[k])] = own[k];
  return out;
}

}  // namespace deconflict
