#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and builds a consumer with
# find_package, in Release with the default flags (FLAGS only adds sanitizers):
# the honest-rounding flags must reach it through the exported targets, and the
# consumer checks its interval enclosures against exact rationals.
# Usage: run.sh BUILD_DIR CONSUMER_SOURCE_DIR [FLAGS]
set -euo pipefail
BUILD="$1"; SRC="$2"; FLAGS="${3:-}"
PREFIX="$(mktemp -d)"; trap 'rm -rf "$PREFIX"' EXIT
cmake --install "$BUILD" --prefix "$PREFIX/install" >/dev/null
targets=$(find "$PREFIX/install" -name bearing_certTargets.cmake)
for flag in -frounding-math -ffp-contract=off -fno-fast-math; do
  if ! grep -q -- "INTERFACE_COMPILE_OPTIONS.*$flag" "$targets"; then
    echo "package test: the exported targets lack $flag in INTERFACE_COMPILE_OPTIONS" >&2; exit 1
  fi
done
log="$PREFIX/build.log"
if ! { cmake -S "$SRC" -B "$PREFIX/consumer" -DCMAKE_PREFIX_PATH="$PREFIX/install" -DCMAKE_BUILD_TYPE=Release \
         -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS" &&
       cmake --build "$PREFIX/consumer"; } >"$log" 2>&1; then
  cat "$log" >&2; echo "package test: the consumer did not build" >&2; exit 1
fi
"$PREFIX/consumer/consumer"
echo "package test: find_package(bearing_cert) consumer built and ran; its enclosures contain the exact values"
