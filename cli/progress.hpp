// What a person sees while `solve` and `demo` run: a progress line on stderr
// (only when it is a terminal) and Ctrl-C turned into a clean stop. The
// summary printed afterwards is solver/summary.hpp's.
#pragma once

#include "optimizers/run.hpp"

#include <chrono>
#include <csignal>

namespace deconflict::cli {

// Prints "best COST  EVALS evaluations  ELAPSED s" at most 10 times a second,
// and stops the run once Ctrl-C was pressed.
class ProgressObserver final : public Observer {
 public:
  explicit ProgressObserver(bool enabled);
  void on_improvement(const TraceEntry& entry) override;
  bool on_iteration(const IterationInfo& info) override;
  bool stop_requested() const override;
  void finish();

 private:
  void print(double cost, long long evaluations, double wall_s);
  bool enabled_;
  bool printed_ = false;
  double best_ = 0.0;
  std::chrono::steady_clock::time_point last_;
};

// While alive, SIGINT, SIGTERM and SIGHUP (Ctrl-C, `timeout` and schedulers,
// a closed terminal) set a flag instead of killing the process; the observer
// ends the run at the next iteration and the best plan so far is written.
// Restores the handlers after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static bool interrupted();

 private:
  struct sigaction previous_[3];
};

}  // namespace deconflict::cli
