#!/usr/bin/env bash
# Installs a build (the CLI, its man page and bash completion, the Python
# module when built) under /usr/local, or $BC_PREFIX, and makes the module
# importable by the `python3` on PATH when that is another interpreter of the
# same Python version than the one it was built for (e.g. pyenv's), through a
# .pth file in its site-packages.
# Usage: scripts/install.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
SUDO=""
if [[ $(id -u) -ne 0 && -z "${BC_PREFIX:-}" ]]; then SUDO="sudo"; fi
$SUDO cmake --install "$BUILD_DIR" ${BC_PREFIX:+--prefix "$BC_PREFIX"} >/dev/null
init="$(grep -m1 '/bearing_cert/__init__\.py$' "$BUILD_DIR/install_manifest.txt" 2>/dev/null || true)"
[[ -n "$init" ]] || exit 0  # no Python module in this build
[[ "${BC_NO_PTH:-0}" == 1 ]] && exit 0  # (tests: leave the interpreter's site-packages alone)
site_dir="$(dirname "$(dirname "$init")")"
command -v python3 >/dev/null || exit 0
if (cd / && python3 -c "import bearing_cert" 2>/dev/null); then exit 0; fi
built_for="$(grep -m1 '^BC_PYTHON_EXECUTABLE:' "$BUILD_DIR/CMakeCache.txt" | cut -d= -f2)"
version() { "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])'; }
if [[ -n "$built_for" && "$(version python3)" == "$(version "$built_for")" ]]; then
  purelib="$(python3 -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  $SUDO mkdir -p "$purelib"
  echo "$site_dir" | $SUDO tee "$purelib/bearing_cert.pth" >/dev/null
  echo "install: python3 ($(command -v python3)) finds bearing_cert through $purelib/bearing_cert.pth" >&2
fi
