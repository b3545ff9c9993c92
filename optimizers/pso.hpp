// Particle swarm optimisation, synchronous: the swarm moves, then is
// evaluated as one batch, so evaluation may run in parallel with results
// identical to a serial run. Velocity ω·v + φp·rp∘(p − x) + φg·rg∘(g − x),
// positions kept within bounds (a particle that would leave stops at the
// wall, that velocity component zeroed), stop by budget. Variants, as
// parameters: Clerc's constriction coefficient, velocity clamping, a ring
// (lbest) topology.
//
// How the swarm starts and restarts:
//   - seed particles (`seeds` 1): each seed the encoding can hold is a
//     particle, its initial speeds within ±seed_v of each bound's width;
//   - local particles (share `local` of the others): around the best seed,
//     each at its own scale r, log-uniform in [radius/100, radius] of each
//     bound's width (position and speeds within ±r); the rest uniform in the
//     bounds, speeds within ±v_init;
//   - stagnation (`restart` k > 0): after k iterations in which the swarm's
//     best did not improve, every particle but the best is placed anew by the
//     same rule around the swarm's best, its personal best forgotten;
//   - sparse re-spreads (`sparse` s): a re-spread local particle moves only k
//     of the n coordinates (k log-uniform in [1, n], the rest keep the best's
//     values), with chance s·f, f the share of the budget spent. Early, wide
//     moves of every coordinate find a basin; deep in one, a move of a few
//     coordinates improves far more often than a move of all n.
// A swarm that has collapsed onto a good seed therefore keeps searching near
// it at several scales instead of standing still.
//
// What the budget changes (f: the share spent of the evaluation or
// iteration limit, the run's or the chain stage's, else of the time limit):
//   - the swarm size (`min_iterations` m > 0): an evaluation limit too small
//     for m iterations of `swarm` particles gets limit/m of them (at least
//     4), so a small budget buys iterations rather than particles;
//   - the inertia, ω from `omega` to `omega_end` linearly in f (the default
//     keeps it constant: a decreasing ω gained nothing in the sweep);
//   - the chance of a sparse re-spread, above.
// With a count limit the clock is never read for f, so such runs repeat.
//
// Three registered configurations (docs/benchmarks/optimizers.md, "PSO
// defaults"):
//   pso           the tuned default: PsoParams{};
//   pso:paper     the paper's Algorithm 1 with the parameters it gives
//                 (φp 0.1, φg 0.9; ω 0.8, swarm 40), seeds as special
//                 particles with the others' speeds, no local particles, no
//                 restart: PsoParams::paper();
//   pso:textbook  the plain global-best PSO of the textbooks (swarm 30,
//                 ω 0.7, φp = φg = 0.9), uniform initialisation, no seed
//                 particle: PsoParams::textbook(), the baseline of every
//                 comparison.
#pragma once

#include "optimizers/registry.hpp"

namespace deconflict {

struct PsoParams {
  int swarm = 20;             // particles
  int min_iterations = 80;    // fewer particles when an evaluation budget allows fewer such iterations; 0 = never
  double omega = 0.9;         // inertia weight at the start of the run
  double omega_end = 0.9;     // ... at the end of its budget, linearly in the share spent
  double phi_p = 0.9;         // weight of the particle's own best
  double phi_g = 1.5;         // weight of the swarm's (or neighbourhood's) best
  double v_init = 0.2;        // initial speeds of uniform particles within ±v_init·(upper − lower)
  double v_clamp = 0.0;       // |v_d| ≤ v_clamp·(upper_d − lower_d); 0 = no clamping
  bool constriction = false;  // Clerc: χ(v + ...) with χ from φ = φp + φg > 4; ω unused
  int ring = 0;               // 0 = global best; k > 0 = ring with k neighbours each side
  bool seeds = true;          // each seed with a vector is a particle
  double seed_v = 0.02;       // initial speeds of a seed particle within ±seed_v·(upper − lower)
  double local = 0.8;         // share of the non-seed particles started around the best seed
  double radius = 0.2;        // largest scale of a local particle, fraction of each bound's width
  double sparse = 1.0;        // chance that a local particle moves only some coordinates, at the budget's end
  int restart = 2;            // iterations without improvement before re-spreading; 0 = never

  static PsoParams paper();
  static PsoParams textbook();
  // The parameters with `defaults` as their default values.
  static std::vector<ParamSpec> specs(const PsoParams& defaults);
  static std::vector<ParamSpec> specs() { return specs(PsoParams{}); }
  static PsoParams from(const ParamValues& values);
};

class Pso final : public Optimizer {
 public:
  // `name` is the registered configuration's (recorded with its improvements).
  Pso(PsoParams params, std::uint64_t seed, std::string name = "pso");
  std::string name() const override { return name_; }
  void run(Run& run, const std::vector<Seed>& seeds) const override;
  const PsoParams& params() const { return params_; }

 private:
  // The swarm size for what is left of the run's evaluation budget.
  std::size_t swarm_size(const Run& run) const;

  PsoParams params_;
  std::uint64_t seed_;
  std::string name_;
  double chi_ = 1.0;  // constriction factor (1 without)
};

// pso, pso:paper and pso:textbook.
std::vector<OptimizerEntry> pso_entries();

}  // namespace deconflict
