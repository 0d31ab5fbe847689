#!/usr/bin/env bash
# Side-by-side throughput benchmark on the settle problem (docs/performance.md): micpdem vs
# LIGGGHTS, on 1 and 2 threads/processes, from the same initial state.
#
# Usage (from the repo root):
#   bench/run_settle.sh [--steps N] [--repeats K] [--no-liggghts] [--baseline BINARY]
#     --steps N       stepping-loop length for both codes (default 20000)
#     --repeats K     repetitions of every configuration (default 3)
#     --no-liggghts   run micpdem only
#     --baseline B    also run another micpdem binary (e.g. an earlier commit's), interleaved
# Environment:
#   MICPDEM_SHARED  optional: a folder whose bench/ holds gen_settle.py and liggghts_settle.in
#                   (the cross-code benchmark's own files); default: the project's
#                   bench/make_settle_state.py and bench/liggghts_settle.in
#
# Figure of merit: particle-steps/s = particles * steps / wall time of the stepping
# loop, set-up excluded. Results: a table on stdout and build/bench/settle_results.md.
set -euo pipefail

usage() { sed -n '5,12p' "$0" | sed 's/^# \{0,1\}//'; }

STEPS=20000
REPEATS=3
USE_LIGGGHTS=1
BASELINE=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --steps)       STEPS="${2:?--steps needs a value}"; shift 2 ;;
        --repeats)     REPEATS="${2:?--repeats needs a value}"; shift 2 ;;
        --no-liggghts) USE_LIGGGHTS=0; shift ;;
        --baseline)    BASELINE="${2:?--baseline needs a binary}"; shift 2 ;;
        -h|--help)     usage; exit 0 ;;
        *) echo "unknown argument: $1" >&2; usage >&2; exit 2 ;;
    esac
done
[[ "$STEPS" =~ ^[1-9][0-9]*$ && "$REPEATS" =~ ^[1-9][0-9]*$ ]] \
    || { echo "--steps and --repeats must be positive integers" >&2; exit 2; }

# All paths below are relative to the repo root, whatever the caller's cwd.
ROOT="$(git rev-parse --show-toplevel)"
cd "$ROOT"
# Absolute, because LIGGGHTS runs from inside build/bench.
if [[ -n "${MICPDEM_SHARED:-}" ]]; then
    SHARED="$(cd "$MICPDEM_SHARED" && pwd)" \
        || { echo "MICPDEM_SHARED=$MICPDEM_SHARED: folder not found" >&2; exit 1; }
    GEN="$SHARED/bench/gen_settle.py"
    LIG_IN="$SHARED/bench/liggghts_settle.in"
else
    GEN="$ROOT/bench/make_settle_state.py"
    LIG_IN="$ROOT/bench/liggghts_settle.in"
fi
BENCH=build/bench
MICPDEM=build/micpdem
THREADS=(1 2)
[[ -f "$GEN" ]] || { echo "cannot find $GEN" >&2; exit 1; }

mkdir -p "$BENCH"
# The generator is seeded, so regenerating gives the identical state every time and
# guarantees both codes start from the same particles.
python3 "$GEN" "$BENCH"

# --- decide what can run --------------------------------------------------------
if [[ $USE_LIGGGHTS == 1 ]]; then
    if ! command -v liggghts >/dev/null; then
        echo "NOTE: liggghts is not installed (apt-get install liggghts); running micpdem only."
        USE_LIGGGHTS=0
    elif [[ ! -f "$LIG_IN" ]]; then
        echo "NOTE: $LIG_IN missing; running micpdem only."
        USE_LIGGGHTS=0
    elif ! command -v mpirun >/dev/null; then
        echo "NOTE: mpirun not found; LIGGGHTS will run on 1 process only."
    fi
fi

USE_MICPDEM=1
if [[ ! -x "$MICPDEM" ]]; then
    echo "NOTE: $MICPDEM not found (build it first); skipping micpdem."
    USE_MICPDEM=0
elif [[ ! -f bench/settle.toml ]]; then
    echo "NOTE: bench/settle.toml not found; skipping micpdem."
    USE_MICPDEM=0
else
    # The scenario reads settle_init.txt relative to its own folder, so it must sit
    # next to the generated state.
    cp bench/settle.toml "$BENCH/"
fi

if [[ $USE_LIGGGHTS == 0 && $USE_MICPDEM == 0 ]]; then
    echo "nothing to run" >&2
    exit 1
fi

# Open MPI refuses to start as root unless told otherwise (containers/CI run as root);
# the environment form is ignored by other MPI implementations, unlike the CLI flag.
if [[ $EUID == 0 ]]; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

NATOMS=$(grep -c -v '^#' "$BENCH/settle_init.txt")
RESULTS="$BENCH/settle_results.tsv"   # code  threads  repeat  particle-steps/s
: > "$RESULTS"

# --- runners: each appends one line to $RESULTS; a failed run records "nan" -------
run_liggghts() {
    local np=$1 rep=$2 log="liggghts_p${1}_r${2}.log" cmd loop
    if [[ $np == 1 ]]; then
        cmd=(liggghts)
    elif command -v mpirun >/dev/null; then
        cmd=(mpirun -np "$np" liggghts)
    else
        return 0
    fi
    echo "[repeat $rep] LIGGGHTS, $np proc(s) ..."
    # The input does a 1-step warm-up run before the timed run; the timed run is the
    # last "Loop time ... for $STEPS steps" line. LIGGGHTS's loop time excludes set-up.
    if (cd "$BENCH" && "${cmd[@]}" -in "$LIG_IN" -var px "$np" -var nsteps "$STEPS" \
            -var data settle_init.data -log "$log" > "${log%.log}.out" 2>&1); then
        loop=$(awk -v n="$STEPS" '/^Loop time of/ && $8 == "for" && $9 == n {t = $4} END {print t}' \
               "$BENCH/$log")
    fi
    if [[ -n "${loop:-}" ]]; then
        python3 -c "import sys; print('liggghts', $np, $rep, $NATOMS*$STEPS/float(sys.argv[1]), sep='\t')" \
            "$loop" >> "$RESULTS"
    else
        echo "  LIGGGHTS $np proc(s) failed; see $BENCH/${log%.log}.out" >&2
        printf 'liggghts\t%s\t%s\tnan\n' "$np" "$rep" >> "$RESULTS"
    fi
}

