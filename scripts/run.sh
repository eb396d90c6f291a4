#!/usr/bin/env bash
# Command 1 of the README: install what the CLI needs, build it, install it
# (bin/bearing-cert, its man page and bash completion under /usr/local, or
# $BC_PREFIX), and certify the bundled cube of the paper's Section V
# (Theorem 2 with a = 0.2, b = 5, h = 5, T = 4, gamma = 0.5).
set -euo pipefail
cd "$(dirname "$0")/.."
BC_MINIMAL=1 BC_TARGETS=bearing-cert scripts/setup.sh build
SUDO=""
if [[ $(id -u) -ne 0 && -z "${BC_PREFIX:-}" ]]; then SUDO="sudo"; fi
$SUDO cmake --install build ${BC_PREFIX:+--prefix "$BC_PREFIX"} >/dev/null
exec build/apps/bearing-cert certify examples/cube.json "$@"
