"""The Simulation's parameters: material, integration and control, the masses and radii they set, and what
the contact law and the time step make of them (the stiffest mode, the automatic step)."""

from __future__ import annotations

import math

import numpy as np

from ..control import CellControl, WallControl
from ..kernels.contact_law import pair_omega2
from ..kernels.state import T_DT, ContactParams, StepParams, contact_params
from ..packing import cubes
from ..params import Integration, Material, ParameterError


def require(field: str, value, cls) -> None:
    """Refuse a ``value`` of ``field`` that is not a ``cls`` (ParameterError naming the class)."""
    if not isinstance(value, cls):
        raise ParameterError(f"{field} must be a {cls.__module__}.{cls.__name__}, got {type(value).__name__}")


class Parameters:
    """Mixin of :class:`~liqdem.simulation.Simulation`: its parameters and the quantities derived from them."""

    @property
    def material(self) -> Material:
        return self._material

    @material.setter
    def material(self, m: Material):
        require("material", m, Material)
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
        require("integration", it, Integration)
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
        require("control", c, CellControl)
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
