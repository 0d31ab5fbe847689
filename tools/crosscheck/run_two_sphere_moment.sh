#!/usr/bin/env bash
# Two-sphere bond moment cross-check (twist, bending, twist cycle): micpdem vs YADE 2023.02a
# (apt-get install yade).
# Usage (from anywhere): tools/crosscheck/run_two_sphere_moment.sh [OUTDIR]   (default ./two_sphere_moment)
#   MICPDEM_BIN: the micpdem binary (default build/micpdem, relative to the repository root);
#   SKIP_RUN=1 only re-analyses OUTDIR.
# bending_break: the bending test with a weaker shear cohesion, broken in shear on the moment plateau
# (the moment at the break: micpdem cracks.csv, YADE the last intact step).
# Also runs the stress-free shear-break case (micpdem_shear_stress_free.toml,
# yade_two_sphere_shear_reference.py): the normal reference kept by the frictional contact.
# Runs micpdem_<test>.toml and `CC_TEST=<test> yade -n -x yade_two_sphere_moment.py` for twist,
# bending and twist_cycle (prescribed piecewise-linear spin: load, unload, reload to the opposite
# limit), and prints a table: moment slope over the elastic part and plateau, both codes, read from
# the output files (micpdem history.csv particle_1_torque_*/force_* and bonds_*.vtu; YADE O.forces
# on body 1 and phys.moment_twist / moment_bending, per step).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-two_sphere_moment}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
bin="${MICPDEM_BIN:-$root/build/micpdem}"
if [ -z "${SKIP_RUN:-}" ]; then
  for t in twist bending twist_cycle; do
    rm -rf "$out/micpdem_$t"
    "$bin" run "$here/micpdem_$t.toml" --out "$out/micpdem_$t" --overwrite > "$out/micpdem_$t.log" 2>&1
    (cd "$out" && CC_TEST=$t CC_OUT="$out/yade_$t.csv" yade -n -x "$here/yade_two_sphere_moment.py" \
       > "$out/yade_$t.log" 2>&1)
  done
  rm -rf "$out/micpdem_bending_break"
  "$bin" run "$here/micpdem_bending_break.toml" --out "$out/micpdem_bending_break" --overwrite > "$out/micpdem_bending_break.log" 2>&1
  (cd "$out" && CC_TEST=bending_break CC_OUT="$out/yade_bending_break.csv" yade -n -x "$here/yade_two_sphere_moment.py" \
     > "$out/yade_bending_break.log" 2>&1)
  rm -rf "$out/micpdem_shear_stress_free"
  "$bin" run "$here/micpdem_shear_stress_free.toml" --out "$out/micpdem_shear_stress_free" --overwrite \
    > "$out/micpdem_shear_stress_free.log" 2>&1
  (cd "$out" && CC_OUT="$out/yade_shear_reference.csv" yade -n -x "$here/yade_two_sphere_shear_reference.py" \
     > "$out/yade_shear_reference.log" 2>&1)
fi
python3 - "$out" <<'PY'
import csv, glob, json, math, os, re, sys
out = sys.argv[1]
R, UN, KS, W, DT = 1e-3, 1e-5, 3e4, 10.0, 1e-7
K = 2.0 * KS * R * R            # k_r = k_tw = 0.06 N m/rad
CAP = 0.5 * R * 1.0             # eta R |F_n|, F_n = k_n u_n = 1 N
ARM = R - UN / 2                # lever arm of the contact point from the centre of sphere 1
AX = {'twist': 0, 'bending': 2, 'twist_cycle': 0}

def fit(ts, ms):                # least-squares slope and intercept
    n = len(ts); mt = sum(ts) / n; mm = sum(ms) / n
    sxx = sum((t - mt) ** 2 for t in ts); sxy = sum((t - mt) * (m - mm) for t, m in zip(ts, ms))
    b = sxy / sxx
    return b, mm - b * mt

def micpdem(test):
    rows = list(csv.DictReader(open(f'{out}/micpdem_{test}/history.csv')))
    a = 'xyz'[AX[test]]
    res = {}
    for r in rows:
        s = int(r['step'])
        tq = float(r[f'particle_1_torque_{a} [N m]'])
        fy = float(r['particle_1_force_y [N]'])
        fx = float(r['particle_1_force_x [N]'])
        # bond moment on sphere 1 = torque - (c - x_1) x F, c - x_1 = -(r - u_n/2) x
        mb = tq + ARM * fy if test == 'bending' else tq
        res[s] = dict(t=float(r['time [s]']), torque=tq, moment=mb, fs=fy, fn=fx)
    return res

