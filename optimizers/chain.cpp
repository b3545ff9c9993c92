#include "optimizers/chain.hpp"

#include <cmath>
#include <limits>

namespace deconflict {

ChainOptimizer::ChainOptimizer(std::vector<std::unique_ptr<Optimizer>> stages, double share)
    : stages_(std::move(stages)), share_(share) {}

std::string ChainOptimizer::name() const {
  std::string n;
  for (const auto& s : stages_) {
    if (!n.empty()) n += '+';
    n.append(s->name());
  }
  return n;
}

StageLimit stage_limit(const Run& run, double fraction) {
  const Budget& b = run.budget();
  StageLimit limit;
  if (b.time_s) limit.until_s = run.elapsed() + fraction * std::max(0.0, *b.time_s - run.elapsed());
  if (b.evaluations)
    limit.until_evaluations =
        run.evaluations() + std::llround(fraction * static_cast<double>(std::max(0LL, *b.evaluations - run.evaluations())));
  if (b.iterations)
    limit.until_iterations =
        run.iterations() + std::llround(fraction * static_cast<double>(std::max(0LL, *b.iterations - run.iterations())));
  return limit;
}

void ChainOptimizer::run(Run& run, const std::vector<Seed>& seeds) const {
  std::vector<Seed> current = seeds;
  while (!run.done()) {
    const long long evaluations_before = run.evaluations();
    const long long iterations_before = run.iterations();
    // Stages before the last share `share_` of the budget left now, in equal
    // parts; the last stage gets the rest.
    std::vector<StageLimit> limits;
    for (std::size_t k = 0; k + 1 < stages_.size(); ++k)
      limits.push_back(stage_limit(run, share_ * static_cast<double>(k + 1) / static_cast<double>(stages_.size() - 1)));
    for (std::size_t k = 0; k < stages_.size() && !run.done(); ++k) {
      if (k < limits.size()) run.set_stage_limit(limits[k]);
      const StageUse start{stages_[k]->name(), run.evaluations(), run.iterations(), run.elapsed()};
      stages_[k]->run(run, current);
      run.clear_stage_limit();
      run.record_stage({start.name, run.evaluations() - start.evaluations, run.iterations() - start.iterations,
                        run.elapsed() - start.wall_s,
                        run.has_best() ? run.best().evaluation.cost : std::numeric_limits<double>::infinity()});
      if (run.has_best()) {
        current = seeds;
        current.insert(current.begin(), Seed{run.best().origin, run.best().solution, run.best().x, std::nullopt});
      }
    }
    // A pass that used nothing would repeat itself: the stages have nothing more to try.
    if (run.evaluations() == evaluations_before && run.iterations() == iterations_before) break;
  }
}

}  // namespace deconflict
