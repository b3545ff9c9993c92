// A real-coded, generational genetic algorithm: the kind of optimizer the
// paper's predecessor used (Alejo et al.'s GA), kept as the PSO's baseline.
// Tournament selection; crossover SBX (Deb & Agrawal, each gene crossed
// with probability ½ as in Deb's NSGA-II code) or BLX-α (Eshelman &
// Schaffer); polynomial or Gaussian mutation, per gene, its step scaled to
// that bound's width; the best `elites` kept unchanged (and not evaluated
// again: the cost is deterministic); children clipped into the bounds.
// Every seed with a vector is an individual of the initial population, the
// rest are uniform in the bounds. A generation is evaluated as one batch, so
// evaluation may run in parallel with results identical to a serial run.
// The initial population is iteration 0; each later generation costs
// pop − elites evaluations and is one iteration.
//
// Defaults: crossover 0.8 and mutation 0.05 per gene are those of Alejo et
// al.'s GA; pop 40 (the PSO's swarm), tournament 2, 2 elites, BLX-α with
// α = 0.5 (better than SBX on most runs: the sweep in
// docs/benchmarks/optimizers.md, "GA defaults"), polynomial mutation η_m = 20.
#pragma once

#include "optimizers/registry.hpp"

namespace deconflict {

struct GaParams {
  int pop = 40;            // individuals per generation
  double crossover = 0.8;  // probability that a pair of parents is crossed (else copied)
  double mutation = 0.05;  // probability that a gene of a child is mutated
  int crossover_op = 1;    // 0 = SBX, 1 = BLX-α (the default: docs/benchmarks/optimizers.md)
  double eta_c = 15.0;     // SBX distribution index: larger keeps children nearer their parents
  double alpha = 0.5;      // BLX-α: children drawn from the parents' interval widened by α·|p1 − p2| each side
  int mutation_op = 0;     // 0 = polynomial, 1 = Gaussian
  double eta_m = 20.0;     // polynomial mutation distribution index: larger = smaller steps
  double sigma = 0.1;      // Gaussian mutation standard deviation, fraction of the bound's width
  int tournament = 2;      // individuals drawn (with replacement) per selection; the best is a parent
  int elites = 2;          // best individuals carried unchanged into the next generation

  static std::vector<ParamSpec> specs();
  static GaParams from(const ParamValues& values);
};

class Ga final : public Optimizer {
 public:
  // InputError for parameters out of range or inconsistent (tournament or
  // elites too large for the population).
  Ga(GaParams params, std::uint64_t seed);
  std::string name() const override { return "ga"; }
  void run(Run& run, const std::vector<Seed>& seeds) const override;
  const GaParams& params() const { return params_; }

 private:
  GaParams params_;
  std::uint64_t seed_;
};

OptimizerEntry ga_entry();

}  // namespace deconflict
