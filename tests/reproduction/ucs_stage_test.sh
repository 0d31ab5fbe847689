#!/usr/bin/env bash
# Reproduction check (CTest label reproduction, not in the default run): the UCS stage
# (studies/thesis/ucs/ucs_stage.toml, the UCS set of data/calibrated/ucs_cemented.toml) at 20 %,
# seed 1, must give the stored peak, strain at peak and initial stiffness of
# studies/thesis/expected.csv to 1e-6 (a run is deterministic; a change means the physics or the
# build changed the result: say why, then store the new values).
# Usage: ucs_stage_test.sh MICPDEM SOURCE_DIR
set -u
micpdem="$1"
src="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
stage="$src/studies/thesis/ucs/ucs_stage.toml"
# One case of the sweep: the table's relative path resolved from the stage's folder.
sed -e '/^\[sweep\]/,$d' -e "s|^table = \"\.\./\.\./\.\./data/|table = \"$src/data/|" "$stage" >"$work/scenario.toml"
grep -q "^table = \"$src/data/unitcell_bond_params.csv\"" "$work/scenario.toml" || fail "scenario not written"
"$micpdem" run "$work/scenario.toml" --out "$work/out" --quiet -j 2 \
  --set cementation.level=20 --set simulation.seed=1 >/dev/null 2>&1 || fail "run failed"
python3 "$(dirname "$0")/compare_expected.py" "$work/out/summary.json" \
  "$src/studies/thesis/expected.csv" ucs_stage_20 || exit 1
echo "reproduction: UCS stage at 20 % matches the stored numbers"
