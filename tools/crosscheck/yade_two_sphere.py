# Two-sphere cemented-bond tests in YADE 2023.02a (Debian package `yade`), headless:
#   CC_TEST=tension yade -n -x tools/crosscheck/yade_two_sphere.py
# CC_TEST: tension | tension_perturbed | shear | gap   (see run_two_sphere.sh)
# Same setup as micpdem_<test>.toml: r = 1 mm, young = 1e8 Pa (kn = E R = 1e5 N/m), poisson = 0.3
# (ks = 0.3 kn), frictionAngle = 0.5 rad, normalCohesion = 2e6 Pa, shearCohesion = 1e6 Pa
# (a_n = 2 N, a_s = 1 N), fragile; both spheres kinematic (blockedDOFs = 'xyzXYZ'), sphere 2
# driven at 1e-3 m/s; dt = 1e-7 s. Prints one line "RESULT {json}".
import os, json, math
from yade import *
from yade import utils

test = os.environ.get('CC_TEST', 'tension')
R, E, NU, PHI, CN, CS = 1e-3, 1e8, 0.3, 0.5, 2e6, 1e6
V, DT = 1e-3, 1e-7
idf = 1.0
if test == 'tension':
    x2, vel, nmax = 2 * R, Vector3(V, 0, 0), 250000
elif test == 'tension_perturbed':   # tension plus a 1e-9 m/s transverse velocity (1e-6 of the pull)
    x2, vel, nmax = 2 * R, Vector3(V, 1e-9, 0), 250000
elif test == 'shear':               # bonded with an overlap of 1e-5 m (Fn = 1 N), slid along +y
    x2, vel, nmax = 2 * R - 1e-5, Vector3(0, V, 0), 600000
elif test == 'gap':                 # bonded at a gap of 1e-5 m (idf 1.02), then pulled apart
    x2, vel, nmax = 2 * R + 1e-5, Vector3(V, 0, 0), 250000
    idf = 1.02
else:
    raise SystemExit('unknown CC_TEST ' + test)

mat = O.materials.append(CohFrictMat(young=E, poisson=NU, frictionAngle=PHI, density=2650,
                                     normalCohesion=CN, shearCohesion=CS, isCohesive=True,
                                     fragile=True, momentRotationLaw=False))
b1 = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, fixed=False))
b2 = O.bodies.append(utils.sphere((x2, 0, 0), R, material=mat, fixed=False))
for b in (O.bodies[b1], O.bodies[b2]):
    b.state.blockedDOFs = 'xyzXYZ'
O.bodies[b2].state.vel = vel

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=idf, label='bo1')]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=idf, label='ig2')],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, label='ip2')],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(label='law')]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = DT

rec = {'test': test, 'code': 'yade', 'kn': None, 'ks': None, 'a_n': None, 'a_s': None,
       'fn_first': None, 'min_fn': 0.0, 'max_fs': 0.0, 'fn_at_max_fs': None, 'step_max': None,
       'break_step': None, 'break_mode': None, 'fn_after_break': None, 'fs_after_break': None}
steps = 0
while steps < nmax:
    O.step()
    it = O.iter - 1          # the step whose forces were just computed (positions of step `it`)
    steps += 1
    if it == 0 and idf != 1.0:   # YADE recipe: detection factors back to 1 after bonding
        bo1.aabbEnlargeFactor = -1
        ig2.interactionDetectionFactor = 1.0
    i = O.interactions[b1, b2] if O.interactions.has(b1, b2) else None
    if i is None or not i.isReal:
        if rec['fn_first'] is not None and rec['break_step'] is None:
            rec['break_step'], rec['break_mode'] = it, 'tension (interaction deleted)'
        if rec['fn_first'] is None:
            rec['break_step'], rec['break_mode'] = it, 'no interaction at step 0 or deleted in it'
        break
    fn = i.phys.normalForce.dot(i.geom.normal)   # signed, compression positive
    fs = i.phys.shearForce.norm()
    if rec['fn_first'] is None:
        rec.update(kn=i.phys.kn, ks=i.phys.ks, a_n=i.phys.normalAdhesion, a_s=i.phys.shearAdhesion,
                   fn_first=fn, un_first=i.geom.penetrationDepth, unp=i.phys.unp)
    if i.phys.cohesionBroken:
        rec.update(break_step=it, break_mode='shear (cohesionBroken)', fn_after_break=fn,
                   fs_after_break=fs)
        break
    rec['min_fn'] = min(rec['min_fn'], fn)
    if fs >= rec['max_fs']:
        rec.update(max_fs=fs, fn_at_max_fs=fn, step_max=it)
rec['steps_run'] = steps
print('RESULT ' + json.dumps(rec))
