"""The result files of a `deconflict study run` folder as the report reads
them (docs/FORMATS.md): runs.csv, one row per run, and traces.csv, one row
per improvement, each checked field by field (bad input is an InputError
naming the file and line); study.json for the study's name and checkpoints.
A last line without its newline (a write cut short by a kill) is left out
and noted, as `study run` drops it when it resumes.

rows() reads any of these files as plain dicts, for the tools that only
pick a few columns.
"""
import array
import csv
import math
import os

import numpy as np

from deconflict_tools import files
from deconflict_tools.files import InputError

RUN_COLUMNS = ["problem", "uavs", "optimizer", "config", "seed", "cost", "feasible", "on_time", "evaluations",
               "wall_s", "first_feasible_s"]
TRACE_COLUMNS = ["problem", "optimizer", "config", "seed", "evaluations", "wall_s", "cost", "feasible"]
INF = math.inf


def rows(path):
    """The rows of a CSV file with a header as dicts (lines starting with #
    are comments)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def parse_bool(text, what):
    t = text.strip().lower()
    if t in ("1", "true", "yes"):
        return True
    if t in ("0", "false", "no"):
        return False
    raise InputError(f"{what}: not a boolean: {text!r}")


def parse_float(text, what, missing=None):
    t = text.strip()
    if t == "" and missing is not None:
        return missing
    try:
        x = float(t)
    except ValueError:
        raise InputError(f"{what}: not a number: {text!r}")
    if math.isnan(x):
        raise InputError(f"{what}: not a number: {text!r}")
    return x


BOOLEANS = {"1": True, "true": True, "yes": True, "0": False, "false": False, "no": False}


class LineSource:
    """The complete lines of a file, read lazily; a last line without its
    newline (a write cut short by a kill) is left out and noted in torn."""

    def __init__(self, path):
        self.file = open(path, newline="")
        self.torn = False

    def __iter__(self):
        with self.file:
            for line in self.file:
                if line.endswith("\n"):
                    yield line
                else:
                    self.torn = True


def open_table(path, columns, optional=()):
    """A CSV reader positioned after the header, the header's column index of
    each name (None for a missing optional one), its width, and the line
    source (whose torn flag is final once the reader is exhausted)."""
    try:
        source = LineSource(path)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    reader = csv.reader(iter(source))
    try:
        header = next(reader, None)
    except (csv.Error, OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: line 1: {e}")
    if header is None:
        raise InputError(f"{path}: empty file (no header)")
    header = [h.strip() for h in header]
    missing = [c for c in columns if c not in header]
    if missing:
        raise InputError(f"{path}: missing column {missing[0]!r}")
    index = [header.index(c) for c in columns] + [header.index(c) if c in header else None for c in optional]
    return reader, index, len(header), source


def table_rows(path, reader, width):
    """(line number, row) of every non-empty row, each checked for width."""
    try:
        for row in reader:
            if not row:
                continue
            if len(row) != width:
                raise InputError(f"{path}: line {reader.line_num}: {len(row)} fields, the header has {width}")
            yield reader.line_num, row
    except (csv.Error, UnicodeDecodeError) as e:
        raise InputError(f"{path}: line {reader.line_num}: {e}")


def read_table(path, columns, optional=()):
    """Rows as (line number, [required values] + [optional values or None])
    and whether a torn last line was dropped."""
    reader, index, width, source = open_table(path, columns, optional)
    rows = [(line, [row[i] if i is not None else None for i in index]) for line, row in table_rows(path, reader, width)]
    return rows, source.torn


class Run:
    """One row of runs.csv with its trace."""
    __slots__ = ("key", "run_id", "problem", "uavs", "optimizer", "config", "label", "seed", "cost", "feasible", "on_time",
                 "evaluations", "wall_s", "first_feasible_s", "cpu_s", "t_evals", "t_wall", "t_cost", "t_feasible", "t_iteration",
                 # the normalised cost within the study (report/normalised.py)
                 "norm", "norm_final", "gap", "hits",
                 # the precision against the best known (report/precision.py)
                 "protocol", "family", "p_gap_trace", "p_final", "p_hits_e", "p_hits_t")

    @property
    def success(self):
        return self.feasible and self.on_time


def config_label(optimizer, config):
    """The name a configuration goes by: its config (the study's label, or
    the optimizer with its swept parameters), else the optimizer."""
    return config or optimizer


def read_runs(folder):
    """Runs by key: run_id when runs.csv has one, else (problem, optimizer,
    config, seed). Returns (runs, whether a torn last line was dropped)."""
    path = os.path.join(folder, "runs.csv")
    rows, torn = read_table(path, RUN_COLUMNS, optional=("run_id", "cpu_s"))
    runs = {}
    seen = set()
    for line, (problem, uavs, optimizer, config, seed, cost, feasible, on_time, evals, wall, first, run_id,
               cpu) in rows:
        where = f"{path}: line {line}"
        r = Run()
        r.run_id = run_id
        name = (problem, optimizer, config, seed)
        if name in seen or (run_id is not None and run_id in runs):
            raise InputError(f"{where}: run {problem} / {config_label(optimizer, config)} / seed {seed} "
                             + (f"(run_id {run_id}) " if run_id is not None else "") + "appears twice")
        seen.add(name)
        r.key = run_id if run_id is not None else name
        r.problem, r.optimizer, r.config, r.seed = problem, optimizer, config, seed
        r.label = config_label(optimizer, config)
        try:
            r.uavs = int(uavs)
        except ValueError:
            raise InputError(f"{where}: uavs: not an integer: {uavs!r}")
        r.cost = parse_float(cost, f"{where}: cost", missing=INF)
        r.feasible = parse_bool(feasible, f"{where}: feasible")
        r.on_time = parse_bool(on_time, f"{where}: on_time")
        r.evaluations = parse_float(evals, f"{where}: evaluations")
        r.wall_s = parse_float(wall, f"{where}: wall_s")
        r.first_feasible_s = parse_float(first, f"{where}: first_feasible_s", missing=INF)
        r.cpu_s = None if cpu is None else parse_float(cpu, f"{where}: cpu_s", missing=math.nan)
        runs[r.key] = r
    if not runs:
        raise InputError(f"{path}: no runs")
    return runs, torn


def read_traces(folder, runs):
    """Attaches each run's improvements, sorted by evaluations. Rows match
    their run by run_id when both files have one. Returns the number of rows
    of runs that runs.csv does not hold (a run killed before it finished)
    and whether a torn last line was dropped. Streams the file into flat
    arrays: a large study has millions of rows."""
    path = os.path.join(folder, "traces.csv")
    reader, index, width, source = open_table(path, TRACE_COLUMNS, optional=("run_id", "iteration"))
    i_problem, i_optimizer, i_config, i_seed, i_evals, i_wall, i_cost, i_feasible, i_id, i_iteration = index
    order = list(runs.values())
    by_id = i_id is not None and any(r.run_id is not None for r in order)
    lookup = {key: k for k, key in enumerate(runs)}
    owner, lines = array.array("l"), array.array("l")
    evals, wall, cost, iteration = (array.array("d") for _ in range(4))
    feasible = bytearray()
    orphans = 0
    for line, row in table_rows(path, reader, width):
        k = lookup.get(row[i_id] if by_id else (row[i_problem], row[i_optimizer], row[i_config], row[i_seed]))
        if k is None:
            orphans += 1
            continue
        where = f"{path}: line {line}"
        try:
            e, w, c = float(row[i_evals]), float(row[i_wall]), float(row[i_cost])
        except ValueError:
            for name, i in (("evaluations", i_evals), ("wall_s", i_wall), ("cost", i_cost)):
                parse_float(row[i], f"{where}: {name}")
            raise
        f = BOOLEANS.get(row[i_feasible].strip().lower())
        if f is None:
            raise InputError(f"{where}: feasible: not a boolean: {row[i_feasible]!r}")
        it = math.nan
        if i_iteration is not None and row[i_iteration].strip():
            it = parse_float(row[i_iteration], f"{where}: iteration")
        owner.append(k)
        lines.append(line)
        evals.append(e)
        wall.append(w)
        cost.append(c)
        feasible.append(f)
        iteration.append(it)
    columns = {"evaluations": evals, "wall_s": wall, "cost": cost}
    arrays = {name: np.frombuffer(a, dtype=float) if len(a) else np.zeros(0) for name, a in columns.items()}
    for name, a in arrays.items():
        bad = np.nonzero(np.isnan(a))[0]
        if bad.size:
            raise InputError(f"{path}: line {lines[int(bad[0])]}: {name}: not a number: 'nan'")
    owners = np.frombuffer(owner, dtype=np.int_) if len(owner) else np.zeros(0, dtype=np.int_)
    sort = np.lexsort((arrays["evaluations"], owners))
    owners = owners[sort]
    e_all, w_all, c_all = (arrays[n][sort] for n in ("evaluations", "wall_s", "cost"))
    f_all = np.frombuffer(bytes(feasible), dtype=np.uint8)[sort].astype(bool) if feasible else np.zeros(0, bool)
    i_all = (np.frombuffer(iteration, dtype=float) if len(iteration) else np.zeros(0))[sort]
    bounds = np.searchsorted(owners, np.arange(len(order) + 1))
    for k, run in enumerate(order):
        a, b = bounds[k], bounds[k + 1]
        run.t_evals = e_all[a:b].tolist()
        run.t_wall = w_all[a:b].tolist()
        run.t_cost = c_all[a:b].tolist()
        run.t_feasible = f_all[a:b].tolist()
        run.t_iteration = [None if math.isnan(x) else x for x in i_all[a:b].tolist()]
    return orphans, source.torn


def read_study_file(folder):
    """DIR/study.json, or {} when there is none."""
    path = os.path.join(folder, "study.json")
    if not os.path.exists(path):
        return {}
    study = files.read_json(path)
    if not isinstance(study, dict):
        raise InputError(f"{path}: not a JSON object")
    return study


def checkpoints_of(study, largest_run):
    """The checkpoints of study.json (evaluations, times, whether iterations
    are asked for); without any, evaluations 1, 10, 20, 50, 100, ... up to
    the largest run."""
    cp = study.get("checkpoints") or {}
    if not isinstance(cp, dict):
        raise InputError("study.json: checkpoints: not an object")

    def numbers(name):
        values = cp.get(name, [])
        if not isinstance(values, list):
            values = [values]
        return sorted({files.number(v, f"study.json: checkpoints.{name}") for v in values})

    evals, times = numbers("evaluations"), numbers("time")
    if not evals and not times:
        evals = [1.0]
        decade = 10.0
        while decade < largest_run:
            evals += [m * decade for m in (1, 2, 5) if m * decade < largest_run]
            decade *= 10
        evals.append(float(largest_run))
    return evals, times, bool(cp.get("iterations"))
