#!/usr/bin/env bash
# Runs the bad-input catalogue: every case must exit with status 2, print
# nothing on stdout, exactly one line on stderr containing the expected text,
# and finish within a bounded time and memory. Bad robot profiles
# (profiles/catalogue.tsv) go through `hardware --profile` when the binary has it;
# bad YAML formation files (yaml/catalogue.tsv) through every subcommand.
# Usage: run_catalogue.sh BEARING_CERT_BINARY CATALOGUE_DIR
set -uo pipefail
BIN="$1"
DIR="$(cd "$2" && pwd)"
EX="$(cd "$DIR/../../examples" && pwd)"
TIME_LIMIT=${BC_CATALOGUE_TIMEOUT:-60}
MEM_LIMIT_KB=${BC_CATALOGUE_MEM_KB:-4000000}
HELP="$("$BIN" --help)"
FILE_COMMANDS=()
for c in check design certify prove simulate compare campaign report; do
  grep -qE "^  $c( |$)" <<<"$HELP" && FILE_COMMANDS+=("$c")
done
DESIGN_COMMANDS=()
for c in design certify prove simulate compare campaign report; do
  grep -qE "^  $c( |$)" <<<"$HELP" && DESIGN_COMMANDS+=("$c")
done
# BC_CATALOGUE_SUBCOMMANDS="check certify ...": run the per-file cases through
# these subcommands only (the sanitizer stage of scripts/test.sh: the parser and
# the Problem resolution are shared, and every subcommand costs a process there).
if [[ -n "${BC_CATALOGUE_SUBCOMMANDS:-}" ]]; then
  keep() {  # prints those of its arguments listed in BC_CATALOGUE_SUBCOMMANDS, else the first
    local kept=() c
    for c in "$@"; do [[ " $BC_CATALOGUE_SUBCOMMANDS " == *" $c "* ]] && kept+=("$c"); done
    ((${#kept[@]})) || kept=("$1")
    echo "${kept[*]}"
  }
  read -r -a FILE_COMMANDS <<<"$(keep "${FILE_COMMANDS[@]}")"
  read -r -a DESIGN_COMMANDS <<<"$(keep "${DESIGN_COMMANDS[@]}")"
  echo "catalogue: subcommands ${FILE_COMMANDS[*]} (design: ${DESIGN_COMMANDS[*]}) only (BC_CATALOGUE_SUBCOMMANDS)"
fi
fail=0
count=0
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

run_case() {  # subcommand, expected, args...
  local sub="$1" expected="$2"
  shift 2
  count=$((count + 1))
  local out="$tmp/out" err="$tmp/err" rc
  # The report writer needs --out; point it into the scratch directory.
  local extra=()
  if [[ "$sub" == report ]]; then extra=(--out "$tmp/report"); fi
  # (Sanitizer builds reserve terabytes of virtual memory: they run with "unlimited".)
  ( [[ "$MEM_LIMIT_KB" == unlimited ]] || ulimit -v "$MEM_LIMIT_KB"; timeout "$TIME_LIMIT" "$BIN" "$sub" "$@" "${extra[@]}" ) >"$out" 2>"$err"
  rc=$?
  local lines
  lines=$(wc -l <"$err")
  if [[ $rc -ne 2 ]]; then
    local why=""
    [[ $rc -eq 4 ]] && why=" (internal error: exit 4 is a defect for every input)"
    [[ $rc -ge 128 ]] && why=" (killed by signal $((rc - 128)))"
    echo "FAIL [$sub $*]: exit status $rc, expected 2$why"; cat "$err"; fail=$((fail + 1)); return
  fi
  if [[ -s "$out" ]]; then
    echo "FAIL [$sub $*]: stdout is not empty"; fail=$((fail + 1)); return
  fi
  if [[ $lines -ne 1 ]]; then
    echo "FAIL [$sub $*]: $lines lines on stderr, expected 1"; cat "$err"; fail=$((fail + 1)); return
  fi
  if ! grep -qF -- "$expected" "$err"; then
    echo "FAIL [$sub $*]: stderr lacks '$expected':"; cat "$err"; fail=$((fail + 1)); return
  fi
  if [[ -e "$tmp/report" ]]; then
    echo "FAIL [$sub $*]: a report was written for bad input"; fail=$((fail + 1)); rm -rf "$tmp/report"; return
  fi
}

while IFS=$'\t' read -r file scope expected; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  for sub in "${FILE_COMMANDS[@]}"; do run_case "$sub" "$expected" "$DIR/$file"; done
done <"$DIR/catalogue.tsv"

while IFS=$'\t' read -r scope args expected; do
  [[ -z "$scope" || "$scope" == \#* ]] && continue
  args="${args//@EX@/$EX}"
  args="${args//@BAD@/$DIR}"
  read -r -a argv <<<"$args"
  if [[ "$scope" == ALL ]]; then subs=("${FILE_COMMANDS[@]}")
  elif [[ "$scope" == DESIGN ]]; then subs=("${DESIGN_COMMANDS[@]}")
  else  # a comma-separated list: those of its subcommands the binary has
    subs=()
    IFS=, read -r -a listed <<<"$scope"
    for c in "${listed[@]}"; do grep -qE "^  $c( |$)" <<<"$HELP" && subs+=("$c"); done
  fi
  for sub in "${subs[@]}"; do run_case "$sub" "$expected" "${argv[@]}"; done
done <"$DIR/args.tsv"

# Robot profiles (`hardware FILE --profile PROFILE`, profiles/catalogue.tsv), when
# the binary has the subcommand: the same rules, and the message names the profile.
profile_count=0
if grep -qE "^  hardware( |$)" <<<"$HELP"; then
  profile_case() {  # expected, profile path
    local before=$fail
    profile_count=$((profile_count + 1))
    run_case hardware "$1" "$EX/six_robots.json" --profile "$2"
    if [[ $fail -eq $before ]] && ! grep -qF -- "$2" "$tmp/err"; then
      echo "FAIL [hardware --profile $2]: the message does not name the profile:"; cat "$tmp/err"; fail=$((fail + 1))
    fi
  }
  listed=()
  while IFS=$'\t' read -r file expected; do
    [[ -z "$file" || "$file" == \#* ]] && continue
    listed+=("$file")
    profile_case "$expected" "$DIR/profiles/$file"
  done <"$DIR/profiles/catalogue.tsv"
  # Every bad profile in the directory is in the catalogue.
  for f in "$DIR"/profiles/*.json; do
    # (No `printf | grep -q`: under pipefail, grep's early exit can kill printf
    # with SIGPIPE and fail the pipeline although the name is there.)
    if [[ " ${listed[*]} " != *" ${f##*/} "* ]]; then
      echo "FAIL [profiles/${f##*/}]: not listed in profiles/catalogue.tsv"; fail=$((fail + 1))
    fi
  done
  profile_case "is a directory, not a robot profile" "$DIR/profiles"
  profile_case "cannot read the robot profile" "$DIR/profiles/does_not_exist.json"
  profile_case "error while reading the robot profile" /proc/self/mem
  if [[ $(id -u) -ne 0 ]]; then
    cp "$EX/mona.profile.json" "$tmp/unreadable.profile.json"; chmod 000 "$tmp/unreadable.profile.json"
    profile_case "cannot open the robot profile" "$tmp/unreadable.profile.json"
  fi
  # A valid profile with a bad formation: the formation's message.
  run_case hardware "the file is empty" "$DIR/empty.json" --profile "$EX/mona.profile.json"
fi

# YAML formation files (yaml/catalogue.tsv; a name ending in .yaml or .yml is
# read as YAML): the JSON rules with the key's line:column, and what YAML adds
# (anchors, aliases, merge keys, tags, non-string or repeated keys, a second
# document, deep nesting, non-finite numbers) refused, through every subcommand.
yaml_start=$SECONDS
yaml_count=0
yaml_case() {  # subcommand, expected, args...
  yaml_count=$((yaml_count + 1))
  run_case "$@"
}
yaml_listed=()
while IFS=$'\t' read -r file scope expected; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  yaml_listed+=("$file")
  case "$scope" in
    ALL) yaml_subs=("${FILE_COMMANDS[@]}") ;;
    DESIGN) yaml_subs=("${DESIGN_COMMANDS[@]}") ;;
    *)  # a comma-separated list: those of its subcommands the binary has
      yaml_subs=()
      IFS=, read -r -a yaml_scope <<<"$scope"
      for c in "${yaml_scope[@]}"; do grep -qE "^  $c( |$)" <<<"$HELP" && yaml_subs+=("$c"); done ;;
  esac
  for sub in "${yaml_subs[@]}"; do yaml_case "$sub" "$expected" "$DIR/yaml/$file"; done
done <"$DIR/yaml/catalogue.tsv"
# Every YAML file in the directory is in the catalogue.
for f in "$DIR"/yaml/*.yaml "$DIR"/yaml/*.yml; do
  [[ -e "$f" ]] || continue
  if [[ " ${yaml_listed[*]} " != *" ${f##*/} "* ]]; then  # (no printf | grep -q: see the profiles)
    echo "FAIL [yaml/${f##*/}]: not listed in yaml/catalogue.tsv"; fail=$((fail + 1))
  fi
done
# Generated (not committed): the limits hold for YAML too.
{
  printf 'edges: [[0, 1]]\ntarget:\n'
  awk 'BEGIN { for (i = 0; i < 200001; ++i) printf("  - [%d, 0]\n", i) }'
} >"$tmp/too_many_agents.yaml"
head -c 1000000 /dev/zero | tr '\0' '[' >"$tmp/brackets.yaml"  # flow nesting a million deep
{ printf 'name: "'; head -c 9000000 /dev/zero | tr '\0' 'a'; printf '"\n'; } >"$tmp/too_large.yaml"
mkdir -p "$tmp/directory.yaml"
for sub in "${FILE_COMMANDS[@]}"; do
  yaml_case "$sub" "too_many_agents.yaml:2:1: target: has 200001 rows: at most 200000 agents are supported" \
    "$tmp/too_many_agents.yaml"
  yaml_case "$sub" "brackets.yaml:1:33: YAML nested deeper than 32 levels: not a formation file" "$tmp/brackets.yaml"
  yaml_case "$sub" "too_large.yaml: is 9000009 bytes: YAML formation files are limited to 8388608 bytes" \
    "$tmp/too_large.yaml"
  yaml_case "$sub" "directory.yaml: is a directory, not a YAML formation file" "$tmp/directory.yaml"
  yaml_case "$sub" "cannot read the YAML formation file" "$DIR/yaml/does_not_exist.yml"
done
rm -rf "$tmp/too_many_agents.yaml" "$tmp/brackets.yaml" "$tmp/too_large.yaml" "$tmp/directory.yaml"
echo "YAML formation files: $yaml_count runs (${#yaml_listed[@]} catalogue lines) in $((SECONDS - yaml_start))s"

# An unreadable file (skipped as root, who can read anything).
if [[ $(id -u) -ne 0 ]]; then
  cp "$EX/cube.json" "$tmp/unreadable.json"; chmod 000 "$tmp/unreadable.json"
  for sub in "${FILE_COMMANDS[@]}"; do run_case "$sub" "cannot open the formation file" "$tmp/unreadable.json"; done
fi

# Absurd size: more agents than supported (generated, not committed).
{
  printf '{"dimension": 2, "target": ['
  awk 'BEGIN { for (i = 0; i < 200001; ++i) printf("%s[%d, 0]", i ? "," : "", i) }'
  printf '], "edges": [[0, 1]]}'
} >"$tmp/too_many_agents.json"
for sub in "${FILE_COMMANDS[@]}"; do run_case "$sub" "at most 200000 agents are supported" "$tmp/too_many_agents.json"; done

# A file whose read fails (EIO), which even root cannot read.
for sub in "${FILE_COMMANDS[@]}"; do run_case "$sub" "error while reading the formation file" /proc/self/mem; done

# 10^7 edges: refused by the file size limit before any parsing.
awk 'BEGIN { printf("{\"dimension\": 2, \"target\": [[0, 0], [1, 0]], \"edges\": [");
             for (i = 0; i < 10000000; ++i) printf("%s[0, 1]", i ? "," : ""); printf("]}") }' >"$tmp/huge_edges.json"
for sub in "${FILE_COMMANDS[@]}"; do run_case "$sub" "formation files are limited to" "$tmp/huge_edges.json"; done
rm -f "$tmp/huge_edges.json"

# Numerical hostility: nearly degenerate formations must give sound verdicts
# (inconclusive is fine, wrong is not), exit 0/1/3, and never NaN.
hostile_case() {  # file, expected rigidity verdict
  local file="$DIR/hostile/$1" want="$2" sub rc
  for sub in "${FILE_COMMANDS[@]}"; do
    # report renders figures (covered by its own test); compare's baselines are
    # slow at tiny scales (known limitation, see the closing note of issue 6).
    [[ "$sub" == report || "$sub" == compare ]] && continue
    count=$((count + 1))
    local args=("$sub" "$file" --json)
    [[ "$sub" == campaign ]] && args+=(--samples 4 --seed 1 --no-falsify)
    timeout "$TIME_LIMIT" "$BIN" "${args[@]}" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    if [[ $rc -ne 0 && $rc -ne 1 && $rc -ne 3 ]]; then
      echo "FAIL [hostile $sub $1]: exit status $rc"; cat "$tmp/err"; fail=$((fail + 1)); continue
    fi
    if grep -qiwE "nan|-?inf" "$tmp/out"; then
      echo "FAIL [hostile $sub $1]: NaN or inf in the output"; fail=$((fail + 1)); continue
    fi
    # rigidity.verdict: the "verdict" line of the top-level "rigidity" object.
    if [[ "$sub" == check || "$sub" == certify ]] &&
       ! grep -q "\"verdict\": \"$want\"" <<<"$(sed -n '/^  "rigidity": {/,/^  }/p' "$tmp/out")"; then
      echo "FAIL [hostile $sub $1]: rigidity verdict is not $want"; sed -n '/^  "rigidity": {/,/^  }/p' "$tmp/out"
      fail=$((fail + 1)); continue
    fi
    # The text output must not show NaN either.
    timeout "$TIME_LIMIT" "$BIN" "${args[@]/--json}" >"$tmp/out" 2>/dev/null
    if grep -qiw "nan" "$tmp/out"; then
      echo "FAIL [hostile $sub $1]: NaN in the text output"; fail=$((fail + 1))
    fi
  done
}
hostile_case close.json verified          # agents 1e-12 apart (a thin but rigid triangle)
hostile_case parallel.json verified       # bearings parallel to 1e-15 (exactly, not collinear)
hostile_case height1e-7.json verified     # rigid with lambda_d2 ~ 8e-14: a float rank with tol 1e-9 says no
hostile_case collinear.json refuted       # exactly collinear integer coordinates
hostile_case tiny.json verified           # scale 1e-6
hostile_case huge.json verified           # scale 1e6
hostile_case cube_1e-6.json verified
hostile_case cube_1e6.json verified
hostile_case decimal.json verified        # 0.1, 0.3, ... as their exact binary values
hostile_case reflected.json verified      # start near the point reflection of p*
hostile_case negative_zero.json verified  # -0.0 coordinates are ordinary zeros

# Exit 4 (internal error) is a defect whatever the input: every hostile file,
# listed above or not, goes through check, design, certify, prove and a fast simulate,
# as JSON and as text. The status must be 0-3 (never 4, never a signal or a
# timeout) and stdout must not show NaN.
HOSTILE_SUBS=()
for c in check design certify prove simulate; do
  grep -qE "^  $c( |$)" <<<"$HELP" && HOSTILE_SUBS+=("$c")
done
hostile_start=$SECONDS
hostile_count=0
for file in "$DIR"/hostile/*.json; do
  for sub in "${HOSTILE_SUBS[@]}"; do
    for fmt in json text; do
      count=$((count + 1)); hostile_count=$((hostile_count + 1))
      args=("$sub" "$file")
      [[ $fmt == json ]] && args+=(--json)
      [[ $sub == simulate ]] && args+=(--method dopri5 --rtol 1e-6)
      timeout "$TIME_LIMIT" "$BIN" "${args[@]}" >"$tmp/out" 2>"$tmp/err"
      rc=$?
      name="[hostile $sub ${file##*/} ($fmt)]"
      if [[ $rc -eq 4 ]]; then
        echo "FAIL $name: exit status 4 (internal error)"; cat "$tmp/err"; fail=$((fail + 1)); continue
      elif [[ $rc -eq 124 ]]; then
        echo "FAIL $name: timed out after ${TIME_LIMIT}s"; fail=$((fail + 1)); continue
      elif [[ $rc -ge 128 ]]; then
        echo "FAIL $name: killed by signal $((rc - 128))"; cat "$tmp/err"; fail=$((fail + 1)); continue
      elif [[ $rc -gt 3 ]]; then
        echo "FAIL $name: exit status $rc"; cat "$tmp/err"; fail=$((fail + 1)); continue
      fi
      if grep -qiw "nan" "$tmp/out"; then
        echo "FAIL $name: NaN on stdout"; grep -iwm3 "nan" "$tmp/out"; fail=$((fail + 1))
      fi
    done
  done
done
echo "hostile formations: $hostile_count runs (${HOSTILE_SUBS[*]}) in $((SECONDS - hostile_start))s"

profiles_note=""
[[ $profile_count -gt 0 ]] && profiles_note=" and $profile_count robot profiles (hardware --profile)"
echo "bad-input catalogue: $count cases over subcommands: ${FILE_COMMANDS[*]}$profiles_note; $fail failed"
[[ $fail -eq 0 ]]
