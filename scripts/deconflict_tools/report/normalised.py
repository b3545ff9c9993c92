"""Normalised cost within a study (the paper's Eq. 3-4): per problem, a
feasible cost c maps to (c - best) / (worst - best) between the lowest and
highest feasible cost any run of the study found on it; an infeasible
incumbent, or none yet, counts as 1. Then what the report reads off a run's
trace: when it first reaches a target, its incumbent at an evaluation count
or a time, its wall time at an evaluation count; and percentiles that rank
"no solution yet" (inf) last.
"""
import math

import numpy as np

from deconflict_tools import comparison

ECDF_TARGETS = [0.5, 0.3, 0.2, 0.1, 0.05, 0.03, 0.02, 0.01, 0.005, 0.001]
NINETY = 0.1  # normalised cost of 90 % of the improvement
INF = math.inf
SENTINEL = 1e300  # stands for "no solution yet" inside numpy percentiles


def normalise(runs):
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


def first_hit(r, target):
    """(evaluations, seconds) of the first improvement with normalised cost
    <= target, or (inf, inf)."""
    if r.norm.size == 0:
        return INF, INF
    k = int(np.searchsorted(-r.norm, -target, side="left"))  # norm is non-increasing
    if k >= r.norm.size:
        return INF, INF
    return r.t_evals[k], r.t_wall[k]


def hit_evaluations(r, targets):
    """The evaluations of first_hit for each of `targets` (a tuple), in one
    search per run, kept on the run: the ECDF's tables and figure ask for
    every (run, target) pair."""
    if targets not in r.hits:
        r.hits[targets] = comparison.hits(r.t_evals, r.norm, np.ones(r.norm.size, dtype=bool), targets)
    return r.hits[targets]


def ert(runs, target):
    """(hits, ERT in evaluations, ERT in seconds) to a normalised target."""
    hit = np.array([first_hit(r, target) for r in runs], dtype=float).reshape(len(runs), 2)
    evaluations = comparison.ert(hit[:, :1], [r.evaluations for r in runs])[0]
    seconds = comparison.ert(hit[:, 1:], [r.wall_s for r in runs])[0]
    return int(np.isfinite(hit[:, 0]).sum()), float(evaluations), float(seconds)


def percentiles(values, qs=(25, 50, 75)):
    """Percentiles where inf (no solution yet) ranks last; an inf result stays inf."""
    if len(values) == 0:
        return [math.nan] * len(qs)
    a = np.asarray(values, dtype=float)
    a = np.where(np.isfinite(a), a, SENTINEL)
    out = np.percentile(a, qs)
    return [INF if v >= SENTINEL / 10 else float(v) for v in out]


def best_cost_at(r, xs, by_time=False):
    """Incumbent cost at each x (evaluations or seconds): the last improvement
    at or before it; inf before the first."""
    axis = r.t_wall if by_time else r.t_evals
    if not axis:
        return np.full(len(xs), INF)
    running = np.minimum.accumulate(np.array(r.t_cost, dtype=float))
    k = np.searchsorted(np.array(axis, dtype=float), xs, side="right") - 1
    return np.where(k >= 0, running[np.maximum(k, 0)], INF)


def norm_at(r, xs, by_iteration=False):
    if r.norm.size == 0:
        return np.ones(len(xs))
    axis = np.maximum.accumulate(np.array(r.t_iteration if by_iteration else r.t_evals, dtype=float))
    k = np.searchsorted(axis, xs, side="right") - 1
    return np.where(k >= 0, r.norm[np.maximum(k, 0)], 1.0)


def wall_at(r, xs):
    """Wall time when the run had made x evaluations, interpolated between
    its improvements (and the start and end of the run); NaN past its end."""
    e = np.array([0.0] + r.t_evals + [r.evaluations], dtype=float)
    w = np.array([0.0] + r.t_wall + [r.wall_s], dtype=float)
    e = np.maximum.accumulate(e)
    w = np.maximum.accumulate(w)
    out = np.interp(xs, e, w)
    return np.where(np.asarray(xs) <= e[-1], out, math.nan)


def ecdf_auc(runs, targets, budget):
    """Area under the ECDF of (run, target) hitting evaluations on
    log10(b), b in [1, budget], scaled to [0, 1]."""
    total, area = 0, 0.0
    span = math.log10(budget) if budget > 1 else 0.0
    for r in runs:
        for he in hit_evaluations(r, tuple(targets)):
            total += 1
            if he <= budget:
                area += 1.0 if span == 0 else (span - math.log10(max(he, 1.0))) / span
    return area / total if total else math.nan
