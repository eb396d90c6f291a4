#!/usr/bin/env bash
# The house style, checked: every C++ file matches .clang-format, and the
# production translation units (lib, verify, analysis, reports, apps) pass
# .clang-tidy. Uses BUILD_DIR/compile_commands.json (default: build).
# Usage: scripts/lint.sh [build-dir]      (scripts/format.sh applies the format)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
mapfile -t all < <(git ls-files '*.cc' '*.h')
echo "lint: clang-format on ${#all[@]} files" >&2
clang-format --dry-run --Werror "${all[@]}"
mapfile -t prod < <(git ls-files 'lib/*.cc' 'verify/*.cc' 'analysis/*.cc' 'reports/*.cc' 'apps/*.cc')
echo "lint: clang-tidy on ${#prod[@]} translation units" >&2
printf '%s\n' "${prod[@]}" |
  xargs -P "$(nproc)" -n 4 clang-tidy -p "$BUILD_DIR" --quiet --extra-arg=-Wno-unknown-warning-option
echo "lint: clean" >&2
