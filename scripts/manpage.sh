#!/usr/bin/env bash
# Writes the man page bearing-cert(1) from the --help texts (help2man), with
# one section per subcommand, so the page and the CLI cannot drift apart.
# Usage: manpage.sh BEARING_CERT_BINARY OUTPUT.1
set -euo pipefail
BIN="$1"
OUT="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
{
  echo "[SUBCOMMANDS]"
  for sub in $("$BIN" --help | awk '/^Subcommands:/{on=1; next} on && /^  [a-z]/{print $1}'); do
    echo ".SS $sub"
    echo ".nf"
    "$BIN" "$sub" --help | sed -e "s#$BIN#bearing-cert#g" -e 's/\\/\\\\/g' -e 's/^\./\\\&./'
    echo ".fi"
  done
  echo "[FILES]"
  echo "Formation files are JSON (see the README shipped with the sources); robot profiles for"
  echo ".B hardware"
  echo "are JSON too. Examples are in the source tree under examples/."
  echo "[EXIT STATUS]"
  echo "0 success (certify, prove, hardware, report: everything verified); 1 something refuted (or a validation run"
  echo "exceeded a certified bound); 2 bad input or usage; 3 nothing refuted but something inconclusive;"
  echo "4 internal error (a bug)."
} >"$tmp/include"
help2man --no-info --no-discard-stderr --include="$tmp/include" \
  --name="check, design and certify prescribed-time bearing-only formation control" "$BIN" >"$tmp/page.1"
mv "$tmp/page.1" "$OUT"
