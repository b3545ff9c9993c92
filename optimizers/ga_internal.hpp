// The GA's generation step on its own, for the tests and benchmarks that
// check elitism and the operators without a Run; not part of the optimizer's
// interface (optimizers/ga.hpp).
#pragma once

#include "optimizers/ga.hpp"

#include <random>
#include <vector>

namespace deconflict::detail {

// The next generation of (x, cost) within bounds, into next (pop vectors):
// first the `elites` best of x (ascending cost, ties by index) unchanged,
// then children of tournament-selected parents.
void ga_breed(const GaParams& params, const std::vector<std::vector<double>>& x, const std::vector<double>& cost,
              const Bounds& bounds, std::mt19937_64& rng, std::vector<std::vector<double>>& next);

}  // namespace deconflict::detail
