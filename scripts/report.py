#!/usr/bin/python3
"""Writes a self-contained HTML report of saa_sim results.

Usage (normally through the wrapper scripts/report, which runs this with /usr/bin/python3):

    /usr/bin/python3 scripts/report.py DIR [--baseline BASE_DIR] [--tolerances FILE]
                                           [--all] [--max-images N] [--by KEY[:BINS]]...
                                           [--gallery N] [--saa-sim PATH]

DIR is a batch output folder (one sub-folder per run, each with its metrics.json)
or a single run folder (metrics.json in DIR itself). Writes

    DIR/report.html    the page, written atomically (temporary file, then rename)
    DIR/report/*.png   its plots, referenced by relative paths

The page loads nothing from the network: CSS and the one small script are inline,
images are the PNGs above and the runs' own diagnostic images (DIR/<run>/images/).

Regression verdicts: with --baseline, `saa_sim regress --baseline BASE --current DIR
--tolerances FILE` runs first (it writes DIR/regress.json; tolerances default to the
repository's results/tolerances.yaml). Without --baseline an existing DIR/regress.json
(as scripts/run leaves) is shown. --baseline needs DIR to be a batch folder.

Detailed plots (top-down trajectory, clearance, decision timeline, stage timing,
diagnostic images) are drawn for repeat 0 of each scenario and for every run that did
not pass or that regressed; every run is in the summary table. --all draws them for
every run. --max-images caps the diagnostic images shown per run [8], picked evenly
over the run; the rest are listed as links.

Timing (wall time, real-time factor, per-stage p50/p95) is read from each run's
metrics.json, never from summary.csv/json.

Campaigns: when DIR has stats.json (`saa_sim summarize` writes it) and its runs include
SAA-off twins or several configurations (or --by is given), a campaign section
shows its groups (rates, Wilson intervals, risk ratio), the configurations side by
side, clearance CDFs with and without SAA (from each run's metrics.json), the envelope
heat map of `saa_sim stats DIR --by KEY[:BINS]` on two drawn keys (--by, once or twice;
by default speed_mps:5 and bearing_deg:6 when drawn, else the first two keys drawn),
the failure taxonomy of each SAA-on group, and a gallery of the SAA-on collisions and
near misses (the first --gallery N [40] detailed), each linking to its run section.

Exit codes: 0 report written, 2 bad usage or unreadable input (the message names it).
"""

import argparse
import csv
import datetime
import html
import json
import math
import os
import socket
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_NEAR_MISS_M = 0.5  # metrics.near_miss_m's default (README)
DEFAULT_BUBBLE_M = 1.5  # saa.avoid.bubble_radius_m's default (README)
DECISION_COLOURS = {"continue": "#4caf50", "avoid": "#ff9800", "brake": "#d32f2f", "dropped": "#9e9e9e"}
STAGES = ["census", "match", "og", "cc", "temporal", "avoid", "render"]  # metrics.json timing_ms order


class InputError(Exception):
    """Bad usage or unreadable input: reported in one line, exit code 2."""


# ---------------------------------------------------------------- reading a run


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read JSON ({e})")


def read_csv(path, text_columns=()):
    """A CSV as {column: numpy float array (NaN where empty)} plus the text columns as lists;
    None when the file does not exist."""
    if not os.path.isfile(path):
        return None
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e})")
    if not rows:
        raise InputError(f"{path}: empty, expected a header line")
    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        cells = [r[i] if i < len(r) else "" for r in body]
        if name in text_columns:
            out[name] = cells
            continue
        try:
            out[name] = np.array([float(c) if c != "" else math.nan for c in cells], dtype=float)
        except ValueError:
            raise InputError(f"{path}: column {name!r} has a non-numeric value")
    return out


class Run:
    """One run folder: its metrics and logs, any of which but metrics.json may be missing."""

    def __init__(self, name, path, rel):
        self.name = name
        self.path = path
        self.rel = rel  # the folder relative to the report's folder, for links
        self.metrics = read_json(os.path.join(path, "metrics.json"))
        if not isinstance(self.metrics, dict):
            raise InputError(f"{os.path.join(path, 'metrics.json')}: expected a JSON object")
        self.mtime = os.path.getmtime(os.path.join(path, "metrics.json"))
        self.traj = read_csv(os.path.join(path, "trajectory.csv"))
        self.clear = read_csv(os.path.join(path, "clearance.csv"), text_columns=("nearest_geom",))
        self.dec = read_csv(os.path.join(path, "decisions.csv"), text_columns=("decision",))
        self.explored = read_csv(os.path.join(path, "explored.csv"))
        obs = os.path.join(path, "obstacles.json")
        self.obstacles = read_json(obs) if os.path.isfile(obs) else []
        img_dir = os.path.join(path, "images")
        self.images = sorted(f for f in os.listdir(img_dir) if f.endswith(".png")) if os.path.isdir(img_dir) else []

    def m(self, key, default=None):
        v = self.metrics.get(key, default)
        return default if v is None else v

    @property
    def repeat(self):
        b = self.metrics.get("batch")
        return b.get("repeat") if isinstance(b, dict) else None

    @property
    def near_miss_m(self):
        return float(self.m("near_miss_m", DEFAULT_NEAR_MISS_M))

    @property
    def batch(self):
        b = self.metrics.get("batch")
        return b if isinstance(b, dict) else {}

    @property
    def group(self):
        """(scenario, config, saa) as stats.json groups it (sim/campaign/group_stats.cc): saa 'on' or 'off'
        from saa_enabled, else from batch.twin."""
        config = self.batch.get("config") if isinstance(self.batch.get("config"), str) else ""
        enabled = self.metrics.get("saa_enabled")
        saa = ("on" if enabled else "off") if isinstance(enabled, bool) else ("off" if self.batch.get("twin") else "on")
        return str(self.metrics.get("scenario", "")), config, saa

    @property
    def drawn(self):
        """{key: value text} of batch.drawn's 'key=value' entries, in drawn order."""
        out = {}
        for d in self.batch.get("drawn") or []:
            if isinstance(d, str) and "=" in d:
                k, v = d.split("=", 1)
                out[k] = v
        return out

    @property
    def campaign_clearance(self):
        """Min clearance as stats.json counts it [m]: 0 for a collision, None for a crash or no obstacle."""
        if self.metrics.get("result") == "crash":
            return None
        if self.metrics.get("collided") is True:
            return 0.0
        v = self.metrics.get("min_clearance_m")
        return max(0.0, float(v)) if isinstance(v, (int, float)) and math.isfinite(v) else None

    @property
    def near_miss(self):
        """A collision, or min clearance under near_miss_m (stats.json's near miss)."""
        c = self.campaign_clearance
        return c is not None and (self.metrics.get("collided") is True or c < self.near_miss_m)

    @property
    def bubble_m(self):
        """(radius, recorded): older metrics.json files lack bubble_radius_m."""
        v = self.metrics.get("bubble_radius_m")
        return (float(v), True) if isinstance(v, (int, float)) else (DEFAULT_BUBBLE_M, False)


