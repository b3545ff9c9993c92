#include "optimizers/pagmo/internal.hpp"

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

unsigned whole(const ParamValues& v, const std::string& name) { return static_cast<unsigned>(v.get_int(name)); }
bool flag(const ParamValues& v, const std::string& name) { return v.get_int(name) != 0; }

// Builds the pagmo algorithm running `generations` generations per evolve() call.
using MakeAlgorithm = pagmo::algorithm (*)(const ParamValues& v, unsigned generations, unsigned seed);

// An algorithm of the catalogue (optimizers/pagmo/adapter.hpp) and how pagmo builds it.
struct AlgorithmDef {
  const PagmoAlgorithm& info;
  MakeAlgorithm make;
};

// How pagmo builds each algorithm of the catalogue, by name.
const std::vector<std::pair<std::string, MakeAlgorithm>>& builders() {
  static const std::vector<std::pair<std::string, MakeAlgorithm>> table = {
      {"cmaes",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::cmaes(generations, -1, -1, -1, -1, v.get("sigma0"), v.get("ftol"), v.get("xtol"), true,
                                              flag(v, "force_bounds"), seed)};
       }},
      {"xnes",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::xnes(generations, -1, -1, -1, v.get("sigma0"), v.get("ftol"), v.get("xtol"), true,
                                             flag(v, "force_bounds"), seed)};
       }},
      {"de",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::de(generations, v.get("F"), v.get("CR"), whole(v, "variant"), 1e-6, 1e-6, seed)};
       }},
      {"sade",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{
             pagmo::sade(generations, whole(v, "variant"), whole(v, "variant_adptv"), 1e-6, 1e-6, true, seed)};
       }},
      {"de1220",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::de1220(generations, pagmo::de1220_statics<void>::allowed_variants,
                                               whole(v, "variant_adptv"), 1e-6, 1e-6, true, seed)};
       }},
      {"pso",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::pso(generations, v.get("omega"), v.get("eta1"), v.get("eta2"), v.get("max_vel"),
                                            whole(v, "variant"), whole(v, "neighb_type"), whole(v, "neighb_param"),
                                            true, seed)};
       }},
      {"pso_gen",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         pagmo::pso_gen a(generations, v.get("omega"), v.get("eta1"), v.get("eta2"), v.get("max_vel"), whole(v, "variant"),
                          whole(v, "neighb_type"), whole(v, "neighb_param"), true, seed);
         a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
         return pagmo::algorithm{a};
       }},
      {"sga",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         static const char* const crossovers[] = {"exponential", "binomial", "single", "sbx"};
         static const char* const mutations[] = {"polynomial", "gaussian", "uniform"};
         static const char* const selections[] = {"tournament", "truncated"};
         return pagmo::algorithm{pagmo::sga(generations, v.get("cr"), v.get("eta_c"), v.get("m"), v.get("param_m"),
                                            whole(v, "param_s"), crossovers[v.get_int("crossover")],
                                            mutations[v.get_int("mutation")], selections[v.get_int("selection")],
                                            seed)};
       }},
      {"gaco",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         // pagmo wants threshold <= gen; a later one would never come anyway.
         pagmo::gaco a(generations, whole(v, "ker"), v.get("q"), 0.0, v.get("acc"),
                       std::min(whole(v, "threshold"), generations), whole(v, "n_gen_mark"), 100000, 100000,
                       v.get("focus"), false, seed);
         a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
         return pagmo::algorithm{a};
       }},
      {"bee_colony",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::bee_colony(generations, whole(v, "limit"), seed)};
       }},
      {"simulated_annealing",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::simulated_annealing(v.get("Ts"), v.get("Tf"), generations,
                                                            whole(v, "n_range_adj"), whole(v, "bin_size"),
                                                            v.get("start_range"), seed)};
       }},
      {"gwo",
       [](const ParamValues&, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::gwo(generations, seed)};
       }},
      {"sea",
       [](const ParamValues&, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::sea(generations, seed)};
       }},
      {"ihs",
       [](const ParamValues& v, unsigned generations, unsigned seed) {
         return pagmo::algorithm{pagmo::ihs(generations, v.get("phmcr"), v.get("ppar_min"), v.get("ppar_max"),
                                            v.get("bw_min"), v.get("bw_max"), seed)};
       }},
  };
  return table;
}

