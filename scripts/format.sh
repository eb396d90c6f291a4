#!/usr/bin/env bash
# Applies .clang-format to every tracked C++ file (what scripts/lint.sh checks).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cc' '*.h' | xargs clang-format -i
