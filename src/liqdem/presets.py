"""The paper's configuration (Table 1) and the three scales.

Everything the paper states is a default here; what it leaves open is a named choice
with its reason in the docstring (see also ``book/model.md``).
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

from .paper import ROLLING_LENGTH, ROLLING_LEVER_ARM, ROLLING_RADIUS, TABLE1, Table1  # noqa: F401 (re-exported)
from .params import LEVER_ARMS, Integration, Material, ParameterError, RollingResistance
from .protocols.preparation import PreparationConfig
from .protocols.undrained import CyclicConfig, MonotonicConfig

SCALES = {"paper": TABLE1.n_particles, "quick": 4000, "ci": 1000}
"""Number of particles per scale: ``paper`` as Table 1; ``quick`` a few thousand (minutes per test
on two cores); ``ci`` small enough for continuous integration.  Same physics at every scale."""

SAMPLES = ("UC1", "UC2", "UC3")
"""The paper's three samples, each prepared with its own μ_prep."""

TESTS = SAMPLES + ("UC1-cyclic",)

TARGET_VOID_RATIO = {"UC1": TABLE1.void_ratio_uc1, "UC2": TABLE1.void_ratio_uc2,
                     "UC3": TABLE1.void_ratio_uc3}
MU_PREP = {"UC1": TABLE1.mu_prep_uc1, "UC2": TABLE1.mu_prep_uc2, "UC3": TABLE1.mu_prep_uc3}
"""The paper's μ_prep (§2); ``case(..., mu_prep_source="paper")`` uses them with the default cloud."""

MU_PREP_SOURCES = ("calibrated", "paper")
DEFAULT_MU_PREP_SOURCE = "calibrated"
"""The μ_prep source of :func:`case` (and of the CLI) when none is given."""

DATA_DIR = Path(__file__).resolve().parent / "data"
"""Package data: the calibration records (``calibration_<scale>.json``)."""


def calibration_file(scale: str = "ci") -> Path:
    """The calibration record of ``scale``, written by :mod:`liqdem.calibration` and read here."""
    return DATA_DIR / f"calibration_{scale}.json"


def calibrated_mu_prep(record: dict) -> dict[str, dict[str, float]]:
    """μ_prep (1) per lever-arm reading and sample of a calibration record, for the samples that
    landed within the record's tolerance of the target void ratio (lever arms in :data:`LEVER_ARMS` order)."""
    arms = record["lever_arms"]
    return {arm: {s: r["mu_prep"] for s, r in arms[arm]["samples"].items() if r["within_tol"]}
            for arm in LEVER_ARMS if arm in arms}


CALIBRATION = json.loads(calibration_file("ci").read_text())
"""The calibration record of the ``ci`` scale (see :data:`MU_PREP_CALIBRATED`)."""

CLOUD_SOLID_FRACTION_CALIBRATED = CALIBRATION["initial_solid_fraction"]
"""Solid fraction of the initial cloud (1) used with :data:`MU_PREP_CALIBRATED` (the paper does not
give it; 0.30, from the calibration record).  With the default cloud (0.55) no μ_prep ≤ 0.32 gives
e above ≈ 0.753 at 100 kPa, so the paper's 0.783 and 0.792 are out of reach; a dilute cloud (0.30)
widens the range to e ≈ 0.69–0.87."""

MU_PREP_CALIBRATED = calibrated_mu_prep(CALIBRATION)
"""μ_prep (1) per lever-arm reading and sample that lands within ±0.005 of the paper's void ratio at
100 kPa, with the cloud at :data:`CLOUD_SOLID_FRACTION_CALIBRATED`, at the ``ci`` scale (N = 1000,
seed 1; the values are exact so the samples are reproduced bit for bit).  Read from
``src/liqdem/data/calibration_ci.json`` (:func:`calibration_file`), made by :mod:`liqdem.calibration`
with ``python -m liqdem.calibration --scale ci --lever-arms contact_radius`` and then
``python -m liqdem.calibration --scale ci --lever-arms radius,length`` (each reading starts its search
from the previous one's result).  At N = 1000 the void ratio scatters by about ±0.01 for μ_prep
changes of 0.01, so UC2 and UC3 (≈ 0.19–0.21) are not resolved from each other; UC1 is ≈ 0.14–0.17.
Only the preparation is calibrated; the shear parameters are Table 1's."""


def sample_of(test_id: str) -> str:
    """The sample a test runs on (UC1-cyclic uses the UC1 sample)."""
    return "UC1" if test_id == "UC1-cyclic" else test_id


def material(lever_arm: str = ROLLING_LEVER_ARM, rolling_coefficient: float | None = None) -> Material:
    """Table 1's material with the rolling limit read as ``lever_arm`` (μ_r replaced if given)."""
    rr = RollingResistance(lever_arm=lever_arm, length=ROLLING_LENGTH if lever_arm == "length" else None)
    if rolling_coefficient is not None:
        rr = rr.replace(coefficient=rolling_coefficient)
    return Material(rolling=rr)


def integration() -> Integration:
    """Table 1's damping, the default time step and neighbour search."""
    return Integration()


