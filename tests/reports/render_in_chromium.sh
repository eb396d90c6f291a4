#!/usr/bin/env bash
# Renders the report of every bundled formation in headless Chromium (issue 5):
# every <img> of report.html exists and is a valid PNG, every linked SVG is an
# SVG document, Chromium decodes all of them (a probe page reads naturalWidth
# through --dump-dom), and the 1200x3000 screenshot of each report is not blank
# (several times the size of a blank page's screenshot, and different from it).
# report.pdf (printed by `report` with headless Chromium): pdftoppm renders
# every page, none is blank (pixel variance), and pdftotext finds the verdict
# on page 1 (for cube and box_not_rigid); without Chromium (the other
# formations) the report says so and has no PDF.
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

probe_imgs=""
rendered=()
examples=()
for f in "$EXAMPLES"/*.json; do
  [[ "$f" == *.profile.json ]] && continue  # robot profiles (hardware --profile), not formations
  examples+=("$(basename "$f" .json)")
done
((${#examples[@]} >= 3)) || fail "expected the bundled formations in $EXAMPLES"
for example in "${examples[@]}"; do
  out="$work/$example"
  # report.pdf for a verified and a failing formation (Chromium is slow to
  # start); the others are written as without Chromium (BEARING_CERT_CHROMIUM empty).
  case $example in
    cube | box_not_rigid) chromium_env=() ;;
    *) chromium_env=(BEARING_CERT_CHROMIUM=) ;;
  esac
  set +e
  env "${chromium_env[@]}" "$BIN" report "$EXAMPLES/$example.json" --out "$out" >"$work/$example.stdout" \
    2>"$work/$example.stderr"
  rc=$?
  set -e
  # Exit status as certify (0 verified, 1 refuted, 3 inconclusive); the paper's
  # cube is verified, the six robots and the box fail a hypothesis.
  case $example in
    cube) want=0 ;;
    six_robots | box_not_rigid) want=1 ;;
    *) want=$rc ;;
  esac
  if [[ $rc != "$want" ]] || ! [[ $rc =~ ^[013]$ ]]; then
    fail "$example: report exited $rc, expected ${want/#$rc/0, 1 or 3}: $(cat "$work/$example.stderr")"
    continue
  fi
  # The verdict is the first line; a failing formation says so there.
  first=$(head -n 1 "$out/report.md")
  case $rc in
    0) [[ $first == "# VERIFIED:"* ]] || fail "$example: first line of report.md is not the verdict: $first" ;;
    1) [[ $first == "# FAILS:"* ]] || fail "$example: a failing formation must say so in its first line: $first" ;;
    3) [[ $first == "# NOT CERTIFIED:"* ]] || fail "$example: first line of report.md is not the verdict: $first" ;;
  esac
  # Every <img src> exists and is a PNG; every linked .svg is an SVG document.
  pngs=()
  while read -r src; do
    [[ -f $out/$src ]] || { fail "$example: missing image $src"; continue; }
    pngs+=("$out/$src")
    probe_imgs+="<img src=\"$example/$src\">"
  done < <(grep -o '<img src="[^"]*"' "$out/report.html" | sed 's/<img src="//; s/"$//')
  n=${#pngs[@]}
  [[ $n -ge 8 ]] || fail "$example: report.html shows $n images, expected the 8 figures"
  # All heads and all tails in one read each (processes are slow to start here).
  if ((n > 0)); then
    heads=$(head -q -c 8 "${pngs[@]}" | od -An -v -tx1 | tr -d ' \n')
    tails=$(tail -q -c 8 "${pngs[@]}" | od -An -v -tx1 | tr -d ' \n')
    want_heads=$(printf '89504e470d0a1a0a%.0s' $(seq "$n"))
    want_tails=$(printf '49454e44ae426082%.0s' $(seq "$n"))
    if [[ $heads != "$want_heads" || $tails != "$want_tails" ]]; then
      for f in "${pngs[@]}"; do is_png "$f" || fail "$example: ${f#"$out"/} is not a whole PNG"; done
    fi
  fi
  svgs=()
  while read -r svg; do
    [[ -f $out/$svg ]] || { fail "$example: missing SVG $svg"; continue; }
    svgs+=("$out/$svg")
    probe_imgs+="<img src=\"$example/$svg\">"
  done < <(grep -o 'href="[^"#]*\.svg"' "$out/report.html" | sed 's/href="//; s/"$//' | sort -u)
  ((${#svgs[@]} >= 8)) || fail "$example: report.html links ${#svgs[@]} SVGs, expected the 8 figures"
  if ((${#svgs[@]})); then
    for tag in '<svg' '</svg>'; do
      while read -r bad; do fail "$example: ${bad#"$out"/} is not an SVG document (no $tag)"; done \
        < <(grep -L -e "$tag" "${svgs[@]}" || true)
    done
  fi
  echo "$example: $n figures as PNG and SVG"
  rendered+=("$example")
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
# Chromium mostly waits while it starts, so the renders run side by side.
chromium --screenshot="$work/blank.png" --window-size=1200,3000 "file://$work/blank.html" >/dev/null &
for example in "${rendered[@]}"; do
  chromium --screenshot="$work/$example.png" --window-size=1200,3000 "file://$work/$example/report.html" >/dev/null &
done
result=$(chromium --dump-dom --virtual-time-budget=10000 "file://$work/probe.html" | grep -o '<p id="result">[^<]*' || true)
wait

# The screenshots: the right size, and not blank.
is_png "$work/blank.png" || fail "blank reference screenshot is not a PNG"
blank_size=$(size_of "$work/blank.png")
for example in "${rendered[@]}"; do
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
  echo "$example: screenshot $dims, $size bytes (blank page: $blank_size)"
done
case $result in
  *DECODED*) echo "chromium decoded every image: ${result#*>}" ;;
  *) fail "chromium could not decode every image: ${result:-no result from --dump-dom}" ;;
esac

# report.pdf: every page rendered (pdftoppm, 24 dpi grey) and not blank, the
# verdict (report.md's first line) in the text of page 1.
pdfs=0
for example in "${rendered[@]}"; do
  pdf="$work/$example/report.pdf"
  if [[ $example != cube && $example != box_not_rigid ]]; then
    # Without Chromium: the report is written as usual, says so, and has no PDF.
    [[ ! -e $pdf ]] || fail "$example: a report.pdf was written without Chromium"
    grep -q 'No `report.pdf`: headless Chromium was not found' "$work/$example/report.md" ||
      fail "$example: without Chromium, report.md does not say why there is no PDF"
    continue
  fi
  pdfs=$((pdfs + 1))
  if [[ ! -s $pdf ]] || [[ $(head -c 5 "$pdf") != "%PDF-" ]]; then
    fail "$example: no report.pdf"
    continue
  fi
  rm -f "$work/page"-*.pgm
  pdftoppm -r 24 -gray "$pdf" "$work/page" || fail "$example: pdftoppm cannot render report.pdf"
  pages=$(python3 - "$work"/page-*.pgm <<'PY'
import sys
blank = []
for path in sys.argv[1:]:
    data = open(path, "rb").read()
    # Binary PGM: "P5", width, height, maxval, then one byte per pixel.
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        start = at
        while not data[at:at + 1].isspace():
            at += 1
        fields.append(data[start:at])
    pixels = data[at + 1:]
    mean = sum(pixels) / len(pixels)
    variance = sum((p - mean) ** 2 for p in pixels) / len(pixels)
    if variance < 50:
        blank.append("%s (variance %.1f)" % (path.rsplit("/", 1)[-1], variance))
print(len(sys.argv) - 1, " ".join(blank))
PY
  )
  read -r count blank <<<"$pages"
  ((count >= 1)) || fail "$example: report.pdf has no page"
  [[ -z $blank ]] || fail "$example: blank page(s) in report.pdf: $blank"
  verdict=$(head -n 1 "$work/$example/report.md" | sed 's/^# //; s/\\//g' | tr -s ' ')
  page1=$(pdftotext -f 1 -l 1 "$pdf" - | tr '\n' ' ' | tr -s ' ')
  [[ $page1 == *"${verdict:0:60}"* ]] || fail "$example: page 1 of report.pdf lacks the verdict '${verdict:0:60}'"
  echo "$example: report.pdf, $count pages, none blank, the verdict on page 1"
done
((pdfs == 2)) || fail "expected report.pdf of cube and box_not_rigid, checked $pdfs"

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
