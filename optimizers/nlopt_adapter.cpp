#include "optimizers/nlopt_adapter.hpp"

#include "core/error.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

namespace {

// What an algorithm reads beyond the common tolerances, step and restarts.
enum class Kind {
  local,       // LN_*: starts from one point
  global,      // DIRECT variants: no population
  population,  // CRS2, ISRES, ESCH
  multistart,  // MLSL: a population of starts and a local optimizer
};

struct Algorithm {
  const char* name;
  nlopt::algorithm id;
  Kind kind;
  const char* doc;
};

const std::array<Algorithm, 14> kAlgorithms = {{
    {"LN_COBYLA", nlopt::LN_COBYLA, Kind::local, "COBYLA, linear models on a simplex (Powell)"},
    {"LN_BOBYQA", nlopt::LN_BOBYQA, Kind::local, "BOBYQA, bound-constrained quadratic models (Powell)"},
    {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, Kind::local, "Nelder-Mead simplex"},
    {"LN_SBPLX", nlopt::LN_SBPLX, Kind::local, "Sbplx, Nelder-Mead on subspaces (Rowan's Subplex)"},
    {"LN_PRAXIS", nlopt::LN_PRAXIS, Kind::local, "PRAXIS, Brent's principal-axis method"},
    {"GN_DIRECT", nlopt::GN_DIRECT, Kind::global, "DIRECT, dividing rectangles (Jones)"},
    {"GN_DIRECT_L", nlopt::GN_DIRECT_L, Kind::global, "DIRECT-L, locally biased DIRECT (Gablonsky)"},
    {"GN_DIRECT_L_RAND", nlopt::GN_DIRECT_L_RAND, Kind::global, "DIRECT-L, random choice among near-ties"},
    {"GN_DIRECT_L_NOSCAL", nlopt::GN_DIRECT_L_NOSCAL, Kind::global, "DIRECT-L on the bounds unscaled"},
    {"GN_CRS2_LM", nlopt::GN_CRS2_LM, Kind::population, "controlled random search with local mutation (Kaelo, Ali)"},
    {"GN_MLSL", nlopt::GN_MLSL, Kind::multistart, "multi-level single-linkage: local searches from random samples"},
    {"GN_MLSL_LDS", nlopt::GN_MLSL_LDS, Kind::multistart, "MLSL with Sobol low-discrepancy samples"},
    {"GN_ISRES", nlopt::GN_ISRES, Kind::population, "improved stochastic ranking evolution strategy (Runarsson, Yao)"},
    {"GN_ESCH", nlopt::GN_ESCH, Kind::population, "ESCH evolutionary strategy (da Silva Santos et al.)"},
}};

// The local optimizers MLSL may run, in the order of its `local` parameter.
const std::array<Algorithm, 5> kLocal = {{kAlgorithms[3], kAlgorithms[0], kAlgorithms[1], kAlgorithms[2],
                                          kAlgorithms[4]}};

// NLopt's own names that are not offered, and why.
struct Refusal {
  const char* name;
  const char* reason;
};

// NLopt 2.7.1 picks the unscaled DIRECT variant by comparing the algorithm
// with the scaled names (optimize.c), so all three unscaled names run the
// same search: unscaled, locally biased, deterministic DIRECT-L.
constexpr const char* kSameAsDirectLNoscal =
    "runs the same search as GN_DIRECT_L_NOSCAL in NLopt 2.7.1; use nlopt:GN_DIRECT_L_NOSCAL";

// Gablonsky's original DIRECT code keeps its state in globals: two runs in
// parallel threads (a study) crashed it (SIGSEGV seen with 2 jobs).
constexpr const char* kOrigDirect =
    "is Gablonsky's original code, which keeps global state and crashes when two runs go in parallel; use "
    "nlopt:GN_DIRECT or nlopt:GN_DIRECT_L (the same methods)";

const std::array<Refusal, 13> kRefused = {{
    {"GN_ORIG_DIRECT", kOrigDirect},
    {"GN_ORIG_DIRECT_L", kOrigDirect},
    {"LN_NEWUOA_BOUND",
     "solves each trust-region step with MMA, about a hundred times the cost of an evaluation, and can loop there "
     "without end, out of any budget's reach (NLopt issue #117); use nlopt:LN_BOBYQA"},
    {"GN_DIRECT_NOSCAL", kSameAsDirectLNoscal},
    {"GN_DIRECT_L_RAND_NOSCAL", kSameAsDirectLNoscal},
    {"LN_NEWUOA", "ignores the bounds; use nlopt:LN_BOBYQA"},
    {"LN_AUGLAG", "adds nonlinear constraints, which this problem has none of"},
    {"LN_AUGLAG_EQ", "adds nonlinear equality constraints, which this problem has none of"},
    {"AUGLAG", "adds nonlinear constraints, which this problem has none of"},
    {"AUGLAG_EQ", "adds nonlinear equality constraints, which this problem has none of"},
    {"G_MLSL", "is GN_MLSL with a chosen local optimizer: use nlopt:GN_MLSL and its `local` parameter"},
    {"G_MLSL_LDS", "is GN_MLSL_LDS with a chosen local optimizer: use nlopt:GN_MLSL_LDS and its `local` parameter"},
    {"GN_AGS", "is not compiled into the NLopt C library deconflict links, and takes at most 10 variables"},
}};

std::string offered_list() {
  std::string list;
  for (const Algorithm& a : kAlgorithms) list += (list.empty() ? "" : ", ") + std::string(a.name);
  return list;
}

std::size_t find_algorithm(const std::string& name) {
  for (std::size_t k = 0; k < kAlgorithms.size(); ++k)
    if (name == kAlgorithms[k].name) return k;
  const std::string prefix = "nlopt:" + name;
  for (const Refusal& r : kRefused)
    if (name == r.name) throw InputError(prefix + " is not offered: it " + r.reason);
  if (name.starts_with("LD_") || name.starts_with("GD_"))
    throw InputError(prefix + " is not offered: it needs gradients, which this problem does not provide");
  throw InputError(prefix + ": unknown NLopt algorithm; offered: " + offered_list());
}

bool has_population(Kind kind) { return kind == Kind::population || kind == Kind::multistart; }

std::vector<ParamSpec> specs_of(Kind kind) {
  const NloptParams d;
  std::vector<ParamSpec> specs = {
      {"xtol_rel", d.xtol_rel, 0, 1, "NLopt's relative x tolerance: a run ends (then restarts) below it"},
      {"ftol_rel", d.ftol_rel, 0, 1, "NLopt's relative cost tolerance: a run ends (then restarts) below it"},
      {"step", d.step, 1e-6, 1, "initial step, fraction of each bound's width"},
  };
  if (has_population(kind))
    specs.push_back({"population", static_cast<double>(d.population), 0, 1e6,
                     kind == Kind::multistart ? "samples a round; 0 = NLopt's default (4)"
                                              : "population; 0 = NLopt's default",
                     true});
  if (kind == Kind::multistart)
    specs.push_back({"local", static_cast<double>(d.local), 0, static_cast<double>(kLocal.size() - 1),
                     "local optimizer: 0 SBPLX, 1 COBYLA, 2 BOBYQA, 3 NELDERMEAD, 4 PRAXIS", true});
  specs.push_back({"restart", d.restart ? 1.0 : 0.0, 0, 1,
                   "1 = when NLopt stops before the budget ends, run it again from a perturbed incumbent", true});
  specs.push_back({"restart_spread", d.restart_spread, 0, 1,
                   "restarts begin at incumbent + spread·(uniform − incumbent): 0 incumbent, 1 uniform point"});
  return specs;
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

std::vector<double> uniform_point(const Bounds& b, std::mt19937_64& rng) {
  std::vector<double> x(b.size());
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = b.lower[d] + uniform01(rng) * (b.upper[d] - b.lower[d]);
  return x;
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

void configure(nlopt::opt& opt, const Algorithm& a, const NloptParams& p, const Bounds& b) {
  opt.set_lower_bounds(b.lower);
  opt.set_upper_bounds(b.upper);
  set_tolerances(opt, p, b);
  if (has_population(a.kind)) opt.set_population(static_cast<unsigned>(p.population));
  if (a.kind == Kind::multistart) {
    nlopt::opt local(kLocal[static_cast<std::size_t>(p.local)].id, opt.get_dimension());
    set_tolerances(local, p, b);
    opt.set_local_optimizer(local);  // NLopt keeps a copy
  }
}

// DIRECT keeps a rectangle and MLSL a sample for every evaluation (about
// 150 bytes each at 16 variables), so one NLopt run of theirs is capped
// here; it then restarts like a converged one.
constexpr long long kMaxGrowingRun = 1LL << 20;

bool memory_grows(Kind kind) { return kind == Kind::global || kind == Kind::multistart; }

// The budget left, in NLopt's terms (0 = no limit); the objective still stops
// NLopt the moment the Run is done, so these only let NLopt end cleanly.
void set_limits(nlopt::opt& opt, const Run& run, Kind kind) {
  long long left = run.evaluations_left();
  if (memory_grows(kind)) left = std::min(left, kMaxGrowingRun);
  opt.set_maxeval(left < INT_MAX ? static_cast<int>(left) : 0);
  const std::optional<double>& time = run.budget().time_s;
  opt.set_maxtime(time ? std::max(*time - run.elapsed(), 1e-9) : 0.0);
}

}  // namespace

std::vector<ParamSpec> NloptParams::specs(const std::string& algorithm) {
  return specs_of(kAlgorithms[find_algorithm(algorithm)].kind);
}

NloptParams NloptParams::from(const ParamValues& v) {
  NloptParams p;
  for (const ParamSpec& s : v.specs()) {
    if (s.name == "xtol_rel") p.xtol_rel = v.get(s.name);
    if (s.name == "ftol_rel") p.ftol_rel = v.get(s.name);
    if (s.name == "step") p.step = v.get(s.name);
    if (s.name == "population") p.population = static_cast<int>(v.get_int(s.name));
    if (s.name == "local") p.local = static_cast<int>(v.get_int(s.name));
    if (s.name == "restart") p.restart = v.get_int(s.name) != 0;
    if (s.name == "restart_spread") p.restart_spread = v.get(s.name);
  }
  return p;
}

NloptOptimizer::NloptOptimizer(const std::string& algorithm, NloptParams params, std::uint64_t seed)
    : algorithm_(find_algorithm(algorithm)), params_(params), seed_(seed) {
  // Values set in code rather than through ParamValues get the same checks.
  const std::map<std::string, double> values = {
      {"xtol_rel", params_.xtol_rel},   {"ftol_rel", params_.ftol_rel},
      {"step", params_.step},           {"population", params_.population},
      {"local", params_.local},         {"restart", params_.restart ? 1.0 : 0.0},
      {"restart_spread", params_.restart_spread},
  };
  for (const ParamSpec& s : specs_of(kAlgorithms[algorithm_].kind)) check_param(name(), s, values.at(s.name));
}

std::string NloptOptimizer::name() const { return std::string("nlopt:") + kAlgorithms[algorithm_].name; }

void NloptOptimizer::run(Run& run, const std::vector<Seed>& seeds) const {
  run.set_optimizer_name(name());
  const Bounds& bounds = run.problem().bounds();
  const std::size_t dim = bounds.size();
  if (dim == 0 || run.done()) return;
  std::uint64_t state = seed_;
  std::mt19937_64 rng(splitmix64(state));
  const Algorithm& algorithm = kAlgorithms[algorithm_];

  nlopt::opt opt(algorithm.id, static_cast<unsigned>(dim));
  configure(opt, algorithm, params_, bounds);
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
      throw InputError(name() + ": NLopt refused the problem (" + e.what() + ")");
    } catch (const std::runtime_error&) {
      // Forced stop, round-off limited or NLopt's own failure: the incumbent
      // stands, and a restart may go on from it.
    }
    if (context.error) std::rethrow_exception(context.error);
    // A run that evaluated nothing would do so again: stop rather than spin.
    if (!params_.restart || run.done() || run.evaluations() == before) return;
    x = restart_point(run, context.best_x, bounds, params_.restart_spread, rng);
    if (algorithm.kind == Kind::global) {
      const Bounds box = restart_box(x, bounds, params_.restart_spread);
      opt.set_lower_bounds(box.lower);
      opt.set_upper_bounds(box.upper);
    }
  }
}

