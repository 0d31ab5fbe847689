#!/usr/bin/env bash
# The study's prediction templates (studies/thesis/predict/, docs/reproduction.md) are valid
# scenarios for any level and pressure a user sets, and the stage files they feed load too.
# Usage: study_templates_test.sh MICPDEM SOURCE_DIR
set -u
micpdem="$1"
study="$2/studies/thesis"
fail() { echo "FAIL: $*"; exit 1; }
for level in 0 20 50 100; do
  for pressure in 5e4 3e5; do
    out=$("$micpdem" check "$study/predict/triaxial.toml" --set cementation.level=$level \
          --set triaxial.confining_pressure=$pressure 2>&1) || fail "triaxial $level % $pressure Pa: $out"
  done
  out=$("$micpdem" check "$study/predict/ucs.toml" --set cementation.level=$level 2>&1) \
    || fail "ucs $level %: $out"
done
for fraction in 0 0.13 0.5; do
  out=$("$micpdem" check "$study/predict/heap.toml" --set sample.clumps.fraction=$fraction 2>&1) \
    || fail "heap, clumping fraction $fraction: $out"
done
# A level outside 0-100 % is refused with one line.
err=$("$micpdem" check "$study/predict/ucs.toml" --set cementation.level=120 2>&1)
[ $? = 2 ] && [ "$(wc -l <<<"$err")" = 1 ] || fail "level 120 accepted: $err"
for level in 20 35 55 70 88; do
  "$micpdem" check "$study/triaxial/cemented/triaxial_$level.toml" >/dev/null 2>&1 \
    || fail "triaxial/cemented/triaxial_$level.toml does not load"
done
for level in 20 35 70; do
  "$micpdem" check "$study/ucs/cemented/ucs_$level.toml" >/dev/null 2>&1 \
    || fail "ucs/cemented/ucs_$level.toml does not load"
done
# The peak-vs-level sweeps: every level of their [sweep], with both tables.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for sweep in ucs_levels ucs_levels_tables; do
  sed '/^\[sweep\]/,$d' "$study/predict/$sweep.toml" >"$work/$sweep.toml"
  levels=$(sed -n 's/^"cementation.level" = \[\(.*\)\]/\1/p' "$study/predict/$sweep.toml" | tr -d ,)
  [ -n "$levels" ] || fail "$sweep.toml sweeps no levels"
  for table in unitcell_bond_params cementation_bond_params; do
    [ $sweep = ucs_levels ] && [ $table = cementation_bond_params ] && continue
    for level in $levels; do
      out=$("$micpdem" check "$work/$sweep.toml" --set "bonds.table=\"$2/data/$table.csv\"" \
            --set cementation.level=$level 2>&1) || fail "$sweep, $table, $level %: $out"
    done
  done
done
# The stage files are what make_stage_scenarios.sh writes from the numbers they name: a copy of
# the study regenerated with those numbers is identical to the committed files.
args=$(sed -n 's/^# Written by make_stage_scenarios.sh \(.*\)\.$/\1/p' "$study/predict/triaxial.toml")
[ -n "$args" ] || fail "predict/triaxial.toml names no make_stage_scenarios.sh numbers"
mkdir -p "$work/thesis"
cp -r "$study/." "$work/thesis/"
# shellcheck disable=SC2086
out=$(bash "$work/thesis/make_stage_scenarios.sh" $args 2>&1) || fail "make_stage_scenarios.sh $args: $out"
diff -r "$study" "$work/thesis" >"$work/diff.txt" || fail "regenerated stage files differ: $(head -20 "$work/diff.txt")"
err=$(bash "$work/thesis/make_stage_scenarios.sh" 36 0.2 8e8 2 1e-3 1 0 0 1 2 -1 2>&1)
[ $? = 2 ] || fail "11 arguments accepted: $err"
err=$(bash "$work/thesis/make_stage_scenarios.sh" 36 0.2 8e8 2 1e-3 1 0 0 1 2 -1 -3 2>&1)
[ $? = 2 ] && [ "$(wc -l <<<"$err")" = 1 ] || fail "a negative UCS modulus factor accepted: $err"
# run_study.sh --dry-run: the commands of the whole study, and every file they name loads. On a
# copy of the study next to the project's data/, so that the [sweep]-less copies of the files
# can be written beside them (their paths are relative) without touching the source tree.
mkdir -p "$work/root/studies"
cp -r "$study" "$work/root/studies/thesis"
ln -s "$2/data" "$work/root/data"
copy="$work/root/studies/thesis"
commands=$(bash "$copy/run_study.sh" --out "$work/study" --dry-run --calibrate --resume --micpdem "$micpdem" 2>&1) \
  || fail "run_study.sh --dry-run: $commands"
[ ! -e "$work/study" ] || fail "run_study.sh --dry-run created its --out folder"
[ "$(grep -c ' sweep ' <<<"$commands")" = 7 ] || fail "run_study.sh: not 7 sweeps: $commands"
[ "$(grep -c ' calibrate ' <<<"$commands")" = 4 ] || fail "run_study.sh: not 4 calibrations: $commands"
grep -q -- "--resume" <<<"$commands" || fail "run_study.sh --resume not passed on"
tail -1 <<<"$commands" | grep -q " report " || fail "run_study.sh: the report is not the last command"
loads() {  # $1 a scenario of the copy, [sweep] or not
  sed '/^\[sweep\]/,$d' "$1" >"$(dirname "$1")/.check.toml"
  "$micpdem" check "$(dirname "$1")/.check.toml" 2>&1
}
while read -r file; do
  out=$(loads "$file") || fail "run_study.sh sweeps $file, which does not load: $out"
done < <(sed -n 's/.* sweep \([^ ]*\) --out .*/\1/p' <<<"$commands")
while read -r file; do
  [ -f "$file" ] || fail "run_study.sh calibrates $file, which does not exist"
  while read -r scenario; do
    out=$(loads "$(dirname "$file")/$scenario") \
      || fail "$file: experiment scenario $scenario does not load: $out"
  done < <(sed -n 's/^scenario = "\(.*\)"/\1/p' "$file")
done < <(sed -n 's/.* calibrate \([^ ]*\) --out .*/\1/p' <<<"$commands")
err=$(bash "$study/run_study.sh" --out "$work/study" --bogus 2>&1)
[ $? = 2 ] && [ "$(wc -l <<<"$err")" = 1 ] || fail "run_study.sh --bogus: $err"
echo PASS
