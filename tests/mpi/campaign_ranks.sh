#!/usr/bin/env bash
# `campaign` prints the same bytes (text and --json) without mpirun on 1 and
# 2 threads and under `mpirun -np 1, 2, 4` (issue 10, item 5); bad input under
# mpirun fails as without it: exit 2, one message.
# Usage: campaign_ranks.sh BEARING_CERT MPIEXEC EXAMPLE.json
set -euo pipefail
bin=$1 mpiexec=$2 example=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# CI runs as root; this 2-core machine gets more ranks than cores; containers
# often refuse the single-copy shared-memory path (ptrace).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi() { timeout 120 "$mpiexec" -q --oversubscribe -np "$@"; }
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
args=(campaign "$example" --samples 24 --seed 11 --falsify-evals 20 --quiet)
for form in text json; do
  extra=()
  [[ $form == json ]] && extra=(--json)
  timeout 120 "$bin" "${args[@]}" "${extra[@]}" --threads 1 >"$work/$form.threads1"
  timeout 120 "$bin" "${args[@]}" "${extra[@]}" --threads 2 >"$work/$form.threads2"
  mpi 1 "$bin" "${args[@]}" "${extra[@]}" >"$work/$form.np1"
  mpi 2 "$bin" "${args[@]}" "${extra[@]}" >"$work/$form.np2"
  mpi 4 "$bin" "${args[@]}" "${extra[@]}" --threads 1 >"$work/$form.np4"
  [[ -s $work/$form.threads1 ]] || fail "$form: empty output"
  for run in threads2 np1 np2 np4; do
    cmp "$work/$form.threads1" "$work/$form.$run" || fail "$form: --threads 1 and $run differ"
  done
done
grep -q '^Campaign: 24 admissible starts (seed 11)$' "$work/text.threads1" || fail "text: no campaign header"
grep -q 'Falsifier: COBYLA' "$work/text.threads1" || fail "text: the falsifier did not run"
# The time, threads and processes go to stderr, only with --timing.
mpi 2 "$bin" "${args[@]}" --timing >/dev/null 2>"$work/timing"
grep -q '^bearing-cert campaign: 24 samples in .* on 2 MPI processes$' "$work/timing" ||
  fail "--timing: $(cat "$work/timing")"
# Bad input: every rank fails alike, rank 0 says it once, exit 2, no hang.
set +e
mpi 2 "$bin" campaign "$work/missing.json" --samples 4 >"$work/out" 2>"$work/err"
status=$?
set -e
[[ $status == 2 ]] || fail "missing file under mpirun: exit $status, not 2"
[[ ! -s $work/out ]] || fail "missing file under mpirun: something on stdout"
[[ $(wc -l <"$work/err") == 1 ]] && grep -q '^bearing-cert: error: .*missing.json' "$work/err" ||
  fail "missing file under mpirun: stderr is not one error line: $(cat "$work/err")"
echo "campaign: identical bytes for --threads 1, 2 and mpirun -np 1, 2, 4 (text and --json); bad input exits 2"
