"""The report's tables within the study, in normalised cost: per
configuration and UAV count the success rate, times to the first feasible
solution and to 90 % of the improvement, the final cost; the best cost at
each checkpoint (the paper's Tables 1-4 layout); ERT to normalised targets;
heat-map tables of parameter sweeps; speeds and speed changes per UAV.
"""
import math
import statistics

import numpy as np

from deconflict_tools.markdown import fmt, fmt_g, fmt_ms, fmt_pct, fmt_sig, plural, table
from deconflict_tools.report import speeds, sweeps
from deconflict_tools.report.normalised import (ECDF_TARGETS, NINETY, best_cost_at, ecdf_auc, ert, first_hit,
                                                percentiles, wall_at)


def header(study):
    """The report's title, what the study holds, and what the tables' terms mean."""
    problems = len({r.problem for r in study.runs})
    lines = [f"# Study report: {study.name}", "",
             f"{len(study.runs)} runs: {problems} problems, {plural(len(study.labels), 'configuration')}, "
             f"UAV counts {', '.join(str(n) for n in study.counts)}. "
             f"Largest run: {study.budget:.0f} evaluations, {study.max_wall:.3f} s.", ""]
    if study.torn:
        lines += [f"A torn last line (a write cut short) was left out of {' and '.join(study.torn)}.", ""]
    if study.orphans:
        lines += [f"Rows of traces.csv that belong to no run of runs.csv (a run stopped before it "
                  f"finished), left out: {study.orphans}.", ""]
    lines += ["Success: the final solution is feasible and on time. Normalised cost: per problem, a "
              "feasible cost mapped to [0, 1] between the best (0) and the worst (1) feasible cost any run "
              "found on it; infeasible or no solution counts as 1. *t90*: time to 90 % of the "
              "normalised improvement (normalised cost <= 0.1). Medians count runs that never got there "
              "as infinitely slow; – means not reached by the median run. Wall times depend on the machine's load; "
              "CPU times (when runs.csv has cpu_s) do not.", ""]
    return lines


