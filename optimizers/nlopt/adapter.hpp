// NLopt's derivative-free algorithms as anytime optimizers, one registry
// entry each: "nlopt:LN_COBYLA", "nlopt:GN_DIRECT_L", ... (nlopt_algorithms()
// lists them). NLopt minimises over the encoding's bounds; every objective
// call is one run.evaluate(x), so the Run keeps the incumbent, the trace and
// the budget, and the adapter stops NLopt (force_stop) as soon as run.done().
//
// Start point: the incumbent's vector when it has one (the best seed, or the
// previous stage's best in a chain), else the first seed with a vector, else
// a uniform random point from the optimizer's own seeded generator. Local
// (LN_*) algorithms start there; global (GN_*) ones get it as their initial
// x, which CRS2, ISRES and ESCH put into their first population and MLSL
// takes as its first sample, while the DIRECT variants ignore it.
//
// Restarts (restart = 1, the default): when NLopt returns before the budget is
// spent (converged to its tolerances, or gave up), it runs again from
// incumbent + restart_spread·(u − incumbent), u uniform in the bounds (0 =
// the incumbent itself, 1 = a fresh uniform point; NLopt's own best point
// stands in while the incumbent is a seed without a vector), with a fresh
// NLopt random seed — so an anytime run uses its whole budget. The DIRECT
// variants ignore the start point and would repeat the same search, so they
// restart on the box restart point ± restart_spread·width instead (a zoom,
// within the bounds). DIRECT and MLSL keep every point they evaluate, so one
// NLopt run of theirs is capped at 2^20 evaluations and then restarts.
//
// Defaults, from sweeps at 5,000 evaluations on 20 five-UAV random
// scenarios (family random, seed 11, indices 20-39, kept apart from the
// indices 0-19 of the comparison in the report; optimizer seed 1), as the
// mean over COBYLA, BOBYQA, SBPLX, Nelder-Mead, PRAXIS and MLSL of their
// mean cost: xtol_rel 1e-6 and step 0.1 gave 40.07; 1e-3/0.1 40.08;
// 1e-2/0.1 40.04; 1e-3/0.25 40.15; 1e-2/0.25 39.98 (the default). With
// those, restart_spread 0.03 gave 40.00, 0.1 39.98, 0.3 39.97 and 1 (a
// uniform restart) 40.27: uniform points of this problem are nearly always
// infeasible (cost ≥ 1e6). Over seven global methods xtol_rel 1e-2 gave
// 40.19 against 40.55 for 1e-3 (ORIG_DIRECT converges sooner and zooms).
//
// Iterations: NLopt has none, so every dimension + 1 evaluations (the size of
// a simplex, the smallest model any of these methods builds) count as one
// iteration: run.end_iteration() is called from inside the objective, so
// iteration budgets and observers work.
//
// Determinism: NLopt's random generator (used by PRAXIS, CRS2, MLSL, ISRES,
// ESCH and DIRECT_L_RAND) is global state, seeded (nlopt::srand) from this
// optimizer's seed right before each NLopt run, so one seed and an
// evaluation budget give one result. The generator is thread-local in NLopt
// 2.7.1 when built with thread-local storage, which Debian's libnlopt0 2.7.1
// is (src/util/mt19937ar.c declares the state `static THREADLOCAL`; the
// installed libnlopt.so.0 has a TLS segment and nlopt_srand reaches its state
// through __tls_get_addr). So runs in parallel threads — the study runner's —
// do not share it and stay reproducible, provided each run stays on one
// thread: the adapter evaluates serially (never run.evaluate_batch), so it
// never yields to the TBB scheduler in the middle of an NLopt run. With an
// NLopt built without TLS, parallel runs of the randomised algorithms would
// share one generator and not be reproducible.
//
// Cost of the methods themselves: LN_COBYLA and LN_BOBYQA take about 20 µs
// an evaluation at 16 variables, the rest a few µs.
//
// Not offered (InputError naming the reason): GN_ORIG_DIRECT and
// GN_ORIG_DIRECT_L (Gablonsky's original code keeps global state: two runs in
// parallel threads crashed it); GN_DIRECT_NOSCAL and
// GN_DIRECT_L_RAND_NOSCAL (NLopt 2.7.1's optimize.c chooses the unscaled
// variant by comparing with the scaled names, so both run exactly
// GN_DIRECT_L_NOSCAL's search: identical results on all 20 scenarios of the
// report); every LD_*/GD_* algorithm and
// GD_STOGO* (they need gradients); LN_NEWUOA (ignores the bounds);
// LN_NEWUOA_BOUND (it solves every trust-region subproblem with NLopt's MMA,
// about 0.35 ms of CPU an evaluation at 8 variables, a hundred times the cost
// of the evaluation, and NLopt issue #117 reports that inner loop running
// without end, where no budget can reach it since it never calls the
// objective; LN_BOBYQA does the same job better); AUGLAG* and LN_AUGLAG* (they exist to add nonlinear
// constraints, which this problem does not have: without them they only run
// their local optimizer); G_MLSL* (GN_MLSL* with a chosen local optimizer,
// which the `local` parameter gives); GN_AGS (not compiled into the C
// library NLopt::nlopt links, libnlopt.so.0 — only libnlopt_cxx has it — and
// limited to 10 dimensions, fewer than most problems here).
//
// Where it lives: the catalogue (names, parameters, refusals) is in this
// library; the runs, optimizers/nlopt/module.cpp, are the module
// deconflict_nlopt.so, the only code that includes NLopt's headers or links
// libnlopt (optimizers/plugins.hpp), loaded when an nlopt:* optimizer is made.
#pragma once

