"""Read-only views of a Simulation's state: particle arrays, cell, clock, box, strains (SI units)."""

from __future__ import annotations

import numpy as np

from ..kernels.mat3 import det3
from ..kernels.state import T_DT, T_P, T_Q, T_TIME
from ..kernels.sums import rows_times_transpose
from ..kernels.walls import box_lengths
from ..packing import logs


class StateViews:
    """Mixin of :class:`~liqdem.simulation.Simulation`: views of the state containers it holds."""

    def _particle_array(name, doc):  # noqa: N805 - a property factory used in the class body
        def get(self):
            return getattr(self.particles, name)

        def put(self, value):  # assignment writes into the state array (e.g. ``sim.v -= drift``)
            getattr(self.particles, name)[...] = value

        return property(get, put, doc=doc)

    s = _particle_array("s", "(N, 3) fractional positions (assignment writes in place).")
    v = _particle_array("v", "(N, 3) fluctuating velocities (m s-1) (assignment writes in place).")
    w = _particle_array("w", "(N, 3) angular velocities (rad s-1) (assignment writes in place).")
    del _particle_array
    radius = property(lambda self: self.particles.radius, doc="(N,) radii (m).")
    mass = property(lambda self: self.particles.mass, doc="(N,) masses (kg), density scale included.")
    inertia = property(lambda self: self.particles.inertia, doc="(N,) moments of inertia (kg m²).")
    h = property(lambda self: self.cell.h, doc="(3, 3) cell matrix (m), columns = cell vectors.")
    vgrad = property(lambda self: self.cell.vgrad, doc="(3, 3) cell velocity gradient of the last step (s-1).")

    @property
    def n_particles(self) -> int:
        return self.particles.radius.shape[0]

    @property
    def n_pairs(self) -> int:
        """Pairs in the neighbour list (touching or not)."""
        return self.pairs.col.shape[0]

    @property
    def step(self) -> int:
        return int(self.clock.step[0])

    @property
    def time(self) -> float:
        return float(self.clock.values[T_TIME])

    @property
    def dt(self) -> float:
        return float(self.clock.values[T_DT])

    @property
    def box_lengths(self) -> np.ndarray:
        """Edge lengths (3,) m of the wall box (walls) or the cell's diagonal (periodic)."""
        if self.walls.active:
            out = np.empty(3)
            box_lengths(self.walls.pos, out)
            return out
        return np.diag(self.cell.h).copy()

    @property
    def volume(self) -> float:
        """Volume (m³) of the cell (periodic) or between the walls."""
        if self.walls.active:
            return float(np.prod(self.box_lengths))
        return float(det3(self.cell.h))

    @property
    def positions(self) -> np.ndarray:
        """Cartesian positions x = h·s (N, 3), m (a copy)."""
        return rows_times_transpose(self.s, self.h)

    @property
    def strain(self) -> np.ndarray:
        """Logarithmic compressive strains of the three axes since the strain origin, (3,)."""
        if self.walls.active:
            ref = self.walls.pos_ref
            return -logs(self.box_lengths / (ref[1::2] - ref[0::2]))
        return -logs(np.diag(self.cell.h) / np.diag(self.cell.h_ref))

    @property
    def last_p(self) -> float:
        """p' (Pa) evaluated by the last step's controller (contact stress only)."""
        return float(self.clock.values[T_P])

    @property
    def last_q(self) -> float:
        return float(self.clock.values[T_Q])
