#include "optimizers/pagmo_adapter.hpp"

#include "core/error.hpp"
#include "core/params.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

#include <algorithm>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <utility>

namespace deconflict {

namespace {

using pagmo::vector_double;

// Thrown through pagmo's evolve() to end a call at once: the evaluation
// budget ran out inside a generation, or at a generation's end a budget, the
// target or the observer ended the run. pagmo never sees a made-up cost, and
// its state is dropped with the call.
struct RunOver {};

void project(const Bounds& b, std::vector<double>& x) {
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = std::clamp(x[d], b.lower[d], b.upper[d]);
}

std::vector<double> uniform_point(const Bounds& b, std::mt19937_64& rng) {
  std::vector<double> x(b.size());
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = b.lower[d] + uniform01(rng) * (b.upper[d] - b.lower[d]);
  return x;
}

// What every copy of the user-defined problem shares: the run, and the
// count of evaluations within the current generation. pagmo copies its
// problem into every population and every evolve() call; all copies point
// here.
class Evaluator {
 public:
  // Each generation of the algorithm is exactly generation_size evaluations,
  // and the end of each is an iteration of the run.
  Evaluator(Run& run, long long generation_size)
      : run_(run), bounds_(run.problem().bounds()), generation_size_(generation_size) {}

  const Bounds& bounds() const { return bounds_; }

  double cost(const vector_double& x) {
    const std::optional<Evaluation> e = run_.evaluate(within_bounds(x));
    if (!e) throw RunOver{};
    count(1);
    return e->cost;
  }

  // pso_gen and gaco evaluate each generation as one batch.
  vector_double costs(const vector_double& flat) {
    const std::size_t dim = bounds_.size();
    const std::size_t n = flat.size() / dim;
    batch_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto first = flat.begin() + static_cast<std::ptrdiff_t>(k * dim);
      batch_[k].assign(first, first + static_cast<std::ptrdiff_t>(dim));
      project(bounds_, batch_[k]);
    }
    if (run_.evaluate_batch(batch_, results_) < n) throw RunOver{};
    count(static_cast<long long>(n));
    vector_double f(n);
    for (std::size_t k = 0; k < n; ++k) f[k] = results_[k].cost;
    return f;
  }

 private:
  // cmaes and xnes may sample outside the bounds: such a vector costs what
  // its projection costs, and the projection is what the run records.
  std::span<const double> within_bounds(const vector_double& x) {
    for (std::size_t d = 0; d < x.size(); ++d)
      if (x[d] < bounds_.lower[d] || x[d] > bounds_.upper[d]) {
        projected_ = x;
        project(bounds_, projected_);
        return projected_;
      }
    return x;
  }

  void count(long long evaluations) {
    in_generation_ += evaluations;
    while (in_generation_ >= generation_size_) {
      in_generation_ -= generation_size_;
      run_.end_iteration();
      if (run_.done()) throw RunOver{};
    }
  }

  Run& run_;
  const Bounds& bounds_;
  long long generation_size_;
  long long in_generation_ = 0;
  std::vector<double> projected_;
  std::vector<std::vector<double>> batch_;
  std::vector<Evaluation> results_;
};

// The deconfliction problem as pagmo sees it: a box-bounded, single-objective,
// unconstrained problem. It holds no state of its own, so pagmo's copies are
// interchangeable.
class DeconflictionUdp {
 public:
  DeconflictionUdp() = default;  // pagmo requires one; it is never evaluated
  explicit DeconflictionUdp(Evaluator& evaluator) : evaluator_(&evaluator) {}

  vector_double fitness(const vector_double& x) const { return {evaluator().cost(x)}; }
  vector_double batch_fitness(const vector_double& flat) const { return evaluator().costs(flat); }
  std::pair<vector_double, vector_double> get_bounds() const {
    return {evaluator().bounds().lower, evaluator().bounds().upper};
  }
  // The run's counters are not thread-safe: pagmo must never call fitness
  // from several threads. Parallel evaluation happens inside batch_fitness,
  // through the run, which keeps the results identical to a serial run.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "deconfliction"; }

