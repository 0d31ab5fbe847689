#!/usr/bin/env bash
# Two-sphere cemented-bond cross-check: micpdem vs YADE 2023.02a (apt-get install -y yade).
# Usage (from anywhere): tools/crosscheck/run_two_sphere.sh [OUTDIR]   (default /tmp/micpdem-crosscheck)
# Runs micpdem_<case>.toml and `CC_TEST=<test> yade -n -x yade_two_sphere.py`, prints a table.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-/tmp/micpdem-crosscheck}"
mkdir -p "$out"
bin="$root/build/micpdem"
if [ -z "${SKIP_RUN:-}" ]; then
for c in tension tension_perturbed shear gap_keep_compression gap_stress_free gap_yade; do
  "$bin" run "$here/micpdem_$c.toml" --out "$out/micpdem_$c" --overwrite > "$out/micpdem_$c.log" 2>&1
done
for t in tension tension_perturbed shear gap; do
  CC_TEST=$t yade -n -x "$here/yade_two_sphere.py" 2>&1 | grep '^RESULT ' | sed 's/^RESULT //' > "$out/yade_$t.json"
done
fi
python3 - "$out" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
kn, ks, v, dt, tanphi = 1e5, 3e4, 1e-3, 1e-7, math.tan(0.5)
def crack(c):
    rows = list(csv.DictReader(open(f"{out}/micpdem_{c}/cracks.csv")))
    return rows[0] if rows else None
def yade(t): return json.load(open(f"{out}/yade_{t}.json"))
print(f"{'case':24s} {'code':8s} {'break step':>10s} {'mode':>8s} {'Fn [N]':>13s} {'|Fs| [N]':>13s}  note")
def row(case, code, step, mode, fn, fs, note=""):
    f = lambda x: f"{x:13.8g}" if x is not None else f"{'-':>13s}"
    print(f"{case:24s} {code:8s} {step:>10} {mode:>8s} {f(fn)} {f(fs)}  {note}")
pairs = [("tension", "tension"), ("tension_perturbed", "tension_perturbed"), ("shear", "shear"),
         ("gap_keep_compression", "gap"), ("gap_stress_free", "gap"), ("gap_yade", "gap")]
for c, t in pairs:
    y = yade(t); m = crack(c)
    ymode = "tension" if y["break_mode"].startswith("tension") else "shear"
    # YADE: last intact step (largest tension / largest |Fs|); micpdem cracks.csv: the break step's
    # trial values (one step later: differ by kn v dt = 1e-5 N in Fn, ks v dt = 3e-6 N in Fs).
    if t.startswith("tension") or t == "gap":
        row(c, "yade", y["break_step"], ymode, y["min_fn"], y["max_fs"], f"largest tension, last intact step {y['step_max']}; Fn at bonding {y['fn_first']:.6g}")
        # micpdem tension at the break step from the prescribed motion (cracks.csv has 0 for a shear break in tension)
        step = int(m["step"]); gap0 = {"tension": 0.0, "tension_perturbed": 0.0}.get(c, -1e-5)
        unp = {"gap_yade": 0.0}.get(c, gap0)
        un = gap0 - step * v * dt
        fn_break = kn * (un - unp)
        fn_prev = kn * (un + v * dt - unp)
        row(c, "micpdem", step, m["mode"], fn_prev, float(m["shear_force [N]"]),
            f"largest tension (step {step-1}) = kn(u_n-unp), Fn at bonding {kn*(gap0-unp):.6g}; cracks.csv normal_force={float(m['normal_force [N]']):.6g}, trial |Fs|")
    else:
        row(c, "yade", y["break_step"], ymode, y["fn_at_max_fs"], y["max_fs"], f"last intact step {y['step_max']}; strength a_s+Fn tan(phi)={1+y['fn_at_max_fs']*tanphi:.7f}")
        fn, fs = float(m["normal_force [N]"]), float(m["shear_force [N]"])
        row(c, "micpdem", m["step"], m["mode"], fn, fs, f"break step trial; a_s+Fn tan(phi)={1+fn*tanphi:.7f}; rel.diff |Fs| vs yade {(fs-y['max_fs'])/y['max_fs']:.2e}")
PY