def find_runs(folder):
    """(runs, single): the run folders of a batch folder, or the folder itself if it is a run."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder} is not a folder")
    if os.path.isfile(os.path.join(folder, "metrics.json")):
        return [Run(os.path.basename(os.path.abspath(folder)), folder, ".")], True
    names = sorted(n for n in os.listdir(folder) if os.path.isfile(os.path.join(folder, n, "metrics.json")))
    if not names:
        raise InputError(f"{folder} has no metrics.json and no run folders with one "
                         "(expected a batch output folder or a run folder)")
    return [Run(n, os.path.join(folder, n), n) for n in names], False


# ---------------------------------------------------------------- regression verdicts


def load_registry(args):
    """The metric registry (`saa_sim registry`): every metrics.json field, its label and worse direction."""
    if not os.access(args.saa_sim, os.X_OK):
        raise InputError(f"{args.saa_sim} is not an executable (build first, or pass --saa-sim)")
    p = subprocess.run([args.saa_sim, "registry"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise InputError(f"saa_sim registry failed (exit {p.returncode}): {p.stderr.strip()}")
    try:
        return json.loads(p.stdout)
    except ValueError as e:
        raise InputError(f"saa_sim registry printed no JSON ({e})")


def load_regress(args, folder, single):
    """(regress.json contents or None, a note on where it came from)."""
    path = os.path.join(folder, "regress.json")
    if args.baseline:
        if single:
            raise InputError(f"--baseline needs a batch folder, and {folder} is a single run folder")
        if not os.path.isdir(args.baseline):
            raise InputError(f"--baseline {args.baseline} is not a folder")
        tolerances = args.tolerances or os.path.join(REPO, "results", "tolerances.yaml")
        if not os.path.isfile(tolerances):
            raise InputError(f"--tolerances {tolerances} is not a file")
        if not os.access(args.saa_sim, os.X_OK):
            raise InputError(f"{args.saa_sim} is not an executable (build first, or pass --saa-sim)")
        cmd = [args.saa_sim, "regress", "--baseline", args.baseline, "--current", folder, "--tolerances", tolerances]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode not in (0, 1):  # 1 is "regressions found", a result, not an error
            raise InputError(f"saa_sim regress failed (exit {p.returncode}): {p.stderr.strip()}")
        return read_json(path), f"saa_sim regress against {args.baseline}, tolerances {tolerances}"
    if args.tolerances:
        raise InputError("--tolerances needs --baseline")
    if os.path.isfile(path):
        return read_json(path), f"the existing {path}"
    return None, ""


def regress_by_run(regress):
    """{run: {metric: row}} from regress.json's rows."""
    out = {}
    for row in (regress or {}).get("rows", []):
        out.setdefault(row.get("run"), {})[row.get("metric")] = row
    return out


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


def plot_topdown(run, path):
    """Top-down (x-y) view: obstacles, flown and reference paths, decisions, near misses.
    Returns notes for the caption."""
    notes = []
    tr = run.traj
    px, py = tr["px"], tr["py"]
    rx, ry = tr["ref_px"], tr["ref_py"]
    xs, ys = [px, rx], [py, ry]
    t_dec, kinds = decisions(run)
    d = run.dec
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
    x0, x1 = allx.min() - margin, allx.max() + margin
    y0, y1 = ally.min() - margin, ally.max() + margin
    # The figure follows the view's shape (equal axes), within reason; the legend goes below.
    fig, ax = plt.subplots(figsize=(8.4, min(5.0, max(2.8, 5.6 * (y1 - y0) / (x1 - x0) + 0.9))))

    # Obstacles: solid if their height range meets the flown altitudes, faint if not.
    z_lo, z_hi = np.nanmin(tr["pz"]) - 0.5, np.nanmax(tr["pz"]) + 0.5
    outside = planes = 0
    labels = set()
    moving_notes = []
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
                                f"({p[0]:.1f}, {p[1]:.1f}, {p[2]:.1f}) m" +
                                (", outside this view" if off_view else ""))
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
    notes += moving_notes
    if moving_notes:
        ax.text(0.01, 0.01, "\n".join(moving_notes), transform=ax.transAxes, fontsize=7, va="bottom", ha="left",
                color="#e65100", bbox=dict(facecolor="white", edgecolor="#e65100", alpha=0.85), zorder=8)
    if planes:
        notes.append(f"{planes} plane geom{'s' if planes > 1 else ''} (ground) not drawn")
    if outside:
        notes.append(f"{outside} obstacle{'s' if outside > 1 else ''} outside this view")

    ax.plot(rx, ry, color="#1565c0", lw=1, ls="--", label="reference", zorder=3)
    ax.plot(px, py, color="#212121", lw=1.6, label="flown (CoM)", zorder=4)
    if run.clear is not None and len(run.clear["t"]):
        c = np.interp(tr["t"], run.clear["t"], np.nan_to_num(run.clear["clearance_m"], nan=np.inf))
        near = dilate(c < run.near_miss_m)
        if near.any():
            # A wide halo under the path, so the decision markers on it do not hide it.
            ax.plot(np.where(near, px, np.nan), np.where(near, py, np.nan), color="#e53935", lw=9, alpha=0.6,
                    solid_capstyle="round", zorder=3.5, label=f"near miss (clearance < {run.near_miss_m:g} m)")
    if len(t_dec):
        kinds_arr = np.array(kinds)
        for kind, marker, colour in (("avoid", "^", "#ff9800"), ("brake", "s", "#d32f2f")):
            sel = kinds_arr == kind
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
    bubble, recorded = run.bubble_m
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
    for kind, colour in DECISION_COLOURS.items():
        spans = [(ti, dt) for ti, k in zip(t, kinds) if k == kind]
        if spans:
            a0.broken_barh(spans, (0, 1), facecolors=colour, label=f"{kind} ({len(spans)})")
    a0.set_yticks([])
    a0.set_ylim(0, 1)
    a0.legend(loc="upper center", bbox_to_anchor=(0.5, -0.05), ncol=4, fontsize=7, frameon=False)
    a0.set_title(f"{run.name}: avoid decision per perception frame")
    for col, colour, label in (("probable", "#d32f2f", "probable objects"), ("improbable", "#616161", "improbable objects"),
                               ("threats", "#ff9800", "threats (probable, inside bubble)")):
        a1.step(t, d[col], where="post", color=colour, lw=1, label=label)
    a1.set_xlabel("time [s]")
    a1.set_ylabel("cells")
    a1.grid(True, lw=0.3)
    a1.legend(loc="upper right", fontsize=7, framealpha=0.85)
    a1.set_xlim(t[0], t[-1] + dt)
    fig.tight_layout()
    save(fig, path)


