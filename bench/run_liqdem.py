#!/usr/bin/env python3
"""Timed stage for liqdem (ours), run by bench/run_bench.py in a subprocess.

usage: run_liqdem.py PACK STEPS WARMUP [--dt DT] [--no-rolling] [--walls]

PACK is a packing text file ('# cell Lx Ly Lz' header, then 'x y z r' in metres).
The number of threads is taken from the environment (NUMBA_NUM_THREADS), as for any
numba program.  Prints exactly one JSON line on stdout: wall_s of the STEPS timed steps
(after WARMUP untimed ones, which include JIT compilation / cache loading), steps, dt,
n_particles, threads, contacts per particle, pressure at the end, neighbour rebuilds.
"""
import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))   # works without an installed package too

import peers  # noqa: E402


def _get(obj, *names, default=None):
    """Attribute or mapping lookup, first name that exists."""
    for n in names:
        if isinstance(obj, dict) and n in obj:
            return obj[n]
        if hasattr(obj, n):
            return getattr(obj, n)
    return default


def make_sim(pack, dt=None, strain_rate=peers.AXIAL_STRAIN_RATE, rolling=True, sort=True, walls=False):
    """(Simulation, packing, dt) of the benchmark workload: the packing file under slow axial compression.

    ``walls``: PACK is a walled packing (``# box Lx Ly Lz`` header, walls at 0 and L_k, written by
    bench/make_walled_packing.py from a liqdem walled sample) and the spheres sit between six rigid
    frictionless walls, the z walls moving at the same strain rate, x and y fixed."""
    import numpy as np
    from liqdem.control import AxisControl, CellControl, WallControl
    from liqdem.params import Integration, Material, RollingResistance
    from liqdem.simulation import Simulation

    from liqdem.packing import spatial_order

    if walls:
        box, xyzr = read_walled_packing(pack)
        pk = peers.Packing(header={'cell': [str(b) for b in box]}, cell=tuple(box), xyzr=xyzr)
        cell = np.diag(box)
    else:
        pk = peers.read_packing(pack)
        xyzr = np.asarray(pk.xyzr, dtype=np.float64)
        cell = np.diag(np.asarray(pk.cell, dtype=np.float64))     # columns = cell vectors
    dt = dt if dt is not None else peers.common_dt(pk)
    # Particles in coarse-cell order, as liqdem's own preparation leaves them (and as LAMMPS/LIGGGHTS
    # sort their atoms by default): the same spheres, numbered for memory locality.
    if sort:
        xyzr = xyzr[spatial_order(np.mod(xyzr[:, :3], np.diag(cell)), cell)]
    rr = RollingResistance(stiffness_coefficient=2.0, coefficient=12.0, lever_arm='contact_radius') if rolling else None
    mat = Material(shear_modulus=peers.SHEAR_MODULUS, poisson_ratio=peers.POISSON, density=peers.DENSITY,
                   friction=peers.FRICTION, rolling=rr)
    it = Integration(local_damping=peers.LOCAL_DAMPING, dt=dt)
    axes = dict(x=AxisControl.strain_rate(0.0), y=AxisControl.strain_rate(0.0), z=AxisControl.strain_rate(strain_rate))
    if walls:
        sim = Simulation.in_box(xyzr[:, :3].copy(), xyzr[:, 3].copy(), list(np.diag(cell)), mat, it, WallControl(**axes))
        return sim, pk, dt
    sim = Simulation.from_packing(xyzr[:, :3].copy(), xyzr[:, 3].copy(), cell, material=mat, integration=it)
    sim.control = CellControl(**axes)
    return sim, pk, dt


def read_walled_packing(path):
    """(box lengths (3,) m, xyzr (N, 4) m) of a walled packing file: '# box Lx Ly Lz', then 'x y z r'."""
    import gzip
    import numpy as np
    opener = gzip.open if str(path).endswith('.gz') else open
    box = None
    with opener(path, 'rt') as f:
        for line in f:
            if line.startswith('# box'):
                box = np.array([float(x) for x in line.split()[2:5]])
                break
    if box is None:
        raise ValueError('%s: missing "# box Lx Ly Lz" header line' % path)
    return box, np.loadtxt(path, comments='#', ndmin=2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('pack', help='packing text file')
    ap.add_argument('steps', type=int, help='timed steps')
    ap.add_argument('warmup', type=int, help='untimed warm-up steps before the timed ones')
    ap.add_argument('--dt', type=float, default=None,
                    help='time step [s]; default: 10%% of the Rayleigh time of the smallest particle')
    ap.add_argument('--strain-rate', type=float, default=peers.AXIAL_STRAIN_RATE,
                    help='axial (z) compressive strain rate [1/s], x and y fixed (default %(default)s)')
    ap.add_argument('--no-rolling', action='store_true', help='switch rolling resistance off')
    ap.add_argument('--walls', action='store_true',
                    help='PACK is a walled packing (bench/packings/walls_N.txt.gz): spheres between six rigid '
                         'walls (ours only)')
    ap.add_argument('--no-sort', action='store_true',
                    help='keep the file order of the particles (default: coarse-cell order, as our preparation)')
    a = ap.parse_args(argv)

    import numba
    sim, pk, dt = make_sim(a.pack, dt=a.dt, strain_rate=a.strain_rate, rolling=not a.no_rolling, sort=not a.no_sort,
                           walls=a.walls)
    xyzr = pk.xyzr
    t0 = time.perf_counter()
    # Two calls: a later run() goes through code paths the first one skips (the rebuild check of
    # an existing list), which would otherwise be JIT-compiled inside the timed steps.
    first = min(1, a.warmup)
    sim.run(first)
    sim.run(a.warmup - first)
    t1 = time.perf_counter()
    rb0 = _get(sim, 'n_rebuilds', default=0) or 0
    t2 = time.perf_counter()
    sim.run(a.steps)
    t3 = time.perf_counter()
    rebuilds = (_get(sim, 'n_rebuilds', default=0) or 0) - rb0
    m = sim.measure()

    try:
        layer = numba.threading_layer()
    except Exception:      # no parallel region executed yet
        layer = None
    res = dict(code='liqdem-walls' if a.walls else 'liqdem', n_particles=int(len(xyzr)), threads=int(numba.get_num_threads()),
               dt=float(_get(sim, 'dt', default=dt)), steps=a.steps, warmup=a.warmup, wall_s=t3 - t2,
               warmup_s=t1 - t0,
               contacts_per_particle=_float(_get(m, 'coordination_number', 'Z', 'contacts_per_particle')),
               p_end_pa=_float(_get(m, 'p', 'pressure')),
               neighbour_rebuilds=int(rebuilds), rebuilds_total=int(_get(sim, 'n_rebuilds', default=0) or 0),
               rolling=not a.no_rolling, skin=_float(_get(sim, 'skin')),
               numba=numba.__version__, threading_layer=layer)
    print(json.dumps(res), flush=True)


def _float(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


if __name__ == '__main__':
    main()
