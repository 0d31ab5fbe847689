# Shrink radii of pairs in cylinder_packing.txt overlapping by more than 5e-4 min(R) (randomDensePack
# leaves overlaps up to ~6e-3 R); pure python, in place. python3 tools/crosscheck/fix_overlaps.py
import math, sys
fn = sys.argv[1] if len(sys.argv) > 1 else 'tools/crosscheck/cylinder_packing.txt'
lines = open(fn).read().splitlines()
hdr = [l for l in lines if l.startswith('#')]
d = [list(map(float, l.split())) for l in lines if l and not l.startswith('#')]
n = len(d)
for it in range(20):
    nfix = 0
    for i in range(n):
        for j in range(i + 1, n):
            a, b = d[i], d[j]
            dist = math.dist(a[:3], b[:3]); ov = a[3] + b[3] - dist
            if ov > 5e-4 * min(a[3], b[3]):
                ex = ov - 4e-4 * min(a[3], b[3])
                a[3] -= 0.5 * ex; b[3] -= 0.5 * ex; nfix += 1
    print('pass', it, 'shrunk pairs', nfix)
    if nfix == 0: break
with open(fn, 'w') as f:
    f.write('\n'.join(hdr) + '\n# radii of pairs overlapping > 5e-4 R shrunk (fix_overlaps.py): max overlap <= 5e-4 R\n')
    for p in d: f.write('%.9e %.9e %.9e %.9e\n' % tuple(p))
