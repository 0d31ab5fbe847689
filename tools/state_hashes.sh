#!/usr/bin/env bash
# Prints `scenario | steps | state_hash | parameters_hash` for a set of short runs, so that a
# refactor can show that it changes no result: run it before and after, and diff the two tables.
# state_hash is summary.json's (positions and velocities after the steps); parameters_hash
# hashes summary.json's "parameters" (the scenario as read), which also covers tables that act
# later than the steps run (bonds, cementation, lab tests).
#
#   tools/state_hashes.sh [-b BINARY] [-n MAX_STEPS] [-t TIMEOUT_S] [-j THREADS] [SCENARIO.toml ...]
#
# Defaults: build/micpdem, 300 steps, 90 s per run, and every scenario under tests/cli/,
# examples/ and bench/. Files that `micpdem run` refuses (calibration, sweep and unit-cell
# configs) get "refused" instead of a hash, a run past the timeout "timeout": both still compare.
# bench/settle.toml runs on a state made by bench/make_settle_state.py in a temporary folder.
# Runs are single-threaded (results are bit-identical for any thread count anyway); -j runs them
# on THREADS threads with --fixed-threads instead, to check a change to the parallel path against
# a single-threaded table.
set -euo pipefail
cd "$(dirname "$0")/.."

binary=build/micpdem
steps=300
timeout_s=90
threads=1
while getopts "b:n:t:j:" opt; do
  case $opt in
    b) binary=$OPTARG ;;
    n) steps=$OPTARG ;;
    t) timeout_s=$OPTARG ;;
    j) threads=$OPTARG ;;
    *) sed -n '2,18p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ $# -eq 0 ]; then
  mapfile -t scenarios < <(find tests/cli examples bench -name '*.toml' | LC_ALL=C sort)
else
  scenarios=("$@")
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

printf '%s | %s | %s | %s\n' scenario steps state_hash parameters_hash
for scenario in "${scenarios[@]}"; do
  out="$work/run"
  rm -rf "$out"
  input=$scenario
  if [ "$scenario" = bench/settle.toml ] && [ ! -f bench/settle_init.txt ]; then
    mkdir -p "$work/bench"
    [ -f "$work/bench/settle_init.txt" ] || python3 bench/make_settle_state.py "$work/bench" >/dev/null
    cp bench/settle.toml "$work/bench/settle.toml"
    input=$work/bench/settle.toml
  fi
  set +e
  thread_args=()
  [ "$threads" = 1 ] || thread_args=(--threads "$threads" --fixed-threads --oversubscribe)
  timeout "$timeout_s" "$binary" run "$input" --out "$out" --max-steps "$steps" --quiet \
    "${thread_args[@]}" \
    >"$work/log" 2>&1
  rc=$?
  set -e
  if [ $rc -eq 124 ]; then
    printf '%s | - | timeout | -\n' "$scenario"
  elif [ ! -f "$out/summary.json" ]; then
    printf '%s | - | refused (exit %d) | -\n' "$scenario" "$rc"
  else
    python3 - "$scenario" "$out/summary.json" <<'PY'
import hashlib, json, sys
s = json.load(open(sys.argv[2]))
parameters = json.dumps(s.get("parameters"), sort_keys=True).encode()
print(f"{sys.argv[1]} | {s.get('steps', '-')} | {s.get('state_hash', '-')} | "
      f"{hashlib.sha256(parameters).hexdigest()[:16]}")
PY
  fi
done
