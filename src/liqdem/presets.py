"""The paper's configuration (Table 1) and the three scales.

Everything the paper states is a default here; what it leaves open is a named choice
with its reason in the docstring (see also ``book/model.md``).
"""

from __future__ import annotations

import dataclasses
import functools
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from . import knobs
from .knobs import CALIBRATION, MU_PREP_SOURCES, PAPER, PRESET, SCALES, USER  # noqa: F401 (re-exported)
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

STUDY_DT_FRACTION = default(Integration, "dt_fraction")
"""Time-step factor (``Integration.dt_fraction``) of the committed campaign files in ``book/data/beyond/`` and of
their calibration records: the default, one value (its declaration in :mod:`liqdem.params`).  A campaign spec
names it only where it grids the step or pins it on purpose; a test holds the default against the step the
committed files record, so that a change of the default cannot silently change what they reproduce."""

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
    """A fully resolved test: what to prepare and how to load it.

    Built by :func:`resolve` (through :func:`case`, the command line or a campaign) it holds ``sources``, where
    each knob's value came from (:data:`~liqdem.knobs.PAPER`, ``preset``, ``calibration`` or ``user``, the
    last two with the file or the name the user gave it under, e.g. ``user (--mu-prep)``); the ranges were
    checked where the values were read.  A case is checked once, when it is made: the rules across fields
    (:func:`check_rules`) always, and a case built by hand (no ``sources``) its seed, p'0 and μ_prep by their
    knobs' ranges too.  ``sources`` is no part of the configuration (:meth:`to_dict`, equality)."""

    test_id: str
    scale: str
    seed: int
    material: Material
    integration: Integration
    preparation: PreparationConfig
    monotonic: MonotonicConfig | None
    cyclic: CyclicConfig | None
    sources: Mapping[str, str] = dataclasses.field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if not self.sources:               # built by hand: nothing has checked its values yet
            knobs.check("seed", self.seed)
            knobs.check("p0", self.preparation.p_high)
            knobs.check("mu_prep", self.preparation.mu_prep)
        check_rules(self)

    @property
    def protocol(self) -> str:
        return "cyclic" if self.cyclic is not None else "monotonic"

    def label(self, name: str) -> str:
        """The name the user gave knob ``name`` under (``--q-amp``, ``campaign spec: grid.q_amp_kpa``), else
        ``name``."""
        src = self.sources.get(name, "")
        return src[len(USER) + 2:-1] if src.startswith(USER + " (") else name

    def to_dict(self) -> dict:
        """The configuration (every field but ``sources``), as files store it and keys hash it."""
        return {f.name: config_dict(getattr(self, f.name)) for f in dataclasses.fields(self) if f.name != "sources"}

    @functools.cached_property
    def config(self) -> str:
        """The configuration as the files store it (their ``config`` attribute): :meth:`to_dict` as JSON text,
        keys sorted, made once."""
        return json.dumps(self.to_dict(), sort_keys=True)


def check_rules(c: Case) -> Case:
    """The rules across the fields of a case, stated once (:class:`Case` applies them when it is made): μ_prep
    at most the test's friction μ_final, a cyclic amplitude at most 10 p'0 (CSR ≤ 5)."""
    prep = c.preparation
    if prep.mu_prep > prep.mu_final:
        raise ParameterError(f"{c.label('mu_prep')} = {prep.mu_prep!r} is above mu_final = {prep.mu_final:g}: "
                             "the method lowers the friction below the test's to make the sample denser")
    top = knobs.Q_AMP_MAX_OVER_P0 * prep.p_high
    if c.cyclic is not None and c.cyclic.q_amplitude > top:
        raise ParameterError(f"{c.label('q_amp')} = {c.cyclic.q_amplitude / 1e3:g} kPa is above "
                             f"{knobs.Q_AMP_MAX_OVER_P0:g} p'0 = {top / 1e3:g} kPa "
                             f"(CSR <= {knobs.Q_AMP_MAX_OVER_P0 / 2:g}): no sample carries it")
    return c