def plot_timing(run, path):
    """Per-stage p50 and p95 [ms] from metrics.json's timing_ms."""
    tm = run.m("timing_ms", {})
    names = [s for s in STAGES if s in tm] + sorted(s for s in tm if s not in STAGES)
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
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(10, 0.32 * len(runs) + 1.4), sharey=True)
    mc = [r.metrics.get("min_clearance_m") for r in runs]
    colours = [{"pass": "#43a047", "fail": "#e53935", "reference": "#90a4ae"}.get(r.metrics.get("result"), "#6a1b9a")
               for r in runs]
    a0.barh(y, [v if isinstance(v, (int, float)) else 0 for v in mc], color=colours)
    for yi, v in zip(y, mc):
        a0.text(v if isinstance(v, (int, float)) else 0, yi, f" {v:.2f}" if isinstance(v, (int, float)) else " no obstacles",
                va="center", fontsize=7)
    nm = runs[0].near_miss_m
    a0.axvline(nm, color="#e53935", lw=1, ls="--", label=f"near miss {nm:g} m")
    a0.set_yticks(y, names, fontsize=8)
    a0.invert_yaxis()
    a0.set_xlabel("min clearance [m] (bar colour: result)")
    a0.legend(fontsize=7, loc="lower right")
    a0.grid(True, axis="x", lw=0.3)
    rtf = [r.metrics.get("real_time_factor") for r in runs]
    known = [v for v in rtf if isinstance(v, (int, float)) and v > 0]
    a1.barh(y, [v if isinstance(v, (int, float)) and v > 0 else np.nan for v in rtf], color="#1565c0")
    a1.axvline(1.0, color="black", lw=0.8, ls=":")
    a1.set_xscale("log")
    if known:
        a1.set_xlim(min(0.5, min(known) / 2), max(known) * 3)
    for yi, v in zip(y, rtf):
        if isinstance(v, (int, float)):
            a1.text(v, yi, f" {v:.2f}", va="center", fontsize=7)
    a1.set_xlabel("real-time factor (sim / wall), log scale")
    a1.grid(True, axis="x", lw=0.3)
    fig.tight_layout()
    save(fig, path)


# ---------------------------------------------------------------- HTML

CSS = """
body { font-family: sans-serif; margin: 1.5em; color: #212121; max-width: 1500px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; border-bottom: 2px solid #ccc; margin-top: 2em; }
h3 { font-size: 1.1em; margin-top: 1.5em; }
table { border-collapse: collapse; font-size: 0.78em; margin: 0.5em 0; }
div.wide { overflow-x: auto; } .nowrap { white-space: nowrap; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.45em; text-align: right; }
th { background: #eceff1; } td.l, th.l { text-align: left; }
.pass { background: #c8e6c9; } .reference, tr.off { background: #eceff1; } .fail { background: #ffcdd2; } .crash { background: #b71c1c; color: white; }
.regressed { background: #ff8a80; font-weight: bold; } .ok { background: #e8f5e9; } .new { background: #e3f2fd; }
.missing { background: #ffcdd2; font-style: italic; }
.note { color: #555; font-size: 0.85em; } .small { font-size: 0.75em; color: #555; }
.plots { display: flex; flex-wrap: wrap; gap: 0.8em; } .plots figure { margin: 0; }
.plots figure { display: table; } .plots figcaption { display: table-caption; caption-side: bottom; }
.plots img { border: 1px solid #ddd; width: 600px; max-width: 100%; }
.plots img.full { width: auto; }
figcaption { font-size: 0.78em; color: #444; }
.thumbs { display: flex; flex-wrap: wrap; gap: 0.5em; } .thumbs img { width: 300px; border: 1px solid #999; }
.badge { padding: 0.1em 0.5em; border-radius: 0.3em; }
.gallery { display: flex; flex-wrap: wrap; gap: 0.6em; } .gallery figure.card { margin: 0; width: 280px; }
.gallery img { width: 280px; border: 1px solid #999; }
table.configs td, #campaign-groups td { white-space: nowrap; }
"""

# Counts the images that loaded, for the browser test (tests/report/report_test.sh).
SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;
  document.body.setAttribute('data-images-loaded', ok);
  document.body.setAttribute('data-images-total', imgs.length);
});
"""


def esc(x):
    return html.escape(str(x), quote=True)


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.{digits}g}" if abs(v) < 10 ** digits else f"{v:.0f}"
    return str(v)


def link(rel, text):
    return f'<a href="{esc(rel)}">{esc(text)}</a>'


def run_verdict(name, rows):
    """(css class, text) of one run's regression verdict."""
    if rows is None:
        return "", "–"
    bad = [m for m, r in rows.items() if r.get("verdict") == "REGRESSION"]
    if "(run)" in rows and rows["(run)"].get("verdict") == "new":
        return "new", "new (not in baseline)"
    if bad:
        return "regressed", "REGRESSION: " + ", ".join(bad)
    return "ok", "ok"


def summary_table(runs, regress, detailed, registry):
    by_run = regress_by_run(regress)
    # The registry's labelled metrics, in its order, timings last.
    labelled = [m for m in registry if m["label"]]
    cols = [(m["name"], m["label"]) for m in labelled if not m["timing"]] + \
           [(m["name"], m["label"]) for m in labelled if m["timing"]]
    judged = {m["name"] for m in registry if m["worse"] != "none"}
    for name in ("explored_fraction", "map_precision", "map_recall"):
        if not any(name in r.metrics for r in runs):
            cols = [c for c in cols if c[0] != name]  # no exploration run
    if all(r.name.startswith(str(r.metrics.get("scenario"))) for r in runs):
        cols.remove(("scenario", "scenario"))  # the run names say it
    if not any(r.metrics.get("reason") for r in runs):
        cols.remove(("reason", "reason"))  # every run passed
    h = ['<div class="wide"><table><tr>'] + [f'<th class="l">{esc(t)}</th>' if k in ("run", "scenario", "reason") else f"<th>{esc(t)}</th>"
                           for k, t in cols]
    if regress is not None:
        h.append('<th class="l">regression</th>')
    h.append('</tr>')
    for r in runs:
        rows = by_run.get(r.name) if regress is not None else None
        h.append("<tr>")
        for k, _ in cols:
            v = r.repeat if k == "repeat" else r.metrics.get(k)
            cls, title = [], ""
            if k in ("run", "scenario", "reason"):
                cls.append("l")
            if k == "result":
                cls.append(esc(v) if v in ("pass", "fail", "crash", "reference") else "crash")
            if rows and k in rows and k in judged:
                row = rows[k]
                title = f' title="baseline {esc(fmt(row.get("baseline")))}, verdict {esc(row.get("verdict"))}"'
                if row.get("verdict") == "REGRESSION":
                    cls.append("regressed")
            text = fmt(v, 2 if k in ("real_time_factor",) else 3)
            if k == "run":
                # Detailed runs link to their section, the others to their metrics.json.
                text = link(f"#run-{r.name}" if r.name in detailed else f"{r.rel}/metrics.json", r.name)
            else:
                text = esc(text)
                if rows and k in rows and rows[k].get("verdict") == "REGRESSION":
                    text += f'<br><span class="small">was {esc(fmt(rows[k].get("baseline")))}</span>'
            h.append(f'<td class="{" ".join(cls)}"{title}>{text}</td>')
        if regress is not None:
            vc, vt = run_verdict(r.name, rows) if rows is not None else ("new", "not in regress.json")
            h.append(f'<td class="l {vc}">{esc(vt)}</td>')
        h.append("</tr>")
    if regress is not None:  # baseline runs missing from this batch
        names = {r.name for r in runs}
        for name, rows in sorted(by_run.items()):
            if name not in names and not name.startswith("group "):  # group rows: campaign statistics
                ncol = len(cols) + 1
                h.append(f'<tr class="missing"><td class="l">{esc(name)}</td><td class="l regressed" colspan="{ncol - 1}">'
                         f'in the baseline, missing from this batch: REGRESSION</td></tr>')
    h.append("</table></div>")
    return "".join(h)


