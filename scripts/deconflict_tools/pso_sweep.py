"""The sweep behind the PSO defaults, at equal evaluations.

usage: python3 -m deconflict_tools.pso_sweep BUILD_DIR OUT [--set sweep|targets|sweep-targets] [--seeds 5] [--jobs 2]

Writes a study file (docs/FORMATS.md) per budget, 1,000, 3,000 and 10,000
evaluations, and runs it with `deconflict study run`: each configuration on
the same generated scenarios, one run per scenario, seed and budget (the
default PSO's swarm size and re-spreads depend on its budget, so a run of
10,000 read at 1,000 is not a run of 1,000). Deterministic: the result does
not depend on the machine.

--set sweep   circle, crossing, head-on and sphere at 4, 8 and 12 UAVs and
              10 random 5-UAV scenarios (the paper's family, seed 1); the
              tuned default, the paper's and the textbook configuration,
              random search, and one factor at a time around the default.
--set sweep-targets  the sweep's configurations on the targets' scenarios.
--set targets circle 8, crossing 6, head-on 4, sphere 8, and 10 random
              scenarios of 5 and of 8 UAVs; pso, pso:paper, pso:textbook,
              random.

Prints, per family and checkpoint, the median final cost of each
configuration and, against pso:textbook, the runs (scenario, seed) it won,
tied and lost.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

from deconflict_tools import markdown, study_files

CHECKPOINTS = [1000, 3000, 10000]
PATTERNS = ["circle", "crossing", "head-on", "sphere"]

# One factor at a time around the default (the first entry).
SWEEP = [
    ("pso", {}),
    ("pso:paper", {}),
    ("pso:textbook", {}),
    ("random", {}),
    ("pso", {"phi_p": 0.1}),
    ("pso", {"phi_p": 0.5}),
    ("pso", {"phi_p": 1.5}),
    ("pso", {"phi_g": 0.9}),
    ("pso", {"phi_g": 2.0}),
    ("pso", {"omega": 0.8}),
    ("pso", {"omega": 0.95}),
    ("pso", {"omega_end": 0.4}),
    ("pso", {"omega_end": 0.7}),
    ("pso", {"swarm": 12}),
    ("pso", {"swarm": 30}),
    ("pso", {"min_iterations": 0}),
    ("pso", {"min_iterations": 40}),
    ("pso", {"min_iterations": 160}),
    ("pso", {"seeds": 0}),
    ("pso", {"local": 0}),
    ("pso", {"local": 0.5}),
    ("pso", {"local": 1}),
    ("pso", {"radius": 0.05}),
    ("pso", {"radius": 0.5}),
    ("pso", {"sparse": 0}),
    ("pso", {"sparse": 0.5}),
    ("pso", {"restart": 0}),
    ("pso", {"restart": 3}),
    ("pso", {"restart": 10}),
]
TARGETS = [("pso", {}), ("pso:paper", {}), ("pso:textbook", {}), ("random", {})]


def problems(which):
    if which in ("targets", "sweep-targets"):
        fixed = [("circle", 8), ("crossing", 6), ("head-on", 4), ("sphere", 8)]
        return ([{"family": f, "uavs": n, "count": 1, "seed": 1} for f, n in fixed] +
                [{"family": "random", "uavs": [5, 8], "count": 10, "seed": 1}])
    # The pattern families are deterministic: one scenario per size.
    return ([{"family": f, "uavs": [4, 8, 12], "count": 1, "seed": 1} for f in PATTERNS] +
            [{"family": "random", "uavs": 5, "count": 10, "seed": 1}])


def family(problem):
    """circle-8u-s1-000 -> circle (the pattern sizes pooled); random-5u-s1-003 -> random-5u."""
    for f in PATTERNS:
        if problem.startswith(f + "-"):
            return f
    return problem.split("-s")[0]


def run_study(a, configs, evaluations):
    """Runs the configurations at one evaluation budget; returns the rows of runs.csv."""
    study = {
        "name": f"pso-{a.which}-{evaluations}",
        "problems": problems(a.which),
        "optimizers": [{"name": n, "params": p} for n, p in configs],
        "budget": {"evaluations": evaluations},
        "repetitions": a.seeds,
    }
    study_path = os.path.join(a.out, f"study-{evaluations}.json")
    with open(study_path, "w") as f:
        json.dump(study, f, indent=1)
    runs_dir = os.path.join(a.out, f"runs-{evaluations}")
    subprocess.run([os.path.join(a.build, "apps", "deconflict"), "study", "run", study_path, "--out", runs_dir,
                    "--jobs", str(a.jobs), "--quiet"], check=True)
    return study_files.rows(os.path.join(runs_dir, "runs.csv"))


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--set", dest="which", choices=["sweep", "targets", "sweep-targets"], default="sweep")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    configs = TARGETS if a.which == "targets" else SWEEP
    os.makedirs(a.out, exist_ok=True)
    # cost[config][budget][(problem, seed)]
    cost = {}
    for e in CHECKPOINTS:
        rows = run_study(a, configs, e)
        for r in rows:
            cost.setdefault(r["config"], {}).setdefault(e, {})[(r["problem"], r["seed"])] = float(r["cost"])
    families = sorted({family(p) for p, _ in next(iter(cost.values()))[CHECKPOINTS[0]]},
                      key=lambda f: (PATTERNS.index(f) if f in PATTERNS else len(PATTERNS), f))
    labels = list(cost)  # the study's order
    baseline = "pso:textbook"
    print(f"{a.which}: median cost per family ({a.seeds} seeds; in brackets won/tied/lost against {baseline}, "
          "run by run)\n")
    for e in CHECKPOINTS:
        print(f"{e} evaluations:\n")
        print("\n".join(markdown.header(["configuration"] + families)))
        for c in labels:
            cells = []
            for fam in families:
                keys = [k for k in cost[c][e] if family(k[0]) == fam]
                med = statistics.median(cost[c][e][k] for k in keys)
                b = cost[baseline][e]
                won = sum(cost[c][e][k] < b[k] - 1e-9 for k in keys)
                lost = sum(cost[c][e][k] > b[k] + 1e-9 for k in keys)
                cells.append(f"{med:.2f} ({won}/{len(keys) - won - lost}/{lost})")
            print(markdown.row([f"`{c}`"] + cells))
        print()
    top = CHECKPOINTS[-1]
    circle = sorted(k for k in cost["pso"][top] if family(k[0]) == "circle" and "-8u-" in k[0])
    if circle:
        print(f"`pso` on the 8-UAV circle at {top} evaluations, seed by seed: " +
              ", ".join(f"{cost['pso'][top][k]:.2f}" for k in sorted(circle, key=lambda k: int(k[1]))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
