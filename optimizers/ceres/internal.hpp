// Between the `ceres` stage's catalogue entry (optimizers/ceres/catalog.cpp)
// and the module that holds the stage (optimizers/ceres/module.cpp), and
// what the stage decodes on its Jets, for the test that holds it equal to
// the encodings' decode on double; not part of the optimizer's interface
// (optimizers/ceres/adapter.hpp).
#pragma once

#include "optimizers/ceres/adapter.hpp"
#include "problems/problem.hpp"

#include <optional>
#include <span>
#include <vector>

namespace deconflict::detail {

// The solution the stage's surrogate decodes for x (the encoding's templated
// decode run on ceres::Jet, as values): equal to
// problem.encoding().decode(x) within rounding (a Jet divides by multiplying
// with the inverse). Nothing for an encoding whose decode is not templated
// (Encoding::uav_decoders).
std::optional<Solution> ceres_decode(const Problem& problem, std::span<const double> x);

}  // namespace deconflict::detail

namespace deconflict {

// The module's entry points (extern "C", looked up by name).
using CeresRunFunction = void(Run& run, const std::vector<Seed>& seeds, const CeresParams& params);
using CeresDecodeFunction = std::optional<Solution>(const Problem& problem, std::span<const double> x);
inline constexpr const char* kCeresRunSymbol = "deconflict_ceres_run";
inline constexpr const char* kCeresDecodeSymbol = "deconflict_ceres_decode";

}  // namespace deconflict
