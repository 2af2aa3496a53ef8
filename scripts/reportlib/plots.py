"""The plots of one run (top-down trajectory, clearance, decisions, stage timing,
exploration) and of all runs (overview), each with a title, axes with units and a
legend or colour bar. They draw what the run folders and the summary hold; the
thresholds they mark are the run's own (metrics.json) or the registry's defaults.
"""

import math
import os
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

# The decision strip's colours by decisions.csv's decision (dropped: a lost frame); any
# other decision gets OTHER_COLOUR under its own name.
DECISION_COLOURS = {"continue": "#4caf50", "avoid": "#ff9800", "brake": "#d32f2f", "dropped": "#9e9e9e"}
OTHER_COLOUR = "#6a1b9a"
RESULT_COLOURS = {"pass": "#43a047", "fail": "#e53935", "reference": "#90a4ae"}

# ---------------------------------------------------------------- geometry for the top-down view


def shape_points(ob, n=48):
    """Points on the surface of a collision geom in the world [m] (N x 3), or None for
    types with no footprint (planes). Sizes are MuJoCo's: half-lengths and radii."""
    size = np.asarray(ob.get("size", [0, 0, 0]), dtype=float)
    pos = np.asarray(ob.get("pos", [0, 0, 0]), dtype=float)
    rot = np.asarray(ob.get("rot", [1, 0, 0, 0, 1, 0, 0, 0, 1]), dtype=float).reshape(3, 3)
    kind = ob.get("type")
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)
    if kind in ("box", "mesh"):  # a mesh is given by its bounding box's half-sizes
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
    elif kind in ("sphere", "ellipsoid"):
        radii = np.full(3, size[0]) if kind == "sphere" else size
        el = np.linspace(-math.pi / 2, math.pi / 2, 13)
        local = np.concatenate([ring * math.cos(e) + [0, 0, math.sin(e)] for e in el]) * radii
    elif kind == "cylinder":
        local = np.concatenate([ring * size[0] + [0, 0, z] for z in (-size[1], size[1])])
    elif kind == "capsule":
        el = np.linspace(-math.pi / 2, math.pi / 2, 13)
        ball = np.concatenate([ring * math.cos(e) + [0, 0, math.sin(e)] for e in el]) * size[0]
        local = np.concatenate([ball + [0, 0, z] for z in (-size[1], size[1])])
    else:
        return None
    return local @ rot.T + pos


def convex_hull(p):
    """Convex hull of 2D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(set(map(tuple, np.round(p, 6))))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for q in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def dilate(mask):
    """mask with each True sample's neighbours set, so one-sample segments still draw."""
    out = mask.copy()
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    return out


def at_times(run, t):
    """Drone x, y at times t, interpolated from trajectory.csv."""
    tr = run.traj
    return np.interp(t, tr["t"], tr["px"]), np.interp(t, tr["t"], tr["py"])


def decisions(run):
    """(t, kind) of every perception frame; kind 'dropped' for lost frames."""
    d = run.dec
    if d is None or len(d["t"]) == 0:
        return np.zeros(0), []
    kinds = ["dropped" if dr == 1 else k for dr, k in zip(d["dropped"], d["decision"])]
    return d["t"], kinds


# ---------------------------------------------------------------- plots


WRITTEN = set()  # plot files this report wrote (the stale-plot cleanup keeps exactly these)