run_micpdem() {  # threads repeat [label binary]
    local nt=$1 rep=$2 label=${3:-micpdem} binary=${4:-$MICPDEM}
    local out="$BENCH/out_${label}_t$1" pss=""
    echo "[repeat $rep] $label, $nt thread(s) ..."
    # Never read a previous repeat's summary if this run dies early.
    rm -f "$out/summary.json"
    if "$binary" run "$BENCH/settle.toml" --out "$out" --threads "$nt" --max-steps "$STEPS" --overwrite \
            > "$BENCH/${label}_t${nt}_r${rep}.out" 2>&1; then
        pss=$(python3 -c 'import json,sys; print(float(json.load(open(sys.argv[1]))["particle_steps_per_second"]))' \
              "$out/summary.json" 2>/dev/null || true)
    fi
    if [[ -n "$pss" ]]; then
        printf '%s\t%s\t%s\t%s\n' "$label" "$nt" "$rep" "$pss" >> "$RESULTS"
    else
        echo "  $label $nt thread(s) failed; see $BENCH/${label}_t${nt}_r${rep}.out" >&2
        printf '%s\t%s\t%s\tnan\n' "$label" "$nt" "$rep" >> "$RESULTS"
    fi
}

# --- interleave the codes within each repeat, so slow phases of a noisy machine hit
# both alike instead of biasing whichever code happened to run during them ---------
for ((rep = 1; rep <= REPEATS; rep++)); do
    for nt in "${THREADS[@]}"; do
        if [[ $USE_LIGGGHTS == 1 ]]; then run_liggghts "$nt" "$rep"; fi
        if [[ $USE_MICPDEM  == 1 ]]; then run_micpdem  "$nt" "$rep"; fi
        if [[ -n "$BASELINE" ]]; then run_micpdem "$nt" "$rep" baseline "$BASELINE"; fi
    done
done

# --- table (stdout, plain) and Markdown (file) -------------------------------------
python3 - "$RESULTS" "$BENCH/settle_results.md" "$NATOMS" "$STEPS" "$REPEATS" <<'EOF'
import math, statistics, sys, datetime, platform, os
tsv, md_path, natoms, steps, repeats = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:])
runs = {}
for line in open(tsv):
    code, nt, rep, v = line.split("\t")
    runs.setdefault((code, int(nt)), []).append(float(v))

def med(vals):
    ok = [v for v in vals if not math.isnan(v)]
    return statistics.median(ok) if ok else math.nan

def fmt(v):  # millions of particle-steps/s
    return "-" if math.isnan(v) else "%.3f" % (v / 1e6)

header = ["code", "threads/procs"] + ["run %d" % (i + 1) for i in range(repeats)] \
         + ["median", "micpdem/LIGGGHTS"]
rows = []
order = {"liggghts": 0, "baseline": 1, "micpdem": 2}
for (code, nt) in sorted(runs, key=lambda k: (k[1], order.get(k[0], 3))):
    vals = runs[(code, nt)]
    ratio = ""
    if code != "liggghts" and ("liggghts", nt) in runs:
        m, l = med(vals), med(runs[("liggghts", nt)])
        ratio = "-" if math.isnan(m) or math.isnan(l) else "%.2f" % (m / l)
    cells = [fmt(v) for v in vals] + ["-"] * (repeats - len(vals))
    rows.append([code, str(nt)] + cells + [fmt(med(vals)), ratio])

title = "Settle benchmark: %d particles, %d steps, %d repeat(s); M particle-steps/s" \
        % (natoms, steps, repeats)
w = [max(len(r[i]) for r in [header] + rows) for i in range(len(header))]
print("\n" + title)
for r in [header] + rows:
    print("  ".join(c.rjust(w[i]) for i, c in enumerate(r)))
# Speed-ups from the medians: 2 threads over 1 thread of the same code, micpdem over baseline.
notes = []
for code in ("micpdem", "baseline", "liggghts"):
    if (code, 1) in runs and (code, 2) in runs:
        notes.append("%s 2-thread speed-up: %.2fx" % (code, med(runs[(code, 2)]) / med(runs[(code, 1)])))
for nt in (1, 2):
    if ("micpdem", nt) in runs and ("baseline", nt) in runs:
        notes.append("micpdem/baseline on %d thread(s): %.2f" % (nt, med(runs[("micpdem", nt)]) / med(runs[("baseline", nt)])))
for n in notes:
    print(n)

with open(md_path, "w") as f:
    f.write("# %s\n\n" % title)
    f.write("%s, %s, %d CPU(s), %s\n\n" % (datetime.datetime.now().isoformat(timespec="seconds"),
            platform.node(), os.cpu_count(), platform.processor() or platform.machine()))
    f.write("| " + " | ".join(header) + " |\n")
    f.write("|" + "|".join("---" for _ in header) + "|\n")
    for r in rows:
        f.write("| " + " | ".join(r) + " |\n")
    f.write("\nStepping loop only (set-up excluded). Ratio = median over median, "
            "same thread/process count.\n")
    for n in notes:
        f.write("\n- " + n)
    f.write("\n")
print("\nwritten: " + md_path)
EOF
