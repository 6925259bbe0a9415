"""The paper's configuration (Table 1) and the three scales.

Everything the paper states is a default here; what it leaves open is a named choice
with its reason in the docstring (see also ``book/model.md``).
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

from . import knobs
from .knobs import MU_PREP_SOURCES, SCALES  # noqa: F401 (the choices of two knobs, re-exported)
from .paper import (ROLLING_LENGTH, ROLLING_LEVER_ARM, ROLLING_RADIUS, SAMPLES, TABLE1, TESTS,  # noqa: F401
                    Table1)
from .params import LEVER_ARMS, Integration, Material, ParameterError, RollingResistance  # noqa: F401
from .paramspec import config_dict, default
from .protocols.preparation import PreparationConfig
from .protocols.undrained import CyclicConfig, MonotonicConfig

TARGET_VOID_RATIO = {"UC1": TABLE1.void_ratio_uc1, "UC2": TABLE1.void_ratio_uc2,
                     "UC3": TABLE1.void_ratio_uc3}
MU_PREP = {"UC1": TABLE1.mu_prep_uc1, "UC2": TABLE1.mu_prep_uc2, "UC3": TABLE1.mu_prep_uc3}
"""The paper's μ_prep (§2); ``case(..., mu_prep_source="paper")`` uses them with the default cloud."""

STUDY_DT_FRACTION = 0.2
"""Time-step factor (``Integration.dt_fraction``) of the committed campaign files in
``book/data/beyond/`` and of their calibration records; today it equals the default.  Every campaign
spec of ``book/campaigns/`` pins it in its overrides (the time-step checks grid it instead),
:mod:`liqdem.studies.preparation_checks` passes it, and ``make beyond`` runs its paper-scale data with it, so
that a change of the default cannot silently change what the committed files reproduce."""

DEFAULT_MU_PREP_SOURCE = "calibrated"
"""The μ_prep source of :func:`case` (and of the CLI) when none is given."""

DEFAULT_BOUNDARY = "walls"
"""Specimen boundary of :func:`case` (and of the CLI) when none is given: the row of the model-form
study closest to the paper's void ratios (``book/model.md``, *The model-form study*), six frictionless
servo-controlled walls as PFC builds its sample container."""

STUDY_CLOUD = default(PreparationConfig, "initial_solid_fraction")
"""Solid fraction (1) of the initial cloud in the model-form study and its calibration: the default of
``PreparationConfig.initial_solid_fraction`` (0.45; the paper does not give it)."""

DATA_DIR = Path(__file__).resolve().parent / "data"
"""Package data: the calibration records (``calibration_<scale>_<boundary>_<lever_arm>.json``)."""


def calibration_file(boundary: str, lever_arm: str, scale: str = "quick") -> Path:
    """The record :mod:`liqdem.studies.seed_calibration` writes for a study row, and this module reads."""
    return DATA_DIR / f"calibration_{scale}_{boundary}_{lever_arm}.json"


def load_calibrations(directory: Path | None = None) -> dict[tuple[str, str], dict]:
    """Every calibration record in ``directory`` (default :data:`DATA_DIR`), by (boundary, lever arm)."""
    out = {}
    for f in sorted(Path(directory or DATA_DIR).glob("calibration_*_*_*.json")):
        rec = json.loads(f.read_text())
        out[(rec["row"]["boundary"], rec["row"]["lever_arm"])] = rec
    return out


def calibrated_mu_prep(record: dict) -> dict[str, float]:
    """μ_prep (1) per sample of a calibration record, for the samples whose seed-mean void ratio
    landed within the record's tolerance of its target."""
    return {s: r["mu_prep"] for s, r in record["samples"].items() if r["within_tol"]}


CALIBRATIONS = load_calibrations()
"""The calibration records of the package, by (boundary, lever arm): μ_prep per sample, calibrated on
a seed ensemble at quick scale with the study's cloud (:data:`STUDY_CLOUD`), by
``python -m liqdem.studies.seed_calibration`` (its ``command`` field).  The values are exact floats, so the
calibrated samples are reproduced bit for bit; they are used at every scale.  Only the preparation
is calibrated; the shear parameters are Table 1's."""


def sample_of(test_id: str) -> str:
    """The sample a test runs on (UC1-cyclic uses the UC1 sample)."""
    return "UC1" if test_id == "UC1-cyclic" else test_id


