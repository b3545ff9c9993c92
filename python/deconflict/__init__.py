"""deconflict from Python: scenarios, the Problem an optimizer sees, solve(),
studies, the parameter catalogue, and optimizers written in Python.

    import deconflict
    sc = deconflict.Scenario.generate("random", uavs=5, seed=1)
    result = deconflict.solve(sc, optimizer="pso", budget={"evaluations": 5000})
    result.solution.save("plan.json")

Bad input raises ValueError (deconflict.InputError) with the CLI's one-line
message. The compiled part is deconflict._deconflict.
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
    "unregister_optimizer",
]


def generate(family, count=1, **options):
    """Scenarios 0 .. count-1 of a family, as `deconflict generate` writes them."""
    return [Scenario.generate(family, index, **options) for index in range(count)]


class Param(NamedTuple):
    """A parameter of an optimizer registered from Python."""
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
    `params`: Param(name, default, min, max, doc, integer) or tuples of them.
    """
    specs = [tuple(Param(*p)) if not isinstance(p, Param) else tuple(p) for p in params]
    ask_tell = hasattr(optimizer, "ask") and hasattr(optimizer, "tell")
    if not ask_tell and not callable(optimizer):
        raise InputError(f"register_optimizer: '{name}' is neither an ask/tell class nor a callable run(run, seeds)")
    _deconflict._register_optimizer(name, optimizer, ask_tell, specs, doc)
    _registered.append(name)


def unregister_optimizer(name):
    """Removes an optimizer registered at run time; False when there is none."""
    if name in _registered:
        _registered.remove(name)
    return _deconflict.unregister_optimizer(name)


@atexit.register
def _unregister_all():
    # The registry outlives the interpreter: drop its Python objects first.
    for name in list(_registered):
        unregister_optimizer(name)


class StudyResult(NamedTuple):
    """The rows of a study folder's runs.csv and traces.csv (pandas data
    frames where pandas is installed, lists of dicts otherwise)."""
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
    """Runs a study (a path to a study file, or a dict in its form) as
    `deconflict study run` does and returns its rows. `out`: the study
    folder (resumed when it holds runs of this study); without one, a
    temporary folder removed afterwards. `jobs`: runs at once (0: one per
    core). Ctrl-C stops it (KeyboardInterrupt); finished runs stay in `out`."""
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
    (wall and CPU times): all others repeat for the same study and seeds."""
    return _deconflict._timing_column(name)
