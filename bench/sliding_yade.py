# The YADE side of the sliding-fraction check (the micromechanics chapter), run by liqdem.studies.sliding_check as
#     yade -n -x -j1 bench/sliding_yade.py PACK OUT.npz MU DAMPING DT ERATE RELAX_STEPS REC1,REC2,... [DRAINED] [ROLLING]
# PACK: a packing text file of bench/packings ('# cell Lx Ly Lz' then 'x y z r' per sphere, SI; .gz allowed).
# The case: Hertz-Mindlin (Ip2_FrictMat_FrictMat_MindlinPhys, no viscous damping, no rolling or twisting
# moment), friction MU, G = 1 GPa, nu = 0.2, rho = 2650 kg/m3, NewtonIntegrator local damping DAMPING,
# fixed step DT (s).  RELAX_STEPS steps at a fixed cell (the packing carries no shear history), then
# constant-volume triaxial compression along z at the compressive strain rate ERATE (1/s): velGrad =
# diag(ERATE/2, ERATE/2, -ERATE); or, with DRAINED = 'drained:TARGET:GAIN:MAXRATE', drained compression: the
# lateral axes follow liqdem's stress servo (its AxisControl.stress law, evaluated every step on the stress of
# the step's contact forces): compressive rate = clip(GAIN (TARGET - sigma_k)/TARGET, +-MAXRATE), TARGET in Pa,
# GAIN and MAXRATE in 1/s.  ROLLING = 'rolling:JN:MUR:LEVER:EVERY' switches on the Mindlin law's bending moment
# (includeMoment, no twist) with liqdem's rolling spring set on every contact every EVERY steps from its
# overlap: kr = JN k_s R1 R2 (k_s = 4 G a/(2 - nu), a = sqrt(R* delta), R* = R1 R2/(R1 + R2)) and the limit
# maxBendPl = MUR a (LEVER 'contact_radius') or MUR R* (LEVER 'radius'), so |M| <= maxBendPl F_n; a contact
# made between two updates has no moment until the next.  At 0 and at each cumulative shear step count REC_k the contacts are
# recorded: F_n = |normalForce|, |F_s| = |shearForce|, tan(phi) and YADE's own isSliding flag, with the
# cell, p' and q (Pa, compression positive) from utils.getStress().
# OUT.npz holds: rec_steps (R,), cell (R, 3) m, p, q (R,) Pa, offset (R+1,), fn, fs, mu (C,) N/N/1,
# yade_sliding (C,) int8, rolling_ratio (C,) |M|/(maxBendPl F_n) (0 without rolling), ratio_sliding_law (R,)
# (Law2's ratioSlidingContacts), meta (a JSON string).
import gzip
import json
import math
import sys
import time

import numpy as np
from yade import utils

pack, out = sys.argv[1], sys.argv[2]
mu, damping, dt, erate = (float(v) for v in sys.argv[3:7])
relax = int(sys.argv[7])
records = [int(v) for v in sys.argv[8].split(',')] if len(sys.argv) > 8 and sys.argv[8] else []
extra = {a.split(':')[0]: a.split(':')[1:] for a in sys.argv[9:]}
drained = [float(v) for v in extra['drained']] if 'drained' in extra else None
rolling = extra.get('rolling')
G, NU, RHO = 1.0e9, 0.2, 2650.0

cell, pts = None, []
with (gzip.open if pack.endswith('.gz') else open)(pack, 'rt') as f:
    for line in f:
        s = line.strip()
        if s.startswith('# cell'):
            cell = [float(v) for v in s.split()[2:5]]
        elif s and not s.startswith('#'):
            pts.append([float(v) for v in s.split()])
