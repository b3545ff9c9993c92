#include "optimizers/run.hpp"

#include <algorithm>
#include <chrono>

namespace deconflict {

Run::Run(const Problem& problem, Budget budget, Observer* observer, bool parallel,
         std::chrono::steady_clock::time_point start)
    : problem_(problem), budget_(budget), observer_(observer), parallel_(parallel), start_(start) {}

double Run::elapsed() const { return seconds_since(start_); }

long long Run::evaluations_left() const {
  long long left = std::numeric_limits<long long>::max();
  if (budget_.evaluations) left = std::min(left, *budget_.evaluations - evaluations_);
  if (stage_.until_evaluations) left = std::min(left, *stage_.until_evaluations - evaluations_);
  return std::max(0LL, left);
}

namespace {

template <typename T>
std::optional<T> earlier(const std::optional<T>& a, const std::optional<T>& b) {
  if (a && b) return std::min(*a, *b);
  return a ? a : b;
}

}  // namespace

StageLimit Run::limit() const {
  return {earlier(budget_.time_s, stage_.until_s), earlier(budget_.evaluations, stage_.until_evaluations),
          earlier(budget_.iterations, stage_.until_iterations)};
}

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::evaluations: return "evaluations";
    case StopReason::iterations: return "iterations";
    case StopReason::time: return "time";
    case StopReason::target: return "target";
    case StopReason::stopped: return "stopped";
    case StopReason::nothing_to_optimize: return "nothing";
    case StopReason::finished: return "finished";
  }
  return "finished";
}

StopReason Run::stop_reason() const {
  if (stop_requested_ || (observer_ != nullptr && observer_->stop_requested())) return StopReason::stopped;
  if (budget_.target_cost && has_best() && best_.evaluation.cost <= *budget_.target_cost) return StopReason::target;
  if (budget_.evaluations && evaluations_ >= *budget_.evaluations) return StopReason::evaluations;
  if (budget_.iterations && iterations_ >= *budget_.iterations) return StopReason::iterations;
  if (budget_.time_s && elapsed() >= *budget_.time_s) return StopReason::time;
  return StopReason::finished;
}

bool Run::done() const {
  if (budget_.evaluations && evaluations_ >= *budget_.evaluations) return true;
  if (budget_.iterations && iterations_ >= *budget_.iterations) return true;
  if (budget_.target_cost && has_best() && best_.evaluation.cost <= *budget_.target_cost) return true;
  if (stage_.until_evaluations && evaluations_ >= *stage_.until_evaluations) return true;
  if (stage_.until_iterations && iterations_ >= *stage_.until_iterations) return true;
  return out_of_time_or_stopped();
}

bool Run::out_of_time_or_stopped() const {
  // The observer's own stop (a signal) is read here, not only at the end of
  // an iteration: an iteration of a huge swarm may last seconds.
  if (stop_requested_ || (observer_ != nullptr && observer_->stop_requested())) return true;
  if (budget_.time_s || stage_.until_s) {
    const double now = elapsed();
    if (budget_.time_s && now >= *budget_.time_s) return true;
    if (stage_.until_s && now >= *stage_.until_s) return true;
  }
  return false;
}

void Run::improve(const Evaluation& e, Solution solution, std::optional<std::vector<double>> x, std::string origin,
                  std::optional<double> at_s) {
  best_.evaluation = e;
  best_.solution = std::move(solution);
  best_.x = std::move(x);
  best_.origin = std::move(origin);
  const TraceEntry entry{at_s.value_or(elapsed()), evaluations_, iterations_, e.cost, e.feasible};
  if (e.feasible && !first_feasible_s_) first_feasible_s_ = entry.wall_s;
  trace_.push_back(entry);
  if (observer_) observer_->on_improvement(entry);
}

void Run::offer(const Seed& seed) {
  // The first seed is always taken (the anytime guarantee); later ones only
  // while the evaluation budget lasts.
  if (has_best() && evaluations_left() <= 0) return;
  ++evaluations_;
  const Evaluation e = problem_.evaluate(seed.solution);
  if (e.cost < best_.evaluation.cost) improve(e, seed.solution, seed.x, seed.origin, seed.found_s);
}

bool Run::offer_evaluated(const Evaluation& evaluation, const std::function<Seed()>& make) {
  if (has_best() && evaluations_left() <= 0) return false;
  ++evaluations_;
  if (!(evaluation.cost < best_.evaluation.cost)) return false;
  Seed seed = make();
  improve(evaluation, std::move(seed.solution), std::move(seed.x), std::move(seed.origin), seed.found_s);
  return true;
}

void Run::consider(const Evaluation& e, std::span<const double> x) {
  if (!(e.cost < best_.evaluation.cost)) return;
  improve(e, problem_.encoding().decode(x), std::vector<double>(x.begin(), x.end()), optimizer_name_);
}

std::optional<Evaluation> Run::evaluate(std::span<const double> x) {
  if (evaluations_left() <= 0) return std::nullopt;
  ++evaluations_;
  const Evaluation e = problem_.evaluate(x, scratch_);
  consider(e, x);
  return e;
}

std::size_t Run::evaluate_batch(std::span<const std::vector<double>> xs, std::vector<Evaluation>& out) {
  out.assign(xs.size(), Evaluation{});
  const auto n = static_cast<std::size_t>(std::min<long long>(static_cast<long long>(xs.size()), evaluations_left()));
  // In chunks, so that a huge batch (a swarm of 10^5) or slow evaluations
  // (thousands of waypoints) cannot outlast a time budget or a stop: a chunk
  // doubles while it takes under a millisecond and halves when it takes
  // longer. Chunking changes no result, only where a clock may cut.
  constexpr std::size_t kMaxChunk = 256;
  constexpr double kChunkSeconds = 1e-3;
  std::size_t done_so_far = 0;
  while (done_so_far < n) {
    if (done_so_far > 0 && out_of_time_or_stopped()) break;
    const std::size_t size = std::min(chunk_, n - done_so_far);
    const auto chunk_start = std::chrono::steady_clock::now();
    problem_.evaluate_batch(xs.subspan(done_so_far, size), std::span<Evaluation>(out).subspan(done_so_far, size),
                            parallel_);
    // Serial bookkeeping in index order: the same incumbent and trace as a serial run.
    for (std::size_t k = done_so_far; k < done_so_far + size; ++k) {
      ++evaluations_;
      consider(out[k], xs[k]);
    }
    done_so_far += size;
    const double took = seconds_since(chunk_start);
    chunk_ = took < kChunkSeconds ? std::min(kMaxChunk, 2 * chunk_) : std::max<std::size_t>(1, chunk_ / 2);
  }
  return done_so_far;
}

void Run::charge_uav_work(long long units) {
  const long long n = std::max(1, problem_.scenario().size());
  const long long before = uav_work_ / n;
  uav_work_ += std::max(0LL, units);
  evaluations_ += uav_work_ / n - before;
}

std::optional<long long> Run::uav_work_left() const {
  if (!budget_.evaluations && !stage_.until_evaluations) return std::nullopt;
  const long long n = std::max(1, problem_.scenario().size());
  const long long left = evaluations_left();
  return left > std::numeric_limits<long long>::max() / n ? std::numeric_limits<long long>::max() : left * n - uav_work_ % n;
}

void Run::end_iteration() {
  ++iterations_;
  if (!observer_) return;
  const IterationInfo info{iterations_, evaluations_, elapsed(), best_.evaluation.cost, best_.evaluation.feasible};
  if (!observer_->on_iteration(info)) stop_requested_ = true;
}

}  // namespace deconflict
