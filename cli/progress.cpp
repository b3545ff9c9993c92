#include "cli/progress.hpp"

#include "core/number_text.hpp"
#include "solver/result.hpp"

#include <atomic>
#include <cmath>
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

void print_solve_summary(std::ostream& out, const Scenario& sc, const SolveResult& result, const std::string& path) {
  const SolveSummary& s = result.summary;
  const SolutionRecord& r = result.record;
  out << sc.name << ": " << s.uavs << " UAVs (" << s.variables << " variable), conflicting pairs "
      << s.conflicts_before << " -> " << s.conflicts_after << "\n";
  out << "  seed    " << (r.seeder.empty() ? "none" : r.seeder) << "  cost "
      << (s.seed_cost ? fixed(*s.seed_cost, 4) : std::string("-")) << "  (" << fixed(s.seed_s * 1e3, 2) << " ms)"
      << (s.seed_note.empty() ? "" : "  " + s.seed_note) << "\n";
  out << "  result  " << r.optimizer << "  cost " << fixed(r.cost.total(), 4) << "  (length "
      << fixed(r.cost.length, 3) << ", speed " << fixed(r.cost.speed, 3) << ", eta " << fixed(r.cost.eta, 3)
      << ", collision " << fixed(r.cost.collision, 3) << ")\n";
  out << "  " << (r.feasible ? "feasible" : "NOT feasible") << ", " << (r.on_time ? "on time" : "late") << ", "
      << s.evaluations << " evaluations, " << s.iterations << " iterations, " << fixed(s.total_s, 3) << " s\n";
  for (const StageUse& u : s.stages)
    out << "  stage   " << u.name << "  " << u.evaluations << " evaluations, " << u.iterations << " iterations, "
        << fixed(u.wall_s, 3) << " s, best " << (std::isfinite(u.best_cost) ? fixed(u.best_cost, 4) : std::string("-"))
        << "\n";
  out << "  stop    " << stop_reason_name(s.stop) << ": " << s.stop_message << "\n";
  out << "  wrote " << path << "\n";
}

nlohmann::json solve_summary_json(const Scenario& sc, const SolveResult& result, const std::string& path) {
  const SolveSummary& s = result.summary;
  const SolutionRecord& r = result.record;
  nlohmann::json j = {{"scenario", sc.name},
                      {"optimizer", r.optimizer},
                      {"seeder", r.seeder},
                      {"cost", r.cost.total()},
                      {"feasible", r.feasible},
                      {"on_time", r.on_time},
                      {"evaluations", s.evaluations},
                      {"iterations", s.iterations},
                      {"wall_s", s.total_s},
                      {"seed_s", s.seed_s},
                      {"uavs", s.uavs},
                      {"variables", s.variables},
                      {"conflicts_before", s.conflicts_before},
                      {"conflicts_after", s.conflicts_after},
                      {"out", path}};
  j["seed_cost"] = s.seed_cost ? nlohmann::json(*s.seed_cost) : nlohmann::json();
  j["breakdown"] = {{"length", r.cost.length}, {"speed", r.cost.speed}, {"eta", r.cost.eta}, {"collision", r.cost.collision}};
  j["stop"] = {{"reason", stop_reason_name(s.stop)}, {"message", s.stop_message}};
  if (!s.stages.empty()) j["stages"] = stages_json(s.stages);
  return j;
}

}  // namespace deconflict::cli
