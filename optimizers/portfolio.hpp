// The default pipeline, `auto`: lns first, whose planner repairs conflicts
// and lateness (which a numeric search rarely undoes) and whose
// neighbourhoods go on lowering the cost where a search of the whole plan
// stalls on the seed; then, on a problem of at most `whole_variables`
// variables, CMA-ES (pagmo) on the whole plan from lns's incumbent, which
// closes the last per cent on swaps and crossings; on a larger problem lns
// to the end, the same run as `lns` with this seed. The limit is in
// variables, not UAVs, because CMA-ES's progress per evaluation falls with
// the dimension: on the suite at 10 s, CMA-ES after lns gains on 20 UAVs on
// two-waypoint routes (80 variables), and loses to lns alone on circuits of
// 20 UAVs (196-216 variables, docs/SUITE.md "The default pipeline").
// lns has `lns_share` of the budget (three quarters: on the suite's
// swaps of 20 UAVs lns's third quarter gains more than CMA-ES does, and
// CMA-ES still closes the last per cent on the small crossings in the
// fourth) and hands over early when it has nothing more to try (every UAV freed at once, every order tried); when
// CMA-ES converges with budget left, lns runs again from its plan (a
// chain, optimizers/chain.hpp). Each stage runs with its default
// parameters, lns with this one's seed and CMA-ES with a stream of it.
// pagmo's module is loaded on a thread of its own from the moment `auto`
// is made (before the solve's clock starts, and while it seeds): loading it
// takes a tenth of a second, which a short budget would otherwise spend
// waiting.
#pragma once

#include "optimizers/registry.hpp"

#include <future>

namespace deconflict {

struct PortfolioParams {
  double lns_share = 0.75;  // of the budget, for lns before CMA-ES
  int whole_variables = 100;  // the most variables CMA-ES is run on

  static std::vector<ParamSpec> specs();
  static PortfolioParams from(const ParamValues& values);
};

class Portfolio final : public Optimizer {
 public:
  Portfolio(PortfolioParams params, std::uint64_t seed);
  std::string name() const override { return "auto"; }
  void run(Run& run, const std::vector<Seed>& seeds) const override;

 private:
  PortfolioParams params_;
  std::uint64_t seed_;
  std::shared_future<void> cmaes_loaded_;
};

OptimizerEntry portfolio_entry();

}  // namespace deconflict
