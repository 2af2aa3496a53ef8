#!/usr/bin/env bash
# Browser check of scripts/report: flies a short batch (tree_approach and thrown_box
# as in tests/data/baseline_short.args, but with diagnostic images at avoid events,
# plus hover, which has no SAA and is not in the baseline, plus 4 s of explore_city,
# whose report has its own plots and map images), writes the report against
# tests/data/baseline_short, and checks that
#   1. report.html exists, has no http:// or https:// anywhere, and every src/href is a
#      relative path to a local file that exists or an id on the page; it shows every
#      run, the four plots of each SAA run, hover's top-down view only, diagnostic
#      images, and the verdicts, before the provenance;
#   2. headless Chromium renders it: a screenshot of the expected size with substantial
#      non-white, multi-coloured content;
#   3. every image loaded: the page's own script writes data-images-loaded and
#      data-images-total into <body> on load, read back with --dump-dom; loaded must
#      equal total, total must equal the <img> count of the file, and be > 0.
# (The link and image checks are tests/report/browser.sh's.)
#
#   tests/report/report_test.sh SOURCE_DIR BUILD_DIR     (ctest -L report runs it)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 SOURCE_DIR BUILD_DIR" >&2
  exit 2
fi
src="$(cd "$1" && pwd)"
build="$(cd "$2" && pwd)"
saa_sim="${build}/bin/saa_sim"
chromium=/usr/bin/chromium
python=/usr/bin/python3
fail() {
  echo "report_test: FAIL: $*" >&2
  exit 1
}
# shellcheck source=SCRIPTDIR/browser.sh
. "${src}/tests/report/browser.sh"
require_tools

tmp="$(mktemp -d)"
trap 'rm -rf "${tmp}"' EXIT
batch="${tmp}/batch"

# 1. A short batch with images. The baseline's own arguments, with --images events.
args="$(sed 's/--images none/--images events/' "${src}/tests/data/baseline_short.args")"
case "${args}" in *"--images events"*) ;; *) fail "tests/data/baseline_short.args has no '--images none' to replace" ;; esac
# shellcheck disable=SC2086  # the arguments file is split into words on purpose
(cd "${src}" && LP_NUM_THREADS=1 "${saa_sim}" batch ${args} scenarios/hover.yaml --out "${batch}") \
  >"${tmp}/batch.log" 2>&1 || [ $? -eq 1 ] || { cat "${tmp}/batch.log" >&2; fail "saa_sim batch failed"; }
(cd "${src}" && LP_NUM_THREADS=1 "${saa_sim}" run scenarios/explore_city.yaml --set duration_s=4 \
  --quiet --out "${batch}/explore_city") >>"${tmp}/batch.log" 2>&1 || [ $? -eq 1 ] ||
  { cat "${tmp}/batch.log" >&2; fail "saa_sim run explore_city failed"; }
for run in tree_approach thrown_box hover explore_city; do
  [ -f "${batch}/${run}/metrics.json" ] || { cat "${tmp}/batch.log" >&2; fail "batch wrote no ${run}/metrics.json"; }
done
ls "${batch}"/*/images/*.png >/dev/null 2>&1 || fail "the batch wrote no diagnostic images"

# 2. The report, with regression verdicts against the short baseline.
"${src}/scripts/report" "${batch}" --baseline "${src}/tests/data/baseline_short" \
  --tolerances "${src}/results/tolerances.yaml" --saa-sim "${saa_sim}" >"${tmp}/report.log" 2>&1 ||
  { cat "${tmp}/report.log" >&2; fail "scripts/report failed"; }
grep -qx "report: ${batch}/report.html" "${tmp}/report.log" || fail "scripts/report did not print the report's path"
page="${batch}/report.html"
[ -s "${page}" ] || fail "no ${page}"

# 3. Static checks of the page: no network, local relative files only, expected content.
n_img="$(page_refs "${page}")"
"${python}" - "${page}" <<'PY' || fail "static checks of report.html"
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
errors = []
srcs = set(re.findall(r'<img[^>]* src="([^"]*)"', text))
for run in ("tree_approach", "thrown_box"):
    for kind in ("topdown", "clearance", "decisions", "timing"):
        if f"report/{run}_{kind}.png" not in srcs:
            errors.append(f"no {kind} plot for {run}")
    if not any(s.startswith(f"{run}/images/frame_") for s in srcs):
        errors.append(f"no diagnostic image of {run}")
for img in ("report/explore_city_explored.png", "explore_city/map2d.png", "explore_city/map3d_top.png"):
    if img not in srcs:
        errors.append(f"the exploration run does not show {img}")
for needle in ("map prec.", "map recall", "explored"):
    if f">{needle}<" not in text:
        errors.append(f"the summary table has no {needle!r} column")
if "report/hover_topdown.png" not in srcs:
    errors.append("no top-down plot for hover")
if any(s.startswith("report/hover_") and not s.endswith("_topdown.png") for s in srcs):
    errors.append("hover (no SAA, no obstacles) has plots it has no data for")
for needle in ('id="run-tree_approach"', 'id="run-thrown_box"', 'id="run-hover"', 'id="run-explore_city"', "against baseline",
               "new (not in baseline)", 'class="pass"'):
    if needle not in text:
        errors.append(f"the page lacks {needle!r}")
order = [text.find(f'<h2 id="{i}">') for i in ("regression", "summary", "runs", "provenance")]
if min(order) < 0 or order != sorted(order) or 'id="campaign"' in text:
    errors.append(f"a suite's page is not regression, summary, runs, provenance (and no campaign): {order}")
if errors:
    print("\n".join(errors), file=sys.stderr)
    sys.exit(1)
PY

# 4. Headless Chromium: a screenshot, then the DOM after the load event.
chrome --screenshot="${tmp}/shot.png" --window-size=1280,2400 "file://${page}" >/dev/null ||
  { tail -20 "${tmp}/chromium.log" >&2; fail "chromium --screenshot failed"; }
[ -s "${tmp}/shot.png" ] || fail "chromium wrote no screenshot"
loaded="$(images_loaded "${page}" "${n_img}")"

# 5. The screenshot is a real 1280x2400 image with plots on it, not a blank page.
"${python}" - "${tmp}/shot.png" <<'PY' || fail "the screenshot does not show a rendered report"
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
import numpy as np
a = mpimg.imread(sys.argv[1])  # float RGB(A) in [0, 1]
h, w = a.shape[:2]
assert (w, h) == (1280, 2400), f"screenshot is {w}x{h}, expected 1280x2400"
rgb = a[..., :3]
non_white = (rgb.min(axis=2) < 0.9).mean()
colourful = ((rgb.max(axis=2) - rgb.min(axis=2)) > 0.25).mean()
colours = len(np.unique((rgb * 15).round().astype(np.uint8).reshape(-1, 3), axis=0))
print(f"screenshot {w}x{h}: {100 * non_white:.1f}% non-white, {100 * colourful:.1f}% saturated, {colours} colours")
assert non_white > 0.05, "the screenshot is almost all white"
assert colourful > 0.01, "the screenshot has almost no colour (no plots rendered?)"
assert colours > 50, "the screenshot has too few distinct colours"
PY
echo "report_test: ok: ${loaded} images loaded"
