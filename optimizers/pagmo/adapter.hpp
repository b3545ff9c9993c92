// pagmo2's single-objective algorithms as deconflict optimizers, registered
// as pagmo:cmaes, pagmo:de, pagmo:sade, pagmo:de1220, pagmo:xnes, pagmo:pso,
// pagmo:pso_gen, pagmo:sga, pagmo:gaco, pagmo:bee_colony,
// pagmo:simulated_annealing, pagmo:gwo, pagmo:sea and pagmo:ihs. The
// deconfliction problem is handed to pagmo as a user-defined problem whose
// evaluations all go through the Run, so budgets, the trace, the observer and
// the anytime guarantee work as for our own optimizers.
//
// Where it lives: the catalogue (optimizers/pagmo/catalog.cpp: names, docs,
// parameters, how each algorithm's generations are counted) is in this
// library, so `list` and the checks of names and parameters never touch
// pagmo. The adapter proper, optimizers/pagmo/module.cpp, is the module
// deconflict_pagmo.so, the only code that includes pagmo's headers or links
// libpagmo; it is loaded (optimizers/plugins.hpp) the first time a pagmo:*
// optimizer is made, so a run that uses none does not pay for loading and
// initialising libpagmo. optimizers/pagmo/internal.hpp is what the two share.
//
// How a run goes:
//   - The initial population is the seeds' vectors (as many as fit) and
//     uniform random points, evaluated as one batch (in parallel when the run
//     is); it is iteration 0.
//   - Each algorithm runs as one long evolve() call spanning what is left of
//     the evaluation or iteration budget (so gwo's `a`, ihs' bandwidth and
//     the annealing temperature follow their schedules over the whole run),
//     and every generation is an iteration: each generation of these
//     algorithms is a fixed number of evaluations (pop; 2 pop for
//     bee_colony; 1 for sea and ihs; n_range_adj·bin_size·dimension, one
//     temperature, for simulated_annealing), so the adapter counts them and
//     ends an iteration of the run after each; the time budget, the target
//     and the observer are checked there. This is pagmo's own long run,
//     exactly. Evolving one generation per call with pagmo's `memory` on
//     gives the same search for cmaes, xnes, de, sade, de1220, sga and gaco
//     but not for pso and pso_gen, and copies the algorithm's state and the
//     population every generation (pagmo:pso then takes about 40% more time
//     per evaluation).
//   - When the run is over, inside a generation or at its end, the evolve()
//     call is abandoned at once (an exception through pagmo): no made-up
//     cost ever enters pagmo's state, and the incumbent is the run's anyway.
//   - pso_gen and gaco evaluate each generation as one batch (pagmo's bfe),
//     in parallel when the run is; the others one vector at a time, as pagmo
//     calls them (the problem declares thread_safety::none, so pagmo never
//     calls it from several threads).
//   - A call that returns with the run not over is called again (a schedule
//     starts anew); cmaes and xnes return on their own tolerances, and a
//     call that evaluates nothing restarts the algorithm from the best
//     individual and fresh random points (an iteration), at most once in a
//     row.
// Vectors pagmo proposes outside the bounds (cmaes, xnes) are evaluated at
// their projection onto the bounds.
//
// Determinism: every random stream comes from the optimizer's seed (the
// initial population from our own generator, the algorithm and population
// seeds derived from it), so the same seed and evaluation budget give the
// same result, serial or parallel. pagmo draws with std:: distributions,
// whose output is the standard library's choice: results are reproducible
// on one platform, not bit for bit across standard libraries.
#pragma once

#include "optimizers/registry.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace deconflict {

// pagmo:ALGORITHM with params checked against its specs and its refusal,
// then built by the module (pagmo's own checks of the values). InputError
// for an unknown algorithm, a refused combination (a population too small
// for the variant, a tournament larger than the population...) or a
// missing module.
std::unique_ptr<Optimizer> make_pagmo_optimizer(const std::string& algorithm, const ParamValues& params,
                                                std::uint64_t seed);

// Every pagmo:* optimizer, in the order `list` shows them.
std::vector<OptimizerEntry> pagmo_entries();
// entries followed by pagmo_entries(): the registry's one-line registration.
std::vector<OptimizerEntry> with_pagmo_entries(std::vector<OptimizerEntry> entries);

}  // namespace deconflict
