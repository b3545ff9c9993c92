#include "optimizers/pso.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <span>

namespace deconflict {

PsoParams PsoParams::paper() {
  PsoParams p;
  p.swarm = 40;
  p.min_iterations = 0;
  p.omega = 0.8;
  p.omega_end = 0.8;
  p.phi_p = 0.1;
  p.phi_g = 0.9;
  p.v_init = 0.2;
  p.seeds = true;
  p.seed_v = 0.2;
  p.local = 0.0;
  p.sparse = 0.0;
  p.restart = 0;
  return p;
}

PsoParams PsoParams::textbook() {
  PsoParams p = paper();
  p.swarm = 30;
  p.omega = 0.7;
  p.omega_end = 0.7;
  p.phi_p = 0.9;
  p.phi_g = 0.9;
  p.seeds = false;
  return p;
}

std::vector<ParamSpec> PsoParams::specs(const PsoParams& d) {
  return {
      {"swarm", static_cast<double>(d.swarm), 2, 100000, "number of particles", true},
      {"min_iterations", static_cast<double>(d.min_iterations), 0, 1000000,
       "with an evaluation budget for fewer than this many iterations of the swarm, a smaller swarm (budget / "
       "min_iterations, at least 4); 0 = the swarm as given",
       true},
      {"omega", d.omega, 0, 2, "inertia weight ω at the start"},
      {"omega_end", d.omega_end, 0, 2, "inertia weight ω once the budget is spent (linear in the share spent)"},
      {"phi_p", d.phi_p, 0, 5, "local (particle best) weight φp"},
      {"phi_g", d.phi_g, 0, 5, "social (swarm best) weight φg"},
      {"v_init", d.v_init, 0, 2, "initial speeds of uniform particles, fraction of each bound's width"},
      {"v_clamp", d.v_clamp, 0, 2, "velocity clamp, fraction of each bound's width (0 = off)"},
      {"constriction", d.constriction ? 1.0 : 0.0, 0, 1, "1 = Clerc's constriction coefficient (needs φp + φg > 4)",
       true},
      {"ring", static_cast<double>(d.ring), 0, 1000, "0 = global best; k = ring topology, k neighbours a side",
       true},
      {"seeds", d.seeds ? 1.0 : 0.0, 0, 1, "1 = each seed the encoding holds is a particle; 0 = none", true},
      {"seed_v", d.seed_v, 0, 2, "initial speeds of seed particles, fraction of each bound's width"},
      {"local", d.local, 0, 1, "share of the other particles started around the best seed (0 = all uniform)"},
      {"radius", d.radius, 1e-6, 1, "largest scale of a local particle, fraction of each bound's width"},
      {"sparse", d.sparse, 0, 1,
       "chance that a local particle moves k of the n coordinates (k log-uniform in [1, n]) instead of all, "
       "reached when the budget is spent (linear in the share spent, 0 at the start)"},
      {"restart", static_cast<double>(d.restart), 0, 1000000,
       "iterations without improvement before all but the best are re-spread (0 = never)", true},
  };
}

PsoParams PsoParams::from(const ParamValues& v) {
  PsoParams p;
  p.swarm = static_cast<int>(v.get_int("swarm"));
  p.min_iterations = static_cast<int>(v.get_int("min_iterations"));
  p.omega = v.get("omega");
  p.omega_end = v.get("omega_end");
  p.phi_p = v.get("phi_p");
  p.phi_g = v.get("phi_g");
  p.v_init = v.get("v_init");
  p.v_clamp = v.get("v_clamp");
  p.constriction = v.get_int("constriction") != 0;
  p.ring = static_cast<int>(v.get_int("ring"));
  p.seeds = v.get_int("seeds") != 0;
  p.seed_v = v.get("seed_v");
  p.local = v.get("local");
  p.radius = v.get("radius");
  p.sparse = v.get("sparse");
  p.restart = static_cast<int>(v.get_int("restart"));
  return p;
}

Pso::Pso(PsoParams params, std::uint64_t seed, std::string name)
    : params_(params), seed_(seed), name_(std::move(name)) {
  if (params_.constriction) {
    const double phi = params_.phi_p + params_.phi_g;
    if (phi <= 4.0)
      throw InputError(name_ + ".constriction needs " + name_ + ".phi_p + " + name_ +
                       ".phi_g > 4 (Clerc uses 2.05 each), got " + std::to_string(phi));
    chi_ = 2.0 / std::abs(2.0 - phi - std::sqrt(phi * phi - 4.0 * phi));
  }
}

namespace {

struct Swarm {
  std::vector<std::vector<double>> x, v, best_x;
  std::vector<double> best_cost;
};

// Index of the best personal best among particle i's neighbours (ring) or
// the whole swarm (ring == 0, precomputed as `global`).
std::size_t guide_of(const Swarm& s, std::size_t i, int ring, std::size_t global) {
  if (ring == 0) return global;
  const auto n = static_cast<long long>(s.x.size());
  std::size_t best = i;
  for (long long d = -ring; d <= ring; ++d) {
    const auto j = static_cast<std::size_t>(((static_cast<long long>(i) + d) % n + n) % n);
    if (s.best_cost[j] < s.best_cost[best]) best = j;
  }
  return best;
}

std::size_t argmin(const std::vector<double>& values) {
  return static_cast<std::size_t>(std::min_element(values.begin(), values.end()) - values.begin());
}

// Moves k of the indices to the front of `coords`, k = n^u for u uniform in
// [0, 1) (log-uniform in [1, n]), the k drawn without replacement; returns k.
std::size_t pick_some(std::vector<std::size_t>& coords, std::mt19937_64& rng) {
  const std::size_t n = coords.size();
  const auto k = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::pow(static_cast<double>(n), uniform01(rng))), 1, n);
  for (std::size_t j = 0; j < k; ++j) {
    const auto pick = j + std::min(n - j - 1, static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n - j)));
    std::swap(coords[j], coords[pick]);
  }
  return k;
}

