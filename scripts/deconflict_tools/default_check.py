"""The default pipeline against the three it must reach, on every instance of
a suite, as a user runs them: `deconflict solve FILE --time T` with no
optimizer named, with `--optimizer pso`, `--optimizer lns` and `--optimizer
pagmo:cmaes --decompose off`, one after the other on each instance (so that
the machine's load falls on all four alike).

    python3 -m deconflict_tools.default_check BUILD OUT [--time 10] [--seed 1] [--suite deconflict-v1]
                                             [--only SUBSTRING]
    python3 -m deconflict_tools.default_check --study DIR

The second form makes the same table from a study folder instead
(examples/studies/default-check.json: the four as a study runs them, each
run on one core, so that two run side by side on a two-core machine and
their solutions can go to `suite refresh-best`); it writes DIR/table.md.

OUT/runs.csv gets one row per run (instance, config, cost, feasible, on_time,
wall_s, evaluations); a run already there is not made again, so an interrupted check goes
on where it stopped. OUT/table.md then holds per instance the four costs and
the default's gap to the best of the other three, and the summary line: on
how many instances the default is within 1 % of that best, and on time
wherever one of the three is. Exit 0 when it is on every instance, 1 otherwise.
"""

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

from deconflict_tools import files, markdown, study_files

CONFIGS = {
    "default": [],
    "pso": ["--optimizer", "pso"],
    "lns": ["--optimizer", "lns"],
    "cmaes-whole": ["--optimizer", "pagmo:cmaes", "--decompose", "off"],
}
# A study's labels for the four (pso as `solve` runs it: parts of 16 UAVs and more to lns).
STUDY_LABELS = {
    "auto": "default",
    "pso[lns_parts=16]": "pso",
    "lns": "lns",
    "pagmo:cmaes[decompose=off]": "cmaes-whole",
}
FIELDS = ["instance", "config", "seed", "time", "cost", "feasible", "on_time", "wall_s", "evaluations"]
WITHIN = 0.01
PROGRAM = "deconflict_tools.default_check"


def done_runs(path):
    if not path.exists():
        return {}
    return {(r["instance"], r["config"], r["seed"], r["time"]): r for r in study_files.rows(path)}


def solve(exe, scenario, config, seed, time_s, out):
    command = [exe, "solve", str(scenario), "--time", str(time_s), "--seed", str(seed), "--json", "--out", str(out),
               *CONFIGS[config]]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode not in (0, 1):
        raise RuntimeError(f"{' '.join(command)}: exit {run.returncode}: {run.stderr.strip()}")
    j = json.loads(run.stdout)
    return {"cost": j["cost"], "feasible": int(j["feasible"]), "on_time": int(j["on_time"]), "wall_s": j["wall_s"],
            "evaluations": j["evaluations"]}


def verdicts(rows):
    """Per instance: the four rows and whether the default reaches the best of the others."""
    by = {}
    for r in rows:
        by.setdefault(r["instance"], {})[r["config"]] = r
    out = []
    for name, runs in sorted(by.items()):
        if len(runs) < len(CONFIGS):
            continue
        others = [runs[c] for c in CONFIGS if c != "default"]
        feasible = [float(r["cost"]) for r in others if r["feasible"] == "1"]
        best = min(feasible) if feasible else None
        d = runs["default"]
        gap = (float(d["cost"]) - best) / best if best is not None and d["feasible"] == "1" else None
        on_time_needed = any(r["on_time"] == "1" and r["feasible"] == "1" for r in others)
        ok = (best is None or (gap is not None and gap <= WITHIN)) and (
            not on_time_needed or (d["on_time"] == "1" and d["feasible"] == "1"))
        out.append((name, runs, best, gap, ok))
    return out


def table(results):
    def cell(r):
        mark = "" if r["feasible"] == "1" and r["on_time"] == "1" else " (late)" if r["feasible"] == "1" else " (conflicts)"
        return f"{float(r['cost']):.6g}{mark}"

    rows = [[name] + [cell(runs[c]) for c in CONFIGS] + ["-" if gap is None else f"{100 * gap:+.3f} %",
                                                        "yes" if ok else "NO"]
            for name, runs, best, gap, ok in results]
    lines = markdown.table(["instance", "default", "pso", "lns", "cmaes-whole",
                            "default's gap to the best of the three", "holds"], rows, spaced=True)
    held = sum(ok for *_, ok in results)
    lines.append("")
    lines.append(f"The default is within {100 * WITHIN:g} % of the best of pso, lns and cmaes-whole, and on time "
                 f"wherever one of them is, on {held} of {len(results)} instances.")
    return "\n".join(lines) + "\n"


def study_rows(folder):
    """The four configurations' rows of a study folder, in this script's names."""
    path = Path(folder) / "runs.csv"
    if not path.exists():
        sys.exit(files.fail(PROGRAM, f"{path}: no such file (run the study first)"))
    rows = []
    for r in study_files.rows(path):
        config = STUDY_LABELS.get(r["config"])
        if config is not None:
            rows.append({"instance": r["problem"], "config": config, "cost": r["cost"],
                         "feasible": r["feasible"], "on_time": r["on_time"]})
    return rows


def report(results, out):
    text = table(results)
    out.write_text(text)
    print(text.splitlines()[-1])
    return 0 if all(ok for *_, ok in results) else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", nargs="?")
    ap.add_argument("out", nargs="?")
    ap.add_argument("--study", help="make the table from this study folder instead of running the solves")
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--suite", default="deconflict-v1")
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    if a.study:
        return report(verdicts(study_rows(a.study)), Path(a.study) / "table.md")
    if not (a.build and a.out):
        ap.error("BUILD and OUT are needed unless --study DIR is given")
    exe = str(Path(a.build) / "apps" / "deconflict")
    out = Path(a.out)
    instances = out / "instances"
    if not instances.exists():
        subprocess.run([exe, "suite", "generate", a.suite, "--out", str(instances)], check=True, stdout=subprocess.DEVNULL)
    (out / "solutions").mkdir(parents=True, exist_ok=True)
    path = out / "runs.csv"
    done = done_runs(path)
    new = not path.exists()
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new:
            w.writeheader()
        for scenario in sorted(instances.glob("*.json")):
            name = scenario.stem
            if a.only not in name:
                continue
            for config in CONFIGS:
                key = (name, config, str(a.seed), f"{a.time:g}")
                if key in done:
                    continue
                sol = out / "solutions" / f"{name}-{config}.json"
                r = solve(exe, scenario, config, a.seed, a.time, sol)
                row = {"instance": name, "config": config, "seed": a.seed, "time": f"{a.time:g}", **r}
                w.writerow(row)
                f.flush()
                done[key] = {k: str(v) for k, v in row.items()}
                print(f"{name} {config}: {r['cost']:.6g}{'' if r['on_time'] else ' late'}", flush=True)
    results = verdicts([r for r in done.values() if r["seed"] == str(a.seed) and r["time"] == f"{a.time:g}"])
    return report(results, out / "table.md")


if __name__ == "__main__":
    sys.exit(main())
