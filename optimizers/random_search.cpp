#include "optimizers/random_search.hpp"

#include <random>

namespace deconflict {

std::vector<ParamSpec> RandomSearchParams::specs() {
  const RandomSearchParams d;
  return {{"batch", static_cast<double>(d.batch), 1, 1000000, "vectors drawn and evaluated per iteration", true}};
}

RandomSearchParams RandomSearchParams::from(const ParamValues& v) {
  RandomSearchParams p;
  p.batch = static_cast<int>(v.get_int("batch"));
  return p;
}

RandomSearch::RandomSearch(RandomSearchParams params, std::uint64_t seed) : params_(params), seed_(seed) {
  // InputError when the batch is out of its spec's range.
  const ParamValues checked(RandomSearchParams::specs(), {{"batch", params_.batch}}, "random");
}

void RandomSearch::run(Run& run, const std::vector<Seed>& /*seeds: already offered to the run*/) const {
  run.set_optimizer_name(name());
  const Bounds& b = run.problem().bounds();
  const std::size_t dim = b.size();
  if (dim == 0) return;  // nothing to optimise: every UAV keeps its plan
  std::mt19937_64 rng = seeded_engine(seed_);
  std::vector<std::vector<double>> xs(static_cast<std::size_t>(params_.batch), std::vector<double>(dim));
  std::vector<Evaluation> evals;
  while (!run.done()) {
    for (std::vector<double>& x : xs) fill_uniform(b, rng, x);
    if (run.evaluate_batch(xs, evals) < xs.size()) break;  // the evaluation budget ended inside this batch
    run.end_iteration();
  }
}

OptimizerEntry random_search_entry() {
  return {{"random", "random search: batches uniform in the bounds, the floor of every comparison",
           RandomSearchParams::specs()},
          [](const ParamValues& v, std::uint64_t seed) {
            return std::make_unique<RandomSearch>(RandomSearchParams::from(v), seed);
          }};
}

}  // namespace deconflict
