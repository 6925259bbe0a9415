"""Loading control of the periodic cell, whole: modes, parameter layout, control law, stops, switching.

Each of the three cell axes gets one :class:`AxisControl`; :class:`CellControl` checks that the
combination makes sense and packs it into the small arrays the stepping kernel reads, where
:func:`axis_rates` (the control law, compiled) turns the current stresses into strain rates.
:class:`SquareWaveDeviator` switches the target of stress-controlled cyclic loading.
Conventions (geomechanics): compression positive for strains, strain rates and stresses.
Strains are logarithmic, ε_k = −ln(L_k/L_k0), so constant volume means ε_a + 2ε_r = 0 exactly.
The formulas are in the book's model chapter, section *Periodic cell and its control*.

Modes (rates are compressive strain rates ε̇_k in s-1):

* ``strain_rate(rate)`` – ε̇_k = rate.
* ``stress(target, gain, max_rate)`` – ε̇_k = clip(gain·(σ_target − σ_k)/σ_target, ±max_rate)
  (a proportional servo with a gain normalised by the target).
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
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .params import ParameterError, check_range

AXES = ("x", "y", "z")

# ---------------------------------------------------------------- modes and their parameter layout
MODES = ("strain_rate", "stress", "isochoric", "deviator", "inertial", "servo")
"""Mode names; a mode's code in the packed arrays is its position here.  ``servo`` (PFC's wall
servo) exists for wall-bounded specimens only."""
MODE_STRAIN_RATE, MODE_STRESS, MODE_ISOCHORIC, MODE_DEVIATOR, MODE_INERTIAL, MODE_SERVO = range(len(MODES))
MODE_NAMES = {name: code for code, name in enumerate(MODES)}

LAYOUT = {
    "strain_rate": ("rate",),
    "stress": ("target", "gain", "max_rate"),
    "isochoric": (),
    "deviator": ("target", "gain", "max_rate", "p_ref", "rate_cap", "min_rate"),
    "inertial": ("signed_inertial_number", "d50", "density", "min_rate", "max_rate"),
    "servo": ("target", "gain", "max_rate"),
}
"""Columns of a mode's row in the packed parameter array (``rate_cap`` = I/(d50·√ρ), 0 = no cap;
``signed_inertial_number`` = sign·I)."""
N_PAR = 6
# the columns as the compiled law reads them (one source: LAYOUT)
C_RATE = LAYOUT["strain_rate"].index("rate")
C_TARGET, C_GAIN, C_MAX_RATE = (LAYOUT["stress"].index(k) for k in ("target", "gain", "max_rate"))
D_TARGET, D_GAIN, D_MAX_RATE, D_P_REF, D_RATE_CAP, D_MIN_RATE = (
    LAYOUT["deviator"].index(k) for k in ("target", "gain", "max_rate", "p_ref", "rate_cap", "min_rate"))
I_SIGNED, I_D50, I_DENSITY, I_MIN_RATE, I_MAX_RATE = (
    LAYOUT["inertial"].index(k) for k in ("signed_inertial_number", "d50", "density", "min_rate", "max_rate"))
S_TARGET, S_RELAX, S_MAX_RATE = (LAYOUT["servo"].index(k) for k in ("target", "gain", "max_rate"))

# ---------------------------------------------------------------- stop conditions of a run call
STOP_KINDS = {None: 0, "q_above": 1, "q_below": 2, "axial_strain_above": 3, "axial_strain_below": 4,
              "p_below": 5}
"""Stop kinds of :meth:`liqdem.simulation.Simulation.run` and their codes: q ≥ value, q ≤ value (Pa),
compressive log axial strain ε_a ≥ value, ≤ value (1), p' ≤ value (Pa)."""
STOP_NONE, STOP_Q_ABOVE, STOP_Q_BELOW, STOP_EA_ABOVE, STOP_EA_BELOW, STOP_P_BELOW = range(6)


