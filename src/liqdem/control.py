"""Named, per-axis control of the periodic cell (strain, stress, volume, deviator).

Each of the three cell axes gets one :class:`AxisControl`; :class:`CellControl`
checks that the combination makes sense and packs it into the small arrays
the stepping kernel reads.  Conventions (geomechanics): compression positive
for strains, strain rates and stresses.  Strains are logarithmic,
ε_k = −ln(L_k/L_k0), so constant volume means ε_a + 2ε_r = 0 exactly.

Modes (rates are compressive strain rates ε̇_k in s-1):

* ``strain_rate(rate)`` – ε̇_k = rate.
* ``stress(target, gain, max_rate)`` – ε̇_k = clip(gain·(σ_target − σ_k)/σ_target, ±max_rate)
  (a proportional servo with a gain normalised by the target, physics.md §5).
* ``isochoric()`` – the isochoric axes share −Σ(other rates) equally, so det(h) stays constant.
* ``deviator(q_target, gain, max_rate, p_ref, ...)`` – ε̇_k = clip(gain·(q_target − q)/p_ref, ±max_rate) with
  q = σ_k − mean of the other two axes, optionally capped by an inertial number; used for
  stress-controlled cyclic loading.
* ``inertial(inertial_number, d50, density, min_rate, max_rate, sign)`` – ε̇_k = sign·clip(I·√(p'/ρ)/d50,
  min_rate, max_rate): a strain rate that keeps the inertial number I = ε̇ d50 √(ρ/p') constant and so
  slows down as p' drops.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numpy as np

from .params import ParameterError, check_range

MODE_STRAIN_RATE, MODE_STRESS, MODE_ISOCHORIC, MODE_DEVIATOR, MODE_INERTIAL = 0, 1, 2, 3, 4
MODE_NAMES = {"strain_rate": 0, "stress": 1, "isochoric": 2, "deviator": 3, "inertial": 4}
AXES = ("x", "y", "z")
# columns of the packed parameter array
_N_PAR = 6


@dataclass(frozen=True)
class AxisControl:
    """Control of one cell axis.  Build it with the class methods, not directly."""

    mode: str
    rate: float = 0.0
    target: float = 0.0
    gain: float = 0.0
    max_rate: float = 0.0
    min_rate: float = 0.0
    p_ref: float = 0.0
    inertial_number: float = 0.0
    d50: float = 0.0
    density: float = 0.0
    sign: float = 1.0

    @classmethod
    def strain_rate(cls, rate: float) -> "AxisControl":
        """Prescribed compressive strain rate ``rate`` (s-1; negative = extension)."""
        return cls("strain_rate", rate=check_range("AxisControl.strain_rate", "rate", rate))

    @classmethod
    def stress(cls, target: float, gain: float = 2.0, max_rate: float = 1.0) -> "AxisControl":
        """Servo to the compressive stress ``target`` (Pa, > 0) with ``gain`` (s-1) and ``max_rate`` (s-1)."""
        o = "AxisControl.stress"
        return cls("stress", target=check_range(o, "target", target, 0.0, lo_open=True),
                   gain=check_range(o, "gain", gain, 0.0, lo_open=True),
                   max_rate=check_range(o, "max_rate", max_rate, 0.0, lo_open=True))

    @classmethod
    def isochoric(cls) -> "AxisControl":
        """Strain this axis so that the cell volume stays constant."""
        return cls("isochoric")

    @classmethod
    def deviator(cls, q_target: float, gain: float, max_rate: float, p_ref: float,
                 inertial_number: float = 0.0, d50: float = 0.0, density: float = 0.0,
                 min_rate: float = 0.0) -> "AxisControl":
        """Servo the deviator q = σ_k − (σ_i+σ_j)/2 to ``q_target`` (Pa) with gain (s-1) normalised by ``p_ref`` (Pa).

        With ``inertial_number`` > 0 the rate is also capped at max(min_rate, I·√(p'/ρ)/d50) (s-1),
        so the loading stays quasi-static as p' falls (``d50`` m, ``density`` kg m-3).
        """
        o = "AxisControl.deviator"
        inum = check_range(o, "inertial_number", inertial_number, 0.0, 1.0)
        if inum > 0:
            check_range(o, "d50", d50, 0.0, lo_open=True)
            check_range(o, "density", density, 0.0, lo_open=True)
        return cls("deviator", target=check_range(o, "q_target", q_target),
                   gain=check_range(o, "gain", gain, 0.0, lo_open=True),
                   max_rate=check_range(o, "max_rate", max_rate, 0.0, lo_open=True),
                   p_ref=check_range(o, "p_ref", p_ref, 0.0, lo_open=True), inertial_number=inum,
                   d50=d50, density=density, min_rate=check_range(o, "min_rate", min_rate, 0.0))

    @classmethod
    def inertial(cls, inertial_number: float, d50: float, density: float, min_rate: float,
                 max_rate: float, sign: float = 1.0) -> "AxisControl":
        """Strain rate sign·clip(I·√(p'/ρ)/d50, min_rate, max_rate) (s-1): constant inertial number I."""
        o = "AxisControl.inertial"
        mn = check_range(o, "min_rate", min_rate, 0.0)
        return cls("inertial", inertial_number=check_range(o, "inertial_number", inertial_number, 0.0, 1.0, lo_open=True),
                   d50=check_range(o, "d50", d50, 0.0, lo_open=True),
                   density=check_range(o, "density", density, 0.0, lo_open=True),
                   min_rate=mn, max_rate=check_range(o, "max_rate", max_rate, mn, lo_open=True),
                   sign=1.0 if check_range(o, "sign", sign) >= 0 else -1.0)

    def pack(self) -> tuple[int, np.ndarray]:
        """(mode code, parameter row) as read by :func:`liqdem.kernels.stepper.axis_rates`."""
        par = np.zeros(_N_PAR)
        if self.mode == "strain_rate":
            par[0] = self.rate
        elif self.mode == "stress":
            par[:3] = self.target, self.gain, self.max_rate
        elif self.mode == "deviator":
            cap = self.inertial_number / (self.d50 * self.density ** 0.5) if self.inertial_number > 0 else 0.0
            par[:6] = self.target, self.gain, self.max_rate, self.p_ref, cap, self.min_rate
        elif self.mode == "inertial":
            par[:6] = (self.inertial_number * self.sign, self.d50, self.density, self.min_rate,
                       self.max_rate, 0.0)
        return MODE_NAMES[self.mode], par

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class CellControl:
    """Control of all three axes, e.g. undrained triaxial compression::

        CellControl(x=AxisControl.isochoric(), y=AxisControl.isochoric(),
                    z=AxisControl.strain_rate(0.5))
    """

    x: AxisControl = AxisControl("strain_rate")
    y: AxisControl = AxisControl("strain_rate")
    z: AxisControl = AxisControl("strain_rate")

    def __post_init__(self):
        axes = (self.x, self.y, self.z)
        for name, a in zip(AXES, axes):
            if not isinstance(a, AxisControl):
                raise ParameterError(f"CellControl.{name} must be an AxisControl, got {type(a).__name__}")
            if a.mode not in MODE_NAMES:
                raise ParameterError(f"CellControl.{name}.mode = {a.mode!r} is not one of {', '.join(MODE_NAMES)}")
        modes = [a.mode for a in axes]
        if modes.count("deviator") > 1:
            raise ParameterError("CellControl: at most one axis may be in 'deviator' mode")
        if modes.count("isochoric") == 3:
            raise ParameterError("CellControl: 'isochoric' needs at least one axis that is driven otherwise")
        if "deviator" in modes:
            others = [m for m in modes if m != "deviator"]
            if any(m not in ("isochoric", "stress") for m in others):
                raise ParameterError("CellControl: with a 'deviator' axis the other two must be 'isochoric' or 'stress'")

    @classmethod
    def isotropic_stress(cls, target: float, gain: float = 2.0, max_rate: float = 1.0) -> "CellControl":
        a = AxisControl.stress(target, gain, max_rate)
        return cls(a, a, a)

    @classmethod
    def undrained(cls, axial: AxisControl) -> "CellControl":
        """Constant volume with equal lateral strains; the axial (z) axis is driven by ``axial``."""
        iso = AxisControl.isochoric()
        return cls(iso, iso, axial)

    def pack(self) -> tuple[np.ndarray, np.ndarray]:
        """(modes int64[3], params float64[3, 6]) for the stepping kernel."""
        modes = np.zeros(3, dtype=np.int64)
        par = np.zeros((3, _N_PAR))
        for k, a in enumerate((self.x, self.y, self.z)):
            modes[k], par[k] = a.pack()
        return modes, par

    def to_dict(self) -> dict:
        return {name: a.to_dict() for name, a in zip(AXES, (self.x, self.y, self.z))}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_dict(cls, d: dict) -> "CellControl":
        return cls(**{k: AxisControl(**d[k]) for k in AXES})
