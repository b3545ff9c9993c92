"""An outside library's optimizer as LNS's repair operator: DEAP's CMA-ES
(Debian's python3-deap) registered from Python as "deap:cmaes", then named
by lns.inner, so that lns frees a few UAVs, places them with the planner and
runs DEAP on the freed UAVs alone. Compared with lns's own inner PSO and the
planner alone on a crossing of 20 UAVs under one evaluation budget (the inner
optimizer's evaluations count against it: docs/SUITE.md has the comparison
on the suite's largest cells).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/deap_inner.py
"""
import numpy as np
from deap import base, cma, creator

import deconflict

creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
creator.create("Individual", list, fitness=creator.FitnessMin)


class DeapCmaes:
    """Ask/tell around deap.cma.Strategy, in the unit box of the run's bounds,
    centred on the best start (the incumbent's or the planner's repair).

    DEAP draws from NumPy's global generator; each run keeps a state of its
    own and swaps it in while it draws, so that runs on other threads (lns
    repairs two neighbourhoods at once) never share a stream."""

    def __init__(self, run, seeds):
        self.lower, self.upper = run.lower, run.upper
        self.width = np.where(self.upper > self.lower, self.upper - self.lower, 1.0)
        start = run.best_x if run.best_x is not None else 0.5 * (self.lower + self.upper)
        self.state = np.random.RandomState(run.seed % 2**32).get_state()
        self.strategy = self._drawing(lambda: cma.Strategy(
            centroid=list((start - self.lower) / self.width), sigma=run.params["sigma"]))
        self.population = []

    def _drawing(self, make):
        outside = np.random.get_state()
        np.random.set_state(self.state)
        try:
            return make()
        finally:
            self.state = np.random.get_state()
            np.random.set_state(outside)

    def ask(self):
        self.population = self._drawing(lambda: self.strategy.generate(creator.Individual))
        unit = np.clip(np.array(self.population, dtype=float), 0.0, 1.0)
        return self.lower + unit * self.width

    def tell(self, X, costs):
        for individual, cost in zip(self.population, costs):
            individual.fitness.values = (float(cost),)
        self.strategy.update(self.population)


deconflict.register_optimizer(
    "deap:cmaes", DeapCmaes, doc="DEAP's CMA-ES (Hansen's strategy), in the unit box of the bounds",
    params=[deconflict.Param("sigma", 0.1, 1e-4, 1.0, "initial step, fraction of each bound's width")])

scenario = deconflict.Scenario.generate("crossing", uavs=20, size=20)
budget = {"evaluations": 20000}
costs = {}
for inner in ("planner", "pso", "deap:cmaes"):
    result = deconflict.solve(scenario, optimizer="lns", params={"lns.inner": inner}, budget=budget, seed=1)
    costs[inner] = result.cost
    print(f"lns, inner {inner:11s} cost {result.cost:.4f}  seed {result.summary['seed_cost']:.4f}  "
          f"evaluations {result.summary['evaluations']}")
    assert result.feasible and result.summary["evaluations"] <= budget["evaluations"]
again = deconflict.solve(scenario, optimizer="lns", params={"lns.inner": "deap:cmaes"}, budget=budget, seed=1)
assert again.cost == costs["deap:cmaes"], "the same seed gives the same plan"
assert costs["deap:cmaes"] < again.summary["seed_cost"], "lns with DEAP's repairs lowers the seed's cost"
