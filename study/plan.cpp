#include "study/plan.hpp"

#include "core/error.hpp"
#include "study/csv.hpp"

#include <optional>
#include <utility>

namespace deconflict {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : csv::to_integer(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : csv::to_integer(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n || *n > 1000000)
    throw InputError("--shard " + text + ": must be K/N with 1 <= K <= N, e.g. 2/3");
  return Shard{static_cast<int>(*k), static_cast<int>(*n)};
}

SolveOptions PlannedRun::solve_options() const {
  SolveOptions options = config->options;
  options.budget = *budget;
  options.seed = seed;
  options.parallel = false;
  return options;
}

StudyPlan::StudyPlan(std::shared_ptr<const StudySpec> spec, Shard shard)
    : spec_(std::move(spec)), shard_(shard), total_(run_count(*spec_)) {}

long long StudyPlan::size() const {
  const long long first = shard_.index - 1;
  return first < total_ ? (total_ - first + shard_.count - 1) / shard_.count : 0;
}

PlannedRun StudyPlan::run(long long id) const {
  const StudySpec& spec = *spec_;
  const long long per_problem = static_cast<long long>(spec.configs.size()) * spec.repetitions;
  PlannedRun r;
  r.id = id;
  r.repetition = static_cast<int>(id % spec.repetitions);
  r.seed = spec.first_seed + static_cast<std::uint64_t>(r.repetition);
  r.problem = &spec.problems[static_cast<std::size_t>(id / per_problem)];
  r.set = &spec.problem_sets[static_cast<std::size_t>(r.problem->set)];
  r.config = &spec.configs[static_cast<std::size_t>((id % per_problem) / spec.repetitions)];
  r.budget = &spec.budget;
  r.checkpoints = &spec.checkpoints;
  return r;
}

StudyPlan plan_study(StudySpec spec, Shard shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) throw InputError("bad shard " + shard.text());
  return StudyPlan(std::make_shared<const StudySpec>(std::move(spec)), shard);
}

}  // namespace deconflict
