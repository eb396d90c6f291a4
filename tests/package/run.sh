#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and builds a consumer with find_package.
set -euo pipefail
BUILD="$1"; SRC="$2"; FLAGS="${3:-}"
PREFIX="$(mktemp -d)"; trap 'rm -rf "$PREFIX"' EXIT
cmake --install "$BUILD" --prefix "$PREFIX/install" >/dev/null
cmake -S "$SRC" -B "$PREFIX/consumer" -DCMAKE_PREFIX_PATH="$PREFIX/install" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS" >/dev/null
cmake --build "$PREFIX/consumer" >/dev/null
"$PREFIX/consumer/consumer"
echo "package test: find_package(bearing_cert) consumer built and ran"
