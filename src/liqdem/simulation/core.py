"""The Simulation class: its state containers, construction, and the parts it is made of."""

from __future__ import annotations

import math

import numpy as np

from ..control import CellControl, WallControl
from ..kernels.integrate import PBLOCK
from ..kernels.mat3 import det3, inv3
from ..kernels.state import T_DT, Cell, Clock, Particles, Walls, empty_pairs, new_clock, no_walls
from ..kernels.sums import cell_inverse, rows_times_transpose
from ..kernels.walls import NWB
from ..packing import mass_median_diameter
from ..params import Integration, Material, ParameterError
from ..tables import PhaseTimes
from .measuring import Measuring
from .neighbours import NeighbourList
from .parameters import Parameters, require
from .stepping import Stepping
from .views import StateViews


class Simulation(Parameters, StateViews, NeighbourList, Stepping, Measuring):
    """A periodic packing of spheres under cell control.

    Build it with :meth:`from_packing` (or :func:`liqdem.state_file.load_sample`), set
    :attr:`control`, then call :meth:`run`.  Measurements come from :meth:`measure`
    (see :mod:`liqdem.measure`); the pairs and their forces from :meth:`pair_table`.
    """

    def __init__(self, s, radius, h, material: Material, integration: Integration,
                 control: CellControl | None = None, v=None, w=None, walls: Walls | None = None):
        s = np.ascontiguousarray(s, dtype=np.float64)
        radius = np.ascontiguousarray(radius, dtype=np.float64)
        h = np.array(h, dtype=np.float64)
        n = radius.shape[0]
        if n < 2:
            raise ParameterError(f"packing: at least 2 particles are required, got {n}")
        if s.shape != (n, 3):
            raise ParameterError(f"packing: positions must have shape ({n}, 3), got {s.shape}")
        if not np.all(np.isfinite(s)) or not np.all(np.isfinite(radius)):
            raise ParameterError("packing: positions and radii must be finite")
        if np.any(radius <= 0):
            raise ParameterError("packing: radius must be > 0 for every particle")
        if h.shape != (3, 3) or not np.all(np.isfinite(h)) or det3(h) <= 0:
            raise ParameterError("cell: the cell matrix must be 3×3, finite, with det(h) > 0 (not inverted)")
        require("material", material, Material)
        require("integration", integration, Integration)
        self._material = material
        self._integration = integration
        v = np.zeros((n, 3)) if v is None else np.ascontiguousarray(v, dtype=np.float64)
        w = np.zeros((n, 3)) if w is None else np.ascontiguousarray(w, dtype=np.float64)
        empty = np.zeros(0)
        self.particles = Particles(s, v, w, radius, empty, empty, empty, empty)
        self._update_masses()
        self.cell = Cell(h, inv3(h), np.zeros((3, 3)), np.zeros((3, 3)), h.copy())
        self.pairs = empty_pairs(s, h)  # built on the first run() or measure()
        self.scratch = self._new_scratch()
        self.clock: Clock = new_clock(0.0)
        self.n_rebuilds = 0
        self.timings = PhaseTimes()
        self.walls = no_walls() if walls is None else walls
        if self.walls.active and self.walls.hist.shape[0] != n:
            raise ParameterError(f"walls: per-particle arrays must have {n} rows")
        if self.walls.active:
            # every particle is evaluated at the first wall evaluation: the skip mask (Walls.touch) is
            # set here, whatever the installer passed, so a restored or hand-built state cannot skip a
            # particle whose rows of wall force or history are not zero
            self.walls = self.walls._replace(touch=np.ones(n, dtype=np.int8))
        self.control = control if control is not None else (WallControl.fixed() if self.walls.active
                                                            else CellControl())
        self.clock.values[T_DT] = integration.dt if integration.dt is not None else self.reference_dt()
        self._list_valid = False
        self._forces_valid = False

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_packing(cls, positions, radii, cell, material: Material | None = None,
                     integration: Integration | None = None, control: CellControl | None = None):
        """Cartesian ``positions`` (N, 3) m, ``radii`` (N,) m, ``cell`` (3, 3) m (columns = cell vectors)."""
        cell = np.array(cell, dtype=np.float64)
        if cell.shape != (3, 3) or not np.all(np.isfinite(cell)) or det3(cell) <= 0:
            raise ParameterError("cell: the cell matrix must be 3×3, finite, with det(h) > 0 (not inverted)")
        s = rows_times_transpose(np.asarray(positions, dtype=np.float64), cell_inverse(cell))
        return cls(s, radii, cell, material or Material(), integration or Integration(), control)

    @classmethod
    def in_box(cls, positions, radii, lengths, material: Material | None = None,
               integration: Integration | None = None, control: WallControl | None = None,
               wall_friction: float = 0.0):
        """A wall-bounded specimen: particles at ``positions`` (N, 3) m inside the box [0, L_k] of edge
        ``lengths`` (3,) m, six rigid frictionless (or ``wall_friction``) walls on its faces.

        The box sits in a fixed periodic container cell, larger by a margin on every side that keeps
        periodic images farther apart than any neighbour cutoff; it only serves the neighbour search.
        """
        lengths = np.asarray(lengths, dtype=np.float64)
        radii = np.asarray(radii, dtype=np.float64)
        if lengths.shape != (3,) or not np.all(np.isfinite(lengths)) or np.any(lengths <= 0):
            raise ParameterError("walls: the box lengths must be 3 finite values > 0 (m)")
        if not (wall_friction >= 0.0 and math.isfinite(wall_friction)):
            raise ParameterError(f"walls: wall_friction = {wall_friction!r} must be finite and ≥ 0")
        it = integration or Integration()
        margin = max(0.3 * float(lengths.max()), 4.0 * float(radii.max()) * (1.0 + it.skin))
        container = np.diag(lengths + 2.0 * margin)
        pos = np.zeros(6)
        pos[0::2] = margin
        pos[1::2] = margin + lengths
        n = radii.shape[0]
        nb = (n + PBLOCK - 1) // PBLOCK
        walls = Walls(True, float(wall_friction), container.copy(), pos, np.zeros(6), pos.copy(),
                      np.zeros((n, 6, 3)), np.zeros((n, 6)), np.ones(n, dtype=np.int8), np.zeros((nb, NWB)),
                      np.zeros(NWB))
        s = (np.asarray(positions, dtype=np.float64) + margin) / np.diag(container)
        return cls(s, radii, container, material or Material(), it, control, walls=walls)

    @property
    def boundary(self) -> str:
        """"walls" for a wall-bounded specimen, else "periodic"."""
        return "walls" if self.walls.active else "periodic"

    @property
    def d50(self) -> float:
        """Mass-median diameter of the particles (m): half the solid mass is in smaller spheres
        (Table 1's d50; used in the inertial number and the interior region's inset)."""
        r = self.particles.radius
        cached = getattr(self, "_d50_cache", None)      # (radii it was computed for, d50): the radii
        if cached is None or not np.array_equal(cached[0], r):   # change in place during expansion
            cached = self._d50_cache = (r.copy(), mass_median_diameter(2.0 * r))
        return cached[1]
