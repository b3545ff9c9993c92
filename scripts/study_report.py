#!/usr/bin/python3
"""Tables and figures of a `deconflict study run` folder.

usage: study_report.py DIR [--targets 0.5,0.1,0.01] [--best TABLE|STUDY_DIR] [--no-plots] [--html]

First, the comparison on precision against each problem's best-known cost
(scripts/precision_report.py, scripts/comparison.py): per protocol, the
final relative gap with bootstrap confidence intervals, ERT and ECDFs to
log-spaced targets 1e-1 ... 1e-4, fixed-budget gaps, Friedman's test, mean
ranks, Holm-corrected Wilcoxon tests with effect sizes, a critical-difference
diagram, and per-family and per-UAV-count breakdowns. Then the tables below,
normalised within the study.

Reads DIR/runs.csv and DIR/traces.csv (docs/FORMATS.md), and when present
DIR/study.json (for its name and checkpoints) and DIR/solutions/ (for the
speed changes of Fig. 6), and writes DIR/report.md with its PNG figures (with
--html also DIR/report.html, the same as one page with interactive plots:
scripts/report_html.py), and
DIR/ioh-precision/: the runs for IOHanalyzer in relative precision (raw_y =
the gap to the best known, wall_s an extra attribute, DIM the vector's
dimension, one function per family).

Per optimizer configuration and UAV count the report gives:
  * the success rate: runs whose final solution is feasible and on time;
  * the median and IQR of the best cost at each checkpoint, with the median
    wall time at that point: the paper's Tables 1-4 layout (time against cost),
    one table per UAV count;
  * the median time to the first feasible solution and to 90 % of the
    normalised improvement;
  * the expected running time (ERT) to each normalised-cost target, in
    evaluations and seconds, and the area under the ECDF of runtimes.

Normalised cost (the paper's Eq. 3-4, taken across the whole study): for each
problem, a feasible cost c maps to (c - best) / (worst - best), where best and
worst are the lowest and highest feasible costs any run of any configuration
found on that problem; an infeasible incumbent, or none yet, counts as 1.
"90 % of the improvement" is normalised cost <= 0.1. A target tau is hit at
the first improvement whose normalised cost is <= tau.

ERT to a target = (evaluations, or seconds, summed over every run: up to the
hit for the runs that hit, the whole run for the others) / number of hits.
ECDF of runtimes: the fraction of (run, target) pairs hit within a budget of b
evaluations, over the ECDF targets; its area is taken over log10(b) from 1 to
the study's largest run and scaled to [0, 1] (1 = every target at once).

Checkpoints: study.json's "checkpoints" ("evaluations" and/or "time"); without
them, evaluations 1, 10, 20, 50, 100, ... up to the largest run. The best cost
at a checkpoint is that of the last improvement at or before it.

Figures: median cost with IQR bands against evaluations and time (Fig. 5),
median wall time against evaluations (Fig. 4), median normalised cost
against evaluations, and against iteration when traces.csv has an
`iteration` column, with the 90 % line (Fig. 7), ECDF of runtimes, heat maps
of two-parameter sweeps (configurations named like pso[phi_g=0.5,phi_p=0.1]),
and, from DIR/solutions/, the speed changes per UAV as box plots (Fig. 6).

Fig. 6 reads DIR/solutions/**/*.json: docs/FORMATS.md solution files with, besides
the standard fields, "problem" and "config" as in runs.csv (the solution
file's "optimizer" is used too). The nominal speeds come from the scenario:
DIR/scenarios/PROBLEM.json, or PROBLEM (or the file's "scenario") read as a
path; without it only the segment speeds are shown.

Bad input (missing file, missing column, bad value, a run listed twice):
one line on stderr, exit status 2, and nothing written.
"""
import argparse
import array
import csv
import glob
import math
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
import report_html  # noqa: E402
from plotlib import InputError  # noqa: E402

PROGRAM = "study_report.py"
RUN_COLUMNS = ["problem", "uavs", "optimizer", "config", "seed", "cost", "feasible", "on_time", "evaluations",
               "wall_s", "first_feasible_s"]
TRACE_COLUMNS = ["problem", "optimizer", "config", "seed", "evaluations", "wall_s", "cost", "feasible"]
ECDF_TARGETS = [0.5, 0.3, 0.2, 0.1, 0.05, 0.03, 0.02, 0.01, 0.005, 0.001]
NINETY = 0.1  # normalised cost of 90 % of the improvement
INF = math.inf
SENTINEL = 1e300  # stands for "no solution yet" inside numpy percentiles
GRID = 160  # points of the curves in the figures
MAX_SPEED_FIGURES = 8
MAX_CURVES = 12  # configurations drawn in one plot
MAX_BANDS = 6  # IQR bands drawn up to this many configurations


# ---------------------------------------------------------------- reading --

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
                 "evaluations", "wall_s", "first_feasible_s", "cpu_s", "t_evals", "t_wall", "t_cost", "t_feasible", "t_iteration", "norm",
                 "norm_final", "gap", "hits",
                 # scripts/precision_report.py's
                 "protocol", "family", "p_gap_trace", "p_final", "p_hits_e", "p_hits_t", "p_raw",
                 "p_raw_final")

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


def read_traces(np, folder, runs):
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
    path = os.path.join(folder, "study.json")
    if not os.path.exists(path):
        return {}
    study = plotlib.read_json(path)
    if not isinstance(study, dict):
        raise InputError(f"{path}: not a JSON object")
    return study


def checkpoints_of(study, largest_run):
    cp = study.get("checkpoints") or {}
    if not isinstance(cp, dict):
        raise InputError("study.json: checkpoints: not an object")

    def numbers(name):
        values = cp.get(name, [])
        if not isinstance(values, list):
            values = [values]
        return sorted({plotlib.number(v, f"study.json: checkpoints.{name}") for v in values})

    evals, times = numbers("evaluations"), numbers("time")
    if not evals and not times:
        evals = [1.0]
        decade = 10.0
        while decade < largest_run:
            evals += [m * decade for m in (1, 2, 5) if m * decade < largest_run]
            decade *= 10
        evals.append(float(largest_run))
    return evals, times, bool(cp.get("iterations"))


