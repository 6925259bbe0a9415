# Timed stage for YADE 2023.02a, run by bench/run_bench.py as
#     yade -n -x -jT bench/yade_stage.py INPUT
# INPUT is written by peers.write_yade_input: '# key value' lines (cell, dt, steps, warmup,
# strain_rate, young, poisson, density, friction, damping), then 'x y z r' per sphere (SI).
# Prints one line 'BENCH_RESULT {json}' at the end.  Only O.run(steps) is timed.
import json
import math
import sys
import time

from yade import utils

params, spheres = {}, []
with open(sys.argv[1]) as f:
    for line in f:
        s = line.strip()
        if not s:
            continue
        if s.startswith('#'):
            w = s[1:].split()
            params[w[0]] = w[1:]
        else:
            spheres.append([float(v) for v in s.split()])
num = lambda k: float(params[k][0])
Lx, Ly, Lz = (float(v) for v in params['cell'])
steps, warmup = int(num('steps')), int(num('warmup'))

O.periodic = True
O.cell.hSize = Matrix3(Lx, 0, 0, 0, Ly, 0, 0, 0, Lz)
mat = O.materials.append(FrictMat(young=num('young'), poisson=num('poisson'),
                                  frictionAngle=math.atan(num('friction')), density=num('density')))
O.bodies.append([utils.sphere((x, y, z), r, material=mat) for x, y, z, r in spheres])
O.dt = num('dt')               # the common fixed step; no time stepper
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], label='collider'),    # default Verlet distance
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_MindlinPhys()],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    NewtonIntegrator(damping=num('damping')),
]
erate = num('strain_rate')
O.cell.velGrad = Matrix3(0, 0, 0, 0, 0, 0, 0, 0, -erate)   # compression along z, x/y fixed

O.run(warmup, True)                       # untimed: the first step creates all interactions
c0 = collider.numAction
t0 = time.perf_counter()
O.run(steps, True)
wall = time.perf_counter() - t0
rebuilds = collider.numAction - c0

stress = utils.getStress()
solid = sum(4.0 / 3.0 * math.pi * b.shape.radius ** 3 for b in O.bodies)
res = dict(code='yade', n_particles=len(O.bodies), threads=O.numThreads, dt=O.dt, steps=steps,
           warmup=warmup, wall_s=wall, contacts_per_particle=utils.avgNumInteractions(),
           p_end_pa=-stress.trace() / 3.0, szz_end_pa=-stress[2, 2],
           porosity_end=1.0 - solid / O.cell.volume, neighbour_rebuilds=rebuilds,
           interactions=len(O.interactions), real_contacts=O.interactions.countReal())
print('BENCH_RESULT ' + json.dumps(res))
sys.stdout.flush()
