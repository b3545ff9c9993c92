// `none`: returns the seeder's solution unchanged, the zero point
// of every comparison.
#pragma once

#include "optimizers/registry.hpp"

namespace deconflict {

class NoOptimizer final : public Optimizer {
 public:
  std::string name() const override { return "none"; }
  void run(Run& /*run*/, const std::vector<Seed>& /*seeds*/) const override {}
};

inline OptimizerEntry none_entry() {
  return {{"none", "no optimisation: the seeder's solution as it is", {}},
          [](const ParamValues&, std::uint64_t) { return std::make_unique<NoOptimizer>(); },
          false};
}

}  // namespace deconflict
