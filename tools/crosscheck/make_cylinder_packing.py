# Packing for the bonded-cylinder cross-check: yade -n -x tools/crosscheck/make_cylinder_packing.py
# randomDensePack in a cylinder d = 24 mm, h = 44 mm, r = 1 mm +-10 %, seed 1; writes x y z r [m].
import os, time
from yade import pack
t0 = time.time()
sp = pack.randomDensePack(pack.inCylinder((0, 0, 0), (0, 0, 0.044), 0.012), radius=1e-3,
                          rRelFuzz=0.1, returnSpherePack=True, seed=1, spheresInCell=2000)
out = os.environ.get('CC_PACK_OUT', 'tools/crosscheck/cylinder_packing.txt')
with open(out, 'w') as f:
    f.write('# x y z r [m]; yade pack.randomDensePack(inCylinder((0,0,0),(0,0,0.044),0.012), radius=1e-3, rRelFuzz=0.1, seed=1)\n')
    for c, r in sp:
        f.write('%.9e %.9e %.9e %.9e\n' % (c[0], c[1], c[2], r))
print('PACK n=%d time=%.1fs' % (len(sp), time.time() - t0))