 private:
  Evaluator& evaluator() const {
    if (!evaluator_) throw std::logic_error("pagmo adapter: a problem without a run was evaluated");
    return *evaluator_;
  }
  Evaluator* evaluator_ = nullptr;  // not owned; lives as long as the optimizer's run()
};

long long one_per_individual(const ParamValues& v, std::size_t /*dim*/) { return v.get_int("pop"); }

// How one of pagmo's algorithms is driven.
struct AlgorithmDef {
  std::string name;  // after "pagmo:"
  std::string doc;
  std::vector<ParamSpec> params;
  // The pagmo algorithm running `generations` generations per evolve() call.
  pagmo::algorithm (*make)(const ParamValues& v, unsigned generations, unsigned seed);
  // Evaluations in each generation: the same in every generation of these
  // algorithms, which is how the adapter sees where generations end.
  long long (*generation_size)(const ParamValues& v, std::size_t dim) = one_per_individual;
  // The parameter fixing the generations of one call, for the algorithms
  // with a schedule over the call (0 = span the run's budget).
  std::string generations_param = {};
  // The generations of one call when only time limits the run.
  long long time_only_generations = 1000000;
  // Why a combination of values is refused (empty when it is fine).
  std::string (*refusal)(const ParamValues& v) = nullptr;
};

unsigned whole(const ParamValues& v, const std::string& name) { return static_cast<unsigned>(v.get_int(name)); }
bool flag(const ParamValues& v, const std::string& name) { return v.get_int(name) != 0; }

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

// `memory` is on where pagmo has it (but for gaco, whose `threshold` then
// counts calls instead of generations), so that a further call continues
// where the last one stopped.
const std::vector<AlgorithmDef>& definitions() {
  static const std::vector<AlgorithmDef> defs = {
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
                   true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::cmaes(generations, -1, -1, -1, -1, v.get("sigma0"), v.get("ftol"), v.get("xtol"), true,
                                              flag(v, "force_bounds"), seed)};
       }},
      {.name = "xnes",
       .doc = "pagmo's exponential natural evolution strategy (xNES), restarted when its tolerances stop it",
       .params = {pop_param(20, 4),
                  {"sigma0", 0.5, 1e-6, 1, "initial search width, fraction of each bound's width"},
                  {"ftol", 1e-6, 0, 1e6, "restart when the population's costs lie within ftol"},
                  {"xtol", 1e-6, 0, 1e6, "restart when the step is below xtol"},
                  {"force_bounds", 0, 0, 1, "1 = sample within the bounds (else outside points are projected)",
                   true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::xnes(generations, -1, -1, -1, v.get("sigma0"), v.get("ftol"), v.get("xtol"), true,
                                             flag(v, "force_bounds"), seed)};
       }},
      {.name = "de",
       .doc = "pagmo's differential evolution (Storn and Price)",
       .params = {pop_param(20, 5),
                  {"F", 0.8, 0, 1, "weight of the difference vector"},
                  {"CR", 0.9, 0, 1, "crossover probability"},
                  {"variant", 2, 1, 10,
                   "1 best/1/exp, 2 rand/1/exp, 3 rand-to-best/1/exp, 4 best/2/exp, 5 rand/2/exp, 6-10 the same /bin",
                   true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::de(generations, v.get("F"), v.get("CR"), whole(v, "variant"), 1e-6, 1e-6, seed)};
       }},
      {.name = "sade",
       .doc = "pagmo's self-adaptive differential evolution (jDE or iDE), F and CR kept across generations",
       .params = {pop_param(20, 7),
                  {"variant", 2, 1, 18, "mutation variant: 1-10 as pagmo:de, 11-18 Elsayed's", true},
                  {"variant_adptv", 1, 1, 2, "self-adaptation of F and CR: 1 jDE, 2 iDE", true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{
             pagmo::sade(generations, whole(v, "variant"), whole(v, "variant_adptv"), 1e-6, 1e-6, true, seed)};
       }},
      {.name = "de1220",
       .doc = "pagmo's DE 1220: self-adaptive DE that also adapts its mutation variant",
       .params = {pop_param(20, 7), {"variant_adptv", 1, 1, 2, "self-adaptation of F and CR: 1 jDE, 2 iDE", true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::de1220(generations, pagmo::de1220_statics<void>::allowed_variants,
                                               whole(v, "variant_adptv"), 1e-6, 1e-6, true, seed)};
       }},
      {.name = "pso",
       .doc = "pagmo's particle swarm (asynchronous: each particle is evaluated as it moves)",
       .params = pso_params(),
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::pso(generations, v.get("omega"), v.get("eta1"), v.get("eta2"), v.get("max_vel"),
                                            whole(v, "variant"), whole(v, "neighb_type"), whole(v, "neighb_param"),
                                            true, seed)};
       },
       .refusal = pso_refusal},
      {.name = "pso_gen",
       .doc = "pagmo's generational particle swarm: the swarm moves, then is evaluated as one batch",
       .params = pso_params(),
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         pagmo::pso_gen a(generations, v.get("omega"), v.get("eta1"), v.get("eta2"), v.get("max_vel"), whole(v, "variant"),
                          whole(v, "neighb_type"), whole(v, "neighb_param"), true, seed);
         a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
         return pagmo::algorithm{a};
       },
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
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         static const char* const crossovers[] = {"exponential", "binomial", "single", "sbx"};
         static const char* const mutations[] = {"polynomial", "gaussian", "uniform"};
         static const char* const selections[] = {"tournament", "truncated"};
         return pagmo::algorithm{pagmo::sga(generations, v.get("cr"), v.get("eta_c"), v.get("m"), v.get("param_m"),
                                            whole(v, "param_s"), crossovers[v.get_int("crossover")],
                                            mutations[v.get_int("mutation")], selections[v.get_int("selection")],
                                            seed)};
       },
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
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         // pagmo wants threshold <= gen; a later one would never come anyway.
         pagmo::gaco a(generations, whole(v, "ker"), v.get("q"), 0.0, v.get("acc"),
                       std::min(whole(v, "threshold"), generations), whole(v, "n_gen_mark"), 100000, 100000,
                       v.get("focus"), false, seed);
         a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
         return pagmo::algorithm{a};
       },
       .refusal = [](const ParamValues& v) -> std::string {
         return v.get_int("ker") > v.get_int("pop") ? "ker must not exceed pop" : "";
       }},
      {.name = "bee_colony",
       .doc = "pagmo's artificial bee colony (Karaboga); one generation = 2 pop evaluations",
       .params = {pop_param(20, 2), {"limit", 20, 1, 1e9, "failed trials before a food source is abandoned", true}},
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::bee_colony(generations, whole(v, "limit"), seed)};
       },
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
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::simulated_annealing(v.get("Ts"), v.get("Tf"), generations,
                                                            whole(v, "n_range_adj"), whole(v, "bin_size"),
                                                            v.get("start_range"), seed)};
       },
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
       .make = [](const ParamValues&, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::gwo(generations, seed)};
       },
       .generations_param = "gen",
       .time_only_generations = 1000},
      {.name = "sea",
       .doc = "pagmo's (N+1) evolutionary algorithm: one mutant of the best per iteration replaces the worst",
       .params = {pop_param(20, 1)},
       .make = [](const ParamValues&, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::sea(generations, seed)};
       },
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
       .make = [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::ihs(generations, v.get("phmcr"), v.get("ppar_min"), v.get("ppar_max"),
                                            v.get("bw_min"), v.get("bw_max"), seed)};
       },
       .generation_size = [](const ParamValues&, std::size_t) { return 1LL; },
       .generations_param = "gen",
       .time_only_generations = 100000},
  };
  return defs;
}

