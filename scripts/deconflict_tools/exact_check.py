"""An all-pairs exact conflict check written apart from the C++ detectors, for
the fuzzing harness: it shares no code with them (no broad phase, no
prefilter, no envelope bounds), only the definition in docs/FORMATS.md.

Two UAVs conflict when some box of one overlaps some box of the other on all
three axes at once, strictly. Positions are piecewise linear, so between the
merged breakpoints of two trajectories each box pair and axis overlaps on one
open interval of time; their intersection over the axes is the conflict.

usage: python3 -m deconflict_tools.exact_check SCENARIO SOLUTION   prints {"conflicting_pairs": N, "worst": depth}
"""
import json
import sys

from deconflict_tools import files


def position(points, t):
    """points: [[t, x, y, z], ...]; clamps outside (presence "always")."""
    if t <= points[0][0]:
        return points[0][1:]
    if t >= points[-1][0]:
        return points[-1][1:]
    lo, hi = 0, len(points) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if points[mid][0] <= t:
            lo = mid
        else:
            hi = mid
    a, b = points[lo], points[hi]
    u = (t - a[0]) / (b[0] - a[0])
    return [a[k] + u * (b[k] - a[k]) for k in (1, 2, 3)]


def overlap_depth(ta, tb, boxes_a, boxes_b, span):
    """Deepest overlap (m, the smallest per-axis penetration) over span, or 0."""
    begin, end = span
    if not end > begin:
        return 0.0
    times = sorted({begin, end} | {p[0] for p in ta + tb if begin < p[0] < end})
    worst = 0.0
    for s, e in zip(times, times[1:]):
        pa0, pa1 = position(ta, s), position(ta, e)
        pb0, pb1 = position(tb, s), position(tb, e)
        for ba in boxes_a:
            for bb in boxes_b:
                lo, hi = 0.0, 1.0
                depth_at = []
                for k in range(3):
                    h = ba["half_size"][k] + bb["half_size"][k]
                    d0 = pa0[k] + ba["center"][k] - pb0[k] - bb["center"][k]
                    d1 = pa1[k] + ba["center"][k] - pb1[k] - bb["center"][k]
                    dd = d1 - d0
                    if dd == 0.0:
                        if not abs(d0) < h:
                            lo, hi = 1.0, 0.0
                        depth_at.append((h, d0, 0.0))
                        continue
                    u1, u2 = sorted(((-h - d0) / dd, (h - d0) / dd))
                    lo, hi = max(lo, u1), min(hi, u2)
                    depth_at.append((h, d0, dd))
                if lo < hi:
                    # Sample the window's middle: a lower bound of the depth,
                    # enough to tell a real overlap from rounding.
                    u = 0.5 * (lo + hi)
                    depth = min(h - abs(d0 + u * dd) for h, d0, dd in depth_at)
                    worst = max(worst, depth)
    return worst


def check(scenario, solution):
    uavs = scenario["uavs"]
    by_id = {u["id"]: u["trajectory"] for u in solution["uavs"]}
    trajs = [by_id[u["id"]] for u in uavs]
    always = scenario.get("presence", "always") == "always"
    h0 = min(t[0][0] for t in trajs)
    h1 = max(t[-1][0] for t in trajs)
    pairs, worst = 0, 0.0
    for i in range(len(uavs)):
        for j in range(i + 1, len(uavs)):
            ta, tb = trajs[i], trajs[j]
            span = (h0, h1) if always else (max(ta[0][0], tb[0][0]), min(ta[-1][0], tb[-1][0]))
            depth = overlap_depth(ta, tb, uavs[i]["envelope"], uavs[j]["envelope"], span)
            if depth > 0.0:
                pairs += 1
                worst = max(worst, depth)
    return pairs, worst


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    try:
        pairs, worst = check(files.read_json(argv[1]), files.read_json(argv[2]))
    except files.InputError as e:
        return files.fail("deconflict_tools.exact_check", str(e))
    except (KeyError, IndexError, TypeError) as e:
        return files.fail("deconflict_tools.exact_check", f"not a scenario and its solution: {e!r}")
    print(json.dumps({"conflicting_pairs": pairs, "worst": worst}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