// Places particles first..last−1 of the swarm: those before `local_end`
// around `centre` (when there is one), each at its own scale and, with
// chance `sparse`, in only some of its coordinates; the others uniform in
// the bounds. The draws for a uniform particle (position, then
// speed, for each component) are those of the paper's initialisation, so
// the paper's configuration repeats its results exactly.
void place(Swarm& s, std::size_t first, std::size_t last, std::size_t local_end, const std::vector<double>* centre,
           const Bounds& b, const PsoParams& p, double sparse, std::mt19937_64& rng) {
  const std::size_t dim = b.size();
  std::vector<std::size_t> coords(dim);
  for (std::size_t i = first; i < last; ++i) {
    if (centre && i < local_end) {
      const double r = p.radius * std::pow(0.01, uniform01(rng));
      std::iota(coords.begin(), coords.end(), std::size_t{0});
      const std::size_t moved = sparse > 0.0 && uniform01(rng) < sparse ? pick_some(coords, rng) : dim;
      s.x[i] = *centre;
      std::fill(s.v[i].begin(), s.v[i].end(), 0.0);
      for (std::size_t k = 0; k < moved; ++k) {
        const std::size_t d = coords[k];
        const double width = b.upper[d] - b.lower[d];
        s.x[i][d] = std::clamp((*centre)[d] + r * width * (2.0 * uniform01(rng) - 1.0), b.lower[d], b.upper[d]);
        s.v[i][d] = r * width * (2.0 * uniform01(rng) - 1.0);
      }
      continue;
    }
    for (std::size_t d = 0; d < dim; ++d) {
      const double width = b.upper[d] - b.lower[d];
      s.x[i][d] = b.lower[d] + uniform01(rng) * width;
      s.v[i][d] = p.v_init * width * (2.0 * uniform01(rng) - 1.0);
    }
  }
}

