#!/usr/bin/python3
"""Pictures of one solution of a deconfliction scenario (the paper's Figs. 9-13).

usage: plot_solution.py SCENARIO SOLUTION [--out DIR]

Writes into DIR (default: the current folder):
  top.png             top view (x, y) of every trajectory in the workspace, the
                      route waypoints as filled circles, the points a
                      resolution added as hollow diamonds, the route dashed;
  3d.png              the same in 3D;
  altitude-speed.png  altitude and speed against time, with the speed bounds
                      and each UAV's nominal speed;
  separation.png      for each pair, horizontal and vertical separation against
                      time with the minimum separations as dashed lines, and
                      the solution's conflict intervals shaded.

Separations are measured between the UAVs' reference points: horizontal is
max(|dx|, |dy|) and vertical |dz|, because the envelopes are axis-aligned
boxes, which overlap exactly when every axis does. The minimum separations are
the sums of the two envelopes' bounding-box half sizes (horizontal: the larger
of x and y), so two UAVs whose bounding boxes overlap are below both lines at
once; for the paper's quadrotor that gives 1.0 m and 0.45 m.

Bad input: one line on stderr, exit status 2, no file written.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
from plotlib import InputError, number  # noqa: E402

PROGRAM = "plot_solution.py"
MAX_PAIR_ROWS = 10  # more pairs than this: only the closest ones are drawn
SAMPLES = 2000


class Uav:
    """One UAV of the scenario with its trajectory from the solution."""

    def __init__(self, spec, trajectory, source):
        self.id = str(spec["id"])
        self.start_time = number(spec.get("start_time", 0.0), f"{source}: UAV {self.id}: start_time")
        self.eta = number(spec["eta"], f"{source}: UAV {self.id}: eta")
        self.speed_min = number(spec.get("speed_min", 0.3), f"{source}: UAV {self.id}: speed_min")
        self.speed_max = number(spec.get("speed_max", 2.0), f"{source}: UAV {self.id}: speed_max")
        self.route = [vector(p, 3, f"{source}: UAV {self.id}: waypoint") for p in spec["waypoints"]]
        boxes = spec.get("envelope") or []
        if not boxes:
            raise InputError(f"{source}: UAV {self.id}: envelope: no boxes")
        lo = [min(number(b["center"][k], "center") - number(b["half_size"][k], "half_size") for b in boxes)
              for k in range(3)]
        hi = [max(number(b["center"][k], "center") + number(b["half_size"][k], "half_size") for b in boxes)
              for k in range(3)]
        # Half sizes of the envelope's bounding box.
        self.half = [(h - l) / 2 for l, h in zip(lo, hi)]
        self.points = trajectory  # [(t, x, y, z)]
        self.route_flags = route_flags(self.points, self.route)

    @property
    def horizontal_half(self):
        return max(self.half[0], self.half[1])

    @property
    def nominal_speed(self):
        length = sum(math.dist(a, b) for a, b in zip(self.route, self.route[1:]))
        return length / (self.eta - self.start_time)

    def segment_speeds(self):
        """(t_begin, t_end, speed) of every segment."""
        out = []
        for a, b in zip(self.points, self.points[1:]):
            out.append((a[0], b[0], math.dist(a[1:], b[1:]) / (b[0] - a[0])))
        return out


def vector(value, size, what):
    if not isinstance(value, list) or len(value) != size:
        raise InputError(f"{what}: expected {size} numbers, got {value!r}")
    return tuple(number(v, what) for v in value)


def route_flags(points, route):
    """True for the trajectory points that are the route's waypoints, matched
    in order (docs/FORMATS.md: a resolution may add points, never skip one)."""
    flags = []
    k = 0
    for p in points:
        if k < len(route) and math.dist(p[1:], route[k]) <= 1e-6:
            flags.append(True)
            k += 1
        else:
            flags.append(False)
    return flags


def load(scenario_path, solution_path):
    scenario = plotlib.read_json(scenario_path)
    solution = plotlib.read_json(solution_path)
    try:
        specs = scenario["uavs"]
        workspace = (vector(scenario["workspace"]["min"], 3, f"{scenario_path}: workspace.min"),
                     vector(scenario["workspace"]["max"], 3, f"{scenario_path}: workspace.max"))
    except (KeyError, TypeError) as e:
        raise InputError(f"{scenario_path}: missing or wrongly typed field {e}")
    if not isinstance(specs, list) or not specs:
        raise InputError(f"{scenario_path}: uavs: no UAVs")
    try:
        trajectories = {str(u["id"]): u["trajectory"] for u in solution["uavs"]}
    except (KeyError, TypeError) as e:
        raise InputError(f"{solution_path}: missing or wrongly typed field {e}")
    uavs = []
    for spec in specs:
        try:
            uid = str(spec["id"])
            if uid not in trajectories:
                raise InputError(f"{solution_path}: no trajectory for UAV {uid}")
            points = [vector(p, 4, f"{solution_path}: UAV {uid}: trajectory point") for p in trajectories[uid]]
            if len(points) < 2:
                raise InputError(f"{solution_path}: UAV {uid}: trajectory: fewer than 2 points")
            if any(b[0] <= a[0] for a, b in zip(points, points[1:])):
                raise InputError(f"{solution_path}: UAV {uid}: trajectory: times not strictly increasing")
            uavs.append(Uav(spec, points, scenario_path))
        except (KeyError, TypeError) as e:
            raise InputError(f"{scenario_path}: missing or wrongly typed field {e}")
    index = {u.id: i for i, u in enumerate(uavs)}
    conflicts = []
    for c in solution.get("conflicts", []) or []:
        try:
            a, b = index[str(c["a"])], index[str(c["b"])]
            conflicts.append((min(a, b), max(a, b), number(c["t_begin"], "t_begin"), number(c["t_end"], "t_end")))
        except (KeyError, TypeError):
            raise InputError(f"{solution_path}: conflicts: bad entry {c!r}")
    presence = scenario.get("presence", "always")
    return uavs, workspace, presence, conflicts, str(scenario.get("name", os.path.basename(scenario_path)))


def positions(np, uav, times, presence):
    """Positions at the given times (n x 3); NaN outside the trajectory when
    the scenario says UAVs are present only in flight."""
    t = np.array([p[0] for p in uav.points])
    xyz = np.array([p[1:] for p in uav.points])
    out = np.stack([np.interp(times, t, xyz[:, k]) for k in range(3)], axis=1)
    if presence == "in_flight":
        out[(times < t[0]) | (times > t[-1])] = np.nan
    return out


def draw_top(plt, uavs, workspace, colours, name):
    fig, ax = plt.subplots(figsize=(8.5, 6.5))
    lo, hi = workspace
    ax.add_patch(plt.Rectangle(lo[:2], hi[0] - lo[0], hi[1] - lo[1], fill=False, edgecolor="0.6", linewidth=1))
    for uav, c in zip(uavs, colours):
        ax.plot([p[0] for p in uav.route], [p[1] for p in uav.route], "--", color=c, alpha=0.35, linewidth=1)
        xs, ys = [p[1] for p in uav.points], [p[2] for p in uav.points]
        ax.plot(xs, ys, "-", color=c, linewidth=1.8, label=uav.id)
        draw_markers(ax, uav, c, lambda p: (p[1], p[2]))
        ax.annotate(uav.id, (xs[0], ys[0]), textcoords="offset points", xytext=(5, 5), color=c, fontsize=9)
        if len(xs) >= 2:
            ax.annotate("", xy=(xs[-1], ys[-1]), xytext=(xs[-2], ys[-2]),
                        arrowprops=dict(arrowstyle="->", color=c, lw=1.5))
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.3, hi[0] + 0.3)
    ax.set_ylim(lo[1] - 0.3, hi[1] + 0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{name}: top view")
    add_marker_legend(plt, ax, outside=True)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def draw_markers(ax, uav, colour, xy):
    route = [xy(p) for p, f in zip(uav.points, uav.route_flags) if f]
    added = [xy(p) for p, f in zip(uav.points, uav.route_flags) if not f]
    if route:
        ax.plot(*zip(*route), "o", color=colour, markersize=6, linestyle="none")
    if added:
        ax.plot(*zip(*added), "D", markerfacecolor="white", markeredgecolor=colour, markersize=5,
                linestyle="none")


def add_marker_legend(plt, ax, outside=False):
    from matplotlib.lines import Line2D
    handles, labels = ax.get_legend_handles_labels()
    handles += [Line2D([], [], marker="o", color="0.3", linestyle="none", markersize=6),
                Line2D([], [], marker="D", markerfacecolor="white", markeredgecolor="0.3", linestyle="none",
                       markersize=5),
                Line2D([], [], color="0.3", linestyle="--", alpha=0.5)]
    labels += ["route waypoint", "added waypoint", "route"]
    if outside:
        ax.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    else:
        ax.legend(handles, labels, fontsize=8, loc="best", framealpha=0.85)


def draw_3d(plt, uavs, workspace, colours, name):
    fig = plt.figure(figsize=(8, 6.5))
    ax = fig.add_subplot(projection="3d")
    lo, hi = workspace
    for uav, c in zip(uavs, colours):
        ax.plot([p[0] for p in uav.route], [p[1] for p in uav.route], [p[2] for p in uav.route], "--",
                color=c, alpha=0.35, linewidth=1)
        ax.plot([p[1] for p in uav.points], [p[2] for p in uav.points], [p[3] for p in uav.points], "-",
                color=c, linewidth=1.8, label=uav.id)
        route = [p for p, f in zip(uav.points, uav.route_flags) if f]
        added = [p for p, f in zip(uav.points, uav.route_flags) if not f]
        if route:
            ax.scatter([p[1] for p in route], [p[2] for p in route], [p[3] for p in route], color=c, s=25,
                       depthshade=False)
        if added:
            ax.scatter([p[1] for p in added], [p[2] for p in added], [p[3] for p in added], marker="D",
                       facecolors="white", edgecolors=[c], s=20, depthshade=False)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    # True x:y proportions; height doubled (but never taller than wide) so
    # altitude changes stay visible in a flat workspace.
    span = [h - l for l, h in zip(lo, hi)]
    ax.set_box_aspect((span[0], span[1], min(2 * span[2], max(span[0], span[1]))))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"{name}: trajectories")
    add_marker_legend(plt, ax)
    fig.tight_layout()
    return fig


def draw_altitude_speed(plt, uavs, colours, name):
    fig, (az, av) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for uav, c in zip(uavs, colours):
        ts, zs = [p[0] for p in uav.points], [p[3] for p in uav.points]
        az.plot(ts, zs, "-", color=c, linewidth=1.6, label=uav.id)
        draw_markers(az, uav, c, lambda p: (p[0], p[3]))
        segs = uav.segment_speeds()
        st = [s[0] for s in segs] + [segs[-1][1]]
        sv = [s[2] for s in segs] + [segs[-1][2]]
        av.step(st, sv, where="post", color=c, linewidth=1.6, label=uav.id)
        av.plot([uav.start_time, uav.eta], [uav.nominal_speed] * 2, ":", color=c, linewidth=1)
    bounds = {(u.speed_min, u.speed_max) for u in uavs}
    for lo, hi in bounds:
        for v in (lo, hi):
            av.axhline(v, color="k", linestyle="--", linewidth=0.8)
    az.set_ylabel("altitude z (m)")
    az.set_title(f"{name}: altitude and speed against time")
    az.grid(alpha=0.3)
    add_marker_legend(plt, az)
    av.set_xlabel("time (s)")
    av.set_ylabel("speed (m/s)")
    av.grid(alpha=0.3)
    from matplotlib.lines import Line2D
    av.legend([Line2D([], [], color="0.3", linestyle=":"), Line2D([], [], color="k", linestyle="--")],
              ["nominal speed", "speed bounds"], fontsize=8, loc="best")
    fig.tight_layout()
    return fig


def draw_separation(plt, np, uavs, presence, conflicts, name):
    t0 = min(u.points[0][0] for u in uavs)
    t1 = max(u.points[-1][0] for u in uavs)
    breaks = [p[0] for u in uavs for p in u.points]
    times = np.unique(np.concatenate([np.linspace(t0, t1, SAMPLES), np.array(breaks)]))
    pos = [positions(np, u, times, presence) for u in uavs]
    pairs = []
    for a in range(len(uavs)):
        for b in range(a + 1, len(uavs)):
            d = np.abs(pos[a] - pos[b])
            horizontal = np.maximum(d[:, 0], d[:, 1])
            vertical = d[:, 2]
            s_h = uavs[a].horizontal_half + uavs[b].horizontal_half
            s_v = uavs[a].half[2] + uavs[b].half[2]
            with np.errstate(invalid="ignore"):
                closeness = np.nanmin(np.maximum(horizontal / s_h, vertical / s_v)) if s_h > 0 and s_v > 0 else 0
            pairs.append((closeness, a, b, horizontal, vertical, s_h, s_v))
    shown = sorted(pairs, key=lambda p: p[0])[:MAX_PAIR_ROWS]
    shown.sort(key=lambda p: (p[1], p[2]))
    rows = len(shown)
    fig, axes = plt.subplots(rows, 2, figsize=(11, 1.9 * rows + 1.0), sharex=True, squeeze=False)
    for row, (_, a, b, horizontal, vertical, s_h, s_v) in enumerate(shown):
        label = f"{uavs[a].id}-{uavs[b].id}"
        for col, (values, minimum, what) in enumerate(((horizontal, s_h, "horizontal"), (vertical, s_v, "vertical"))):
            ax = axes[row][col]
            ax.plot(times, values, color="tab:blue", linewidth=1.3)
            ax.axhline(minimum, color="tab:green", linestyle="--", linewidth=1.2)
            for ca, cb, tb, te in conflicts:
                if (ca, cb) == (a, b):
                    ax.axvspan(tb, te, color="tab:red", alpha=0.2, linewidth=0)
            top = np.nanmax(values) if np.any(np.isfinite(values)) else minimum
            ax.set_ylim(0, max(top, minimum) * 1.08 + 1e-9)
            ax.set_ylabel(f"{label}\n{what} (m)", fontsize=8)
            ax.grid(alpha=0.3)
    axes[0][0].set_title("horizontal separation max(|dx|, |dy|)", fontsize=10)
    axes[0][1].set_title("vertical separation |dz|", fontsize=10)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    note = "" if len(pairs) == rows else f" ({rows} closest of {len(pairs)} pairs)"
    fig.suptitle(f"{name}: separation of each pair{note}\n"
                 "dashed: minimum separation of the envelopes' bounding boxes (a multi-box envelope may pass "
                 "below both at once without conflict); red: the solution's conflicts", fontsize=9)
    # Room above the panels for the two-line title.
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.55 / fig.get_figheight()))
    return fig


def main(argv):
    ap = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("solution")
    ap.add_argument("--out", default=".")
    a = ap.parse_args(argv)
    try:
        uavs, workspace, presence, conflicts, name = load(a.scenario, a.solution)
        try:
            os.makedirs(a.out, exist_ok=True)
        except OSError as e:
            raise InputError(f"{a.out}: cannot create the folder: {e.strerror}")
    except InputError as e:
        return plotlib.fail(PROGRAM, str(e))
    plt = plotlib.pyplot()
    import numpy as np
    colours = plotlib.colours(len(uavs))
    out = plotlib.StagedOutput(a.out)
    try:
        out.save_figure(draw_top(plt, uavs, workspace, colours, name), "top.png")
        out.save_figure(draw_3d(plt, uavs, workspace, colours, name), "3d.png")
        out.save_figure(draw_altitude_speed(plt, uavs, colours, name), "altitude-speed.png")
        if len(uavs) >= 2:
            out.save_figure(draw_separation(plt, np, uavs, presence, conflicts, name), "separation.png")
        written = [final for _, final in out.staged]
        out.commit()
    except OSError as e:
        out.discard()
        return plotlib.fail(PROGRAM, f"{a.out}: cannot write: {e.strerror}")
    finally:
        out.discard()
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