def regress_section(regress, source, runs, folder):
    if regress is None:
        return ('<p class="note">No baseline: pass <code>--baseline BASE_DIR</code> for regression verdicts '
                '(scripts/run compares against results/baseline/).</p>')
    n = regress.get("regressions", 0)
    out = [f'<p><span class="badge {"regressed" if n else "ok"}">{n} regression{"" if n == 1 else "s"}</span> '
           f'against baseline <code>{esc(regress.get("baseline"))}</code> (from {esc(source)}).</p>']
    newest = max(r.mtime for r in runs)
    path = os.path.join(folder, "regress.json")
    if os.path.isfile(path) and os.path.getmtime(path) < newest:
        out.append('<p class="regressed">regress.json is older than some run\'s metrics.json: '
                   'the verdicts may be stale (rerun with --baseline).</p>')
    bad = [r for r in regress.get("rows", []) if r.get("verdict") == "REGRESSION"]
    rows_html = lambda rows: "".join(  # noqa: E731
        f'<tr class="{"regressed" if r.get("verdict") == "REGRESSION" else ""}"><td class="l">{esc(r.get("run"))}</td>'
        f'<td class="l">{esc(r.get("metric"))}</td><td>{esc(fmt(r.get("baseline")))}</td>'
        f'<td>{esc(fmt(r.get("current")))}</td><td class="l">{esc(r.get("verdict"))}</td></tr>' for r in rows)
    head = '<tr><th class="l">run</th><th class="l">metric</th><th>baseline</th><th>current</th><th class="l">verdict</th></tr>'
    if bad:
        out.append(f"<table>{head}{rows_html(bad)}</table>")
    out.append(f'<details><summary>all {len(regress.get("rows", []))} comparisons</summary>'
               f'<table>{head}{rows_html(regress.get("rows", []))}</table></details>')
    prov = regress.get("provenance") or {}
    out.append('<p class="small">baseline provenance: ' + esc(json.dumps(prov.get("baseline"))) +
               '<br>current provenance: ' + esc(json.dumps(prov.get("current"))) + "</p>")
    return "".join(out)


def provenance_section(runs):
    groups = {}
    for r in runs:
        key = json.dumps(r.metrics.get("provenance") or {}, sort_keys=True)
        groups.setdefault(key, []).append(r)
    keys = sorted({k for g in groups for k in json.loads(g)})
    h = ['<table><tr>'] + [f'<th class="l">{esc(k)}</th>' for k in keys] + ['<th class="l">host</th>',
                                                                             '<th class="l">written (metrics.json)</th>',
                                                                             '<th class="l">runs</th></tr>']
    for key, rs in groups.items():
        prov = json.loads(key)
        t0 = min(r.mtime for r in rs)
        t1 = max(r.mtime for r in rs)
        when = f"{stamp(t0)} – {stamp(t1)}" if t1 - t0 >= 1 else stamp(t0)
        host = prov.get("host") or prov.get("hostname") or "not recorded"
        h.append("<tr>" + "".join(f'<td class="l">{esc(prov.get(k, "–"))}</td>' for k in keys) +
                 f'<td class="l">{esc(host)}</td><td class="l">{esc(when)}</td>'
                 f'<td class="l">{esc(", ".join(r.name for r in rs))}</td></tr>')
    h.append("</table>")
    if len(groups) > 1:
        h.insert(0, '<p class="regressed">The runs differ in provenance: compare them with care.</p>')
    return "".join(h)


def stamp(t):
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def pick_images(images, n):
    """At most n images, evenly spread over the run (first and last included)."""
    if len(images) <= n:
        return images
    idx = sorted({round(i * (len(images) - 1) / (n - 1)) for i in range(n)}) if n > 1 else [0]
    return [images[i] for i in idx]


def run_section(run, plot_dir, rel_plot_dir, max_images):
    m = run.metrics
    res = m.get("result", "?")
    out = [f'<h3 id="run-{esc(run.name)}">{esc(run.name)} <span class="badge {esc(res)}">{esc(res)}</span></h3>']
    if m.get("reason"):
        out.append(f'<p>reason: {esc(m["reason"])}</p>')
    facts = [f"scenario <code>{esc(m.get('scenario', '?'))}</code>", f"seed {esc(m.get('seed', '?'))}",
             f"SAA {'on' if m.get('saa_enabled') else 'off'}"]
    drawn = (m.get("batch") or {}).get("drawn") if isinstance(m.get("batch"), dict) else None
    if drawn:
        facts.append("drawn: " + esc(", ".join(drawn)))
    if m.get("overrides"):
        facts.append("overrides: " + esc(", ".join(m["overrides"])))
    out.append(f'<p class="note">{"; ".join(facts)}</p>')
    files = [link(f"{run.rel}/{f}", f) for f in ("metrics.json", "trajectory.csv", "clearance.csv", "decisions.csv",
                                                  "obstacles.json", "explored.csv", "map.bt", "log.txt") if os.path.isfile(os.path.join(run.path, f))]
    out.append(f'<p class="small">files: {" · ".join(files)}</p>')

    figs = []
    base = run.name.replace("/", "_")
    if run.traj is not None and len(run.traj["t"]):
        notes = plot_topdown(run, os.path.join(plot_dir, f"{base}_topdown.png"))
        figs.append((f"{base}_topdown.png", "Top-down view (x-y). Obstacles are the collision geoms' footprints from "
                     "obstacles.json (boxes rotated; cylinders, spheres, ellipsoids as their projected outlines). "
                     "Avoid and brake markers sit where the drone was when the frame was taken; thin lines lead to "
                     "each avoid setpoint. " + ("; ".join(notes) + "." if notes else "")))
    else:
        out.append('<p class="note">No trajectory.csv: no top-down view.</p>')
    if run.clear is not None and len(run.clear["t"]) and np.isfinite(run.clear["clearance_m"]).any():
        plot_clearance(run, os.path.join(plot_dir, f"{base}_clearance.png"))
        figs.append((f"{base}_clearance.png", "Ground-truth clearance over time: the vehicle's collision shape to the "
                     "nearest obstacle (near misses are entries under the red line), and the CoM to the nearest obstacle "
                     "surface (inside the bubble under the orange line). Values above the plot's top are clipped."))
    elif run.clear is None:
        out.append('<p class="note">No clearance.csv: no clearance plot.</p>')
    else:
        out.append('<p class="note">No obstacle clearance recorded (no obstacles in the world).</p>')
    if run.dec is not None and len(run.dec["t"]):
        plot_decisions(run, os.path.join(plot_dir, f"{base}_decisions.png"))
        figs.append((f"{base}_decisions.png", "Decision of every perception frame (decisions.csv; an avoid or brake acts "
                     "after the SAA latency), and the grid's object counts."))
    elif m.get("saa_enabled") is False:
        out.append('<p class="note">SAA off: no perception frames, so no decision timeline.</p>')
    else:
        out.append('<p class="note">No perception frames in decisions.csv: no decision timeline.</p>')
    if m.get("timing_ms"):
        plot_timing(run, os.path.join(plot_dir, f"{base}_timing.png"))
        figs.append((f"{base}_timing.png", "Per-stage time per perception frame, p50 and p95, from metrics.json "
                     "(timing: it varies between identical runs)."))
    elif m.get("saa_enabled"):
        out.append('<p class="note">No per-stage timing in metrics.json.</p>')
    if run.explored is not None and len(run.explored["t"]):
        plot_explored(run, os.path.join(plot_dir, f"{base}_explored.png"))
        figs.append((f"{base}_explored.png", "Exploration: the share of the ground-truth free cells reachable from "
                     "the start that the 2D map knows (free or occupied), per depth frame (explored.csv)."))
    maps = [(f, cap) for f, cap in (
        ("map2d.png", "The final 2D planning grid at flight height (unknown grey, free white, occupied black), the "
         "flown path (blue), replans (crosses: green start/goal reached, red path invalid, orange stuck, purple goal "
         "seen, blue after an avoid) and goals (green circles)."),
        ("map3d_top.png", "Top view of the final 3D OctoMap (map.bt): occupied leaves coloured by height, 0-8 m."))
        if os.path.isfile(os.path.join(run.path, f))]
    if figs or maps:
        out.append('<div class="plots">')
        for f, cap in maps:
            src = f"{esc(run.rel)}/{esc(f)}"
            out.append(f'<figure><a href="{src}"><img src="{src}" alt="{esc(f)}"></a>'
                       f"<figcaption>{esc(cap)}</figcaption></figure>")
        for f, cap in figs:
            src = f"{esc(rel_plot_dir)}/{esc(f)}"
            cls = ' class="full"' if f.endswith("_topdown.png") else ""  # its own width: the legend is beside it
            out.append(f'<figure><a href="{src}"><img{cls} src="{src}" alt="{esc(f)}"></a>'
                       f"<figcaption>{esc(cap)}</figcaption></figure>")
        out.append("</div>")

    if run.images:
        shown = pick_images(run.images, max_images)
        out.append(f'<p><b>Diagnostic images</b> ({len(run.images)}, {len(shown)} shown; each opens full size): '
                   "the frame's grid in 3D (probable red, improbable black, CC-removed grey, bubble, drone yellow, "
                   "waypoint green, avoid target blue), a chase view, and each pair's stereo panel.</p>")
        out.append('<div class="thumbs">')
        for f in shown:
            rel = f"{run.rel}/images/{f}"
            out.append(f'<a href="{esc(rel)}"><img src="{esc(rel)}" alt="{esc(f)}" title="{esc(f)}"></a>')
        out.append("</div>")
        rest = [f for f in run.images if f not in shown]
        if rest:
            out.append('<details><summary class="small">the other images</summary><p class="small">' +
                       " ".join(link(f"{run.rel}/images/{f}", f) for f in rest) + "</p></details>")
    elif m.get("saa_enabled"):
        out.append('<p class="note">No diagnostic images (the run was made with <code>--images none</code>, '
                   "or no frame avoided or braked).</p>")
    return "".join(out)