@dataclass(frozen=True)
class Case:
    """A fully resolved test: what to prepare and how to load it."""

    test_id: str
    scale: str
    seed: int
    material: Material
    integration: Integration
    preparation: PreparationConfig
    monotonic: MonotonicConfig | None
    cyclic: CyclicConfig | None

    @property
    def protocol(self) -> str:
        return "cyclic" if self.cyclic is not None else "monotonic"

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def case(test_id: str, scale: str = "quick", seed: int = 1, *, p0: float | None = None,
         q_amp: float | None = None, max_cycles: int | None = None, axial_strain_max: float | None = None,
         mu_prep: float | None = None, lever_arm: str = ROLLING_LEVER_ARM,
         n_particles: int | None = None, mu_prep_source: str = DEFAULT_MU_PREP_SOURCE,
         initial_solid_fraction: float | None = None, boundary: str = "periodic",
         wall_friction: float | None = None, cyclic_inertial_number: float | None = None,
         dt_fraction: float | None = None) -> Case:
    """The configuration of one test with the user's overrides (SI units: p0 and q_amp in Pa).

    ``mu_prep_source`` picks the preparation: ``"calibrated"`` – :data:`MU_PREP_CALIBRATED` for the
    lever arm with the cloud at :data:`CLOUD_SOLID_FRACTION_CALIBRATED`; ``"paper"`` – the paper's
    :data:`MU_PREP` with the default cloud (``PreparationConfig.initial_solid_fraction``).  An explicit
    ``mu_prep`` or ``initial_solid_fraction`` overrides either.  ``boundary`` ("periodic" or "walls")
    and ``wall_friction`` are those of :class:`~liqdem.protocols.preparation.PreparationConfig`;
    ``cyclic_inertial_number`` replaces UC1-cyclic's cap on the inertial number (for the rate check);
    ``dt_fraction`` the time step's fraction of the stable step (for the time-step convergence check).
    """
    if test_id not in TESTS:
        raise ParameterError(f"test {test_id!r} is not one of {', '.join(TESTS)}")
    if scale not in SCALES:
        raise ParameterError(f"scale {scale!r} is not one of {', '.join(SCALES)}")
    if int(seed) != seed or seed < 0:
        raise ParameterError(f"seed = {seed!r} must be an integer ≥ 0")
    if mu_prep_source not in MU_PREP_SOURCES:
        raise ParameterError(f"mu_prep_source = {mu_prep_source!r} is not one of {', '.join(MU_PREP_SOURCES)}")
    sid = sample_of(test_id)
    prep = PreparationConfig(n_particles=n_particles or SCALES[scale], mu_prep=MU_PREP[sid], servo_gain=50.0)
    if mu_prep_source == "calibrated" and mu_prep is None:
        table = MU_PREP_CALIBRATED.get(lever_arm, {})
        if table.get(sid) is None:
            raise ParameterError(f"no calibrated mu_prep for lever_arm={lever_arm!r}, sample {sid}; "
                                 "pass mu_prep=... or mu_prep_source='paper'")
        prep = prep.replace(mu_prep=table[sid], initial_solid_fraction=CLOUD_SOLID_FRACTION_CALIBRATED)
    elif mu_prep_source == "calibrated":
        prep = prep.replace(mu_prep=mu_prep, initial_solid_fraction=CLOUD_SOLID_FRACTION_CALIBRATED)
    elif mu_prep is not None:
        prep = prep.replace(mu_prep=mu_prep)
    if initial_solid_fraction is not None:
        prep = prep.replace(initial_solid_fraction=initial_solid_fraction)
    if boundary != prep.boundary:
        prep = prep.replace(boundary=boundary)
    if wall_friction is not None:
        if boundary != "walls":
            raise ParameterError("wall_friction applies to boundary='walls' only")
        prep = prep.replace(wall_friction=wall_friction)
    if p0 is not None:
        if not p0 > 0:
            raise ParameterError(f"p0 = {p0!r} Pa must be > 0")
        prep = prep.replace(p_high=p0, p_low=min(prep.p_low, p0))
    mono = cyc = None
    if test_id == "UC1-cyclic":
        cyc = CyclicConfig() if q_amp is None else CyclicConfig(q_amplitude=q_amp)
        if max_cycles is not None:
            cyc = cyc.replace(max_cycles=max_cycles)
        if cyclic_inertial_number is not None:
            cyc = cyc.replace(inertial_number=cyclic_inertial_number)
    else:
        if q_amp is not None or max_cycles is not None or cyclic_inertial_number is not None:
            raise ParameterError("q_amp, max_cycles and cyclic_inertial_number apply to UC1-cyclic only")
        mono = MonotonicConfig(p_liquefied=1e3 * prep.p_high / TABLE1.p0)  # 1 % of p'0: 1 kPa at 100 kPa
        if axial_strain_max is not None:
            mono = mono.replace(axial_strain_max=axial_strain_max)
    if test_id == "UC1-cyclic" and axial_strain_max is not None:
        raise ParameterError("axial_strain_max applies to the monotonic tests only")
    it = integration() if dt_fraction is None else integration().replace(dt_fraction=dt_fraction)
    return Case(test_id, scale, int(seed), material(lever_arm), it, prep, mono, cyc)
