// The catalogue side of the `ceres` stage: its parameters and its entry in
// the registry. The stage itself is the module deconflict_ceres.so
// (optimizers/ceres/module.cpp), loaded the first time a stage is made or
// run, so a program that never polishes never loads Ceres and its
// dependencies (glog, gflags, SuiteSparse, LAPACK, BLAS).
#include "optimizers/ceres/adapter.hpp"
#include "optimizers/ceres/internal.hpp"

#include "core/error.hpp"
#include "optimizers/plugins.hpp"

#include <memory>
#include <vector>

namespace deconflict {

std::vector<ParamSpec> CeresParams::specs() {
  const CeresParams d;
  return {
      {"iterations", static_cast<double>(d.iterations), 1, 1000000, "L-BFGS iterations per solve at most", true},
      {"margin", d.margin, 1e-5, 1, "separation the barrier holds pairs at in the first solve (m)"},
      {"min_margin", d.min_margin, 1e-6, 1, "the margin is tightened down to this (m)"},
      {"shrink", d.shrink, 0.05, 0.95, "margin factor after each solve (its inverse after a conflicting result)"},
      {"weight", d.weight, 1, 1e9, "weight of the penalty on derived speeds beyond their bounds"},
      {"near", d.near, 0, 100, "a pair's own time windows are where its box separation is below this (m)"},
      {"window", d.window, 0, 100, "those windows are widened by this on each side (s)"},
      {"patience", static_cast<double>(d.patience), 1, 1000, "solves in a row without improvement before stopping",
       true},
  };
}

CeresParams CeresParams::from(const ParamValues& v) {
  CeresParams p;
  p.iterations = static_cast<int>(v.get_int("iterations"));
  p.margin = v.get("margin");
  p.min_margin = v.get("min_margin");
  p.shrink = v.get("shrink");
  p.weight = v.get("weight");
  p.near = v.get("near");
  p.window = v.get("window");
  p.patience = static_cast<int>(v.get_int("patience"));
  return p;
}

CeresPolish::CeresPolish(CeresParams params) : params_(params) {
  if (params_.min_margin > params_.margin)
    throw InputError("ceres.min_margin (" + std::to_string(params_.min_margin) + ") is above ceres.margin (" +
                     std::to_string(params_.margin) + ")");
}

void CeresPolish::run(Run& run, const std::vector<Seed>& seeds) const {
  run.set_optimizer_name(name());
  if (run.problem().dimension() == 0) return;
  module_function<CeresRunFunction>("ceres", kCeresRunSymbol)(run, seeds, params_);
}

OptimizerEntry ceres_entry() {
  return {{"ceres",
           "local polish of the incumbent: L-BFGS (Ceres) on a smooth surrogate of the cost with a separation "
           "barrier; iterates kept when conflict-free and cheaper (pso+ceres, ga+ceres, seed+ceres)",
           CeresParams::specs()},
          [](const ParamValues& v, std::uint64_t) {
            auto stage = std::make_unique<CeresPolish>(CeresParams::from(v));
            load_module("ceres");  // a missing module is refused here, before the run starts
            return stage;
          },
          false};
}

namespace detail {

std::optional<Solution> ceres_decode(const Problem& problem, std::span<const double> x) {
  return module_function<CeresDecodeFunction>("ceres", kCeresDecodeSymbol)(problem, x);
}

}  // namespace detail

}  // namespace deconflict