# ---------------------------------------------------------------- the control law (compiled)
@njit(cache=True)
def axis_rates(modes, par, sig, rates):
    """Compressive strain rates (s-1) of the three axes from their controllers; returns p' (Pa).

    ``modes`` (3,) int64 and ``par`` (3, N_PAR) as packed by :meth:`CellControl.pack`;
    ``sig`` (3,) the current compressive normal stresses (Pa); writes ``rates`` (3,).
    """
    p = (sig[0] + sig[1] + sig[2]) / 3.0
    driven = 0.0
    n_iso = 0
    for k in range(3):
        m = modes[k]
        if m == MODE_STRAIN_RATE:
            rates[k] = par[k, C_RATE]
        elif m == MODE_STRESS:
            target = par[k, C_TARGET]
            x = par[k, C_GAIN] * (target - sig[k]) / target
            rates[k] = min(par[k, C_MAX_RATE], max(-par[k, C_MAX_RATE], x))
        elif m == MODE_DEVIATOR:
            q = sig[k] - 0.5 * (sig[(k + 1) % 3] + sig[(k + 2) % 3])
            x = par[k, D_GAIN] * (par[k, D_TARGET] - q) / par[k, D_P_REF]
            lim = par[k, D_MAX_RATE]
            if par[k, D_RATE_CAP] > 0.0:  # inertial-number cap c·√p', not below min_rate
                lim = min(lim, max(par[k, D_MIN_RATE], par[k, D_RATE_CAP] * math.sqrt(max(p, 0.0))))
            rates[k] = min(lim, max(-lim, x))
        elif m == MODE_INERTIAL:
            inum = abs(par[k, I_SIGNED])
            x = inum * math.sqrt(max(p, 0.0) / par[k, I_DENSITY]) / par[k, I_D50]
            x = min(par[k, I_MAX_RATE], max(par[k, I_MIN_RATE], x))
            rates[k] = x if par[k, I_SIGNED] >= 0.0 else -x
        elif m == MODE_SERVO:  # walls only: wall_update moves these walls, not through a strain rate
            rates[k] = 0.0
        else:  # isochoric: filled in below
            rates[k] = 0.0
            n_iso += 1
        if m != MODE_ISOCHORIC:
            driven += rates[k]
    if n_iso > 0:
        share = -driven / n_iso
        for k in range(3):
            if modes[k] == MODE_ISOCHORIC:
                rates[k] = share
    return p


@njit(cache=True)
def stop_reached(kind, value, q, p, axial_strain):
    """Whether the stop condition ``kind`` (a code of :data:`STOP_KINDS`) with ``value`` holds."""
    if kind == STOP_Q_ABOVE:
        return q >= value
    if kind == STOP_Q_BELOW:
        return q <= value
    if kind == STOP_EA_ABOVE:
        return axial_strain >= value
    if kind == STOP_EA_BELOW:
        return axial_strain <= value
    if kind == STOP_P_BELOW:
        return p <= value
    return False


@njit(cache=True)
def wall_update(modes, par, sums, pos, vel, dt, sig, rates):
    """The control law of a wall-bounded specimen: move the six walls for one step; returns (p', q) (Pa).

    Wall stresses σ_w = F_w/A_k (F_w the sum of the normal forces on wall w from ``sums``, see
    :mod:`liqdem.kernels.walls`; A_k the area of a wall normal to axis k), axis stresses σ_k = the mean
    of its two walls (written to ``sig``).  Axes in a rate mode get ε̇_k from :func:`axis_rates` and
    their walls move symmetrically: L_k ← L_k·exp(−ε̇_k·Δt) about the pair's centre (so ``isochoric``
    keeps L_xL_yL_z constant to round-off).  Axes in ``servo`` mode move each wall as PFC's servo:
    inward speed u = α·(σ_target·A_k − F_w)/(Σk_n,w·Δt) (α = ``gain``, Σk_n,w the wall's contact
    stiffness), clipped at max_rate·L_k/2, and the full speed when the wall touches nothing.
    ``pos``, ``vel`` (6,) updated in place (vel: inward speed, m s-1); ``rates`` (3,) receives ε̇_k.
    """
    lx, ly, lz = pos[1] - pos[0], pos[3] - pos[2], pos[5] - pos[4]
    sig[0] = 0.5 * (sums[0] + sums[1]) / (ly * lz)
    sig[1] = 0.5 * (sums[2] + sums[3]) / (lz * lx)
    sig[2] = 0.5 * (sums[4] + sums[5]) / (lx * ly)
    p = axis_rates(modes, par, sig, rates)
    for k in range(3):
        lo = 2 * k
        hi = lo + 1
        length = lx if k == 0 else (ly if k == 1 else lz)
        area = ly * lz if k == 0 else (lz * lx if k == 1 else lx * ly)
        if modes[k] == MODE_SERVO:
            vmax = par[k, S_MAX_RATE] * 0.5 * length
            for wi in (lo, hi):
                kn = sums[6 + wi]
                u = vmax
                if kn > 0.0:
                    u = par[k, S_RELAX] * (par[k, S_TARGET] * area - sums[wi]) / (kn * dt)
                    u = min(vmax, max(-vmax, u))
                vel[wi] = u
            pos[lo] += vel[lo] * dt
            pos[hi] -= vel[hi] * dt
        else:
            centre = 0.5 * (pos[lo] + pos[hi])
            half = 0.5 * length * math.exp(-rates[k] * dt)
            new_lo = centre - half
            vel[lo] = (new_lo - pos[lo]) / dt
            vel[hi] = vel[lo]
            pos[lo] = new_lo
            pos[hi] = centre + half
    q = sig[2] - 0.5 * (sig[0] + sig[1])
    return p, q


