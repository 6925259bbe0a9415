"""Small systems shared by the physics tests."""

import numpy as np

from liqdem.control import AxisControl, CellControl
from liqdem.params import Integration, Material
from liqdem.simulation import Simulation

R = 0.086e-3          # m, a typical grain radius
BOX = 40 * R          # m, cell edge for two-body tests (far from periodic images)
FREE = CellControl(AxisControl.strain_rate(0.0), AxisControl.strain_rate(0.0), AxisControl.strain_rate(0.0))


def two_spheres(overlap=0.0, r1=R, r2=R, material=None, integration=None, axis=0, centre=None,
                gap_axis_offset=None):
    """Two spheres along ``axis`` with the given overlap (m), centred in a cubic cell."""
    c = np.full(3, BOX / 2) if centre is None else np.asarray(centre, float)
    d = r1 + r2 - overlap
    e = np.zeros(3)
    e[axis] = 1.0
    x = np.array([c - 0.5 * d * e, c + 0.5 * d * e])
    sim = Simulation.from_packing(x, np.array([r1, r2]), np.eye(3) * BOX,
                                  material or Material(rolling=None),
                                  integration or Integration(local_damping=0.0), FREE)
    return sim


def hertz_force(overlap, r1=R, r2=R, material=None):
    m = material or Material()
    rstar = r1 * r2 / (r1 + r2)
    return 4.0 / 3.0 * m.effective_modulus * np.sqrt(rstar) * overlap ** 1.5


def assert_load_state_is_measure(sim, chunks=6, chunk=150):
    """Under the control ``sim`` carries, :meth:`~liqdem.simulation.Simulation.load_state` (what the test
    loops decide on) equals the same fields of :meth:`~liqdem.simulation.Simulation.measure` bit for bit
    after each of ``chunks`` runs, whichever of the two is called first."""
    for k in range(chunks):
        sim.run(chunk)
        if k % 2:
            s = sim.load_state()
            m = sim.measure()
        else:
            m = sim.measure()
            s = sim.load_state()
        for f in ("p", "q", "axial_strain", "shear_strain"):
            assert getattr(s, f) == getattr(m, f), f
    assert m.axial_strain > 0.0 and m.q != 0.0
