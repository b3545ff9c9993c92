"""Every registered optimizer on the same scenarios at equal evaluations and at equal time.

usage: python3 -m deconflict_tools.compare_optimizers BUILD_DIR [--count 200] [--evaluations 5000] [--time 0.05]
                                                    [--jobs 2] [--budgets evaluations,time]

Runs deconflict_paper_study once per optimizer (the names `deconflict list`
prints) on `count` five-UAV random scenarios and prints a markdown table per
budget: median and IQR of the final cost, success rate (conflict-free and on
time), median time to the first improvement over the seeds.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

from deconflict_tools import markdown, study_files


def quartiles(xs):
    q = statistics.quantiles(xs, n=4) if len(xs) > 1 else [xs[0]] * 3
    return q[0], q[1], q[2]


def optimizers(build):
    out = subprocess.run([os.path.join(build, "apps", "deconflict"), "list"], check=True, capture_output=True,
                         text=True).stdout
    section = out.split("optimizers (solve --optimizer):")[1].split("\n\n")[0]
    names = [m.group(1) for m in re.finditer(r"^  (\S+)", section, re.M)]
    return [n for n in names if n != "chain"] + ["pso+ceres", "ga+ceres"]


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--evaluations", type=int, default=5000)
    ap.add_argument("--time", type=float, default=0.05)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--budgets", default="evaluations,time", help="which tables: evaluations, time or both")
    a = ap.parse_args(argv)
    exe = os.path.join(a.build, "bench", "deconflict_paper_study")
    names = optimizers(a.build)
    tables = {"evaluations": (f"{a.evaluations} evaluations", ["--evaluations", str(a.evaluations)]),
              "time": (f"{1e3 * a.time:g} ms", ["--time", str(a.time)])}
    for label, budget in (tables[b] for b in a.budgets.split(",")):
        print(f"\n### {label}, {a.count} five-UAV random scenarios\n")
        print("\n".join(markdown.header(["optimizer", "median cost", "IQR", "success", "first improvement, median (ms)",
                                         "improved"])))
        with tempfile.TemporaryDirectory() as tmp:
            for name in names:
                out = os.path.join(tmp, name.replace(":", "_"))
                subprocess.run([exe, "--uavs", "5", "--count", str(a.count), "--optimizer", name, "--jobs",
                                str(a.jobs), "--out", out] + budget, check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
                rows = study_files.rows(os.path.join(out, "runs.csv"))
                costs = [float(r["cost"]) for r in rows]
                q1, med, q3 = quartiles(costs)
                ok = sum(r["feasible"] == "1" and r["on_time"] == "1" for r in rows)
                firsts = [1e3 * float(r["first_improvement_s"]) for r in rows if r["first_improvement_s"]]
                first = f"{statistics.median(firsts):.2f}" if firsts else "-"
                print(markdown.row([f"`{name}`", f"{med:.3f}", f"{q1:.3f}-{q3:.3f}", f"{100 * ok / len(rows):.1f} %", first,
                                    f"{100 * len(firsts) / len(rows):.0f} %"]), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
