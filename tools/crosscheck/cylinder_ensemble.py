# Helper of run_cylinder_ensemble.sh (bonded-cylinder cross-check, ensemble of perturbed packings).
#   python3 cylinder_ensemble.py make OUTDIR K GRAIN DR   writes OUTDIR/pack_k.txt, k = 1 .. K-1:
#       cylinder_packing.txt with the radius of grain GRAIN (0-based, comment lines not counted)
#       larger by k*DR [m]; every other line byte-identical
#   python3 cylinder_ensemble.py analyse OUTDIR K          reads OUTDIR/run_k (run_cylinder.sh output
#       folders, k = 0 .. K-1; run_0 = the reference packing) and prints per-run values and the
#       ensemble mean +- s.d. of both codes
import csv, json, math, os, statistics as st, sys

HERE = os.path.dirname(os.path.abspath(__file__))
A = math.pi * 0.012**2        # cylinder r = 12 mm
V_OVER_H0 = 0.5               # micpdem strain = t * V / H0 (strain rate 0.5 /s), as run_cylinder.sh
PRE = (0.0095, 0.0155)        # strain window before bond breakage (stress 1 to 5 kPa)
BREAK_AT = (0.013, 0.014, 0.015, 0.016, 0.017, 0.018, 0.02)   # strains for the break counts


def make(out, k_runs, grain, dr):
    lines = open(os.path.join(HERE, 'cylinder_packing.txt')).read().splitlines(keepends=True)
    idx = [i for i, l in enumerate(lines) if l.strip() and not l.startswith('#')]
    grains = [list(map(float, lines[i].split())) for i in idx]
    zlo = min(g[2] - g[3] for g in grains); zhi = max(g[2] + g[3] for g in grains)
    for k in range(1, k_runs):
        x, y, z, r = grains[grain]
        rk = r + k * dr
        # the platen positions (micpdem_cylinder.toml) and H0 must stay those of the reference packing
        assert z - rk > zlo and z + rk < zhi, 'perturbed grain touches a platen'
        new = list(lines)
        new[idx[grain]] = '%.9e %.9e %.9e %.12e\n' % (x, y, z, rk)
        assert list(map(float, new[idx[grain]].split()))[:3] == [x, y, z]
        with open(os.path.join(out, f'pack_{k}.txt'), 'w') as f:
            f.write(f'# cylinder_packing.txt with grain {grain} radius + {k * dr:g} m\n')
            f.writelines(new)
        print(f'pack_{k}.txt: grain {grain} (line {idx[grain] + 1}) r {r!r} -> {rk!r} m')


def smooth(rows, k=5):   # centred moving average over 2k+1 samples, as run_cylinder.sh
    out = []
    for i in range(len(rows)):
        w = rows[max(0, i - k):i + k + 1]
        out.append((rows[i][0], sum(r[1] for r in w) / len(w)))
    return out


def metrics(rows, broken):
    p = max(rows, key=lambda r: r[1]); s = max(smooth(rows), key=lambda r: r[1])
    return {'peak': p[1], 'eps_peak': p[0], 'peak_s': s[1], 'eps_peak_s': s[0], 'broken': broken}


def read_run(d):
    m = [(float(r['time [s]']) * V_OVER_H0, float(r['top_force_z [N]']) / A, int(r['broken_bonds [-]']))
         for r in csv.DictReader(open(f'{d}/mic/history.csv'))]
    cr = list(csv.DictReader(open(f'{d}/mic/cracks.csv')))
    mt0 = sum(1 for c in cr if c['mode'] == 'tension' and int(c['step']) == 0)
    first_m = min(float(c['time [s]']) * V_OVER_H0 for c in cr if int(c['step']) > 0)
    y = [(float(r['strain']), float(r['top_fz']) / A, int(r['broken_tension']) + int(r['broken_shear']))
         for r in csv.DictReader(open(f'{d}/yade_history.csv'))]
    yr = json.loads([l for l in open(f'{d}/yade.log') if l.startswith('RESULT ')][0][7:])
    first_y = min(r[0] for r in y if r[2] > 0)   # first 100-step sample with a break
    mm = metrics(m, len(cr) - mt0); my = metrics(y, yr['broken_tension'] + yr['broken_shear'])
    mm['first'] = first_m; my['first'] = first_y
    # pre-breakage window, samples matched by strain; break counts after the bonding step
    pairs = [(e, s, b, min(y, key=lambda r: abs(r[0] - e))) for e, s, b in m if PRE[0] <= e <= PRE[1]]
    rel = [(s - yy[1]) / yy[1] for e, s, b, yy in pairs]
    pre = (max(abs(v) for v in rel), math.sqrt(sum(v * v for v in rel) / len(rel)), len(rel))
    at = lambda rows, e, off: min(rows, key=lambda r: abs(r[0] - e))[2] - off
    counts = [(e, at(m, e, mt0), at(y, e, 0)) for e in BREAK_AT]
    mm['curve'] = [(e, s) for e, s, b, yy in pairs]; my['curve'] = [(yy[0], yy[1]) for e, s, b, yy in pairs]
    return mm, my, pre, counts


