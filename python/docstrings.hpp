// The docstrings help() shows for the compiled part of the Python module:
// each class and function with its arguments and an example, each method
// and property with what it gives. tests/python/test_docstrings.py checks
// that every public name has one and runs the examples as written.
#pragma once

namespace deconflict::python::doc {

// ---- Scenarios and solutions

inline constexpr const char* scenario = R"(A scenario of docs/FORMATS.md: UAVs with routes, time windows and envelopes.

Scenario(source) reads one, or copies a Scenario; Scenario.load(),
Scenario.from_dict() and Scenario.generate() make one by name.

Args:
    source: a scenario file's path (str or os.PathLike), a dict in the
        scenario file's form, or a Scenario.

Example:
    >>> sc = deconflict.Scenario.generate("random", uavs=4, seed=1)
    >>> sc.name, len(sc), sc.uavs[0]
    ('random-4u-s1-000', 4, 'UAV0')
    >>> deconflict.Scenario(sc.to_dict()).to_dict() == sc.to_dict()
    True
)";

inline constexpr const char* scenario_load = R"(Reads a scenario file (docs/FORMATS.md).

Args:
    path: the file's path (str or os.PathLike).
)";

inline constexpr const char* scenario_from_dict = R"(A scenario from a dict in the scenario file's form.

Args:
    data: the dict, as json.load() gives a scenario file.
)";

inline constexpr const char* scenario_generate = R"(Scenario `index` of a generated family, as `deconflict generate` makes it.

Args:
    family: the family's name (family_catalog(): random, circle, crossing, ...).
    index: which scenario of the family (0, 1, ...).
    **kwargs: the family's options as `deconflict generate --set` takes
        them: uavs=5, seed=1, size=..., see family_catalog().
)";

inline constexpr const char* scenario_name = "the scenario's name";
inline constexpr const char* scenario_uavs = "the UAV ids, in order";
inline constexpr const char* scenario_to_dict = "The scenario as a dict in the scenario file's form.";
inline constexpr const char* scenario_save = R"(Writes the scenario file (atomically: all of it or nothing).

Args:
    path: the file's path (str or os.PathLike).
)";

inline constexpr const char* solution = R"(A plan with the exact detector's verdict, as a solution file states it.

solve() returns one in SolveResult.solution, evaluate() and
Problem.to_solution() give one.

Example:
    >>> sc = deconflict.Scenario.generate("random", uavs=4, seed=1)
    >>> plan = deconflict.solve(sc, budget={"evaluations": 500}).solution
    >>> plan.feasible, plan.conflicting_pairs, sorted(plan.breakdown)
    (True, 0, ['collision', 'eta', 'length', 'speed'])
    >>> plan.save("plan.json")
)";

inline constexpr const char* solution_cost = "the cost J, the sum of the breakdown's terms";
inline constexpr const char* solution_breakdown = "the cost's terms: length, speed, eta and collision";
inline constexpr const char* solution_feasible = "whether the plan is conflict-free (its collision term is 0)";
inline constexpr const char* solution_on_time = "whether every UAV arrives at its ETA";
inline constexpr const char* solution_conflicting_pairs = "how many pairs of UAVs are in conflict";
inline constexpr const char* solution_trace =
    "the improvements of the run that found the plan: one dict (wall_s, evaluations, iteration, cost, feasible) "
    "each time its best plan improved";
inline constexpr const char* solution_optimizer = "the optimizer that found the plan (empty for one read back)";
inline constexpr const char* solution_to_dict = "The solution file as a dict.";
inline constexpr const char* solution_save = R"(Writes the solution file (atomically), the file `deconflict solve` writes.

Args:
    path: the file's path (str or os.PathLike).
)";

inline constexpr const char* evaluate = R"(The verdict on a plan for a scenario, as `deconflict evaluate` gives it.

Args:
    scenario: a Scenario, a scenario file's path or a dict in its form.
    solution: a solution file's path or a dict in its form; only its
        trajectories are read, the rest is recomputed.

Returns:
    a Solution: its cost, feasibility and conflicts by the exact detector.

Example:
    >>> sc = deconflict.Scenario.generate("random", uavs=4, seed=1)
    >>> plan = deconflict.solve(sc, budget={"evaluations": 500}).solution
    >>> abs(deconflict.evaluate(sc, plan.to_dict()).cost - plan.cost) < 1e-9
    True
)";

// ---- Problem

inline constexpr const char* evaluation = R"(What Problem.evaluate() gives: cost, feasible and breakdown.

They are numbers for one vector and NumPy arrays (one entry per row) for a
2-D batch.

Example:
    >>> p = deconflict.Problem(deconflict.Scenario.generate("random", uavs=4, seed=1), all_uavs=True)
    >>> lower, upper = p.bounds
    >>> e = p.evaluate((lower + upper) / 2)
    >>> type(e.cost).__name__, sorted(e.breakdown)
    ('float', ['collision', 'eta', 'length', 'speed'])
)";

inline constexpr const char* evaluation_cost = "the cost J of each vector";
inline constexpr const char* evaluation_feasible = "whether each vector's plan is conflict-free";
inline constexpr const char* evaluation_breakdown = "the cost's terms (length, speed, eta, collision) of each vector";

