// The optimizer registry: name -> factory with typed parameter descriptions.
// The CLI, the study runner and `deconflict list` all read it. The built-in
// optimizers are one file and one line in registry.cpp each; a program, a
// plugin or the Python module adds its own at run time with
// register_optimizer(), and they are then seen everywhere the built-in ones
// are (see docs/ADDING_AN_OPTIMIZER.md). Names joined by '+' are chains
// (optimizers/chain.hpp): "pso+ceres", "ga+ceres", "seed+ceres".
#pragma once

#include "core/params.hpp"
#include "optimizers/optimizer.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace deconflict {

struct OptimizerEntry {
  ComponentInfo info;
  std::function<std::unique_ptr<Optimizer>(const ParamValues& params, std::uint64_t seed)> make;
  // False when `make` ignores its seed, so every seed gives the same run
  // (none, ceres). The registry-wide tests hold every entry to it: a seeded
  // optimizer's run must change with the seed, an unseeded one's must not.
  bool seeded = true;
};

// Every registered optimizer, in the order `list` shows them: the built-in
// ones, then those registered at run time in their order. A copy, so that a
// registration on another thread cannot change it under the caller.
std::vector<OptimizerEntry> optimizer_registry();

// Adds an optimizer for the rest of the process. Thread-safe. InputError when
// the name is empty, holds '+' or a character outside [A-Za-z0-9_:.-], is
// "seed" or "chain", or is already registered, when `make` is empty, or when
// a parameter's default lies outside its range.
void register_optimizer(OptimizerEntry entry);

// Removes an optimizer registered at run time; false when there is none of
// that name (built-in optimizers cannot be removed).
bool unregister_optimizer(const std::string& name);
// The registry's entries plus the "chain" pseudo-component and its share.
std::vector<ComponentInfo> optimizer_catalog();

// The registered stages of a name: "pso" -> {pso}; "pso+ceres" -> {pso,
// ceres}; "seed+ceres" -> {ceres} ("seed" is the seeds themselves).
// InputError for an unknown stage.
std::vector<std::string> optimizer_stages(const std::string& name);

// Builds the optimizer (a chain for several stages); each stage reads its
// parameters from params[stage], a chain its share from params["chain"].
// InputError for an unknown name or a bad parameter.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const ComponentParams& params, std::uint64_t seed);

}  // namespace deconflict
