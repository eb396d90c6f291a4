#!/usr/bin/env bash
# Installs what is missing (Debian 12, apt-get), configures and builds bearing-cert.
# Idempotent: with everything installed and built it only checks and returns.
# Usage: scripts/setup.sh [build-dir] [extra cmake args...]
# BC_TARGETS="bearing-cert" limits the build to those targets (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
shift || true

PACKAGES=(cmake g++ make libeigen3-dev libspectra-dev libboost-dev libnlopt-cxx-dev catch2
  librapidcheck-dev libcli11-dev nlohmann-json3-dev libsuitesparse-dev libgmp-dev nettle-dev libbenchmark-dev
  gnuplot-nox chromium clang libclang-rt-14-dev clang-format clang-tidy python3-jsonschema libyaml-cpp-dev python3-yaml
  pybind11-dev python3-dev python3-numpy python3-pytest libmatio-dev help2man poppler-utils)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq >&2
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DBEARING_CERT_WERROR=ON "$@" >&2
fi
targets=()
for t in ${BC_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j"$(nproc)" "${targets[@]}" >&2
