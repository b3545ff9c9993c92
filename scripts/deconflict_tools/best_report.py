"""The best-known table as Markdown: per family the gaps between best-known cost
and lower bound, the share of instances whose gap is below 1 %, 10 % and
100 %, what found the entries and the effort spent; with --instances, one row
per instance (cost, bound, gap, status, configuration, effort).

    python3 -m deconflict_tools.best_report [TABLE] [--instances]      (TABLE: bench/suite/deconflict-v1-best.json)
"""
import argparse
import statistics
import sys
from collections import Counter

from deconflict_tools import best_table, files, markdown


def gap(entry):
    return (entry["cost"] - entry["bound"]) / entry["bound"] if "cost" in entry else None


def family_rows(instances):
    rows = []
    by = {}
    for e in instances.values():
        by.setdefault(e["family"], []).append(e)
    for family, entries in sorted(by.items()):
        gaps = sorted(gap(e) for e in entries if "cost" in e)
        if not gaps:
            rows.append([family, f"0 of {len(entries)}"] + [""] * 6)
            continue
        below = [sum(g < t for g in gaps) for t in (0.01, 0.1, 1.0)]
        rows.append([family, f"{len(gaps)} of {len(entries)}", f"{100 * gaps[0]:.3g} %",
                     f"{100 * statistics.median(gaps):.3g} %", f"{100 * gaps[-1]:.3g} %"] + below)
    return markdown.table(["family", "instances with a cost", "gap: lowest", "median", "highest", "below 1 %",
                           "below 10 %", "below 100 %"], rows, spaced=True)


def summary(instances):
    gaps = [gap(e) for e in instances.values() if "cost" in e]
    n = len(instances)
    shares = [sum(g < t for g in gaps) for t in (0.01, 0.1, 1.0)]
    configs = Counter(e["config"] for e in instances.values() if "cost" in e)
    studies = Counter(e["study"] for e in instances.values() if "cost" in e)
    cpu = sum(e.get("effort", {}).get("cpu_s", 0.0) for e in instances.values())
    runs = sum(e.get("effort", {}).get("runs", 0) for e in instances.values())
    passing = sum(1 for e in instances.values() if e.get("bound_passing_pairs", 0) > 0)
    optimal = sum(1 for e in instances.values() if e.get("status") == "optimal")
    return [
        f"{len(gaps)} of {n} instances have a best-known cost (each with its solution file); {optimal} are optimal "
        f"(cost equal to the bound), the others open. Gap between cost and bound below 1 %: {shares[0]} "
        f"({100 * shares[0] / n:.0f} %), below 10 %: {shares[1]} ({100 * shares[1] / n:.0f} %), below 100 %: "
        f"{shares[2]} ({100 * shares[2] / n:.0f} %). The bound counts pairs that must pass each other on "
        f"{passing} instances.",
        "",
        "Entries by study: " + ", ".join(f"{s} {c}" for s, c in studies.most_common()) + ".",
        "Entries by configuration: " + ", ".join(f"`{s}` {c}" for s, c in configs.most_common()) + ".",
        f"Effort recorded (the studies refresh-best read): {runs} runs, {cpu / 3600:.1f} CPU hours.",
    ]


def instance_rows(instances):
    rows = []
    for name, e in sorted(instances.items(), key=lambda kv: (kv[1]["family"], kv[1]["uavs"], kv[0])):
        effort = e.get("effort", {})
        spent = f"{effort.get('runs', 0)}, {effort.get('cpu_s', 0):.0f}"
        if "cost" not in e:
            # An entry refresh-best never filled has only the route-length bound.
            rows.append([name, "-", f"{e.get('bound', e['lower_bound']):.6g}", "", "", "", "", spent])
            continue
        budget = ", ".join(f"{k} {v:g}" for k, v in e["budget"].items())
        rows.append([name, f"{e['cost']:.6g}", f"{e['bound']:.6g}", f"{100 * gap(e):.3g} %", e["status"],
                     f"`{e['config']}` ({e['seed']}, {budget})", e["study"], spent])
    return markdown.table(["instance", "best known", "bound", "gap", "status", "configuration (seed, budget)", "study",
                           "runs, CPU s"], rows, spaced=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table", nargs="?", default=best_table.path_of())
    ap.add_argument("--instances", action="store_true", help="one row per instance as well")
    a = ap.parse_args()
    try:
        instances = best_table.load(a.table)["instances"]
    except files.InputError as e:
        return files.fail("deconflict_tools.best_report", str(e))
    lines = summary(instances) + [""] + family_rows(instances)
    if a.instances:
        lines += [""] + instance_rows(instances)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
