#!/usr/bin/env bash
# The study's experiments end to end (docs/reproduction.md): every stage's scenarios at their
# current parameter sets, three seeds each, then one HTML report with the laboratory data and one
# table. Calls micpdem commands only.
#   studies/thesis/run_study.sh --out DIR [--jobs N] [--micpdem PATH] [--calibrate] [--resume] [--dry-run] [--stages "heap slump triaxial ucs"]
# --calibrate also reruns the stages' calibrations (hours; they resume by themselves: the same
# command goes on where a cut-short one stopped). --resume keeps every sweep case that a cut-short
# run of this command completed with the same micpdem build (micpdem sweep --resume), so the
# whole study (about a day on 2 cores) can be run in pieces. --dry-run prints the micpdem
# commands, one per line, and runs none.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
micpdem="$root/build/micpdem"
out=""
jobs=2
calibrate=0
resume=()
dry_run=0
stages="heap slump triaxial ucs"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --micpdem) micpdem="$2"; shift 2 ;;
    --calibrate) calibrate=1; shift ;;
    --resume) resume=(--resume); shift ;;
    --dry-run) dry_run=1; shift ;;
    --stages) stages="$2"; shift 2 ;;
    *) echo "error: unknown argument '$1' (valid: --out DIR, --jobs N, --micpdem PATH, --calibrate, --resume, --dry-run, --stages LIST)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "error: --out DIR is required" >&2; exit 2; }
[ -x "$micpdem" ] || { echo "error: --micpdem '$micpdem': not an executable (build first: scripts/build.sh)" >&2; exit 2; }
# Runs one micpdem command, or prints it with --dry-run.
run() {
  if [ "$dry_run" = 1 ]; then
    printf '%q ' "$@"
    echo
  else
    "$@"
  fi
}
[ "$dry_run" = 1 ] || mkdir -p "$out"
folders=()
experiments=()
stage_on() { [[ " $stages " == *" $1 "* ]]; }

if stage_on heap; then
  if [ "$calibrate" = 1 ]; then
    run "$micpdem" calibrate "$here/heap/heap_untreated_calibration.toml" \
      --out "$out/heap_untreated_calibration" --jobs "$jobs"
    folders+=("$out/heap_untreated_calibration")
  fi
  run "$micpdem" sweep "$here/heap/heap_untreated.toml" --out "$out/heap_untreated" --jobs "$jobs" "${resume[@]}"
  run "$micpdem" sweep "$here/heap/heap_4day.toml" --out "$out/heap_4day" --jobs "$jobs" "${resume[@]}"
  folders+=("$out/heap_untreated" "$out/heap_4day")
  experiments+=(--experiment "$root/data/experiments/heap_experiments.csv")
fi
if stage_on slump; then
  run "$micpdem" sweep "$here/slump/slump_glass_beads.toml" --out "$out/slump" --jobs "$jobs" "${resume[@]}"
  folders+=("$out/slump")
fi
if stage_on triaxial; then
  if [ "$calibrate" = 1 ]; then
    run "$micpdem" calibrate "$here/triaxial/triaxial_loose_calibration.toml" \
      --out "$out/triaxial_loose_calibration" --jobs "$jobs"
    folders+=("$out/triaxial_loose_calibration")
  fi
  run "$micpdem" sweep "$here/triaxial/triaxial_loose_full.toml" --out "$out/triaxial_loose_full" --jobs "$jobs" "${resume[@]}"
  folders+=("$out/triaxial_loose_full")
  if [ "$calibrate" = 1 ]; then
    run "$micpdem" calibrate "$here/triaxial/triaxial_cemented_spread_calibration.toml" \
      --out "$out/triaxial_cemented_calibration" --jobs "$jobs"
    folders+=("$out/triaxial_cemented_calibration")
  fi
  run "$micpdem" sweep "$here/triaxial/triaxial_cemented_stage.toml" --out "$out/triaxial_cemented" --jobs "$jobs" "${resume[@]}"
  run "$micpdem" sweep "$here/triaxial/triaxial_cemented_full.toml" --out "$out/triaxial_cemented_full" --jobs "$jobs" "${resume[@]}"
  folders+=("$out/triaxial_cemented" "$out/triaxial_cemented_full")
  experiments+=(--experiment "$root/data/experiments/triaxial_experiments.csv")
fi
if stage_on ucs; then
  if [ "$calibrate" = 1 ]; then
    run "$micpdem" calibrate "$here/ucs/ucs_calibration.toml" \
      --out "$out/ucs_calibration" --jobs "$jobs"
    folders+=("$out/ucs_calibration")
  fi
  if [ -f "$here/ucs/ucs_stage.toml" ]; then
    run "$micpdem" sweep "$here/ucs/ucs_stage.toml" --out "$out/ucs" --jobs "$jobs" "${resume[@]}"
    folders+=("$out/ucs")
    experiments+=(--experiment "$root/data/experiments/ucs_experiments.csv")
  else
    echo "run_study: no ucs/ucs_stage.toml yet (make_stage_scenarios.sh writes it with the cemented multipliers); UCS stage skipped" >&2
  fi
fi
run "$micpdem" report "${folders[@]}" "${experiments[@]}" --out "$out/report.html"
[ "$dry_run" = 1 ] && exit 0
# One table: every sweep's seed means and standard deviations, stage by stage.
{
  for f in "${folders[@]}"; do
    if [ -f "$f/sweep_seeds.csv" ]; then
      echo "# $(basename "$f")"
      cat "$f/sweep_seeds.csv"
    fi
  done
} > "$out/study_table.csv"
echo "study: $out/report.html, $out/study_table.csv"
