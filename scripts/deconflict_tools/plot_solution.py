"""Pictures of one solution of a deconfliction scenario (the paper's Figs. 9-13).

usage: python3 -m deconflict_tools.plot_solution SCENARIO SOLUTION [--out DIR] [--margins FILE]

Writes into DIR (default: the current folder):
  top.png             top view (x, y) of every trajectory in the workspace, the
                      route waypoints as filled circles, the points a
                      resolution added as hollow diamonds, the route dashed;
  3d.png              the same in 3D;
  altitude-speed.png  altitude and speed against time, with the speed bounds
                      and each UAV's nominal speed;
  separation.png      (with --margins) the least separation margin over all
                      pairs against time, then that of the closest pairs, with
                      the solution's conflict intervals shaded.

Legends sit outside the axes; above 12 UAVs the UAVs are told apart by a
colour bar (scenario order) instead of a legend entry each.

The margins file is what `deconflict plot` hands over, worked out by the
library (detectors/separation.hpp): a pair's margin is the least, over its
box pairs, of max over axes (|d| - H), negative exactly while the two
envelopes overlap (a conflict). {"reach": R, "margins": {"times", "worst",
"worst_a", "worst_b", "pairs": [{"a", "b", "least", "margin"}]}}; margins
above R were not examined.

Bad input: one line on stderr, exit status 2, no file written.
"""
import argparse
import math
import os
import sys

from deconflict_tools import files, plots
from deconflict_tools.files import InputError, number

PROGRAM = "deconflict_tools.plot_solution"
MAX_PAIR_ROWS = 10  # more pairs than this: only the closest ones are drawn
MAX_LEGEND_UAVS = 12  # more UAVs than this: a colour bar instead of legend entries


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
    scenario = files.read_json(scenario_path)
    solution = files.read_json(solution_path)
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


def viridis(n):
    import matplotlib
    cmap = matplotlib.colormaps["viridis"]
    return [cmap(i / (n - 1)) for i in range(n)]


def many(uavs):
    return len(uavs) > MAX_LEGEND_UAVS


def line_width(uavs):
    """Thinner lines as UAVs get more, so that 100 of them stay apart."""
    return 1.8 if not many(uavs) else max(0.6, 1.8 * (MAX_LEGEND_UAVS / len(uavs)) ** 0.5)


def uav_key(plt, fig, axes, uavs, colours, extra_handles=(), extra_labels=()):
    """The key to the UAVs' colours beside the axes: a legend entry per UAV
    (and the extra ones), or above MAX_LEGEND_UAVS a colour bar of the
    scenario order beside a legend of the extra entries only."""
    if not many(uavs):
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], color=c, linewidth=1.8) for c in colours] + list(extra_handles)
        labels = [u.id for u in uavs] + list(extra_labels)
        fig.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(0.80, 0.97), frameon=False)
        fig.subplots_adjust(right=0.78)
        return
    import matplotlib
    mappable = matplotlib.cm.ScalarMappable(norm=matplotlib.colors.Normalize(0, len(uavs) - 1),
                                            cmap=matplotlib.colormaps["viridis"])
    bar = fig.colorbar(mappable, ax=axes, fraction=0.035, pad=0.02)
    bar.set_label(f"UAV, in scenario order ({uavs[0].id} … {uavs[-1].id})", fontsize=8)
    if extra_handles:
        fig.legend(list(extra_handles), list(extra_labels), fontsize=8, loc="lower center", ncol=len(extra_labels),
                   bbox_to_anchor=(0.45, 0.0), frameon=False)


def marker_handles():
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], marker="o", color="0.3", linestyle="none", markersize=6),
               Line2D([], [], marker="D", markerfacecolor="white", markeredgecolor="0.3", linestyle="none",
                      markersize=5),
               Line2D([], [], color="0.3", linestyle="--", alpha=0.5)]
    return handles, ["route waypoint", "added waypoint", "route"]