# ---------------------------------------------------------------- campaign (stats.json)

# The envelope's default keys: a throw campaign's closing speed x bearing, as scripts/campaign draws them.
DEFAULT_BY = ("speed_mps:5", "bearing_deg:6")
# metrics.json failure_class values, in the order an SAA developer fixes them: sensor layout,
# perception, latency, manoeuvre.
TAXONOMY = ("unobservable", "undetected", "late", "avoidance")
TAXONOMY_COLOURS = {"unobservable": "#9e9e9e", "undetected": "#7b1fa2", "late": "#ff9800", "avoidance": "#d32f2f"}
CONFIG_COLOURS = ["#1565c0", "#2e7d32", "#c62828", "#6a1b9a", "#ef6c00", "#00838f"]


def load_stats(folder):
    """DIR/stats.json's groups (written by `saa_sim summarize`), or None when there is none."""
    path = os.path.join(folder, "stats.json")
    if not os.path.isfile(path):
        return None
    stats = read_json(path)
    groups = stats.get("groups") if isinstance(stats, dict) else None
    if not isinstance(groups, list) or not all(isinstance(g, dict) for g in groups):
        raise InputError(f"{path}: expected {{\"groups\": [{{...}}, ...]}} as saa_sim summarize writes it")
    return groups


def gkey(g):
    return str(g.get("scenario", "")), str(g.get("config", "") or ""), str(g.get("saa", ""))


def gname(key, scenario=True):
    """A group's name as regress names it: scenario[/config] saa on|off."""
    s, c, saa = key
    return (s if scenario else "") + (("/" if scenario else "") + c if c else "") + f" SAA {saa}"


def pct(v):
    return "–" if not isinstance(v, (int, float)) else f"{100 * v:.1f} %"


def ci_text(ci, scale=100.0, digits=1):
    if not (isinstance(ci, list) and len(ci) == 2 and all(isinstance(x, (int, float)) for x in ci)):
        return "–"
    return f"[{scale * ci[0]:.{digits}f}, {scale * ci[1]:.{digits}f}]"


def envelope_keys(args, runs):
    """The two --by specs of the heat map and whether they were asked for: --by as given, else
    DEFAULT_BY when the runs drew those keys, else the first two keys the runs drew."""
    if args.by:
        return args.by, True
    drawn = []
    for r in runs:
        for k in r.drawn:
            if k not in drawn:
                drawn.append(k)
    last = {k.rsplit(".", 1)[-1] for k in drawn}
    if all(spec.split(":")[0] in last for spec in DEFAULT_BY):
        return list(DEFAULT_BY), False
    return drawn[:2], False


def load_envelope(args, folder, specs, asked):
    """(stats_by.json contents or None, note): `saa_sim stats DIR --by ...`, which writes DIR/stats_by.json."""
    if not specs:
        return None, "The runs drew nothing (no vary: or encounter: ranges), so there is no envelope."
    cmd = [args.saa_sim, "stats", folder] + [a for spec in specs for a in ("--by", spec)]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        msg = f"saa_sim stats {' '.join(cmd[3:])} failed (exit {p.returncode}): {p.stderr.strip()}"
        if asked:
            raise InputError(msg)
        return None, msg
    return read_json(os.path.join(folder, "stats_by.json")), ""


def bin_order(label):
    """Sort key of a `stats --by` cell label: '[lo, hi)' by lo, other values as text."""
    if label.startswith("[") and "," in label:
        try:
            return 0, float(label[1:label.index(",")]), label
        except ValueError:
            pass
    try:
        return 0, float(label), label
    except ValueError:
        return 1, 0.0, label


def plot_clearance_cdf(scenario, curves, near_miss_m, path):
    """Empirical CDF of min clearance per group of one scenario. curves: [(key, [clearance m])]."""
    fig, ax = plt.subplots(figsize=(7.2, 3.8))
    configs = sorted({k[1] for k, _ in curves})
    top = max([max(v) for _, v in curves if v] + [2 * near_miss_m])
    for key, vals in curves:
        if not vals:
            continue
        x = np.sort(np.asarray(vals, dtype=float))
        y = np.arange(1, len(x) + 1) / len(x)
        colour = CONFIG_COLOURS[configs.index(key[1]) % len(CONFIG_COLOURS)]
        ax.step(np.concatenate([[0.0], x, [top * 1.05]]), np.concatenate([[0.0], y, [1.0]]), where="post",
                color=colour, lw=1.6 if key[2] == "on" else 1.2, ls="-" if key[2] == "on" else "--",
                label=f"{gname(key, scenario=False).strip()} (n = {len(x)})")
    ax.axvline(near_miss_m, color="#e53935", lw=1, ls=":", label=f"near miss {near_miss_m:g} m")
    ax.set_xlim(0, top * 1.05)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("min clearance [m] (a collision counts 0 m)")
    ax.set_ylabel("fraction of runs ≤ x")
    ax.set_title(f"{scenario}: min clearance, SAA on (solid) and off (dashed)", fontsize=10)
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower right", fontsize=7, framealpha=0.85)
    fig.tight_layout()
    save(fig, path)