# ------------------------------------------------------------- analysing --

def normalise(np, runs):
    """Per problem, maps each run's incumbent costs to [0, 1]; sets norm (per
    trace point, non-increasing) and norm_final, and gap: the final cost's
    distance above the problem's best, in % of it (inf when infeasible)."""
    bounds = {}
    for r in runs:
        costs = np.array(r.t_cost, dtype=float)[np.array(r.t_feasible, dtype=bool)] if r.t_cost else np.zeros(0)
        lo, hi = (float(costs.min()), float(costs.max())) if costs.size else (INF, -INF)
        if r.feasible and math.isfinite(r.cost):
            lo, hi = min(lo, r.cost), max(hi, r.cost)
        if lo <= hi:
            old = bounds.get(r.problem, (INF, -INF))
            bounds[r.problem] = (min(old[0], lo), max(old[1], hi))
    for r in runs:
        best, worst = bounds.get(r.problem, (INF, -INF))
        span = worst - best
        if r.t_cost and math.isfinite(best):
            c = np.array(r.t_cost, dtype=float)
            v = np.clip((c - best) / span, 0.0, 1.0) if span > 0 else np.zeros(c.size)
            r.norm = np.minimum.accumulate(np.where(np.array(r.t_feasible, dtype=bool), v, 1.0))
        else:
            r.norm = np.ones(len(r.t_cost))
        r.hits = {}  # hit_evaluations' cache: of this norm
        if r.feasible and math.isfinite(r.cost) and math.isfinite(best):
            r.norm_final = 0.0 if span <= 0 else min(1.0, max(0.0, (r.cost - best) / span))
            r.gap = 100.0 * (r.cost - best) / abs(best) if best != 0 else r.cost - best
        else:
            r.norm_final = 1.0
            r.gap = INF
    return bounds


def first_hit(np, r, target):
    """(evaluations, seconds) of the first improvement with normalised cost
    <= target, or (inf, inf)."""
    if r.norm.size == 0:
        return INF, INF
    k = int(np.searchsorted(-r.norm, -target, side="left"))  # norm is non-increasing
    if k >= r.norm.size:
        return INF, INF
    return r.t_evals[k], r.t_wall[k]


def hit_evaluations(np, r, targets):
    """The evaluations of first_hit for each of `targets` (a tuple), in one
    search per run, kept on the run: the ECDF's tables and figure ask for
    every (run, target) pair."""
    cache = r.hits
    if targets not in cache:
        if r.norm.size == 0:
            cache[targets] = np.full(len(targets), INF)
        else:
            k = np.searchsorted(-r.norm, -np.asarray(targets, dtype=float), side="left")
            evals = np.append(np.asarray(r.t_evals, dtype=float), INF)
            cache[targets] = evals[np.minimum(k, r.norm.size)]
    return cache[targets]


def percentiles(np, values, qs=(25, 50, 75)):
    """Percentiles where inf (no solution yet) ranks last; an inf result stays inf."""
    if len(values) == 0:
        return [math.nan] * len(qs)
    a = np.asarray(values, dtype=float)
    a = np.where(np.isfinite(a), a, SENTINEL)
    out = np.percentile(a, qs)
    return [INF if v >= SENTINEL / 10 else float(v) for v in out]


def best_cost_at(np, r, xs, by_time=False):
    """Incumbent cost at each x (evaluations or seconds): the last improvement
    at or before it; inf before the first."""
    axis = r.t_wall if by_time else r.t_evals
    if not axis:
        return np.full(len(xs), INF)
    running = np.minimum.accumulate(np.array(r.t_cost, dtype=float))
    k = np.searchsorted(np.array(axis, dtype=float), xs, side="right") - 1
    return np.where(k >= 0, running[np.maximum(k, 0)], INF)


def norm_at(np, r, xs, by_iteration=False):
    if r.norm.size == 0:
        return np.ones(len(xs))
    axis = np.maximum.accumulate(np.array(r.t_iteration if by_iteration else r.t_evals, dtype=float))
    k = np.searchsorted(axis, xs, side="right") - 1
    return np.where(k >= 0, r.norm[np.maximum(k, 0)], 1.0)


def wall_at(np, r, xs):
    """Wall time when the run had made x evaluations, interpolated between
    its improvements (and the start and end of the run); NaN past its end."""
    e = np.array([0.0] + r.t_evals + [r.evaluations], dtype=float)
    w = np.array([0.0] + r.t_wall + [r.wall_s], dtype=float)
    e = np.maximum.accumulate(e)
    w = np.maximum.accumulate(w)
    out = np.interp(xs, e, w)
    return np.where(np.asarray(xs) <= e[-1], out, math.nan)


class Group:
    """The runs of one configuration on one UAV count."""

    def __init__(self, label, uavs, runs):
        self.label, self.uavs, self.runs = label, uavs, runs


def groups_of(runs):
    labels, counts, members = [], set(), {}
    for r in runs:
        if r.label not in labels:
            labels.append(r.label)
        counts.add(r.uavs)
        members.setdefault((r.label, r.uavs), []).append(r)
    counts = sorted(counts)
    groups = [Group(lab, n, members[(lab, n)]) for n in counts for lab in labels if (lab, n) in members]
    return labels, counts, groups


def ert(np, runs, target):
    """(hits, ERT in evaluations, ERT in seconds) to a normalised target."""
    hits, evals, secs = 0, 0.0, 0.0
    for r in runs:
        he, hw = first_hit(np, r, target)
        if math.isfinite(he):
            hits += 1
            evals += he
            secs += hw
        else:
            evals += r.evaluations
            secs += r.wall_s
    if hits == 0:
        return 0, INF, INF
    return hits, evals / hits, secs / hits


def ecdf_auc(np, runs, targets, budget):
    """Area under the ECDF of (run, target) hitting evaluations on
    log10(b), b in [1, budget], scaled to [0, 1]."""
    total, area = 0, 0.0
    span = math.log10(budget) if budget > 1 else 0.0
    for r in runs:
        for he in hit_evaluations(np, r, tuple(targets)):
            total += 1
            if he <= budget:
                area += 1.0 if span == 0 else (span - math.log10(max(he, 1.0))) / span
    return area / total if total else math.nan