const AlgorithmDef* find_definition(const std::string& name) {
  for (const AlgorithmDef& def : definitions())
    if (def.name == name) return &def;
  return nullptr;
}

// pagmo's messages carry the function, file and line; the reason follows "what: ".
std::string pagmo_reason(const std::exception& e) {
  std::string reason = e.what();
  if (const auto at = reason.find("what: "); at != std::string::npos) reason = reason.substr(at + 6);
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  return reason;
}

pagmo::algorithm make_algorithm(const AlgorithmDef& def, const ParamValues& v, unsigned generations, unsigned seed) {
  try {
    return def.make(v, generations, seed);
  } catch (const std::exception& e) {  // pagmo's constructors throw only to refuse their parameters
    throw InputError("pagmo:" + def.name + ": " + pagmo_reason(e));
  }
}

unsigned next_seed(std::uint64_t& state) { return static_cast<unsigned>(splitmix64(state) >> 32); }

// One evolve() call; false when the run ended inside it.
bool evolve_once(const AlgorithmDef& def, const pagmo::algorithm& algorithm, pagmo::population& pop) {
  try {
    pop = algorithm.evolve(pop);
    return true;
  } catch (const RunOver&) {
    return false;
  } catch (const std::invalid_argument& e) {  // a population pagmo refuses
    throw InputError("pagmo:" + def.name + ": " + pagmo_reason(e));
  }
}

