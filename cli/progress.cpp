#include "cli/progress.hpp"

#include "core/number_text.hpp"

#include <atomic>
#include <iostream>
#include <unistd.h>

namespace deconflict::cli {

namespace {

// The one piece of process-wide state: a signal handler can set nothing else.
std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) { g_interrupted.store(true); }

}  // namespace

ProgressObserver::ProgressObserver(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {}

void ProgressObserver::print(double cost, long long evaluations, double wall_s) {
  std::cerr << "\r  best " << fixed(cost, 4) << "   " << evaluations << " evaluations   " << fixed(wall_s, 2)
            << " s   " << std::flush;
  printed_ = true;
  last_ = std::chrono::steady_clock::now();
}

void ProgressObserver::on_improvement(const TraceEntry& entry) { best_ = entry.cost; }

bool ProgressObserver::stop_requested() const { return InterruptGuard::interrupted(); }

bool ProgressObserver::on_iteration(const IterationInfo& info) {
  if (enabled_ && std::chrono::steady_clock::now() - last_ > std::chrono::milliseconds(100))
    print(info.best_cost, info.evaluations, info.wall_s);
  return !InterruptGuard::interrupted();
}

void ProgressObserver::finish() {
  if (printed_) std::cerr << "\n";
  if (InterruptGuard::interrupted()) std::cerr << "deconflict: interrupted; writing the best solution so far\n";
}

namespace {
constexpr int kStopSignals[3] = {SIGINT, SIGTERM, SIGHUP};
}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  for (int k = 0; k < 3; ++k) ::sigaction(kStopSignals[k], &action, &previous_[k]);
}
InterruptGuard::~InterruptGuard() {
  for (int k = 0; k < 3; ++k) ::sigaction(kStopSignals[k], &previous_[k], nullptr);
}
bool InterruptGuard::interrupted() { return g_interrupted.load(); }

}  // namespace deconflict::cli