# ---------------------------------------------------------------- one axis
@dataclass(frozen=True)
class AxisControl:
    """Control of one cell axis.  Build it with the class methods (or :meth:`from_dict`), not directly."""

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
    def servo(cls, target: float, gain: float = 0.5, max_rate: float = 1.0) -> "AxisControl":
        """PFC's wall servo (wall-bounded specimens only) to the compressive stress ``target`` (Pa, > 0):
        each wall of the pair moves so that, at the present contact stiffness, it would close a fraction
        ``gain`` (1, in (0, 1]) of its force error in one step, at most ``max_rate``·L/2 (s-1)."""
        o = "AxisControl.servo"
        return cls("servo", target=check_range(o, "target", target, 0.0, lo_open=True),
                   gain=check_range(o, "gain", gain, 0.0, 1.0, lo_open=True),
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

    # factory argument → field, per mode: what from_dict passes through the validating factory
    _ARGS = {
        "strain_rate": {"rate": "rate"},
        "stress": {"target": "target", "gain": "gain", "max_rate": "max_rate"},
        "isochoric": {},
        "servo": {"target": "target", "gain": "gain", "max_rate": "max_rate"},
        "deviator": {"q_target": "target", "gain": "gain", "max_rate": "max_rate", "p_ref": "p_ref",
                     "inertial_number": "inertial_number", "d50": "d50", "density": "density",
                     "min_rate": "min_rate"},
        "inertial": {"inertial_number": "inertial_number", "d50": "d50", "density": "density",
                     "min_rate": "min_rate", "max_rate": "max_rate", "sign": "sign"},
    }

    @classmethod
    def from_dict(cls, d: dict) -> "AxisControl":
        """Rebuild from :meth:`to_dict` through the validating factory of its mode.

        Refuses unknown fields, and fields the mode does not use unless they hold their default.
        """
        mode = d.get("mode")
        if mode not in MODE_NAMES:
            raise ParameterError(f"AxisControl.mode = {mode!r} is not one of {', '.join(MODES)}")
        fields = {f.name: f.default for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - set(fields))
        if unknown:
            raise ParameterError(f"AxisControl: unknown field(s) {', '.join(unknown)}")
        used = set(cls._ARGS[mode].values()) | {"mode"}
        for name, value in d.items():
            if name not in used and value != fields[name]:
                raise ParameterError(f"AxisControl.{name} = {value!r} is not used by mode {mode!r}")
        return getattr(cls, mode)(**{arg: d[field] for arg, field in cls._ARGS[mode].items() if field in d})

    def pack(self) -> tuple[int, np.ndarray]:
        """(mode code, parameter row laid out as :data:`LAYOUT`) as read by :func:`axis_rates`."""
        values = {"rate": self.rate, "target": self.target, "gain": self.gain, "max_rate": self.max_rate,
                  "p_ref": self.p_ref, "min_rate": self.min_rate, "d50": self.d50, "density": self.density,
                  "rate_cap": (self.inertial_number / (self.d50 * self.density ** 0.5)
                               if self.inertial_number > 0 else 0.0),
                  "signed_inertial_number": self.inertial_number * self.sign}
        par = np.zeros(N_PAR)
        for c, name in enumerate(LAYOUT[self.mode]):
            par[c] = values[name]
        return MODE_NAMES[self.mode], par

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


# ---------------------------------------------------------------- the cell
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
                raise ParameterError(f"CellControl.{name}.mode = {a.mode!r} is not one of {', '.join(MODES)}")
        modes = [a.mode for a in axes]
        if modes.count("deviator") > 1:
            raise ParameterError("CellControl: at most one axis may be in 'deviator' mode")
        if modes.count("isochoric") == 3:
            raise ParameterError("CellControl: 'isochoric' needs at least one axis that is driven otherwise")
        if "deviator" in modes:
            others = [m for m in modes if m != "deviator"]
            if any(m not in ("isochoric", "stress", "servo") for m in others):
                raise ParameterError("CellControl: with a 'deviator' axis the other two must be 'isochoric' or 'stress'")
        if "servo" in modes and not self.for_walls:
            raise ParameterError("CellControl: mode 'servo' (PFC's wall servo) needs a wall-bounded specimen; "
                                 "a periodic cell uses 'stress'")

    for_walls = False
    """True for :class:`WallControl` (the boundary kind whose walls this controls)."""

    @classmethod
    def isotropic_servo(cls, target: float, gain: float = 0.5, max_rate: float = 1.0) -> "CellControl":
        a = AxisControl.servo(target, gain, max_rate)
        return cls(a, a, a)

    @classmethod
    def fixed(cls) -> "CellControl":
        """A cell that does not deform."""
        a = AxisControl.strain_rate(0.0)
        return cls(a, a, a)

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
        """(modes int64[3], params float64[3, N_PAR]) for the stepping kernel."""
        modes = np.zeros(3, dtype=np.int64)
        par = np.zeros((3, N_PAR))
        for k, a in enumerate((self.x, self.y, self.z)):
            modes[k], par[k] = a.pack()
        return modes, par

    def to_dict(self) -> dict:
        return {name: a.to_dict() for name, a in zip(AXES, (self.x, self.y, self.z))}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_dict(cls, d: dict) -> "CellControl":
        """Rebuild from :meth:`to_dict`, every axis through its validating factory."""
        missing = [k for k in AXES if k not in d]
        if missing:
            raise ParameterError(f"CellControl: axis {', '.join(missing)} missing")
        return cls(**{k: AxisControl.from_dict(d[k]) for k in AXES})


class WallControl(CellControl):
    """Control of the three wall pairs of a wall-bounded specimen: the modes of :class:`CellControl`
    act on the box's edge lengths (the walls of a pair move symmetrically), plus ``servo`` (PFC's
    servo, each wall on its own).  The law is :func:`wall_update`."""

    for_walls = True


# ---------------------------------------------------------------- target switching of cyclic loading
@dataclass(frozen=True)
class SquareWaveDeviator:
    """Stress-controlled cyclic loading at constant volume: the axial deviator servo aims at
    sign·(1 + overshoot)·q_amplitude and the target switches sign when ±q_amplitude is reached.

    ``sign`` = +1 is the compression half of a cycle, −1 the extension half.  Units: Pa, s-1, m,
    kg m-3; the rate cap is I·√(p'/ρ)/d50 before initial liquefaction and max(min_rate, I·√(p'/ρ)/d50)
    after it (see :meth:`AxisControl.deviator` and :meth:`control`).
    """

    q_amplitude: float
    overshoot: float
    gain: float
    max_rate: float
    p_ref: float
    inertial_number: float
    d50: float
    density: float
    min_rate: float
    walls: bool = False
    """Control the walls of a wall-bounded specimen (:class:`WallControl`) instead of the periodic cell."""

    def control(self, sign: int, floor: bool = False) -> CellControl:
        """The cell (or wall) control of the half cycle ``sign``; the rate floor ``min_rate`` only
        with ``floor`` (after initial liquefaction: before it the inertial-number cap alone holds)."""
        return (WallControl if self.walls else CellControl).undrained(AxisControl.deviator(
            sign * self.q_amplitude * (1.0 + self.overshoot), self.gain, self.max_rate, self.p_ref,
            self.inertial_number, self.d50, self.density, self.min_rate if floor else 0.0))

    def stop(self, sign: int) -> tuple[str, float]:
        """The stop condition that ends the half cycle ``sign`` (its amplitude reached)."""
        return ("q_above", self.q_amplitude) if sign > 0 else ("q_below", -self.q_amplitude)
