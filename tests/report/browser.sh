# shellcheck shell=bash disable=SC2154  # tmp, saa_sim, chromium and python are the caller's
# Checks shared by the report's browser tests (tests/report/*_test.sh source this file).
# The caller sets tmp (a scratch folder), saa_sim, chromium, python and a fail MESSAGE function.
#
#   require_tools         fails unless saa_sim is built and chromium and matplotlib are installed
#   page_refs PAGE        no http:// or https:// anywhere in PAGE, no external resource
#                         tags, every src and href a relative path to a local file that
#                         exists or a #fragment naming an id on the page; prints the
#                         number of <img> tags
#   chrome ARGS...        headless Chromium, a fresh profile and HOME in ${tmp}, no
#                         network services, --no-sandbox (needed as root), bounded by timeout
#   images_loaded PAGE N  renders PAGE and checks that all its N images loaded: the
#                         page's own script writes data-images-loaded and
#                         data-images-total into <body> on load (read back with --dump-dom);
#                         prints "loaded/total"

require_tools() {
  [ -x "${saa_sim}" ] || fail "${saa_sim} is missing (build first)"
  [ -x "${chromium}" ] || fail "${chromium} is missing (scripts/setup installs Debian's chromium)"
  "${python}" -c 'import matplotlib' 2>/dev/null || fail "${python} cannot import matplotlib (scripts/setup installs it)"
}

page_refs() {
  "${python}" - "$1" <<'PY' || fail "links and images of $1"
import os, sys
from html.parser import HTMLParser
page = sys.argv[1]
root = os.path.dirname(page)
text = open(page, encoding="utf-8").read()
errors = []
for scheme in ("http://", "https://"):
    if scheme in text.lower():
        errors.append(f"the page contains {scheme}")

class Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs, self.ids, self.imgs = [], set(), 0
    def handle_starttag(self, tag, attrs):
        self.imgs += tag == "img"
        for k, v in attrs:
            if k == "id":
                self.ids.add(v)
            if k in ("src", "href") and v is not None:
                self.refs.append((tag, v))
            if tag in ("link", "iframe", "object", "embed") or (tag == "script" and k == "src"):
                errors.append(f"external resource tag <{tag}>")

p = Refs()
p.feed(text)
for tag, ref in p.refs:
    if ref.startswith("#"):
        if ref[1:] not in p.ids:
            errors.append(f"<{tag}> {ref}: no element has that id")
    elif ":" in ref or ref.startswith("/"):
        errors.append(f"<{tag}> {ref} is not a relative local path")
    elif not os.path.isfile(os.path.join(root, ref)):
        errors.append(f"<{tag}> {ref} does not exist")
if errors:
    print("\n".join(errors), file=sys.stderr)
    sys.exit(1)
print(p.imgs)
PY
}

chrome() {  # extra arguments...
  rm -rf "${tmp}/profile"
  HOME="${tmp}/home" XDG_CONFIG_HOME="${tmp}/home/.config" XDG_CACHE_HOME="${tmp}/home/.cache" \
    timeout 90 "${chromium}" --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="${tmp}/profile" "$@" 2>>"${tmp}/chromium.log"
}

images_loaded() {  # PAGE N_IMG
  local body loaded total
  chrome --dump-dom --virtual-time-budget=5000 --window-size=1280,2400 "file://$1" >"${tmp}/dom.html" ||
    { tail -20 "${tmp}/chromium.log" >&2; fail "chromium --dump-dom failed"; }
  body="$(grep -o '<body[^>]*>' "${tmp}/dom.html" | head -1)"
  loaded="$(sed -n 's/.*data-images-loaded="\([0-9]*\)".*/\1/p' <<<"${body}")"
  total="$(sed -n 's/.*data-images-total="\([0-9]*\)".*/\1/p' <<<"${body}")"
  if [ -z "${loaded}" ] || [ -z "${total}" ]; then fail "the rendered <body> has no image counts: ${body}"; fi
  [ "${total}" -gt 0 ] || fail "the rendered page counted no images"
  [ "${total}" -eq "$2" ] || fail "the page's script counted ${total} images, the file has $2"
  [ "${loaded}" -eq "${total}" ] || fail "only ${loaded} of ${total} images loaded in Chromium"
  echo "${loaded}/${total}"
}
