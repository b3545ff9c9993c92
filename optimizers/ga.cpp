#include "optimizers/ga.hpp"
#include "optimizers/ga_internal.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace deconflict {

std::vector<ParamSpec> GaParams::specs() {
  const GaParams d;
  return {
      {"pop", static_cast<double>(d.pop), 2, 100000, "individuals per generation", true},
      {"crossover", d.crossover, 0, 1, "probability that a pair of parents is crossed (else copied)"},
      {"mutation", d.mutation, 0, 1, "probability that a gene of a child is mutated"},
      {"crossover_op", static_cast<double>(d.crossover_op), 0, 1, "0 = SBX, 1 = BLX-alpha", true},
      {"eta_c", d.eta_c, 0, 1000, "SBX distribution index (larger: children nearer their parents)"},
      {"alpha", d.alpha, 0, 10, "BLX-alpha: parents' interval widened by alpha*|p1 - p2| each side"},
      {"mutation_op", static_cast<double>(d.mutation_op), 0, 1, "0 = polynomial, 1 = Gaussian", true},
      {"eta_m", d.eta_m, 0, 1000, "polynomial mutation distribution index (larger: smaller steps)"},
      {"sigma", d.sigma, 0, 10, "Gaussian mutation standard deviation, fraction of each bound's width"},
      {"tournament", static_cast<double>(d.tournament), 1, 100000, "tournament size (at most pop)", true},
      {"elites", static_cast<double>(d.elites), 0, 100000, "best individuals kept unchanged (less than pop)", true},
  };
}

GaParams GaParams::from(const ParamValues& v) {
  GaParams p;
  p.pop = static_cast<int>(v.get_int("pop"));
  p.crossover = v.get("crossover");
  p.mutation = v.get("mutation");
  p.crossover_op = static_cast<int>(v.get_int("crossover_op"));
  p.eta_c = v.get("eta_c");
  p.alpha = v.get("alpha");
  p.mutation_op = static_cast<int>(v.get_int("mutation_op"));
  p.eta_m = v.get("eta_m");
  p.sigma = v.get("sigma");
  p.tournament = static_cast<int>(v.get_int("tournament"));
  p.elites = static_cast<int>(v.get_int("elites"));
  return p;
}

Ga::Ga(GaParams params, std::uint64_t seed) : params_(params), seed_(seed) {
  // The specs' ranges, checked again for a GaParams built in code.
  const ParamValues checked(GaParams::specs(),
                            {{"pop", params_.pop},
                             {"crossover", params_.crossover},
                             {"mutation", params_.mutation},
                             {"crossover_op", params_.crossover_op},
                             {"eta_c", params_.eta_c},
                             {"alpha", params_.alpha},
                             {"mutation_op", params_.mutation_op},
                             {"eta_m", params_.eta_m},
                             {"sigma", params_.sigma},
                             {"tournament", params_.tournament},
                             {"elites", params_.elites}},
                            "ga");
  if (params_.tournament > params_.pop)
    throw InputError("ga.tournament (" + std::to_string(params_.tournament) + ") must not exceed ga.pop (" +
                     std::to_string(params_.pop) + ")");
  if (params_.elites >= params_.pop)
    throw InputError("ga.elites (" + std::to_string(params_.elites) + ") must be less than ga.pop (" +
                     std::to_string(params_.pop) + "): a generation needs at least one child");
}

namespace {

// Standard normal by Box-Muller from two uniforms: platform-independent,
// unlike std::normal_distribution. 1 − u is in (0, 1], so the log is finite.
double standard_normal(std::mt19937_64& rng) {
  const double u1 = uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Tournament selection: the best of `size` individuals drawn with
// replacement; the first drawn wins a tie.
std::size_t select(const std::vector<double>& cost, int size, std::mt19937_64& rng) {
  const auto n = static_cast<double>(cost.size());
  std::size_t best = cost.size();
  for (int k = 0; k < size; ++k) {
    const auto i = std::min(cost.size() - 1, static_cast<std::size_t>(uniform01(rng) * n));
    if (best == cost.size() || cost[i] < cost[best]) best = i;
  }
  return best;
}

// SBX on one gene: the spread factor β from the distribution index, the
// children symmetric about the parents' mean.
void sbx_gene(double& a, double& b, double eta, std::mt19937_64& rng) {
  const double u = uniform01(rng);
  const double beta =
      u <= 0.5 ? std::pow(2.0 * u, 1.0 / (eta + 1.0)) : std::pow(1.0 / (2.0 * (1.0 - u)), 1.0 / (eta + 1.0));
  const double pa = a, pb = b;
  a = 0.5 * ((1.0 + beta) * pa + (1.0 - beta) * pb);
  b = 0.5 * ((1.0 - beta) * pa + (1.0 + beta) * pb);
}

// BLX-α on one gene: each child uniform in [lo − α·d, hi + α·d].
void blx_gene(double& a, double& b, double alpha, std::mt19937_64& rng) {
  const double lo = std::min(a, b), d = std::abs(a - b);
  const double from = lo - alpha * d, span = (1.0 + 2.0 * alpha) * d;
  a = from + uniform01(rng) * span;
  b = from + uniform01(rng) * span;
}

// Deb's polynomial mutation step in [−1, 1], to be scaled by the width.
double polynomial_step(double eta, std::mt19937_64& rng) {
  const double u = uniform01(rng);
  return u < 0.5 ? std::pow(2.0 * u, 1.0 / (eta + 1.0)) - 1.0 : 1.0 - std::pow(2.0 * (1.0 - u), 1.0 / (eta + 1.0));
}

}  // namespace

namespace detail {

void ga_breed(const GaParams& params, const std::vector<std::vector<double>>& x, const std::vector<double>& cost,
              const Bounds& b, std::mt19937_64& rng, std::vector<std::vector<double>>& next) {
  const std::size_t n = x.size();
  const std::size_t dim = b.size();
  next.resize(n);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&cost](std::size_t i, std::size_t j) { return cost[i] < cost[j]; });
  const auto elites = static_cast<std::size_t>(params.elites);
  for (std::size_t k = 0; k < elites; ++k) next[k] = x[order[k]];

