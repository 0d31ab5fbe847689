#!/usr/bin/env bash
# micpdem unitcell with bad input: a one-line error naming the file, key and value, exit code 2,
# nothing written. Usage: unitcell_bad_config_test.sh MICPDEM
set -u
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check() {  # $1: config text, $2: text the error must contain
  printf '%s\n' "$1" > "$work/bad.toml"
  "$MICPDEM" unitcell "$work/bad.toml" --out "$work/out" > "$work/stdout" 2> "$work/stderr"
  rc=$?
  [ "$rc" -eq 2 ] || { echo "FAIL: exit code $rc for: $1"; cat "$work/stderr"; exit 1; }
  [ "$(wc -l < "$work/stderr")" -eq 1 ] || { echo "FAIL: not one line:"; cat "$work/stderr"; exit 1; }
  grep -q "bad.toml" "$work/stderr" && grep -q -- "$2" "$work/stderr" ||
    { echo "FAIL: message lacks '$2':"; cat "$work/stderr"; exit 1; }
  [ ! -e "$work/out" ] || { echo "FAIL: output written"; exit 1; }
}
MICPDEM="$1"
check '[geometry]
gap_ratio = 0.5' "gap_ratio"
check '[levels]
mapping = "volume"' '"volume"'
check '[cement]
yung_modulus = 1e9' "yung_modulus"
check '[cement]
yung_modulus = 1e9' "valid keys are .*young_modulus"
check '[geometry' "not valid TOML"
check '[levels]
percent = [40, 20]' "percent"
check '[load]
cases = ["pull"]' "cases"
check '[cement]
softening_integration = "arc_length"' "softening_integration"
check '[cement]
softening_band_ratio = -1' "softening_band_ratio"
check '[cement]
softening_regularisation = "nonlocal"' "softening_regularisation"
check '[cement]
softening_regularisation = "gradient"
softening_integration = "implicit"
gradient_length_ratio = 0' "gradient_length_ratio"
check '[cement]
softening_regularisation = "gradient"
softening_integration = "explicit"' "must be \"implicit\""
check '[cement]
young_modulus = 60e6
tension_softening = true' "must exceed the strain at the tensile strength"
check '[cement]
softening_regularisation = "gradient"
softening_integration = "implicit"
softening_band_ratio = 1' "crack band"
check '[cement]
nonlocal_weight = 2' "needs softening_regularisation"
check '[load]
softening_steps = 1' "softening_steps"
check '[load]
stop_fraction = 1.5' "stop_fraction"
check '[load]
tolerance = 0' "tolerance"
echo "unitcell_bad_config_test: ok"
