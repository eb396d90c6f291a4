#!/usr/bin/env bash
# Renders the report of every bundled formation in headless Chromium (issue 5):
# every <img> of report.html exists and is a valid PNG, every linked SVG is an
# SVG document, Chromium decodes all of them (a probe page reads naturalWidth
# through --dump-dom), and the 1200x3000 screenshot of each report is not blank
# (several times the size of a blank page's screenshot, and different from it).
# Also: a missing gnuplot makes `report` fail with one line and exit 2, leaving
# no directory behind.
# Usage: render_in_chromium.sh BEARING_CERT_BIN EXAMPLES_DIR
set -euo pipefail
BIN=${1:?usage: render_in_chromium.sh BEARING_CERT_BIN EXAMPLES_DIR}
EXAMPLES=${2:?usage: render_in_chromium.sh BEARING_CERT_BIN EXAMPLES_DIR}
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $CHROMIUM ]]; then
  echo "render_in_chromium: $CHROMIUM not found: install the Debian package chromium" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

chromium() {
  local profile
  profile=$(mktemp -d "$work/profile.XXXXXX")
  timeout 90 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" "$@" \
    2>/dev/null
}

# A whole PNG: its signature first and its IEND chunk (with its fixed CRC) last;
# Chromium shows a truncated PNG partly, so the end is checked here.
is_png() {
  [[ $(od -An -tx1 -N8 "$1" | tr -d ' \n') == 89504e470d0a1a0a ]] &&
    [[ $(tail -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 49454e44ae426082 ]]
}
# Width and height from the IHDR chunk.
png_dims() { od -An -tu1 -j16 -N8 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4 "x" $5*16777216+$6*65536+$7*256+$8}'; }
size_of() { stat -c %s "$1"; }

# A blank page rendered the same way: the reference a real report must differ from.
printf '<!DOCTYPE html><html><body></body></html>\n' >"$work/blank.html"
chromium --screenshot="$work/blank.png" --window-size=1200,3000 "file://$work/blank.html" >/dev/null
is_png "$work/blank.png" || fail "blank reference screenshot is not a PNG"
blank_size=$(size_of "$work/blank.png")

probe_imgs=""
for example in cube six_robots box_not_rigid; do
  out="$work/$example"
  set +e
  "$BIN" report "$EXAMPLES/$example.json" --out "$out" >"$work/$example.stdout" 2>"$work/$example.stderr"
  rc=$?
  set -e
  # Exit status as certify: the cube is verified, the other two fail a hypothesis.
  want=1
  [[ $example == cube ]] && want=0
  if [[ $rc != "$want" ]]; then
    fail "$example: report exited $rc, expected $want: $(cat "$work/$example.stderr")"
    continue
  fi
  first=$(head -n 1 "$out/report.md")
  case $example in
    cube) [[ $first == "# VERIFIED:"* ]] || fail "$example: first line of report.md is not the verdict: $first" ;;
    *) [[ $first == "# FAILS:"* ]] || fail "$example: a failing formation must say so in its first line: $first" ;;
  esac
  # Every <img src> exists and is a PNG; every linked .svg is an SVG document.
  n=0
  while read -r src; do
    n=$((n + 1))
    [[ -f $out/$src ]] || { fail "$example: missing image $src"; continue; }
    is_png "$out/$src" || fail "$example: $src is not a PNG"
    probe_imgs+="<img src=\"$example/$src\">"
  done < <(grep -o '<img src="[^"]*"' "$out/report.html" | sed 's/<img src="//; s/"$//')
  [[ $n -ge 8 ]] || fail "$example: report.html shows $n images, expected the 8 figures"
  while read -r svg; do
    [[ -f $out/$svg ]] || { fail "$example: missing SVG $svg"; continue; }
    grep -q '<svg' "$out/$svg" && grep -q '</svg>' "$out/$svg" || fail "$example: $svg is not an SVG document"
    probe_imgs+="<img src=\"$example/$svg\">"
  done < <(grep -o 'href="[^"#]*\.svg"' "$out/report.html" | sed 's/href="//; s/"$//' | sort -u)
  # The screenshot: the right size, and not blank.
  chromium --screenshot="$work/$example.png" --window-size=1200,3000 "file://$out/report.html" >/dev/null
  if ! is_png "$work/$example.png"; then
    fail "$example: no screenshot"
    continue
  fi
  dims=$(png_dims "$work/$example.png")
  [[ $dims == 1200x3000 ]] || fail "$example: screenshot is $dims, expected 1200x3000"
  size=$(size_of "$work/$example.png")
  if ((size < 4 * blank_size)) || cmp -s "$work/$example.png" "$work/blank.png"; then
    fail "$example: the screenshot looks blank ($size bytes; a blank page gives $blank_size)"
  fi
  echo "$example: $n figures, screenshot $dims, $size bytes (blank page: $blank_size)"
done

# Chromium itself must decode every image: a probe page records naturalWidth.
cat >"$work/probe.html" <<EOF
<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>$probe_imgs
<script>
window.addEventListener('load', function () {
  var bad = [], imgs = document.images;
  for (var i = 0; i < imgs.length; ++i)
    if (!imgs[i].complete || !(imgs[i].naturalWidth > 0)) bad.push(imgs[i].getAttribute('src'));
  var p = document.createElement('p');
  p.id = 'result';
  p.textContent = (bad.length ? 'BROKEN ' + bad.join(' ') : 'DECODED ' + imgs.length);
  document.body.appendChild(p);
});
</script></body></html>
EOF
result=$(chromium --dump-dom --virtual-time-budget=10000 "file://$work/probe.html" | grep -o '<p id="result">[^<]*' || true)
case $result in
  *DECODED*) echo "chromium decoded every image: ${result#*>}" ;;
  *) fail "chromium could not decode every image: ${result:-no result from --dump-dom}" ;;
esac

# A missing gnuplot: one line on stderr, exit 2, no directory.
set +e
BEARING_CERT_GNUPLOT="$work/no-such-gnuplot" "$BIN" report "$EXAMPLES/cube.json" --out "$work/nognuplot" \
  >/dev/null 2>"$work/nognuplot.stderr"
rc=$?
set -e
[[ $rc == 2 ]] || fail "missing gnuplot: exit $rc, expected 2"
[[ $(wc -l <"$work/nognuplot.stderr") == 1 ]] || fail "missing gnuplot: expected one line on stderr: $(cat "$work/nognuplot.stderr")"
grep -q "gnuplot not found" "$work/nognuplot.stderr" || fail "missing gnuplot: unclear message: $(cat "$work/nognuplot.stderr")"
[[ ! -e $work/nognuplot ]] || fail "missing gnuplot: a directory was left behind"
ls "$work" | grep -q '^nognuplot\.tmp' && fail "missing gnuplot: a staging directory was left behind"

if ((failures)); then
  echo "render_in_chromium: $failures failure(s)" >&2
  exit 1
fi
echo "render_in_chromium: all reports render"