def case(test_id: str, scale: str | None = None, seed: int | None = None, *, p0: float | None = None,
         q_amp: float | None = None, max_cycles: int | None = None, axial_strain_max: float | None = None,
         mu_prep: float | None = None, lever_arm: str | None = None,
         n_particles: int | None = None, mu_prep_source: str | None = None,
         initial_solid_fraction: float | None = None, boundary: str | None = None,
         wall_friction: float | None = None, cyclic_inertial_number: float | None = None,
         dt_fraction: float | None = None, rolling_radius: str | None = None,
         rearrangement: str | None = None, rest_speed_ratio: float | None = None,
         monotonic_inertial_number: float | None = None,
         preparation_inertial_number: float | None = None, stage_timing: str | None = None,
         rolling_limit_scale: float | None = None, csr: float | None = None) -> Case:
    """The configuration of one test with the user's overrides (SI units: p0 and q_amp in Pa).

    ``mu_prep_source`` picks the preparation: ``"calibrated"`` (the default, :data:`DEFAULT_MU_PREP_SOURCE`) –
    the μ_prep of the calibration record of (``boundary``, ``lever_arm``) (:data:`CALIBRATIONS`) with its
    cloud; ``"paper"`` – the paper's :data:`MU_PREP` with the default cloud
    (``PreparationConfig.initial_solid_fraction``, the study's).
    An explicit ``mu_prep`` or ``initial_solid_fraction`` overrides either.  ``scale`` defaults to quick,
    ``seed`` to 1, ``lever_arm`` to :data:`~liqdem.paper.ROLLING_LEVER_ARM`, ``rolling_radius`` to
    :data:`~liqdem.paper.ROLLING_RADIUS`; ``boundary`` ("periodic" or "walls", default
    :data:`DEFAULT_BOUNDARY`) and ``wall_friction`` are those of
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
    once, here, against its knob's range (:mod:`liqdem.knobs`: the same ranges as on the command line and in a
    campaign spec); −0.0 counts as 0.0.  The case is then built by :func:`resolve`.
    """
    given = {k: v for k, v in locals().items() if v is not None}
    return resolve({k: knobs.Given(knobs.check(k, v), k) for k, v in given.items()})


def resolve(given: Mapping[str, knobs.Given]) -> Case:
    """The case of the knob values ``given`` (:class:`liqdem.knobs.Given`: checked by the entry point that read
    them, SI units; ``test_id`` required), the others from the paper, the presets and the calibration record;
    records where each came from (:attr:`Case.sources`) and applies the rules across knobs, naming each value
    as the user gave it.  Nothing given is checked again."""
    v = {n: g.value for n, g in given.items()}
    test_id, scale = v["test_id"], v.get("scale", DEFAULT_SCALE)
    boundary, lever_arm = v.get("boundary", DEFAULT_BOUNDARY), v.get("lever_arm", ROLLING_LEVER_ARM)
    rolling_radius = v.get("rolling_radius", ROLLING_RADIUS)
    sources = _default_sources(scale, "cyclic" if test_id == "UC1-cyclic" else "monotonic")
    sources.update({n: (g.source if g.source != USER else f"{USER} ({g.label})") for n, g in given.items()})
    prep = _preparation(v, sources, sample_of(test_id), scale, boundary, lever_arm, rolling_radius)
    mono, cyc = _loading(v, test_id, prep.p_high)
    it = Integration(**({"dt_fraction": v["dt_fraction"]} if "dt_fraction" in v else {}))
    s = v.get("rolling_limit_scale", default(RollingResistance, "limit_scale"))
    mat = material(lever_arm, rolling_radius=rolling_radius, rolling_limit_scale=s)
    return Case(test_id, scale, int(v.get("seed", DEFAULT_SEED)), mat, it, prep, mono, cyc, sources)


DEFAULT_SCALE, DEFAULT_SEED = "quick", 1
"""The scale and the seed of a case when none is given (:func:`case`, the command line, a campaign)."""


def _default_sources(scale: str, kind: str) -> dict[str, str]:
    """Where the value of each knob of a test of ``kind`` comes from when nobody gives it
    (:attr:`liqdem.knobs.Knob.default_from`)."""
    out = {k.name: k.default_from for k in knobs.knobs() if k.name != "test_id" and k.tests in (knobs.ALL, kind)}
    out["n_particles"] = PAPER if scale == "paper" else PRESET      # Table 1's count is the paper scale's
    return out


