// `ceres`: a local refinement stage for a solution that is already good (the
// incumbent of a chain such as pso+ceres, or a seed). It minimises a smooth
// surrogate of the cost with Ceres' L-BFGS (GradientProblemSolver), with
// automatic differentiation through a templated copy of the encoding's
// decode, and hands every accepted iterate to the Run, which judges it by
// the true cost. The surrogate:
//   length + k·Δv² + w_eta·|t_n − e| of the variable UAVs, as in the cost
//   (norms smoothed at 0);
//   W·(excess)² for derived speeds (those x does not hold, e.g. the sector
//   that meets the ETA) beyond their bounds;
//   a barrier μ/(2s²), μ = margin³, on the separation s of every box pair of
//   every pair of UAVs with a variable one, at the pair's closest approach in
//   each of its time windows (cut where the pair comes near in the starting
//   solution). s is a smooth lower bound of max_axis(|d| − H), and the
//   closest approach is found anew at each evaluation, so the barrier sees
//   the whole window, not samples. The margin is at most half the closest
//   approach of the starting solution: a wider barrier would only push a
//   tight solution apart before it could improve it.
// Bounds: x = lo + (hi − lo)·(1 + sin θ)/2, so every iterate is within them.
// An iterate is offered to the Run (one evaluation) only if the exact
// detector finds it conflict-free, so a polish is accepted only when it is
// conflict-free and cheaper. Each Ceres solve is one iteration of the Run;
// after one that improved, the next starts from the new incumbent with a
// tighter margin; after one that did not, the margin is tightened (clean
// result) or loosened (conflicting result), and `patience` misses in a row
// end the stage.
//
// Budgets: Ceres' own evaluations of the surrogate are not evaluations of
// the cost; the evaluation budget bounds the number of L-BFGS iterations
// (each accepted step is at most one evaluation), the time budget is passed
// as Ceres' time limit, and the Run's stop (budget, chain stage, observer) is
// checked after every Ceres iteration. Single-threaded Ceres is
// deterministic and the stage draws no random numbers: the same input gives
// the same result under an evaluation or iteration budget.
//
// Encodings: waypoint-speed (any M, any legs) and speed-only. For any other
// encoding the stage does nothing (the incumbent stands).
//
// Where it lives: the parameters and the registry entry are in this
// library; the stage proper, optimizers/ceres/module.cpp, is the module
// deconflict_ceres.so, the only code that includes Ceres' headers or links
// it (optimizers/plugins.hpp). The entry loads it when the stage is made,
// so a run without the stage never loads Ceres and its dependencies.
#pragma once

#include "optimizers/registry.hpp"


namespace deconflict {

struct CeresParams {
  int iterations = 200;      // L-BFGS iterations per solve at most
  double margin = 1e-3;      // separation the barrier holds pairs at in the first solve (m)
  double min_margin = 1e-4;  // the margin is tightened down to this (m)
  double shrink = 0.5;       // margin factor after each solve (its inverse after a conflicting result)
  double weight = 1e4;       // W: weight of the penalty on derived speeds beyond their bounds
  double near = 1.5;         // a pair's own time windows are where its box separation is below this (m)
  double window = 1.0;       // and are widened by this on each side (s)
  int patience = 2;          // solves in a row without improvement before the stage ends

  static std::vector<ParamSpec> specs();
  static CeresParams from(const ParamValues& values);
};

class CeresPolish final : public Optimizer {
 public:
  explicit CeresPolish(CeresParams params);
  std::string name() const override { return "ceres"; }
  void run(Run& run, const std::vector<Seed>& seeds) const override;
  const CeresParams& params() const { return params_; }

 private:
  CeresParams params_;
};

OptimizerEntry ceres_entry();

}  // namespace deconflict