// The points as a pagmo population, or nothing when the budget ended first.
std::optional<pagmo::population> evaluated_population(Run& run, const pagmo::problem& problem,
                                                      const std::vector<std::vector<double>>& xs, unsigned seed) {
  std::vector<Evaluation> evals;
  if (run.evaluate_batch(xs, evals) < xs.size()) return std::nullopt;
  pagmo::population pop(problem, 0u, seed);
  for (std::size_t k = 0; k < xs.size(); ++k) pop.push_back(xs[k], vector_double{evals[k].cost});
  return pop;
}

// The seeds' vectors (as many as fit), then uniform random points.
std::vector<std::vector<double>> initial_points(const Bounds& b, const std::vector<Seed>& seeds, std::size_t size,
                                                std::mt19937_64& rng) {
  std::vector<std::vector<double>> xs;
  for (const Seed& seed : seeds)
    if (seed.x && xs.size() < size) {
      xs.push_back(*seed.x);
      project(b, xs.back());  // pagmo refuses a point even a rounding error outside
    }
  while (xs.size() < size) xs.push_back(uniform_point(b, rng));
  return xs;
}

// A fresh start for an algorithm its own tolerances stopped: the best
// individual and new random points; nothing when the budget ended first.
std::optional<pagmo::population> restarted(Run& run, const pagmo::population& pop, std::mt19937_64& rng,
                                           unsigned seed) {
  const Bounds& b = run.problem().bounds();
  std::vector<std::vector<double>> fresh;
  while (fresh.size() + 1 < pop.size()) fresh.push_back(uniform_point(b, rng));
  std::vector<Evaluation> evals;
  if (run.evaluate_batch(fresh, evals) < fresh.size()) return std::nullopt;
  const auto best = pop.best_idx();
  std::vector<double> best_x = pop.get_x()[best];
  project(b, best_x);  // its cost is its projection's
  pagmo::population next(pop.get_problem(), 0u, seed);
  next.push_back(best_x, pop.get_f()[best]);
  for (std::size_t k = 0; k < fresh.size(); ++k) next.push_back(fresh[k], vector_double{evals[k].cost});
  return next;
}

// Generations of one evolve() call: the parameter when set, else enough to
// span what is left of the evaluation and iteration budgets (whichever ends
// first), else the time-only default.
unsigned generations_per_call(const AlgorithmDef& def, const ParamValues& v, const Run& run,
                              long long generation_size) {
  if (!def.generations_param.empty() && v.get_int(def.generations_param) > 0) return whole(v, def.generations_param);
  std::optional<long long> generations;
  if (const long long left = run.evaluations_left(); left < std::numeric_limits<long long>::max())
    generations = (left + generation_size - 1) / generation_size;
  if (run.budget().iterations) {
    const long long left = *run.budget().iterations - run.iterations();
    generations = std::min(generations.value_or(left), left);
  }
  return static_cast<unsigned>(std::clamp<long long>(generations.value_or(def.time_only_generations), 1,
                                                     std::numeric_limits<unsigned>::max()));
}

