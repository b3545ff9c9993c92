"""The report's figures within the study: median cost with IQR bands
against evaluations and time (Fig. 5), median wall time against evaluations
(Fig. 4), median normalised cost against evaluations and iteration with the
90 % line (Fig. 7), the ECDF of runtimes, heat maps of parameter sweeps,
and box plots of the speeds per UAV (Fig. 6). One panel per UAV count; each
curve is also recorded for the interactive page (report/page.py).
"""
import math
import statistics

import numpy as np

from deconflict_tools import comparison, plots
from deconflict_tools.markdown import fmt_sig
from deconflict_tools.report import speeds
from deconflict_tools.report.normalised import (ECDF_TARGETS, NINETY, SENTINEL, best_cost_at, hit_evaluations,
                                                norm_at, wall_at)
from deconflict_tools.report.sweeps import sort_key, sweep_panels

GRID = 160  # points of the curves in the figures
MAX_SPEED_FIGURES = 8
MAX_CURVES = 12  # configurations drawn in one plot
MAX_BANDS = 6  # IQR bands drawn up to this many configurations


class Figures:
    """Draws the figures of a study (study.Study) from its tables
    (within.WithinStudy: the ECDF areas pick the curves shown)."""

    def __init__(self, study, within):
        self.study, self.within = study, within
        self.lines = []
        self.figures = []  # (name, matplotlib figure)
        self.curves = {}  # figure name -> its curves, for the HTML page (report/page.py)
        self.pending = None  # the curves of the figure being drawn

    def draw(self):
        """The section's lines; the figures and their curves go to figures and curves."""
        plt = plots.pyplot()
        self.plt = plt
        shown = self.curve_labels()
        self.curve_groups = [g for g in self.study.groups if g.label in shown]
        self.colour = dict(zip(shown, plots.colours(len(shown))))
        self.lines += ["## Figures", ""]
        if len(shown) < len(self.study.labels):
            self.lines += [f"The curves show the {len(shown)} of {len(self.study.labels)} configurations with the largest "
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
        iterations = [i for r in self.study.runs for i in r.t_iteration]
        if iterations and all(i is not None for i in iterations):
            self.add("fig7-normalised-vs-iteration.png", self.fig_normalised(by_iteration=True),
                     "Fig. 7: median normalised cost against iteration; dashed: 90 % of the improvement")
        self.add("ecdf-runtimes.png", self.fig_ecdf(), "ECDF of runtimes (evaluations) over the normalised targets")
        for k, (name, x, y, rest, configs) in enumerate(self.within.sweeps):
            fname = f"heatmap-{plots.slug(name)}-{plots.slug(x)}-{plots.slug(y)}.png"
            self.add(fname, self.fig_heatmap(name, x, y, rest, configs),
                     f"Sweep of {name}: median gap of the final cost to the best (%) over {x} × {y}")
        self.speed_figures()
        return self.lines

    def curve_labels(self):
        """Every configuration, or the MAX_CURVES with the largest mean
        ECDF area when there are more (more lines are not readable)."""
        if len(self.study.labels) <= MAX_CURVES:
            return list(self.study.labels)
        area = {lab: statistics.mean(a for (l2, _), a in self.within.auc.items() if l2 == lab) for lab in self.study.labels}
        best = sorted(self.study.labels, key=lambda lab: -area[lab])[:MAX_CURVES]
        return [lab for lab in self.study.labels if lab in best]

    def add(self, name, fig, caption):
        self.figures.append((name, fig))
        if self.pending is not None:
            panels = self.pending.pop("by_count")
            self.pending["panels"] = [{"title": f"{n} UAVs", "series": panels[n]} for n in self.study.counts if n in panels]
            self.curves[name] = self.pending
            self.pending = None
        self.lines += [f"![{caption}]({name})", "", f"*{caption}.*", ""]

    def legend_width(self):
        """Inches the figure legend needs: about 0.06 in per character at
        font size 8, plus the line sample."""
        return 0.8 + 0.062 * max([len(lab) for lab in self.colour] + [24])

    def panels(self):
        n = len(self.study.counts)
        cols = 1 if n == 1 else 2
        rows = (n + cols - 1) // cols
        fig, axes = self.plt.subplots(rows, cols, figsize=(6.2 * cols + self.legend_width(), 3.8 * rows),
                                      squeeze=False)
        flat = [ax for row in axes for ax in row]
        for ax in flat[n:]:
            ax.set_visible(False)
        return fig, dict(zip(self.study.counts, flat))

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

    def finish(self, fig, axes, title):
        fig.suptitle(title)
        if self.pending is not None:
            self.pending["title"] = title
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
        return np.unique(np.concatenate([[1.0], np.geomspace(1.0, self.study.budget, GRID)]))

    def band(self, ax, xs, matrix, colour, label):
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
        fig, axes = self.panels()
        if by_time:
            first = min((w for r in self.study.runs for w in r.t_wall[:1] if w > 0), default=1e-6)
            xs = np.geomspace(max(first, 1e-7), self.study.max_wall, GRID)
        else:
            xs = self.eval_grid()
        self.start_curves("wall time (s)" if by_time else "evaluations", "best cost", xlog=True)
        medians = {}
        for g in self.curve_groups:
            m = np.array([best_cost_at(r, xs, by_time=by_time) for r in g.runs])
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
        fig, axes = self.panels()
        xs = self.eval_grid()
        self.start_curves("evaluations", "wall time (s)", xlog=False)
        for g in self.curve_groups:
            m = np.array([wall_at(r, xs) for r in g.runs])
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
        fig, axes = self.panels()
        if by_iteration:
            last = max(max(r.t_iteration, default=0) for r in self.study.runs)
            xs = np.unique(np.round(np.linspace(0, last, min(GRID, int(last) + 1))))
        else:
            xs = self.eval_grid()
        self.start_curves("iteration" if by_iteration else "evaluations", "median normalised cost",
                          xlog=not by_iteration)
        for g in self.curve_groups:
            m = np.array([norm_at(r, xs, by_iteration) for r in g.runs])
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
        fig, axes = self.panels()
        xs = self.eval_grid()
        self.start_curves("evaluations", "fraction of (run, target) pairs", xlog=True, step=True)
        for g in self.curve_groups:
            hits = np.concatenate([hit_evaluations(r, tuple(ECDF_TARGETS)) for r in g.runs])
            frac = comparison.ecdf(hits, xs)
            self.record(g.uavs, g.label, xs, frac)
            axes[g.uavs].step(xs, frac, where="post", color=self.colour[g.label], linewidth=1.6,
                              label=g.label)
        for n, ax in axes.items():
            plots.ecdf_axes(ax)
            ax.set_title(f"{n} UAVs")
        return self.finish(fig, axes, "ECDF of runtimes to normalised-cost targets")

    def fig_heatmap(self, name, x, y, rest, configs):
        panels = sweep_panels(x, y, rest, configs)
        cols = min(4, len(panels))
        rows = (len(panels) + cols - 1) // cols
        fig, axes = self.plt.subplots(rows, cols, figsize=(4.6 * cols + 1.2, 3.9 * rows), squeeze=False,
                                      layout="constrained")
        flat = [ax for row in axes for ax in row]
        for ax in flat[len(panels):]:
            ax.set_visible(False)
        finite = [v for v in self.within.sweep_values.values() if math.isfinite(v)]
        vmin, vmax = (min(finite), max(finite)) if finite else (0, 1)
        image = None
        for ax, (fixed, cells) in zip(flat, panels):
            xv = sorted({p[x] for p in cells.values()}, key=sort_key)
            yv = sorted({p[y] for p in cells.values()}, key=sort_key)
            grid = np.full((len(yv), len(xv)), math.nan)
            for lab, p in cells.items():
                grid[yv.index(p[y]), xv.index(p[x])] = self.within.sweep_values[lab]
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
        data = self.within.speeds
        by_label = {}
        for label, n in speeds.ordered(self.within.speeds, self.study.labels):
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
            self.add(f"fig6-speeds-{plots.slug(label)}.png", fig, f"Fig. 6: speeds per UAV, {label}")