# ------------------------------------------------------------ formatting --

def fmt(x, digits=3):
    if x is None or not math.isfinite(x):
        return "–"
    return f"{x:.{digits}f}"


def fmt_sig(x, sig=4):
    """x with sig significant digits, no exponent."""
    if x is None or not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    decimals = sig - 1 - math.floor(math.log10(abs(x)))
    return f"{x:.{min(max(decimals, 0), 9)}f}"


def fmt_ms(seconds, sig=4):
    """A time in milliseconds with sig significant digits, no exponent."""
    return fmt_sig(None if seconds is None else 1e3 * seconds, sig)


def fmt_g(x):
    if x is None or not math.isfinite(x):
        return "–"
    if abs(x) >= 1e5 or (x != 0 and abs(x) < 1e-3):
        return f"{x:.3g}"
    return f"{x:.4g}"


def plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def fmt_pct(k, n):
    return f"{100.0 * k / n:.1f} %" if n else "–"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return out


# ------------------------------------------------------------- sweeps --

def parse_config(label):
    """('pso', {'phi_g': '0.5', ...}) from 'pso[phi_g=0.5,phi_p=0.1]', or None."""
    if not label.endswith("]") or "[" not in label:
        return None
    name, _, inner = label[:-1].partition("[")
    params = {}
    for part in inner.split(","):
        k, eq, v = part.partition("=")
        if not eq:
            return None
        params[k.strip()] = v.strip()
    return name.strip(), params


def sort_key(v):
    try:
        return (0, float(v), "")
    except ValueError:
        return (1, 0.0, v)


def sweeps_of(labels):
    """For each optimizer with at least two varying parameters: (name, x, y,
    rest, {label: params}) where x and y are the first two varying parameters
    and rest the others (one heat-map panel per combination of their values)."""
    by_name = {}
    for lab in labels:
        parsed = parse_config(lab)
        if parsed:
            by_name.setdefault(parsed[0], {})[lab] = parsed[1]
    out = []
    for name, configs in by_name.items():
        keys = []
        for params in configs.values():
            keys += [k for k in params if k not in keys]
        varying = [k for k in keys if len({p.get(k) for p in configs.values()}) > 1]
        if len(varying) >= 2:
            out.append((name, varying[0], varying[1], varying[2:], configs))
    return out


# ------------------------------------------------------------ solutions --

def speed_changes(folder, runs):
    """From DIR/solutions/**/*.json (docs/FORMATS.md files), per (configuration,
    UAV count): per UAV index, the segment speeds and, where the scenario is
    found, sqrt(sum_j (u_j - u_{j-1})^2) with u_0 the nominal speed.
    Returns (data, note)."""
    files = sorted(glob.glob(os.path.join(folder, "solutions", "**", "*.json"), recursive=True))
    if not files:
        return {}, ("no `solutions/` folder in the study output: Fig. 6 skipped (expected: "
                    "`solutions/*.json`, docs/FORMATS.md solution files, with `problem` and `config` fields)")
    by_problem_label = {}
    for r in runs:
        by_problem_label.setdefault(r.problem, r)
    scenarios = {}
    data = {}
    missing_scenario = 0
    for path in files:
        sol = plotlib.read_json(path)
        try:
            uavs = sol["uavs"]
            trajectories = [[tuple(float(v) for v in p) for p in u["trajectory"]] for u in uavs]
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{path}: not a solution file (docs/FORMATS.md)")
        problem = str(sol.get("problem", sol.get("scenario", "")))
        optimizer = str(sol.get("optimizer", ""))
        config = str(sol.get("config", ""))
        label = config_label(optimizer, config) if (optimizer or config) else "all"
        scenario = find_scenario(folder, problem, sol, scenarios)
        nominal = {}
        if scenario is not None:
            for u in scenario.get("uavs", []):
                wp = u["waypoints"]
                length = sum(math.dist(a, b) for a, b in zip(wp, wp[1:]))
                nominal[str(u["id"])] = length / (float(u["eta"]) - float(u.get("start_time", 0.0)))
        else:
            missing_scenario += 1
        entry = data.setdefault((label, len(uavs)), {"speeds": {}, "changes": {}, "files": 0})
        entry["files"] += 1
        for i, (u, traj) in enumerate(zip(uavs, trajectories)):
            speeds = [math.dist(a[1:], b[1:]) / (b[0] - a[0]) for a, b in zip(traj, traj[1:]) if b[0] > a[0]]
            entry["speeds"].setdefault(i, []).extend(s for s in speeds if s > 1e-9)
            v0 = nominal.get(str(u.get("id")))
            if v0 is not None:
                prev, change = v0, 0.0
                for s in speeds:
                    change += (s - prev) ** 2
                    prev = s
                entry["changes"].setdefault(i, []).append(math.sqrt(change))
    note = f"{len(files)} solution files"
    if missing_scenario:
        note += (f"; {missing_scenario} without their scenario (looked for `scenarios/PROBLEM.json` in the "
                 "study folder and for PROBLEM as a path), so only their speeds, not their speed changes")
    return data, note


def find_scenario(folder, problem, sol, cache):
    names = [problem, str(sol.get("scenario", ""))]
    candidates = []
    for n in names:
        if not n:
            continue
        candidates += [os.path.join(folder, "scenarios", n + ".json"), os.path.join(folder, "scenarios", n), n]
    for c in candidates:
        if c in cache:
            return cache[c]
        if os.path.isfile(c):
            cache[c] = plotlib.read_json(c)
            return cache[c]
    return None


# --------------------------------------------------------------- report --