def _calibrated(v, sources, sid, boundary, lever_arm, rolling_radius):
    """(μ_prep, cloud) of the calibration record of the row (None, None without one); a missing calibration
    is refused where no μ_prep is given."""
    mu_prep, scale_s = v.get("mu_prep"), v.get("rolling_limit_scale")
    if scale_s not in (None, 1.0) and mu_prep is None:
        raise ParameterError(f"no calibrated mu_prep for rolling_limit_scale={scale_s!r} (the "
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
    if rec is None:
        return mu_prep, None
    what = f"{CALIBRATION} ({calibration_file(boundary, lever_arm).name})"
    if mu_prep is None:                       # a value read from a file: checked once, here
        mu_prep = knobs.check("mu_prep", table[sid], f"mu_prep of sample {sid} in {what}")
        sources["mu_prep"] = what
    if "initial_solid_fraction" not in v:
        sources["initial_solid_fraction"] = what
    return mu_prep, rec["row"]["initial_solid_fraction"]


def _preparation(v, sources, sid, scale, boundary, lever_arm, rolling_radius) -> PreparationConfig:
    """The preparation of the case: the paper's μ_prep, or the calibrated one, and the knobs given; made once
    (so its declaration checks it once)."""
    dflt = functools.partial(default, PreparationConfig)
    kw = {"n_particles": v.get("n_particles") or SCALES[scale], "mu_prep": MU_PREP[sid], "servo_gain": 50.0}
    mu_prep = v.get("mu_prep")
    if v.get("mu_prep_source", DEFAULT_MU_PREP_SOURCE) == "calibrated":
        mu_prep, cloud = _calibrated(v, sources, sid, boundary, lever_arm, rolling_radius)
        if cloud is not None:
            kw["initial_solid_fraction"] = cloud
    if mu_prep is not None:
        kw["mu_prep"] = mu_prep
    kw.update({n: v[n] for n in ("initial_solid_fraction", "rearrangement", "stage_timing") if n in v})
    kw["boundary"] = boundary
    if "rest_speed_ratio" in v:
        if kw.get("rearrangement", dflt("rearrangement")) != "rest":
            raise ParameterError("rest_speed_ratio applies to rearrangement='rest' only")
        kw["rest_speed_ratio"] = v["rest_speed_ratio"]
    if "preparation_inertial_number" in v:
        kw["inertial_number"] = v["preparation_inertial_number"]
        slow = 0.5 * dflt("inertial_number") / v["preparation_inertial_number"]
        if slow > 1.0:
            kw["max_stage_steps"] = int(round(dflt("max_stage_steps") * slow))
    if "wall_friction" in v:
        if boundary != "walls":
            raise ParameterError("wall_friction applies to boundary='walls' only")
        kw["wall_friction"] = v["wall_friction"]
    if "p0" in v:
        kw.update(p_high=v["p0"], p_low=min(dflt("p_low"), v["p0"]))
    return PreparationConfig(**kw)


def _loading(v, test_id: str, p0: float):
    """(MonotonicConfig or None, CyclicConfig or None) of the test with the knobs given, each made once."""
    q_amp, csr = v.get("q_amp"), v.get("csr")
    if q_amp is not None and csr is not None:
        raise ParameterError(f"q_amp = {q_amp / 1e3:g} kPa and csr = {csr:g}: give one of them (CSR = q_amp / (2 p'0))")
    if test_id == "UC1-cyclic":
        if "axial_strain_max" in v or "monotonic_inertial_number" in v:
            raise ParameterError("axial_strain_max and monotonic_inertial_number apply to the monotonic tests only")
        names = {"max_cycles": "max_cycles", "cyclic_inertial_number": "inertial_number"}
        return None, CyclicConfig(q_amplitude=cyclic_amplitude(p0, q_amp, csr),
                                  **{f: v[n] for n, f in names.items() if n in v})
    if any(n in v for n in ("q_amp", "csr", "max_cycles", "cyclic_inertial_number")):
        raise ParameterError("q_amp, csr, max_cycles and cyclic_inertial_number apply to UC1-cyclic only")
    names = {"monotonic_inertial_number": "inertial_number", "axial_strain_max": "axial_strain_max"}
    return MonotonicConfig(p_liquefied=1e3 * p0 / TABLE1.p0,            # 1 % of p'0: 1 kPa at 100 kPa
                           **{f: v[n] for n, f in names.items() if n in v}), None
