// The accounting of one anytime optimisation run, shared by every optimizer:
// the clock, the evaluation and iteration counters, the budget, the
// incumbent (best solution so far) and its trace, and the observer. An
// optimizer only proposes vectors; the Run evaluates them, so every optimizer
// gets the anytime guarantee and the same bookkeeping for free. The best
// solution exists from the first seed on.
#pragma once

#include "core/anytime.hpp"
#include "problems/problem.hpp"

#include <chrono>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

// A starting point: a feasible solution from a seeder, and its vector when
// the encoding can hold it.
struct Seed {
  std::string origin;  // the seeder's name
  Solution solution;
  std::optional<std::vector<double>> x;
  std::optional<double> found_s;  // when it was found, on the run's clock (default: when offered)
};

struct IterationInfo {
  long long iteration = 0;  // iterations completed
  long long evaluations = 0;
  double wall_s = 0.0;
  double best_cost = 0.0;
  bool best_feasible = false;
};

// Told of every improvement and every iteration; may stop the run (the role
// of Ceres' IterationCallback).
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_improvement(const TraceEntry& /*entry*/) {}
  // Returning false ends the run after this iteration.
  virtual bool on_iteration(const IterationInfo& /*info*/) { return true; }
  // Whether the user asked to stop (a signal). Unlike the two calls above it
  // may be called from any thread, often: the parts of a resolution by parts
  // poll it so that a stop is seen within one of their iterations.
  virtual bool stop_requested() const { return false; }
};

struct Incumbent {
  Solution solution;
  std::optional<std::vector<double>> x;  // absent for a seed the encoding cannot hold
  Evaluation evaluation;
  std::string origin;  // "pso", or the seeder's name while a seed is best
};

// Where a stage of a chain (pso+ceres) ends, in the run's own counters.
struct StageLimit {
  std::optional<double> until_s;
  std::optional<long long> until_evaluations;
  std::optional<long long> until_iterations;
};

// What one stage of a chain used, in the run's counters, and the best cost
// once it had ended (infinite while the run has no solution).
struct StageUse {
  std::string name;
  long long evaluations = 0;
  long long iterations = 0;
  double wall_s = 0.0;
  double best_cost = std::numeric_limits<double>::infinity();
};

// Why a run ended (the role of Ceres' TerminationType): the budget kind that
// was spent, the target reached, a stop asked by the observer or a signal,
// nothing to optimise (no variable), or the optimizer ending on its own
// (converged, or nothing more to try) with budget left.
enum class StopReason { evaluations, iterations, time, target, stopped, nothing_to_optimize, finished };

// "evaluations", "iterations", "time", "target", "stopped", "nothing",
// "finished": the names of the solution file's `stop.reason`.
const char* stop_reason_name(StopReason reason);

class Run {
 public:
  // The clock starts at `start` (default: now), so time spent before the run
  // (seeding) counts against the time budget and shows in the trace.
  Run(const Problem& problem, Budget budget, Observer* observer = nullptr, bool parallel = false,
      std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now());

  const Problem& problem() const { return problem_; }
  const Budget& budget() const { return budget_; }
  bool parallel() const { return parallel_; }

  // Evaluates a seed's solution (one evaluation) and makes it the incumbent
  // when it is the best so far. The first seed is taken even with no
  // evaluation left, later ones only within the budget.
  void offer(const Seed& seed);
  // The same for a plan the caller has evaluated itself (incrementally,
  // problems/incremental.hpp; `evaluation` must be what problem().evaluate
  // gives for it): one evaluation, and `make` builds the seed only when it
  // becomes the incumbent. Whether it did.
  bool offer_evaluated(const Evaluation& evaluation, const std::function<Seed()>& make);
  // One evaluation of x, or nothing when the evaluation budget is spent.
  std::optional<Evaluation> evaluate(std::span<const double> x);
  // Evaluates the first min(xs.size(), evaluations left) vectors into out
  // (resized to xs.size(); the rest keep infinite cost) and returns how many.
  // The incumbent is updated in index order, so parallel == serial.
  std::size_t evaluate_batch(std::span<const std::vector<double>> xs, std::vector<Evaluation>& out);

  // Charges the run for work done outside evaluate() (lns's planner), in
  // UAV units: one unit is one UAV's share of a full evaluation of the
  // problem's n-UAV plan, which builds and prices n trajectories and tests
  // each UAV against the others near it (each pair once), so `units` count
  // as units / n evaluations, fractions carried over. The planner counts a
  // candidate trajectory of one UAV built and priced as one unit and a
  // candidate tested against the UAVs it must avoid as two.
  void charge_uav_work(long long units);
  // The UAV units left in the evaluation budget (or the chain stage's);
  // none without an evaluation limit.
  std::optional<long long> uav_work_left() const;

  // Marks the end of an iteration and asks the observer whether to go on.
  void end_iteration();
  // True once any budget is spent, the target reached or the observer said stop.
  bool done() const;
  // Why the run ended, asked once the optimizer has returned: the first of
  // stop, target, evaluations, iterations and time that holds (a chain's
  // stage limits aside), else `finished`.
  StopReason stop_reason() const;
  // The part of done() that may cut a batch short: the clock (the time
  // budget, a stage's time share) or a stop. Counts and the target are
  // checked between batches only, so that where a batch is cut never
  // depends on how it was chunked.
  bool out_of_time_or_stopped() const;

  const Incumbent& best() const { return best_; }
  bool has_best() const { return best_.evaluation.cost < std::numeric_limits<double>::infinity(); }
  const Trace& trace() const { return trace_; }
  long long evaluations() const { return evaluations_; }
  long long iterations() const { return iterations_; }
  double elapsed() const;
  // Wall time at which the incumbent first became feasible, if it has.
  std::optional<double> first_feasible_s() const { return first_feasible_s_; }
  long long evaluations_left() const;
  // Where the run ends in each counter it is limited in: the budget, or the
  // current chain stage's end when that comes first. Lets an optimizer
  // schedule its search over what it was given.
  StageLimit limit() const;
  // A chain's record of each stage it ran, in order (empty for one optimizer).
  const std::vector<StageUse>& stages() const { return stages_; }
  // Name recorded with improvements found by the optimizer (not seeds).
  void set_optimizer_name(std::string name) { optimizer_name_ = std::move(name); }

 private:
  // Only a chain cuts the run into stages: while a stage limit is set,
  // done() also holds once the stage's share is spent.
  friend class ChainOptimizer;
  void set_stage_limit(const StageLimit& limit) { stage_ = limit; }
  void clear_stage_limit() { stage_ = StageLimit{}; }
  void record_stage(StageUse use) { stages_.push_back(std::move(use)); }

  void consider(const Evaluation& e, std::span<const double> x);
  void improve(const Evaluation& e, Solution solution, std::optional<std::vector<double>> x, std::string origin,
               std::optional<double> at_s = std::nullopt);

  const Problem& problem_;
  Budget budget_;
  Observer* observer_;
  bool parallel_;
  std::chrono::steady_clock::time_point start_;
  long long evaluations_ = 0;
  long long iterations_ = 0;
  long long uav_work_ = 0;  // charged by charge_uav_work()
  bool stop_requested_ = false;
  std::size_t chunk_ = 1;  // evaluate_batch's chunk, adapted to the evaluations' cost
  StageLimit stage_;
  std::vector<StageUse> stages_;
  Incumbent best_;
  Trace trace_;
  std::optional<double> first_feasible_s_;
  std::string optimizer_name_ = "optimizer";
  Solution scratch_;
};

}  // namespace deconflict
