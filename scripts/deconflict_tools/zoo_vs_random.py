"""Every registered optimizer against random search on the PSO targets' families.

usage: python3 -m deconflict_tools.zoo_vs_random BUILD_DIR OUT [--evaluations 10000] [--seeds 5] [--jobs 2]
                                               [--skip NAME,...] [--only NAME,...]

One study (`deconflict study run`) of every optimizer `deconflict list`
names, default parameters, on the scenarios of `pso_sweep --set targets`
(circle 8, crossing 6, head-on 4, sphere 8 UAVs; 10 random scenarios each of
5 and 8 UAVs), optimizer seeds 1..N, at one evaluation budget. Prints the
median final cost per family, a cell marked `**worse**` where it is above
random search's median, and the list of those cells. `--only` runs just the
optimizers named (and `random`, the reference). Deterministic.
"""
import argparse
import os
import statistics
import sys

from deconflict_tools import compare_optimizers, markdown, pso_sweep


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--evaluations", type=int, default=10000)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--skip", default="", help="optimizers left out, comma-separated")
    ap.add_argument("--only", default="", help="only these optimizers (and random), comma-separated")
    a = ap.parse_args(argv)
    a.which = "targets"
    os.makedirs(a.out, exist_ok=True)
    skip = set(filter(None, a.skip.split(",")))
    only = set(filter(None, a.only.split(",")))
    names = [n for n in compare_optimizers.optimizers(a.build)
             if "+" not in n and n not in skip and (not only or n in only or n == "random")]
    rows = pso_sweep.run_study(a, [(n, {}) for n in names], a.evaluations)
    families = list(dict.fromkeys(pso_sweep.family(r["problem"]) for r in rows))
    cost = {}  # cost[config][family] = [final costs]
    for r in rows:
        cost.setdefault(r["config"], {}).setdefault(pso_sweep.family(r["problem"]), []).append(float(r["cost"]))
    median = {c: {f: statistics.median(v) for f, v in fams.items()} for c, fams in cost.items()}
    print(f"median final cost at {a.evaluations} evaluations, {a.seeds} seeds\n")
    print("\n".join(markdown.header(["optimizer"] + families)))
    worse = []
    for c in median:
        cells = []
        for f in families:
            m, base = median[c][f], median["random"][f]
            if m > base + 1e-9:
                worse.append(f"{c} on {f}: {m:.2f} against {base:.2f}")
            cells.append(f"**{m:.2f}**" if m > base + 1e-9 else f"{m:.2f}")
        print(markdown.row([f"`{c}`"] + cells))
    print("\nworse than random search:" + ("" if worse else " none"))
    for w in worse:
        print("- " + w)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
