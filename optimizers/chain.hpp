// A chain runs optimizers one after the other on one Run: "pso+ceres" gives
// the first stage `share` of the budget left when the chain starts and the
// last stage the rest, each later stage starting from the incumbent (offered
// to it as its first seed). A stage that ends early (ceres once it has
// converged) leaves what it did not use to the next; when the last stage
// ends with budget left, the chain runs again, from the first stage, on what
// is left, until the budget is spent or a whole pass evaluates nothing. Each
// stage's use (evaluations, iterations, seconds) is recorded in the Run
// (Run::stages()). "seed+X" is X alone, started from the seeds.
#pragma once

#include "optimizers/optimizer.hpp"

#include <memory>
#include <vector>

namespace deconflict {

class ChainOptimizer final : public Optimizer {
 public:
  ChainOptimizer(std::vector<std::unique_ptr<Optimizer>> stages, double share);
  std::string name() const override;
  void run(Run& run, const std::vector<Seed>& seeds) const override;

 private:
  std::vector<std::unique_ptr<Optimizer>> stages_;
  double share_;
};

// Where `fraction` of the budget left now is spent, in the run's counters.
StageLimit stage_limit(const Run& run, double fraction);

}  // namespace deconflict