def micpdem_vtu(test):          # bond moment vectors from bonds_*.vtu (one bond)
    d = {}
    name = 'bending_moment' if test == 'bending' else 'twist_moment'
    for f in sorted(glob.glob(f'{out}/micpdem_{test}/bonds_*.vtu')):
        s = int(re.findall(r'bonds_(\d+)\.vtu', f)[0])
        txt = open(f).read()
        m = re.search(r'Name="%s"[^>]*>\s*([^<]+)<' % name, txt)
        if m and m.group(1).split():
            d[s] = float(m.group(1).split()[AX[test]])
    return d

def yade(test):
    res = {}
    for r in csv.DictReader(open(f'{out}/yade_{test}.csv')):
        s = int(float(r['step']))
        a = 'xyz'[AX[test]]
        m = float(r[f'bending_{a}']) if test == 'bending' else float(r[f'twist_{a}'])
        res[s] = dict(t=float(r['time']), torque=float(r[f'torque_{a}']), moment=m,
                      fs=float(r['force_y']), fn=float(r['force_x']))
    return res

print(f'k_r = k_tw = {K:g} N m/rad, omega = {W:g} rad/s: expected slope -k omega = {-K*W:.6g} N m/s, '
      f'plateau -eta R F_n = {-CAP:.6g} N m; bending: shear force slope k_s r omega = {KS*R*W:g} N/s')
print(f"{'test':11s} {'quantity':34s} {'micpdem':>16s} {'YADE':>16s} {'rel diff':>10s}")
def row(test, name, a, b):
    print(f'{test:11s} {name:34s} {a:16.10g} {b:16.10g} {(a - b) / b if b else float("nan"):10.2e}')
for test in ('twist', 'bending', 'twist_cycle'):
    m, y = micpdem(test), yade(test)
    # which YADE step does a micpdem history row match? (the moment grows by k omega dt per step)
    s0 = sorted(k for k in m if 0 < k < 5000)[:5]
    off = min((-1, 0, 1), key=lambda o: sum(abs(m[s]['moment'] - y[s + o]['moment']) for s in s0 if s + o in y))
    steps = [s for s in sorted(m) if s + off in y]
    if test == 'twist_cycle':   # the reloading branch at -W, the opposite plateau; then the first one
        el = [s for s in steps if 1.75e-3 <= s * DT <= 3.2e-3 and abs(y[s + off]['moment']) < 0.9 * CAP]
        pl = [s for s in steps if s * DT >= 3.4e-3]
        p1 = [s for s in steps if 1.0e-3 <= s * DT <= 1.5e-3]
        row(test, f'first plateau [N m] ({len(p1)} rows)', sum(m[s]['moment'] for s in p1) / len(p1),
            sum(y[s + off]['moment'] for s in p1) / len(p1))
    else:
        el = [s for s in steps if 0 < s and abs(y[s + off]['moment']) < 0.9 * CAP]
        pl = [s for s in steps if s * DT >= 1.2e-3]
    bm, _ = fit([s * DT for s in el], [m[s]['moment'] for s in el])
    by, _ = fit([s * DT for s in el], [y[s + off]['moment'] for s in el])
    row(test, f'moment slope [N m/s] ({len(el)} rows)', bm, by)
    pm = sum(m[s]['moment'] for s in pl) / len(pl); py = sum(y[s + off]['moment'] for s in pl) / len(pl)
    row(test, f'moment plateau [N m] ({len(pl)} rows)', pm, py)
    row(test, 'moment, last row [N m]', m[steps[-1]]['moment'], y[steps[-1] + off]['moment'])
    dm = max(abs(m[s]['moment'] - y[s + off]['moment']) for s in steps)
    dt_ = max(abs(m[s]['torque'] - y[s + off]['torque']) for s in steps)
    print(f'{test:11s} max |moment diff| over {len(steps)} rows {dm:.3e} N m, max |torque diff| {dt_:.3e} N m '
          f'(micpdem row at step s = YADE iteration s{off:+d})')
    # time at which the moment reaches the plateau, from slope and plateau: theta_p = cap / k
    if test != 'twist_cycle':
        row(test, 'time to plateau [s] (plateau/slope)', pm / bm, py / by)
    if test == 'bending':
        tm, _ = fit([s * DT for s in pl], [m[s]['torque'] for s in pl])
        ty, _ = fit([s * DT for s in pl], [y[s + off]['torque'] for s in pl])
        row(test, 'total torque slope, plateau [N m/s]', tm, ty)
        print(f'{"":11s} (expected -(r - u_n/2) k_s r omega = {-ARM*KS*R*W:.6g} N m/s)')
        fm, _ = fit([s * DT for s in steps[1:]], [m[s]['fs'] for s in steps[1:]])
        fy_, _ = fit([s * DT for s in steps[1:]], [y[s + off]['fs'] for s in steps[1:]])
        row(test, 'shear force slope [N/s]', fm, fy_)
    row(test, 'normal force on sphere 1 [N]', m[steps[-1]]['fn'], y[steps[-1] + off]['fn'])
    v = micpdem_vtu(test)
    if v:
        dv = max(abs(v[s] - y[s + off]['moment']) for s in v if s + off in y and s > 0)
        print(f'{test:11s} bonds_*.vtu {("bending" if test == "bending" else "twist")}_moment at {len(v)} snapshots: '
              f'max |diff| to YADE {dv:.3e} N m; last {v[max(v)]:.10g}')