class WithinStudy:
    """Builds the section's lines; keeps what the figures draw again: the
    ECDF area per group (auc), the sweeps and their values, the speeds."""

    def __init__(self, study, targets):
        self.study, self.targets = study, targets
        self.lines = []

    def tables(self):
        self.lines += ["## Within the study", ""]
        self.summary()
        self.checkpoint_tables()
        self.ert_table()
        self.sweep_tables()
        self.speed_tables()
        return self.lines

    def summary(self):
        s = self.study
        has_cpu = any(r.cpu_s is not None for r in s.runs)
        rows = []
        self.auc = {}
        for g in s.groups:
            n = len(g.runs)
            ok = sum(r.success for r in g.runs)
            feas = sum(r.feasible for r in g.runs)
            first = percentiles([r.first_feasible_s for r in g.runs], (50,))[0]
            hits = [first_hit(r, NINETY) for r in g.runs]
            t90 = percentiles([h[1] for h in hits], (50,))[0]
            e90 = percentiles([h[0] for h in hits], (50,))[0]
            q1, med, q3 = percentiles([r.cost for r in g.runs])
            gap = percentiles([r.gap for r in g.runs], (50,))[0]
            auc = ecdf_auc(g.runs, ECDF_TARGETS, s.budget)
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
                       f"log10 of the evaluations from 1 to {s.budget:.0f}.", ""]

    def checkpoint_tables(self):
        s = self.study
        self.lines += ["## Time against cost (the paper's Tables 1-4 layout)", "",
                       "Best cost at each checkpoint: median and IQR over the runs; the time is the median wall "
                       "time at which the runs had made that many evaluations (runs that stopped earlier are left "
                       "out of it). *solved*: runs with a solution by then.", ""]
        if s.iteration_checkpoints:
            self.lines += ["(study.json lists iteration checkpoints; traces.csv has no iteration column, so they "
                           "are not tabulated.)", ""]
        xs = np.array(s.checkpoints, dtype=float)
        ts = np.array(s.time_checkpoints, dtype=float)
        for number, n in enumerate(s.counts, start=1):
            rows, trows = [], []
            for g in (g for g in s.groups if g.uavs == n):
                if xs.size:
                    rows += self.evaluation_rows(g, xs)
                if ts.size:
                    trows += self.time_rows(g, ts)
            self.lines += [f"### Table {number}: {n} UAVs", ""]
            if rows:
                self.lines += table(["configuration", "evaluations", "median time (ms)", "median cost", "IQR of cost",
                                     "solved"], rows) + [""]
            if trows:
                self.lines += table(["configuration", "time (ms)", "median cost", "IQR of cost", "solved"],
                                    trows) + [""]

    @staticmethod
    def evaluation_rows(g, xs):
        """The group's rows at evaluation checkpoints xs, with the median wall time there."""
        costs = np.array([best_cost_at(r, xs) for r in g.runs])
        walls = np.array([wall_at(r, xs) for r in g.runs])
        rows = []
        for j, x in enumerate(xs):
            q1, med, q3 = percentiles(costs[:, j])
            reached = walls[:, j][np.isfinite(walls[:, j])]
            w = float(np.median(reached)) if reached.size else math.nan
            rows.append([g.label, fmt_g(x), fmt_ms(w), fmt(med), f"[{fmt(q1)}, {fmt(q3)}]",
                         fmt_pct(int(np.isfinite(costs[:, j]).sum()), len(g.runs))])
        return rows

    @staticmethod
    def time_rows(g, ts):
        """The group's rows at time checkpoints ts."""
        costs = np.array([best_cost_at(r, ts, by_time=True) for r in g.runs])
        rows = []
        for j, t in enumerate(ts):
            q1, med, q3 = percentiles(costs[:, j])
            rows.append([g.label, fmt_ms(t), fmt(med), f"[{fmt(q1)}, {fmt(q3)}]",
                         fmt_pct(int(np.isfinite(costs[:, j]).sum()), len(g.runs))])
        return rows

    def ert_table(self):
        rows = []
        for g in self.study.groups:
            for t in self.targets:
                hits, e, s = ert(g.runs, t)
                rows.append([g.label, g.uavs, t, f"{hits}/{len(g.runs)}", fmt_g(e), fmt_ms(s)])
        self.lines += ["## Expected running time to normalised-cost targets", "",
                       "ERT = (evaluations or seconds over all runs, each counted up to its hit or to its end) / "
                       "hits.", ""]
        self.lines += table(["configuration", "UAVs", "target", "hits", "ERT (evaluations)", "ERT (ms)"], rows) + [""]

    def sweep_tables(self):
        s = self.study
        self.sweeps = sweeps.sweeps_of(s.labels)
        if not self.sweeps:
            return
        final = {}
        success = {}
        for lab in s.labels:
            rs = [r for r in s.runs if r.label == lab]
            final[lab] = percentiles([r.gap for r in rs], (50,))[0]
            success[lab] = sum(r.success for r in rs) / len(rs)
        self.sweep_values = final
        self.lines += ["## Parameter sweeps", "",
                       "Median gap of the final cost to the best any run found on the problem, in %, over "
                       "every run of the configuration (all UAV counts; lower is better; an infeasible run counts "
                       "as infinitely far), success rate in brackets.", ""]
        for name, x, y, rest, configs in self.sweeps:
            for fixed, cells in sweeps.sweep_panels(x, y, rest, configs):
                xv = sorted({p[x] for p in cells.values()}, key=sweeps.sort_key)
                yv = sorted({p[y] for p in cells.values()}, key=sweeps.sort_key)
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

    def speed_tables(self):
        self.speeds, note = speeds.speed_changes(self.study.folder)
        self.lines += ["## Speeds and speed changes per UAV (Fig. 6)", "", note + ".", ""]
        rows = []
        for label, n in speeds.ordered(self.speeds, self.study.labels):
            entry = self.speeds[(label, n)]
            for i in sorted(entry["speeds"]):
                changes = entry["changes"].get(i, [])
                uav_speeds = entry["speeds"][i]
                rows.append([label, n, f"UAV {i + 1}", entry["files"],
                             fmt(statistics.median(uav_speeds)) if uav_speeds else "–",
                             fmt(statistics.median(changes)) if changes else "–"])
        if rows:
            self.lines += table(["configuration", "UAVs", "UAV", "solutions", "median segment speed (m/s)",
                                 "median speed change (m/s)"], rows) + [""]
