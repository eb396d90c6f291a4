#!/usr/bin/env bash
# Command 2 of the README: install, build (warnings are errors) and run the
# whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
