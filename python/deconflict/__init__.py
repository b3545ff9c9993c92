"""deconflict from Python: scenarios, the Problem an optimizer sees, solve(),
studies, the parameter catalogue, and optimizers written in Python.

    import deconflict
    sc = deconflict.Scenario.generate("random", uavs=5, seed=1)
    result = deconflict.solve(sc, optimizer="pso", budget={"evaluations": 5000})
    result.solution.save("plan.json")

Bad input raises ValueError (deconflict.InputError) with the CLI's one-line
message. help() of every class and function says its arguments and shows an
example. The compiled part is deconflict._deconflict.
"""

import atexit
import csv
import os
import shutil
import tempfile
from typing import NamedTuple

from ._deconflict import (  # noqa: F401  (the public names)
    Evaluation,
    InputError,
    Problem,
    Run,
    Scenario,
    Solution,
    SolveResult,
    catalog,
    detector_catalog,
    encoding_catalog,
    evaluate,
    family_catalog,
    optimizer_catalog,
    seeder_catalog,
    solve,
)
from . import _deconflict

# A package installed by pip carries the library's modules (the pagmo, Ceres,
# NLopt and MPI adapters, loaded on demand) in its modules/ folder; the build
# tree's and a CMake install's are found where the library looks by itself.
_MODULES = os.path.join(os.path.dirname(__file__), "modules")
if os.path.isdir(_MODULES):
    _deconflict._add_module_dir(_MODULES)

__all__ = [
    "Evaluation", "InputError", "Param", "Problem", "Run", "Scenario", "Solution", "SolveResult",
    "StudyResult", "catalog", "detector_catalog", "encoding_catalog", "evaluate", "family_catalog",
    "generate", "optimizer_catalog", "register_optimizer", "run_study", "seeder_catalog", "solve",
    "timing_column", "unregister_optimizer",
]


def generate(family, count=1, **options):
    """Scenarios 0 .. count-1 of a family, as `deconflict generate` writes them.

    Args:
        family: the family's name (family_catalog()).
        count: how many scenarios.
        **options: the family's options, as Scenario.generate() takes them
            (uavs=5, seed=1, ...).

    Example:
        >>> [sc.name for sc in deconflict.generate("circle", count=2, uavs=4)]
        ['circle-4u-s1-000', 'circle-4u-s1-001']
    """
    return [Scenario.generate(family, index, **options) for index in range(count)]


class Param(NamedTuple):
    """A parameter of an optimizer registered from Python (register_optimizer()).

    Fields: name, default, min and max (its range), doc (what it does) and
    integer (whether its values are whole numbers).

    Example:
        >>> deconflict.Param("steps", 10, 1, 1000, "moves per iteration", integer=True).default
        10
    """
    name: str
    default: float
    min: float
    max: float
    doc: str = ""
    integer: bool = False


_registered = []


def register_optimizer(name, optimizer, params=(), doc=""):
    """Registers an optimizer written in Python under `name`, for solve(),
    chains ("NAME+ceres"), studies and optimizer_catalog().

    Args:
        name: the optimizer's name; it must not be taken.
        optimizer: an ask/tell class or a callable run(run, seeds), below.
        params: its parameters, Param(name, default, min, max, doc, integer)
            or tuples of them, set as solve(params={name: {...}}) sets others'.
        doc: what the optimizer does, for optimizer_catalog() and `list`.

    `optimizer` is either
      - an ask/tell class: constructed for each run as cls(run, seeds); its
        ask() returns a 2-D batch (one vector per row; an empty one ends the
        run) and tell(X, costs) receives their costs (inf for rows past the
        evaluation budget); the adapter evaluates and ends the iteration; or
      - a callable run(run, seeds) that drives the run itself: loop while not
        run.done(), evaluate with run.evaluate(x) / run.evaluate_batch(X),
        call run.end_iteration() after each iteration.
    `run` (a deconflict.Run) has dimension, lower, upper, params, seed and
    the budget's counters; `seeds` are the seeders' vectors (NumPy arrays).
    Draw every random number from run.seed, so that the same seed gives the
    same result, serial or in a study with several jobs.

    Example (an ask/tell class):
        >>> import numpy as np
        >>> class Sample:
        ...     def __init__(self, run, seeds):
        ...         self.run, self.rng = run, np.random.default_rng(run.seed)
        ...     def ask(self):
        ...         rows = int(self.run.params["batch"])
        ...         return self.rng.uniform(self.run.lower, self.run.upper, (rows, self.run.dimension))
        ...     def tell(self, X, costs):
        ...         pass
        >>> deconflict.register_optimizer("sample", Sample, params=[deconflict.Param("batch", 8, 1, 100, integer=True)])
        >>> sc = deconflict.Scenario.generate("random", uavs=4, seed=1)
        >>> deconflict.solve(sc, optimizer="sample", budget={"evaluations": 300}).summary["evaluations"]
        300
        >>> deconflict.unregister_optimizer("sample")
        True
    """
    specs = [tuple(Param(*p)) if not isinstance(p, Param) else tuple(p) for p in params]
    ask_tell = hasattr(optimizer, "ask") and hasattr(optimizer, "tell")
    if not ask_tell and not callable(optimizer):
        raise InputError(f"register_optimizer: '{name}' is neither an ask/tell class nor a callable run(run, seeds)")
    _deconflict._register_optimizer(name, optimizer, ask_tell, specs, doc)
    _registered.append(name)


