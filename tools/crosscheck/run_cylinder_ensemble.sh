#!/usr/bin/env bash
# Bonded-cylinder cross-check as an ensemble: after bonds start to break (~1.6 % strain) one run of
# either code is one chaotic path (a 1e-12 m change of one grain radius moves the peak by 6-12 %), so
# the codes are compared on K runs each: the reference packing and K-1 packings in which the radius
# of one grain is larger by dr, 2 dr, ...; the same packing files for both codes.
# Usage (from anywhere): tools/crosscheck/run_cylinder_ensemble.sh [OUTDIR]   (default /tmp/cyl_ens)
#   K (default 4), GRAIN (0-based grain index, default 1000 = line 1003), DR (default 1e-12 m),
#   MICPDEM_BIN as for run_cylinder.sh; SKIP_RUN=1 only re-analyses OUTDIR.
# The runs are sequential (YADE: about 10 min each on one core); per-pair tables in OUTDIR/run_k.txt.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-/tmp/cyl_ens}"
K="${K:-4}"; GRAIN="${GRAIN:-1000}"; DR="${DR:-1e-12}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
if [ -n "${MICPDEM_BIN:-}" ]; then export MICPDEM_BIN="$(cd "$(dirname "$MICPDEM_BIN")" && pwd)/$(basename "$MICPDEM_BIN")"; fi
if [ -z "${SKIP_RUN:-}" ]; then
  python3 "$here/cylinder_ensemble.py" make "$out" "$K" "$GRAIN" "$DR"
  for k in $(seq 0 $((K - 1))); do
    echo "run $k: $(date +%T)"
    if [ "$k" -eq 0 ]; then
      env -u CC_PACK "$here/run_cylinder.sh" "$out/run_$k" > "$out/run_$k.txt"
    else
      CC_PACK="$out/pack_$k.txt" "$here/run_cylinder.sh" "$out/run_$k" > "$out/run_$k.txt"
    fi
  done
fi
python3 "$here/cylinder_ensemble.py" analyse "$out" "$K"
