"""The page's HTML: its style, small formatting helpers, the summary, regression and
provenance tables, and each run's section with its plots and diagnostic images.
"""

import datetime
import json
import os

import html as html_lib

import numpy as np

from . import plots
from .load import regress_by_run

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
    return html_lib.escape(str(x), quote=True)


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


def pct(v):
    return "–" if not isinstance(v, (int, float)) else f"{100 * v:.1f} %"


def ci_text(ci, scale=100.0, digits=1):
    if not (isinstance(ci, list) and len(ci) == 2 and all(isinstance(x, (int, float)) for x in ci)):
        return "–"
    return f"[{scale * ci[0]:.{digits}f}, {scale * ci[1]:.{digits}f}]"


def figures(figs, full=False):
    """A row of plots from report/ with captions."""
    if not figs:
        return ""
    cls = ' class="full"' if full else ""
    return ('<div class="plots">' + "".join(
        f'<figure><a href="report/{esc(f)}"><img{cls} src="report/{esc(f)}" alt="{esc(f)}"></a>'
        f"<figcaption>{esc(cap)}</figcaption></figure>" for f, cap in figs) + "</div>")


def folded(summary, body, open_=False):
    """body in a <details> element: long lists one click away."""
    return f'<details{" open" if open_ else ""}><summary>{summary}</summary>{body}</details>'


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