def unregister_optimizer(name):
    """Removes an optimizer registered at run time; False when there is none.

    Args:
        name: the optimizer's name.

    Example:
        >>> deconflict.unregister_optimizer("no-such-optimizer")
        False
    """
    if name in _registered:
        _registered.remove(name)
    return _deconflict.unregister_optimizer(name)


@atexit.register
def _unregister_all():
    # The registry outlives the interpreter: drop its Python objects first.
    for name in list(_registered):
        unregister_optimizer(name)


class StudyResult(NamedTuple):
    """What run_study() returns: the rows of a study folder's runs.csv and
    traces.csv (pandas data frames where pandas is installed, lists of dicts
    otherwise).

    Fields: runs and traces (the rows), summary (the counts: name, total,
    resumed, ran, complete, jobs, wall_s, runs_s) and folder (the study
    folder, empty when it was a temporary one).

    Example:
        >>> study = {"name": "one", "problems": [{"family": "random", "uavs": 3, "count": 1}],
        ...          "optimizers": ["none"], "budget": {"evaluations": 100}}
        >>> result = deconflict.run_study(study, jobs=1)
        >>> len(result.runs), result.summary["complete"], result.folder
        (1, True, '')
    """
    runs: object
    traces: object
    summary: dict
    folder: str


def _number(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text, text)


def _read_rows(path):
    try:
        import pandas
    except ImportError:
        with open(path, newline="") as f:
            return [{k: _number(v) if v != "" else None for k, v in row.items()} for row in csv.DictReader(f)]
    return pandas.read_csv(path)


def run_study(study, out=None, jobs=0, shard=""):
    """Runs a study as `deconflict study run` does and returns its rows.

    Args:
        study: a study file's path, or a dict in its form (README, "Studies").
        out: the study folder (resumed when it holds runs of this study);
            None: a temporary folder, removed afterwards.
        jobs: runs at once (0: one per core).
        shard: "K/N" runs only the runs of shard K of N, as --shard does.

    Returns:
        a StudyResult. Ctrl-C stops the study (KeyboardInterrupt); the
        finished runs stay in `out`.

    Example:
        >>> study = {"name": "two", "problems": [{"family": "random", "uavs": 4, "count": 2}],
        ...          "optimizers": ["pso", "none"], "budget": {"evaluations": 300}}
        >>> rows = deconflict.run_study(study, out="two", jobs=1)
        >>> len(rows.runs), rows.folder
        (4, 'two')
    """
    folder = out if out is not None else tempfile.mkdtemp(prefix="deconflict-study-")
    try:
        summary = _deconflict._run_study(study, os.fspath(folder), jobs, shard)
        return StudyResult(_read_rows(os.path.join(folder, "runs.csv")),
                           _read_rows(os.path.join(folder, "traces.csv")), summary,
                           os.fspath(folder) if out is not None else "")
    finally:
        if out is None:
            shutil.rmtree(folder, ignore_errors=True)


def timing_column(name):
    """Whether a runs.csv / traces.csv column depends on the machine's speed
    (wall and CPU times): all others repeat for the same study and seeds.

    Args:
        name: the column's name.

    Example:
        >>> deconflict.timing_column("cpu_s"), deconflict.timing_column("cost")
        (True, False)
    """
    return _deconflict._timing_column(name)