def draw_top(plt, uavs, workspace, colours, name):
    fig, ax = plt.subplots(figsize=(9.5, 6.5))
    lo, hi = workspace
    width = line_width(uavs)
    ax.add_patch(plt.Rectangle(lo[:2], hi[0] - lo[0], hi[1] - lo[1], fill=False, edgecolor="0.6", linewidth=1))
    for uav, c in zip(uavs, colours):
        ax.plot([p[0] for p in uav.route], [p[1] for p in uav.route], "--", color=c, alpha=0.35, linewidth=1)
        xs, ys = [p[1] for p in uav.points], [p[2] for p in uav.points]
        ax.plot(xs, ys, "-", color=c, linewidth=width)
        if not many(uavs):
            draw_markers(ax, uav, c, lambda p: (p[1], p[2]))
            ax.annotate(uav.id, (xs[0], ys[0]), textcoords="offset points", xytext=(5, 5), color=c, fontsize=9)
        if len(xs) >= 2:
            ax.annotate("", xy=(xs[-1], ys[-1]), xytext=(xs[-2], ys[-2]),
                        arrowprops=dict(arrowstyle="->", color=c, lw=min(1.5, width)))
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.3, hi[0] + 0.3)
    ax.set_ylim(lo[1] - 0.3, hi[1] + 0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{name}: top view")
    ax.grid(alpha=0.3)
    handles, labels = marker_handles()
    uav_key(plt, fig, ax, uavs, colours, *(marker_handles() if not many(uavs) else ([handles[2]], [labels[2]])))
    return fig


def draw_markers(ax, uav, colour, xy):
    route = [xy(p) for p, f in zip(uav.points, uav.route_flags) if f]
    added = [xy(p) for p, f in zip(uav.points, uav.route_flags) if not f]
    if route:
        ax.plot(*zip(*route), "o", color=colour, markersize=6, linestyle="none")
    if added:
        ax.plot(*zip(*added), "D", markerfacecolor="white", markeredgecolor=colour, markersize=5,
                linestyle="none")


def draw_3d(plt, uavs, workspace, colours, name):
    fig = plt.figure(figsize=(9.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    lo, hi = workspace
    width = line_width(uavs)
    for uav, c in zip(uavs, colours):
        ax.plot([p[0] for p in uav.route], [p[1] for p in uav.route], [p[2] for p in uav.route], "--",
                color=c, alpha=0.35, linewidth=1)
        ax.plot([p[1] for p in uav.points], [p[2] for p in uav.points], [p[3] for p in uav.points], "-",
                color=c, linewidth=width)
        if many(uavs):
            continue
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
    handles, labels = marker_handles()
    uav_key(plt, fig, ax, uavs, colours, *(marker_handles() if not many(uavs) else ([handles[2]], [labels[2]])))
    return fig


def draw_altitude_speed(plt, uavs, colours, name):
    """Altitude, speed, and speed minus the nominal speed: flown speeds that
    keep to the nominal one would hide it (and each other); their difference
    sits on 0, so every change of speed stands out."""
    fig, (az, av, ad) = plt.subplots(3, 1, figsize=(10, 8.5), sharex=True)
    width = line_width(uavs)
    for uav, c in zip(uavs, colours):
        ts, zs = [p[0] for p in uav.points], [p[3] for p in uav.points]
        az.plot(ts, zs, "-", color=c, linewidth=width)
        if not many(uavs):
            draw_markers(az, uav, c, lambda p: (p[0], p[3]))
        segs = uav.segment_speeds()
        st = [s[0] for s in segs] + [segs[-1][1]]
        sv = [s[2] for s in segs] + [segs[-1][2]]
        av.plot([uav.start_time, uav.eta], [uav.nominal_speed] * 2, ":", color="0.45", linewidth=1.0, zorder=1)
        av.step(st, sv, where="post", color=c, linewidth=width, alpha=0.85, zorder=2)
        ad.step(st, [v - uav.nominal_speed for v in sv], where="post", color=c, linewidth=width, alpha=0.85)
    bounds = {(u.speed_min, u.speed_max) for u in uavs}
    for lo, hi in bounds:
        for v in (lo, hi):
            av.axhline(v, color="k", linestyle="--", linewidth=0.8)
    ad.axhline(0, color="k", linewidth=0.8)
    az.set_ylabel("altitude z (m)")
    az.set_title(f"{name}: altitude and speed against time")
    av.set_ylabel("speed (m/s)")
    ad.set_ylabel("speed − nominal\n(m/s)")
    ad.set_xlabel("time (s)")
    for ax in (az, av, ad):
        ax.grid(alpha=0.3)
    from matplotlib.lines import Line2D
    extra = [Line2D([], [], color="0.45", linestyle=":"), Line2D([], [], color="k", linestyle="--")]
    uav_key(plt, fig, [az, av, ad], uavs, colours, extra, ["nominal speed", "speed bounds"])
    return fig


def read_margins(path, count):
    """The margins file of `deconflict plot` (see the module's docstring)."""
    data = files.read_json(path)
    try:
        reach = number(data["reach"], f"{path}: reach")
        m = data["margins"]
        times = [number(t, f"{path}: times") for t in m["times"]]
        worst = [number(v, f"{path}: worst") for v in m["worst"]]
        pairs = []
        for p in m["pairs"]:
            a, b = int(p["a"]), int(p["b"])
            if not (0 <= a < b < count):
                raise InputError(f"{path}: pairs: UAV index out of range")
            values = [math.nan if v is None else number(v, f"{path}: margin") for v in p["margin"]]
            if len(values) != len(times):
                raise InputError(f"{path}: pairs: {len(values)} margins for {len(times)} instants")
            pairs.append((a, b, number(p["least"], f"{path}: least"), values))
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(f"{path}: missing or wrongly typed field {e}")
    if len(worst) != len(times):
        raise InputError(f"{path}: {len(worst)} worst margins for {len(times)} instants")
    return reach, times, worst, pairs


def draw_separation(plt, uavs, conflicts, margins, name):
    reach, times, worst, pairs = margins
    shown = sorted(pairs, key=lambda p: p[2])[:MAX_PAIR_ROWS]
    rows = 1 + len(shown)
    fig, axes = plt.subplots(rows, 1, figsize=(10, 1.7 * rows + 1.2), sharex=True, squeeze=False)
    axes = [row[0] for row in axes]

    def panel(ax, values, spans, label):
        ax.plot(times, values, color="tab:blue", linewidth=1.3)
        ax.axhline(0, color="tab:red", linewidth=1.0)
        for tb, te in spans:
            ax.axvspan(tb, te, color="tab:red", alpha=0.2, linewidth=0)
        # Up to the reach: farther is not close, and would squash what is.
        finite = [v for v in values if math.isfinite(v)]
        top = min(max(finite + [0.1]), reach)
        bottom = min(finite + [0.0])
        ax.set_ylim(bottom - 0.08 * (top - bottom), top + 0.08 * (top - bottom))
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)

    panel(axes[0], worst, [(c[2], c[3]) for c in conflicts], "least over\nall pairs (m)")
    axes[0].set_title(f"least margin over all pairs (margins above {reach:g} m not examined)", fontsize=9)
    for ax, (a, b, _, values) in zip(axes[1:], shown):
        panel(ax, values, [(c[2], c[3]) for c in conflicts if (c[0], c[1]) == (a, b)],
              f"{uavs[a].id}-{uavs[b].id}\n(m)")
    axes[-1].set_xlabel("time (s)")
    note = f"the {len(shown)} pairs that come closest" if shown else f"no pair comes within {reach:g} m"
    fig.suptitle(f"{name}: separation margin against time; {note}\n"
                 "margin: how far the envelopes are from overlapping on their most separated axis, "
                 "negative while they overlap (red: the solution's conflicts)", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.55 / fig.get_figheight()))
    return fig


def main(argv):
    ap = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("solution")
    ap.add_argument("--out", default=".")
    ap.add_argument("--margins", help="separation margins over time, as `deconflict plot` writes them")
    a = ap.parse_args(argv)
    try:
        uavs, workspace, presence, conflicts, name = load(a.scenario, a.solution)
        margins = read_margins(a.margins, len(uavs)) if a.margins else None
        try:
            os.makedirs(a.out, exist_ok=True)
        except OSError as e:
            raise InputError(f"{a.out}: cannot create the folder: {e.strerror}")
    except InputError as e:
        return files.fail(PROGRAM, str(e))
    plt = plots.pyplot()
    # Above MAX_LEGEND_UAVS the colour bar is the key: the colours follow it.
    colours = plots.colours(len(uavs)) if not many(uavs) else viridis(len(uavs))
    out = files.StagedOutput(a.out)
    try:
        out.save_figure(draw_top(plt, uavs, workspace, colours, name), "top.png")
        out.save_figure(draw_3d(plt, uavs, workspace, colours, name), "3d.png")
        out.save_figure(draw_altitude_speed(plt, uavs, colours, name), "altitude-speed.png")
        if margins and len(uavs) >= 2:
            out.save_figure(draw_separation(plt, uavs, conflicts, margins, name), "separation.png")
        written = [final for _, final in out.staged]
        out.commit()
    except OSError as e:
        out.discard()
        return files.fail(PROGRAM, f"{a.out}: cannot write: {e.strerror}")
    finally:
        out.discard()
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
