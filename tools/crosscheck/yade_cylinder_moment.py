# Bonded cylinder with stress-free bonds and moment resistance, YADE 2023.02a (the same setup as
# micpdem_cylinder_moment.toml), headless:
#   CC_OUT=yade_history.csv yade -n -x tools/crosscheck/yade_cylinder_moment.py   (from the repo root)
# As yade_cylinder.py (packing CC_PACK, E = 5e7 Pa, poisson 0.3, 30 deg, C_n = C_s = 2e5 Pa, fragile,
# frictionless FrictMat platens at the extreme grain surfaces, damping 0.4, dt = 2e-6 s, strain rate
# 0.5 /s), except:
#   - bonds on every pair with d <= 1.02 (R1 + R2), made stress-free: the interactions are created by
#     hand (utils.createInteraction, Ip2 setCohesionNow = True) and get unp = penetrationDepth
#     before the first step, so no bond carries a force at bonding (micpdem reference = "stress_free";
#     YADE's own bonding step would delete the gap bonds in tension before unp could be set);
#   - moment law on bonds: momentRotationLaw = True, useIncrementalForm = True,
#     always_use_moment_law = False (no moments on unbonded or broken contacts), alphaKr = alphaKtw =
#     CC_ALPHA (2), etaRoll = CC_ETA_ROLL (0.5: |M_b| <= 0.5 min(R) |F_n|), etaTwist = -1 (elastic);
#   - loading to CC_EPS (default 0.04) axial strain;
#   - CC_DAMPING: NewtonIntegrator damping (default 0.4, as micpdem local_damping).
# Writes CC_OUT (t, strain, top/bottom platen force, bonds) and prints "RESULT {json}".
# CC_CHECK: bond-state polling interval in steps (default 20; it must divide 100). The broken count
# is exact at every 100-step record; the tension/shear split is not: a bond that breaks in shear
# while in tension is deleted by YADE within CHECK steps and is then counted as tension (1: exact,
# but polling 5 000 bonds from Python every step makes the run 3-4 times slower).
import os, json, math, time
from yade import *
from yade import utils

PACK = os.environ.get('CC_PACK', 'tools/crosscheck/cylinder_packing.txt')
OUT = os.environ.get('CC_OUT', 'yade_history.csv')
E, NU, PHI, CN, CS, RHO = 5e7, 0.3, math.radians(30.0), 2e5, 2e5, 2650.0
ALPHA = float(os.environ.get('CC_ALPHA', '2.0'))
ETA_ROLL = float(os.environ.get('CC_ETA_ROLL', '0.5'))
IDF = 1.02
DT, RATE = 2e-6, 0.5
EPS_END = float(os.environ.get('CC_EPS', '0.04'))
CHECK = int(os.environ.get('CC_CHECK', '20'))
DAMPING = float(os.environ.get('CC_DAMPING', '0.4'))

grain = O.materials.append(CohFrictMat(young=E, poisson=NU, frictionAngle=PHI, density=RHO,
                                       normalCohesion=CN, shearCohesion=CS, isCohesive=True,
                                       fragile=True, momentRotationLaw=True, alphaKr=ALPHA,
                                       alphaKtw=ALPHA, etaRoll=ETA_ROLL, etaTwist=-1.0,
                                       label='grain'))
plat = O.materials.append(FrictMat(young=E, poisson=NU, frictionAngle=0.0, density=RHO, label='platen'))
sph = []
for l in open(PACK):
    if l.startswith('#') or not l.strip():
        continue
    x, y, z, r = map(float, l.split()[:4])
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
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, label='ip2'),
                     Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                               always_use_moment_law=False,
                                                               label='law'),
                     Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=DAMPING, gravity=(0, 0, 0)),
]
O.dt = DT

# bond pairs: d <= IDF (R1 + R2), found on a cell grid
rmax = max(O.bodies[i].shape.radius for i in sph)
cell = 2 * IDF * rmax
grid = {}
for i in sph:
    p = O.bodies[i].state.pos
    grid.setdefault((int(math.floor(p[0] / cell)), int(math.floor(p[1] / cell)),
                     int(math.floor(p[2] / cell))), []).append(i)
pairs = []
for (cx, cy, cz), members in grid.items():
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for j in grid.get((cx + dx, cy + dy, cz + dz), []):
                    for i in members:
                        if i < j:
                            bi, bj = O.bodies[i], O.bodies[j]
                            if (bj.state.pos - bi.state.pos).norm() <= IDF * (bi.shape.radius + bj.shape.radius):
                                pairs.append((i, j))
for i, j in pairs:
    I = utils.createInteraction(i, j)
    I.phys.unp = I.geom.penetrationDepth          # stress-free reference
bonds = set(pairs)
nb0 = len(bonds)
assert all(O.interactions[p].phys.cohesionBroken is False for p in bonds)
O.step()   # iteration 0: Ip2 (setCohesionNow) sees the bonds again in the same iteration, unp kept
nb_after0 = sum(1 for p in bonds if O.interactions.has(*p) and O.interactions[p].isReal
                and not O.interactions[p].phys.cohesionBroken)
f0 = max(abs(O.interactions[p].phys.normalForce.norm()) for p in bonds)
broken = {}   # pair -> (mode, iter)
def check():
    for p in list(bonds):
        if not O.interactions.has(*p) or not O.interactions[p].isReal:
            broken[p] = ('tension', O.iter); bonds.discard(p)
        elif O.interactions[p].phys.cohesionBroken:
            broken[p] = ('shear', O.iter); bonds.discard(p)
check()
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
O.engines = O.engines + [PyRunner(command='record()', iterPeriod=CHECK, initRun=False)]
t0 = time.time()
O.run(nsteps - O.iter, True)
f.close()
nt = sum(1 for m in broken.values() if m[0] == 'tension')
print('RESULT ' + json.dumps({'n': len(sph), 'H0': H0, 'V': V, 'bonds_made': nb0,
      'bonds_after_step0': nb_after0, 'max_bond_force_step0': f0, 'intact': len(bonds),
      'broken_tension': nt, 'broken_shear': len(broken) - nt, 'steps': O.iter,
      'wall_s': time.time() - t0}))
