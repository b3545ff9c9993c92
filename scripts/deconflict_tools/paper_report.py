"""Turns a deconflict_paper_study output folder into the paper's tables and figure.

usage: python3 -m deconflict_tools.paper_report DIR [--reference CSV] [--out report.md]

Reads DIR/runs.csv and DIR/iterations.csv and writes DIR/report.md (or --out)
and DIR/fig7-normalised-cost.png:
  * per UAV count, the paper's Tables 1-4 layout: median wall time against
    median best cost at iterations 0, 10, ..., the last;
  * Fig. 7: the median normalised cost against iteration (per scenario, cost
    mapped to [0, 1] between the first and the best cost of the run, as the
    paper's Eq. 3-4), with the iteration where 90 % of the improvement is
    reached;
  * time to the first feasible solution and the success rate.
With --reference (columns scenario,best_cost), also the median gap of the
final cost to the reference best.
"""
import argparse
import os
import statistics
import sys
from collections import defaultdict

from deconflict_tools import markdown, plots
from deconflict_tools.study_files import rows as read_csv


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def quantile(xs, q):
    if not xs:
        return float("nan")
    s = sorted(xs)
    k = min(len(s) - 1, max(0, int(round(q * (len(s) - 1)))))
    return s[k]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--reference")
    ap.add_argument("--out")
    ap.add_argument("--title", default="Paper study")
    a = ap.parse_args(argv)
    try:
        runs = read_csv(os.path.join(a.dir, "runs.csv"))
        iters = read_csv(os.path.join(a.dir, "iterations.csv"))
        ref = {r["scenario"]: float(r["best_cost"]) for r in read_csv(a.reference)} if a.reference else {}
    except (OSError, KeyError) as e:
        print(f"deconflict_tools.paper_report: {e}", file=sys.stderr)
        return 2
    by_run = defaultdict(list)
    for r in iters:
        by_run[(int(r["uavs"]), int(r["index"]), r["seed"])].append(
            (int(r["iteration"]), float(r["wall_s"]), float(r["best_cost"])))
    seed_cost = {(int(r["uavs"]), int(r["index"]), r["seed"]): float(r["seed_cost"]) if r["seed_cost"] else None
                 for r in runs}
    # Iteration 0 is the seed: the first solution, when the seeder gave it.
    for r in runs:
        key = (int(r["uavs"]), int(r["index"]), r["seed"])
        if r["seed_cost"]:
            by_run[key].append((0, float(r["first_feasible_s"] or r["seed_s"]), float(r["seed_cost"])))
    counts = sorted({int(r["uavs"]) for r in runs})
    lines = [f"# {a.title}", ""]
    lines += markdown.header(["UAVs", "runs", "feasible", "on time", "first feasible median (ms)", "p99 (ms)", "max (ms)",
                              "wall median (ms)", "evaluations median"])
    for n in counts:
        rs = [r for r in runs if int(r["uavs"]) == n]
        ff = [1e3 * float(r["first_feasible_s"]) for r in rs if r["first_feasible_s"]]
        feas = sum(r["feasible"] == "1" for r in rs)
        ont = sum(r["feasible"] == "1" and r["on_time"] == "1" for r in rs)
        lines.append(markdown.row([n, len(rs), f"{100 * feas / len(rs):.1f} %", f"{100 * ont / len(rs):.1f} %",
                                   f"{median(ff):.3f}", f"{quantile(ff, 0.99):.3f}",
                                   f"{max(ff) if ff else float('nan'):.3f}",
                                   f"{1e3 * median([float(r['wall_s']) for r in rs]):.2f}",
                                   f"{median([int(r['evaluations']) for r in rs]):.0f}"]))
    if ref:
        lines += ["", "Final cost against the reference best (long multi-start runs):", ""]
        lines += markdown.header(["UAVs", "median gap", "p90 gap", "within 2 %"])
        for n in counts:
            gaps = [(float(r["cost"]) - ref[r["scenario"]]) / ref[r["scenario"]]
                    for r in runs if int(r["uavs"]) == n and r["scenario"] in ref]
            if gaps:
                lines.append(markdown.row([n, f"{100 * median(gaps):.2f} %", f"{100 * quantile(gaps, 0.9):.2f} %",
                                           f"{100 * sum(g <= 0.02 for g in gaps) / len(gaps):.1f} %"]))
    curves = {}
    for n in counts:
        keys = [k for k in by_run if k[0] == n]
        last = min(max(i for i, _, _ in by_run[k]) for k in keys) if keys else 0
        step = max(1, last // 10)
        lines += ["", f"## {n} UAVs: time against cost (the paper's Table {counts.index(n) + 1} layout)", ""]
        lines += markdown.header(["iteration", "median time (ms)", "median best cost"])
        table = defaultdict(lambda: ([], []))
        norm = defaultdict(list)
        for k in keys:
            rows = sorted(by_run[k])
            first = seed_cost[k] if seed_cost.get(k) is not None else rows[0][2]
            best = rows[-1][2]
            for i, t, c in rows:
                if i % step == 0 or i == last:
                    table[i][0].append(t)
                    table[i][1].append(c)
                if i <= last:
                    norm[i].append((c - best) / (first - best) if first > best else 0.0)
        for i in sorted(table):
            if i <= last:
                lines.append(markdown.row([i, f"{1e3 * median(table[i][0]):.2f}", f"{median(table[i][1]):.3f}"]))
        curve = [(i, median(norm[i])) for i in sorted(norm)]
        curves[n] = curve
        reach = next((i for i, v in curve if v <= 0.1), None)
        lines += ["", f"90 % of the improvement (median normalised cost <= 0.1) at iteration "
                  f"{reach if reach is not None else 'not reached'}."]
    fig = os.path.join(a.dir, "fig7-normalised-cost.png")
    try:
        plt = plots.pyplot()
        plt.figure(figsize=(6, 4))
        for n, curve in curves.items():
            plt.plot([i for i, _ in curve], [v for _, v in curve], label=f"{n} UAVs")
        plt.axhline(0.1, color="k", linestyle="--", linewidth=0.8, label="90 % optimality")
        plt.xlabel("iteration")
        plt.ylabel("median normalised cost")
        plt.title("Normalised cost against iteration (Fig. 7)")
        plt.legend()
        plt.grid(alpha=0.3)
        plt.tight_layout()
        plt.savefig(fig, dpi=110)
        lines += ["", f"![Fig. 7]({os.path.basename(fig)})"]
    except ImportError:
        lines += ["", "(matplotlib missing: no figure)"]
    out = a.out or os.path.join(a.dir, "report.md")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
