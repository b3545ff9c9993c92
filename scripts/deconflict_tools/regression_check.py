"""Checks that a change to the code leaves the results of `solve` unchanged.

    python3 -m deconflict_tools.regression_check record DIR [--bin build/apps/deconflict]
    python3 -m deconflict_tools.regression_check compare OLD NEW

`record` generates the paper's 200 random five-UAV scenarios (random family,
seed 1), a few 30-UAV ones (resolved by parts) and two spheres of 40 UAVs
(one component: the planner's seed and lns's repairs), solves each under an
evaluation budget with several optimizers, and writes every solution file
under DIR. `compare` reports every solution of OLD that differs from its
twin in NEW, ignoring what depends on the clock (wall_s, first_on_time_s,
the stop message) - so run `record` with the code before a change and with
the code after it, then `compare`. Exit status 0 when everything matches.
An evaluation or iteration budget makes every run deterministic, so a
difference is a change of behaviour.
"""

import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

# (scenario set, label, solve arguments)
SETS = {
    "random-5u": ["generate", "random", "--uavs", "5", "--count", "200", "--seed", "1"],
    "random-30u": ["generate", "random", "--uavs", "30", "--count", "6", "--seed", "1"],
    "sphere-40u": ["generate", "sphere", "--uavs", "40", "--count", "2", "--seed", "1"],
}
CONFIGS = [
    ("random-5u", "pso", ["--evaluations", "2000"]),
    ("random-5u", "ga", ["--optimizer", "ga", "--evaluations", "2000"]),
    ("random-5u", "pso+ceres", ["--optimizer", "pso+ceres", "--evaluations", "2000"]),
    ("random-5u", "speed-only", ["--optimizer", "ga+ceres", "--encoding", "speed-only", "--set", "speed-only.sectors=3",
                                 "--evaluations", "2000"]),
    ("random-5u", "random", ["--optimizer", "random", "--evaluations", "2000"]),
    ("random-5u", "cobyla", ["--optimizer", "nlopt:LN_COBYLA", "--evaluations", "2000"]),
    ("random-5u", "paper", ["--optimizer", "pso:paper", "--seeder", "one-at-a-time", "--iterations", "100",
                            "--set", "pso:paper.phi_g=0.9", "--set", "pso:paper.phi_p=0.1",
                            "--set", "waypoint-speed.waypoints=1", "--set", "waypoint-speed.legs=0"]),
    ("random-30u", "pso", ["--evaluations", "4000"]),
    ("random-30u", "ga", ["--optimizer", "ga", "--evaluations", "4000"]),
    ("sphere-40u", "priority", ["--seeder", "priority", "--optimizer", "none", "--decompose", "off",
                                "--evaluations", "1"]),
    ("sphere-40u", "lns", ["--optimizer", "lns", "--evaluations", "100000", "--serial"]),
]
# Fields whose value depends on the clock, or that a summary may add.
CLOCK_FIELDS = {"wall_s", "first_on_time_s", "stop"}


def record(out: Path, binary: str, jobs: int) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name, args in SETS.items():
        folder = out / "scenarios" / name
        subprocess.run([binary, *args, "--out", str(folder)], check=True, stdout=subprocess.DEVNULL)
    tasks = []
    for name, label, args in CONFIGS:
        target = out / "solutions" / name / label
        target.mkdir(parents=True, exist_ok=True)
        for scenario in sorted((out / "scenarios" / name).glob("*.json")):
            tasks.append([binary, "solve", str(scenario), "--quiet", "--out", str(target / scenario.name), *args])
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for result in pool.map(lambda cmd: subprocess.run(cmd, capture_output=True, text=True), tasks):
            if result.returncode != 0:
                sys.exit(f"failed ({result.returncode}): {' '.join(result.args)}\n{result.stderr}")
    print(f"{len(tasks)} solutions in {out / 'solutions'}")


def without_clock(value):
    if isinstance(value, dict):
        return {k: without_clock(v) for k, v in value.items() if k not in CLOCK_FIELDS}
    if isinstance(value, list):
        return [without_clock(v) for v in value]
    return value


def first_difference(a, b, path="") -> str:
    if type(a) is not type(b):
        return f"{path}: {a!r} != {b!r}"
    if isinstance(a, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                return f"{path}.{key}: only in {'new' if key in b else 'old'}"
            d = first_difference(a[key], b[key], f"{path}.{key}")
            if d:
                return d
        return ""
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} items != {len(b)}"
        for k, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}[{k}]")
            if d:
                return d
        return ""
    return "" if a == b else f"{path}: {a!r} != {b!r}"


def compare(old: Path, new: Path) -> int:
    files = sorted((old / "solutions").rglob("*.json"))
    if not files:
        sys.exit(f"no solutions under {old / 'solutions'}")
    differ = 0
    for f in files:
        twin = new / f.relative_to(old)
        if not twin.exists():
            print(f"{twin}: missing")
            differ += 1
            continue
        a = without_clock(json.loads(f.read_text()))
        b = without_clock(json.loads(twin.read_text()))
        d = first_difference(a, b)
        if d:
            print(f"{f.relative_to(old)}: {d}")
            differ += 1
    print(f"{len(files) - differ} of {len(files)} solutions identical (clock fields ignored)")
    return 0 if differ == 0 else 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("record", help="solve the reference scenarios and store the solutions")
    r.add_argument("dir", type=Path)
    r.add_argument("--bin", default="build/apps/deconflict", help="the deconflict program")
    r.add_argument("--jobs", type=int, default=max(1, (os.cpu_count() or 1)), help="solves at once")
    c = sub.add_parser("compare", help="compare two recorded folders")
    c.add_argument("old", type=Path)
    c.add_argument("new", type=Path)
    args = parser.parse_args()
    if args.command == "record":
        record(args.dir, args.bin, args.jobs)
        return 0
    return compare(args.old, args.new)


if __name__ == "__main__":
    sys.exit(main())
