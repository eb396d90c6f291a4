#!/usr/bin/env bash
# Builds the libFuzzer target for the formation-file parser with clang
# (AddressSanitizer + UBSan) and fuzzes it for a bounded time, seeded with the
# bundled formations and the bad-input catalogue.
# Usage: scripts/fuzz.sh [seconds=60] [extra libFuzzer args...]
# A longer campaign: scripts/fuzz.sh 3600 -jobs=2 -workers=2
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-60}"
shift || true
for p in clang libclang-rt-14-dev; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >&2
    break
  fi
done
OUT=build-fuzz
mkdir -p "$OUT/corpus"
BIN="$OUT/formation_fuzz"
SRC=(tests/fuzz/formation_fuzz.cc lib/formation_io.cc lib/formation.cc)
if [[ ! -x "$BIN" ]] || [[ -n "$(find "${SRC[@]}" lib/*.h -newer "$BIN" 2>/dev/null)" ]]; then
  clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I. -isystem /usr/include/eigen3 "${SRC[@]}" -o "$BIN"
fi
cp -n examples/*.json tests/bad_inputs/*.json "$OUT/corpus/" 2>/dev/null || true
# Crashes land in $OUT/artifacts; -max_len bounds the input size.
mkdir -p "$OUT/artifacts"
"$BIN" "$OUT/corpus" -artifact_prefix="$OUT/artifacts/" -max_total_time="$SECONDS_TO_RUN" -max_len=65536 \
  -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$@" 2>"$OUT/fuzz.log" || {
  tail -40 "$OUT/fuzz.log" >&2
  echo "fuzz: FAILED; the crashing input is in $OUT/artifacts/" >&2
  exit 1
}
grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$OUT/fuzz.log" >&2 || true
echo "fuzz: no crash in ${SECONDS_TO_RUN}s" >&2
