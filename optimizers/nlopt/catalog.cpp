// The catalogue side of the nlopt:* optimizers: the algorithms offered, their
// parameters, the names refused and why. The runs themselves are the module
// deconflict_nlopt.so (optimizers/nlopt/module.cpp), loaded the first time
// one is made, so a program that never runs NLopt never loads libnlopt.
#include "optimizers/nlopt/adapter.hpp"
#include "optimizers/nlopt/internal.hpp"

#include "core/error.hpp"
#include "optimizers/plugins.hpp"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace deconflict {

namespace {

using Kind = NloptKind;

struct Algorithm {
  const char* name;  // NLopt's (nlopt_algorithm_from_string)
  Kind kind;
  const char* doc;
};

const std::array<Algorithm, 14> kAlgorithms = {{
    {"LN_COBYLA", Kind::local, "COBYLA, linear models on a simplex (Powell)"},
    {"LN_BOBYQA", Kind::local, "BOBYQA, bound-constrained quadratic models (Powell)"},
    {"LN_NELDERMEAD", Kind::local, "Nelder-Mead simplex"},
    {"LN_SBPLX", Kind::local, "Sbplx, Nelder-Mead on subspaces (Rowan's Subplex)"},
    {"LN_PRAXIS", Kind::local, "PRAXIS, Brent's principal-axis method"},
    {"GN_DIRECT", Kind::global, "DIRECT, dividing rectangles (Jones)"},
    {"GN_DIRECT_L", Kind::global, "DIRECT-L, locally biased DIRECT (Gablonsky)"},
    {"GN_DIRECT_L_RAND", Kind::global, "DIRECT-L, random choice among near-ties"},
    {"GN_DIRECT_L_NOSCAL", Kind::global, "DIRECT-L on the bounds unscaled"},
    {"GN_CRS2_LM", Kind::population, "controlled random search with local mutation (Kaelo, Ali)"},
    {"GN_MLSL", Kind::multistart, "multi-level single-linkage: local searches from random samples"},
    {"GN_MLSL_LDS", Kind::multistart, "MLSL with Sobol low-discrepancy samples"},
    {"GN_ISRES", Kind::population, "improved stochastic ranking evolution strategy (Runarsson, Yao)"},
    {"GN_ESCH", Kind::population, "ESCH evolutionary strategy (da Silva Santos et al.)"},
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
  if (run.problem().dimension() == 0 || run.done()) return;
  const Algorithm& a = kAlgorithms[algorithm_];
  const NloptRunSpec spec{name(), a.name, a.kind, kLocal[static_cast<std::size_t>(params_.local)].name};
  module_function<NloptRunFunction>("nlopt", kNloptRunSymbol)(run, seeds, spec, params_, seed_);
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
                         auto optimizer = std::make_unique<NloptOptimizer>(algorithm, NloptParams::from(v), seed);
                         load_module("nlopt");  // a missing module is refused here, before the run starts
                         return optimizer;
                       }});
  }
  return entries;
}

std::vector<OptimizerEntry> with_nlopt_entries(std::vector<OptimizerEntry> entries) {
  for (OptimizerEntry& e : nlopt_entries()) entries.push_back(std::move(e));
  return entries;
}

}  // namespace deconflict
