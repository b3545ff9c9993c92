// The cost of docs/FORMATS.md on a Solution:
//   J = Σ_i (L_i + k·Δv_i²) + w_eta·Σ_i |t_n,i − e_i| + ω_c
// split into its four terms. ω_c (the "collision" term) is zero exactly when
// the solution is feasible: no conflict, every moving segment within its speed
// bounds, every point inside the workspace, every trajectory well formed.
// Otherwise it is kCollisionBase plus a slope that grows with the violation,
// so optimizers get a direction and any infeasible solution costs more than
// any sensible feasible one.
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"

#include <vector>

namespace deconflict {

// Offset of every infeasible solution's cost. The best conflict-free solution
// of a scenario costs far less (tens to thousands), so infeasible never wins.
inline constexpr double kCollisionBase = 1.0e6;
// Slope per unit of violation (m·s of overlap, m/s of speed excess, m outside).
inline constexpr double kViolationWeight = 1.0e3;

struct CostBreakdown {
  double length = 0.0;     // Σ L_i
  double speed = 0.0;      // k Σ Δv_i²
  double eta = 0.0;        // w_eta Σ |t_n,i − e_i|
  double collision = 0.0;  // ω_c

  double total() const { return length + speed + eta + collision; }
};

// What makes a solution infeasible, measured.
struct Violations {
  double conflict_severity = 0.0;  // see conflict_severity(); 0 iff no conflict
  double speed_excess = 0.0;       // Σ over moving segments of distance outside [vmin, vmax] (m/s)
  double workspace_excess = 0.0;   // Σ over points of distance outside the workspace (m)
  double malformed = 0.0;          // count of broken invariants (endpoints, route waypoints, time order)

  bool any() const {
    return conflict_severity > 0 || speed_excess > 0 || workspace_excess > 0 || malformed > 0;
  }
};

// Tolerances for the invariants a solution must keep.
inline constexpr double kPositionTolerance = 1e-6;  // m
inline constexpr double kOnTimeTolerance = 1e-6;    // s
inline constexpr double kSpeedSlack = 1e-9;         // relative, on speed bounds
inline constexpr double kHoverLength = 1e-9;        // m: a segment at most this long is a hover

// Σ L_i + k·Δv_i² for one trajectory, against the UAV's nominal speed.
double trajectory_length(const Trajectory4D& traj);
double speed_change_squared(const UavSpec& uav, const Trajectory4D& traj);

// The violations of a solution apart from conflicts (those need a detector).
Violations kinematic_violations(const Scenario& scenario, const Solution& solution);
// UAV i's share of them when it flies traj (kinematic_violations sums these).
Violations trajectory_violations(const Scenario& scenario, std::size_t i, const Trajectory4D& traj);
// total += part, term by term.
void add_violations(Violations& total, const Violations& part);

// ω_c for the given violations.
double collision_penalty(const Violations& v);

// All four terms; the conflict severity comes from a detector.
CostBreakdown evaluate_cost(const Scenario& scenario, const Solution& solution, double conflict_severity);
CostBreakdown evaluate_cost(const Scenario& scenario, const Solution& solution, const Violations& v);
// UAV i's share of the length, speed and lateness terms when it flies traj
// (collision 0); evaluate_cost sums these.
CostBreakdown trajectory_cost(const Scenario& scenario, std::size_t i, const Trajectory4D& traj);

// Every UAV arrives at its eta within kOnTimeTolerance.
bool on_time(const Scenario& scenario, const Solution& solution);

}  // namespace deconflict
