"""Seeded mutation fuzzing of the scenario, solution, study and GeoJSON
readers, as a hostile user would drive them: through the `deconflict`
command line.

Each case mutates a file from the corpus (tests/fuzz/corpus, plus scenarios
made with `deconflict generate`) at the JSON level (a number made extreme,
a field dropped or misspelt, a string given control characters, a list
emptied or doubled, a type changed) or at the byte level (cut short, a NUL,
a flipped byte), runs the reader's commands and checks the properties every
input must keep:

- the exit status is 0, 1, 2 or 130; exit 2 prints one line on stderr and
  writes no file;
- whatever is accepted is reported with finite numbers only (no NaN, no
  infinity, no null in a number's place);
- a plan reported feasible has no conflict by an independent all-pairs exact
  check (exact_check.py), and `detect` misses no conflict of the
  nominal plan;
- every solution `solve` writes is accepted by `evaluate`, which agrees on
  its feasibility;
- a study with a time budget (of at most 2 s a run) ends within 120 s; one
  without may rightly run long (2^31 evaluations) and is only counted;
- `solve --time T` ends within T + 0.5 s by its own clock (the solution's
  `wall_s`), and the whole process within T + 0.5 s + --process-slack;
- a GeoJSON scenario is either refused by `convert` (exit 2, nothing
  written) or converted to a scenario file that keeps every property above.

A case that breaks a property is kept in OUT/failures/ with what broke.

usage:
  python3 -m deconflict_tools.fuzz BUILD OUT [--cases N] [--seconds S] [--seed K] [--corpus DIR]
                                   [--readers scenario,solution,study,geojson] [--solve-every K]
                                   [--process-slack S]

Exit 0 when no property broke, 1 otherwise, 2 for bad arguments.
"""
import argparse
import json
import math
import random
import shutil
import subprocess
import sys
import time
from pathlib import Path

from deconflict_tools import exact_check, files
from deconflict_tools.fuzz_mutations import mutant, paths_of

SOLVE_TIME = 0.2
# Process start of the CLI (libraries loaded, files read) on a loaded 2-core
# machine, on top of the budget's own 0.5 s of slack.
PROCESS_SLACK = 1.0
# Depth below which an overlap found by the checker may be rounding.
DEPTH_TOLERANCE = 1e-9


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("build", type=Path, help="build folder holding apps/deconflict")
    p.add_argument("out", type=Path, help="working folder (emptied first)")
    p.add_argument("--cases", type=int, default=1000, help="mutated inputs per reader")
    p.add_argument("--seconds", type=float, default=0.0, help="stop each reader after this long (0 = no limit)")
    p.add_argument("--seed", type=int, default=1, help="the mutations' random seed")
    p.add_argument("--corpus", type=Path, default=files.SOURCE_DIR / "tests" / "fuzz" / "corpus")
    p.add_argument("--readers", default="scenario,solution,study,geojson", help="which readers to fuzz")
    p.add_argument("--solve-every", type=int, default=1,
                   help="run solve on every K-th accepted scenario (detect and evaluate run on all)")
    p.add_argument("--process-slack", type=float, default=PROCESS_SLACK,
                   help="seconds a solve may take beyond its budget's 0.5 s of slack (process start, loaded machine)")
    args = p.parse_args(argv)
    args.cli = args.build / "apps" / "deconflict"
    if not args.cli.is_file():
        p.error(f"{args.cli}: not found (build first)")
    if args.cases < 1 or args.solve_every < 1:
        p.error("--cases and --solve-every must be at least 1")
    args.readers = [r for r in args.readers.split(",") if r]
    for r in args.readers:
        if r not in ("scenario", "solution", "study", "geojson"):
            p.error(f"--readers: unknown reader '{r}'")
    return args


# ------------------------------------------------------------ properties

class Failure(Exception):
    pass


