"""The Simulation object: state containers, parameters, control and the run loop.

State (SI units, float64) lives in the named containers of :mod:`liqdem.kernels.state`:

* :attr:`Simulation.particles` – fractional positions ``s`` (N, 3) with Cartesian x = h·s,
  velocities ``v`` relative to the affine field of the cell (m s-1), angular velocities ``w``
  (rad s-1), radii (m), masses m = ρ·(4/3)πR³ and moments of inertia I = (2/5)mR² (times the
  density scale, if any) and their inverses;
* :attr:`Simulation.cell` – the cell matrix h (columns = cell vectors, m), its inverse, the
  velocity gradient L = ḣ·h⁻¹ (s-1) and the strain origin;
* :attr:`Simulation.pairs` – the half neighbour list with the per-pair contact history (shear
  force, rolling moment) and the state at its build;
* :attr:`Simulation.clock` – time, time step, step number and the controller's last readings;
* :attr:`Simulation.scratch` – the per-pair outputs of the last force evaluation (derived).

One step is described in :mod:`liqdem.kernels.stepper`; :meth:`Simulation.run` only
rebuilds the neighbour list when the stepper asks and turns blow-ups into
:class:`NumericalInstability` errors.  Everything is deterministic: the same
inputs give the same bits, for any thread count.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .control import CellControl, WallControl
from .kernels import neighbors as nb
from .kernels.contact import BLOCK, NB, PK, pack_particles, pair_forces
from .kernels.contact_law import pair_omega2
from .kernels.control_law import STOP_KINDS
from .kernels.integrate import PBLOCK
from .kernels.mat3 import det3, inv3
from .kernels.sums import cell_inverse, rows_times_transpose
from .kernels.state import (I_RATIO, I_STEP, I_WHERE, T_DT, T_P, T_Q, T_TIME, Cell, Clock, ContactParams,
                            ControlParams, PairList, Particles, Scratch, StepParams, Walls, contact_params,
                            empty_pairs, new_clock, no_walls)
from .tables import PairTable, PhaseTimes
from .kernels.walls import NWB, box_lengths, reduce_wall_blocks, wall_forces
from .kernels.stepper import NONFINITE, OVERLAP, REBUILD, STOPPED, advance
from .packing import cubes, logs, mass_median_diameter
from .params import Integration, Material, ParameterError



def _require(field: str, value, cls) -> None:
    """Refuse a ``value`` of ``field`` that is not a ``cls`` (ParameterError naming the class)."""
    if not isinstance(value, cls):
        raise ParameterError(f"{field} must be a {cls.__module__}.{cls.__name__}, got {type(value).__name__}")

class NumericalInstability(RuntimeError):
    """The run produced a runaway overlap or a non-finite value; nothing was written."""


class Simulation:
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
        _require("material", material, Material)
        _require("integration", integration, Integration)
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
        self.wall = PhaseTimes()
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

    # ------------------------------------------------------------------ parameters
    @property
    def material(self) -> Material:
        return self._material

    @material.setter
    def material(self, m: Material):
        _require("material", m, Material)
        density_changed = m.density != self._material.density
        self._material = m
        if density_changed:
            self._update_masses()
        self._forces_valid = False

    @property
    def integration(self) -> Integration:
        return self._integration

    @integration.setter
    def integration(self, it: Integration):
        _require("integration", it, Integration)
        old = self._integration
        self._integration = it
        if it.density_scale != old.density_scale:
            self._update_masses()
        if it.dt is not None:
            self.clock.values[T_DT] = it.dt
        elif old.dt is not None or it.dt_fraction != old.dt_fraction or it.density_scale != old.density_scale:
            self.clock.values[T_DT] = self.reference_dt()
        if it.skin != old.skin:
            self._list_valid = False

    @property
    def control(self) -> CellControl:
        return self._control

    @control.setter
    def control(self, c: CellControl):
        _require("control", c, CellControl)
        if isinstance(c, WallControl) != self.walls.active:
            raise ParameterError(f"control: a {self.boundary} specimen needs a "
                                 f"{'WallControl' if self.walls.active else 'CellControl'}, got {type(c).__name__}")
        self._control = c
        self._packed_control = c.pack()

    def _update_masses(self):
        """Masses and moments of inertia from the radii, density and density scale."""
        pa = self.particles
        scale = self._integration.density_scale
        self._radius_cubed = cubes(pa.radius)
        m = self._material.density * scale * (4.0 / 3.0) * math.pi * self._radius_cubed
        inertia = 0.4 * m * pa.radius ** 2
        self.particles = pa._replace(mass=m, inertia=inertia, minv=1.0 / m, iinv=1.0 / inertia)

    @property
    def radius_cubed(self) -> np.ndarray:
        """R³ of every particle (N,) m³, by the C library's ``pow`` (:func:`liqdem.packing.cubes`); kept
        with the radii, so the solid volume costs a sum."""
        return self._radius_cubed

    def set_masses(self, mass, inertia):
        """Give the particles stored masses (N,) kg and moments of inertia (N,) kg m² (checkpoint restore)."""
        mass = np.ascontiguousarray(mass, dtype=np.float64)
        inertia = np.ascontiguousarray(inertia, dtype=np.float64)
        self.particles = self.particles._replace(mass=mass, inertia=inertia, minv=1.0 / mass, iinv=1.0 / inertia)

    def set_radii(self, radii):
        """Give the particles new radii (N,) m, e.g. for radius expansion; masses follow."""
        radii = np.ascontiguousarray(radii, dtype=np.float64)
        if radii.shape != self.radius.shape or not np.all(np.isfinite(radii)) or np.any(radii <= 0):
            raise ParameterError(f"set_radii: need {self.n_particles} finite radii > 0")
        self.particles = self.particles._replace(radius=radii)
        self._update_masses()
        self._list_valid = False
        self._forces_valid = False

    def reset_strain_origin(self):
        """Make the current cell (or box) the reference of strains (start of a test stage)."""
        self.cell = self.cell._replace(h_ref=self.cell.h.copy())
        self.walls.pos_ref[...] = self.walls.pos

    # ------------------------------------------------------------------ state, read-only views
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
    def skin(self) -> float:
        return self._integration.skin * float(self.radius.mean())

    @property
    def cutoff_max(self) -> float:
        return 2.0 * float(self.radius.max()) + self.skin

    @property
    def contact_params(self) -> ContactParams:
        return contact_params(self._material)

    def omega2(self, r1: float, r2: float, overlap: float) -> float:
        """ω² (s-2) of the stiffest mode of a pair of radii r1, r2 (m) at ``overlap`` (m), with the
        masses of this simulation's density: the contact law's own
        :func:`~liqdem.kernels.contact_law.pair_omega2`, so the time step and the law cannot disagree."""
        scale = self._integration.density_scale
        m1, m2 = (self._material.density * scale * (4.0 / 3.0) * math.pi * r ** 3 for r in (r1, r2))
        return float(pair_omega2(r1, r2, overlap, 1.0 / m1 + 1.0 / m2, 1.0 / (0.4 * m1 * r1 ** 2),
                                 1.0 / (0.4 * m2 * r2 ** 2), self.contact_params))

    def _om2_ref(self) -> float:
        rmin = float(self.radius.min())
        return self.omega2(rmin, rmin, self._integration.reference_overlap * rmin)

    def reference_dt(self) -> float:
        """Automatic step for contacts no stiffer than the reference overlap (s)."""
        return self._integration.dt_fraction * 2.0 / math.sqrt(self._om2_ref())

    def _step_params(self) -> StepParams:
        it = self._integration
        return StepParams(float(it.local_damping), it.dt is None, float(it.dt_fraction), self._om2_ref(),
                          int(it.dt_update_interval), self.skin, self.cutoff_max, float(it.overlap_limit))

    # ------------------------------------------------------------------ neighbour list
    def rebuild(self):
        """Wrap positions, rebuild the neighbour list and carry the contact history over."""
        t0 = time.perf_counter()
        nb.wrap_positions(self.s)
        try:
            rowptr, col = nb.build_list(self.s, self.radius, self.h, self.skin, self.cutoff_max)
        except ValueError as exc:
            raise NumericalInstability(
                f"step {self.step}: {exc} (cell widths {nb.perpendicular_widths(self.h)} m, "
                f"cutoff {self.cutoff_max:.3e} m): the sample is too small for periodic boundaries") from None
        old = self.pairs
        hist = np.zeros((col.shape[0], 6))
        nb.merge_history(old.rowptr, old.col, old.hist, rowptr, col, hist)
        self.set_pairs(rowptr, col, hist, self.s.copy(), self.h.copy())
        self.n_rebuilds += 1
        self._list_valid = True
        self.wall.neighbour_list += time.perf_counter() - t0

    def set_pairs(self, rowptr, col, hist, s_build, h_build):
        """Install a neighbour list with its history (rebuild, checkpoint restore); the pair outputs are
        reset to zero (an invariant the pair kernel relies on: see ``kernels/contact.py``)."""
        tptr, tidx = nb.transpose_index(rowptr, col, self.n_particles)
        self.pairs = PairList(rowptr, col, tptr, tidx, hist, s_build, h_build)
        self.scratch = self._new_scratch()
        self._forces_valid = False

    def _new_scratch(self) -> Scratch:
        m = self.pairs.col.shape[0]
        n = self.n_particles
        old = getattr(self, "scratch", None)
        pk = old.pk if old is not None and old.pk.shape[0] == n else np.zeros((n, PK))
        return Scratch(pk, np.zeros((m, 9)), np.zeros(m), np.zeros(m, dtype=np.int8),
                       np.zeros((max(1, (m + BLOCK - 1) // BLOCK), NB)),
                       np.zeros(((n + PBLOCK - 1) // PBLOCK, 2)), np.zeros(4))

    def _ensure_list(self):
        pl = self.pairs
        if not self._list_valid or nb.needs_rebuild(self.s, pl.s_build, self.h, pl.h_build,
                                                    self.skin, self.cutoff_max):
            self.rebuild()

    # ------------------------------------------------------------------ running
    def run(self, nsteps: int, stop: tuple[str, float] | None = None) -> bool:
        """Advance ``nsteps`` steps, or fewer if ``stop`` = (kind, value) is met first.

        ``stop`` kinds (:data:`liqdem.kernels.control_law.STOP_KINDS`): "q_above", "q_below" (deviator, Pa),
        "axial_strain_above", "axial_strain_below" (compressive log strain of z), "p_below" (Pa).
        Returns True if the stop condition ended the run.  Raises
        :class:`NumericalInstability` with the step, particle ids and overlap on a blow-up.
        """
        nsteps = int(nsteps)
        if nsteps < 0:
            raise ParameterError(f"run: nsteps = {nsteps} must be ≥ 0")
        kind, value = (None, 0.0) if stop is None else stop
        if kind not in STOP_KINDS:
            raise ParameterError(f"run: stop kind {kind!r} is not one of {', '.join(k for k in STOP_KINDS if k)}")
        self._ensure_list()
        cp = self.contact_params
        sp = self._step_params()
        ctl = ControlParams(*self._packed_control, STOP_KINDS[kind], float(value))
        done = 0
        while done < nsteps:
            t0 = time.perf_counter()
            k, code = advance(nsteps - done, self.particles, self.cell, self.pairs, self.scratch, self.clock,
                              self.walls, cp, ctl, sp)
            self.wall.stepping += time.perf_counter() - t0
            done += k
            if k > 0:
                self._forces_valid = True
            if code == REBUILD:
                if done < nsteps:
                    self.rebuild()
                else:
                    self._list_valid = False
            elif code == STOPPED:
                return True
            elif code == OVERLAP:
                self._blowup_overlap()
            elif code == NONFINITE:
                self._blowup_nonfinite()
        return False

    def _blowup_overlap(self):
        info = self.scratch.info
        p = int(info[I_WHERE])
        if p < 0:
            raise NumericalInstability(
                f"step {int(info[I_STEP])}: runaway overlap of a particle with a wall: δ/R = {info[I_RATIO]:.3g} > "
                f"overlap_limit {self._integration.overlap_limit} (dt = {self.dt:.3e} s; reduce the wall speed)")
        i = int(np.searchsorted(self.pairs.rowptr, p, side="right") - 1)
        j = int(self.pairs.col[p])
        raise NumericalInstability(
            f"step {int(info[I_STEP])}: runaway overlap between particles {i} and {j}: "
            f"δ/min(R_i,R_j) = {info[I_RATIO]:.3g} > overlap_limit {self._integration.overlap_limit} "
            f"(dt = {self.dt:.3e} s; reduce the time step, --dt-fraction (Integration.dt_fraction), or the loading rate)")

    def _blowup_nonfinite(self):
        info = self.scratch.info
        b0 = int(info[I_WHERE])
        bad = [i for i in range(b0, min(self.n_particles, b0 + PBLOCK))
               if not (np.all(np.isfinite(self.s[i])) and np.all(np.isfinite(self.v[i]))
                       and np.all(np.isfinite(self.w[i])))]
        raise NumericalInstability(
            f"step {int(info[I_STEP])}: non-finite position or velocity of particles {bad[:10]} "
            f"(dt = {self.dt:.3e} s)")

    # ------------------------------------------------------------------ forces for measurement
    def refresh_forces(self):
        """Evaluate pair forces at the current state without changing the history (for measurement)."""
        self._ensure_list()
        if self._forces_valid:
            return
        pack_particles(self.particles, self.scratch.pk)
        pair_forces(self.scratch, self.cell, self.pairs._replace(hist=self.pairs.hist.copy()), 0.0,
                    self.contact_params)
        wl = self.walls
        if wl.active:
            nb = wall_forces(self.particles, wl._replace(hist=wl.hist.copy(), touch=wl.touch.copy()),
                             self.contact_params, wl.friction, 0.0)
            reduce_wall_blocks(wl.bsum, nb, wl.sums)
        self._forces_valid = True

    def pair_table(self) -> PairTable:
        """Every pair of the neighbour list with its forces and history at the current state (copies)."""
        self.refresh_forces()
        pl, sc = self.pairs, self.scratch
        i = np.repeat(np.arange(self.n_particles, dtype=np.int64), np.diff(pl.rowptr))
        return PairTable(i=i, j=pl.col.astype(np.int64), touching=sc.pfn > 0.0, normal_force=sc.pfn.copy(),
                         force_on_i=sc.pf[:, 0:3].copy(), torque_on_i=sc.pf[:, 3:6].copy(),
                         torque_on_j=sc.pf[:, 6:9].copy(), shear_force=pl.hist[:, 0:3].copy(),
                         rolling_moment=pl.hist[:, 3:6].copy(), sliding=(sc.pst & 1) != 0,
                         rolling_at_limit=(sc.pst & 2) != 0)

    @property
    def last_p(self) -> float:
        """p' (Pa) evaluated by the last step's controller (contact stress only)."""
        return float(self.clock.values[T_P])

    @property
    def last_q(self) -> float:
        return float(self.clock.values[T_Q])

    def measure(self):
        """All measurements of :class:`liqdem.measure.Measurements` for the current state."""
        from .measure import measure
        return self._timed_measurement(measure)

    def load_state(self):
        """p', q and the strains of the current state (:class:`liqdem.measure.LoadState`): what the test
        loops decide on, equal bit for bit to the same fields of :meth:`measure`, at a small part of its cost."""
        from .measure import load_state
        return self._timed_measurement(load_state)

    def _timed_measurement(self, fn):
        t0, nl0 = time.perf_counter(), self.wall.neighbour_list
        try:
            return fn(self)
        finally:  # a rebuild triggered by the measurement counts as neighbour_list only
            self.wall.measurement += time.perf_counter() - t0 - (self.wall.neighbour_list - nl0)
