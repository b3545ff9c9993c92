// One part of a resolution by parts (solver/decompose.hpp) as a problem of
// its own: the problem the optimizer runs on in the solver's options (the
// sub-problem itself is problems/sub_problem.hpp).
#pragma once

#include "problems/sub_problem.hpp"
#include "solver/solve.hpp"

namespace deconflict {

// The problem of the part's UAVs in options' encoding, the obstacles fixed.
Problem make_part_problem(const SubProblem& sub, const SolveOptions& options);

// Sectors a leg is cut into when the encoding reshapes it: M waypoints give
// M + 1 (waypoint-speed), or the encoding's `sectors` (speed-only).
int sectors_per_leg(const SolveOptions& options);

}  // namespace deconflict