AlgorithmDef definition(const std::string& name) {
  const PagmoAlgorithm& info = pagmo_algorithm(name);
  for (const auto& [known, make] : builders())
    if (known == name) return {info, make};
  throw std::logic_error("pagmo adapter: no builder for the catalogue's algorithm " + name);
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
    throw InputError("pagmo:" + def.info.name + ": " + pagmo_reason(e));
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
    throw InputError("pagmo:" + def.info.name + ": " + pagmo_reason(e));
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
  const PagmoAlgorithm& info = def.info;
  if (!info.generations_param.empty() && v.get_int(info.generations_param) > 0) return whole(v, info.generations_param);
  std::optional<long long> generations;
  if (const long long left = run.evaluations_left(); left < std::numeric_limits<long long>::max())
    generations = (left + generation_size - 1) / generation_size;
  if (run.budget().iterations) {
    const long long left = *run.budget().iterations - run.iterations();
    generations = std::min(generations.value_or(left), left);
  }
  return static_cast<unsigned>(std::clamp<long long>(generations.value_or(info.time_only_generations), 1,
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

// One pagmo:ALGORITHM optimizer; its parameters were checked against the
// catalogue by make_pagmo_optimizer().
class PagmoOptimizer final : public Optimizer {
 public:
  PagmoOptimizer(const std::string& algorithm, ParamValues params, std::uint64_t seed)
      : def_(definition(algorithm)), params_(std::move(params)), seed_(seed) {
    make_algorithm(def_, params_, 1, 0);  // pagmo's own checks, before any work
  }
  std::string name() const override { return "pagmo:" + def_.info.name; }

  void run(Run& run, const std::vector<Seed>& seeds) const override {
    run.set_optimizer_name(name());
    const Bounds& bounds = run.problem().bounds();
    if (bounds.size() == 0) return;  // nothing to optimise: every UAV keeps its plan
    const auto size = static_cast<std::size_t>(params_.get_int("pop"));
    const long long generation_size = def_.info.evaluations_per_generation(params_, bounds.size());

    std::uint64_t state = seed_;
    std::mt19937_64 rng(splitmix64(state));
    Evaluator evaluator(run, generation_size);
    const pagmo::problem problem{DeconflictionUdp(evaluator)};
    std::optional<pagmo::population> pop =
        evaluated_population(run, problem, initial_points(bounds, seeds, size, rng), next_seed(state));
    if (!pop) return;  // the budget ended within the initial population
    // The initial population is iteration 0; the budget counts the generations after it.
    evolve(run, def_, params_, std::move(*pop), generation_size, state, rng);
  }

 private:
  AlgorithmDef def_;
  ParamValues params_;
  std::uint64_t seed_;
};

}  // namespace

}  // namespace deconflict

// The module's entry points, looked up by name (optimizers/pagmo/adapter.hpp);
// everything else in the module is hidden.
#define DECONFLICT_MODULE_ENTRY extern "C" __attribute__((visibility("default")))

DECONFLICT_MODULE_ENTRY std::unique_ptr<deconflict::Optimizer> deconflict_pagmo_make(const std::string& algorithm,
                                                                       const deconflict::ParamValues& params,
                                                                       std::uint64_t seed) {
  return std::make_unique<deconflict::PagmoOptimizer>(algorithm, params, seed);
}

DECONFLICT_MODULE_ENTRY std::size_t deconflict_pagmo_evaluate(deconflict::Run& run, std::span<const std::vector<double>> xs) {
  using namespace deconflict;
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
