// Between the nlopt:* catalogue (optimizers/nlopt/catalog.cpp) and the module
// that runs NLopt (optimizers/nlopt/module.cpp); not part of the
// optimizers' interface (optimizers/nlopt/adapter.hpp).
#pragma once

#include "optimizers/nlopt/adapter.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace deconflict {

// What an algorithm reads beyond the common tolerances, step and restarts.
enum class NloptKind {
  local,       // LN_*: starts from one point
  global,      // DIRECT variants: no population
  population,  // CRS2, ISRES, ESCH
  multistart,  // MLSL: a population of starts and a local optimizer
};

inline bool has_population(NloptKind kind) { return kind == NloptKind::population || kind == NloptKind::multistart; }

// One offered algorithm, as the module runs it.
struct NloptRunSpec {
  std::string name;       // the optimizer's, "nlopt:GN_MLSL"
  std::string algorithm;  // NLopt's, "GN_MLSL"
  NloptKind kind;
  std::string local;      // multistart: NLopt's name of the local optimizer
};

// The module's entry point (extern "C", looked up by name).
using NloptRunFunction = void(Run& run, const std::vector<Seed>& seeds, const NloptRunSpec& spec,
                              const NloptParams& params, std::uint64_t seed);
inline constexpr const char* kNloptRunSymbol = "deconflict_nlopt_run";

}  // namespace deconflict