// Evolves until the run is over. A call that returns with the run not over
// is called again (pagmo's memory, or the algorithm's own state, carries
// over); one that evaluated nothing (cmaes' and xnes' tolerances) restarts
// the algorithm from the best individual and fresh random points, which is
// an iteration; if the fresh start evaluates nothing either, the run ends.
void evolve(Run& run, const AlgorithmDef& def, const ParamValues& v, pagmo::population pop,
            long long generation_size, std::uint64_t& state, std::mt19937_64& rng) {
  pagmo::algorithm algorithm =
      make_algorithm(def, v, generations_per_call(def, v, run, generation_size), next_seed(state));
  bool fresh = false;  // restarted, and not evaluated since
  while (!run.done()) {
    const long long before = run.evaluations();
    if (!evolve_once(def, algorithm, pop)) return;
    if (run.evaluations() != before) {
      fresh = false;
      continue;
    }
    if (fresh) return;
    std::optional<pagmo::population> next = restarted(run, pop, rng, next_seed(state));
    if (!next) return;
    pop = std::move(*next);
    run.end_iteration();
    algorithm = make_algorithm(def, v, generations_per_call(def, v, run, generation_size), next_seed(state));
    fresh = true;
  }
}

}  // namespace

PagmoOptimizer::PagmoOptimizer(std::string algorithm, ParamValues params, std::uint64_t seed)
    : algorithm_(std::move(algorithm)), seed_(seed) {
  const AlgorithmDef* def = find_definition(algorithm_);
  if (!def) throw InputError("unknown pagmo algorithm '" + algorithm_ + "' (known: " + joined_names(definitions()) + ")");
  params_ = ParamValues(def->params, params.values(), name());
  if (def->refusal)
    if (const std::string why = def->refusal(params_); !why.empty()) throw InputError(name() + ": " + why);
  make_algorithm(*def, params_, 1, 0);  // pagmo's own checks, before any work
}

void PagmoOptimizer::run(Run& run, const std::vector<Seed>& seeds) const {
  run.set_optimizer_name(name());
  const Bounds& bounds = run.problem().bounds();
  if (bounds.size() == 0) return;  // nothing to optimise: every UAV keeps its plan
  const AlgorithmDef& def = *find_definition(algorithm_);
  const auto size = static_cast<std::size_t>(params_.get_int("pop"));
  const long long generation_size = def.generation_size(params_, bounds.size());

  std::uint64_t state = seed_;
  std::mt19937_64 rng(splitmix64(state));
  Evaluator evaluator(run, generation_size);
  const pagmo::problem problem{DeconflictionUdp(evaluator)};
  std::optional<pagmo::population> pop =
      evaluated_population(run, problem, initial_points(bounds, seeds, size, rng), next_seed(state));
  if (!pop) return;  // the budget ended within the initial population
  // The initial population is iteration 0; the budget counts the generations after it.
  evolve(run, def, params_, std::move(*pop), generation_size, state, rng);
}

std::vector<OptimizerEntry> pagmo_entries() {
  std::vector<OptimizerEntry> entries;
  for (const AlgorithmDef& def : definitions())
    entries.push_back({{"pagmo:" + def.name, def.doc, def.params},
                       [algorithm = def.name](const ParamValues& v, std::uint64_t seed) -> std::unique_ptr<Optimizer> {
                         return std::make_unique<PagmoOptimizer>(algorithm, v, seed);
                       }});
  return entries;
}

std::size_t detail::evaluate_through_pagmo(Run& run, std::span<const std::vector<double>> xs) {
  Evaluator evaluator(run, std::numeric_limits<long long>::max());  // no generations: no iterations
  const pagmo::problem problem{DeconflictionUdp(evaluator)};
  std::size_t done = 0;
  try {
    for (const std::vector<double>& x : xs) {
      problem.fitness(x);
      ++done;
    }
  } catch (const RunOver&) {  // the budget ended
  }
  return done;
}

std::vector<OptimizerEntry> with_pagmo_entries(std::vector<OptimizerEntry> entries) {
  for (OptimizerEntry& e : pagmo_entries()) entries.push_back(std::move(e));
  return entries;
}

}  // namespace deconflict