  std::vector<double> spare;  // the twin of the last child when the count of children is odd
  for (std::size_t k = elites; k < n; k += 2) {
    const std::size_t last = std::min(n, k + 2);
    std::vector<double>& c1 = next[k];
    std::vector<double>& c2 = k + 1 < n ? next[k + 1] : spare;
    c1 = x[select(cost, params.tournament, rng)];
    c2 = x[select(cost, params.tournament, rng)];
    if (uniform01(rng) < params.crossover)
      for (std::size_t d = 0; d < dim; ++d) {
        if (params.crossover_op == 0) {
          if (uniform01(rng) < 0.5) sbx_gene(c1[d], c2[d], params.eta_c, rng);
        } else {
          blx_gene(c1[d], c2[d], params.alpha, rng);
        }
      }
    for (std::size_t c = k; c < last; ++c)
      for (std::size_t d = 0; d < dim; ++d) {
        double& gene = next[c][d];
        const double width = b.upper[d] - b.lower[d];
        if (uniform01(rng) < params.mutation)
          gene += width * (params.mutation_op == 0 ? polynomial_step(params.eta_m, rng)
                                                    : params.sigma * standard_normal(rng));
        gene = std::clamp(gene, b.lower[d], b.upper[d]);
      }
  }
}

}  // namespace detail

void Ga::run(Run& run, const std::vector<Seed>& seeds) const {
  run.set_optimizer_name(name());
  const Bounds& b = run.problem().bounds();
  const std::size_t dim = b.size();
  if (dim == 0) return;  // nothing to optimise: every UAV keeps its plan
  std::mt19937_64 rng = seeded_engine(seed_);
  const auto n = static_cast<std::size_t>(params_.pop);
  const auto elites = static_cast<std::size_t>(params_.elites);

  std::vector<std::vector<double>> x(n, std::vector<double>(dim));
  std::size_t seeded = 0;
  for (const Seed& seed : seeds)
    if (seed.x && seeded < n) x[seeded++] = *seed.x;
  for (std::size_t i = seeded; i < n; ++i) fill_uniform(b, rng, x[i]);
  std::vector<Evaluation> evals;
  run.evaluate_batch(x, evals);
  std::vector<double> cost(n);
  for (std::size_t i = 0; i < n; ++i) cost[i] = evals[i].cost;
  // The initial population is iteration 0; the budget counts the generations after it.

  std::vector<std::vector<double>> next;
  std::vector<double> next_cost(n);
  while (!run.done()) {
    detail::ga_breed(params_, x, cost, b, rng, next);
    // The elites keep their cost (ascending, as breed() placed them); only
    // the children are evaluated.
    std::partial_sort_copy(cost.begin(), cost.end(), next_cost.begin(),
                           next_cost.begin() + static_cast<std::ptrdiff_t>(elites));
    const std::span<const std::vector<double>> children = std::span<const std::vector<double>>(next).subspan(elites);
    const std::size_t evaluated = run.evaluate_batch(children, evals);
    for (std::size_t k = 0; k < children.size(); ++k) next_cost[elites + k] = evals[k].cost;
    std::swap(x, next);
    std::swap(cost, next_cost);
    if (evaluated < children.size()) break;  // the evaluation budget ended inside this generation
    run.end_iteration();
  }
}

OptimizerEntry ga_entry() {
  return {{"ga", "real-coded generational GA: tournament, SBX or BLX-alpha, polynomial or Gaussian mutation, elitism",
           GaParams::specs()},
          [](const ParamValues& v, std::uint64_t seed) { return std::make_unique<Ga>(GaParams::from(v), seed); }};
}

}  // namespace deconflict