inline constexpr const char* problem = R"(What an optimizer minimises: the vectors of an encoding within box bounds.

The vectors encode the UAVs in conflict and those a seeder moved (every UAV
with all_uavs=True): the problem solve() hands its optimizer.

Args:
    scenario: a Scenario, a scenario file's path or a dict in its form.
    encoding: how a vector encodes a plan (encoding_catalog()).
    seeder: the seeder whose plans are the seeds ("auto": each in turn).
    detector: the conflict detector of the cost (detector_catalog()).
    params: parameters of the encoding, seeder or detector,
        {"NAME": {"KEY": value}} or {"NAME.KEY": value}.
    all_uavs: make every UAV a variable, not only those in conflict.

Example:
    >>> import numpy as np
    >>> p = deconflict.Problem(deconflict.Scenario.generate("random", uavs=4, seed=1))
    >>> lower, upper = p.bounds
    >>> X = np.random.default_rng(1).uniform(lower, upper, (8, p.dimension))
    >>> p.evaluate(X).cost.shape
    (8,)
    >>> p.to_solution(X[0]).conflicting_pairs >= 0
    True
)";

inline constexpr const char* problem_dimension = "the length of a vector";
inline constexpr const char* problem_bounds = "(lower, upper): the box bounds, as NumPy arrays";
inline constexpr const char* problem_variables = "ids of the UAVs the vector encodes";
inline constexpr const char* problem_seeds =
    "the seeders' plans: dicts of origin, x (the vector; None when the encoding cannot hold the plan) and cost";
inline constexpr const char* problem_scenario = "the scenario the problem is of";
inline constexpr const char* problem_evaluate = R"(Evaluates one vector or a 2-D batch.

Args:
    x: one vector, or a 2-D batch of one vector per row, within the bounds
        (values within rounding of a bound are snapped onto it).
    parallel: evaluate a batch's rows on all cores (TBB, with the GIL
        released); the results are the same as serial.

Returns:
    an Evaluation.
)";
inline constexpr const char* problem_to_solution = R"(The plan a vector encodes, with the exact detector's verdict.

Args:
    x: one vector within the bounds.

Returns:
    a Solution.
)";

// ---- solve

inline constexpr const char* solve_result = R"(What solve() returns.