def material(lever_arm: str = ROLLING_LEVER_ARM, rolling_coefficient: float | None = None,
             rolling_radius: str = ROLLING_RADIUS, rolling_limit_scale: float = 1.0) -> Material:
    """Table 1's material with the rolling limit read as ``lever_arm`` (μ_r replaced if given) and scaled by
    ``rolling_limit_scale`` (s), and the rolling stiffness k_r = J_n·k_s·R_r² with the radius convention
    ``rolling_radius``."""
    rr = RollingResistance(lever_arm=lever_arm, length=ROLLING_LENGTH if lever_arm == "length" else None,
                           radius=rolling_radius, limit_scale=rolling_limit_scale)
    if rolling_coefficient is not None:
        rr = rr.replace(coefficient=rolling_coefficient)
    return Material(rolling=rr)


def cyclic_amplitude(p0: float, q_amp: float | None = None, csr: float | None = None) -> float:
    """The cyclic deviator amplitude (Pa) at p'0 = ``p0`` (Pa): ``q_amp`` if given, else 2·``csr``·p'0, else the
    paper's CSR at this p'0 (Table 1's 60 kPa scaled by p'0 / 100 kPa: 60 kPa exactly at the paper's p'0)."""
    if q_amp is not None:
        return q_amp
    if csr is not None:
        return 2.0 * csr * p0
    return TABLE1.q_amplitude * (p0 / TABLE1.p0)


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
        return config_dict(self)