def summary_table(runs, regress, detailed, registry, result_values):
    by_run = regress_by_run(regress)
    # The registry's labelled metrics, in its order, timings last.
    labelled = [m for m in registry.rows if m["label"]]
    cols = [(m["name"], m["label"]) for m in labelled if not m["timing"]] + \
           [(m["name"], m["label"]) for m in labelled if m["timing"]]
    judged = {m["name"] for m in registry.rows if m["worse"] != "none"}
    cols = [c for c in cols if c[0] in ("run", "repeat") or any(c[0] in r.metrics for r in runs)]  # e.g. exploration
    if all(r.name.startswith(str(r.metrics.get("scenario"))) for r in runs):
        cols.remove(("scenario", "scenario"))  # the run names say it
    if not any(r.metrics.get("reason") for r in runs):
        cols = [c for c in cols if c[0] != "reason"]  # every run passed
    h = ['<div class="wide"><table id="summary"><tr>'] + [
        f'<th class="l">{esc(t)}</th>' if k in ("run", "scenario", "reason") else f"<th>{esc(t)}</th>" for k, t in cols]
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
                cls.append(esc(v) if v in result_values else "crash")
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
    # Baseline runs missing from this batch: regress's "(run)" rows that regressed.
    names = {r.name for r in runs}
    for name, rows in sorted(by_run.items()):
        if name not in names and rows.get("(run)", {}).get("verdict") == "REGRESSION":
            h.append(f'<tr class="missing"><td class="l">{esc(name)}</td><td class="l regressed" colspan="{len(cols)}">'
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
    h = ['<table><tr>'] + [f'<th class="l">{esc(k)}</th>' for k in keys] + [
        '<th class="l">host</th>', '<th class="l">written (metrics.json)</th>', '<th class="l">runs</th></tr>']
    for key, rs in groups.items():
        prov = json.loads(key)
        t0 = min(r.mtime for r in rs)
        t1 = max(r.mtime for r in rs)
        when = f"{stamp(t0)} – {stamp(t1)}" if t1 - t0 >= 1 else stamp(t0)
        host = prov.get("host") or prov.get("hostname") or "not recorded"
        names = esc(", ".join(r.name for r in rs))
        runs_cell = names if len(rs) <= 3 else folded(f"{len(rs)} runs", f'<span class="small">{names}</span>')
        h.append("<tr>" + "".join(f'<td class="l">{esc(prov.get(k, "–"))}</td>' for k in keys) +
                 f'<td class="l">{esc(host)}</td><td class="l">{esc(when)}</td><td class="l">{runs_cell}</td></tr>')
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


def run_header(run):
    """The run's name and result, its reason, what it flew and its files."""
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
    names = ("metrics.json", "trajectory.csv", "clearance.csv", "decisions.csv", "obstacles.json", "explored.csv",
             "map.bt", "log.txt")
    files = [link(f"{run.rel}/{f}", f) for f in names if os.path.isfile(os.path.join(run.path, f))]
    out.append(f'<p class="small">files: {" · ".join(files)}</p>')
    return out


def run_plots(run, plot_dir, stages):
    """(notes, figures): the run's plots that its data allow, and notes on those it has not."""
    m = run.metrics
    out = []
    figs = []
    base = run.name.replace("/", "_")
    if run.traj is not None and len(run.traj["t"]):
        notes = plots.plot_topdown(run, os.path.join(plot_dir, f"{base}_topdown.png"))
        figs.append((f"{base}_topdown.png", "Top-down view (x-y). Obstacles are the collision geoms' footprints from "
                     "obstacles.json (boxes rotated; cylinders, spheres, ellipsoids as their projected outlines). "
                     "Avoid and brake markers sit where the drone was when the frame was taken; thin lines lead to "
                     "each avoid setpoint. " + ("; ".join(notes) + "." if notes else "")))
    else:
        out.append('<p class="note">No trajectory.csv: no top-down view.</p>')
    if run.clear is not None and len(run.clear["t"]) and np.isfinite(run.clear["clearance_m"]).any():
        plots.plot_clearance(run, os.path.join(plot_dir, f"{base}_clearance.png"))
        figs.append((f"{base}_clearance.png", "Ground-truth clearance over time: the vehicle's collision shape to the "
                     "nearest obstacle (near misses are entries under the red line), and the CoM to the nearest obstacle "
                     "surface (inside the bubble under the orange line). Values above the plot's top are clipped."))
    elif run.clear is None:
        out.append('<p class="note">No clearance.csv: no clearance plot.</p>')
    else:
        out.append('<p class="note">No obstacle clearance recorded (no obstacles in the world).</p>')
    if run.dec is not None and len(run.dec["t"]):
        plots.plot_decisions(run, os.path.join(plot_dir, f"{base}_decisions.png"))
        figs.append((f"{base}_decisions.png", "Decision of every perception frame (decisions.csv; an avoid or brake acts "
                     "after the SAA latency), and the grid's object counts."))
    elif m.get("saa_enabled") is False:
        out.append('<p class="note">SAA off: no perception frames, so no decision timeline.</p>')
    else:
        out.append('<p class="note">No perception frames in decisions.csv: no decision timeline.</p>')
    if m.get("timing_ms"):
        plots.plot_timing(run, stages, os.path.join(plot_dir, f"{base}_timing.png"))
        figs.append((f"{base}_timing.png", "Per-stage time per perception frame, p50 and p95, from metrics.json "
                     "(timing: it varies between identical runs)."))
    elif m.get("saa_enabled"):
        out.append('<p class="note">No per-stage timing in metrics.json.</p>')
    if run.explored is not None and len(run.explored["t"]):
        plots.plot_explored(run, os.path.join(plot_dir, f"{base}_explored.png"))
        figs.append((f"{base}_explored.png", "Exploration: the share of the ground-truth free cells reachable from "
                     "the start that the 2D map knows (free or occupied), per depth frame (explored.csv)."))
    return out, figs


def plots_row(run, figs, rel_plot_dir):
    """The run's own map images (exploration) and its plots, with captions."""
    maps = [(f, cap) for f, cap in (
        ("map2d.png", "The final 2D planning grid at flight height with the flown path, the goals and every replan "
         "by its trigger (saa_sim draws it: map2d.png)."),
        ("map3d_top.png", "The final 3D OctoMap (map.bt) from above: each column's highest occupied leaf, coloured "
         "by its height (saa_sim draws it: map3d_top.png)."))
        if os.path.isfile(os.path.join(run.path, f))]
    if not (figs or maps):
        return ""
    out = ['<div class="plots">']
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
    return "".join(out)


def diagnostic_images(run, max_images):
    """Thumbnails of up to max_images of the run's images, the rest as links."""
    out = []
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
    elif run.metrics.get("saa_enabled"):
        out.append('<p class="note">No diagnostic images (the run was made with <code>--images none</code>, '
                   "or no frame avoided or braked).</p>")
    return "".join(out)


def run_section(run, plot_dir, rel_plot_dir, max_images, stages):
    out = run_header(run)
    notes, figs = run_plots(run, plot_dir, stages)
    return "".join(out + notes) + plots_row(run, figs, rel_plot_dir) + diagnostic_images(run, max_images)
