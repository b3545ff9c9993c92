"""Fig. 6's data: from a study's DIR/solutions/**/*.json (docs/FORMATS.md
solution files with "problem" and "config" as in runs.csv), the segment
speeds per UAV and, where the scenario is found, the speed changes against
its nominal speed.
"""
import glob
import math
import os

from deconflict_tools import files
from deconflict_tools.files import InputError
from deconflict_tools.study_files import config_label


def speed_changes(folder):
    """From DIR/solutions/**/*.json (docs/FORMATS.md files), per (configuration,
    UAV count): per UAV index, the segment speeds and, where the scenario is
    found, sqrt(sum_j (u_j - u_{j-1})^2) with u_0 the nominal speed.
    Returns (data, note)."""
    paths = sorted(glob.glob(os.path.join(folder, "solutions", "**", "*.json"), recursive=True))
    if not paths:
        return {}, ("no `solutions/` folder in the study output: Fig. 6 skipped (expected: "
                    "`solutions/*.json`, docs/FORMATS.md solution files, with `problem` and `config` fields)")
    scenarios = {}
    data = {}
    missing_scenario = 0
    for path in paths:
        sol = files.read_json(path)
        try:
            uavs = sol["uavs"]
            trajectories = [[tuple(float(v) for v in p) for p in u["trajectory"]] for u in uavs]
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{path}: not a solution file (docs/FORMATS.md)")
        problem = str(sol.get("problem", sol.get("scenario", "")))
        optimizer = str(sol.get("optimizer", ""))
        config = str(sol.get("config", ""))
        label = config_label(optimizer, config) if (optimizer or config) else "all"
        scenario = find_scenario(folder, problem, sol, scenarios)
        nominal = {}
        if scenario is not None:
            for u in scenario.get("uavs", []):
                wp = u["waypoints"]
                length = sum(math.dist(a, b) for a, b in zip(wp, wp[1:]))
                nominal[str(u["id"])] = length / (float(u["eta"]) - float(u.get("start_time", 0.0)))
        else:
            missing_scenario += 1
        entry = data.setdefault((label, len(uavs)), {"speeds": {}, "changes": {}, "files": 0})
        entry["files"] += 1
        for i, (u, traj) in enumerate(zip(uavs, trajectories)):
            speeds = [math.dist(a[1:], b[1:]) / (b[0] - a[0]) for a, b in zip(traj, traj[1:]) if b[0] > a[0]]
            entry["speeds"].setdefault(i, []).extend(s for s in speeds if s > 1e-9)
            v0 = nominal.get(str(u.get("id")))
            if v0 is not None:
                prev, change = v0, 0.0
                for s in speeds:
                    change += (s - prev) ** 2
                    prev = s
                entry["changes"].setdefault(i, []).append(math.sqrt(change))
    note = f"{len(paths)} solution files"
    if missing_scenario:
        note += (f"; {missing_scenario} without their scenario (looked for `scenarios/PROBLEM.json` in the "
                 "study folder and for PROBLEM as a path), so only their speeds, not their speed changes")
    return data, note


def find_scenario(folder, problem, sol, cache):
    """The scenario of a solution: DIR/scenarios/PROBLEM(.json), or PROBLEM
    or the file's "scenario" read as a path; None when none is found."""
    names = [problem, str(sol.get("scenario", ""))]
    candidates = []
    for n in names:
        if not n:
            continue
        candidates += [os.path.join(folder, "scenarios", n + ".json"), os.path.join(folder, "scenarios", n), n]
    for c in candidates:
        if c in cache:
            return cache[c]
        if os.path.isfile(c):
            cache[c] = files.read_json(c)
            return cache[c]
    return None


def ordered(data, labels):
    """The (configuration, UAV count) keys of speed_changes' data, the
    configurations in the study's order (any other last), then by count."""
    order = {lab: k for k, lab in enumerate(labels)}
    return sorted(data, key=lambda k: (order.get(k[0], len(order)), k[1]))