class Report:
    def __init__(self, np, folder, study, runs, orphans, torn, targets, plots, best=None):
        self.np, self.folder, self.study, self.runs = np, folder, study, runs
        self.orphans, self.torn, self.targets, self.plots = orphans, torn, targets, plots
        self.labels, self.counts, self.groups = groups_of(runs)
        self.budget = max(max(r.evaluations for r in runs), 1.0)
        self.max_wall = max(max(r.wall_s for r in runs), 1e-6)
        self.checkpoints, self.time_checkpoints, self.iteration_checkpoints = checkpoints_of(study, self.budget)
        self.lines = []
        self.figures = []  # (name, matplotlib figure)
        self.curves = {}  # figure name -> its curves, for the HTML page (scripts/report_html.py)
        self.pending = None  # the curves of the figure being drawn
        self.best_path = best

    def build(self):
        np = self.np
        self.bounds = normalise(np, self.runs)
        self.header()
        import precision_report
        lines, figures = precision_report.Precision(np, self.runs, self.study, self.checkpoints, self.best_path,
                                                    self.plots).build()
        self.lines += lines
        self.figures += figures
        self.lines += ["## Within the study", ""]
        self.summary()
        self.checkpoint_tables()
        self.ert_table()
        self.sweep_tables()
        self.speed_tables()
        if self.plots:
            self.draw_figures()
        return "\n".join(self.lines) + "\n"

    def header(self):
        name = self.study.get("name", os.path.basename(os.path.abspath(self.folder)))
        problems = len({r.problem for r in self.runs})
        self.lines += [f"# Study report: {name}", "",
                       f"{len(self.runs)} runs: {problems} problems, {plural(len(self.labels), 'configuration')}, "
                       f"UAV counts {', '.join(str(n) for n in self.counts)}. "
                       f"Largest run: {self.budget:.0f} evaluations, {self.max_wall:.3f} s.", ""]
        if self.torn:
            self.lines += [f"A torn last line (a write cut short) was left out of {' and '.join(self.torn)}.", ""]
        if self.orphans:
            self.lines += [f"Rows of traces.csv that belong to no run of runs.csv (a run stopped before it "
                           f"finished), left out: {self.orphans}.", ""]
        self.lines += ["Success: the final solution is feasible and on time. Normalised cost: per problem, a "
                       "feasible cost mapped to [0, 1] between the best (0) and the worst (1) feasible cost any run "
                       "found on it; infeasible or no solution counts as 1. *t90*: time to 90 % of the "
                       "normalised improvement (normalised cost <= 0.1). Medians count runs that never got there "
                       "as infinitely slow; – means not reached by the median run. Wall times depend on the machine's load; "
                       "CPU times (when runs.csv has cpu_s) do not.", ""]

    def summary(self):
        np = self.np
        has_cpu = any(r.cpu_s is not None for r in self.runs)
        rows = []
        self.auc = {}
        for g in self.groups:
            n = len(g.runs)
            ok = sum(r.success for r in g.runs)
            feas = sum(r.feasible for r in g.runs)
            first = percentiles(np, [r.first_feasible_s for r in g.runs], (50,))[0]
            hits = [first_hit(np, r, NINETY) for r in g.runs]
            t90 = percentiles(np, [h[1] for h in hits], (50,))[0]
            e90 = percentiles(np, [h[0] for h in hits], (50,))[0]
            q1, med, q3 = percentiles(np, [r.cost for r in g.runs])
            gap = percentiles(np, [r.gap for r in g.runs], (50,))[0]
            auc = ecdf_auc(np, g.runs, ECDF_TARGETS, self.budget)
            self.auc[(g.label, g.uavs)] = auc
            rows.append([g.label, g.uavs, n, fmt_pct(ok, n), fmt_pct(feas, n), fmt_ms(first), fmt_ms(t90),
                         fmt_g(e90), f"{fmt(med)} [{fmt(q1)}, {fmt(q3)}]", fmt_sig(gap), fmt(auc),
                         fmt_ms(statistics.median(r.wall_s for r in g.runs))])
            cpu = [r.cpu_s for r in g.runs if r.cpu_s is not None and math.isfinite(r.cpu_s)]
            if has_cpu:
                rows[-1].append(fmt_ms(statistics.median(cpu)) if cpu else "–")
        self.lines += ["## Summary per configuration and UAV count", ""]
        self.lines += table(["configuration", "UAVs", "runs", "success", "feasible", "first feasible median (ms)",
                             "t90 median (ms)", "evaluations to 90 % median", "final cost median [IQR]",
                             "final gap to best median (%)", "ECDF area", "run wall median (ms)"]
                            + (["run CPU median (ms)"] if has_cpu else []), rows)
        self.lines += ["", f"ECDF area: over the normalised targets {', '.join(str(t) for t in ECDF_TARGETS)} and "
                       f"log10 of the evaluations from 1 to {self.budget:.0f}.", ""]

    def checkpoint_tables(self):
        np = self.np
        self.lines += ["## Time against cost (the paper's Tables 1-4 layout)", "",
                       "Best cost at each checkpoint: median and IQR over the runs; the time is the median wall "
                       "time at which the runs had made that many evaluations (runs that stopped earlier are left "
                       "out of it). *solved*: runs with a solution by then.", ""]
        if self.iteration_checkpoints:
            self.lines += ["(study.json lists iteration checkpoints; traces.csv has no iteration column, so they "
                           "are not tabulated.)", ""]
        xs = np.array(self.checkpoints, dtype=float)
        ts = np.array(self.time_checkpoints, dtype=float)
        for number, n in enumerate(self.counts, start=1):
            rows, trows = [], []
            for g in (g for g in self.groups if g.uavs == n):
                if xs.size:
                    costs = np.array([best_cost_at(np, r, xs) for r in g.runs])
                    walls = np.array([wall_at(np, r, xs) for r in g.runs])
                    for j, x in enumerate(xs):
                        q1, med, q3 = percentiles(np, costs[:, j])
                        reached = walls[:, j][np.isfinite(walls[:, j])]
                        w = float(np.median(reached)) if reached.size else math.nan
                        rows.append([g.label, fmt_g(x), fmt_ms(w), fmt(med), f"[{fmt(q1)}, {fmt(q3)}]",
                                     fmt_pct(int(np.isfinite(costs[:, j]).sum()), len(g.runs))])
                if ts.size:
                    costs = np.array([best_cost_at(np, r, ts, by_time=True) for r in g.runs])
                    for j, t in enumerate(ts):
                        q1, med, q3 = percentiles(np, costs[:, j])
                        trows.append([g.label, fmt_ms(t), fmt(med), f"[{fmt(q1)}, {fmt(q3)}]",
                                      fmt_pct(int(np.isfinite(costs[:, j]).sum()), len(g.runs))])
            self.lines += [f"### Table {number}: {n} UAVs", ""]
            if rows:
                self.lines += table(["configuration", "evaluations", "median time (ms)", "median cost", "IQR of cost",
                                     "solved"], rows) + [""]
            if trows:
                self.lines += table(["configuration", "time (ms)", "median cost", "IQR of cost", "solved"],
                                    trows) + [""]

    def ert_table(self):
        np = self.np
        rows = []
        for g in self.groups:
            for t in self.targets:
                hits, e, s = ert(np, g.runs, t)
                rows.append([g.label, g.uavs, t, f"{hits}/{len(g.runs)}", fmt_g(e), fmt_ms(s)])
        self.lines += ["## Expected running time to normalised-cost targets", "",
                       "ERT = (evaluations or seconds over all runs, each counted up to its hit or to its end) / "
                       "hits.", ""]
        self.lines += table(["configuration", "UAVs", "target", "hits", "ERT (evaluations)", "ERT (ms)"], rows) + [""]

    def sweep_tables(self):
        np = self.np
        self.sweeps = sweeps_of(self.labels)
        if not self.sweeps:
            return
        final = {}
        success = {}
        for lab in self.labels:
            rs = [r for r in self.runs if r.label == lab]
            final[lab] = percentiles(np, [r.gap for r in rs], (50,))[0]
            success[lab] = sum(r.success for r in rs) / len(rs)
        self.sweep_values = final
        self.lines += ["## Parameter sweeps", "",
                       "Median gap of the final cost to the best any run found on the problem, in %, over "
                       "every run of the configuration (all UAV counts; lower is better; an infeasible run counts "
                       "as infinitely far), success rate in brackets.", ""]
        for name, x, y, rest, configs in self.sweeps:
            for fixed, cells in sweep_panels(x, y, rest, configs):
                xv = sorted({p[x] for p in cells.values()}, key=sort_key)
                yv = sorted({p[y] for p in cells.values()}, key=sort_key)
                title = f"### {name}: {y} (rows) × {x} (columns)"
                if fixed:
                    title += ", " + ", ".join(f"{k} = {v}" for k, v in fixed)
                rows = []
                for b in yv:
                    row = [b]
                    for a in xv:
                        lab = next((lb for lb, p in cells.items() if p[x] == a and p[y] == b), None)
                        row.append(f"{fmt_sig(final[lab], 3)} ({100 * success[lab]:.0f} %)" if lab else "")
                    rows.append(row)
                self.lines += [title, ""] + table([f"{y} \\ {x}"] + xv, rows) + [""]

    # ------------------------------------------------------------ figures --

    def draw_figures(self):
        plt = plotlib.pyplot()
        self.plt = plt
        shown = self.curve_labels()
        self.curve_groups = [g for g in self.groups if g.label in shown]
        self.colour = dict(zip(shown, plotlib.colours(len(shown))))
        self.lines += ["## Figures", ""]
        if len(shown) < len(self.labels):
            self.lines += [f"The curves show the {len(shown)} of {len(self.labels)} configurations with the largest "
                           "ECDF area over all UAV counts (the tables hold them all).", ""]
        if len(shown) > MAX_BANDS:
            self.lines += [f"With more than {MAX_BANDS} configurations the IQR bands are left out of the plots "
                           "(the checkpoint tables give the quartiles).", ""]
        self.lines += ["Cost plots fit their y axis to the medians after the first quarter of the x axis: the "
                       "seeds' first, far costlier solutions run off the top.", ""]
        self.add("fig5-cost-vs-evaluations.png", self.fig_cost(by_time=False),
                 "Fig. 5: median best cost against evaluations, IQR shaded")
        self.add("fig5-cost-vs-time.png", self.fig_cost(by_time=True),
                 "Fig. 5: median best cost against wall time, IQR shaded")
        self.add("fig4-time-vs-evaluations.png", self.fig_time(),
                 "Fig. 4: median wall time against evaluations, IQR shaded")
        self.add("fig7-normalised-cost.png", self.fig_normalised(),
                 "Fig. 7: median normalised cost against evaluations; dashed: 90 % of the improvement")
        iterations = [i for r in self.runs for i in r.t_iteration]
        if iterations and all(i is not None for i in iterations):
            self.add("fig7-normalised-vs-iteration.png", self.fig_normalised(by_iteration=True),
                     "Fig. 7: median normalised cost against iteration; dashed: 90 % of the improvement")
        self.add("ecdf-runtimes.png", self.fig_ecdf(), "ECDF of runtimes (evaluations) over the normalised targets")
        for k, (name, x, y, rest, configs) in enumerate(self.sweeps):
            fname = f"heatmap-{plotlib.slug(name)}-{plotlib.slug(x)}-{plotlib.slug(y)}.png"
            self.add(fname, self.fig_heatmap(name, x, y, rest, configs),
                     f"Sweep of {name}: median gap of the final cost to the best (%) over {x} × {y}")
        self.speed_figures()

    def speed_tables(self):
        self.speeds, note = speed_changes(self.folder, self.runs)
        self.lines += ["## Speeds and speed changes per UAV (Fig. 6)", "", note + ".", ""]
        rows = []
        for label, n in self.speed_keys():
            entry = self.speeds[(label, n)]
            for i in sorted(entry["speeds"]):
                changes = entry["changes"].get(i, [])
                speeds = entry["speeds"][i]
                rows.append([label, n, f"UAV {i + 1}", entry["files"],
                             fmt(statistics.median(speeds)) if speeds else "–",
                             fmt(statistics.median(changes)) if changes else "–"])
        if rows:
            self.lines += table(["configuration", "UAVs", "UAV", "solutions", "median segment speed (m/s)",
                                 "median speed change (m/s)"], rows) + [""]

    def speed_keys(self):
        order = {lab: k for k, lab in enumerate(self.labels)}
        return sorted(self.speeds, key=lambda k: (order.get(k[0], len(order)), k[1]))

    def curve_labels(self):
        """Every configuration, or the MAX_CURVES with the largest mean
        ECDF area when there are more (more lines are not readable)."""
        if len(self.labels) <= MAX_CURVES:
            return list(self.labels)
        area = {lab: statistics.mean(a for (l2, _), a in self.auc.items() if l2 == lab) for lab in self.labels}
        best = sorted(self.labels, key=lambda lab: -area[lab])[:MAX_CURVES]
        return [lab for lab in self.labels if lab in best]

    def add(self, name, fig, caption):
        self.figures.append((name, fig))
        if self.pending is not None:
            panels = self.pending.pop("by_count")
            self.pending["panels"] = [{"title": f"{n} UAVs", "series": panels[n]} for n in self.counts if n in panels]
            self.curves[name] = self.pending
            self.pending = None
        self.lines += [f"![{caption}]({name})", "", f"*{caption}.*", ""]

    def legend_width(self):
        """Inches the figure legend needs: about 0.06 in per character at
        font size 8, plus the line sample."""
        return 0.8 + 0.062 * max([len(lab) for lab in self.colour] + [24])

    def panels(self):
        n = len(self.counts)
        cols = 1 if n == 1 else 2
        rows = (n + cols - 1) // cols
        fig, axes = self.plt.subplots(rows, cols, figsize=(6.2 * cols + self.legend_width(), 3.8 * rows),
                                      squeeze=False)
        flat = [ax for row in axes for ax in row]
        for ax in flat[n:]:
            ax.set_visible(False)
        return fig, dict(zip(self.counts, flat))

    def start_curves(self, xlabel, ylabel, xlog, ylog=False, step=False):
        """Records the curves of the figure about to be drawn, for --html."""
        self.pending = {"title": "", "xlabel": xlabel, "ylabel": ylabel, "xlog": xlog, "ylog": ylog, "step": step,
                        "by_count": {}}

    def record(self, uavs, label, xs, y, lo=None, hi=None):
        def values(v):
            return [float(f"{x:.6g}") if math.isfinite(x) else None for x in (float(e) for e in v)]
        self.pending["by_count"].setdefault(uavs, []).append(
            {"label": label, "x": values(xs), "y": values(y), "lo": values(lo) if lo is not None else None,
             "hi": values(hi) if hi is not None else None})

    def finish(self, fig, axes, title, handles_from=None):
        fig.suptitle(title)
        if self.pending is not None:
            self.pending["title"] = title
        ax = handles_from or next(iter(axes.values()))
        handles, labels = [], []
        for a in axes.values():
            for h, lab in zip(*a.get_legend_handles_labels()):
                if lab not in labels:
                    handles.append(h)
                    labels.append(lab)
        fig.legend(handles, labels, loc="center right", fontsize=8, frameon=False)
        # Fixed margins rather than tight_layout, which measures every tick
        # label of every log axis and dominates the time of a large report.
        width, height = fig.get_figwidth(), fig.get_figheight()
        fig.subplots_adjust(left=1.0 / width, right=1 - (self.legend_width() - 0.1) / width, bottom=0.55 / height, top=1 - 0.75 / height,
                            wspace=1.1 / 6.2 * 2, hspace=0.85 / 3.8 * 1.5)
        return fig

    def eval_grid(self):
        return self.np.unique(self.np.concatenate([[1.0], self.np.geomspace(1.0, self.budget, GRID)]))

    def band(self, ax, xs, matrix, colour, label):
        np = self.np
        q = np.where(np.isfinite(matrix), matrix, SENTINEL)
        lo, med, hi = np.percentile(q, (25, 50, 75), axis=0)
        hide = lambda v: np.where(v >= SENTINEL / 10, np.nan, v)  # noqa: E731
        ax.plot(xs, hide(med), color=colour, linewidth=1.6, label=label)
        if len(self.colour) <= MAX_BANDS:
            ax.fill_between(xs, hide(lo), hide(hi), color=colour, alpha=0.18 if len(self.colour) <= 3 else 0.1,
                            linewidth=0)
            return hide(lo), hide(med), hide(hi)
        return hide(med), hide(med), hide(med)

    def fit_to_medians(self, ax, medians):
        """y range of the median curves after the first quarter of the
        (logarithmic) x axis: the seeds' first, often far costlier, solutions
        and the upper quartile of runs still infeasible would otherwise
        squash the part where configurations differ. Earlier values run off
        the top."""
        def tail(curves):
            return [v for m in curves for v in m[len(m) // 4:] if math.isfinite(v)]

        middle = tail(m for _, m, _ in medians)
        if middle:
            # The bands count too, the upper one only up to twice the medians'
            # range (above it, runs still infeasible carry their penalty).
            lo = min(middle + tail(q for q, _, _ in medians))
            top = max(middle)
            hi = max([top] + [v for v in tail(q for _, _, q in medians) if v <= top + (top - min(middle)) * 2])
            pad = 0.08 * (hi - lo) if hi > lo else 0.05 * abs(hi) + 1e-9
            ax.set_ylim(lo - pad, hi + 2 * pad)

    def fig_cost(self, by_time):
        np = self.np
        fig, axes = self.panels()
        if by_time:
            first = min((w for r in self.runs for w in r.t_wall[:1] if w > 0), default=1e-6)
            xs = np.geomspace(max(first, 1e-7), self.max_wall, GRID)
        else:
            xs = self.eval_grid()
        self.start_curves("wall time (s)" if by_time else "evaluations", "best cost", xlog=True)
        medians = {}
        for g in self.curve_groups:
            m = np.array([best_cost_at(np, r, xs, by_time=by_time) for r in g.runs])
            medians.setdefault(g.uavs, []).append(self.band(axes[g.uavs], xs, m, self.colour[g.label], g.label))
            self.record(g.uavs, g.label, xs, medians[g.uavs][-1][1], medians[g.uavs][-1][0], medians[g.uavs][-1][2])
        for n, ax in axes.items():
            self.fit_to_medians(ax, medians.get(n, []))
            ax.set_xscale("log")
            ax.set_xlabel("wall time (s)" if by_time else "evaluations")
            ax.set_ylabel("best cost")
            ax.set_title(f"{n} UAVs")
            ax.grid(alpha=0.3, which="both")
        return self.finish(fig, axes, "Median best cost against " + ("time" if by_time else "evaluations"))

    def fig_time(self):
        np = self.np
        fig, axes = self.panels()
        xs = self.eval_grid()
        self.start_curves("evaluations", "wall time (s)", xlog=False)
        for g in self.curve_groups:
            m = np.array([wall_at(np, r, xs) for r in g.runs])
            enough = np.sum(np.isfinite(m), axis=0) >= max(1, len(g.runs) // 2)
            m = np.where(np.isfinite(m), m, SENTINEL)
            lo, med, hi = self.band(axes[g.uavs], xs[enough], m[:, enough], self.colour[g.label], g.label)
            self.record(g.uavs, g.label, xs[enough], med, lo, hi)
        for n, ax in axes.items():
            ax.set_xlabel("evaluations")
            ax.set_ylabel("wall time (s)")
            ax.set_title(f"{n} UAVs")
            ax.grid(alpha=0.3)
        return self.finish(fig, axes, "Median wall time against evaluations")

    def fig_normalised(self, by_iteration=False):
        np = self.np
        fig, axes = self.panels()
        if by_iteration:
            last = max(max(r.t_iteration, default=0) for r in self.runs)
            xs = np.unique(np.round(np.linspace(0, last, min(GRID, int(last) + 1))))
        else:
            xs = self.eval_grid()
        self.start_curves("iteration" if by_iteration else "evaluations", "median normalised cost",
                          xlog=not by_iteration)
        for g in self.curve_groups:
            m = np.array([norm_at(np, r, xs, by_iteration) for r in g.runs])
            med = np.median(m, axis=0)
            self.record(g.uavs, g.label, xs, med)
            c = self.colour[g.label]
            ax = axes[g.uavs]
            ax.plot(xs, med, color=c, linewidth=1.6, label=g.label)
            reach = np.nonzero(med <= NINETY)[0]
            if reach.size:
                ax.axvline(xs[reach[0]], color=c, linestyle=":", linewidth=1)
        for n, ax in axes.items():
            ax.axhline(NINETY, color="k", linestyle="--", linewidth=0.9, label="90 % of the improvement")
            if not by_iteration:
                ax.set_xscale("log")
            # Linear below 1e-3, logarithmic above: the last percent of the
            # improvement stays visible, and 0 (the best run) can be drawn.
            ax.set_yscale("symlog", linthresh=1e-3, linscale=0.5)
            ax.set_ylim(0, 1.05)
            ax.set_yticks([0, 1e-3, 1e-2, 0.1, 1], ["0", "0.001", "0.01", "0.1", "1"])
            ax.set_xlabel("iteration" if by_iteration else "evaluations")
            ax.set_ylabel("median normalised cost")
            ax.set_title(f"{n} UAVs")
            ax.grid(alpha=0.3, which="both")
        return self.finish(fig, axes, f"Normalised cost against {'iteration' if by_iteration else 'evaluations'} "
                           "(dotted: where the median reaches 0.1)")

    def fig_ecdf(self):
        np = self.np
        fig, axes = self.panels()
        xs = self.eval_grid()
        self.start_curves("evaluations", "fraction of (run, target) pairs", xlog=True, step=True)
        for g in self.curve_groups:
            hits = np.concatenate([hit_evaluations(np, r, tuple(ECDF_TARGETS)) for r in g.runs])
            frac = np.searchsorted(np.sort(hits), xs, side="right") / hits.size
            self.record(g.uavs, g.label, xs, frac)
            axes[g.uavs].step(xs, frac, where="post", color=self.colour[g.label], linewidth=1.6,
                              label=g.label)
        for n, ax in axes.items():
            ax.set_xscale("log")
            ax.set_ylim(0, 1.02)
            ax.set_xlabel("evaluations")
            ax.set_ylabel("fraction of (run, target) pairs")
            ax.set_title(f"{n} UAVs")
            ax.grid(alpha=0.3, which="both")
        return self.finish(fig, axes, "ECDF of runtimes to normalised-cost targets")

    def fig_heatmap(self, name, x, y, rest, configs):
        np = self.np
        panels = sweep_panels(x, y, rest, configs)
        cols = min(4, len(panels))
        rows = (len(panels) + cols - 1) // cols
        fig, axes = self.plt.subplots(rows, cols, figsize=(4.6 * cols + 1.2, 3.9 * rows), squeeze=False,
                                      layout="constrained")
        flat = [ax for row in axes for ax in row]
        for ax in flat[len(panels):]:
            ax.set_visible(False)
        finite = [v for v in self.sweep_values.values() if math.isfinite(v)]
        vmin, vmax = (min(finite), max(finite)) if finite else (0, 1)
        image = None
        for ax, (fixed, cells) in zip(flat, panels):
            xv = sorted({p[x] for p in cells.values()}, key=sort_key)
            yv = sorted({p[y] for p in cells.values()}, key=sort_key)
            grid = np.full((len(yv), len(xv)), math.nan)
            for lab, p in cells.items():
                grid[yv.index(p[y]), xv.index(p[x])] = self.sweep_values[lab]
            image = ax.imshow(grid, origin="lower", cmap="viridis_r", vmin=vmin, vmax=vmax if vmax > vmin else vmin + 1,
                              aspect="auto")
            for i in range(len(yv)):
                for j in range(len(xv)):
                    if math.isfinite(grid[i, j]):
                        level = (grid[i, j] - vmin) / (vmax - vmin) if vmax > vmin else 0
                        ax.text(j, i, fmt_sig(grid[i, j], 3), ha="center", va="center", fontsize=8,
                                color="white" if level > 0.5 else "black")
            ax.set_xticks(range(len(xv)), xv)
            ax.set_yticks(range(len(yv)), yv)
            ax.set_xlabel(x)
            ax.set_ylabel(y)
            if fixed:
                ax.set_title(", ".join(f"{k} = {v}" for k, v in fixed), fontsize=9)
        fig.colorbar(image, ax=flat[:len(panels)], label="median gap to the best (%)", shrink=0.9)
        fig.suptitle(f"{name}: median gap of the final cost to the best found (%, lower is better)")
        return fig

    def speed_figures(self):
        data = self.speeds
        by_label = {}
        for label, n in self.speed_keys():
            by_label.setdefault(label, []).append(n)
        shown = list(by_label)[:MAX_SPEED_FIGURES]
        if len(by_label) > len(shown):
            self.lines += [f"(Fig. 6 for the first {len(shown)} of {len(by_label)} configurations.)", ""]
        for label in shown:
            counts = by_label[label]
            has_changes = any(data[(label, n)]["changes"] for n in counts)
            cols = 2 if has_changes else 1
            fig, axes = self.plt.subplots(len(counts), cols, figsize=(5.5 * cols, 3.0 * len(counts)),
                                          squeeze=False)
            for row, n in enumerate(counts):
                entry = data[(label, n)]
                panels = [("speeds", "segment speed (m/s)")]
                if has_changes:
                    panels.append(("changes", "speed change (m/s)"))
                for col, (what, ylabel) in enumerate(panels):
                    ax = axes[row][col]
                    idx = sorted(entry[what])
                    if idx:
                        ax.boxplot([entry[what][i] for i in idx], labels=[f"UAV {i + 1}" for i in idx],
                                   whis=(0, 100))
                    ax.set_ylabel(ylabel)
                    ax.set_title(f"{n} UAVs", fontsize=9)
                    ax.grid(alpha=0.3, axis="y")
            fig.suptitle(f"{label}: per UAV; boxes 25-75 %, whiskers min-max"
                         + ("; change = sqrt(sum (u_j - u_j-1)^2), u_0 nominal" if has_changes else ""),
                         fontsize=9)
            fig.tight_layout()
            self.add(f"fig6-speeds-{plotlib.slug(label)}.png", fig, f"Fig. 6: speeds per UAV, {label}")


def sweep_panels(x, y, rest, configs):
    """[(fixed values of the other varying parameters, {label: params})]."""
    panels = {}
    for lab, p in configs.items():
        if x in p and y in p:
            fixed = tuple((k, p.get(k, "")) for k in rest)
            panels.setdefault(fixed, {})[lab] = p
    return [(fixed, panels[fixed]) for fixed in sorted(panels, key=lambda f: [sort_key(v) for _, v in f])]


def stage_ioh(folder, runs):
    """Writes the IOH export in relative precision (precision_report.py)
    into a hidden folder beside DIR/ioh-precision, to be moved in by
    commit_ioh()."""
    import precision_report
    import shutil
    variables = {}
    with open(os.path.join(folder, "runs.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row.get("run_id") and row.get("variables", "").strip():
                variables[row["run_id"]] = int(float(row["variables"]))
    staged = os.path.join(folder, ".ioh-precision.tmp")
    shutil.rmtree(staged, ignore_errors=True)
    for name, text in precision_report.ioh_export(runs, variables).items():
        path = os.path.join(staged, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as out:
            out.write(text)
    return staged


def commit_ioh(folder, staged):
    import shutil
    final = os.path.join(folder, "ioh-precision")
    shutil.rmtree(final, ignore_errors=True)
    if os.path.isdir(staged):
        os.replace(staged, final)


def main(argv):
    ap = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--targets", default="0.5,0.1,0.01", help="normalised-cost targets of the ERT table")
    ap.add_argument("--best", help="best-known costs: a table (default: the study's suite's, bench/suite/SUITE-best.json) "
                    "or a study folder whose cheapest feasible run per problem is taken")
    ap.add_argument("--no-plots", action="store_true", help="tables only")
    ap.add_argument("--timing", action="store_true", help="print the time taken on stderr")
    ap.add_argument("--html", action="store_true",
                    help="also write DIR/report.html: the report as one page with interactive plots")
    a = ap.parse_args(argv)
    started = time.monotonic()
    try:
        targets = [plotlib.number(t, "--targets") for t in a.targets.split(",")]
        if not os.path.isdir(a.dir):
            raise InputError(f"{a.dir}: not a folder")
        import numpy as np
        runs, torn_runs = read_runs(a.dir)
        orphans, torn_traces = read_traces(np, a.dir, runs)
        study = read_study_file(a.dir)
        torn = [name for name, t in (("runs.csv", torn_runs), ("traces.csv", torn_traces)) if t]
        if a.html and a.no_plots:
            raise InputError("--html draws the figures: it cannot go with --no-plots")
        if a.html and not os.path.isfile(os.path.join(report_html.DYGRAPHS, "dygraph.min.js")):
            raise InputError(f"--html needs {report_html.DYGRAPHS}/dygraph.min.js (apt-get install libjs-dygraphs)")
        report = Report(np, a.dir, study, list(runs.values()), orphans, torn, targets, not a.no_plots, a.best)
        text = report.build()
    except InputError as e:
        return plotlib.fail(PROGRAM, str(e))
    out = plotlib.StagedOutput(a.dir)
    try:
        for name, fig in report.figures:
            out.save_figure(fig, name)
        out.write_text("report.md", text)
        if a.html:
            images = {}
            for tmp, final in out.staged:
                if final.endswith(".png"):
                    with open(tmp, "rb") as f:
                        images[os.path.basename(final)] = f.read()
            title = report.study.get("name", os.path.basename(os.path.abspath(a.dir)))
            out.write_text("report.html", report_html.page(f"Study report: {title}", text, images, report.curves))
        ioh = stage_ioh(a.dir, report.runs)
        out.commit()
        commit_ioh(a.dir, ioh)
    except OSError as e:
        return plotlib.fail(PROGRAM, f"{a.dir}: cannot write: {e.strerror}")
    finally:
        out.discard()
    print(os.path.join(a.dir, "report.md"))
    if a.html:
        print(os.path.join(a.dir, "report.html"))
    if a.timing:
        print(f"{PROGRAM}: {len(runs)} runs in {time.monotonic() - started:.2f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
