// The prioritized space-time planner: the seed for dense traffic, where the
// greedy seeders box themselves in. The UAVs in conflict are placed one by
// one in a priority order; each is planned against every UAV placed before
// it, and every UAV not in conflict, as moving obstacles flying their fixed
// trajectories (hovering at their starts and goals as the scenario's
// presence rule says, which the detector takes care of), and takes the
// cheapest candidate (cost of docs/FORMATS.md: length, speed changes, lateness) that
// the detector finds clear of them all.
//
// Candidates are built from paths and timings. Paths keep every route
// waypoint: the route itself, cruise levels (climb before the UAV's first
// conflict on a leg, cruise at a height offset, descend after the last;
// also over the whole leg, and straight up at the start and down at the
// goal), and lateral offsets built the same way sideways (the last is the
// sideways exit). Timings: on time at constant speed; later departure flown
// faster; earlier arrival with a hover at the goal; two speeds (a change at
// a quarter, half or three quarters of the path). Every candidate keeps its
// speed bounds and the workspace. Only when no on-time candidate is clear
// are late ones tried: departures delayed on a grid that reaches past the
// arrival of every UAV placed so far (waiting, then the sequential turn),
// over the route and the first levels and offsets.
//
// Orders: least time to spare first (slack = D − L/speed_max, ties by
// index). In a free pass a UAV that finds no clear candidate is placed
// where it displaces the fewest UAVs placed before it (at most three, each
// displaced at most three times in a pass; never a UAV not in conflict),
// and those are placed again at the end of the order, as in prioritized
// planning with re-planning. A pass that still fails starts again with
// that UAV first (a UAV not in conflict that blocked it becomes a variable,
// placed first). When max_orders free passes fail, as many sequential
// passes follow, the order first made to respect who must leave before
// whom (a UAV whose goal overlaps another's start flies after it): each
// UAV is then also kept clear of the UAVs still to be placed, parked at
// their starts, so the plan never boxes in a later one; a later UAV whose
// parked start blocked one goes just before it in the next pass. This
// finds the strictly sequential plan (each flies while the others hover at
// their starts or goals, leaving sideways or upwards when its route passes
// a parked UAV) of any order these rotations reach, among the candidates
// above. A complete plan with late UAVs is then improved: free passes with
// the late UAVs first, each late UAV re-planned against all the others,
// and on time where it displaces a few others that find new places (each
// change kept only when cheaper). What still fails is named in the note:
// the UAV, the one that blocked its last candidate. A deadline ends the
// search with a note saying so.
#pragma once

#include "detectors/plan_index.hpp"
#include "seeders/seeder.hpp"

#include <chrono>
#include <optional>
#include <vector>

namespace deconflict {

struct PriorityOptions {
  int max_orders = 16;       // free passes before the sequential ones (as many again)
  double level_step = 0.5;   // cruise levels in multiples of this fraction of the UAV's envelope height
  int levels = 6;            // cruise levels tried above and below
  double offset_step = 0.5;  // lateral offsets in multiples of this fraction of the envelope's width
  int offsets = 4;           // lateral offsets tried on each side
  int delays = 4;            // on-time departure delays (and early arrivals), evenly spread over the slack
  int late_steps = 24;       // late departures tried, evenly spread up to after every placed UAV has arrived
  // Two-speed candidates also fly their first part this fraction slower and
  // faster than the path's mean speed: small timing shifts, cheap in J.
  std::vector<double> fine_speeds;
  // A displacement around a conflict is reached and left over this many
  // times its size along the route (1: at 45 degrees; longer is cheaper).
  double ramp = 1.0;
  // Where many routes meet (planner::conflict_hubs, seeders/planner_candidates.hpp):
  // paths also go round each counter-clockwise, every UAV the same way, as
  // on a roundabout, at the route's altitude or a layer's. The seeder finds
  // them in the nominal plan when none are given.
  std::vector<Vec3> hubs;
  // Give up (no plan, a note) at this instant; none: no limit.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // Give up the same way once this much work is done, in units of one UAV's
  // share of a full evaluation of the plan: a candidate trajectory built and
  // priced is one unit, a candidate tested against the UAVs it must avoid
  // two (a full evaluation tests each pair once: n/2 such tests in n units).
  // Unlike the deadline it gives the same result on any machine.
  std::optional<long long> max_work;
};

class PriorityPlannerSeeder : public Seeder {
 public:
  explicit PriorityPlannerSeeder(PriorityOptions options = {});

  std::string name() const override { return "priority"; }
  SeedResult seed(const Scenario& scenario, const Detector& detector) const override;
  const PriorityOptions& options() const { return options_; }

 private:
  PriorityOptions options_;
};

// The planner as a repair operator (large-neighbourhood search): the UAVs
// `uavs` of `plan` placed again, in that order, against every other UAV of
// plan held fixed on its trajectory, each taking its cheapest clear
// candidate (displacing others of `uavs` where none is clear), late ones
// then repaired as in a seed. The new plan, or nothing when one of them
// finds no place (or the deadline passed). With `index` (of `plan`, the
// detector the exact one) the UAVs held fixed are looked up in it near each
// candidate instead of tested one by one: the same plan, in time that grows
// with the traffic near the freed UAVs rather than with the plan's size.
// With `work`, the work done (PriorityOptions::max_work) is added to *work.
std::optional<Solution> replan_uavs(const Scenario& scenario, const Detector& detector, const Solution& plan,
                                    const std::vector<int>& uavs, const PriorityOptions& options = {},
                                    const PlanIndex* index = nullptr, long long* work = nullptr);

// What place_uavs() gives: the UAVs it placed with their trajectories, and
// those it left out.
struct Placement {
  std::vector<int> placed;                 // in the order given
  std::vector<Trajectory4D> trajectories;  // of `placed`
  std::vector<int> left_out;               // in the order they were left out
  bool out_of_time = false;                // the deadline or the work allowed ended the pass
};

// The UAVs `uavs` of the index's plan placed again, in that order, against
// every other UAV of it (held fixed) and each other as placed, by the
// exact detector: replan_uavs() for a large part of a large plan, in one
// free pass that never gives up on the whole. A UAV that finds no clear
// candidate, even displacing others, is left out (it keeps its trajectory
// in the plan, and the UAVs placed after it do not avoid it), and so is
// every UAV not placed yet when the deadline passes; then each late UAV
// placed is planned again alone (kept when cheaper), and on time where it
// displaces a few others. It costs what the placed UAVs' surroundings
// cost, whatever the plan's size: the index is only read (threads may share
// it), and only the placed trajectories are kept.
// Without `leave_out` the pass places every UAV or none (every UAV then
// left out), as replan_uavs() does, and the plan is improved as there.
Placement place_uavs(const PlanIndex& index, const std::vector<int>& uavs, bool leave_out,
                     const PriorityOptions& options = {}, long long* work = nullptr);

}  // namespace deconflict