// The share of its budget a run has spent since the optimizer started: by
// the evaluation or iteration limit when it has one (the larger share), else
// by the clock; 0 without a limit. With a count limit the clock is left out,
// so that a run limited in evaluations and time repeats its results.
class BudgetShare {
 public:
  explicit BudgetShare(const Run& run)
      : limit_(run.limit()), evaluations_(run.evaluations()), iterations_(run.iterations()), seconds_(run.elapsed()) {}

  double of(const Run& run) const {
    double share = 0.0;
    if (limit_.until_evaluations)
      share = std::max(share, fraction(static_cast<double>(run.evaluations() - evaluations_),
                                       static_cast<double>(*limit_.until_evaluations - evaluations_)));
    if (limit_.until_iterations)
      share = std::max(share, fraction(static_cast<double>(run.iterations() - iterations_),
                                       static_cast<double>(*limit_.until_iterations - iterations_)));
    if (!limit_.until_evaluations && !limit_.until_iterations && limit_.until_s)
      share = fraction(run.elapsed() - seconds_, *limit_.until_s - seconds_);
    return share;
  }

 private:
  static double fraction(double used, double total) { return total > 0.0 ? std::clamp(used / total, 0.0, 1.0) : 1.0; }

  StageLimit limit_;
  long long evaluations_;
  long long iterations_;
  double seconds_;
};

// Particles built, placed or moved between two looks at the clock: a swarm
// of 10^5 must not outlast a time budget or a stop. Where the clock cuts
// changes no result of an evaluation or iteration budget.
constexpr std::size_t kChunk = 256;

}  // namespace

std::size_t Pso::swarm_size(const Run& run) const {
  const auto swarm = static_cast<long long>(params_.swarm);
  const std::optional<long long> until = run.limit().until_evaluations;
  if (params_.min_iterations <= 0 || !until) return static_cast<std::size_t>(swarm);
  const long long affordable = std::max(0LL, *until - run.evaluations()) / params_.min_iterations;
  return static_cast<std::size_t>(std::clamp(affordable, std::min(4LL, swarm), swarm));
}