def strict_json(text, what):
    """Parses output, refusing NaN, Infinity and null numbers."""
    def refuse(constant):
        raise Failure(f"{what}: non-finite number {constant}")
    try:
        doc = json.loads(text, parse_constant=refuse)
    except json.JSONDecodeError as e:
        raise Failure(f"{what}: not JSON ({e})")
    for path, value in paths_of(doc):
        if isinstance(value, float) and not math.isfinite(value):
            raise Failure(f"{what}: non-finite number at {path}")
        if value is None and path and path[-1] in ("cost", "length", "speed", "eta", "collision", "penetration",
                                                    "t_begin", "t_end", "wall_s"):
            raise Failure(f"{what}: null where a number belongs at {path}")
    return doc


def run(cmd, timeout):
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, errors="replace")
    except subprocess.TimeoutExpired:
        raise Failure(f"hung: {' '.join(map(str, cmd))} ran over {timeout} s")
    return p, time.monotonic() - start


def check_status(p, what, allowed=(0, 1, 2, 130)):
    if p.returncode not in allowed:
        raise Failure(f"{what}: exit status {p.returncode}: {p.stderr.strip()[:300]}")
    if p.returncode == 2:
        lines = [line for line in p.stderr.splitlines() if line.strip()]
        if len(lines) != 1:
            raise Failure(f"{what}: exit 2 with {len(lines)} lines on stderr")


def nominal_plan(scenario):
    """Every UAV on its route at its nominal speed (docs/FORMATS.md)."""
    plan = {"uavs": []}
    for u in scenario["uavs"]:
        wps = u["waypoints"]
        legs = [math.dist(a, b) for a, b in zip(wps, wps[1:])]
        total = sum(legs)
        t0, eta = u.get("start_time", 0.0), u["eta"]
        points, done = [[t0] + list(wps[0])], 0.0
        for leg, p in zip(legs, wps[1:]):
            done += leg
            points.append([t0 + (eta - t0) * done / total] + list(p))
        plan["uavs"].append({"id": u["id"], "trajectory": points})
    return plan


def small(scenario):
    uavs = scenario.get("uavs", [])
    return len(uavs) <= 12 and all(len(u.get("waypoints", [])) <= 40 for u in uavs)


def check_scenario_case(args, path, work):
    p, _ = run([args.cli, "detect", path, "--json"], 30)
    check_status(p, "detect", (0, 2))
    if p.returncode == 2:
        return "refused"
    report = strict_json(p.stdout, "detect --json")
    scenario = json.loads(Path(path).read_text())
    if small(scenario) and not report["conflicts"]:
        pairs, worst = exact_check.check(scenario, nominal_plan(scenario))
        if worst > DEPTH_TOLERANCE:
            raise Failure(f"detect missed {pairs} conflicting pair(s) of the nominal plan (depth {worst:g} m)")
    args.accepted_scenarios = getattr(args, "accepted_scenarios", 0) + 1
    if small(scenario) and args.accepted_scenarios % args.solve_every == 0:
        check_solve(args, path, scenario, work)
    return "accepted"


def check_geojson_case(args, path, work):
    """convert refuses the file cleanly, or what it makes is a scenario the
    other properties hold for (detect on the GeoJSON file itself too)."""
    local = work / "case.local.json"
    if local.exists():
        local.unlink()
    p, _ = run([args.cli, "convert", path, local], 30)
    check_status(p, "convert", (0, 2))
    if p.returncode == 2:
        if local.exists():
            raise Failure("convert exited 2 but wrote its output")
        return "refused"
    p, _ = run([args.cli, "detect", path, "--json"], 30)
    check_status(p, "detect GeoJSON", (0,))
    strict_json(p.stdout, "detect --json on GeoJSON")
    return check_scenario_case(args, local, work)


