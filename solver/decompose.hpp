// Resolution of a large swarm by parts. Conflicts are local: most UAVs never
// meet most others, so the conflict graph of the nominal plan (UAVs as
// nodes, conflicting pairs as edges) falls apart into connected components,
// and each is a sub-problem of its own: its UAVs are the variables, every
// other UAV that comes near them is a fixed moving obstacle on its current
// trajectory (detectors/obstacles.hpp: it must be cleared, and conflicts
// between two obstacles are another part's), and its cost counts its own
// UAVs only. Each part is a normal seeder + optimizer run on one thread
// (solve()'s own pieces), parts run in parallel on TBB.
//
// The whole plan starts nominal and changes only by accepting a part's new
// plan, and a plan is accepted only when it conflicts with nothing in the
// whole plan as it then is (conflicts with parts still waiting for their
// first plan excepted: those fit around it in their turn). So once every
// part has its first plan (seeding), the whole is conflict-free and stays so
// (anytime), and every improvement an optimizer finds is kept only if it
// still fits. Parts go in waves of kPartsPerWave, each wave solved against
// the whole plan left by the previous ones. Every part is seeded before any
// is optimised, the smallest first (the order that makes the most UAVs
// conflict-free soonest). With the seeder `auto` or `priority` a part is
// first placed by the prioritized planner against the whole plan itself,
// every other UAV looked up in an index of it (detectors/plan_index.hpp), so
// its candidates are tested against the traffic near them only, and a large
// component is placed UAV by UAV as large-neighbourhood search repairs (no
// seeder is tried on it first); only when the planner finds no place does the part go the way
// below. A part is seeded alone first: when nothing places it alone it has
// no plan among obstacles either, and fails at once.
//
// A plan that does not fit is not lost work: if it meets a part that changed
// during its own wave, it is solved again with that part's new plan among
// its obstacles, and if it meets that part again the two are merged and
// solved as one; if it meets a UAV that was not among its obstacles, the
// UAVs near that plan join its obstacles and it is solved again. A part no
// seeder can solve among its obstacles (one-at-a-time cannot take turns
// with UAVs it cannot hold) is seeded alone; the obstacles that plan meets
// are its blocking neighbours, and it is merged with them (their parts, or
// the UAVs themselves). Merging can only go on until everybody is one part:
// the monolithic problem.
//
// Optimisation goes in passes. The first runs every part. A part still late
// after its run (a one-at-a-time seed its optimizer could not undo, in a
// part too large for it) has its late UAVs optimised one by one in the next
// pass, each a small problem among the others' plans; a late UAV that cannot
// improve alone is grouped with the UAVs its on-time route meets (they pass
// over its parked goal, say: only they can clear it), and so on, while the
// whole plan or the parts change, for at most eight passes.
//
// Budgets cap the seeding too. Each part's first plan is always taken (as a
// monolithic run's first seed is), so an evaluation budget under the number
// of parts is exceeded by those; beyond that a part seeds within its share of
// the evaluations. Past the time budget the parts still waiting are not
// seeded: they keep their nominal plans, the whole plan is then not
// feasible, and the seeder note counts them. The optimizers share what is left:
// evaluations in proportion to each part's UAVs, the same iteration count for
// every part, wall time in proportion to each part's UAVs within its wave's
// share, spread over the threads (a part whose evaluation share is under one
// does not run, nor one whose time share is shorter than its seeding took:
// its run would end past its share); a pass that may be followed by another
// takes nine tenths of what is left. Every part's random seed comes from the
// user's seed, its smallest UAV index and the pass, and waves, merges and
// acceptance follow a fixed order, so with an evaluation or iteration budget
// the result is the same bit for bit whatever the number of threads.
#pragma once

#include "solver/solve.hpp"

#include <cstdint>
#include <vector>

namespace deconflict {

// Parts solved together against one snapshot of the whole plan. Fixed, so
// that results do not depend on the number of threads.
inline constexpr int kPartsPerWave = 16;

// The connected components of the conflict graph over `uavs` UAVs: each
// ascending, ordered by their smallest UAV. A UAV in no conflict is in none.
std::vector<std::vector<int>> conflict_components(int uavs, const std::vector<Conflict>& conflicts);

// The random seed of the part whose smallest UAV is `first`, in its
// `attempt`-th optimisation pass (a part optimised again among changed
// neighbours draws afresh).
std::uint64_t part_seed(std::uint64_t seed, int first, int attempt = 0);

// solve() by parts. `optimizer`: the caller's, run on every part (each run
// then starts from that optimizer's own seed), or null to build
// options.optimizer for each part with part_seed(). The record's extra
// field "components" traces every part's runs: its UAV ids, the phase
// ("seed" or "optimize"), when it ended (wall_s), its cost and
// evaluations, how many obstacles it had and whether it was accepted;
// "first_on_time_s" is when the whole plan was first conflict-free and on
// time.
SolveResult solve_decomposed(const Scenario& scenario, const SolveOptions& options, const Optimizer* optimizer);

}  // namespace deconflict
