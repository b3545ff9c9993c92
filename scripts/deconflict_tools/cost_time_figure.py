"""Cost against time of `pso`, `lns` with three repair operators and the seed on the dense structured cases.

usage: python3 -m deconflict_tools.cost_time_figure BUILD_DIR OUT.png [--time 10] [--work DIR]

Generates circle-20 (20 m), circle-50 (50 m), crossing-12 and crossing-24
(20 m) with `deconflict generate`, solves each as one problem
(`deconflict solve --time T --decompose off`) with `pso` and with `lns`
whose repairs are the planner alone, the planner then PSO on the freed
UAVs, and the planner then Subplex on them (`--set lns.inner=...`), and
draws each run's
trace (best cost against wall time) with the best seed's cost and the bound
(Σ route lengths). Prints the final costs as a Markdown table. The solution
files stay in --work (default: OUT's folder, `cost-time/`).
"""
import argparse
import json
import os
import subprocess
import sys

from deconflict_tools import files, markdown, plots

PROGRAM = "deconflict_tools.cost_time_figure"
SCENARIOS = [("circle", 20, 20), ("circle", 50, 50), ("crossing", 12, 20), ("crossing", 24, 20)]
# Solved whole (--decompose off): a resolution by parts reports a part's
# improvements only once the part has ended.
CONFIGS = [("pso", ["--optimizer", "pso", "--decompose", "off"])] + [
    ("lns, inner " + inner, ["--optimizer", "lns", "--set", "lns.inner=" + inner, "--decompose", "off"])
    for inner in ("planner", "pso", "nlopt:LN_SBPLX")]


def scenario_file(cli, work, family, uavs, size):
    folder = os.path.join(work, f"{family}-{uavs}")
    subprocess.run([cli, "generate", family, "--uavs", str(uavs), "--size", str(size), "--out", folder],
                   check=True, stdout=subprocess.DEVNULL)
    return os.path.join(folder, f"{family}-{uavs}u-s1-000.json")


def bound(path):
    """Σ route lengths: the nominal plan's cost without conflicts."""
    total = 0.0
    for u in files.read_json(path)["uavs"]:
        w = u["waypoints"]
        total += sum(sum((b[k] - a[k]) ** 2 for k in range(3)) ** 0.5 for a, b in zip(w, w[1:]))
    return total


def solve(cli, scenario, args, time_s, out):
    done = subprocess.run([cli, "solve", scenario, "--time", str(time_s), "--json", "--out", out] + args,
                          check=True, capture_output=True, text=True)
    summary = json.loads(done.stdout)
    solution = files.read_json(out)
    return summary, [(e["wall_s"], e["cost"]) for e in solution["trace"] if e["feasible"]]


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--work")
    a = ap.parse_args(argv)
    cli = os.path.join(a.build, "apps", "deconflict")
    work = a.work or os.path.join(os.path.dirname(os.path.abspath(a.out)), "cost-time")
    os.makedirs(work, exist_ok=True)
    plt = plots.pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    colour = plots.colours(len(CONFIGS))
    rows = []
    for ax, (family, uavs, size) in zip(axes.flat, SCENARIOS):
        path = scenario_file(cli, work, family, uavs, size)
        low = bound(path)
        seed = None
        finals = []
        for k, (label, args) in enumerate(CONFIGS):
            out = os.path.join(work, f"{family}-{uavs}-{plots.slug(label)}.sol.json")
            summary, trace = solve(cli, path, args, a.time, out)
            seed = summary.get("seed_cost") if seed is None else seed
            xs = [max(t, 1e-3) for t, _ in trace] + [a.time]
            ys = [c for _, c in trace] + [trace[-1][1]]
            ax.step(xs, ys, where="post", color=colour[k], label=label)
            finals.append(summary["cost"])
        if seed is not None:
            ax.axhline(seed, color="grey", linestyle="--", label="best seed")
        ax.axhline(low, color="black", linestyle=":", label="bound (Σ route lengths)")
        top = (seed if seed is not None else max(finals)) * 1.05
        ax.set_ylim(low * 0.99, top)
        ax.set_xscale("log")
        ax.set_xlim(1e-2, a.time)
        ax.set_title(f"{family} {uavs} UAVs on {size} m")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("best cost J")
        rows.append((f"{family} {uavs} on {size} m", low, seed, finals))
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    staged = files.StagedOutput(os.path.dirname(os.path.abspath(a.out)))
    staged.save_figure(fig, os.path.basename(a.out))
    staged.commit()
    print("\n".join(markdown.header(["scenario", "bound", "seed"] + [label for label, _ in CONFIGS])))
    for name, low, seed, finals in rows:
        seed_cell = f"{seed:.1f}" if seed is not None else "-"
        print(markdown.row([name, f"{low:.1f}", seed_cell] + [f"{c:.1f}" for c in finals]))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except files.InputError as e:
        sys.exit(files.fail(PROGRAM, str(e)))
    except subprocess.CalledProcessError as e:
        sys.exit(files.fail(PROGRAM, f"{' '.join(e.cmd[:3])} ended with status {e.returncode}"))
