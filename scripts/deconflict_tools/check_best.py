"""Re-runs every entry of a best-known table from its recorded configuration.

    python3 -m deconflict_tools.check_best BUILD OUT [--table FILE] [--jobs N] [--only SUBSTRING] [--replace]

An entry of the suite's best-known table names the configuration, protocol,
budget and seed that found its cost. This script groups the entries by those
four, runs each group as one study over exactly its instances (the files of
`deconflict suite generate`), and compares every run's cost with the table's
(within 1e-9 relative, refresh-best's tolerance). It prints one line per
entry that does not come back and a summary, and writes OUT/check.json (per
instance: the table's cost, the cost found again, the verdict).

Entries under a time budget cannot come back bit for bit and are listed as
such; an entry with no cost yet is skipped. Exit status 0 when every entry
with an evaluation or iteration budget is reproduced, 1 otherwise.

With --replace, an entry that does not come back (the code has changed
since it was found) is replaced in the table by the run just made, through
`deconflict suite refresh-best`, which re-checks that run's solution with the
exact detector: the table then holds only what its recorded configurations
give with this build, even where that is worse than the entry it replaces.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from deconflict_tools import best_table, files, study_files


def group_key(entry):
    return (entry["config"], entry.get("protocol", "anytime"), json.dumps(entry["budget"], sort_keys=True),
            int(entry["seed"]))


def run_group(exe, out, index, key, names, study_name, instances, jobs):
    config, protocol, budget, seed = key
    folder = out / f"group-{index}"
    problems = folder / "instances"
    problems.mkdir(parents=True, exist_ok=True)
    for name in names:
        link = problems / f"{name}.json"
        if not link.exists():
            link.symlink_to(instances / f"{name}.json")
    study = {"name": study_name, "problems": [{"folder": str(problems)}], "optimizers": [config],
             "protocol": protocol, "budget": json.loads(budget), "seed": seed, "repetitions": 1, "solutions": True}
    (folder / "study.json").write_text(json.dumps(study, indent=1) + "\n")
    with open(folder / "study.log", "w") as log:
        subprocess.run([exe, "study", "run", str(folder / "study.json"), "--out", str(folder / "run"), "--jobs",
                        str(jobs), "--quiet"], check=True, stdout=log, stderr=subprocess.STDOUT)
    return {row["problem"]: float(row["cost"]) for row in study_files.rows(folder / "run" / "runs.csv")}


def replace_entries(exe, path, names, folders):
    """Clears the entries that moved, then lets refresh-best fill them from the runs."""
    backup = path.read_text()
    cleared = json.loads(backup)
    for name in names:
        entry = cleared["instances"][name]
        cleared["instances"][name] = {k: entry[k] for k in ("family", "uavs", "lower_bound") if k in entry}
    path.write_text(json.dumps(cleared, indent=1, sort_keys=True) + "\n")
    try:
        subprocess.run([exe, "suite", "refresh-best", *map(str, folders), "--table", str(path)], check=True,
                       stdout=subprocess.DEVNULL)
    except subprocess.CalledProcessError:
        path.write_text(backup)  # refresh-best refused: the table is left as it was
        raise


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", help="the build folder (holds apps/deconflict)")
    ap.add_argument("out", help="a folder for the studies and check.json")
    ap.add_argument("--table", default=best_table.path_of())
    ap.add_argument("--jobs", type=int, default=max(1, (os.cpu_count() or 1)))
    ap.add_argument("--only", default="", help="check only the instances whose name holds this")
    ap.add_argument("--replace", action="store_true", help="replace the entries that do not come back by the runs made")
    a = ap.parse_args()

    exe = str(Path(a.build) / "apps" / "deconflict")
    try:
        table = best_table.load(a.table)
    except files.InputError as e:
        return files.fail("deconflict_tools.check_best", str(e))
    out = Path(a.out)
    instances = out / "instances"
    if not instances.exists():
        subprocess.run([exe, "suite", "generate", table["suite"], "--out", str(instances)], check=True,
                       stdout=subprocess.DEVNULL)

    groups, timed, empty = {}, [], []
    for name, entry in sorted(table["instances"].items()):
        if a.only not in name:
            continue
        if entry.get("cost") is None:
            empty.append(name)
        elif "time" in entry["budget"]:
            timed.append(name)
        else:
            groups.setdefault(group_key(entry), []).append(name)

    verdicts, folders = {}, []
    for index, (key, names) in enumerate(sorted(groups.items())):
        print(f"{key[0]} ({key[1]}, {key[2]}, seed {key[3]}): {len(names)} instance(s)", flush=True)
        studies = sorted({table["instances"][n].get("study") or "check" for n in names})
        study_name = studies[0] if len(studies) == 1 else "check"
        found = run_group(exe, out, index, key, names, study_name, instances, a.jobs)
        folders.append(out / f"group-{index}" / "run")
        for name in names:
            want = table["instances"][name]["cost"]
            got = found.get(name)
            same = got is not None and best_table.ties(got, want)
            verdict = "reproduced" if same else "no run" if got is None else "better" if got < want else "worse"
            verdicts[name] = {"config": key[0], "table": want, "found": got, "verdict": verdict}
            if not same:
                print(f"  {name}: table {want:.10g}, found {got if got is None else f'{got:.10g}'} ({verdict})",
                      flush=True)
    for name in timed:
        verdicts[name] = {"verdict": "time budget"}

    moved = [n for n, v in verdicts.items() if v["verdict"] in ("better", "worse")]
    if a.replace and moved:
        replace_entries(exe, Path(a.table), moved, folders)
        print(f"replaced {len(moved)} entries of {a.table} by the runs just made")
    (out / "check.json").write_text(json.dumps(verdicts, indent=1, sort_keys=True) + "\n")
    counts = {}
    for v in verdicts.values():
        counts[v["verdict"]] = counts.get(v["verdict"], 0) + 1
    print(", ".join(f"{n} {k}" for k, n in sorted(counts.items())) + f"; {len(empty)} without a cost")
    return 0 if all(v["verdict"] in ("reproduced", "time budget") for v in verdicts.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