void check_nlopt_offered(const std::string& algorithm) { find_algorithm(algorithm); }

std::vector<std::string> nlopt_algorithms() {
  std::vector<std::string> names;
  for (const Algorithm& a : kAlgorithms) names.emplace_back(a.name);
  return names;
}

std::vector<std::string> nlopt_local_algorithms() {
  std::vector<std::string> names;
  for (const Algorithm& a : kLocal) names.emplace_back(a.name);
  return names;
}

std::vector<OptimizerEntry> nlopt_entries() {
  std::vector<OptimizerEntry> entries;
  for (const Algorithm& a : kAlgorithms) {
    const std::string algorithm = a.name;
    entries.push_back({{"nlopt:" + algorithm, std::string("NLopt ") + a.doc + "; restarts while the budget lasts",
                        specs_of(a.kind)},
                       [algorithm](const ParamValues& v, std::uint64_t seed) {
                         return std::make_unique<NloptOptimizer>(algorithm, NloptParams::from(v), seed);
                       }});
  }
  return entries;
}

std::vector<OptimizerEntry> with_nlopt_entries(std::vector<OptimizerEntry> entries) {
  for (OptimizerEntry& e : nlopt_entries()) entries.push_back(std::move(e));
  return entries;
}

}  // namespace deconflict
