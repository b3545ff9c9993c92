// The Problem an optimizer runs on for one part of a resolution by parts
// (solver/decompose.hpp), in the solver's options: the encoding, its
// parameters and the sectors of a reshaped leg. The part itself, its UAVs
// and the neighbours flying as moving obstacles, is problems/plan_part.hpp.
#pragma once

#include "problems/plan_part.hpp"
#include "solver/solve.hpp"

namespace deconflict {

// The problem of the part's UAVs in options' encoding, the obstacles fixed.
Problem make_part_problem(const PlanPart& sub, const SolveOptions& options);

// Sectors a leg is cut into when the encoding reshapes it: M waypoints give
// M + 1 (waypoint-speed), or the encoding's `sectors` (speed-only).
int sectors_per_leg(const SolveOptions& options);

}  // namespace deconflict
