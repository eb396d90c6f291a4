#!/usr/bin/env bash
# Command 1 of the README: install what the CLI and the Python module need,
# build them, install them (bin/bearing-cert, its man page and bash completion,
# the module bearing_cert, under /usr/local or $BC_PREFIX), and certify the bundled cube of the paper's Section V
# (Theorem 2 with a = 0.2, b = 5, h = 5, T = 4, gamma = 0.5).
set -euo pipefail
cd "$(dirname "$0")/.."
# BC_BUILD_DIR: the build directory (default build/).
BUILD_DIR="${BC_BUILD_DIR:-build}"
BC_MINIMAL=1 BC_TARGETS="bearing-cert bearing-cert-man bc_python" scripts/setup.sh "$BUILD_DIR"
scripts/install.sh "$BUILD_DIR"
exec "$BUILD_DIR/apps/bearing-cert" certify examples/cube.json "$@"