solution is the plan (a Solution), cost and feasible its verdict, trace
its improvements, and summary the run's summary: the dict `deconflict solve
--json` prints (docs/FORMATS.md, "Run summary"). str() of it is the text
`deconflict solve` prints.

Example:
    >>> r = deconflict.solve(deconflict.Scenario.generate("random", uavs=4, seed=1), budget={"evaluations": 500})
    >>> r.summary["evaluations"], r.summary["stop"]["reason"], r.summary["out"]
    (500, 'evaluations', None)
    >>> print(r)  # doctest: +ELLIPSIS
    random-4u-s1-000: 4 UAVs (... variable), conflicting pairs ... -> 0
    ...
)";

inline constexpr const char* solve_result_solution = "the best plan found, a Solution";
inline constexpr const char* solve_result_trace =
    "one dict (wall_s, evaluations, iteration, cost, feasible) each time the best plan improved";
inline constexpr const char* solve_result_summary =
    "the run's summary, the dict `solve --json` prints: scenario, out (None), optimizer, seeder, cost, breakdown, "
    "feasible, on_time, uavs, variables, conflicts_before, conflicts_after, components, seeds, seed_cost, "
    "seed_origin, seeder_note, seed_s, evaluations, iterations, improvements, first_feasible_s, wall_s, stop "
    "(reason, message) and, for a chain, stages";
inline constexpr const char* solve_result_cost = "the plan's cost J";
inline constexpr const char* solve_result_feasible = "whether the plan is conflict-free";

inline constexpr const char* solve = R"(Resolves a scenario's conflicts as `deconflict solve` does.

The seeders' plans first, then the optimizer under the budget; the best plan
found is returned also when the budget, the callback or Ctrl-C ends the run.

Args:
    scenario: a Scenario, a scenario file's path or a dict in its form.
    optimizer: an optimizer's name or a chain such as "pso+ceres"
        (optimizer_catalog()); "auto" is the default pipeline.
    params: parameters by component as --set takes them,
        {"pso": {"swarm": 40}} or {"pso.swarm": 40}.
    budget: a dict of any of evaluations, iterations, time (s) and target
        (a cost), as a study file's budget; None: 100 iterations, at most 10 s.
    seed: the random seed, 0 to 2**53 - 1: the same seed gives the same plan.
    callback: called with a dict (event "improvement" or "iteration",
        iteration, evaluations, wall_s, cost, feasible); returning False or
        raising StopIteration stops the run, any other exception stops it and
        is raised.
    seeder: the seeder ("auto": each in turn, the best plan kept).
    encoding: how the optimizer's vectors encode a plan.
    detector: the conflict detector that guides the search (the result is
        judged by the exact one).
    all_uavs: make every UAV a variable, not only those in conflict.
    parallel: evaluate batches on all cores (the same results).
    decompose: "auto", "on" or "off": resolve a large swarm by parts.

Returns:
    a SolveResult.

Example:
    >>> sc = deconflict.Scenario.generate("random", uavs=5, seed=1)
    >>> r = deconflict.solve(sc, optimizer="pso", budget={"evaluations": 1000}, seed=2)
    >>> r.feasible, r.summary["evaluations"], r.summary["optimizer"]
    (True, 1000, 'pso')
)";

// ---- Optimizers written in Python

inline constexpr const char* run = R"(The run a Python optimizer is handed (register_optimizer()).

It holds the bounds, the parameters, the seed and the budget's accounting,
and is valid only while the optimizer runs.

Example:
    >>> import numpy as np
    >>> def random_search(run, seeds):
    ...     rng = np.random.default_rng(run.seed)
    ...     while not run.done():
    ...         run.evaluate_batch(rng.uniform(run.lower, run.upper, (8, run.dimension)))
    ...         run.end_iteration()
    >>> deconflict.register_optimizer("random-search", random_search)
    >>> sc = deconflict.Scenario.generate("random", uavs=4, seed=1)
    >>> deconflict.solve(sc, optimizer="random-search", budget={"evaluations": 200}).summary["evaluations"]
    200
    >>> deconflict.unregister_optimizer("random-search")
    True
)";

inline constexpr const char* run_dimension = "the length of a vector";
inline constexpr const char* run_lower = "the lower bounds, a NumPy array";
inline constexpr const char* run_upper = "the upper bounds, a NumPy array";
inline constexpr const char* run_params = "the parameters, checked against their specs";
inline constexpr const char* run_seed = "this run's seed: draw every random number from it";
inline constexpr const char* run_evaluate = R"(The cost of one vector, or None once the evaluation budget is spent.

Args:
    x: one vector within the bounds.
)";
inline constexpr const char* run_evaluate_batch = R"(The costs of a 2-D batch; rows past the evaluation budget stay inf.

Args:
    X: one vector per row, within the bounds.
)";
inline constexpr const char* run_end_iteration = "Ends an iteration: the iteration budget and the observer count them.";
inline constexpr const char* run_done = "Whether the budget, the target or a stop ends the run.";
inline constexpr const char* run_evaluations = "the evaluations so far";
inline constexpr const char* run_iterations = "the iterations ended so far";
inline constexpr const char* run_evaluations_left =
    "the evaluations the budget, or a chain stage's share of it, leaves (2**63 - 1 without an evaluation budget)";
inline constexpr const char* run_best_cost = "the best cost so far (inf before the first evaluation)";
inline constexpr const char* run_best_x = "the best vector so far (None before one, or when a seed that holds no vector is the best)";

inline constexpr const char* unregister_optimizer = R"(Removes an optimizer registered at run time.

Args:
    name: the optimizer's name.

Returns:
    False when there is none of that name.
)";

// ---- The catalogue

inline constexpr const char* optimizer_catalog = R"(Every optimizer with its parameters, for a tuner's search space.

The built-in ones, then those of plugins and those registered from Python:
a list of dicts of name, doc and params, each parameter a dict of name,
default, min, max, integer and doc (and choices for a named choice).

Example:
    >>> pso = next(c for c in deconflict.optimizer_catalog() if c["name"] == "pso")
    >>> swarm = next(p for p in pso["params"] if p["name"] == "swarm")
    >>> swarm["integer"]
    True
)";

inline constexpr const char* seeder_catalog = R"(Every seeder with its parameters, as optimizer_catalog() lists them.

Example:
    >>> "vertical" in [c["name"] for c in deconflict.seeder_catalog()]
    True
)";

inline constexpr const char* encoding_catalog = R"(Every encoding with its parameters, as optimizer_catalog() lists them.

Example:
    >>> "waypoint-speed" in [c["name"] for c in deconflict.encoding_catalog()]
    True
)";

inline constexpr const char* detector_catalog = R"(Every conflict detector with its parameters, as optimizer_catalog() lists them.

Example:
    >>> "exact" in [c["name"] for c in deconflict.detector_catalog()]
    True
)";

inline constexpr const char* family_catalog = R"(Every scenario family with its options, as optimizer_catalog() lists them.

Example:
    >>> "random" in [c["name"] for c in deconflict.family_catalog()]
    True
)";

inline constexpr const char* catalog = R"(Every component with its parameters, by kind.

A dict of optimizers, seeders, encodings, detectors and families, each as
the function of that kind (optimizer_catalog(), ...) gives it.

Example:
    >>> sorted(deconflict.catalog())
    ['detectors', 'encodings', 'families', 'optimizers', 'seeders']
)";

inline constexpr const char* input_error = R"(Bad input: a ValueError whose message is the CLI's one line.

Raised for a file, a name, a parameter or a value the library refuses.

Example:
    >>> try:
    ...     deconflict.solve(deconflict.Scenario.generate("random", uavs=3), optimizer="nosuch")
    ... except deconflict.InputError as e:
    ...     print(isinstance(e, ValueError))
    True
)";

}  // namespace deconflict::python::doc