def plot_envelope(scenario, keys, cells, path):
    """Collision rate heat maps of one scenario's groups over two drawn keys (one panel per group).
    cells: {group key: [stats_by.json cell]}; keys: the drawn keys (one or two)."""
    kx, ky = keys[0], keys[1] if len(keys) > 1 else None
    xs = sorted({c[kx] for cs in cells.values() for c in cs}, key=bin_order)
    ys = sorted({c[ky] for cs in cells.values() for c in cs}, key=bin_order) if ky else [""]
    n = len(cells)
    fig, axes = plt.subplots(1, n, figsize=(min(16, (0.8 * len(xs) + 0.6) * n + 2.4), 0.45 * len(ys) + 2.6),
                             squeeze=False, sharey=True)
    cmap = plt.get_cmap("Reds").copy()
    cmap.set_bad("#eeeeee")
    im = None
    for p, (ax, (key, cs)) in enumerate(zip(axes[0], cells.items())):
        rate = np.full((len(ys), len(xs)), np.nan)
        text = {}
        for c in cs:
            i, j = ys.index(c[ky]) if ky else 0, xs.index(c[kx])
            if c.get("n"):
                rate[i, j] = c["collisions"] / c["n"]
            text[i, j] = f"{c.get('collisions', 0)}/{c.get('n', 0)}"
        im = ax.imshow(np.ma.masked_invalid(rate), cmap=cmap, vmin=0, vmax=1, origin="lower", aspect="auto")
        for (i, j), t in text.items():
            dark = np.isfinite(rate[i, j]) and rate[i, j] > 0.6
            ax.text(j, i, t, ha="center", va="center", fontsize=7, color="white" if dark else "black")
        ax.set_xticks(range(len(xs)), xs, rotation=35, ha="right", fontsize=7)
        if p == 0:
            ax.set_yticks(range(len(ys)), ys, fontsize=7)
            if ky:
                ax.set_ylabel(ky, fontsize=8)
        ax.set_xlabel(kx, fontsize=8)
        ax.set_title(gname(key, scenario=False).strip(), fontsize=9)
    fig.suptitle(f"{scenario}: collision rate (collisions/runs per cell; grey: no run)", fontsize=10)
    fig.colorbar(im, ax=list(axes[0]), fraction=0.04, pad=0.02, label="collision rate")
    save(fig, path, tight=True)


