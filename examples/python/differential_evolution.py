"""scipy's differential evolution on deconflict's Problem: each generation is
one batch, evaluated by the library on all cores with the GIL released.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/differential_evolution.py
"""
import numpy as np
from scipy.optimize import differential_evolution

import deconflict

scenario = deconflict.Scenario.generate("random", uavs=5, seed=1)
problem = deconflict.Problem(scenario)  # the problem `solve` hands its optimizer
lower, upper = problem.bounds
seed_x = next(s["x"] for s in problem.seeds if s["x"] is not None)
seed_cost = problem.evaluate(seed_x).cost

# A population of 32 around the best seed's vector (the seed itself among it).
rng = np.random.default_rng(1)
population = np.clip(seed_x + 0.05 * (upper - lower) * rng.standard_normal((32, problem.dimension)), lower, upper)
population[0] = seed_x

evaluations = 0


def cost(X):  # scipy hands a batch as columns
    global evaluations
    evaluations += X.shape[1]
    return problem.evaluate(X.T).cost


result = differential_evolution(cost, bounds=list(zip(lower, upper)), vectorized=True, updating="deferred",
                                init=population, maxiter=60, tol=0, polish=False, seed=1)

solution = problem.to_solution(result.x)
print(f"{problem.dimension} variables ({', '.join(problem.variables)}), {evaluations} evaluations")
print(f"seed cost {seed_cost:.3f} -> differential evolution {result.fun:.3f}, feasible {solution.feasible}")
assert solution.feasible and result.fun < seed_cost
assert abs(solution.cost - result.fun) < 1e-9 * max(1.0, result.fun)