def check_solve(args, path, scenario, work):
    sol = work / "case.sol.json"
    if sol.exists():
        sol.unlink()
    p, wall = run([args.cli, "solve", path, "--time", str(SOLVE_TIME), "--quiet", "--out", sol], 60)
    check_status(p, "solve")
    if wall > SOLVE_TIME + 0.5 + args.process_slack:
        raise Failure(f"solve --time {SOLVE_TIME} took {wall:.2f} s")
    if p.returncode == 2:
        if sol.exists():
            raise Failure("solve exited 2 but wrote its solution file")
        return
    doc = strict_json(sol.read_text(), "solution file")
    # The run's own clock, from its start to the plan's completion: what the
    # budget bounds, whatever the load on the machine does to process start.
    if isinstance(doc.get("wall_s"), (int, float)) and doc["wall_s"] > SOLVE_TIME + 0.5:
        raise Failure(f"solve --time {SOLVE_TIME} ran {doc['wall_s']:.2f} s by its own clock")
    check_evaluated(args, path, sol, scenario, doc.get("feasible"))


def check_evaluated(args, scenario_path, sol, scenario, claimed_feasible=None):
    p, _ = run([args.cli, "evaluate", scenario_path, sol, "--json"], 30)
    check_status(p, "evaluate", (0, 2))
    if p.returncode == 2:
        if claimed_feasible is not None:
            raise Failure(f"evaluate refused the solution solve wrote: {p.stderr.strip()}")
        return "refused"
    result = strict_json(p.stdout, "evaluate --json")
    if claimed_feasible is not None and result["feasible"] != claimed_feasible:
        raise Failure(f"solve wrote feasible={claimed_feasible}, evaluate says {result['feasible']}")
    if result["feasible"] and small(scenario):
        pairs, worst = exact_check.check(scenario, json.loads(Path(sol).read_text()))
        if worst > DEPTH_TOLERANCE:
            raise Failure(f"reported feasible with {pairs} conflicting pair(s) (depth {worst:g} m)")
    return "accepted"


def time_bounded(path):
    """Whether the study's budget has a time limit: without one, a study of
    2^31 evaluations or of 3,000 UAVs may rightly run for hours."""
    try:
        budget = json.loads(Path(path).read_text()).get("budget", {})
        return isinstance(budget, dict) and isinstance(budget.get("time"), (int, float)) and budget["time"] <= 2
    except (ValueError, AttributeError, UnicodeDecodeError):
        return True  # not JSON: it must be refused at once


def check_study_case(args, path, work):
    out = work / "study-out"
    if out.exists():
        shutil.rmtree(out)
    try:
        p, _ = run([args.cli, "study", "run", path, "--out", out, "--jobs", "1", "--quiet"], 120)
    except Failure:
        if time_bounded(path):
            raise
        return "long"
    check_status(p, "study run")
    if p.returncode == 2 and out.exists() and any(out.iterdir()):
        raise Failure(f"study run exited 2 but wrote {sorted(f.name for f in out.iterdir())}")
    return "refused" if p.returncode == 2 else "accepted"


# ------------------------------------------------------------ the bases

def make_bases(args, work):
    """Corpus files by reader, plus a few generated scenarios and solutions."""
    gen = work / "generated"
    gen.mkdir()
    for family, uavs in (("random", 3), ("circle", 4), ("head-on", 2), ("crossing", 3)):
        subprocess.run([args.cli, "generate", family, "--uavs", str(uavs), "--count", "1", "--out", gen],
                       check=True, capture_output=True)
    subprocess.run([args.cli, "generate", "urban", "--uavs", "4", "--set", "window=60", "--geojson", "--out", gen],
                   check=True, capture_output=True)
    bases = {"scenario": [], "solution": [], "study": [], "geojson": [], "corpus-scenario": [], "corpus-study": [],
             "corpus-geojson": []}
    for f in sorted(gen.glob("*.json")):
        bases["scenario"].append(json.loads(f.read_text()))
        subprocess.run([args.cli, "convert", f, f.with_suffix(".geojson")], check=True, capture_output=True)
    for f in sorted(gen.glob("*.geojson")):
        bases["geojson"].append(json.loads(f.read_text()))
    for f in sorted(args.corpus.glob("*.json")) if args.corpus.is_dir() else []:
        try:
            doc = json.loads(f.read_text())
        except ValueError:
            continue
        kind = "study" if "optimizers" in doc else "solution" if "trajectory" in json.dumps(doc) else "scenario"
        if kind == "solution":
            continue  # solutions are made against their scenarios below
        bases["corpus-" + kind].append(doc)
    for k, scenario in enumerate(bases["scenario"][:4]):
        sc, sol = work / f"base{k}.json", work / f"base{k}.sol.json"
        sc.write_text(json.dumps(scenario))
        p = subprocess.run([args.cli, "solve", sc, "--quiet", "--iterations", "5", "--out", sol], capture_output=True)
        if p.returncode in (0, 1):
            bases["solution"].append((scenario, json.loads(sol.read_text())))
    bases["study"].append({"name": "fuzz", "problems": [{"family": "random", "uavs": 3, "count": 1}],
                           "optimizers": ["none", {"name": "pso", "params": {"swarm": 5}}],
                           "budget": {"evaluations": 30}, "repetitions": 1})
    bases["study"].append({"name": "fuzz2", "problems": [{"family": "circle", "uavs": [2, 4], "count": 1}],
                           "optimizers": [{"name": "ga", "params": {"pop": [6, 8]}}, "random"],
                           "budget": {"evaluations": 40, "time": 1}, "repetitions": 2, "seed": 3,
                           "checkpoints": {"evaluations": [10, 40]}})
    return bases


