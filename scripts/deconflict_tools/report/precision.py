"""The report's comparison on precision relative to each instance's best
known cost (comparison.py has the statistics and says what each is).

Best known, per problem: the lower of the suite's best-known table
(bench/suite/SUITE-best.json, or --best: a table or the folder of a longer
study) and the cheapest feasible cost any run of this study found. Protocols (a configuration labelled
protocol=search runs without a seed) are reported apart: they answer
different questions.
"""
import math
import os
import re

import numpy as np

from deconflict_tools import best_table, comparison as cmp, plots
from deconflict_tools.markdown import fmt_evals, fmt_gap, table

NAME = re.compile(r"^(?P<family>.+)-(?P<uavs>\d+)u-i\d+$")
MAX_PAIRS = 45  # pairwise tests listed in full up to this many
MAX_ECDF_CURVES = 12


def protocol_of(label):
    return "search" if "protocol=search" in label else "anytime"


def family_of(problem):
    m = NAME.match(problem)
    return m.group("family") if m else "(other)"


class Precision:
    """Builds the section's lines and figures from the report's runs (with
    their traces) and checkpoints; best is then f* by problem."""

    def __init__(self, runs, study, checkpoints, best_path, draw):
        self.runs, self.study, self.draw = runs, study, draw
        self.checkpoints = [c for c in checkpoints if c > 0]
        self.table_best, self.table_path = best_table.read_best(study, best_path)
        self.targets = cmp.targets(7)
        self.lines, self.figures = [], []

    # --- per run --------------------------------------------------------

    def best_known(self):
        best = {}
        for r in self.runs:
            if r.feasible and math.isfinite(r.cost):
                best[r.problem] = min(best.get(r.problem, math.inf), r.cost)
            for c, f in zip(r.t_cost, r.t_feasible):
                if f:
                    best[r.problem] = min(best.get(r.problem, math.inf), c)
        # A study's cost within rounding of the table's is the table's (as
        # `deconflict suite refresh-best` sees it), not an improvement.
        self.from_table, self.beaten = 0, 0
        for p in list(best):
            if p not in self.table_best:
                continue
            if best_table.beats(best[p], self.table_best[p]):
                self.beaten += 1
            else:
                best[p] = self.table_best[p]
                self.from_table += 1
        return best

    def measure(self):
        best = self.best_known()
        for r in self.runs:
            f = best.get(r.problem)
            r.protocol = protocol_of(r.label)
            r.family = family_of(r.problem)
            if f is None:
                r.p_gap_trace, r.p_final = np.zeros(0), math.inf
                r.p_hits_e = np.full(len(self.targets), math.inf)
                r.p_hits_t = r.p_hits_e.copy()
                continue
            g = cmp.gaps(r.t_cost, f) if r.t_cost else np.zeros(0)
            feas = np.array(r.t_feasible, dtype=bool)
            r.p_gap_trace = np.where(feas, g, math.inf) if g.size else g
            r.p_final = float(cmp.gaps([r.cost], f)[0]) if r.feasible and math.isfinite(r.cost) else math.inf
            r.p_hits_e = cmp.hits(r.t_evals, g, feas, self.targets)
            r.p_hits_t = cmp.hits(r.t_wall, g, feas, self.targets)
        return best

    def gap_at(self, r, budget):
        """The incumbent's gap after `budget` evaluations (inf before the
        first feasible one)."""
        k = int(np.searchsorted(np.asarray(r.t_evals, dtype=float), budget, side="right"))
        if k == 0 or r.p_gap_trace.size == 0:  # nothing yet, or no best known (no feasible run at all)
            return math.inf
        return float(np.min(r.p_gap_trace[:k]))

    # --- the section ----------------------------------------------------

    def build(self):
        self.best = best = self.measure()
        lines = self.lines
        lines += ["## Precision against the best known", ""]
        kind = "the cheapest feasible runs of the study" if os.path.isdir(self.table_path or "") else \
            "the best-known table"
        src = (f"{kind} {self.table_path} ({len(self.table_best)} instances)" if self.table_path
               else "no best-known table (the study does not name a suite, or its table is missing)")
        lines += [f"Per problem the best known cost f* is the lower of {src} and the cheapest feasible cost a run of "
                  f"this study found: the table gave it on {self.from_table} of {len(best)} problems"
                  + (f"; this study beat the table on {self.beaten} (`deconflict suite refresh-best` takes them)"
                     if self.beaten else "") + ". "
                  "A run's precision is its relative gap (c − f*)/f*; an infeasible incumbent has none (∞). "
                  "Targets: 7 gaps log-spaced from 1e-1 to 1e-4. A run reaches a target at the first evaluation "
                  "whose incumbent is feasible and within it. ERT: evaluations summed over every run, up to the hit "
                  "or the run's end, per hit. The ECDF counts (run, target) pairs reached within a budget, as "
                  "COCO draws it. Scores for the tests: per problem and configuration, the median final gap of its "
                  "runs (∞ ranks last). Friedman's test over problems, mean ranks (1 = best), Wilcoxon "
                  "signed-rank tests between pairs, Holm-corrected at 5 %, effect size: matched-pairs "
                  "rank-biserial r (−1: the first always better).", ""]
        for protocol in ("anytime", "search"):
            runs = [r for r in self.runs if r.protocol == protocol]
            if runs:
                self.protocol_section(protocol, runs)
        return self.lines, self.figures

    def groups(self, runs):
        by = {}
        for r in runs:
            by.setdefault(r.label, []).append(r)
        return by

    def protocol_section(self, protocol, runs):
        lines = self.lines
        by = self.groups(runs)
        labels = sorted(by)
        what = ("seeders' plans first, then the optimizer" if protocol == "anytime"
                else "no seed: the optimizer's own initialisation, feasibility found by its search")
        lines += [f"### Protocol `{protocol}` ({what})", ""]

        # Summary: final gap, ERT, pairs reached, ECDF area.
        budgets = np.logspace(0, math.log10(max(max(r.evaluations for r in runs), 10.0)), 60)
        rows, self.area = [], {}
        for lab in labels:
            rs = by[lab]
            finals = np.array([r.p_final for r in rs])
            med, lo, hi = cmp.median_ci(finals)
            hits = np.array([r.p_hits_e for r in rs])
            ert = cmp.ert(hits, [r.evaluations for r in rs])
            frac = cmp.ecdf(hits, budgets)
            self.area[lab] = float(np.trapz(frac, np.log10(budgets)) / max(np.log10(budgets[-1]), 1e-12))
            feas = sum(1 for r in rs if r.feasible)
            rows.append([lab, len(rs), f"{100.0 * feas / len(rs):.0f} %", f"{fmt_gap(med)} [{fmt_gap(lo)}, {fmt_gap(hi)}]",
                         fmt_evals(ert[2]), fmt_evals(ert[4]), fmt_evals(ert[6]),
                         f"{100.0 * np.isfinite(hits).mean():.0f} %", f"{self.area[lab]:.3f}"])
        rows.sort(key=lambda row: -self.area[row[0]])
        lines += ["Final relative gap (median, 95 % bootstrap CI), ERT in evaluations to gaps 1e-2, 1e-3, 1e-4, "
                  "(run, target) pairs reached by the end, and the ECDF's area (over log10 evaluations, 1 = every "
                  "target at the first evaluation):", ""]
        lines += table(["configuration", "runs", "feasible", "final gap [95 % CI]", "ERT 1e-2", "ERT 1e-3",
                        "ERT 1e-4", "targets reached", "ECDF area"], rows) + [""]

        # Fixed budgets.
        # The final gap is in the table above: checkpoints at the budget's end would repeat it.
        longest = max(r.evaluations for r in runs)
        cps = [c for c in self.checkpoints if c < longest] or [longest]
        if len(cps) > 5:
            idx = np.unique(np.linspace(0, len(cps) - 1, 5).round().astype(int))
            cps = [cps[i] for i in idx]
        rows = []
        for lab in labels:
            row = [lab]
            for cp in cps:
                med, lo, hi = cmp.median_ci([self.gap_at(r, cp) for r in by[lab]])
                row.append(f"{fmt_gap(med)} [{fmt_gap(lo)}, {fmt_gap(hi)}]")
            rows.append(row)
        lines += ["Relative gap after a fixed number of evaluations (median [95 % bootstrap CI]; inf: the median "
                  "run has no feasible solution yet):", ""]
        lines += table(["configuration"] + [f"{cp:.0f} evaluation{'s' if cp != 1 else ''}" for cp in cps], rows) + [""]

        # Rank tests over problems.
        problems = sorted({r.problem for r in runs})
        scores = np.full((len(problems), len(labels)), math.inf)
        pi = {p: k for k, p in enumerate(problems)}
        for j, lab in enumerate(labels):
            per = {}
            for r in by[lab]:
                per.setdefault(r.problem, []).append(r.p_final)
            for p, v in per.items():
                scores[pi[p], j] = float(np.median(v))
        complete = np.array([all(any(r.problem == p for r in by[lab]) for lab in labels) for p in problems])
        scores = scores[complete]
        self.rank_tests(protocol, labels, scores)
        self.breakdowns(protocol, labels, by)
        if self.draw:
            self.fig_ecdf(protocol, labels, by, budgets)

    def rank_tests(self, protocol, labels, scores):
        lines = self.lines
        n, k = scores.shape
        if k < 2 or n < 2:
            lines += [f"Rank tests need at least 2 configurations on 2 problems; here {k} on {n}.", ""]
            return
        ranks = cmp.mean_ranks(scores)
        fr = cmp.friedman(scores)
        pairs = cmp.pairwise(scores, labels)
        cd = cmp.nemenyi_cd(k, n)
        verdict = ("" if fr is None else
                   f"Friedman's test over {n} problems: χ² = {fr[0]:.2f}, p = {fr[1]:.3g}"
                   + (" — the configurations differ." if fr[1] < 0.05 else " — no difference shown at 5 %.") + " ")
        lines += [verdict + f"Mean ranks (Nemenyi critical difference {cd:.2f}):", ""]
        order = np.argsort(ranks)
        lines += table(["rank", "configuration", "mean rank", "median score (gap)"],
                       [[m + 1, labels[i], f"{ranks[i]:.2f}", fmt_gap(float(np.median(scores[:, i])))]
                        for m, i in enumerate(order)]) + [""]
        shown = pairs
        if len(pairs) > MAX_PAIRS:
            top = labels[order[0]]
            shown = [q for q in pairs if top in (q["a"], q["b"])]
            lines += [f"{len(pairs)} pairs tested; listed: those with the best-ranked configuration, {top}. "
                      f"Significant after Holm: {sum(q['significant'] for q in pairs)}.", ""]
        lines += table(["a", "b", "median a − b", "p", "p (Holm)", "r", "differ"],
                       [[q["a"], q["b"], f"{q['median_diff']:.3g}", f"{q['p']:.3g}", f"{q['p_holm']:.3g}",
                         f"{q['effect']:+.2f}", "yes" if q["significant"] else "no"] for q in shown]) + [""]
        if self.draw:
            plt = plots.pyplot()
            groups = cmp.cliques(labels, list(ranks), pairs)
            fig, ax = plt.subplots(figsize=(9.0, 1.3 + 0.3 * ((k + 1) // 2)), layout="constrained")
            cmp.draw_cd(ax, labels, list(ranks), groups, cd)
            ax.set_title(f"Mean ranks over {n} problems, protocol {protocol}; bars join configurations the "
                         "Holm-corrected Wilcoxon tests do not separate", fontsize=9)
            name = f"cd-{protocol}.png"
            self.figures.append((name, fig))
            cap = f"Critical-difference diagram, protocol {protocol}: mean rank of the final gap (1 = best)"
            lines += [f"![{cap}]({name})", "", f"*{cap}.*", ""]

    def breakdowns(self, protocol, labels, by):
        lines = self.lines
        for title, key in (("family", lambda r: r.family), ("UAV count", lambda r: r.uavs)):
            cells = sorted({key(r) for rs in by.values() for r in rs}, key=lambda v: (str(type(v)), v))
            if len(cells) < 2:
                continue
            rows = []
            for lab in labels:
                row = [lab]
                for c in cells:
                    rs = [r for r in by[lab] if key(r) == c]
                    if not rs:
                        row.append("")
                        continue
                    med = float(np.median([r.p_final for r in rs]))
                    reached = float(np.isfinite(np.array([r.p_hits_e for r in rs])).mean())
                    row.append(f"{fmt_gap(med)} ({100 * reached:.0f} %)")
                rows.append(row)
            lines += [f"Per {title}: median final gap (targets reached):", ""]
            lines += table(["configuration"] + [str(c) for c in cells], rows) + [""]

    def fig_ecdf(self, protocol, labels, by, budgets):
        plt = plots.pyplot()
        shown = sorted(labels, key=lambda lab: -self.area[lab])[:MAX_ECDF_CURVES]
        colours = dict(zip(shown, plots.colours(len(shown))))
        width = 6.5 + 0.07 * max(len(lab) for lab in shown)
        fig, ax = plt.subplots(figsize=(width, 4.2), layout="constrained")
        for lab in shown:
            hits = np.array([r.p_hits_e for r in by[lab]])
            ax.step(budgets, cmp.ecdf(hits, budgets), where="post", color=colours[lab], lw=1.6, label=lab)
        plots.ecdf_axes(ax)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
        name = f"ecdf-precision-{protocol}.png"
        self.figures.append((name, fig))
        more = f" ({len(shown)} of {len(labels)} configurations, by ECDF area)" if len(shown) < len(labels) else ""
        cap = (f"ECDF of runtimes to the 7 precision targets 1e-1 … 1e-4 over every (run, target) pair, protocol "
               f"{protocol}{more}")
        self.lines += [f"![{cap}]({name})", "", f"*{cap}.*", ""]
