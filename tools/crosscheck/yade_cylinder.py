# Bonded cylinder compression in YADE 2023.02a (same as micpdem_cylinder.toml), headless:
#   yade -n -x tools/crosscheck/yade_cylinder.py     (from the repository root)
# Writes CC_OUT (default /tmp/cyl/yade_history.csv: t, strain, top/bottom platen force, bonds) and
# prints "RESULT {json}" (bonds made, broken in tension (interaction deleted) / shear (cohesionBroken)).
import os, json, math, time
from yade import *
from yade import utils

PACK = os.environ.get('CC_PACK', 'tools/crosscheck/cylinder_packing.txt')
OUT = os.environ.get('CC_OUT', '/tmp/cyl/yade_history.csv')
E, NU, PHI, CN, CS, RHO = 5e7, 0.3, math.radians(30.0), 2e5, 2e5, 2650.0
DT, RATE, EPS_END = 2e-6, 0.5, 0.04
# bond-state check interval [steps]; 1 is exact for the modes (a shear-broken gap bond is still in
# tension and YADE deletes it on the next step, so with CC_CHECK > 1 it is counted as tension)
CHECK = int(os.environ.get('CC_CHECK', '1'))

grain = O.materials.append(CohFrictMat(young=E, poisson=NU, frictionAngle=PHI, density=RHO,
                                       normalCohesion=CN, shearCohesion=CS, isCohesive=True,
                                       fragile=True, momentRotationLaw=False, label='grain'))
plat = O.materials.append(FrictMat(young=E, poisson=NU, frictionAngle=0.0, density=RHO, label='platen'))
sph = []
for l in open(PACK):
    if l.startswith('#') or not l.strip():
        continue
    x, y, z, r = map(float, l.split())
    sph.append(O.bodies.append(utils.sphere((x, y, z), r, material=grain)))
zmin = min(O.bodies[i].state.pos[2] - O.bodies[i].shape.radius for i in sph)
zmax = max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in sph)
H0 = zmax - zmin
V = RATE * H0
bot = O.bodies.append(utils.wall(zmin, axis=2, sense=1, material=plat))
top = O.bodies.append(utils.wall(zmax, axis=2, sense=-1, material=plat))
O.bodies[top].state.vel = Vector3(0, 0, -V)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.02, label='bo1'), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.02, label='ig2'),
                     Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, label='ip2'),
                     Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(label='law'),
                     Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.4, gravity=(0, 0, 0)),
]
O.dt = DT
O.step()   # bonding step
bo1.aabbEnlargeFactor = -1
ig2.interactionDetectionFactor = 1.0
bonds = set()
for i in O.interactions:
    if i.isReal and isinstance(i.phys, CohFrictPhys) and i.phys.cohesionBroken is False:
        bonds.add((min(i.id1, i.id2), max(i.id1, i.id2)))
nb0 = len(bonds)
kn_wall = [i.phys.kn for i in O.interactions if i.isReal and (top in (i.id1, i.id2) or bot in (i.id1, i.id2))][:1]
broken = {}   # pair -> (mode, iter)
def check():
    for p in list(bonds):
        if not O.interactions.has(*p) or not O.interactions[p].isReal:
            broken[p] = ('tension', O.iter); bonds.discard(p)
        elif O.interactions[p].phys.cohesionBroken:
            broken[p] = ('shear', O.iter); bonds.discard(p)
f = open(OUT, 'w')
f.write('t,strain,top_fz,bottom_fz,intact_bonds,broken_tension,broken_shear\n')
nsteps = int(round(EPS_END / RATE / DT))
ncall = [0]
def record():   # PyRunner fires at iter 1, 1+CHECK, ...: count calls, not O.iter
    check()
    ncall[0] += 1
    if (ncall[0] * CHECK) % 100 == 0:
        ft, fb = O.forces.f(top)[2], O.forces.f(bot)[2]
        strain = (zmax - O.bodies[top].state.pos[2]) / H0
        nt = sum(1 for m in broken.values() if m[0] == 'tension')
        f.write('%.8g,%.8g,%.8g,%.8g,%d,%d,%d\n' % (O.time, strain, ft, fb, len(bonds), nt, len(broken) - nt))
    if (ncall[0] * CHECK) % 4000 == 0:
        print('progress', O.iter, len(bonds), time.time() - t0, flush=True)
# forces of step k are in O.forces after the step (ForceResetter runs at the start of the next one)
O.engines = O.engines + [PyRunner(command='record()', iterPeriod=CHECK, initRun=False)]
t0 = time.time()
O.run(nsteps - O.iter, True)
f.close()
nt = sum(1 for m in broken.values() if m[0] == 'tension')
print('RESULT ' + json.dumps({'n': len(sph), 'H0': H0, 'V': V, 'bonds_made': nb0, 'intact': len(bonds),
      'broken_tension': nt, 'broken_shear': len(broken) - nt, 'kn_wall_sample': kn_wall,
      'steps': O.iter, 'wall_s': time.time() - t0}))
