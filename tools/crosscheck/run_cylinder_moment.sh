#!/usr/bin/env bash
# Bonded cylinder with stress-free bonds and moment resistance: micpdem vs YADE 2023.02a
# (micpdem_cylinder_moment.toml, yade_cylinder_moment.py), one run pair per packing.
# Usage (from anywhere): tools/crosscheck/run_cylinder_moment.sh [OUTDIR]   (default ./cylinder_moment)
#   K (default 4): runs per code: run 0 on cylinder_packing.txt, run k on a copy in which the radius of
#     grain GRAIN (default 1000, 0-based) is larger by k DR (default 1e-12 m), as
#     run_cylinder_ensemble.sh (cylinder_ensemble.py make); the same packing files for both codes.
#   MICPDEM_BIN: the micpdem binary (default: build/micpdem of this repository)
#   SKIP_RUN=1: only re-analyse OUTDIR; SKIP_YADE=1: run micpdem only (YADE outputs already there)
#   EXACT=1 (after a run): rerun micpdem's run 0 with a history row every step and compare it with
#     YADE's run 0 at the same iterations (how long the single path stays deterministic), and, as a
#     control, micpdem with the radius of grain 1000 larger by one ulp against itself
# YADE takes 11-35 min a run on a shared 2-core machine (CC_CHECK, see yade_cylinder_moment.py),
# micpdem 1-5 min.
# Compares up to 4 % axial strain. Prints per run a table (peak, smoothed peak, strains, broken bonds
# and their modes, t/s: micpdem tension / shear under tension / shear under compression, YADE
# deleted / cohesionBroken as polled; the first strain at which the broken counts differ; the
# stress difference in a window before most breaks) and, for K >= 2, the ensemble statistics
# (means +- s.d., difference of the means +- standard error) and the ensemble-mean curves.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-cylinder_moment}"
K="${K:-4}"; GRAIN="${GRAIN:-1000}"; DR="${DR:-1e-12}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
bin="${MICPDEM_BIN:-$root/build/micpdem}"
case "$bin" in /*) ;; *) bin="$(pwd)/$bin";; esac
if [ -n "${EXACT:-}" ]; then
  # run 0 with a history row every step, compared with YADE's run 0 at the same iterations
  d="$out/run_0"
  [ -f "$d/yade_history.csv" ] || { echo "EXACT=1 needs YADE's run 0 in $d" >&2; exit 1; }
  if [ -z "${SKIP_RUN:-}" ]; then
    sed "s|^file = \"cylinder_packing.txt\"|file = \"$here/cylinder_packing.txt\"|; s|^history_interval = 100|history_interval = 1|" \
      "$here/micpdem_cylinder_moment.toml" > "$d/micpdem_exact.toml"
    rm -rf "$d/mic_exact"
    "$bin" run "$d/micpdem_exact.toml" --out "$d/mic_exact" --overwrite > "$d/mic_exact.log" 2>&1
    # control: micpdem against itself with the radius of grain 1000 larger by one ulp (1.1e-19 m)
    python3 - "$here/cylinder_packing.txt" "$d/pack_ulp.txt" <<'PY'
import math, sys
lines = open(sys.argv[1]).read().splitlines(keepends=True)
idx = [i for i, l in enumerate(lines) if l.strip() and not l.startswith('#')]
x, y, z, r = map(float, lines[idx[1000]].split()[:4])
lines[idx[1000]] = '%r %r %r %r\n' % (x, y, z, math.nextafter(r, 1.0))
open(sys.argv[2], 'w').writelines(lines)
PY
    sed "s|^file = \"cylinder_packing.txt\"|file = \"$d/pack_ulp.txt\"|; s|^history_interval = 100|history_interval = 1|; s|^max_time = 0.08|max_time = 0.04|" \
      "$here/micpdem_cylinder_moment.toml" > "$d/micpdem_ulp.toml"
    rm -rf "$d/mic_ulp"
    "$bin" run "$d/micpdem_ulp.toml" --out "$d/mic_ulp" --overwrite > "$d/mic_ulp.log" 2>&1
  fi
  python3 - "$d" <<'PY'
import csv, math, sys
d = sys.argv[1]; A = math.pi * 0.012**2
m = {int(r['step']): (float(r['top_force_z [N]']) / A, int(r['broken_bonds [-]']))
     for r in csv.DictReader(open(f'{d}/mic_exact/history.csv'))}
rows = []
for r in csv.DictReader(open(f'{d}/yade_history.csv')):   # YADE writes 8 significant digits
    it = round(float(r['t']) / 2e-6)
    if it + 1 in m:
        rows.append((it, float(r['strain']), m[it + 1][0], float(r['top_fz']) / A, m[it + 1][1],
                     int(r['broken_tension']) + int(r['broken_shear'])))
print('single path, the same iterations (micpdem step it+1 = YADE iteration it), every 100th:')
for th in (1e-6, 1e-3, 1e-2):
    f = next((r for r in rows if r[3] and abs(r[2] - r[3]) > th * abs(r[3])), None)
    print(f'  first |stress diff| > {th:g} relative: ' + (f'iteration {f[0]}, strain {f[1]:.4f}, micpdem '
          f'{f[2]:.8g} YADE {f[3]:.8g} Pa' if f else 'none'))
f = next((r for r in rows if r[4] != r[5]), None)
print('  broken counts first differ: ' + (f'iteration {f[0]}, strain {f[1]:.4f} ({f[4]} / {f[5]})' if f else 'never'))
b = next((r for r in rows if r[4] > 0), None)
print(f'  first break before iteration {b[0]} (strain {b[1]:.4f}) in micpdem')
u = {int(r['step']): (float(r['top_force_z [N]']) / A, int(r['broken_bonds [-]']))
     for r in csv.DictReader(open(f'{d}/mic_ulp/history.csv'))}
ur = [(s - 1, (s - 1) * 1e-6, m[s][0], u[s][0], m[s][1], u[s][1]) for s in sorted(u) if s in m]
print('control, micpdem vs micpdem with one grain radius + 1 ulp, every step to 2 % strain:')
for th in (1e-12, 1e-6, 1e-3, 1e-2):
    f = next((r for r in ur if r[3] and abs(r[2] - r[3]) > th * abs(r[3])), None)
    print(f'  first |stress diff| > {th:g} relative: ' + (f'iteration {f[0]}, strain {f[1]:.4f}' if f else 'none'))
f = next((r for r in ur if r[4] != r[5]), None)
print('  broken counts first differ: ' + (f'iteration {f[0]}, strain {f[1]:.4f} ({f[4]} / {f[5]})' if f else 'never'))
PY
  exit 0
fi
if [ -z "${SKIP_RUN:-}" ]; then
  if [ "$K" -gt 1 ]; then python3 "$here/cylinder_ensemble.py" make "$out" "$K" "$GRAIN" "$DR"; fi
  for k in $(seq 0 $((K - 1))); do
    d="$out/run_$k"; mkdir -p "$d"
    if [ "$k" -eq 0 ]; then pack="$here/cylinder_packing.txt"; else pack="$out/pack_$k.txt"; fi
    sed "s|^file = \"cylinder_packing.txt\"|file = \"$pack\"|" "$here/micpdem_cylinder_moment.toml" > "$d/micpdem.toml"
    grep -q "^file = \"$pack\"" "$d/micpdem.toml" || { echo "could not set the packing in $d/micpdem.toml" >&2; exit 1; }
    echo "run $k: $(date +%T)"
    rm -rf "$d/mic"
    "$bin" run "$d/micpdem.toml" --out "$d/mic" --overwrite > "$d/mic.log" 2>&1
    if [ -z "${SKIP_YADE:-}" ]; then
      (cd "$root" && CC_PACK="$pack" CC_OUT="$d/yade_history.csv" yade -n -x "$here/yade_cylinder_moment.py" > "$d/yade.log" 2>&1)
    fi
  done
fi
python3 - "$out" "$K" <<'PY'
import csv, json, math, statistics as st, sys
out, K = sys.argv[1], int(sys.argv[2])
A = math.pi * 0.012**2
EPS = 0.04                   # everything is compared up to 4 % axial strain (YADE's CC_EPS default)
PRE = (0.0095, 0.0155)       # a window before most breaks (30-45 broken), stress 10-25 kPa
def smooth(rows, k=5):       # centred moving average over 2k+1 rows (1 100 steps), as run_cylinder.sh
    return [(rows[i][0], sum(r[1] for r in rows[max(0, i - k):i + k + 1]) / len(rows[max(0, i - k):i + k + 1]), rows[i][2])
            for i in range(len(rows))]
def at(rows, e):
    return min(rows, key=lambda r: abs(r[0] - e))
runs = []
print(f"{'run':>3s} {'code':8s} {'bonds':>6s} {'peak [Pa]':>10s} {'strain':>7s} {'smoothed':>10s} {'strain':>7s} "
      f"{'broken':>6s} {'t/s':>11s} {'1st break':>9s}   (broken to 4 % strain; t/s: see the header)")
for k in range(K):
    d = f'{out}/run_{k}'
    m = [(float(r['time [s]']) * 0.5, float(r['top_force_z [N]']) / A, int(r['broken_bonds [-]']))
         for r in csv.DictReader(open(f'{d}/mic/history.csv'))]
    m = [r for r in m if r[0] <= EPS + 1e-9]
    cr = [c for c in csv.DictReader(open(f'{d}/mic/cracks.csv')) if float(c['time [s]']) * 0.5 <= EPS + 1e-9]
    nb_m = int([l for l in open(f'{d}/mic.log') if 'bonds created' in l][0].split()[4])
    yrows = list(csv.DictReader(open(f'{d}/yade_history.csv')))
    y = [(float(r['strain']), float(r['top_fz']) / A, int(r['broken_tension']) + int(r['broken_shear']))
         for r in yrows if float(r['strain']) <= EPS + 2e-6]
    ylast = [r for r in yrows if float(r['strain']) <= EPS + 2e-6][-1]
    yr = json.loads([l for l in open(f'{d}/yade.log') if l.startswith('RESULT ')][0][7:])
    mt = sum(1 for c in cr if c['mode'] == 'tension')
    # micpdem: tension / shear under tension (F_n < 0) / shear under compression; YADE (polled):
    # deleted (tension, and shear under tension: deleted on the next step) / cohesionBroken
    msn = sum(1 for c in cr if c['mode'] != 'tension' and float(c['normal_force [N]']) < 0)
    res = []
    for code, rows, nb, split in (('micpdem', m, nb_m, f'{mt}/{msn}/{len(cr) - mt - msn}'),
                                  ('YADE', y, yr['bonds_made'], f"{ylast['broken_tension']}/{ylast['broken_shear']}")):
        p = max(rows, key=lambda r: r[1]); s = max(smooth(rows), key=lambda r: r[1])
        first = min((r[0] for r in rows if r[2] > 0), default=float('nan'))
        print(f'{k:3d} {code:8s} {nb:6d} {p[1]:10.1f} {p[0]:7.4f} {s[1]:10.1f} {s[0]:7.4f} {rows[-1][2]:6d} {split:>11s} {first:9.4f}')
        res.append({'peak': p[1], 'eps_peak': p[0], 'peak_s': s[1], 'eps_peak_s': s[0], 'broken': rows[-1][2],
                    'rows': rows})
    # samples matched by strain: micpdem's row at step s has the forces of step s (platen moved s - 1
    # times), YADE's row at t = it dt those of iteration it (platen moved it times), 100 steps apart:
    # the nearest rows are 2 steps apart (EXACT=1 compares the same steps)
    pairs = [(e, s, b, at(y, e)) for e, s, b in m if e >= 0.002]
    split_at = next((e for e, s, b, yy in pairs if b != yy[2]), float('nan'))
    pre = [(s - yy[1]) / yy[1] for e, s, b, yy in pairs if PRE[0] <= e <= PRE[1]]
    print(f'    broken counts first differ at strain {split_at:.4f} (rows 2 steps apart); strain {PRE[0]}-{PRE[1]}: '
          f'stress max |diff| {max(abs(v) for v in pre):.2%}, rms {math.sqrt(sum(v * v for v in pre) / len(pre)):.2%}')
    print('    ' + '; '.join(f'{e:g}: {at(m, e)[1]:.0f} / {at(y, e)[1]:.0f} Pa, {at(m, e)[2]} / {at(y, e)[2]} broken'
                          for e in (0.005, 0.01, 0.015, 0.02, 0.03, 0.04)))
    runs.append(res)
if K >= 2:
    print()
    print(f'ensemble of K = {K} runs per code (mean +- sample s.d.); difference of the means / YADE mean, '
          f'+- its standard error sqrt(sd_m^2/K + sd_y^2/K) / mean_YADE:')
    print(f"{'':28s} {'micpdem':>20s} {'YADE':>20s} {'difference':>17s}")
    for key, name, fmt in (('peak', 'peak axial stress [Pa]', '%.0f'), ('peak_s', 'peak, smoothed [Pa]', '%.0f'),
                           ('eps_peak', 'strain at peak', '%.4f'), ('eps_peak_s', 'strain at smoothed peak', '%.4f'),
                           ('broken', 'broken bonds to 4 %', '%.1f')):
        a = [r[0][key] for r in runs]; b = [r[1][key] for r in runs]
        ma, mb, sa, sb = st.mean(a), st.mean(b), st.stdev(a), st.stdev(b)
        print(f'{name:28s} {(fmt % ma) + " +- " + (fmt % sa):>20s} {(fmt % mb) + " +- " + (fmt % sb):>20s} '
              f'{(ma - mb) / mb:+8.1%} +- {math.sqrt(sa**2 / K + sb**2 / K) / mb:4.1%}')
    print('ensemble-mean stress [Pa] and broken bonds (micpdem / YADE) at strain:')
    for e in (0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04):
        sm = st.mean(at(r[0]['rows'], e)[1] for r in runs); sy = st.mean(at(r[1]['rows'], e)[1] for r in runs)
        bm = st.mean(at(r[0]['rows'], e)[2] for r in runs); by = st.mean(at(r[1]['rows'], e)[2] for r in runs)
        print(f'  {e:5.3f}: {sm:8.0f} / {sy:8.0f} ({(sm - sy) / sy:+6.1%}), {bm:6.1f} / {by:6.1f}')
PY