def save(fig, path, tight=False):
    """Saves a figure atomically (temporary file, then rename) and closes it; tight: cropped
    to what is drawn, legends outside the axes included."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=100, **({"bbox_inches": "tight", "pad_inches": 0.1} if tight else {}))
    plt.close(fig)
    os.replace(tmp, path)
    WRITTEN.add(os.path.basename(path))


def view_box(run, t_dec, kinds):
    """(x0, x1, y0, y1) [m]: the flown and reference paths and the avoid setpoints, with a margin."""
    tr, d = run.traj, run.dec
    xs, ys = [tr["px"], tr["ref_px"]], [tr["py"], tr["ref_py"]]
    if len(t_dec):
        avoid = np.array([k == "avoid" for k in kinds])
        if avoid.any():
            xs.append(d["setpoint_x"][avoid])
            ys.append(d["setpoint_y"][avoid])
    allx, ally = np.concatenate(xs), np.concatenate(ys)
    allx, ally = allx[np.isfinite(allx)], ally[np.isfinite(ally)]
    if not len(allx) or not len(ally):  # a run that diverged at once
        allx = ally = np.zeros(1)
    margin = 2.5
    return allx.min() - margin, allx.max() + margin, ally.min() - margin, ally.max() + margin


def draw_obstacles(ax, run, box):
    """The obstacles' footprints: solid if their height range meets the flown altitudes,
    faint if not, hatched if they move. Returns notes for the caption."""
    x0, x1, y0, y1 = box
    z_lo, z_hi = np.nanmin(run.traj["pz"]) - 0.5, np.nanmax(run.traj["pz"]) + 0.5
    notes, moving_notes, labels = [], [], set()
    outside = planes = 0
    for ob in run.obstacles:
        if ob.get("plane"):
            planes += 1
            continue
        pts = shape_points(ob)
        if pts is None:
            notes.append(f"{ob.get('geom') or 'a geom'} ({ob.get('type')}) has no footprint drawn")
            continue
        hull = convex_hull(pts[:, :2])
        name = ob.get("geom") or f"({ob.get('type')})"
        moving = bool(ob.get("moving"))
        off_view = hull[:, 0].max() < x0 or hull[:, 0].min() > x1 or hull[:, 1].max() < y0 or hull[:, 1].min() > y1
        if moving:
            p = ob.get("pos", [math.nan] * 3)
            moving_notes.append(f"{name} moves (events throw or teleport it): drawn at its listed t = 0 pose "
                                f"({p[0]:.1f}, {p[1]:.1f}, {p[2]:.1f}) m" + (", outside this view" if off_view else ""))
        if off_view:
            outside += 1
            continue
        in_band = pts[:, 2].max() >= z_lo and pts[:, 2].min() <= z_hi
        if moving:
            style = dict(facecolor="#ffe0b2", edgecolor="#e65100", hatch="//", linestyle="--", lw=1.2, zorder=2.2)
            label = "moving obstacle (t = 0 pose)"
        elif in_band:
            style = dict(facecolor="#6d4c41", edgecolor="#3e2723", alpha=0.9, lw=1, zorder=2.1)
            label = "obstacle at flight altitude"
        else:
            style = dict(facecolor="#a5d6a7", edgecolor="#2e7d32", alpha=0.35, lw=0.8, linestyle=":", zorder=2)
            label = "obstacle above/below the flown altitudes"
        ax.add_patch(Polygon(hull, closed=True, label=None if label in labels else label, **style))
        labels.add(label)
    if moving_notes:
        ax.text(0.01, 0.01, "\n".join(textwrap.fill(n, 60) for n in moving_notes), transform=ax.transAxes,
                fontsize=7, va="bottom", ha="left", color="#e65100",
                bbox=dict(facecolor="white", edgecolor="#e65100", alpha=0.85), zorder=8)
    if planes:
        moving_notes.append(f"{planes} plane geom{'s' if planes > 1 else ''} (ground) not drawn")
    if outside:
        moving_notes.append(f"{outside} obstacle{'s' if outside > 1 else ''} outside this view")
    return notes + moving_notes


def draw_flight(ax, run, t_dec, kinds):
    """The reference and flown paths, near-miss segments, avoid and brake decisions with the
    avoid setpoints, collisions, start and goal."""
    tr, d = run.traj, run.dec
    px, py, rx, ry = tr["px"], tr["py"], tr["ref_px"], tr["ref_py"]
    ax.plot(rx, ry, color="#1565c0", lw=1, ls="--", label="reference", zorder=3)
    ax.plot(px, py, color="#212121", lw=1.6, label="flown (CoM)", zorder=4)
    if run.clear is not None and len(run.clear["t"]):
        c = np.interp(tr["t"], run.clear["t"], np.nan_to_num(run.clear["clearance_m"], nan=np.inf))
        near = dilate(c < run.near_miss_m)
        if near.any():
            # A wide halo under the path, so the decision markers on it do not hide it.
            ax.plot(np.where(near, px, np.nan), np.where(near, py, np.nan), color="#e53935", lw=9, alpha=0.6,
                    solid_capstyle="round", zorder=3.5, label=f"near miss (clearance < {run.near_miss_m:g} m)")
    kinds_arr = np.array(kinds, dtype=object)
    for kind, marker, colour in (("avoid", "^", "#ff9800"), ("brake", "s", "#d32f2f")):
        sel = kinds_arr == kind if len(kinds) else np.zeros(0, dtype=bool)
        if not sel.any():
            continue
        qx, qy = at_times(run, t_dec[sel])
        ax.scatter(qx, qy, marker=marker, s=16, color=colour, edgecolor="black", lw=0.3, zorder=6,
                   label=f"{kind} decision ({int(sel.sum())})")
        if kind == "avoid":
            sx, sy = d["setpoint_x"][sel], d["setpoint_y"][sel]
            for a, b, u, v in zip(qx, qy, sx, sy):
                ax.plot([a, u], [b, v], color="#ff9800", lw=0.5, alpha=0.35, zorder=5)
            ax.scatter(sx, sy, marker="x", s=14, color="#0277bd", lw=1, zorder=6, label="avoid setpoint")
    for i, col in enumerate(run.m("collisions", []) or []):
        cx, cy = at_times(run, np.array([col.get("time_s", 0.0)]))
        ax.scatter(cx, cy, marker="X", s=140, color="black", zorder=7, label="collision" if i == 0 else None)
    ax.scatter(px[:1], py[:1], marker="o", s=60, color="#43a047", edgecolor="black", zorder=7, label="start")
    ax.scatter(rx[-1:], ry[-1:], marker="*", s=140, color="#fdd835", edgecolor="black", zorder=7,
               label="goal (reference end)")


def plot_topdown(run, path):
    """Top-down (x-y) view: obstacles, flown and reference paths, decisions, near misses.
    Returns notes for the caption."""
    t_dec, kinds = decisions(run)
    box = view_box(run, t_dec, kinds)
    x0, x1, y0, y1 = box
    # The figure follows the view's shape (equal axes), within reason; the legend goes beside it.
    fig, ax = plt.subplots(figsize=(8.4, min(5.0, max(2.8, 5.6 * (y1 - y0) / (x1 - x0) + 0.9))))
    notes = draw_obstacles(ax, run, box)
    draw_flight(ax, run, t_dec, kinds)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m] (world)")
    ax.set_ylabel("y [m] (world)")
    ax.set_title(f"{run.name}: top-down trajectory")
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    fig.tight_layout()
    save(fig, path, tight=True)
    return notes


def plot_clearance(run, path):
    """Clearance and CoM-to-obstacle distance over time with the two thresholds."""
    c = run.clear
    fig, ax = plt.subplots(figsize=(7.2, 3.8))
    t = c["t"]
    clear = c["clearance_m"]
    com = c["com_to_obstacle_m"]
    bubble, recorded = run.recorded("bubble_radius_m")
    nm = run.near_miss_m
    finite = np.concatenate([clear[np.isfinite(clear)], com[np.isfinite(com)]])
    top = min(max(3 * bubble, 4.0), finite.max() * 1.05) if len(finite) else 4.0
    top = max(top, bubble * 1.3)
    ax.plot(t, clear, color="#212121", lw=1.3, label="clearance (vehicle shape to nearest obstacle)")
    ax.plot(t, com, color="#1565c0", lw=1, ls="--", label="CoM to nearest obstacle surface")
    ax.axhline(nm, color="#e53935", lw=1.2, label=f"near-miss threshold {nm:g} m")
    ax.axhline(bubble, color="#ff9800", lw=1.2, ls="-.",
               label=f"safety bubble s = {bubble:g} m" + ("" if recorded else " (default; not in metrics.json)"))
    near = clear < nm
    if near.any():
        ax.fill_between(t, 0, top, where=dilate(near), color="#e53935", alpha=0.15, lw=0, label="near miss")
    ax.set_ylim(0, top)
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("distance [m] (clipped)")
    mc, n = run.metrics.get("min_clearance_m"), run.metrics.get("near_miss_count")
    facts = f"min {mc:.2f} m, {n} near miss{'es' if n != 1 else ''}" if isinstance(mc, (int, float)) and isinstance(
        n, int) else "ground truth"
    ax.set_title(f"{run.name}: clearance over time ({facts})", fontsize=10)
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=7, framealpha=0.85)
    fig.tight_layout()
    save(fig, path)


def plot_explored(run, path):
    """Exploration: the share of the reachable free cells mapped, over time, with the pass threshold."""
    e = run.explored
    fig, ax = plt.subplots(figsize=(7.2, 3.0))
    ax.plot(e["t"], e["explored_fraction"], color="#2e7d32", lw=1.5, label="explored_fraction")
    need = (run.metrics.get("exploration") or {}).get("min_explored_fraction")
    if isinstance(need, (int, float)):
        ax.axhline(need, color="#e53935", lw=1.2, ls="--", label=f"pass threshold {need:g}")
    ax.set_ylim(0, 1)
    ax.set_xlim(e["t"][0] if len(e["t"]) else 0, e["t"][-1] if len(e["t"]) else 1)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("share of reachable free cells known")
    final = run.metrics.get("explored_fraction")
    title = f"{run.name}: exploration" + (f" (final {final:.2f})" if isinstance(final, (int, float)) else "")
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    save(fig, path)


def plot_decisions(run, path):
    """The decision of every perception frame as a coloured strip, with the grid counts below."""
    d = run.dec
    t, kinds = decisions(run)
    fig, (a0, a1) = plt.subplots(2, 1, figsize=(7.2, 3.8), sharex=True, gridspec_kw={"height_ratios": [1, 2.6]})
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.1
    order = list(DECISION_COLOURS) + sorted(set(kinds) - set(DECISION_COLOURS))
    for kind in order:
        spans = [(ti, dt) for ti, k in zip(t, kinds) if k == kind]
        if spans:
            a0.broken_barh(spans, (0, 1), facecolors=DECISION_COLOURS.get(kind, OTHER_COLOUR),
                           label=f"{kind} ({len(spans)})")
    a0.set_yticks([])
    a0.set_ylim(0, 1)
    a0.legend(loc="upper center", bbox_to_anchor=(0.5, -0.05), ncol=4, fontsize=7, frameon=False)
    a0.set_title(f"{run.name}: avoid decision per perception frame")
    for col, colour, label in (("probable", "#d32f2f", "probable objects"), ("improbable", "#616161", "improbable objects"),
                               ("threats", "#ff9800", "threats (probable, inside bubble)")):
        a1.step(t, d[col], where="post", color=colour, lw=1, label=label)
    a1.set_xlabel("time [s]")
    a1.set_ylabel("grid cells (count)")
    a1.grid(True, lw=0.3)
    a1.legend(loc="upper right", fontsize=7, framealpha=0.85)
    a1.set_xlim(t[0], t[-1] + dt)
    fig.tight_layout()
    save(fig, path)


def plot_timing(run, stages, path):
    """Per-stage p50 and p95 [ms] from metrics.json's timing_ms, stages in the pipeline's order
    (the registry's), any other after them."""
    tm = run.m("timing_ms", {})
    names = [s for s in stages if s in tm] + sorted(s for s in tm if s not in stages)
    p50 = [float(tm[s].get("p50", 0)) for s in names]
    p95 = [float(tm[s].get("p95", 0)) for s in names]
    fig, ax = plt.subplots(figsize=(7.2, 3.2))
    y = np.arange(len(names))
    ax.barh(y - 0.2, p50, height=0.4, color="#1565c0", label="p50")
    ax.barh(y + 0.2, p95, height=0.4, color="#90caf9", label="p95")
    for yi, a, b in zip(y, p50, p95):
        ax.text(b, yi + 0.2, f" {b:.2f}", va="center", fontsize=7)
        ax.text(a, yi - 0.2, f" {a:.2f}", va="center", fontsize=7)
    ax.set_yticks(y, names)
    ax.invert_yaxis()
    ax.set_xlim(0, max(p95 + [1e-3]) * 1.18)
    ax.set_xlabel("ms per perception frame (census, match: all pairs; render: all views)")
    rtf, wall = run.metrics.get("real_time_factor"), run.metrics.get("wall_time_s")
    extra = f" (real-time factor {rtf:.2f}, wall {wall:.1f} s)" if isinstance(rtf, (int, float)) and isinstance(
        wall, (int, float)) else ""
    ax.set_title(f"{run.name}: per-stage timing{extra}", fontsize=10)
    ax.grid(True, axis="x", lw=0.3)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    save(fig, path)


def plot_overview(runs, path):
    """All runs: minimum clearance, and real-time factor, from each run's metrics.json."""
    names = [r.name for r in runs]
    y = np.arange(len(runs))
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(10, 0.32 * len(runs) + 1.8), sharey=True)
    mc = [r.metrics.get("min_clearance_m") for r in runs]
    colours = [RESULT_COLOURS.get(r.metrics.get("result"), OTHER_COLOUR) for r in runs]
    a0.barh(y, [v if isinstance(v, (int, float)) else 0 for v in mc], color=colours)
    for yi, v in zip(y, mc):
        a0.text(v if isinstance(v, (int, float)) else 0, yi, f" {v:.2f}" if isinstance(v, (int, float)) else " no obstacles",
                va="center", fontsize=7)
    nm = runs[0].near_miss_m
    a0.axvline(nm, color="#e53935", lw=1, ls="--", label=f"near miss {nm:g} m")
    a0.set_yticks(y, names, fontsize=8)
    a0.invert_yaxis()
    a0.set_xlabel("min clearance [m]")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in RESULT_COLOURS.values()] + \
        [plt.Rectangle((0, 0), 1, 1, color=OTHER_COLOUR)]
    a0.legend(handles + a0.get_legend_handles_labels()[0], list(RESULT_COLOURS) + ["crash or other"] +
              a0.get_legend_handles_labels()[1], fontsize=7, loc="lower right", title="result", title_fontsize=7)
    a0.grid(True, axis="x", lw=0.3)
    rtf = [r.metrics.get("real_time_factor") for r in runs]
    known = [v for v in rtf if isinstance(v, (int, float)) and v > 0]
    a1.barh(y, [v if isinstance(v, (int, float)) and v > 0 else np.nan for v in rtf], color="#1565c0")
    a1.axvline(1.0, color="black", lw=0.8, ls=":", label="real time")
    a1.set_xscale("log")
    if known:
        a1.set_xlim(min(0.5, min(known) / 2), max(known) * 3)
    for yi, v in zip(y, rtf):
        if isinstance(v, (int, float)):
            a1.text(v, yi, f" {v:.2f}", va="center", fontsize=7)
    a1.set_xlabel("real-time factor (sim time / wall time), log scale")
    a1.legend(fontsize=7, loc="lower right")
    a1.grid(True, axis="x", lw=0.3)
    fig.suptitle("All runs: minimum clearance (bar colour: result) and real-time factor", fontsize=10)
    fig.tight_layout()
    save(fig, path)
