#!/usr/bin/env bash
# Command 1 of the README: install, build, and certify the bundled cube of the
# paper's Section V (Theorem 2 with a = 0.2, b = 5, h = 5, T = 4, gamma = 0.5).
set -euo pipefail
cd "$(dirname "$0")/.."
BC_TARGETS=bearing-cert scripts/setup.sh build
exec build/apps/bearing-cert certify examples/cube.json "$@"
