"""Tuning PSO with Optuna's TPE: 20 trials, each the mean cost of 6 solves of
5-UAV scenarios in one process (no CLI start-up per solve). The search space
comes from the parameter catalogue; the first trial is PSO's default, and the
tuned parameters are compared with it on 6 other scenarios too.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/optuna_pso.py
"""
import time

import optuna

import deconflict

TRIALS, BUDGET = 20, {"evaluations": 500}
scenarios = deconflict.generate("random", count=6, uavs=5, seed=7)
held_out = deconflict.generate("random", count=6, uavs=5, seed=8)
pso = next(c for c in deconflict.optimizer_catalog() if c["name"] == "pso")
space = {p["name"]: p for p in pso["params"] if p["name"] in ("omega", "phi_p", "phi_g", "local")}
# The catalogue allows swarms of up to 10^5; at this budget a few dozen is the sensible range.
space["swarm"] = dict(next(p for p in pso["params"] if p["name"] == "swarm"), min=5, max=60)


def mean_cost(params, on=scenarios):
    return sum(deconflict.solve(sc, optimizer="pso", params={"pso": params}, budget=BUDGET).cost
               for sc in on) / len(on)


def objective(trial):
    params = {name: trial.suggest_int(name, int(p["min"]), int(p["max"])) if p["integer"]
              else trial.suggest_float(name, p["min"], p["max"]) for name, p in space.items()}
    return mean_cost(params)


optuna.logging.set_verbosity(optuna.logging.WARNING)
start = time.perf_counter()
study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=1))
default = {name: p["default"] for name, p in space.items()}
study.enqueue_trial(default)
study.optimize(objective, n_trials=TRIALS)
elapsed = time.perf_counter() - start

default_cost = study.trials[0].value
tuned = study.best_params
print(f"{TRIALS} trials x {len(scenarios)} solves in {elapsed:.2f} s")
print(f"default  mean cost {default_cost:.4f}, on other scenarios {mean_cost(default, held_out):.4f}  {default}")
print(f"tuned    mean cost {study.best_value:.4f}, on other scenarios {mean_cost(tuned, held_out):.4f}  "
      + str({k: round(v, 3) if isinstance(v, float) else v for k, v in tuned.items()}))
assert len(study.trials) == TRIALS and study.best_value <= default_cost
