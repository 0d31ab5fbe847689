#!/usr/bin/env bash
# "No collapse under load" check (issue 27): micpdem on the shared settle problem with 1 and with
# 2 threads while a competing single-threaded busy loop holds a core, interleaved.
#
# Usage (from the repo root):
#   bench/run_load.sh [--steps N] [--repeats K] [-- EXTRA micpdem run ARGS]
#     --steps N     stepping-loop length (default 2000: the falling phase, rebuild-heavy)
#     --repeats K   repetitions of each thread count (default 3)
#     EXTRA         passed to every run, e.g. -- --fixed-threads to see the threads alone
# Environment:
#   MICPDEM_SHARED  optional: a folder whose bench/gen_settle.py makes the state (default: the
#                   project's bench/make_settle_state.py)
#
# Prints particle-steps/s per run, the medians and their ratio (2 threads / 1 thread), and the
# load average before and after. Target: a ratio of at least 0.9. Runs much shorter than a second
# measure mostly the first two timing windows of the thread fallback (0.2 s each, one of them on
# the slower thread count), so keep --steps at 1000 or more.
set -euo pipefail

usage() { sed -n '5,11p' "$0" | sed 's/^# \{0,1\}//'; }

STEPS=2000
REPEATS=3
EXTRA=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --steps)   STEPS="${2:?--steps needs a value}"; shift 2 ;;
        --repeats) REPEATS="${2:?--repeats needs a value}"; shift 2 ;;
        --)        shift; EXTRA=("$@"); break ;;
        -h|--help) usage; exit 0 ;;
        *) echo "unknown argument: $1" >&2; usage >&2; exit 2 ;;
    esac
done

ROOT="$(git rev-parse --show-toplevel)"
cd "$ROOT"
GEN="$ROOT/bench/make_settle_state.py"
[[ -n "${MICPDEM_SHARED:-}" ]] && GEN="$MICPDEM_SHARED/bench/gen_settle.py"
[[ -f "$GEN" ]] || { echo "cannot find $GEN" >&2; exit 1; }
BENCH=build/bench
MICPDEM=build/micpdem
[[ -x "$MICPDEM" ]] || { echo "$MICPDEM not found (build it first)" >&2; exit 1; }
mkdir -p "$BENCH"
python3 "$GEN" "$BENCH" > /dev/null
cp bench/settle.toml "$BENCH/"

# The competing load: one busy loop, stopped however this script ends.
yes > /dev/null &
BUSY=$!
trap 'kill $BUSY 2>/dev/null || true' EXIT

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
RESULTS="$BENCH/load_results.tsv"
: > "$RESULTS"
for ((rep = 1; rep <= REPEATS; rep++)); do
    for nt in 1 2; do
        out="$BENCH/load_t$nt"
        rm -rf "$out"
        "$MICPDEM" run "$BENCH/settle.toml" --out "$out" --threads "$nt" --max-steps "$STEPS" \
            --quiet "${EXTRA[@]}" > /dev/null 2>&1 || { echo "run failed: $nt thread(s)" >&2; exit 1; }
        python3 - "$out/summary.json" "$nt" "$rep" >> "$RESULTS" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("%s\t%s\t%.4f\t%s\t%s" % (sys.argv[2], sys.argv[3], s["particle_steps_per_second"] / 1e6,
                              s.get("steps_on_one_thread", 0), s["state_hash"]))
PY
        tail -n 1 "$RESULTS" | awk -F'\t' '{printf "[repeat %s] %s thread(s): %.2f M particle-steps/s (steps on one thread: %s, hash %s)\n", $2, $1, $3, $4, $5}'
    done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$RESULTS" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    nt, rep, v, one, h = line.rstrip("\n").split("\t")
    runs.setdefault(int(nt), []).append(float(v))
m1, m2 = statistics.median(runs[1]), statistics.median(runs[2])
print("median: 1 thread %.2f, 2 threads %.2f M particle-steps/s; 2 threads / 1 thread = %.2f"
      % (m1, m2, m2 / m1))
PY