void Pso::run(Run& run, const std::vector<Seed>& seeds) const {
  run.set_optimizer_name(name());
  const Bounds& b = run.problem().bounds();
  const std::size_t dim = b.size();
  if (dim == 0) return;  // nothing to optimise: every UAV keeps its plan
  const BudgetShare spent(run);
  std::mt19937_64 rng = seeded_engine(seed_);
  const std::size_t n = swarm_size(run);
  const auto local_count = [&](std::size_t others) {
    return static_cast<std::size_t>(std::llround(params_.local * static_cast<double>(others)));
  };

  Swarm s;
  std::size_t special = 0;
  if (params_.seeds)
    for (const Seed& seed : seeds)
      if (seed.x && special < n) {
        s.x.push_back(*seed.x);
        s.v.emplace_back(dim);
        for (std::size_t d = 0; d < dim; ++d)
          s.v[special][d] = params_.seed_v * (b.upper[d] - b.lower[d]) * (2.0 * uniform01(rng) - 1.0);
        ++special;
      }
  // The best seed: the run's incumbent when the encoding holds it (in a
  // chain, the best so far), else the first seed with a vector.
  std::optional<std::vector<double>> centre;
  if (run.has_best() && run.best().x) centre = run.best().x;
  for (const Seed& seed : seeds)
    if (!centre && seed.x) centre = seed.x;
  // The initial swarm, iteration 0 (the budget counts the updates after it),
  // built and evaluated chunk by chunk.
  const std::size_t local_end = special + local_count(n - special);
  std::vector<Evaluation> evals;
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    if (begin > 0 && run.out_of_time_or_stopped()) return;
    const std::size_t end = std::min(n, begin + kChunk);
    s.x.resize(end, std::vector<double>(dim));
    s.v.resize(end, std::vector<double>(dim));
    place(s, std::max(begin, special), end, local_end, centre ? &*centre : nullptr, b, params_, 0.0, rng);
    const std::size_t evaluated =
        run.evaluate_batch(std::span<const std::vector<double>>(s.x).subspan(begin, end - begin), evals);
    if (evaluated < end - begin) return;  // the budget ended inside the first swarm
    for (std::size_t k = 0; k < evaluated; ++k) s.best_cost.push_back(evals[k].cost);
  }
  s.best_x = s.x;

  double swarm_best = s.best_cost[argmin(s.best_cost)];
  int stalled = 0;  // iterations since the swarm's best last improved, counted up to `restart`
  while (!run.done()) {
    const std::size_t global = argmin(s.best_cost);
    const bool respread = params_.restart > 0 && stalled >= params_.restart;
    if (respread) {
      // Every particle but the best, placed anew around the swarm's best.
      std::swap(s.x[0], s.x[global]);
      std::swap(s.v[0], s.v[global]);
      std::swap(s.best_x[0], s.best_x[global]);
      std::swap(s.best_cost[0], s.best_cost[global]);
      const std::vector<double> best = s.best_x[0];
      place(s, 1, n, 1 + local_count(n - 1), &best, b, params_, params_.sparse * spent.of(run), rng);
      stalled = 0;
    } else {
      const double omega = params_.omega + (params_.omega_end - params_.omega) * spent.of(run);
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0 && i % kChunk == 0 && run.out_of_time_or_stopped()) return;
        const std::vector<double>& g = s.best_x[guide_of(s, i, params_.ring, global)];
        for (std::size_t d = 0; d < dim; ++d) {
          const double width = b.upper[d] - b.lower[d];
          const double rp = uniform01(rng);
          const double rg = uniform01(rng);
          double vel = params_.constriction ? s.v[i][d] : omega * s.v[i][d];
          vel += params_.phi_p * rp * (s.best_x[i][d] - s.x[i][d]) + params_.phi_g * rg * (g[d] - s.x[i][d]);
          vel *= chi_;
          if (params_.v_clamp > 0.0)
            vel = std::clamp(vel, -params_.v_clamp * width, params_.v_clamp * width);
          double pos = s.x[i][d] + vel;
          if (pos < b.lower[d] || pos > b.upper[d]) {
            pos = std::clamp(pos, b.lower[d], b.upper[d]);
            vel = 0.0;
          }
          s.x[i][d] = pos;
          s.v[i][d] = vel;
        }
      }
    }
    const std::size_t evaluated = run.evaluate_batch(s.x, evals);
    for (std::size_t i = 0; i < evaluated; ++i)
      if (evals[i].cost < s.best_cost[i] || (respread && i > 0)) {
        s.best_cost[i] = evals[i].cost;
        s.best_x[i] = s.x[i];
      }
    if (evaluated < n) break;  // the evaluation budget ended inside this iteration
    const double now = s.best_cost[argmin(s.best_cost)];
    stalled = now < swarm_best ? 0 : std::min(stalled + 1, params_.restart);
    swarm_best = std::min(swarm_best, now);
    run.end_iteration();
  }
}

std::vector<OptimizerEntry> pso_entries() {
  const auto entry = [](const std::string& name, const std::string& doc, const PsoParams& defaults) {
    return OptimizerEntry{{name, doc, PsoParams::specs(defaults)},
                          [name](const ParamValues& v, std::uint64_t seed) {
                            return std::make_unique<Pso>(PsoParams::from(v), seed, name);
                          }};
  };
  return {entry("pso",
                "particle swarm, synchronous, gbest or ring; seeds as particles, a share started around the best "
                "seed, re-spread when it stalls (tuned defaults)",
                PsoParams{}),
          entry("pso:paper", "the paper's Algorithm 1 as it gives it (φp 0.1, φg 0.9, ω 0.8, swarm 40, seed particles)",
                PsoParams::paper()),
          entry("pso:textbook",
                "textbook global-best PSO (swarm 30, ω 0.7, φp = φg = 0.9), uniform start, no seed particle: the "
                "baseline",
                PsoParams::textbook())};
}

}  // namespace deconflict
