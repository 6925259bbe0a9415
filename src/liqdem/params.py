"""Validated parameter objects for the DEM engine.

Every field is declared once with :func:`liqdem.paramspec.param`: default, unit, allowed range and
meaning.  Construction checks the values and raises :class:`ParameterError` naming the field and
the allowed range, so a bad configuration never reaches a kernel.  The defaults that are the
paper's values come from :data:`liqdem.paper.TABLE1`.

The contact law is the simplified Hertz–Mindlin model of PFC3D 4.0 with an
elastic–perfectly-plastic rolling spring (see ``book/model.md``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .kernels.contact_law import (LEVER_ARM_READINGS, LEVER_ARMS, ROLLING_RADII,  # noqa: F401 (the named modes live there)
                                  ROLLING_RADIUS_READINGS)
from .paper import ROLLING_LEVER_ARM, ROLLING_RADIUS, TABLE1
from .paramspec import Declared, ParameterError, Spec, check, config_dict, param


def check_range(owner: str, name: str, value, lo=None, hi=None, lo_open=False, hi_open=False):
    """Refuse ``value`` outside [lo, hi] (bounds open where asked) or not finite.

    Returns the value as float so callers can store it.
    """
    return float(check(Spec(lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open), value, f"{owner}.{name}"))


def check_choice(owner: str, name: str, value, choices):
    """Refuse ``value`` not in ``choices``; returns it unchanged."""
    return check(Spec(choices=tuple(choices)), value, f"{owner}.{name}")


@dataclass(frozen=True)
class RollingResistance(Declared):
    """Elastic–perfectly-plastic rolling spring (``book/model.md``).

    M_r ← M_r − k_r·ω_r·Δt with k_r = J_n·k_s·R_r², capped at |M_r| ≤ s·L_r·F_n.
    """

    stiffness_coefficient: float = param(TABLE1.rolling_stiffness_coefficient, "1", ge=0.0,
                                         doc="J_n, dimensionless rolling stiffness coefficient.")
    coefficient: float = param(TABLE1.rolling_resistance_coefficient, "1", ge=0.0,
                               doc="μ_r, the maximum rolling resistance coefficient; its meaning depends on "
                                   "lever_arm.")
    lever_arm: str = param(ROLLING_LEVER_ARM, choices=LEVER_ARMS, doc="Reading of L_r (LEVER_ARM_READINGS).")
    length: float | None = param(None, "m", gt=0.0, optional=True,
                                 doc="L_r, required with lever_arm='length' and only then (μ_r is then "
                                     "ignored and must stay at its value).")
    radius: str = param(ROLLING_RADIUS, choices=ROLLING_RADII, doc="Radius convention R_r of k_r (ROLLING_RADII).")
    limit_scale: float = param(1.0, "1", gt=0.0, le=10.0, unrecorded_default=True,
                               doc="s, factor on the rolling limit of the reading: M_max = s·L_r·F_n, so the yield "
                                   "rotation θ_y = M_max/k_r scales with s and k_r does not change (1: the "
                                   "reading as it is; the continuous unknown of the paper-size study).")

    def __post_init__(self):
        super().__post_init__()
        o = "RollingResistance"
        if self.lever_arm == "length" and self.length is None:
            raise ParameterError(f"{o}.length is required (m, > 0) when lever_arm='length'")
        if self.lever_arm != "length" and self.length is not None:
            raise ParameterError(
                f"{o}.length is only used with lever_arm='length' (got lever_arm={self.lever_arm!r}); leave it None")


@dataclass(frozen=True)
class Material(Declared):
    """Grain material and contact law parameters (paper Table 1)."""

    shear_modulus: float = param(TABLE1.shear_modulus, "Pa", gt=0.0, doc="G, particle shear modulus.")
    poisson_ratio: float = param(TABLE1.poisson_ratio, "1", gt=-1.0, lt=0.5, doc="ν, Poisson ratio.")
    density: float = param(TABLE1.density, "kg m-3", gt=0.0, doc="ρ_s, particle density (quartz; not given in "
                                                                 "the paper).")
    friction: float = param(TABLE1.friction, "1", ge=0.0, doc="μ, inter-particle friction coefficient.")
    rolling: RollingResistance | None = param(factory=RollingResistance, kind=RollingResistance, optional=True,
                                              doc="Rolling resistance, or None for free rolling.")

    @property
    def effective_modulus(self) -> float:
        """E* = G/(1−ν) for two identical materials (Pa)."""
        return self.shear_modulus / (1.0 - self.poisson_ratio)


@dataclass(frozen=True)
class Integration(Declared):
    """Time integration, damping and neighbour-search settings."""

    local_damping: float = param(TABLE1.local_damping, "1", ge=0.0, lt=1.0,
                                 doc="α of PFC local damping on all six degrees of freedom.")
    dt_fraction: float = param(0.2, "1", gt=0.0, le=1.0,
                               doc="Δt as a fraction of the critical step 2/ω_max of the stiffest contact mode "
                                   "(0.3 and 0.4 were tried and not adopted: the book's performance chapter, "
                                   "time-step check).")
    dt: float | None = param(None, "s", gt=0.0, optional=True,
                             doc="Fixed time step; None computes it from the contact stiffness.")
    reference_overlap: float = param(0.01, "1", gt=0.0, le=0.5,
                                     doc="δ/r_min used as the softest stiffness for the automatic step: the step "
                                         "never exceeds the one of a contact at this overlap, so loose stages "
                                         "cannot take huge steps.")
    dt_update_interval: int = param(100, "steps", ge=1, integer=True,
                                    doc="Steps between automatic time-step updates.")
    density_scale: float = param(1.0, "1", ge=1.0,
                                 doc="Factor on all masses and inertias; 1 = no density scaling.")
    skin: float = param(0.1, "1", gt=0.0, le=2.0, doc="Verlet skin as a fraction of the mean radius.")
    overlap_limit: float = param(0.25, "1", gt=0.0, le=1.0,
                                 doc="δ/min(R_i,R_j) above which the run stops as a numerical blow-up.")


def to_dict(obj) -> dict:
    """Plain-dict form of a parameter dataclass (for JSON attributes; :func:`liqdem.paramspec.config_dict`)."""
    return config_dict(obj)


def material_from_dict(d: dict) -> Material:
    d = dict(d)
    rr = d.pop("rolling", None)
    return Material(rolling=None if rr is None else RollingResistance(**rr), **d)


def integration_from_dict(d: dict) -> Integration:
    return Integration(**d)