#include "optimizers/registry.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace deconflict {

struct NloptParams {
  double xtol_rel = 1e-2;        // NLopt's relative x tolerance (ends a run, then a restart)
  double ftol_rel = 1e-9;        // NLopt's relative cost tolerance
  double step = 0.25;            // initial step, fraction of each bound's width
  int population = 0;            // CRS2, ISRES, ESCH, MLSL: population (MLSL: points a round); 0 = NLopt's default
  int local = 0;                 // MLSL: local optimizer, an index into nlopt_local_algorithms()
  bool restart = true;           // run NLopt again while the budget lasts
  double restart_spread = 0.1;   // restarts begin at incumbent + spread·(uniform − incumbent)

  // The parameters that algorithm (e.g. "GN_CRS2_LM") reads.
  static std::vector<ParamSpec> specs(const std::string& algorithm);
  // Values for those specs; parameters the algorithm does not read keep their defaults.
  static NloptParams from(const ParamValues& values);
};

class NloptOptimizer final : public Optimizer {
 public:
  // algorithm is NLopt's name without the prefix ("LN_SBPLX"). InputError for
  // a name that is not offered (saying why, for NLopt's own names) or a
  // parameter out of range.
  NloptOptimizer(const std::string& algorithm, NloptParams params, std::uint64_t seed);
  std::string name() const override;
  void run(Run& run, const std::vector<Seed>& seeds) const override;
  const NloptParams& params() const { return params_; }

 private:
  std::size_t algorithm_;  // row of the adapter's algorithm table
  NloptParams params_;
  std::uint64_t seed_;
};

// The algorithms offered, e.g. "LN_COBYLA" (registered as "nlopt:LN_COBYLA").
std::vector<std::string> nlopt_algorithms();
// InputError saying why `algorithm` (no prefix) is not offered: one of
// NLopt's own names refused above with its reason, one that needs gradients,
// or an unknown name with the list. Returns for an offered algorithm.
void check_nlopt_offered(const std::string& algorithm);
// The local optimizers MLSL may use, in the order of its `local` parameter.
std::vector<std::string> nlopt_local_algorithms();
// One registry entry per offered algorithm.
std::vector<OptimizerEntry> nlopt_entries();
// entries followed by nlopt_entries(): the registry's one-line registration.
std::vector<OptimizerEntry> with_nlopt_entries(std::vector<OptimizerEntry> entries);

}  // namespace deconflict
