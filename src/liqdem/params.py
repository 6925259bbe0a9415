"""Validated parameter objects for the DEM engine.

Every field carries its unit in the docstring.  Construction validates the
values and raises :class:`ParameterError` naming the field and the allowed
range, so a bad configuration never reaches a kernel.

The contact law is the simplified Hertz–Mindlin model of PFC3D 4.0 with an
elastic–perfectly-plastic rolling spring (see ``book/model.md`` and
``shared/design/physics.md`` §2–3).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

LEVER_ARMS = ("contact_radius", "radius", "length")
"""Readings of the rolling limit M_max = L_r·F_n:

* ``"contact_radius"`` – L_r = μ_r·a with a = √(R*δ) the Hertz contact radius;
* ``"radius"`` – L_r = μ_r·R* (the usual reading, R* = R_iR_j/(R_i+R_j));
* ``"length"`` – L_r = a fixed length given by ``RollingResistance.length`` (m).
"""

ROLLING_RADII = ("ri_rj", "r_star", "r_tilde")
"""Radius conventions of the rolling stiffness k_r = J_n·k_s·R_r²:

* ``"ri_rj"`` – R_r² = R_i·R_j (YADE's ``alphaKr`` convention);
* ``"r_star"`` – R_r = R* = R_iR_j/(R_i+R_j) (PFC ``rrlinear``);
* ``"r_tilde"`` – R_r = R̃ = 2R_iR_j/(R_i+R_j).
"""


class ParameterError(ValueError):
    """An invalid parameter; the message names the field and the allowed range."""


def check_range(owner: str, name: str, value, lo=None, hi=None, lo_open=False, hi_open=False):
    """Refuse ``value`` outside [lo, hi] (bounds open where asked) or not finite.

    Returns the value as float so callers can store it.
    """
    label = f"{owner}.{name}"
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{label} must be a number, got {value!r}") from None
    lo_s = "-inf" if lo is None else repr(lo)
    hi_s = "inf" if hi is None else repr(hi)
    rng = f"{'(' if lo_open or lo is None else '['}{lo_s}, {hi_s}{')' if hi_open or hi is None else ']'}"
    bad = not math.isfinite(x)
    if lo is not None and (x < lo or (lo_open and x == lo)):
        bad = True
    if hi is not None and (x > hi or (hi_open and x == hi)):
        bad = True
    if bad:
        raise ParameterError(f"{label} = {value!r} is outside the allowed range {rng}")
    return x


def check_choice(owner: str, name: str, value, choices):
    if value not in choices:
        raise ParameterError(f"{owner}.{name} = {value!r} is not one of {', '.join(map(repr, choices))}")
    return value


@dataclass(frozen=True)
class RollingResistance:
    """Elastic–perfectly-plastic rolling spring (physics.md §3).

    M_r ← M_r − k_r·ω_r·Δt with k_r = J_n·k_s·R_r², capped at |M_r| ≤ L_r·F_n.
    """

    stiffness_coefficient: float = 2.0
    """J_n, dimensionless rolling stiffness coefficient (1), ≥ 0."""
    coefficient: float = 12.0
    """μ_r, the maximum rolling resistance coefficient (1), ≥ 0; its meaning depends on ``lever_arm``."""
    lever_arm: str = "contact_radius"
    """Reading of L_r, one of :data:`LEVER_ARMS`."""
    length: float | None = None
    """L_r in metres, only with ``lever_arm="length"`` (then μ_r is ignored and must stay at its value)."""
    radius: str = "ri_rj"
    """Radius convention R_r of k_r, one of :data:`ROLLING_RADII`."""

    def __post_init__(self):
        o = "RollingResistance"
        check_range(o, "stiffness_coefficient", self.stiffness_coefficient, 0.0)
        check_range(o, "coefficient", self.coefficient, 0.0)
        check_choice(o, "lever_arm", self.lever_arm, LEVER_ARMS)
        check_choice(o, "radius", self.radius, ROLLING_RADII)
        if self.lever_arm == "length":
            if self.length is None:
                raise ParameterError(f"{o}.length is required (m, > 0) when lever_arm='length'")
            check_range(o, "length", self.length, 0.0, lo_open=True)
        elif self.length is not None:
            raise ParameterError(
                f"{o}.length is only used with lever_arm='length' (got lever_arm={self.lever_arm!r}); leave it None")


@dataclass(frozen=True)
class Material:
    """Grain material and contact law parameters (paper Table 1)."""

    shear_modulus: float = 1.0e9
    """G, particle shear modulus (Pa), > 0."""
    poisson_ratio: float = 0.2
    """ν, Poisson ratio (1), in (−1, 0.5)."""
    density: float = 2650.0
    """ρ_s, particle density (kg m-3), > 0 (quartz; not given in the paper)."""
    friction: float = 0.32
    """μ, inter-particle friction coefficient (1), in [0, ∞)."""
    rolling: RollingResistance | None = field(default_factory=RollingResistance)
    """Rolling resistance, or None for free rolling."""

    def __post_init__(self):
        o = "Material"
        check_range(o, "shear_modulus", self.shear_modulus, 0.0, lo_open=True)
        check_range(o, "poisson_ratio", self.poisson_ratio, -1.0, 0.5, lo_open=True, hi_open=True)
        check_range(o, "density", self.density, 0.0, lo_open=True)
        check_range(o, "friction", self.friction, 0.0)
        if self.rolling is not None and not isinstance(self.rolling, RollingResistance):
            raise ParameterError("Material.rolling must be a RollingResistance or None")

    @property
    def effective_modulus(self) -> float:
        """E* = G/(1−ν) for two identical materials (Pa)."""
        return self.shear_modulus / (1.0 - self.poisson_ratio)

    def replace(self, **changes) -> "Material":
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class Integration:
    """Time integration, damping and neighbour-search settings."""

    local_damping: float = 0.7
    """α of PFC local damping on all six degrees of freedom (1), in [0, 1)."""
    dt_fraction: float = 0.2
    """Δt as a fraction of the critical step 2/ω_max of the stiffest contact mode (1), in (0, 1]."""
    dt: float | None = None
    """Fixed time step (s), > 0; None computes it from the contact stiffness."""
    reference_overlap: float = 0.01
    """δ/r_min used as the softest stiffness for the automatic step (1), in (0, 0.5]: the step never
    exceeds the one of a contact at this overlap, so loose stages cannot take huge steps."""
    dt_update_interval: int = 100
    """Steps between automatic time-step updates, ≥ 1."""
    density_scale: float = 1.0
    """Factor on all masses and inertias (1), ≥ 1; 1 = no density scaling."""
    skin: float = 0.1
    """Verlet skin as a fraction of the mean radius (1), in (0, 2]."""
    overlap_limit: float = 0.25
    """δ/min(R_i,R_j) above which the run stops as a numerical blow-up (1), in (0, 1]."""

    def __post_init__(self):
        o = "Integration"
        check_range(o, "local_damping", self.local_damping, 0.0, 1.0, hi_open=True)
        check_range(o, "dt_fraction", self.dt_fraction, 0.0, 1.0, lo_open=True)
        if self.dt is not None:
            check_range(o, "dt", self.dt, 0.0, lo_open=True)
        check_range(o, "reference_overlap", self.reference_overlap, 0.0, 0.5, lo_open=True)
        if int(self.dt_update_interval) != self.dt_update_interval or self.dt_update_interval < 1:
            raise ParameterError(f"{o}.dt_update_interval = {self.dt_update_interval!r} must be an integer ≥ 1")
        check_range(o, "density_scale", self.density_scale, 1.0)
        check_range(o, "skin", self.skin, 0.0, 2.0, lo_open=True)
        check_range(o, "overlap_limit", self.overlap_limit, 0.0, 1.0, lo_open=True)

    def replace(self, **changes) -> "Integration":
        return dataclasses.replace(self, **changes)


def to_dict(obj) -> dict:
    """Plain-dict form of a parameter dataclass (for JSON attributes)."""
    return dataclasses.asdict(obj)


def material_from_dict(d: dict) -> Material:
    d = dict(d)
    rr = d.pop("rolling", None)
    return Material(rolling=None if rr is None else RollingResistance(**rr), **d)


def integration_from_dict(d: dict) -> Integration:
    return Integration(**d)
