#!/usr/bin/env bash
# Cost of stepping from Python against the CLI, in instructions (valgrind callgrind), so that a
# busy machine does not blur it: for N1 < N2 steps of the settle benchmark, each way runs twice
# and the per-step cost is (Ir(N2) - Ir(N1)) / (N2 - N1); start-up (Python, the module, loading
# the 20 000 spheres) cancels. N1 and N2 are multiples of 256, the chunk after which
# Simulation.step(N) hands the GIL back, so its per-chunk cost is in the difference.
#   PYTHONPATH=build/python bench/python_step_overhead_callgrind.sh [N1 N2] [OUT_DIR]
# Needs valgrind; PYTHON (default python3) must be the interpreter the module was built for.
# One thread. Writes OUT_DIR/python_step_overhead_callgrind.md (default build/bench).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
n1=${1:-256}
n2=${2:-768}
out=${3:-$root/build/bench}
python=${PYTHON:-python3}
mkdir -p "$out"
"$python" "$here/make_settle_state.py" "$out" >/dev/null
cp "$here/settle.toml" "$out/settle.toml"
micpdem=$("$python" -c "import micpdem; print(micpdem.executable())")
# The program re-executes itself to set libgomp's spin policy unless one is given: give it, so
# that valgrind measures one process.
export GOMP_SPINCOUNT=10000 OMP_NUM_THREADS=1
ir() {  # $1 callgrind output: total instructions
  awk '/^summary:/ {print $2}' "$1"
}
declare -A count
for n in "$n1" "$n2"; do
  rm -rf "$out/cg_cli_$n"
  valgrind --tool=callgrind --callgrind-out-file="$out/cg_cli_$n.out" \
    "$micpdem" run "$out/settle.toml" --out "$out/cg_cli_$n" --max-steps "$n" --threads 1 \
    --fixed-threads --quiet >/dev/null 2>"$out/cg_cli_$n.log"
  count[cli_$n]=$(ir "$out/cg_cli_$n.out")
  valgrind --tool=callgrind --callgrind-out-file="$out/cg_py_$n.out" \
    "$python" -c "import micpdem, sys; s = micpdem.Simulation(sys.argv[1], threads=1); s.step(int(sys.argv[2])); print(s.state_hash())" \
    "$out/settle.toml" "$n" >"$out/cg_py_$n.hash" 2>"$out/cg_py_$n.log"
  count[py_$n]=$(ir "$out/cg_py_$n.out")
  cli_hash=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['state_hash'])" "$out/cg_cli_$n/summary.json")
  [ "$cli_hash" = "$(cat "$out/cg_py_$n.hash")" ] || { echo "state hashes differ at $n steps" >&2; exit 1; }
done
python3 - "$n1" "$n2" "${count[cli_$n1]}" "${count[cli_$n2]}" "${count[py_$n1]}" "${count[py_$n2]}" \
  "$out/python_step_overhead_callgrind.md" <<'PY'
import sys
n1, n2, c1, c2, p1, p2 = map(int, sys.argv[1:7])
cli = (c2 - c1) / (n2 - n1)
py = (p2 - p1) / (n2 - n1)
text = (f"settle benchmark, 1 thread, instructions per step from {n1} to {n2} steps (callgrind)\n"
        f"| way | Ir at {n1} steps | Ir at {n2} steps | Ir per step |\n|---|---|---|---|\n"
        f"| CLI `micpdem run` | {c1} | {c2} | {cli:.0f} |\n"
        f"| Python `Simulation.step(N)` | {p1} | {p2} | {py:.0f} |\n"
        f"ratio Python / CLI per step: {py / cli:.4f} ({100 * (py / cli - 1):+.2f} %); "
        f"state hashes equal at both step counts\n")
print(text, end="")
open(sys.argv[7], "w").write(text)
PY
