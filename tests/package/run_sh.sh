#!/usr/bin/env bash
# README command 1 on a build whose man page was never made (as on a fresh
# machine, where scripts/run.sh configures and builds the CLI alone): run.sh
# must still install bin/bearing-cert with its man page and certify the cube.
# Usage: run_sh.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
SRC="$1"; BUILD="$2"
PREFIX="$(mktemp -d)"; trap 'rm -rf "$PREFIX"' EXIT
fail() { echo "run.sh test: $*" >&2; exit 1; }
rm -f "$BUILD/apps/bearing-cert.1"
out="$(BC_BUILD_DIR="$BUILD" BC_PREFIX="$PREFIX" BC_NO_PTH=1 "$SRC/scripts/run.sh" 2>"$PREFIX/err")" ||
  fail "scripts/run.sh exited $?: $(tail -3 "$PREFIX/err")"
grep -q "Theorem 2 hypotheses: verified" <<<"$out" || fail "run.sh did not certify the cube"
[[ -x "$PREFIX/bin/bearing-cert" ]] || fail "no bin/bearing-cert under the prefix"
MAN="$PREFIX/share/man/man1/bearing-cert.1"
[[ -s "$MAN" ]] || fail "run.sh installed no man page share/man/man1/bearing-cert.1"
page="$(MANWIDTH=100 man -l "$MAN" 2>/dev/null)"
grep -q "Usage: bearing-cert certify " <<<"$page" || fail "the installed man page has no section for certify"
echo "run.sh test: bin/bearing-cert and its man page installed from a build without one; the cube certified"
