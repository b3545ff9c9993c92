"""Optimizers written in Python, registered by name: an ask/tell class and a
callable, solved with and run in a study beside PSO. The library gives them
the same budgets, trace, chains and studies as its own optimizers. The two
parts between the asserts are the snippets of docs/ADDING_AN_OPTIMIZER.md,
"In Python".

    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_optimizer.py
"""
import numpy as np
import deconflict


class LocalSearch:
    """Gaussian steps around the best vector so far, shorter after a batch without gain."""

    def __init__(self, run, seeds):
        self.rng = np.random.default_rng(run.seed)  # every random number from the run's seed
        self.lower, self.upper = run.lower, run.upper
        self.batch, self.step = run.params["batch"], run.params["step"]
        self.best = run.best_x if run.best_x is not None else self.rng.uniform(self.lower, self.upper)
        self.best_cost = run.best_cost  # the best seed's, already evaluated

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
    "local-search", LocalSearch, doc="Gaussian steps around the best so far",
    params=[deconflict.Param("batch", 16, 1, 1000, "vectors per iteration", integer=True),
            deconflict.Param("step", 0.05, 1e-6, 1.0, "initial step, fraction of each bound's width")])

scenario = deconflict.Scenario.generate("random", uavs=5, seed=1)
result = deconflict.solve(scenario, optimizer="local-search", params={"local-search": {"step": 0.1}},
                          budget={"evaluations": 2000})
print(result.cost, result.summary["seed_cost"], result.solution.to_dict()["improved_by"])
assert result.summary["evaluations"] == 2000 and result.feasible
assert result.cost < result.summary["seed_cost"] and result.solution.to_dict()["improved_by"] == "local-search"


def random_search(run, seeds):
    rng = np.random.default_rng(run.seed)
    while not run.done():
        if run.evaluate(rng.uniform(run.lower, run.upper)) is None:
            break
        run.end_iteration()


deconflict.register_optimizer("random-py", random_search, doc="uniform samples in the box")
study = deconflict.run_study({"name": "py", "problems": [{"family": "random", "uavs": 5, "count": 4, "seed": 3}],
                              "optimizers": ["local-search", "local-search[step=0.2]", "random-py+ceres", "pso"],
                              "budget": {"evaluations": 2000}, "repetitions": 2}, jobs=2)
print(study.runs.groupby("config")[["cost", "feasible", "evaluations"]].mean())
runs = study.runs
assert len(runs) == 4 * 4 * 2 and runs["feasible"].all() and (runs["cost"] <= runs["seed_cost"] + 1e-9).all()
assert (runs["evaluations"] <= 2000).all() and (runs[runs["config"] != "random-py+ceres"]["evaluations"] == 2000).all()
