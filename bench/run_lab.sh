#!/usr/bin/env bash
# Times the laboratory tests of issue 27, each run in full by micpdem: the 10 000-grain triaxial
# (loose sand, 100 kPa) and heap (loose sand), the UCS example (a 1 666-grain column, level 100 %)
# and the 10 000-grain well-cemented UCS (the study's UCS template, studies/thesis/predict/ucs.toml,
# at 88 % on 10 000 grains).
#
# Usage (from the repo root):
#   bench/run_lab.sh [--threads T] [--out DIR] [--max-steps N] [--only NAME]
#     --threads T     OpenMP threads of each run (default: this machine's hardware threads)
#     --out DIR       folder for the runs and the table (default build/bench/lab)
#     --max-steps N   stop every run after N steps (a quick check; the full runs take minutes)
#     --only NAME     run one test: triaxial, heap, ucs or ucs_cemented
#
# Prints, per test: wall time (whole run, sample generation included), grains, steps,
# particle-steps/s of the stepping loop, peak RSS, the largest inertial number of the loading
# (UCS, triaxial) and the peak value (UCS peak stress, triaxial peak deviator, heap angle).
# Writes DIR/lab_results.md. Run on a quiet machine: other processes on the cores slow it.
set -euo pipefail

usage() { sed -n '5,11p' "$0" | sed 's/^# \{0,1\}//'; }

THREADS=$(nproc)
OUT=build/bench/lab
MAX_STEPS=""
ONLY=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --threads)   THREADS="${2:?--threads needs a value}"; shift 2 ;;
        --out)       OUT="${2:?--out needs a value}"; shift 2 ;;
        --max-steps) MAX_STEPS="${2:?--max-steps needs a value}"; shift 2 ;;
        --only)      ONLY="${2:?--only needs a value}"; shift 2 ;;
        -h|--help)   usage; exit 0 ;;
        *) echo "unknown argument: $1" >&2; usage >&2; exit 2 ;;
    esac
done

ROOT="$(git rev-parse --show-toplevel)"
cd "$ROOT"
MICPDEM=build/micpdem
[[ -x "$MICPDEM" ]] || { echo "$MICPDEM not found (build it first)" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "/usr/bin/time not found (apt-get install time)" >&2; exit 1; }
mkdir -p "$OUT"

# name  scenario  [--set overrides]
TESTS=(
    "triaxial examples/07_triaxial/triaxial_loose_100kpa.toml"
    "heap examples/03_heap/heap_loose.toml"
    "ucs examples/06_ucs/ucs_level100.toml"
    "ucs_cemented studies/thesis/predict/ucs.toml --set sample.grains=10000 --set cementation.level=88"
)

RESULTS="$OUT/lab_results.tsv"
: > "$RESULTS"
for entry in "${TESTS[@]}"; do
    read -r name scenario overrides <<< "$entry"
    [[ -z "$ONLY" || "$ONLY" == "$name" ]] || continue
    run="$OUT/$name"
    rm -rf "$run"
    args=(run "$scenario" --out "$run" --threads "$THREADS" --quiet)
    # shellcheck disable=SC2206
    [[ -n "$overrides" ]] && args+=($overrides)
    [[ -n "$MAX_STEPS" ]] && args+=(--max-steps "$MAX_STEPS")
    echo "$name: $scenario, $THREADS thread(s) ..."
    start=$(date +%s.%N)
    status=0
    /usr/bin/time -f "%M" -o "$OUT/$name.rss" "$MICPDEM" "${args[@]}" > "$OUT/$name.log" 2>&1 \
        || status=$?
    end=$(date +%s.%N)
    [[ $status == 0 ]] || echo "  $name failed (exit code $status); see $OUT/$name.log" >&2
    python3 - "$name" "$run/summary.json" "$OUT/$name.rss" "$start" "$end" >> "$RESULTS" <<'PY'
import json, sys
name, summary_path, rss_path, start, end = sys.argv[1:]
try:
    s = json.load(open(summary_path))
except (OSError, ValueError):
    s = {}
rss_kib = open(rss_path).read().split()[-1] if open(rss_path).read().strip() else "nan"
section = {"triaxial": "triaxial", "ucs": "compression", "ucs_cemented": "compression",
           "heap": "heap"}[name]
t = s.get(section, {})
if name == "heap" and not t:
    t = s.get("slump", {})
peak = {"triaxial": ("peak_deviator", 1e-3, "kPa"), "ucs": ("peak_stress", 1e-3, "kPa"),
        "ucs_cemented": ("peak_stress", 1e-3, "kPa"), "heap": ("theta_deg", 1.0, "deg")}[name]
value = t.get(peak[0])
row = [name, s.get("status", "failed"), "%.1f" % (float(end) - float(start)),
       str(s.get("particles", "")), str(s.get("steps", "")),
       "%.3f" % (s.get("particle_steps_per_second", float("nan")) / 1e6),
       "%.0f" % (float(rss_kib) / 1024), "%.0f" % (float(rss_kib) * 1024 / max(1, s.get("particles", 1))),
       "%.2e" % t["max_inertial_number"] if "max_inertial_number" in t else "-",
       ("%.4g %s" % (value * peak[1], peak[2])) if value is not None else "-",
       str(s.get("threads", "")), str(s.get("steps_on_one_thread", ""))]
print("\t".join(row))
PY
done

python3 - "$RESULTS" "$OUT/lab_results.md" <<'EOF2'
import sys, datetime, os, platform
rows = [line.rstrip("\n").split("\t") for line in open(sys.argv[1]) if line.strip()]
header = ["test", "status", "wall s", "grains", "steps", "M particle-steps/s", "peak RSS MiB",
          "RSS bytes/grain", "max inertial number", "peak", "threads", "steps on 1 thread"]
w = [max(len(r[i]) for r in [header] + rows) for i in range(len(header))]
for r in [header] + rows:
    print("  ".join(c.rjust(w[i]) for i, c in enumerate(r)))
with open(sys.argv[2], "w") as f:
    f.write("# Laboratory tests, %s, %s, %d CPU(s), load average %s\n\n"
            % (datetime.datetime.now().isoformat(timespec="seconds"), platform.node(),
               os.cpu_count(), " ".join("%.2f" % x for x in os.getloadavg())))
    f.write("| " + " | ".join(header) + " |\n|" + "|".join("---" for _ in header) + "|\n")
    for r in rows:
        f.write("| " + " | ".join(r) + " |\n")
print("\nwritten: " + sys.argv[2])
EOF2
