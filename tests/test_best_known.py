#!/usr/bin/env python3
"""Checks the best-known table's solution files with code apart from the C++
library: every entry with a cost names a solution file that exists, is a plan
of the entry's scenario (as `deconflict suite generate` writes it), has no
conflict by deconflict_tools.exact_check's test of every pair (which shares no code
with the detectors), and costs the entry within 1e-9 relative by the cost of
docs/FORMATS.md computed here.

usage: test_best_known.py DECONFLICT TABLE WORKDIR [--family F]
Exit 0 when every entry (of family F) holds, 1 otherwise (one line each).
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from deconflict_tools import exact_check

TOLERANCE = 1e-9


def route_length(waypoints):
    return sum(math.dist(a, b) for a, b in zip(waypoints, waypoints[1:]))


def uav_cost(uav, trajectory, k, eta_weight):
    """Length + k Σ (u_j − u_{j−1})² (u_0 the nominal speed) + eta_weight |t_n − eta|."""
    start = uav.get("start_time", 0.0)
    speed = route_length(uav["waypoints"]) / (uav["eta"] - start)
    length, change = 0.0, 0.0
    for a, b in zip(trajectory, trajectory[1:]):
        piece = math.dist(a[1:], b[1:])
        u = piece / (b[0] - a[0]) if piece > 0.0 else 0.0
        length += piece
        change += (u - speed) ** 2
        speed = u
    return length + k * change + eta_weight * abs(trajectory[-1][0] - uav["eta"])


def plan_cost(scenario, solution):
    cost = scenario.get("cost", {})
    k, w = cost.get("k", 5.0), cost.get("eta_weight", 10.0)
    by_id = {u["id"]: u["trajectory"] for u in solution["uavs"]}
    return sum(uav_cost(u, by_id[u["id"]], k, w) for u in scenario["uavs"])


def entry_problem(name, entry, scenario, table_dir):
    """What is wrong with one entry, or None."""
    if "solution" not in entry:
        return "no solution file"
    path = table_dir / entry["solution"]
    if not path.is_file():
        return f"{path}: missing"
    solution = json.loads(path.read_text())
    if solution.get("scenario") != name:
        return f"{path}: a plan of {solution.get('scenario')!r}, not of {name}"
    if sorted(u["id"] for u in solution["uavs"]) != sorted(u["id"] for u in scenario["uavs"]):
        return f"{path}: not one trajectory per UAV of the scenario"
    pairs, worst = exact_check.check(scenario, solution)
    if pairs:
        return f"{path}: {pairs} conflicting pair(s), deepest {worst:.3g} m"
    cost = plan_cost(scenario, solution)
    if abs(cost - entry["cost"]) > TOLERANCE * max(1.0, abs(entry["cost"])):
        return f"{path}: costs {cost!r}, the table says {entry['cost']!r}"
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("deconflict")
    ap.add_argument("table")
    ap.add_argument("workdir")
    ap.add_argument("--family", default=None)
    a = ap.parse_args()
    table_path = Path(a.table)
    table = json.loads(table_path.read_text())
    entries = {n: e for n, e in table["instances"].items()
               if "cost" in e and (a.family is None or e["family"] == a.family)}
    if not entries:
        print(f"no entries{' of family ' + a.family if a.family else ''} in {table_path}")
        return 1
    work = Path(a.workdir)
    work.mkdir(parents=True, exist_ok=True)
    command = [a.deconflict, "suite", "generate", table["suite"], "--out", str(work)]
    for family in sorted({e["family"] for e in entries.values()}):
        command += ["--family", family]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    failed = 0
    for name, entry in sorted(entries.items()):
        scenario = json.loads((work / f"{name}.json").read_text())
        problem = entry_problem(name, entry, scenario, table_path.parent)
        if problem:
            print(f"{name}: {problem}")
            failed += 1
    print(f"{len(entries) - failed} of {len(entries)} entries hold (all-pairs exact check, cost recomputed)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