def case(test_id: str, scale: str = "quick", seed: int = 1, *, p0: float | None = None,
         q_amp: float | None = None, max_cycles: int | None = None, axial_strain_max: float | None = None,
         mu_prep: float | None = None, lever_arm: str = ROLLING_LEVER_ARM,
         n_particles: int | None = None, mu_prep_source: str = DEFAULT_MU_PREP_SOURCE,
         initial_solid_fraction: float | None = None, boundary: str = DEFAULT_BOUNDARY,
         wall_friction: float | None = None, cyclic_inertial_number: float | None = None,
         dt_fraction: float | None = None, rolling_radius: str = ROLLING_RADIUS,
         rearrangement: str | None = None, rest_speed_ratio: float | None = None,
         monotonic_inertial_number: float | None = None,
         preparation_inertial_number: float | None = None, stage_timing: str | None = None,
         rolling_limit_scale: float | None = None, csr: float | None = None) -> Case:
    """The configuration of one test with the user's overrides (SI units: p0 and q_amp in Pa).

    ``mu_prep_source`` picks the preparation: ``"calibrated"`` – the μ_prep of the calibration record
    of (``boundary``, ``lever_arm``) (:data:`CALIBRATIONS`) with its cloud; ``"paper"`` – the paper's
    :data:`MU_PREP` with the default cloud (``PreparationConfig.initial_solid_fraction``, the study's).
    An explicit ``mu_prep`` or ``initial_solid_fraction`` overrides either.  ``boundary`` ("periodic"
    or "walls", default :data:`DEFAULT_BOUNDARY`) and ``wall_friction`` are those of
    :class:`~liqdem.protocols.preparation.PreparationConfig`;
    ``cyclic_inertial_number`` replaces UC1-cyclic's cap on the inertial number (for the rate check);
    ``dt_fraction`` the time step's fraction of the stable step (for the time-step convergence check);
    ``rolling_radius`` the radius convention of the rolling stiffness (:data:`~liqdem.params.ROLLING_RADII`);
    ``q_amp`` (Pa) or ``csr`` (CSR = q_amp/(2 p'0)) the cyclic amplitude, by default the paper's CSR 0.3 at any
    p'0 (:func:`cyclic_amplitude`);
    ``rolling_limit_scale`` the factor s on the rolling limit of the reading (M_max = s·L_r·F_n);
    ``stage_timing`` how the preparation's step counts are read (physical time by default, or literal steps);
    ``rearrangement`` and ``rest_speed_ratio`` how the friction-free rearrangement ends
    (:class:`~liqdem.protocols.preparation.PreparationConfig`); ``monotonic_inertial_number`` the
    inertial number of a monotonic test's strain rate and ``preparation_inertial_number`` that of the
    compressions (for their rate checks; below half the protocol's, the stage limit ``max_stage_steps``
    grows as 1/I: 400 000 steps were too few for a walled quick sample at I/4, which at I/2 used 246 000).  Every argument is checked
    against its knob's range (:mod:`liqdem.knobs`: the same ranges as on the command line and in a
    campaign spec); −0.0 counts as 0.0.
    """
    given = {k: v for k, v in locals().items() if v is not None}
    checked = {k: knobs.check(k, v) for k, v in given.items()}
    mu_prep, wall_friction = checked.get("mu_prep"), checked.get("wall_friction")
    sid = sample_of(test_id)
    prep = PreparationConfig(n_particles=n_particles or SCALES[scale], mu_prep=MU_PREP[sid], servo_gain=50.0)
    if mu_prep_source == "calibrated":
        if rolling_limit_scale not in (None, 1.0) and mu_prep is None:
            raise ParameterError(f"no calibrated mu_prep for rolling_limit_scale={rolling_limit_scale!r} (the "
                                 "calibration records are for the reading as it is, 1); pass mu_prep=... or "
                                 "mu_prep_source='paper'")
        if rolling_radius != ROLLING_RADIUS and mu_prep is None:
            raise ParameterError(f"no calibrated mu_prep for rolling_radius={rolling_radius!r} (the calibration "
                                 f"records are for {ROLLING_RADIUS!r}); pass mu_prep=... or mu_prep_source='paper'")
        rec = CALIBRATIONS.get((boundary, lever_arm))
        table = calibrated_mu_prep(rec) if rec is not None else {}
        if mu_prep is None and sid not in table:
            rows = ", ".join(f"{b}/{a}" for b, a in CALIBRATIONS) or "none"
            raise ParameterError(f"no calibrated mu_prep for boundary={boundary!r}, lever_arm={lever_arm!r}, "
                                 f"sample {sid} (calibrated rows: {rows}); pass mu_prep=... or "
                                 "mu_prep_source='paper'")
        prep = prep.replace(mu_prep=table[sid] if mu_prep is None else mu_prep)
        if rec is not None:
            prep = prep.replace(initial_solid_fraction=rec["row"]["initial_solid_fraction"])
    elif mu_prep is not None:
        prep = prep.replace(mu_prep=mu_prep)
    if initial_solid_fraction is not None:
        prep = prep.replace(initial_solid_fraction=initial_solid_fraction)
    if boundary != prep.boundary:
        prep = prep.replace(boundary=boundary)
    if rearrangement is not None:
        prep = prep.replace(rearrangement=rearrangement)
    if stage_timing is not None:
        prep = prep.replace(stage_timing=stage_timing)
    if rest_speed_ratio is not None:
        if prep.rearrangement != "rest":
            raise ParameterError("rest_speed_ratio applies to rearrangement='rest' only")
        prep = prep.replace(rest_speed_ratio=rest_speed_ratio)
    if preparation_inertial_number is not None:
        prep = prep.replace(inertial_number=preparation_inertial_number)
        slow = 0.5 * PreparationConfig().inertial_number / preparation_inertial_number
        if slow > 1.0:
            prep = prep.replace(max_stage_steps=int(round(prep.max_stage_steps * slow)))
    if wall_friction is not None:
        if boundary != "walls":
            raise ParameterError("wall_friction applies to boundary='walls' only")
        prep = prep.replace(wall_friction=wall_friction)
    if p0 is not None:
        prep = prep.replace(p_high=p0, p_low=min(prep.p_low, p0))
    mono = cyc = None
    if q_amp is not None and csr is not None:
        raise ParameterError(f"q_amp = {q_amp / 1e3:g} kPa and csr = {csr:g}: give one of them (CSR = q_amp / (2 p'0))")
    if test_id == "UC1-cyclic":
        cyc = CyclicConfig(q_amplitude=cyclic_amplitude(prep.p_high, q_amp, csr))
        if max_cycles is not None:
            cyc = cyc.replace(max_cycles=max_cycles)
        if cyclic_inertial_number is not None:
            cyc = cyc.replace(inertial_number=cyclic_inertial_number)
    else:
        if q_amp is not None or csr is not None or max_cycles is not None or cyclic_inertial_number is not None:
            raise ParameterError("q_amp, csr, max_cycles and cyclic_inertial_number apply to UC1-cyclic only")
        mono = MonotonicConfig(p_liquefied=1e3 * prep.p_high / TABLE1.p0)  # 1 % of p'0: 1 kPa at 100 kPa
        if monotonic_inertial_number is not None:
            mono = mono.replace(inertial_number=monotonic_inertial_number)
        if axial_strain_max is not None:
            mono = mono.replace(axial_strain_max=axial_strain_max)
    if test_id == "UC1-cyclic" and (axial_strain_max is not None or monotonic_inertial_number is not None):
        raise ParameterError("axial_strain_max and monotonic_inertial_number apply to the monotonic tests only")
    it = integration() if dt_fraction is None else integration().replace(dt_fraction=dt_fraction)
    mat = material(lever_arm, rolling_radius=rolling_radius,
                   rolling_limit_scale=1.0 if rolling_limit_scale is None else rolling_limit_scale)
    return Case(test_id, scale, int(seed), mat, it, prep, mono, cyc)
