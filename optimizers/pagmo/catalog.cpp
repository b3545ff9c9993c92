#include "optimizers/pagmo/internal.hpp"

#include "core/error.hpp"
#include "core/params.hpp"
#include "optimizers/plugins.hpp"

namespace deconflict {

namespace {

ParamSpec pop_param(int default_size, int minimum) {
  return {"pop", static_cast<double>(default_size), static_cast<double>(minimum), 100000,
          "population size (at least " + std::to_string(minimum) + ")", true};
}

std::vector<ParamSpec> pso_params() {
  return {pop_param(40, 2),
          {"omega", 0.7298, 0, 1, "inertia weight, or the constriction factor of variants 5 and 6"},
          {"eta1", 2.05, 0, 4, "pull towards the particle's own best"},
          {"eta2", 2.05, 0, 4, "pull towards the best of its neighbourhood"},
          {"max_vel", 0.5, 1e-6, 1, "velocity limit, fraction of each bound's width"},
          {"variant", 5, 1, 6, "1-4 inertia weight variants, 5 constriction (Clerc), 6 fully informed (FIPS)", true},
          {"neighb_type", 2, 1, 4, "topology: 1 gbest, 2 lbest ring, 3 von Neumann, 4 adaptive random", true},
          {"neighb_param", 4, 2, 100000, "lbest: ring neighbours (at most pop); adaptive random: most neighbours",
           true}};
}

// pagmo's lbest ring reads out of range (a crash, not an exception) when the
// neighbourhood is much wider than the swarm.
std::string pso_refusal(const ParamValues& v) {
  if (v.get_int("neighb_type") == 2 && v.get_int("neighb_param") > v.get_int("pop"))
    return "the lbest ring (neighb_type 2) needs neighb_param <= pop";
  return {};
}

std::string sga_refusal(const ParamValues& v) {
  if (v.get_int("param_s") > v.get_int("pop")) return "param_s (tournament or truncation size) must not exceed pop";
  if (v.get_int("crossover") == 3 && v.get_int("pop") % 2 != 0) return "sbx crossover (crossover 3) needs an even pop";
  return {};
}

}  // namespace

long long PagmoAlgorithm::evaluations_per_generation(const ParamValues& v, std::size_t dim) const {
  return generation_size ? generation_size(v, dim) : v.get_int("pop");
}

// `memory` is on where pagmo has it (but for gaco, whose `threshold` then
// counts calls instead of generations), so that a further call continues
// where the last one stopped.
const std::vector<PagmoAlgorithm>& pagmo_algorithms() {
  static const std::vector<PagmoAlgorithm> algorithms = {
      {.name = "cmaes",
       .doc = "pagmo's CMA-ES (Hansen), restarted from the best when its tolerances stop it",
       // force_bounds 1: pagmo clips each sample into the bounds and learns
       // from the clipped point. With 0 it learns from the sample itself, at
       // the cost of its projection: every point beyond a face costs the
       // same, so the mean drifts out of the box onto that plateau (sphere
       // 8 UAVs, 10,000 evaluations: 152.6 against 61.6, random search 116.4).
       .params = {pop_param(20, 5),
                  {"sigma0", 0.5, 1e-6, 1, "initial step size, fraction of each bound's width"},
                  {"ftol", 1e-6, 0, 1e6, "restart when the population's costs lie within ftol"},
                  {"xtol", 1e-6, 0, 1e6, "restart when the step is below xtol"},
                  {"force_bounds", 1, 0, 1,
                   "1 = samples clipped into the bounds, and learnt from as clipped; 0 = learnt from as drawn, "
                   "at their projection's cost",
                   true}}},
      {.name = "xnes",
       .doc = "pagmo's exponential natural evolution strategy (xNES), restarted when its tolerances stop it",
       .params = {pop_param(20, 4),
                  {"sigma0", 0.5, 1e-6, 1, "initial search width, fraction of each bound's width"},
                  {"ftol", 1e-6, 0, 1e6, "restart when the population's costs lie within ftol"},
                  {"xtol", 1e-6, 0, 1e6, "restart when the step is below xtol"},
                  {"force_bounds", 0, 0, 1, "1 = sample within the bounds (else outside points are projected)",
                   true}}},
      {.name = "de",
       .doc = "pagmo's differential evolution (Storn and Price)",
       .params = {pop_param(20, 5),
                  {"F", 0.8, 0, 1, "weight of the difference vector"},
                  {"CR", 0.9, 0, 1, "crossover probability"},
                  {"variant", 2, 1, 10,
                   "1 best/1/exp, 2 rand/1/exp, 3 rand-to-best/1/exp, 4 best/2/exp, 5 rand/2/exp, 6-10 the same /bin",
                   true}}},
      {.name = "sade",
       .doc = "pagmo's self-adaptive differential evolution (jDE or iDE), F and CR kept across generations",
       .params = {pop_param(20, 7),
                  {"variant", 2, 1, 18, "mutation variant: 1-10 as pagmo:de, 11-18 Elsayed's", true},
                  {"variant_adptv", 1, 1, 2, "self-adaptation of F and CR: 1 jDE, 2 iDE", true}}},
      {.name = "de1220",
       .doc = "pagmo's DE 1220: self-adaptive DE that also adapts its mutation variant",
       .params = {pop_param(20, 7), {"variant_adptv", 1, 1, 2, "self-adaptation of F and CR: 1 jDE, 2 iDE", true}}},
      {.name = "pso",
       .doc = "pagmo's particle swarm (asynchronous: each particle is evaluated as it moves)",
       .params = pso_params(),
       .refusal = pso_refusal},
      {.name = "pso_gen",
       .doc = "pagmo's generational particle swarm: the swarm moves, then is evaluated as one batch",
       .params = pso_params(),
       .refusal = pso_refusal},
      {.name = "sga",
       .doc = "pagmo's simple genetic algorithm: selection, crossover, mutation, elitist reinsertion",
       .params = {pop_param(40, 2),
                  {"cr", 0.9, 0, 1, "crossover probability"},
                  {"eta_c", 1, 1, 100, "distribution index of the sbx crossover"},
                  {"m", 0.02, 0, 1, "mutation probability of each component"},
                  {"param_m", 1, 0, 100,
                   "polynomial mutation: distribution index in [1, 100]; gaussian: width in [0, 1] of the bounds"},
                  {"param_s", 2, 1, 100000, "tournament size, or how many best truncation keeps (at most pop)", true},
                  {"crossover", 0, 0, 3, "0 exponential, 1 binomial, 2 single point, 3 sbx (even pop)", true},
                  {"mutation", 0, 0, 2, "0 polynomial, 1 gaussian, 2 uniform", true},
                  {"selection", 0, 0, 1, "0 tournament, 1 truncated", true}},
       .refusal = sga_refusal},
      {.name = "gaco",
       .doc = "pagmo's extended ant colony optimisation (GACO): a solution archive kept across generations",
       .params = {pop_param(40, 2),
                  {"ker", 20, 2, 100000, "solutions in the archive (at most pop)", true},
                  {"q", 1.0, 0, 1e6, "convergence speed (smaller = greedier) until generation `threshold`"},
                  {"threshold", 1, 1, 1e9, "generation from which q is 0.01 (1 = from the start)", true},
                  {"n_gen_mark", 7, 1, 1e9, "how fast the standard deviations shrink", true},
                  {"focus", 0, 0, 1e9, "greediness around the best solutions (0 = off)"},
                  {"acc", 0.01, 0, 1e9, "least penalty difference for a new archive entry"}},
       .refusal = [](const ParamValues& v) -> std::string {
         return v.get_int("ker") > v.get_int("pop") ? "ker must not exceed pop" : "";
       }},
      {.name = "bee_colony",
       .doc = "pagmo's artificial bee colony (Karaboga); one generation = 2 pop evaluations",
       .params = {pop_param(20, 2), {"limit", 20, 1, 1e9, "failed trials before a food source is abandoned", true}},
       .generation_size = [](const ParamValues& v, std::size_t) { return 2 * v.get_int("pop"); }},
      {.name = "simulated_annealing",
       .doc = "pagmo's simulated annealing (Corana) from the best individual; one iteration = one temperature",
       .params = {pop_param(4, 1),
                  {"Ts", 10, 1e-9, 1e12, "starting temperature (cost units)"},
                  {"Tf", 0.1, 1e-9, 1e12, "final temperature (cost units, at most Ts)"},
                  {"n_T_adj", 0, 0, 1e6,
                   "temperatures of one anneal (0 = spread over the evaluation or iteration budget; 10 if only time)",
                   true},
                  {"n_range_adj", 1, 1, 1e6, "step range adjustments at each temperature", true},
                  {"bin_size", 20, 1, 1e6, "mutations of each component between range adjustments", true},
                  {"start_range", 1, 1e-6, 1, "initial step range, fraction of each bound's width"}},
       .generation_size = [](const ParamValues& v, std::size_t dim) {
         return v.get_int("n_range_adj") * v.get_int("bin_size") * static_cast<long long>(dim);
       },
       .generations_param = "n_T_adj",
       .time_only_generations = 10},
      {.name = "gwo",
       .doc = "pagmo's grey wolf optimizer; `a` falls from 2 to 0 over the run",
       .params = {pop_param(20, 3),
                  {"gen", 0, 0, 1e9,
                   "generations over which `a` falls, then anew (0 = the evaluation or iteration budget; 1000 if "
                   "only time)",
                   true}},
       .generations_param = "gen",
       .time_only_generations = 1000},
      {.name = "sea",
       .doc = "pagmo's (N+1) evolutionary algorithm: one mutant of the best per iteration replaces the worst",
       .params = {pop_param(20, 1)},
       .generation_size = [](const ParamValues&, std::size_t) { return 1LL; }},
      {.name = "ihs",
       .doc = "pagmo's improved harmony search; one new harmony per iteration, bandwidth shrinking over the run",
       .params = {pop_param(20, 1),
                  {"phmcr", 0.85, 0, 1, "probability of taking a component from the memory (open interval)"},
                  {"ppar_min", 0.35, 0, 1, "pitch adjustment rate at the start (open interval)"},
                  {"ppar_max", 0.99, 0, 1, "pitch adjustment rate at the end (open interval)"},
                  {"bw_min", 1e-5, 0, 1, "bandwidth at the end, fraction of each bound's width"},
                  {"bw_max", 1, 0, 1, "bandwidth at the start, fraction of each bound's width"},
                  {"gen", 0, 0, 1e9,
                   "iterations of one schedule, then anew (0 = the evaluation or iteration budget; 100000 if only "
                   "time)",
                   true}},
       .generation_size = [](const ParamValues&, std::size_t) { return 1LL; },
       .generations_param = "gen",
       .time_only_generations = 100000},
  };
  return algorithms;
}

const PagmoAlgorithm& pagmo_algorithm(const std::string& name) {
  for (const PagmoAlgorithm& a : pagmo_algorithms())
    if (a.name == name) return a;
  throw InputError("unknown pagmo algorithm '" + name + "' (known: " + joined_names(pagmo_algorithms()) + ")");
}

std::unique_ptr<Optimizer> make_pagmo_optimizer(const std::string& algorithm, const ParamValues& params,
                                                std::uint64_t seed) {
  const PagmoAlgorithm& a = pagmo_algorithm(algorithm);
  const std::string name = "pagmo:" + algorithm;
  const ParamValues checked(a.params, params.values(), name);
  if (a.refusal)
    if (const std::string why = a.refusal(checked); !why.empty()) throw InputError(name + ": " + why);
  return module_function<PagmoMakeFunction>("pagmo", kPagmoMakeSymbol)(algorithm, checked, seed);
}

std::vector<OptimizerEntry> pagmo_entries() {
  std::vector<OptimizerEntry> entries;
  for (const PagmoAlgorithm& a : pagmo_algorithms())
    entries.push_back({{"pagmo:" + a.name, a.doc, a.params},
                       [algorithm = a.name](const ParamValues& v, std::uint64_t seed) {
                         return make_pagmo_optimizer(algorithm, v, seed);
                       }});
  return entries;
}

std::vector<OptimizerEntry> with_pagmo_entries(std::vector<OptimizerEntry> entries) {
  for (OptimizerEntry& e : pagmo_entries()) entries.push_back(std::move(e));
  return entries;
}

std::size_t detail::evaluate_through_pagmo(Run& run, std::span<const std::vector<double>> xs) {
  return module_function<PagmoEvaluateFunction>("pagmo", kPagmoEvaluateSymbol)(run, xs);
}

}  // namespace deconflict
