// What the `ceres` stage decodes on its own, for the test that holds its
// templated decoders equal to the encodings'; not part of the optimizer's
// interface (optimizers/ceres_polish.hpp).
#pragma once

#include "problems/problem.hpp"

#include <optional>
#include <span>

namespace deconflict::detail {

// The solution the stage's own (templated) decode gives for x, instantiated
// for double: equal to problem.encoding().decode(x) within rounding. Nothing
// for an encoding the stage does not know.
std::optional<Solution> ceres_decode(const Problem& problem, std::span<const double> x);

}  // namespace deconflict::detail
