"""Tuning PSO with Optuna's TPE where its parameters matter, and asking whether
the gain holds on instances it was not tuned on. The instances are drawn from
cells of the benchmark suite whose plans PSO shapes (circuits through shared
corridors, dense random traffic at 10 and 20 UAVs): the suite's own generator
options, other indices than the suite's three. Tuning sees some instances of
each cell; the tuned parameters and the defaults then solve held-out ones of
the same cells with several seeds, and the paired relative differences give
the gain with a 95 % confidence interval (Student's t) and Wilcoxon's test.
A trial's score is the mean over its instances of cost / Σ route lengths, so
that no instance weighs more for being larger.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/optuna_pso.py                 # a short run (the test suite's)
    PYTHONPATH=build/python /usr/bin/python3 examples/python/optuna_pso.py --trials 40 --tune 3 --held-out 8 --evaluations 4000
"""
import argparse
import math
import time

import numpy as np
import optuna
from scipy import stats

import deconflict

# (family, UAVs, generator options): as deconflict-v1 makes its cells.
CELLS = [("loops", 10, {"size": 15}), ("random", 10, {"size": 5}), ("random", 20, {"size": 10})]
SUITE_INDICES = 3  # indices 0-2 are the suite's instances; these start after them


def instances(first, count):
    out = []
    for family, uavs, options in CELLS:
        for index in range(first, first + count):
            out.append(deconflict.Scenario.generate(family, index, uavs=uavs, seed=2014, **options))
    return out


def route_lengths(scenario):
    return sum(math.dist(a, b) for u in scenario.to_dict()["uavs"] for a, b in zip(u["waypoints"], u["waypoints"][1:]))


def ratio(scenario, params, budget, seed=1):
    result = deconflict.solve(scenario, optimizer="pso", params={"pso": params}, budget=budget, seed=seed)
    return result.cost / route_lengths(scenario)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=6)
    ap.add_argument("--tune", type=int, default=1, help="instances per cell to tune on")
    ap.add_argument("--held-out", type=int, default=2, help="instances per cell to score on")
    ap.add_argument("--seeds", type=int, default=2, help="seeds per held-out instance")
    ap.add_argument("--evaluations", type=int, default=1500)
    a = ap.parse_args()
    budget = {"evaluations": a.evaluations}
    tune = instances(SUITE_INDICES, a.tune)
    held_out = instances(SUITE_INDICES + a.tune, a.held_out)

    pso = next(c for c in deconflict.optimizer_catalog() if c["name"] == "pso")
    space = {p["name"]: p for p in pso["params"] if p["name"] in ("omega", "omega_end", "phi_p", "phi_g", "local")}
    # The catalogue allows swarms of up to 10^5; at these budgets a few dozen is the sensible range.
    space["swarm"] = dict(next(p for p in pso["params"] if p["name"] == "swarm"), min=5, max=60)
    default = {name: p["default"] for name, p in space.items()}

    def objective(trial):
        params = {name: trial.suggest_int(name, int(p["min"]), int(p["max"])) if p["integer"]
                  else trial.suggest_float(name, p["min"], p["max"]) for name, p in space.items()}
        return float(np.mean([ratio(sc, params, budget) for sc in tune]))

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    start = time.perf_counter()
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=1))
    study.enqueue_trial(default)
    study.optimize(objective, n_trials=a.trials)
    tuned = study.best_params
    print(f"{a.trials} trials on {len(tune)} instances in {time.perf_counter() - start:.1f} s; "
          f"cost / bound on them: default {study.trials[0].value:.5f}, tuned {study.best_value:.5f}")
    print("tuned:", {k: round(v, 3) if isinstance(v, float) else v for k, v in tuned.items()})

    # Paired on every held-out instance and seed: (tuned - default) / default.
    diffs = []
    for sc in held_out:
        for seed in range(1, a.seeds + 1):
            d, t = ratio(sc, default, budget, seed), ratio(sc, tuned, budget, seed)
            diffs.append((t - d) / d)
    diffs = np.array(diffs)
    mean = diffs.mean()
    half = stats.t.ppf(0.975, len(diffs) - 1) * diffs.std(ddof=1) / math.sqrt(len(diffs)) if len(diffs) > 1 else math.inf
    nonzero = diffs[diffs != 0]
    p = stats.wilcoxon(nonzero).pvalue if len(nonzero) >= 2 else 1.0
    print(f"held out ({len(held_out)} instances x {a.seeds} seeds): tuned against default {100 * mean:+.3f} % "
          f"[95 % CI {100 * (mean - half):+.3f}, {100 * (mean + half):+.3f}], better on {int((diffs < 0).sum())}, "
          f"worse on {int((diffs > 0).sum())} of {len(diffs)}; Wilcoxon p = {p:.3g}")
    assert len(study.trials) == a.trials and study.best_value <= study.trials[0].value
    assert np.isfinite(diffs).all()


if __name__ == "__main__":
    main()
