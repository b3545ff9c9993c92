// The candidates of the prioritized planner (seeders/priority_planner.hpp):
// the paths a UAV may fly through its route's waypoints (the route, cruise
// levels, lateral offsets, and rings around the hubs where many routes
// meet) and the timings it may fly them with, each priced by its share of
// J. A part of the planner, apart so that each file says one thing.
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "core/trajectory.hpp"
#include "seeders/priority_planner.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

namespace deconflict::planner {

// A path through every route waypoint, in order.
using Path = std::vector<Vec3>;

double path_length(const Path& path);

// A path timed: hover at the start until knots.front().second, then fly it
// so as to pass arc length knots[k].first at time knots[k].second (the last
// knot (L, arrive)), then hover at the goal until `end` if it is later.
// Nothing when a moving segment breaks the speed bounds.
std::optional<Trajectory4D> timed(const UavSpec& uav, const Path& path,
                                  const std::vector<std::pair<double, double>>& knots, double end);

// UAV i's share of J apart from the penalty.
double own_cost(const Scenario& scenario, int i, const Trajectory4D& traj);
bool same_points(const Trajectory4D& a, const Trajectory4D& b);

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
// least first, up before down and left before right, then the rings around
// the hubs its route passes (o.hubs). `conflict` is the arc-length interval
// of the route (flown nominally) that meets others.
std::vector<Path> paths_of(const Scenario& scenario, int i, const PriorityOptions& o,
                           const std::optional<std::pair<double, double>>& conflict, int levels, int offsets);

// Candidates that arrive at the ETA: at constant speed, a later departure
// flown faster, an earlier arrival with a hover, two speeds.
void on_time_candidates(const Scenario& scenario, int i, const std::vector<Path>& paths, const PriorityOptions& o,
                        Candidates& out);

// Candidates that arrive late, by delays of a few per cent of the flight and
// on a grid reaching past `all_arrived` (every UAV placed has arrived), and
// by that instant itself (the sequential turn): departures that late at
// nominal and at top speed; departures on time flown slower all along (one
// speed change where a hover and a start cost two); and, by the small
// delays, slower up to a quarter, half or three quarters of the path, then
// as fast as on time.
void late_candidates(const Scenario& scenario, int i, const std::vector<Path>& paths, const PriorityOptions& o,
                     double all_arrived, Candidates& out);

// The arc-length interval of the UAV's route, flown nominally, between the
// instants first and last (none when first > last).
std::optional<std::pair<double, double>> arc_between(const UavSpec& uav, double first, double last);

// Where many routes of `plan` meet: centres of the densest clusters of its
// conflicts' places (the midpoint of the two UAVs halfway through each
// conflict), each holding conflicts among at least three UAVs, at most
// kMaxHubs of them, densest first. The rings of paths_of() go round them.
std::vector<Vec3> conflict_hubs(const Scenario& scenario, const Solution& plan, const std::vector<Conflict>& conflicts);

}  // namespace deconflict::planner
