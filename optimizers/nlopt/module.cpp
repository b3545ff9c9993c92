// The nlopt:* runs (optimizers/nlopt/adapter.hpp): the module
// deconflict_nlopt.so, the only code that includes NLopt's headers or links
// libnlopt. It links no deconflict library: it binds to the loading
// program's, and exports only its entry point.
#include "optimizers/nlopt/internal.hpp"

#include "core/error.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

namespace {

// NLopt's id of an offered name (the catalogue offers only names NLopt knows).
nlopt::algorithm algorithm_id(const std::string& name) {
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

// One NLopt run's view of the Run: counts iterations and stops NLopt once the
// Run is done. Exceptions must not cross NLopt's C code, so they are kept
// and rethrown after optimize().
struct Objective {
  Run& run;
  nlopt::opt& opt;
  long long per_iteration;
  long long since_iteration = 0;
  double last = HUGE_VAL;
  // The best point NLopt has evaluated, even when a seed without a vector
  // is better: where restarts go on from if the incumbent has no vector.
  double best_cost = HUGE_VAL;
  std::vector<double> best_x;
  std::exception_ptr error;
};

double objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  Objective& o = *static_cast<Objective*>(data);
  try {
    if (o.run.done()) {
      o.opt.force_stop();
      return o.last;
    }
    const std::optional<Evaluation> e = o.run.evaluate(std::span<const double>(x, n));
    if (!e) {
      o.opt.force_stop();
      return o.last;
    }
    o.last = e->cost;
    if (e->cost < o.best_cost) {
      o.best_cost = e->cost;
      o.best_x.assign(x, x + n);
    }
    if (++o.since_iteration == o.per_iteration) {
      o.since_iteration = 0;
      o.run.end_iteration();
    }
    if (o.run.done()) o.opt.force_stop();
    return e->cost;
  } catch (...) {
    o.error = std::current_exception();
    o.opt.force_stop();
    return o.last;
  }
}

// NLopt refuses a start outside the bounds, even by a rounding error.
void clamp_into(std::vector<double>& x, const Bounds& b) {
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = std::clamp(x[d], b.lower[d], b.upper[d]);
}

std::vector<double> start_point(const Run& run, const std::vector<Seed>& seeds, const Bounds& b,
                                std::mt19937_64& rng) {
  const std::vector<double>* chosen = run.best().x ? &*run.best().x : nullptr;
  for (const Seed& s : seeds)
    if (!chosen && s.x) chosen = &*s.x;
  std::vector<double> x = chosen && chosen->size() == b.size() ? *chosen : uniform_point(b, rng);
  clamp_into(x, b);
  return x;
}

// The DIRECT variants ignore the start point, so restarting them on the same
// box would repeat the same search: they restart on the box centre ±
// spread·width instead (within the bounds), a zoom onto the restart point.
Bounds restart_box(const std::vector<double>& centre, const Bounds& b, double spread) {
  Bounds box = b;
  for (std::size_t d = 0; d < centre.size(); ++d) {
    const double half = spread * (b.upper[d] - b.lower[d]);
    box.lower[d] = std::max(b.lower[d], centre[d] - half);
    box.upper[d] = std::min(b.upper[d], centre[d] + half);
  }
  return box;
}

// Around the incumbent, or around NLopt's own best while the incumbent is a
// seed the encoding cannot hold.
std::vector<double> restart_point(const Run& run, const std::vector<double>& own_best, const Bounds& b,
                                  double spread, std::mt19937_64& rng) {
  const std::vector<double> u = uniform_point(b, rng);
  const bool incumbent = run.best().x && run.best().x->size() == b.size();
  if (!incumbent && own_best.size() != b.size()) return u;
  std::vector<double> x = incumbent ? *run.best().x : own_best;
  for (std::size_t d = 0; d < x.size(); ++d) x[d] += spread * (u[d] - x[d]);
  clamp_into(x, b);
  return x;
}

std::vector<double> initial_step(const Bounds& b, double fraction) {
  std::vector<double> dx(b.size());
  // NLopt refuses a zero step; a fixed variable (lower == upper) never moves anyway.
  for (std::size_t d = 0; d < dx.size(); ++d) {
    const double width = b.upper[d] - b.lower[d];
    dx[d] = width > 0.0 ? fraction * width : 1.0;
  }
  return dx;
}

void set_tolerances(nlopt::opt& opt, const NloptParams& p, const Bounds& b) {
  opt.set_xtol_rel(p.xtol_rel);
  opt.set_ftol_rel(p.ftol_rel);
  opt.set_initial_step(initial_step(b, p.step));
}

void configure(nlopt::opt& opt, const NloptRunSpec& a, const NloptParams& p, const Bounds& b) {
  opt.set_lower_bounds(b.lower);
  opt.set_upper_bounds(b.upper);
  set_tolerances(opt, p, b);
  if (has_population(a.kind)) opt.set_population(static_cast<unsigned>(p.population));
  if (a.kind == NloptKind::multistart) {
    nlopt::opt local(algorithm_id(a.local), opt.get_dimension());
    set_tolerances(local, p, b);
    opt.set_local_optimizer(local);  // NLopt keeps a copy
  }
}

// DIRECT keeps a rectangle and MLSL a sample for every evaluation (about
// 150 bytes each at 16 variables), so one NLopt run of theirs is capped
// here; it then restarts like a converged one.
constexpr long long kMaxGrowingRun = 1LL << 20;

bool memory_grows(NloptKind kind) { return kind == NloptKind::global || kind == NloptKind::multistart; }

// The budget left, in NLopt's terms (0 = no limit); the objective still stops
// NLopt the moment the Run is done, so these only let NLopt end cleanly.
void set_limits(nlopt::opt& opt, const Run& run, NloptKind kind) {
  long long left = run.evaluations_left();
  if (memory_grows(kind)) left = std::min(left, kMaxGrowingRun);
  opt.set_maxeval(left < INT_MAX ? static_cast<int>(left) : 0);
  const std::optional<double>& time = run.budget().time_s;
  opt.set_maxtime(time ? std::max(*time - run.elapsed(), 1e-9) : 0.0);
}

// The run of NloptOptimizer::run, on a problem with variables.
void run_nlopt(Run& run, const std::vector<Seed>& seeds, const NloptRunSpec& algorithm, const NloptParams& params,
               std::uint64_t seed) {
  const Bounds& bounds = run.problem().bounds();
  const std::size_t dim = bounds.size();
  std::mt19937_64 rng = seeded_engine(seed);

  nlopt::opt opt(algorithm_id(algorithm.algorithm), static_cast<unsigned>(dim));
  configure(opt, algorithm, params, bounds);
  Objective context{run, opt, static_cast<long long>(dim) + 1, 0, HUGE_VAL, HUGE_VAL, {}, nullptr};
  opt.set_min_objective(objective, &context);

  std::vector<double> x = start_point(run, seeds, bounds, rng);
  while (true) {
    set_limits(opt, run, algorithm.kind);
    // NLopt's generator is thread-local state: seeded here, right before the
    // run that uses it, each run (restart) from a new draw of ours.
    nlopt::srand(static_cast<unsigned long>(rng()));
    const long long before = run.evaluations();
    double cost = 0.0;
    try {
      opt.optimize(x, cost);
    } catch (const std::invalid_argument& e) {
      if (context.error) std::rethrow_exception(context.error);
      throw InputError(algorithm.name + ": NLopt refused the problem (" + e.what() + ")");
    } catch (const std::runtime_error&) {
      // Forced stop, round-off limited or NLopt's own failure: the incumbent
      // stands, and a restart may go on from it.
    }
    if (context.error) std::rethrow_exception(context.error);
    // A run that evaluated nothing would do so again: stop rather than spin.
    if (!params.restart || run.done() || run.evaluations() == before) return;
    x = restart_point(run, context.best_x, bounds, params.restart_spread, rng);
    if (algorithm.kind == NloptKind::global) {
      const Bounds box = restart_box(x, bounds, params.restart_spread);
      opt.set_lower_bounds(box.lower);
      opt.set_upper_bounds(box.upper);
    }
  }
}

}  // namespace

}  // namespace deconflict

extern "C" __attribute__((visibility("default"))) void deconflict_nlopt_run(
    deconflict::Run& run, const std::vector<deconflict::Seed>& seeds, const deconflict::NloptRunSpec& spec,
    const deconflict::NloptParams& params, std::uint64_t seed) {
  deconflict::run_nlopt(run, seeds, spec, params, seed);
}
