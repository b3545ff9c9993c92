"""Solve generated scenarios with the CLI, as a user would, and have an
outside checker judge every solution file.

For each family and UAV count it runs `deconflict generate`, then
`deconflict solve` on every file (default budget unless --solve-args says
otherwise), times each solve from process start to exit, and passes the
scenario and the solution to VERIFIER (e.g. ../shared/tools/verify_solution.py,
which prints a JSON line with "ok"). It prints one table row per family and
UAV count: scenarios, accepted (conflict-free and on time), slowest solve.
Scenario files in --examples folders are solved and checked the same way.

usage:
  python3 -m deconflict_tools.check_contract BUILD VERIFIER OUT [--random 2,3,4,5,6,7,8] [--count 200]
                                              [--symmetric 2,4,6,8] [--examples DIR] [--time-limit 1.0]
                                              [--solve-args "..."]

Exit 0 when at least --require (default 0.99) of the random scenarios and
every other one are accepted, each within --time-limit seconds; 1 otherwise;
2 for bad arguments.
"""
import argparse
import json
import shlex
import subprocess
import sys
import time
from pathlib import Path

from deconflict_tools import markdown


def int_list(text):
    try:
        values = [int(v) for v in text.split(",") if v]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got '{text}'")
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"expected positive integers, got '{text}'")
    return values


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("build", type=Path, help="build folder holding apps/deconflict")
    p.add_argument("verifier", type=Path, help="checker: VERIFIER SCENARIO SOLUTION prints a JSON line with ok")
    p.add_argument("out", type=Path, help="working folder for scenarios and solutions (created)")
    p.add_argument("--random", type=int_list, default=int_list("2,3,4,5,6,7,8"), help="UAV counts of `random`")
    p.add_argument("--count", type=int, default=200, help="random scenarios per UAV count")
    p.add_argument("--symmetric", type=int_list, default=int_list("2,4,6,8"),
                   help="UAV counts of circle, head-on and crossing")
    p.add_argument("--examples", type=Path, action="append", default=[], help="folder of scenario files to solve too")
    p.add_argument("--time-limit", type=float, default=1.0, help="seconds a solve may take (wall, whole process)")
    p.add_argument("--require", type=float, default=0.99, help="share of random scenarios that must pass")
    p.add_argument("--solve-args", default="", help="extra arguments for every `deconflict solve`")
    args = p.parse_args(argv)
    args.cli = args.build / "apps" / "deconflict"
    if not args.cli.is_file():
        p.error(f"{args.cli}: not found (build first)")
    if not args.verifier.is_file():
        p.error(f"{args.verifier}: not found")
    if args.count < 1:
        p.error("--count must be at least 1")
    for folder in args.examples:
        if not folder.is_dir():
            p.error(f"{folder}: not a folder")
    return args


def generate(args, family, uavs, count, folder):
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [str(args.cli), "generate", family, "--uavs", str(uavs), "--count", str(count), "--seed", "1",
           "--out", str(folder)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return sorted(p for p in folder.glob("*.json") if not p.name.endswith(".sol.json"))


def solve_and_check(args, scenario):
    solution = scenario.with_name(scenario.stem + ".sol.json")
    cmd = [str(args.cli), "solve", str(scenario), "--quiet", "--out", str(solution)]
    cmd += shlex.split(args.solve_args)
    begin = time.perf_counter()
    try:
        # A hung solve fails this scenario instead of stopping the whole check.
        solved = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                timeout=max(60.0, 10.0 * args.time_limit))
    except subprocess.TimeoutExpired:
        return False, time.perf_counter() - begin, "solve did not end"
    wall = time.perf_counter() - begin
    if solved.returncode not in (0, 1) or not solution.is_file():
        return False, wall, f"solve exit {solved.returncode}: {solved.stderr.strip()}"
    checked = subprocess.run([sys.executable, str(args.verifier), str(scenario), str(solution), "--quiet"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    last = checked.stdout.strip().splitlines()[-1] if checked.stdout.strip() else "{}"
    try:
        verdict = json.loads(last)
    except json.JSONDecodeError:
        return False, wall, f"checker said: {last}"
    return bool(verdict.get("ok")), wall, "" if verdict.get("ok") else last


def check_set(args, label, scenarios):
    accepted, slowest, failures = 0, 0.0, []
    for scenario in scenarios:
        ok, wall, why = solve_and_check(args, scenario)
        in_time = wall <= args.time_limit
        accepted += ok and in_time
        slowest = max(slowest, wall)
        if not (ok and in_time):
            failures.append(f"{scenario.name}: " + (why if not ok else f"took {wall:.3f} s"))
    print(markdown.row([label, len(scenarios), accepted, f"{100.0 * accepted / max(1, len(scenarios)):.1f} %",
                        f"{slowest:.3f}"]), flush=True)
    for line in failures:
        print(f"    {line}", file=sys.stderr)
    return accepted, len(scenarios)


def main(argv):
    args = parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    print("\n".join(markdown.header(["scenarios", "count", "accepted", "share", "slowest solve (s)"])), flush=True)
    passed = True
    for uavs in args.random:
        files = generate(args, "random", uavs, args.count, args.out / f"random-{uavs}")
        accepted, total = check_set(args, f"random, {uavs} UAVs", files)
        passed &= accepted >= args.require * total
    for family in ("circle", "head-on", "crossing"):
        for uavs in args.symmetric:
            files = generate(args, family, uavs, 1, args.out / f"{family}-{uavs}")
            accepted, total = check_set(args, f"{family}, {uavs} UAVs", files)
            passed &= accepted == total
    for folder in args.examples:
        files = sorted(p for p in folder.glob("*.json") if not p.name.endswith(".sol.json"))
        work = args.out / f"examples-{folder.name}"
        work.mkdir(parents=True, exist_ok=True)
        copies = []
        for f in files:
            copy = work / f.name
            copy.write_bytes(f.read_bytes())
            copies.append(copy)
        accepted, total = check_set(args, f"{folder}", copies)
        passed &= accepted == total
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