def fuzz_reader(args, reader, bases, rng, work, failures):
    counts = {"accepted": 0, "refused": 0, "long": 0, "failed": 0}
    start = time.monotonic()
    for case in range(args.cases):
        if args.seconds and time.monotonic() - start > args.seconds:
            break
        try:
            if reader == "solution":
                scenario, solution = rng.choice(bases["solution"])
                sc_path = work / "case.scenario.json"
                sc_path.write_text(json.dumps(scenario))
                path = work / "case.sol.json"
                path.write_bytes(mutant(solution, rng))
                outcome = check_evaluated(args, sc_path, path, scenario)
            else:
                path = work / ("case.geojson" if reader == "geojson" else "case.json")
                corpus = bases["corpus-" + reader]
                pool = corpus if corpus and rng.random() < 0.2 else bases[reader]
                path.write_bytes(mutant(rng.choice(pool), rng))
                check = {"scenario": check_scenario_case, "study": check_study_case,
                         "geojson": check_geojson_case}[reader]
                outcome = check(args, path, work)
            counts[outcome] += 1
            if (case + 1) % 1000 == 0:
                print(f"  {reader}: {case + 1} cases, {counts['failed']} broke a property "
                      f"({time.monotonic() - start:.0f} s)", file=sys.stderr, flush=True)
        except Failure as broken:
            counts["failed"] += 1
            keep = failures / f"{reader}-{case:05d}"
            keep.mkdir(parents=True)
            for f in [*work.glob("case*.json"), *work.glob("case*.geojson")]:
                shutil.copy(f, keep / f.name)
            (keep / "what-broke.txt").write_text(str(broken) + "\n")
            print(f"  {reader} case {case}: {broken}", file=sys.stderr)
    counts["seconds"] = round(time.monotonic() - start, 1)
    return counts


def main(argv):
    args = parse_args(argv)
    if args.out.exists():
        shutil.rmtree(args.out)
    work = args.out / "work"
    work.mkdir(parents=True)
    failures = args.out / "failures"
    rng = random.Random(args.seed)
    bases = make_bases(args, work)
    broken = 0
    for reader in args.readers:
        counts = fuzz_reader(args, reader, bases, rng, work, failures)
        broken += counts["failed"]
        total = sum(counts[k] for k in ("accepted", "refused", "long", "failed"))
        print(f"{reader:9s} {total:6d} cases: {counts['accepted']} accepted, {counts['refused']} refused, "
              f"{counts['long']} ran over 120 s without a time budget, {counts['failed']} broke a property "
              f"({counts['seconds']} s)", flush=True)
    print(f"fuzz: {broken} case(s) broke a property" + (f"; kept in {failures}" if broken else ""), flush=True)
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