def curve_diff(a, b):   # max and rms of (a - b) / b over matched samples
    rel = [(x[1] - y[1]) / y[1] for x, y in zip(a, b)]
    return max(abs(v) for v in rel), math.sqrt(sum(v * v for v in rel) / len(rel))


KEYS = [('peak', 'peak axial stress [Pa]', '%.1f'), ('peak_s', 'peak, 11-sample smoothed [Pa]', '%.1f'),
        ('eps_peak', 'strain at peak [-]', '%.4f'), ('eps_peak_s', 'strain at smoothed peak [-]', '%.4f'),
        ('broken', 'broken after bonding step', '%.0f')]


def analyse(out, k_runs):
    runs = [read_run(os.path.join(out, f'run_{k}')) for k in range(k_runs)]
    print(f'per run (run 0 = reference packing, run k = radius of one grain + k dr):')
    print(f"{'run':>3s} {'code':8s} " + ' '.join(f'{n:>14s}' for n in
          ('peak [Pa]', 'smoothed [Pa]', 'strain@peak', 'strain@smooth', 'broken', '1st break')))
    for k, (mm, my, pre, counts) in enumerate(runs):
        for code, r in (('micpdem', mm), ('YADE', my)):
            print(f'{k:3d} {code:8s} {r["peak"]:14.1f} {r["peak_s"]:14.1f} {r["eps_peak"]:14.4f} '
                  f'{r["eps_peak_s"]:14.4f} {r["broken"]:14d} {r["first"]:14.4f}')
        print(f'    strain {PRE[0]} to {PRE[1]} ({pre[2]} samples): micpdem vs YADE stress max |diff| '
              f'{pre[0]:.2%}, rms {pre[1]:.2%}')
        print('    broken (micpdem / YADE) at strain ' + ', '.join(f'{e:g}: {a} / {b}' for e, a, b in counts))
    print()
    print(f'strain {PRE[0]} to {PRE[1]}, max |diff| / rms of the stress samples:')
    for i, code in ((0, 'micpdem'), (1, 'YADE')):
        d = [curve_diff(runs[k][i]['curve'], runs[0][i]['curve']) for k in range(1, k_runs)]
        print(f'  {code:8s} run k vs its run 0: ' + ', '.join(f'{a:.2%} / {b:.2%}' for a, b in d))
    mean_curve = lambda i: [(runs[0][i]['curve'][j][0], st.mean(r[i]['curve'][j][1] for r in runs))
                            for j in range(len(runs[0][i]['curve']))]
    a, b = curve_diff(mean_curve(0), mean_curve(1))
    print(f'  ensemble-mean curves, micpdem vs YADE: {a:.2%} / {b:.2%}')
    print()
    print(f'ensemble of K = {k_runs} (mean +- sample s.d.); difference of the means relative to the YADE '
          f'mean, +- its standard error sqrt(sd_m^2/K + sd_y^2/K) / mean_YADE:')
    print(f"{'':30s} {'micpdem':>22s} {'YADE':>22s} {'difference':>20s}")
    for key, name, fmt in KEYS:
        a = [r[0][key] for r in runs]; b = [r[1][key] for r in runs]
        ma, mb = st.mean(a), st.mean(b); sa, sb = st.stdev(a), st.stdev(b)
        d = (ma - mb) / mb; se = math.sqrt(sa**2 / k_runs + sb**2 / k_runs) / mb
        print(f'{name:30s} {(fmt % ma) + " +- " + (fmt % sa):>22s} {(fmt % mb) + " +- " + (fmt % sb):>22s} '
              f'{d:+9.1%} +- {se:5.1%}')


if __name__ == '__main__':
    if sys.argv[1] == 'make':
        make(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]))
    else:
        analyse(sys.argv[2], int(sys.argv[3]))
