"""Large swarms: resolution by parts against the number of UAVs.

usage: python3 -m deconflict_tools.swarm_plot run BUILD_DIR OUT_DIR [--uavs 10,40,200,1000] [--count 5]
                                                              [--iterations 100] [--monolithic 10,40,200]
       python3 -m deconflict_tools.swarm_plot plot OUT_DIR [--png docs/swarm_scaling.png]

`run` calls bench/deconflict_swarm_study once per UAV count (one process per
count, so that its peak memory is that count's) on the `random` family's
local missions at constant density (20 m routes, the size law of
generators/families.hpp), solved by parts (--decompose on, also below 13
UAVs), appending to OUT_DIR/scaling.csv; the same for the monolithic solve
(--decompose off) on the counts of --monolithic (scaling_monolithic.csv), and
three large-swarm targets on their own squares (40 UAVs on
40 m, 200 on 120 m, 1,000 on 300 m: targets.csv). `plot` draws the log-log
plot of the time to the first conflict-free plan and to the budget's end
against N, with the fitted slopes, and prints markdown tables of every
figure for docs/benchmarks/scale.md.
"""
import argparse
import math
import os
import statistics
import subprocess
import sys

from deconflict_tools import markdown, plots, study_files

TARGETS = [(40, 40.0, 1.0), (200, 120.0, 10.0), (1000, 300.0, 60.0)]  # UAVs, square (m), time target (s)


def study(build, out_csv, uavs, extra):
    exe = os.path.join(build, "bench", "deconflict_swarm_study")
    header = not os.path.exists(out_csv)
    cmd = [exe, "--uavs", str(uavs), "--out", out_csv] + extra + ([] if header else ["--no-header"])
    subprocess.run(cmd, check=True)


def run(a):
    os.makedirs(a.out, exist_ok=True)
    budget = ["--iterations", str(a.iterations)]
    for n in [int(x) for x in a.uavs.split(",")]:
        study(a.build, os.path.join(a.out, "scaling.csv"), n,
              budget + ["--count", str(a.count), "--decompose", "on"])
    for n in [int(x) for x in a.monolithic.split(",") if x]:
        study(a.build, os.path.join(a.out, "scaling_monolithic.csv"), n,
              budget + ["--count", str(a.count), "--decompose", "off"])
    for n, size, _ in TARGETS:
        study(a.build, os.path.join(a.out, "targets.csv"), n,
              budget + ["--count", str(a.count), "--size", str(size)])
    return 0


def rows(path):
    return study_files.rows(path) if os.path.exists(path) else []


def by_uavs(table):
    groups = {}
    for r in table:
        groups.setdefault(int(r["uavs"]), []).append(r)
    return dict(sorted(groups.items()))


def median(group, key):
    values = [float(r[key]) for r in group if r[key] != ""]
    return statistics.median(values) if values else float("nan")


def slope(ns, ts):
    """Least-squares slope of log t against log n."""
    xs = [math.log(n) for n, t in zip(ns, ts) if t > 0]
    ys = [math.log(t) for n, t in zip(ns, ts) if t > 0]
    if len(xs) < 2:
        return float("nan")
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def table(groups, title):
    print(f"\n{title}\n")
    print("\n".join(markdown.header(["UAVs", "square (m)", "in conflict", "parts (largest)", "first conflict-free (s)",
                                     "first conflict-free and on time (s)", "budget's end (s)", "feasible, on time",
                                     "seed cost → cost", "evaluations", "peak memory (MiB)"])))
    for n, g in groups.items():
        ok = sum(1 for r in g if r["feasible"] == "1" and r["on_time"] == "1")
        on_time = median(g, "first_on_time_s")
        print(markdown.row([n, f"{median(g, 'size'):.0f}", f"{median(g, 'in_conflict'):.0f}",
                            f"{median(g, 'parts'):.0f} ({max(int(r['largest_part']) for r in g)})",
                            f"{median(g, 'first_feasible_s'):.3g}", "-" if math.isnan(on_time) else f"{on_time:.3g}",
                            f"{median(g, 'total_s'):.3g}", f"{ok}/{len(g)}",
                            f"{median(g, 'seed_cost'):.0f} → {median(g, 'cost'):.0f}", f"{median(g, 'evaluations'):.0f}",
                            f"{max(float(r['peak_mib']) for r in g):.0f}"]))


def plot(a):
    plt = plots.pyplot()
    parts = by_uavs(rows(os.path.join(a.out, "scaling.csv")))
    whole = by_uavs(rows(os.path.join(a.out, "scaling_monolithic.csv")))
    targets = by_uavs(rows(os.path.join(a.out, "targets.csv")))
    ns = list(parts)
    first = [median(parts[n], "first_feasible_s") for n in ns]
    total = [median(parts[n], "total_s") for n in ns]
    fig, ax = plt.subplots(figsize=(7, 5))
    for key, label, style in [("first_feasible_s", "first conflict-free plan", "o-"),
                              ("total_s", "budget's end (100 iterations per part)", "s-")]:
        values = [median(parts[n], key) for n in ns]
        lo = [v - min(float(r[key]) for r in parts[n]) for v, n in zip(values, ns)]
        hi = [max(float(r[key]) for r in parts[n]) - v for v, n in zip(values, ns)]
        ax.errorbar(ns, values, yerr=[lo, hi], fmt=style, capsize=3,
                    label=f"by parts: {label}, slope {slope(ns, values):.2f}")
    if whole:
        wn = list(whole)
        wt = [median(whole[n], "total_s") for n in wn]
        ax.plot(wn, wt, "x--", color="grey", label=f"monolithic: budget's end, slope {slope(wn, wt):.2f}")
    # N log N through the last point of the budget's end, for comparison.
    ref = [total[-1] * (n * math.log(n)) / (ns[-1] * math.log(ns[-1])) for n in ns]
    ax.plot(ns, ref, ":", color="black", label="N log N")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("UAVs N (constant density: 20 m routes, square sqrt(90 N) m)")
    ax.set_ylabel("wall time (s), median of the scenarios, min-max bars")
    ax.set_title("Resolution by parts, 2 threads")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    print(f"wrote {a.png}")
    print(f"\nslopes (log-log least squares over N = {', '.join(map(str, ns))}): first conflict-free plan "
          f"{slope(ns, first):.2f}, budget's end {slope(ns, total):.2f}; peak memory "
          f"{slope(ns, [max(float(r['peak_mib']) for r in parts[n]) for n in ns]):.2f}")
    table(parts, "By parts, constant density")
    if whole:
        table(whole, "Monolithic (--decompose off), same scenarios")
    if targets:
        table(targets, "Large-swarm targets (own squares)")
        for n, size, limit in TARGETS:
            if n in targets:
                worst = max(float(r["total_s"]) for r in targets[n])
                print(f"- {n} UAVs on {size:.0f} m: slowest run {worst:.2f} s (target {limit:.0f} s)")
    return 0


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("build")
    r.add_argument("out")
    r.add_argument("--uavs", default="10,40,200,1000")
    r.add_argument("--count", type=int, default=5)
    r.add_argument("--iterations", type=int, default=100)
    r.add_argument("--monolithic", default="10,40,200")
    p = sub.add_parser("plot")
    p.add_argument("out")
    p.add_argument("--png", default="docs/swarm_scaling.png")
    a = ap.parse_args(argv)
    return run(a) if a.command == "run" else plot(a)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
