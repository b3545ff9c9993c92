"""An optimizer written in Python, registered by name and run in a study
beside PSO: the library gives it the same budgets, trace, chains and studies
as its own optimizers.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_optimizer.py
"""
import numpy as np

import deconflict


class LocalSearch:
    """Ask/tell: a batch of Gaussian steps around the best vector so far; the
    step shrinks after a batch that brings nothing."""

    def __init__(self, run, seeds):
        self.rng = np.random.default_rng(run.seed)  # every random number from the run's seed
        self.lower, self.upper = run.lower, run.upper
        self.batch, self.step = run.params["batch"], run.params["step"]
        # The seeders' best plan is the incumbent already: start from it.
        self.best = run.best_x if run.best_x is not None else self.rng.uniform(self.lower, self.upper)
        self.best_cost = run.best_cost

    def ask(self):
        noise = self.rng.standard_normal((self.batch, self.best.size))
        return np.clip(self.best + self.step * (self.upper - self.lower) * noise, self.lower, self.upper)

    def tell(self, X, costs):
        k = int(np.argmin(costs))
        if costs[k] < self.best_cost:
            self.best, self.best_cost = X[k], costs[k]
        else:
            self.step *= 0.7


deconflict.register_optimizer(
    "local-search", LocalSearch, doc="Gaussian steps around the best so far (Python)",
    params=[deconflict.Param("batch", 16, 1, 1000, "vectors per iteration", integer=True),
            deconflict.Param("step", 0.05, 1e-6, 1.0, "initial step, fraction of each bound's width")])

study = {
    "name": "python-beside-pso",
    "problems": [{"family": "random", "uavs": 5, "count": 4, "seed": 3}],
    "optimizers": ["local-search", "local-search[step=0.2]", "pso"],
    "budget": {"evaluations": 2000},
    "repetitions": 2,
}
result = deconflict.run_study(study, jobs=2)
runs = result.runs
print(runs.groupby("config")[["cost", "feasible", "evaluations"]].mean())
assert len(runs) == 4 * 3 * 2 and runs["feasible"].all() and (runs["evaluations"] == 2000).all()
assert (runs["cost"] <= runs["seed_cost"] + 1e-9).all()
