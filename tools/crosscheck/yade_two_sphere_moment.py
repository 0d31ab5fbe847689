# Two-sphere bond moment tests (twist, bending) in YADE 2023.02a (Debian package `yade`), headless:
#   CC_TEST=twist CC_OUT=yade_twist.csv yade -n -x tools/crosscheck/yade_two_sphere_moment.py
# CC_TEST: twist | bending | twist_cycle | bending_break   (see run_two_sphere_moment.sh; the same
# setup as micpdem_<test>.toml)
# Two spheres r = 1 mm, young = 1e8 Pa (kn = E R = 1e5 N/m), poisson = 0.3 (ks = 3e4 N/m),
# frictionAngle = 0.5 rad, cohesions 1e8 Pa (a_n = a_s = 100 N: the bond never breaks), fragile.
# Bonded at an overlap of 1e-5 m (unp = 0: Fn = kn u_n = 1 N throughout). Moment law on
# (momentRotationLaw = True, useIncrementalForm = True, always_use_moment_law = False),
# alphaKr = alphaKtw = 2 (kr = ktw = 2 ks R1 R2 = 0.06 N m/rad), etaRoll = etaTwist = 0.5
# (plastic limit 0.5 R |Fn| = 5e-4 N m). Both spheres kinematic (blockedDOFs = 'xyzXYZ'); sphere 1
# spins at W = 10 rad/s about the normal x (twist) or about z (bending); dt = 1e-7 s, NSTEPS steps.
# twist_cycle: the spin about x follows the piecewise-linear path PATH (0 -> W in 0.2 ms, held,
# W -> -W from 1.5 to 1.7 ms, held), 40 000 steps: load to the plastic limit, unload, reload to the
# opposite limit. The angular velocity used in iteration `it` is the path at the middle of the
# previous step, (it - 1/2) dt (path(0) for it = 0), as micpdem's leapfrog (and YADE's: velocities
# are half-step values) reads a prescribed motion.
# bending_break: bending with shearCohesion = 5e5 Pa (a_s = 0.5 N): the shear force of the spin
# breaks the bond in shear at |F_s| = a_s + F_n tan(phi) (t = 3.49 ms), the bending moment on its
# plateau; prints the last intact step and its moment (micpdem: cracks.csv).
# Writes CC_OUT: one row per step `it` (the forces computed in iteration it): torque and force on
# body 1 (O.forces), the bond's moment_twist / moment_bending (vectors), normal and shear force.
import os, json
from yade import *
from yade import utils

test = os.environ.get('CC_TEST', 'twist')
out = os.environ.get('CC_OUT', 'yade_%s.csv' % test)
R, E, NU, PHI, C = 1e-3, 1e8, 0.3, 0.5, 1e8
ALPHA, ETA = 2.0, 0.5
W, DT = 10.0, 1e-7
NSTEPS = int(os.environ.get('CC_STEPS', '40000' if test in ('twist_cycle', 'bending_break') else '20000'))
CS = 5e5 if test == 'bending_break' else C
PATH = ([0.0, 2e-4, 1.5e-3, 1.7e-3], [0.0, W, W, -W])   # times [s], spin about x [rad/s]
def path(t):
    ts, ws = PATH
    if t <= ts[0]:
        return ws[0]
    for k in range(1, len(ts)):
        if t <= ts[k]:
            return ws[k - 1] + (ws[k] - ws[k - 1]) * (t - ts[k - 1]) / (ts[k] - ts[k - 1])
    return ws[-1]
if test == 'twist':
    w = Vector3(W, 0, 0)
elif test == 'twist_cycle':
    w = Vector3(path(0.0), 0, 0)
elif test in ('bending', 'bending_break'):
    w = Vector3(0, 0, W)
else:
    raise SystemExit('unknown CC_TEST ' + test)

mat = O.materials.append(CohFrictMat(young=E, poisson=NU, frictionAngle=PHI, density=2650,
                                     normalCohesion=C, shearCohesion=CS, isCohesive=True,
                                     fragile=True, momentRotationLaw=True, alphaKr=ALPHA,
                                     alphaKtw=ALPHA, etaRoll=ETA, etaTwist=ETA))
b0 = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, fixed=False))
b1 = O.bodies.append(utils.sphere((0.00199, 0, 0), R, material=mat, fixed=False))
for b in (O.bodies[b0], O.bodies[b1]):
    b.state.blockedDOFs = 'xyzXYZ'
O.bodies[b1].state.angVel = w

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True)],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                               always_use_moment_law=False,
                                                               label='law')]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = DT

f = open(out, 'w')
f.write('step,time,torque_x,torque_y,torque_z,force_x,force_y,force_z,'
        'twist_x,twist_y,twist_z,bending_x,bending_y,bending_z,fn,fs_x,fs_y,fs_z,u_n\n')
info = None
last = None
for _ in range(NSTEPS):
    if test == 'twist_cycle':
        O.bodies[b1].state.angVel = Vector3(path(max(0.0, (O.iter - 0.5) * DT)), 0, 0)
    O.step()
    it = O.iter - 1            # the step whose forces are in O.forces
    i = O.interactions[b0, b1]
    if not i.isReal or i.phys.cohesionBroken:
        if test != 'bending_break':
            raise SystemExit('bond broke at step %d' % it)
        info.update(break_step=it, last_intact=last)
        break
    last = dict(step=it, bending=list(i.phys.moment_bending), twist=list(i.phys.moment_twist),
                fs=i.phys.shearForce.norm(), fn=i.phys.normalForce.dot(i.geom.normal))
    if info is None:
        info = {'kn': i.phys.kn, 'ks': i.phys.ks, 'kr': i.phys.kr, 'ktw': i.phys.ktw,
                'maxRollPl': i.phys.maxRollPl, 'maxTwistPl': i.phys.maxTwistPl,
                'a_n': i.phys.normalAdhesion, 'a_s': i.phys.shearAdhesion,
                'u_n': i.geom.penetrationDepth}
    t, fo = O.forces.t(b1), O.forces.f(b1)
    mt, mb = i.phys.moment_twist, i.phys.moment_bending
    fn = i.phys.normalForce.dot(i.geom.normal)
    fs = i.phys.shearForce
    f.write(','.join('%.17g' % v for v in (it, it * DT, t[0], t[1], t[2], fo[0], fo[1], fo[2],
                                           mt[0], mt[1], mt[2], mb[0], mb[1], mb[2], fn,
                                           fs[0], fs[1], fs[2], i.geom.penetrationDepth)) + '\n')
f.close()
print('RESULT ' + json.dumps(dict(test=test, steps=NSTEPS, **info)))
