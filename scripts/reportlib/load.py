"""Reading what the report draws: the run folders, and what saa_sim says of them.

Nothing here classifies a run. `saa_sim summarize` does (its summary.json rows carry each
run's group, crash, clearance, near miss and twin; its stats.json the groups, the failures
and whether the batch is a campaign), `saa_sim stats --by` bins the envelope, `saa_sim
regress` judges, and `saa_sim registry` gives the metrics' labels, units, worse directions,
defaults and value lists. The report only reads these.
"""

import csv
import json
import math
import os
import subprocess

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class InputError(Exception):
    """Bad usage or unreadable input: reported in one line, exit code 2."""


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


class Registry:
    """`saa_sim registry`: every metrics.json field with its label, unit, worse direction,
    the default a run that does not record it used, and the values it takes in order."""

    def __init__(self, rows):
        self.rows = rows
        self.by_name = {m["name"]: m for m in rows}

    def default(self, name):
        return self.by_name[name]["default"]

    def values(self, name):
        return list(self.by_name[name]["values"])


class Run:
    """One run folder: its metrics and logs (any of which but metrics.json may be missing),
    and its summary row (summary.json: the run's classification), {} for a lone run."""

    def __init__(self, name, path, rel, registry, row):
        self.name = name
        self.path = path
        self.rel = rel  # the folder relative to the report's folder, for links
        self.row = row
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
        self._registry = registry

    def m(self, key, default=None):
        v = self.metrics.get(key, default)
        return default if v is None else v

    @property
    def batch(self):
        b = self.metrics.get("batch")
        return b if isinstance(b, dict) else {}

    @property
    def repeat(self):
        return self.batch.get("repeat")

    @property
    def drawn(self):
        """{key: value text} of batch.drawn's 'key=value' entries, in drawn order."""
        return dict(d.split("=", 1) for d in self.batch.get("drawn") or [] if isinstance(d, str) and "=" in d)

    def recorded(self, key):
        """(value, recorded): a number the run recorded, else the registry's default for it."""
        v = self.metrics.get(key)
        return (float(v), True) if isinstance(v, (int, float)) else (float(self._registry.default(key)), False)

    @property
    def near_miss_m(self):
        return self.recorded("near_miss_m")[0]

    @property
    def group(self):
        """(scenario, config, saa) as summarize classified it."""
        return self.row.get("scenario"), self.row.get("config"), self.row.get("saa")


def find_runs(folder, registry, rows):
    """(runs, single): the run folders of a batch folder (rows: summary.json by run), or the
    folder itself if it is a run."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder} is not a folder")
    if os.path.isfile(os.path.join(folder, "metrics.json")):
        return [Run(os.path.basename(os.path.abspath(folder)), folder, ".", registry, {})], True
    names = sorted(n for n in os.listdir(folder) if os.path.isfile(os.path.join(folder, n, "metrics.json")))
    if not names:
        raise InputError(f"{folder} has no metrics.json and no run folders with one "
                         "(expected a batch output folder or a run folder)")
    return [Run(n, os.path.join(folder, n), n, registry, rows.get(n, {})) for n in names], False


class Sim:
    """The saa_sim program the report asks: --saa-sim, else $SAA_SIM, else build/bin/saa_sim."""

    def __init__(self, path):
        self.path = path or os.environ.get("SAA_SIM") or os.path.join(REPO, "build", "bin", "saa_sim")

    def run(self, args, ok=(0,)):
        if not os.access(self.path, os.X_OK):
            raise InputError(f"{self.path} is not an executable (build first, or pass --saa-sim PATH or set SAA_SIM)")
        p = subprocess.run([self.path] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode not in ok:
            raise InputError(f"saa_sim {' '.join(args)} failed (exit {p.returncode}): {p.stderr.strip()}")
        return p.stdout

    def registry(self):
        try:
            return Registry(json.loads(self.run(["registry"])))
        except ValueError as e:
            raise InputError(f"saa_sim registry printed no JSON ({e})")

    def summarize(self, folder):
        """summary.json by run and stats.json, written afresh by `saa_sim summarize` (exit 1 only
        says some run did not pass), so the classification is this saa_sim's."""
        self.run(["summarize", folder], ok=(0, 1))
        rows = read_json(os.path.join(folder, "summary.json"))
        stats = read_json(os.path.join(folder, "stats.json"))
        if not isinstance(rows, list) or not isinstance(stats, dict) or not isinstance(stats.get("groups"), list):
            raise InputError(f"{folder}: summary.json or stats.json is not as saa_sim summarize writes them")
        return {r["run"]: r for r in rows}, stats

    def envelope(self, folder, specs):
        """`saa_sim stats DIR --by ...` (it writes DIR/stats_by.json): the cells and their bins."""
        self.run(["stats", folder] + [a for spec in specs for a in ("--by", spec)])
        return read_json(os.path.join(folder, "stats_by.json"))


def load_regress(args, folder, single, sim):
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
        # Exit 1 is "regressions found", a result, not an error.
        sim.run(["regress", "--baseline", args.baseline, "--current", folder, "--tolerances", tolerances], ok=(0, 1))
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
