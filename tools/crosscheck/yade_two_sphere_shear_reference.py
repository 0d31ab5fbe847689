# Two-sphere stress-free bond broken in shear, YADE 2023.02a (Debian package `yade`), headless:
#   CC_OUT=yade_shear_reference.csv yade -n -x tools/crosscheck/yade_two_sphere_shear_reference.py
# The same setup as micpdem_shear_stress_free.toml (run_two_sphere_moment.sh): two spheres r = 1 mm,
# young = 1e8 Pa (kn = 1e5 N/m), poisson = 0.3 (ks = 3e4 N/m), frictionAngle = 0.5 rad,
# normalCohesion = 1e8 Pa, shearCohesion = 1e6 Pa (a_n = 100 N, a_s = 1 N), fragile, no moments.
# Bonded at an overlap of 1e-5 m with a stress-free reference: the interaction is created by hand
# (utils.createInteraction, setCohesionNow) and given unp = penetrationDepth before the first step
# (micpdem reference = "stress_free"). Both spheres kinematic; sphere 1 moves at (-1e-4, 1e-3, 0) m/s
# (pressed in and slid sideways): F_n = kn (u_n - unp) grows at 10 N/s, |F_s| at 30 N/s; the bond
# breaks in shear at |F_s| = a_s + F_n tan(phi) (t = 40.7 ms) and the frictional contact keeps unp
# (F_n continuous, |F_s| = F_n tan(phi)). dt = 1e-6 s, 60 000 steps.
# Writes CC_OUT: one row per step `it` (forces of iteration it): force on body 1, F_n, |F_s|,
# cohesionBroken, unp, u_n.
import os, json
from yade import *
from yade import utils

out = os.environ.get('CC_OUT', 'yade_shear_reference.csv')
R, E, NU, PHI, CN, CS = 1e-3, 1e8, 0.3, 0.5, 1e8, 1e6
DT, NSTEPS = 1e-6, int(os.environ.get('CC_STEPS', '60000'))

mat = O.materials.append(CohFrictMat(young=E, poisson=NU, frictionAngle=PHI, density=2650,
                                     normalCohesion=CN, shearCohesion=CS, isCohesive=True,
                                     fragile=True, momentRotationLaw=False))
b0 = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, fixed=False))
b1 = O.bodies.append(utils.sphere((0.00199, 0, 0), R, material=mat, fixed=False))
for b in (O.bodies[b0], O.bodies[b1]):
    b.state.blockedDOFs = 'xyzXYZ'
O.bodies[b1].state.vel = Vector3(-1e-4, 1e-3, 0)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True)],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = DT
I = utils.createInteraction(b0, b1)
I.phys.unp = I.geom.penetrationDepth
f = open(out, 'w')
f.write('step,time,force_x,force_y,force_z,fn,fs,broken,unp,u_n\n')
brk = None
for _ in range(NSTEPS):
    O.step()
    it = O.iter - 1
    i = O.interactions[b0, b1]
    if not i.isReal:
        break
    fo = O.forces.f(b1)
    if i.phys.cohesionBroken and brk is None:
        brk = it
    f.write(','.join('%.17g' % v for v in (it, it * DT, fo[0], fo[1], fo[2],
                                           i.phys.normalForce.dot(i.geom.normal),
                                           i.phys.shearForce.norm(), int(i.phys.cohesionBroken),
                                           i.phys.unp, i.geom.penetrationDepth)) + '\n')
f.close()
print('RESULT ' + json.dumps({'break_step': brk, 'steps': O.iter, 'unp': I.phys.unp}))