# bending test broken in shear: the break and the moment at it
yr = json.loads([l for l in open(f'{out}/yade_bending_break.log') if l.startswith('RESULT ')][0][7:])
c = list(csv.DictReader(open(f'{out}/micpdem_bending_break/cracks.csv')))[0]
yl = yr['last_intact']
print()
print(f"bending_break: micpdem {c['mode']} break at step {c['step']}, YADE cohesionBroken at iteration {yr['break_step']}")
ymb = math.sqrt(sum(v * v for v in yl['bending'])); ymt = math.sqrt(sum(v * v for v in yl['twist']))
row('bend_break', 'bending moment at the break [N m]', float(c['bending_moment [N m]']), ymb)
print(f"{'bend_break':11s} twist moment at the break: micpdem {float(c['twist_moment [N m]']):.3g}, YADE {ymt:.3g}; "
      f"F_n {float(c['normal_force [N]']):.10g} / {yl['fn']:.10g} N; |F_s| (micpdem trial at the break, YADE last intact) "
      f"{float(c['shear_force [N]']):.8g} / {yl['fs']:.8g} N")

# stress-free bond broken in shear: force on sphere 1, micpdem history row s = YADE iteration s - 1
y = {int(float(r['step'])): r for r in csv.DictReader(open(f'{out}/yade_shear_reference.csv'))}
yb = min(k for k, r in y.items() if r['broken'] == '1')
mb = int(list(csv.DictReader(open(f'{out}/micpdem_shear_stress_free/cracks.csv')))[0]['step'])
mode = list(csv.DictReader(open(f'{out}/micpdem_shear_stress_free/cracks.csv')))[0]['mode']
print()
print(f'stress-free bond, shear break: micpdem {mode} at step {mb}, YADE cohesionBroken at iteration {yb}')
worst = 0.0; rows = []
for r in csv.DictReader(open(f'{out}/micpdem_shear_stress_free/history.csv')):
    s = int(r['step']); it = s - 1
    if it not in y or s == 0:
        continue
    f = [float(r[f'particle_1_force_{a} [N]']) for a in 'xyz']
    g = [float(y[it][f'force_{a}']) for a in 'xyz']
    worst = max(worst, max(abs(a - b) for a, b in zip(f, g)) / math.sqrt(sum(b * b for b in g)))
    x1 = (0.00199 - 1e-4 * it * 1e-6, 1e-3 * it * 1e-6, 0.0); l = math.sqrt(sum(c * c for c in x1))
    n = [c / l for c in x1]
    fn = sum(a * b for a, b in zip(f, n)); fs = math.sqrt(max(0.0, sum(a * a for a in f) - fn * fn))
    rows.append((it, fn, fs, float(y[it]['fn']), float(y[it]['fs'])))
print(f'max |F_micpdem - F_YADE| / |F_YADE| on sphere 1 over {len(rows)} rows: {worst:.2e}')
before = max(r for r in rows if r[0] < yb); after = min(r for r in rows if r[0] > yb)
print(f"{'':30s} {'F_n micpdem':>14s} {'F_n YADE':>14s} {'|F_s| micpdem':>14s} {'|F_s| YADE':>14s}")
for name, r in (('last row before the break', before), ('first row after the break', after), ('last row', rows[-1])):
    print(f'{name + " (it " + str(r[0]) + ")":30s} {r[1]:14.10g} {r[3]:14.10g} {r[2]:14.10g} {r[4]:14.10g}')
print(f'after the break |F_s| / F_n = {rows[-1][2] / rows[-1][1]:.10g} (tan 0.5 = {math.tan(0.5):.10g}); '
      f'without the kept reference F_n would be k_n u_n, about 1 N larger')
PY
