"""The Python module against the library it wraps: the same messages as the
CLI, the same costs as solve(), budgets kept, callbacks and Ctrl-C that stop
a run, and Python optimizers that run like C++ ones (also in studies with
several jobs). Run by ctest with PYTHONPATH=build/python."""
import json
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest

import deconflict

CLI = os.path.join(os.environ.get("PYTHONPATH", "build/python").split(os.pathsep)[0], "..", "apps", "deconflict")


def five():
    return deconflict.Scenario.generate("random", uavs=5, seed=1)


def cli_error(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert r.returncode == 2
    return r.stderr.strip()


def test_scenarios_round_trip_through_dicts_and_files(tmp_path):
    sc = five()
    assert len(sc) == 5 and sc.uavs == [u["id"] for u in sc.to_dict()["uavs"]]
    again = deconflict.Scenario(sc.to_dict())
    assert again.to_dict() == sc.to_dict()
    sc.save(tmp_path / "s.json")
    assert deconflict.Scenario.load(tmp_path / "s.json").to_dict() == sc.to_dict()
    assert deconflict.Scenario(str(tmp_path / "s.json")).name == sc.name
    batch = deconflict.generate("circle", count=2, uavs=4)
    assert [len(s) for s in batch] == [4, 4] and batch[0].name != batch[1].name


def test_bad_input_is_a_value_error_with_the_cli_message(tmp_path):
    bad = five().to_dict()
    bad["uavs"][0]["speed_min"] = -1
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(ValueError) as e:
        deconflict.Scenario.load(path)
    assert str(e.value) in cli_error("detect", str(path))
    assert isinstance(e.value, deconflict.InputError)
    with pytest.raises(ValueError) as e:
        deconflict.solve(five(), params={"pso.nope": 1})
    good = tmp_path / "good.json"
    five().save(good)
    assert str(e.value) in cli_error("solve", str(good), "--set", "pso.nope=1", "--out", str(tmp_path / "o.json"))
    with pytest.raises(ValueError):
        deconflict.solve(five(), optimizer="nosuch")
    with pytest.raises(ValueError):
        deconflict.solve(five(), budget={"evaluation": 10})
    with pytest.raises(ValueError):
        deconflict.Scenario.generate("random", uavs=0)
    with pytest.raises(ValueError):
        deconflict.Scenario({"uavs": float("nan")})


def test_problem_evaluates_vectors_and_batches_as_solve_does():
    p = deconflict.Problem(five())
    lower, upper = p.bounds
    assert p.dimension == len(lower) == len(upper) > 0 and set(p.variables) <= set(five().uavs)
    seeds = [s for s in p.seeds if s["x"] is not None]
    assert seeds
    one = p.evaluate(seeds[0]["x"])
    assert one.cost == pytest.approx(seeds[0]["cost"], rel=1e-12) and one.feasible
    assert one.cost == pytest.approx(sum(one.breakdown.values()), rel=1e-12)
    rng = np.random.default_rng(3)
    X = rng.uniform(lower, upper, (64, p.dimension))
    X[5] = seeds[0]["x"]
    batch = p.evaluate(X)
    serial = p.evaluate(X, parallel=False)
    assert batch.cost.shape == (64,) and batch.feasible.dtype == bool
    assert np.array_equal(batch.cost, serial.cost)
    assert [p.evaluate(x).cost for x in X[:4]] == list(batch.cost[:4])
    assert batch.feasible[5] and np.allclose(sum(batch.breakdown.values()), batch.cost, rtol=1e-12)
    solution = p.to_solution(seeds[0]["x"])
    assert solution.feasible and solution.cost == pytest.approx(one.cost, rel=1e-9)
    with pytest.raises(ValueError, match="outside the bounds"):
        p.evaluate(upper + 1.0)
    with pytest.raises(ValueError, match="components"):
        p.evaluate(np.zeros((2, p.dimension + 1)))
    with pytest.raises(ValueError):
        deconflict.Problem(five(), encoding="nosuch")


def test_solve_keeps_its_budget_and_repeats_itself(tmp_path):
    r = deconflict.solve(five(), optimizer="pso", budget={"evaluations": 1500}, seed=4)
    assert r.feasible and r.summary["evaluations"] == 1500
    assert r.cost <= r.summary["seed_cost"] and r.trace[-1]["cost"] == pytest.approx(r.cost, rel=1e-9)
    assert deconflict.solve(five(), optimizer="pso", budget={"evaluations": 1500}, seed=4).cost == r.cost
    r.solution.save(tmp_path / "sol.json")
    checked = deconflict.evaluate(five(), tmp_path / "sol.json")
    assert checked.cost == pytest.approx(r.cost, rel=1e-12) and checked.feasible
    assert deconflict.evaluate(five(), r.solution.to_dict()).cost == pytest.approx(r.cost, rel=1e-12)
    assert deconflict.solve(five()).summary["iterations"] == 100  # the CLI's default budget
    pagmo = deconflict.solve(five(), optimizer="pagmo:sade", budget={"evaluations": 600})  # the module loaded on demand
    assert pagmo.feasible and pagmo.summary["evaluations"] == 600


# What depends on the clock in a summary (docs/FORMATS.md, "Run summary").
CLOCK_FIELDS = {"wall_s", "seed_s", "first_feasible_s"}


def shape(value):
    """The keys of every object in value, nested, with the values left out."""
    if isinstance(value, dict):
        return {k: shape(v) for k, v in value.items()}
    if isinstance(value, list):
        return [shape(v) for v in value]
    return None


def without(value, keys):
    if isinstance(value, dict):
        return {k: without(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [without(v, keys) for v in value]
    return value


def test_the_summary_is_the_one_solve_json_prints(tmp_path):
    scenario, out = tmp_path / "five.json", tmp_path / "five.sol.json"
    five().save(scenario)
    budget = ["--evaluations", "1500", "--seed", "3", "--out", str(out)]
    printed = subprocess.run([CLI, "solve", str(scenario), *budget, "--json"], capture_output=True, text=True, check=True)
    cli = json.loads(printed.stdout)
    result = deconflict.solve(scenario, budget={"evaluations": 1500}, seed=3)
    py = result.summary
    assert shape(py) == shape(cli)
    assert "stages" in py and py["stop"]["reason"] == "evaluations"  # auto is a chain: its stages are compared too
    assert cli["out"] == str(out) and py["out"] is None
    assert without(py, CLOCK_FIELDS | {"out"}) == without(cli, CLOCK_FIELDS | {"out"})

    # print(result) is the text `solve` prints, but for where it wrote the plan.
    text = subprocess.run([CLI, "solve", str(scenario), *budget], capture_output=True, text=True, check=True).stdout
    times = re.compile(r"\d+\.\d+ m?s\b")
    assert times.sub("T", str(result)) == times.sub("T", text.replace(f"  wrote {out}\n", ""))


def test_a_callback_sees_the_run_and_can_stop_it():
    seen = []
    full = deconflict.solve(five(), budget={"iterations": 50}, callback=seen.append)
    assert {e["event"] for e in seen} == {"improvement", "iteration"}
    assert sum(e["event"] == "iteration" for e in seen) == 50 == full.summary["iterations"]
    stopped = deconflict.solve(five(), budget={"iterations": 50}, callback=lambda e: e["iteration"] < 5)
    assert stopped.summary["iterations"] == 5

    def stop_iteration(e):
        if e["event"] == "iteration" and e["iteration"] == 3:
            raise StopIteration

    assert deconflict.solve(five(), budget={"iterations": 50}, callback=stop_iteration).summary["iterations"] == 3

    def broken(e):
        raise RuntimeError("broken callback")

    with pytest.raises(RuntimeError, match="broken callback"):
        deconflict.solve(five(), budget={"iterations": 50}, callback=broken)


def test_ctrl_c_stops_a_solve_and_a_study():
    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    try:
        for run in (lambda: deconflict.solve(five(), budget={"time": 30}),
                    lambda: deconflict.run_study({"name": "long", "optimizers": ["pso"], "budget": {"time": 30},
                                                  "problems": [{"family": "random", "uavs": 5, "count": 4}]},
                                                 jobs=1)):
            start = time.perf_counter()
            signal.setitimer(signal.ITIMER_REAL, 0.2)
            with pytest.raises(KeyboardInterrupt):
                run()
            assert time.perf_counter() - start < 5
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_the_catalogue_is_data_a_tuner_can_read():
    pso = next(c for c in deconflict.optimizer_catalog() if c["name"] == "pso")
    swarm = next(p for p in pso["params"] if p["name"] == "swarm")
    assert swarm["integer"] and swarm["min"] <= swarm["default"] <= swarm["max"] and isinstance(swarm["default"], int)
    kinds = deconflict.catalog()
    assert {"auto", "priority"} <= {c["name"] for c in kinds["seeders"]}
    assert {"exact", "sampled"} <= {c["name"] for c in kinds["detectors"]}
    assert "waypoint-speed" in {c["name"] for c in kinds["encodings"]}
    assert "random" in {c["name"] for c in kinds["families"]}
    lns = next(c for c in deconflict.optimizer_catalog() if c["name"] == "lns")
    inner = next(p for p in lns["params"] if p["name"] == "inner")
    assert inner["choices"][inner["default"]] == "pso" and "planner" in inner["choices"]


def test_a_named_choice_is_given_by_name():
    by_name = deconflict.solve(five(), optimizer="lns", params={"lns.inner": "planner"}, budget={"evaluations": 2000})
    by_index = deconflict.solve(five(), optimizer="lns", params={"lns": {"inner": 1}}, budget={"evaluations": 2000})
    assert by_name.cost == by_index.cost
    with pytest.raises(ValueError, match="pso, planner"):
        deconflict.solve(five(), optimizer="lns", params={"lns.inner": "nosuch"})
    with pytest.raises(ValueError):
        deconflict.solve(five(), params={"pso.swarm": "many"})


class Steps:
    """Ask/tell: Gaussian steps around the incumbent, shorter after a batch without gain."""

    def __init__(self, run, seeds):
        self.rng = np.random.default_rng(run.seed)
        self.run, self.best, self.cost = run, run.best_x, run.best_cost
        self.step = run.params["step"]

    def ask(self):
        width = self.run.upper - self.run.lower
        X = self.best + self.step * width * self.rng.standard_normal((8, self.best.size))
        return np.clip(X, self.run.lower, self.run.upper)

    def tell(self, X, costs):
        k = int(np.argmin(costs))
        if costs[k] < self.cost:
            self.best, self.cost = X[k], costs[k]
        else:
            self.step *= 0.7


def random_search(run, seeds):
    rng = np.random.default_rng(run.seed)
    while not run.done():
        if run.evaluate(rng.uniform(run.lower, run.upper)) is None:
            break
        run.end_iteration()


@pytest.fixture
def registered():
    deconflict.register_optimizer("py-steps", Steps, params=[("step", 0.05, 1e-6, 1.0, "step")])
    deconflict.register_optimizer("py-random", random_search)
    yield
    assert deconflict.unregister_optimizer("py-steps") and deconflict.unregister_optimizer("py-random")


def test_a_python_optimizer_runs_like_a_cpp_one(registered):
    assert {"py-steps", "py-random"} <= {c["name"] for c in deconflict.optimizer_catalog()}
    for name in ("py-steps", "py-random"):
        r = deconflict.solve(five(), optimizer=name, budget={"evaluations": 800}, seed=2)
        assert r.summary["evaluations"] == 800 and r.feasible and r.cost <= r.summary["seed_cost"]
        assert deconflict.solve(five(), optimizer=name, budget={"evaluations": 800}, seed=2).cost == r.cost
    steps = deconflict.solve(five(), optimizer="py-steps", budget={"evaluations": 800})
    assert steps.cost < steps.summary["seed_cost"] and steps.solution.to_dict()["improved_by"] == "py-steps"
    short = deconflict.solve(five(), optimizer="py-steps", budget={"evaluations": 80}).summary
    assert short["iterations"] == (80 - short["seeds"]) // 8  # whole batches of 8 after the seeds
    chained = deconflict.solve(five(), optimizer="py-steps+ceres", budget={"evaluations": 800})
    assert chained.feasible and chained.summary["evaluations"] <= 800
    with pytest.raises(ValueError):
        deconflict.solve(five(), optimizer="py-steps", params={"py-steps": {"step": 2.0}})
    with pytest.raises(ValueError, match="already registered"):
        deconflict.register_optimizer("py-steps", Steps)


def test_a_python_optimizer_is_lns_s_repair_operator(registered):
    """lns.inner takes an optimizer registered from Python: lns runs it on its
    neighbourhoods (from worker threads, taking the GIL), and a seed still
    fixes the result."""
    sizes = []

    def counting(run, seeds):
        sizes.append(run.dimension)
        random_search(run, seeds)

    deconflict.register_optimizer("py-counting", counting)
    try:
        lns = next(c for c in deconflict.optimizer_catalog() if c["name"] == "lns")
        assert "py-counting" in next(p for p in lns["params"] if p["name"] == "inner")["choices"]
        crossing = deconflict.Scenario.generate("crossing", uavs=12, size=20)
        params = {"lns.inner": "py-counting", "lns.inner_evaluations": 40}
        first = deconflict.solve(crossing, optimizer="lns", params=params, budget={"iterations": 6}, seed=3)
        calls = len(sizes)
        again = deconflict.solve(crossing, optimizer="lns", params=params, budget={"iterations": 6}, seed=3)
        assert calls >= 6 and all(0 < d for d in sizes)
        assert first.feasible and first.summary["iterations"] <= 6 and first.cost <= first.summary["seed_cost"]
        assert again.cost == first.cost
    finally:
        deconflict.unregister_optimizer("py-counting")


def test_errors_inside_a_python_optimizer_reach_the_caller(registered):
    def broken(run, seeds):
        raise ZeroDivisionError("inside the optimizer")

    deconflict.register_optimizer("py-broken", broken)
    try:
        with pytest.raises(ZeroDivisionError, match="inside the optimizer"):
            deconflict.solve(five(), optimizer="py-broken", budget={"evaluations": 100})
    finally:
        deconflict.unregister_optimizer("py-broken")


def test_a_python_optimizer_in_a_study_gives_the_same_rows_serial_or_with_two_jobs(registered, tmp_path):
    study = {"name": "py", "problems": [{"family": "random", "uavs": 5, "count": 3, "seed": 2}],
             "optimizers": ["py-steps", "py-random", "pso"], "budget": {"evaluations": 600}, "repetitions": 2}
    serial = deconflict.run_study(study, jobs=1)
    parallel = deconflict.run_study(study, out=tmp_path / "two", jobs=2)
    assert serial.summary["total"] == 18 and parallel.summary["jobs"] == 2
    keep = [c for c in serial.runs.columns if not deconflict.timing_column(c)]
    a, b = (r.runs.sort_values("run_id")[keep].reset_index(drop=True) for r in (serial, parallel))
    assert a.equals(b)
    assert set(a["optimizer"]) == {"py-steps", "py-random", "pso"} and (a["evaluations"] == 600).all()
    assert len(parallel.traces) > 18 and os.path.exists(tmp_path / "two" / "runs.csv")


def test_study_rows_are_plain_lists_without_pandas(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    rows = deconflict.run_study(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "studies", "smoke.json"))
    assert isinstance(rows.runs, list) and len(rows.runs) == 8 and rows.summary["complete"]
    first = rows.runs[0]
    assert isinstance(first["cost"], float) and isinstance(first["evaluations"], int)
    assert first["feasible"] in (True, False) and {r["config"] for r in rows.runs} == {"pso[swarm=10]", "none"}