O.periodic = True
O.cell.hSize = Matrix3(cell[0], 0, 0, 0, cell[1], 0, 0, 0, cell[2])
mat = O.materials.append(FrictMat(young=2 * G * (1 + NU), poisson=NU, frictionAngle=math.atan(mu), density=RHO))
O.bodies.append([utils.sphere((x, y, z), r, material=mat) for x, y, z, r in pts])
O.dt = dt
law = Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=rolling is not None)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_MindlinPhys()], [law]),
    PyRunner(command='servo()', iterPeriod=1, dead=True, label='servo_runner'),
    PyRunner(command='rolling_spring()', iterPeriod=int(rolling[3]) if rolling else 1, dead=rolling is None),
    NewtonIntegrator(damping=damping),
]


def rolling_spring():
    jn, mur, lever = float(rolling[0]), float(rolling[1]), rolling[2]
    for i in O.interactions:
        if not i.isReal or i.geom.penetrationDepth <= 0.0:
            continue
        r1, r2, d = i.geom.refR1, i.geom.refR2, i.geom.penetrationDepth
        rs = r1 * r2 / (r1 + r2)
        a = math.sqrt(rs * d)
        i.phys.kr = jn * 4.0 * G * a / (2.0 - NU) * r1 * r2
        i.phys.maxBendPl = mur * (a if lever == 'contact_radius' else rs)


def servo():
    target, gain, vmax = drained
    s = utils.getStress()
    rate = [min(vmax, max(-vmax, gain * (target + s[k, k]) / target)) for k in (0, 1)]
    O.cell.velGrad = Matrix3(-rate[0], 0, 0, 0, -rate[1], 0, 0, 0, -erate)


t0 = time.time()
O.cell.velGrad = Matrix3.Zero
O.run(relax, True)
O.cell.velGrad = Matrix3(erate / 2, 0, 0, 0, erate / 2, 0, 0, 0, -erate)
if drained:
    O.cell.velGrad = Matrix3(0, 0, 0, 0, 0, 0, 0, 0, -erate)
    servo_runner.dead = False

rec = dict(rec_steps=[], cell=[], p=[], q=[], offset=[0], fn=[], fs=[], mu=[], yade_sliding=[], ratio_sliding_law=[],
           rolling_ratio=[])


def record(k):
    s = utils.getStress()
    n = 0
    for i in O.interactions:
        if not i.isReal:
            continue
        fn = i.phys.normalForce.norm()
        if not fn > 0.0:
            continue
        rec['fn'].append(fn)
        rec['fs'].append(i.phys.shearForce.norm())
        rec['mu'].append(i.phys.tangensOfFrictionAngle)
        rec['yade_sliding'].append(1 if i.phys.isSliding else 0)
        mmax = i.phys.maxBendPl * fn
        rec['rolling_ratio'].append(i.phys.momentBend.norm() / mmax if rolling and mmax > 0.0 else 0.0)
        n += 1
    rec['rec_steps'].append(k)
    rec['cell'].append(list(O.cell.size))
    rec['p'].append(-s.trace() / 3.0)
    rec['q'].append(-s[2, 2] + 0.5 * (s[0, 0] + s[1, 1]))
    rec['offset'].append(rec['offset'][-1] + n)
    rec['ratio_sliding_law'].append(law.ratioSlidingContacts())
    print('record shear_steps=%d p=%.1f q=%.1f contacts=%d sliding=%.4f wall=%.0fs' % (
        k, rec['p'][-1], rec['q'][-1], n, np.mean(rec['yade_sliding'][-n:]) if n else 0.0, time.time() - t0))
    sys.stdout.flush()


done = 0
record(0)
for k in records:
    O.run(k - done, True)
    done = k
    record(k)
meta = dict(code='yade', pack=pack, drained=drained, rolling=rolling, mu=mu, damping=damping, dt=dt, erate=erate, relax_steps=relax,
            n_particles=len(O.bodies), threads=O.numThreads, wall_s=time.time() - t0, argv=sys.argv)
np.savez_compressed(out, meta=json.dumps(meta), **{k: np.asarray(v) for k, v in rec.items()})
print('wrote', out)