def plot_taxonomy(groups, path):
    """Stacked bars of the failure taxonomy counts of each SAA-on group that has one."""
    names = [gname(gkey(g)) for g in groups]
    extra = sorted({k for g in groups for k in g["taxonomy"] if k not in TAXONOMY})
    fig, ax = plt.subplots(figsize=(7.2, 0.45 * len(groups) + 1.6))
    y = np.arange(len(groups))
    left = np.zeros(len(groups))
    for cls in list(TAXONOMY) + extra:
        v = np.array([float(g["taxonomy"].get(cls) or 0) for g in groups])
        ax.barh(y, v, left=left, color=TAXONOMY_COLOURS.get(cls, "#607d8b"), label=cls)
        for yi, lo, w in zip(y, left, v):
            if w:
                ax.text(lo + w / 2, yi, f"{w:g}", ha="center", va="center", fontsize=7, color="white")
        left += v
    ax.set_yticks(y, names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("collisions and near misses, by the class of their first event")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    ax.grid(True, axis="x", lw=0.3)
    fig.tight_layout()
    save(fig, path, tight=True)


def group_table(groups):
    """One row per stats.json group, in its order (scenario, config, SAA)."""
    tax = any(isinstance(g.get("taxonomy"), dict) for g in groups)
    head = ("<tr><th class=\"l\">scenario</th><th class=\"l\">config</th><th class=\"l\">SAA</th><th>n</th>"
            "<th>crashes</th><th>collisions</th><th>collision rate</th><th>95 % CI [%]</th><th>near misses</th>"
            "<th>near-miss rate</th><th>95 % CI [%]</th><th>clearance p5 [m]</th><th>p50 [m]</th><th>goal rate</th>"
            "<th>risk ratio</th><th>95 % CI</th><th>twins</th>" + ("<th>observable</th>" if tax else "") + "</tr>")
    rows = []
    for g in groups:
        s, c, saa = gkey(g)
        rr = g.get("risk_ratio")
        if isinstance(rr, (int, float)):
            rr_text, rr_ci = f"{rr:.3g}", ci_text(g.get("risk_ratio_ci95"), 1.0, 3)
        elif saa == "on" and g.get("twins_n") and g.get("n"):
            rr_text, rr_ci = "–", "twins never collide"
        else:
            rr_text, rr_ci = "–", "–"
        cells = [("scenario", s, "l"), ("config", c or "–", "l"), ("saa", saa, "l"), ("n", g.get("n"), ""),
                 ("crashes", g.get("crashes"), ""), ("collisions", g.get("collisions"), ""),
                 ("collision_rate", pct(g.get("collision_rate")), ""),
                 ("collision_ci95", ci_text(g.get("collision_ci95")), ""), ("near_misses", g.get("near_misses"), ""),
                 ("near_miss_rate", pct(g.get("near_miss_rate")), ""),
                 ("near_miss_ci95", ci_text(g.get("near_miss_ci95")), ""),
                 ("clearance_p5", fmt(g.get("clearance_p5")), ""), ("clearance_p50", fmt(g.get("clearance_p50")), ""),
                 ("goal_rate", pct(g.get("goal_rate")), ""), ("risk_ratio", rr_text, ""), ("risk_ratio_ci95", rr_ci, ""),
                 ("twins_n", g.get("twins_n", "–"), "")]
        if tax:
            cells.append(("observable", g.get("observable", "–"), ""))
        cls = "off" if saa == "off" else ("fail" if g.get("collisions") else "pass")
        rows.append(f'<tr class="{cls}" data-scenario="{esc(s)}" data-config="{esc(c)}" data-saa="{esc(saa)}">' +
                    "".join(f'<td class="{k2}" data-k="{k}">{esc(fmt(v) if not isinstance(v, str) else v)}</td>'
                            for k, v, k2 in cells) + "</tr>")
    return f'<div class="wide"><table id="campaign-groups">{head}{"".join(rows)}</table></div>'


def side_by_side(groups):
    """Groups ordered by configuration, SAA on before its twins off."""
    return sorted(groups, key=lambda g: (gkey(g)[1], gkey(g)[2] != "on"))


def config_table(scenario, groups):
    """One scenario's groups side by side, a column each (configurations, then SAA on before off)."""
    gs = side_by_side(groups)
    metrics = [("runs", lambda g: fmt(g.get("n"))),
               ("collision rate [95 % CI]", lambda g: f"{pct(g.get('collision_rate'))} {ci_text(g.get('collision_ci95'))}"),
               ("near-miss rate [95 % CI]", lambda g: f"{pct(g.get('near_miss_rate'))} {ci_text(g.get('near_miss_ci95'))}"),
               ("clearance p5 / p50 [m]", lambda g: f"{fmt(g.get('clearance_p5'))} / {fmt(g.get('clearance_p50'))}"),
               ("goal rate", lambda g: pct(g.get("goal_rate"))),
               ("risk ratio [95 % CI]", lambda g: "–" if g.get("risk_ratio") is None else
                f"{g['risk_ratio']:.3g} {ci_text(g.get('risk_ratio_ci95'), 1.0, 3)}")]
    h = [f'<table class="configs" data-scenario="{esc(scenario)}"><tr><th class="l">{esc(scenario)}</th>' +
         "".join(f"<th>{esc(gname(gkey(g), scenario=False).strip())}</th>" for g in gs) + "</tr>"]
    for label, f in metrics:
        h.append(f'<tr><td class="l">{esc(label)}</td>' + "".join(f"<td>{esc(f(g))}</td>" for g in gs) + "</tr>")
    h.append("</table>")
    return "".join(h)


def gallery(fails, names, detailed, limit):
    """Cards of the SAA-on collisions and near misses, worst first, each linking to its run section."""
    out = ['<div class="gallery">']
    for r in fails[:limit]:
        c = r.campaign_clearance
        what = "collision" if r.metrics.get("collided") else f"near miss, {c:.2f} m"
        fc = r.metrics.get("failure_class")
        twin = r.name + "_off"
        facts = [esc(what)] + ([f"class <b>{esc(fc)}</b>"] if fc else [])
        if twin in names:
            t = names[twin]
            tw = "collided" if t.metrics.get("collided") else f"{fmt(t.campaign_clearance)} m"
            href = f"#run-{twin}" if twin in detailed else f"{t.rel}/metrics.json"
            facts.append(f'twin <a href="{esc(href)}">{esc(twin)}</a>: {esc(tw)}')
        drawn = ", ".join(f"{k.rsplit('.', 1)[-1]} {v}" for k, v in r.drawn.items())
        thumb = f"report/{r.name.replace('/', '_')}_topdown.png"
        img = (f'<a href="#run-{esc(r.name)}"><img src="{esc(thumb)}" alt="{esc(r.name)}"></a>'
               if thumb.split("/", 1)[1] in WRITTEN else "")
        out.append(f'<figure class="card">{img}<figcaption><a href="#run-{esc(r.name)}">{esc(r.name)}</a>: '
                   f'{"; ".join(facts)}<br><span class="small">{esc(drawn)}</span></figcaption></figure>')
    out.append("</div>")
    rest = fails[limit:]
    if rest:
        out.append(f'<p class="small">{len(rest)} more (<code>--gallery N</code> shows more): ' +
                   " ".join(link(f"#run-{r.name}" if r.name in detailed else f"{r.rel}/metrics.json", r.name)
                            for r in rest) + "</p>")
    return "".join(out)


def campaign_fails(runs):
    """The SAA-on collisions and near misses: collisions first, then by min clearance."""
    fails = [r for r in runs if r.group[2] == "on" and r.near_miss]
    return sorted(fails, key=lambda r: (not r.metrics.get("collided"), r.campaign_clearance, r.name))


def campaign_section(args, groups, runs, envelope, envelope_note, fails, detailed, plot_dir):
    out = ['<p class="note">From <code>stats.json</code> (<code>saa_sim summarize</code>): one group per scenario, '
           "configuration and SAA on/off. Rates are of the runs that did not crash, with Wilson 95 % intervals; "
           "a near miss is a min clearance under <code>near_miss_m</code>, collisions included; the risk ratio is "
           "P(collision | SAA on) / P(collision | its SAA-off twins) with Katz's log interval.</p>",
           group_table(groups)]
    by_scenario = {}
    for g in groups:
        by_scenario.setdefault(gkey(g)[0], []).append(g)
    configs = sorted({gkey(g)[1] for g in groups})
    if len(configs) > 1:
        out.append(f"<h3>Configurations side by side</h3><p class=\"note\">{len(configs)} configurations "
                   f"({esc(', '.join(c or '(none)' for c in configs))}) flew the same draws.</p>")
        out.append('<div class="plots">' + "".join(config_table(s, gs) for s, gs in by_scenario.items()) + "</div>")

    # Clearance CDFs, from each run's metrics.json.
    out.append("<h3>Clearance with and without SAA</h3>")
    figs = []
    for s, gs in by_scenario.items():
        curves = [(gkey(g), [r.campaign_clearance for r in runs
                             if r.group == gkey(g) and r.campaign_clearance is not None]) for g in side_by_side(gs)]
        if not any(v for _, v in curves):
            out.append(f'<p class="note">{esc(s)}: no run recorded a clearance (no obstacles).</p>')
            continue
        nm = next((r.near_miss_m for r in runs if r.group[0] == s), DEFAULT_NEAR_MISS_M)
        f = f"campaign_cdf_{s}.png"
        plot_clearance_cdf(s, curves, nm, os.path.join(plot_dir, f))
        figs.append((f, f"{s}: the share of runs whose min clearance is at most x, per configuration, SAA on "
                     "(solid) and its twins off (dashed). Lower and further left is worse."))
    out.append(figures(figs))

    out.append("<h3>Safety envelope</h3>")
    if envelope is None:
        out.append(f'<p class="note">{esc(envelope_note)}</p>')
    else:
        keys = envelope.get("by") or []
        out.append('<p class="note">Collision rate by ' + " and ".join(f"<code>{esc(k)}</code>" for k in keys) +
                   " (<code>saa_sim stats --by</code>, equal-width bins; <code>DIR/stats_by.json</code>); "
                   "<code>--by KEY[:BINS]</code> (twice) picks other keys.</p>")
        figs = []
        for s, gs in by_scenario.items():
            cells = {gkey(g): [c for c in envelope.get("cells", []) if gkey(c) == gkey(g)] for g in side_by_side(gs)}
            cells = {k: v for k, v in cells.items() if v}
            if not cells:
                out.append(f'<p class="note">{esc(s)}: no run drew every envelope key.</p>')
                continue
            f = f"campaign_envelope_{s}.png"
            plot_envelope(s, keys, cells, os.path.join(plot_dir, f))
            figs.append((f, f"{s}: the collision rate in each cell of the drawn keys, per group, as collisions/runs."))
        out.append(figures(figs, full=True))

    out.append("<h3>Failure taxonomy</h3>")
    tax = [g for g in groups if isinstance(g.get("taxonomy"), dict)]
    if not tax:
        out.append('<p class="note" id="no-taxonomy">The failure taxonomy is not in this stats.json: no group has '
                   "<code>taxonomy</code> counts (a summary by an older <code>saa_sim</code>).</p>")
    else:
        plot_taxonomy(tax, os.path.join(plot_dir, "campaign_taxonomy.png"))
        out.append(figures([("campaign_taxonomy.png", "Each SAA-on collision and near miss by the class of its first "
                             "event: unobservable (never in view), undetected (seen, not detected), late (detected "
                             "too late to evade) or avoidance (detected in time, still too close).")], full=True))

    out.append("<h3>Failures</h3>")
    if not fails:
        out.append('<p class="note">No SAA-on run collided or came within the near-miss distance.</p>')
    else:
        out.append(f'<p class="note">{len(fails)} SAA-on run{"s" if len(fails) != 1 else ""} collided or came within '
                   "the near-miss distance, collisions first, then by min clearance; each opens its run section "
                   "below. The SAA-off twins are references (they are meant to collide) and are not listed.</p>")
        out.append(gallery(fails, {r.name: r for r in runs}, detailed, args.gallery))
    return "".join(out)


def figures(figs, full=False):
    """A row of plots from report/ with captions."""
    if not figs:
        return ""
    cls = ' class="full"' if full else ""
    return ('<div class="plots">' + "".join(
        f'<figure><a href="report/{esc(f)}"><img{cls} src="report/{esc(f)}" alt="{esc(f)}"></a>'
        f"<figcaption>{esc(cap)}</figcaption></figure>" for f, cap in figs) + "</div>")



def main():
    ap = argparse.ArgumentParser(prog="scripts/report", description="Writes DIR/report.html for saa_sim results.")
    ap.add_argument("dir", metavar="DIR", help="batch output folder, or a single run folder")
    ap.add_argument("--baseline", metavar="BASE_DIR", help="compare against this baseline with saa_sim regress")
    ap.add_argument("--tolerances", metavar="FILE", help="regress tolerances [results/tolerances.yaml]")
    ap.add_argument("--all", action="store_true", help="detailed plots for every run, not only repeat 0 and "
                    "the runs that did not pass or regressed")
    ap.add_argument("--max-images", type=int, default=8, metavar="N", help="diagnostic images shown per run [8]")
    ap.add_argument("--by", action="append", metavar="KEY[:BINS]", help="a drawn key of the campaign's envelope "
                    "heat map, as `saa_sim stats --by` takes it (twice for two keys) [speed_mps:5 and bearing_deg:6 "
                    "when drawn, else the first two keys drawn]")
    ap.add_argument("--gallery", type=int, default=40, metavar="N", help="SAA-on collisions and near misses "
                    "shown (and detailed) in a campaign's gallery of failures [40]")
    ap.add_argument("--saa-sim", default=os.path.join(REPO, "build", "bin", "saa_sim"), metavar="PATH",
                    help="the saa_sim program: its metric registry, and regress for --baseline [build/bin/saa_sim]")
    args = ap.parse_args()
    if args.max_images < 0:
        ap.error("--max-images must be 0 or more")
    if args.gallery < 0:
        ap.error("--gallery must be 0 or more")
    if args.by and len(args.by) > 2:
        ap.error("--by is given once or twice (a heat map has two axes)")
    try:
        return write_report(args)
    except InputError as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2


def is_campaign(runs):
    """Whether the batch flew SAA-off twins or several configurations (a campaign)."""
    batch = [r.metrics.get("batch") for r in runs]
    return any(isinstance(b, dict) and (b.get("twin") or b.get("config")) for b in batch)


def write_report(args):
    folder = args.dir.rstrip("/") or "/"
    runs, single = find_runs(folder)
    regress, source = load_regress(args, folder, single)
    by_run = regress_by_run(regress)

    groups = None if single else load_stats(folder)
    if groups is not None and not (args.by or is_campaign(runs)):
        groups = None  # a suite without twins or configurations: its groups say what the summary says
    if groups is not None:  # the envelope first: a --by key no run drew is bad input, before any plot
        envelope, envelope_note = load_envelope(args, folder, *envelope_keys(args, runs))
    elif args.by:
        raise InputError(f"--by needs a campaign: {folder} has no stats.json (saa_sim summarize writes it)")
    fails = campaign_fails(runs) if groups is not None else []
    shown = {r.name for r in fails[:args.gallery]}

    def interesting(r):
        regressed = any(row.get("verdict") == "REGRESSION" for row in by_run.get(r.name, {}).values())
        # A twin's result is "reference", not a failure: its section only at repeat 0 (or regressed).
        unusual = r.metrics.get("result") not in ("pass", "reference")
        return args.all or single or r.repeat in (None, 0) or unusual or regressed or r.name in shown

    detailed = [r for r in runs if interesting(r)]
    plot_dir = os.path.join(folder, "report")
    os.makedirs(plot_dir, exist_ok=True)
    before = {f for f in os.listdir(plot_dir) if f.endswith(".png")}

    # The run sections first: their plots are written then, and the gallery shows their top-down views.
    sections = {r.name: run_section(r, plot_dir, "report", args.max_images) for r in detailed}
    counts = {k: sum(r.metrics.get("result") == k for r in runs) for k in ("pass", "fail", "crash", "reference")}
    title = f"saa_sim report: {os.path.basename(os.path.abspath(folder))}"
    body = [f"<h1>{esc(title)}</h1>",
            f'<p>{len(runs)} run{"s" if len(runs) != 1 else ""}: '
            f'<span class="badge pass">{counts["pass"]} pass</span> '
            f'<span class="badge fail">{counts["fail"]} fail</span> '
            f'<span class="badge crash">{counts["crash"]} crash</span>' +
            (f' <span class="badge reference">{counts["reference"]} reference (SAA-off twins)</span>'
             if counts["reference"] else "") + ". "
            f'Folder <code>{esc(os.path.abspath(folder))}</code>; report written {esc(stamp(datetime.datetime.now().timestamp()))} '
            f'on {esc(socket.gethostname())}.</p>',
            "<h2>Provenance</h2>", provenance_section(runs),
            '<p class="small">The host is not recorded in metrics.json unless its provenance has it; '
            "times are when each metrics.json was written.</p>",
            "<h2>Regression</h2>", regress_section(regress, source, runs, folder)]
    if groups is not None:
        body += ['<h2 id="campaign">Campaign</h2>',
                 campaign_section(args, groups, runs, envelope, envelope_note, fails, {r.name for r in detailed},
                                  plot_dir)]
    body += ["<h2>Summary</h2>",
            '<p class="note">Every run, from its metrics.json (a run\'s name links to its plots, or to its '
            "metrics.json when it has none here). Result: green pass, red fail, dark red crash, grey reference "
            "(an SAA-off twin). "
            "With a baseline, a regressed metric's cell is red and shows the baseline value; hover a cell for its "
            "verdict. RTF and wall time are timing: they vary between identical runs and are never judged.</p>",
            summary_table(runs, regress, {r.name for r in detailed}, load_registry(args))]
    if len(runs) > 1:
        plot_overview(runs, os.path.join(plot_dir, "overview.png"))
        body.append('<div class="plots"><figure><img class="full" src="report/overview.png" alt="overview">'
                    "<figcaption>Minimum clearance and real-time factor of every run (the real-time factor is "
                    "timing: it varies between identical runs).</figcaption></figure></div>")
    body.append("<h2>Runs</h2>")
    if len(detailed) < len(runs):
        body.append(f'<p class="note">Detailed for {len(detailed)} of {len(runs)} runs: repeat 0 of each scenario and '
                    "every run that did not pass or regressed" + (", and the gallery's failures" if groups else "") +
                    " (<code>--all</code> for every run).</p>")
    for r in detailed:
        body.append(sections[r.name])

    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{CSS}</style></head>\n"
            '<body data-images-loaded="0" data-images-total="0">\n' + "\n".join(body) +
            f"\n<script>{SCRIPT}</script>\n</body></html>\n")
    fd, tmp = tempfile.mkstemp(prefix=".report.", suffix=".html.tmp", dir=folder)
    with os.fdopen(fd, "w") as f:
        f.write(page)
    os.chmod(tmp, 0o644)
    os.replace(tmp, os.path.join(folder, "report.html"))
    # Plots of an earlier report that this one no longer shows.
    now = {f for f in os.listdir(plot_dir) if f.endswith(".png")}
    for f in (before | now) - WRITTEN:
        if os.path.isfile(os.path.join(plot_dir, f)):
            os.remove(os.path.join(plot_dir, f))
    print(f"report: {os.path.join(folder, 'report.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
