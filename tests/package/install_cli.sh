#!/usr/bin/env bash
# `cmake --install` puts a working CLI in bin/, its man page in
# share/man/man1 (every subcommand has a section) and a bash completion that
# completes subcommands.
# Usage: install_cli.sh BUILD_DIR EXAMPLES_DIR
set -euo pipefail
BUILD="$1"; EX="$2"
PREFIX="$(mktemp -d)"; trap 'rm -rf "$PREFIX"' EXIT
cmake --install "$BUILD" --prefix "$PREFIX" >/dev/null
fail() { echo "install test: $*" >&2; exit 1; }
BIN="$PREFIX/bin/bearing-cert"
[[ -x "$BIN" ]] || fail "no executable bin/bearing-cert"
out="$("$BIN" certify "$EX/cube.json")" || fail "installed bearing-cert certify cube.json exited $?"
grep -q "Theorem 2 hypotheses: verified" <<<"$out" || fail "installed certify did not verify the cube"
MAN="$PREFIX/share/man/man1/bearing-cert.1"
[[ -s "$MAN" ]] || fail "no man page share/man/man1/bearing-cert.1"
page="$(MANWIDTH=100 man -l "$MAN" 2>/dev/null || groff -man -Tutf8 "$MAN")"
for sub in $("$BIN" --help | awk '/^Subcommands:/{on=1; next} on && /^  [a-z]/{print $1}'); do
  grep -q "Usage: bearing-cert $sub " <<<"$page" || fail "the man page has no section for '$sub'"
done
grep -q "$PREFIX" "$MAN" && fail "the man page names the install prefix instead of bearing-cert"
COMP="$PREFIX/share/bash-completion/completions/bearing-cert"
[[ -s "$COMP" ]] || fail "no bash completion"
words="$(bash -c "source '$COMP'; COMP_WORDS=(bearing-cert har); COMP_CWORD=1; _bearing_cert; echo \${COMPREPLY[*]}")"
[[ "$words" == "hardware" ]] || fail "completion of 'har' gave '$words', expected 'hardware'"
echo "install test: bin/bearing-cert certifies the cube; man page with every subcommand; bash completion"
