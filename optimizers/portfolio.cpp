#include "optimizers/portfolio.hpp"

#include "optimizers/chain.hpp"
#include "optimizers/plugins.hpp"

namespace deconflict {

std::vector<ParamSpec> PortfolioParams::specs() {
  const PortfolioParams d;
  return {{"lns_share", d.lns_share, 0.01, 0.99, "share of the budget for lns before CMA-ES on the whole plan"},
          {"whole_variables", static_cast<double>(d.whole_variables), 0, 1000000,
           "CMA-ES follows lns on problems of at most this many variables (0: lns alone)", true}};
}

PortfolioParams PortfolioParams::from(const ParamValues& v) {
  PortfolioParams p;
  p.lns_share = v.get("lns_share");
  p.whole_variables = static_cast<int>(v.get_int("whole_variables"));
  return p;
}

namespace {

// pagmo's module loaded on a thread of its own; a failure shows when the
// CMA-ES stage is made, with its message.
std::shared_future<void> load_cmaes() {
  return std::async(std::launch::async, [] {
           try {
             load_module("pagmo");
           } catch (const std::exception&) {
           }
         })
      .share();
}

}  // namespace

Portfolio::Portfolio(PortfolioParams params, std::uint64_t seed)
    : params_(params), seed_(seed), cmaes_loaded_(params.whole_variables > 0 ? load_cmaes() : std::shared_future<void>()) {}

void Portfolio::run(Run& run, const std::vector<Seed>& seeds) const {
  // lns gets the run's own seed, so that above whole_variables auto is `lns` run for run.
  std::unique_ptr<Optimizer> lns = make_optimizer("lns", {}, seed_);
  if (run.problem().dimension() > static_cast<std::size_t>(params_.whole_variables)) {
    lns->run(run, seeds);
    return;
  }
  if (cmaes_loaded_.valid()) cmaes_loaded_.wait();
  std::vector<std::unique_ptr<Optimizer>> stages;
  stages.push_back(std::move(lns));
  std::uint64_t state = seed_;
  stages.push_back(make_optimizer("pagmo:cmaes", {}, splitmix64(state)));
  ChainOptimizer(std::move(stages), params_.lns_share).run(run, seeds);
}

OptimizerEntry portfolio_entry() {
  return {{"auto",
           "the default pipeline: lns (the planner repairs conflicts and lateness, neighbourhoods lower the cost), "
           "then CMA-ES on the whole plan from its incumbent on problems of at most whole_variables variables",
           PortfolioParams::specs()},
          [](const ParamValues& v, std::uint64_t seed) {
            return std::make_unique<Portfolio>(PortfolioParams::from(v), seed);
          }};
}

}  // namespace deconflict
