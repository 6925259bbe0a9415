"""The knobs of a case, each declared once: what a user may set, where, in which unit and range.

A :class:`Knob` names one argument of :func:`liqdem.presets.case` and the parameter field it sets
(``owner.field``, declared with :func:`liqdem.paramspec.param`: unit, allowed values, meaning).  The
table :data:`KNOBS` drives every entry point, so each range is stated in one place:

* :func:`liqdem.presets.case` (the Python API) checks every knob it is given (:func:`check`);
* the command line gets one option per knob with a ``flag`` (:func:`add_options`, :func:`given_of_args`),
  its help text from the declaration and its range in the option's unit;
* a campaign spec accepts the knobs with a ``campaign`` name as overrides and, where ``grid``, as grid
  names (:func:`check_campaign`, :func:`campaign_given`).

Each entry point checks a value once, where it reads it, and hands it on as :class:`Given` (checked, in SI,
with the user's name for it) to :func:`liqdem.presets.resolve`, which builds the case without checking it
again.

A knob's range is the declared one, narrowed where the model supports less (``supported``, with the
reason in ``why``: the evidence is in :mod:`liqdem.preflight`'s docstring).  Values are given in SI
units to :func:`~liqdem.presets.case` and in the knob's ``unit`` (×``scale`` = SI) on the command line
and in a campaign.  Cross-knob rules (an amplitude against p'0, wall friction without walls) are the
resolved case's (:class:`liqdem.presets.Case`), stated once there.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .paper import TABLE1, TESTS
from .params import Integration, RollingResistance
from .paramspec import ParameterError, Spec, shown, spec, specs
from .paramspec import check as check_spec
from .protocols.preparation import PreparationConfig
from .protocols.undrained import CyclicConfig, MonotonicConfig

ALL, MONOTONIC, CYCLIC = "all", "monotonic", "cyclic"

SCALES = {"paper": TABLE1.n_particles, "quick": 4000, "ci": 1000}
"""Number of particles per scale: ``paper`` as Table 1; ``quick`` a few thousand (minutes per test
on two cores); ``ci`` small enough for continuous integration.  Same physics at every scale."""

MU_PREP_SOURCES = ("calibrated", "paper")
"""Where a case's μ_prep comes from (:func:`liqdem.presets.case`)."""

Q_AMP_MAX_OVER_P0 = 10.0
"""Largest cyclic amplitude as a multiple of p'0 (CSR = q_amp / (2 p'0) ≤ 5): no sample carries more."""

PAPER, PRESET, CALIBRATION, USER = "paper", "preset", "calibration", "user"
"""Where a value of a resolved case came from (:attr:`liqdem.presets.Case.sources`): the paper's Table 1 or §2,
liqdem's choice where the paper leaves it open, the calibration record of the row, or the user."""


@dataclass(frozen=True)
class Given:
    """A knob's value handed to :func:`liqdem.presets.resolve`, already checked by the entry point that read it
    (:func:`check`, :func:`check_user`, :func:`check_campaign`): in SI units, with the name the user knows it by
    (``mu_prep``, ``--mu-prep``, ``campaign spec: grid.mu_prep``) and where it came from."""

    value: object
    label: str
    source: str = USER


@dataclass(frozen=True)
class Knob:
    """One setting of a case (see the module docstring)."""

    name: str
    """Argument of :func:`liqdem.presets.case`."""
    declared: Spec
    """What the parameter may be (from its declaration, or stated here for the case-level knobs)."""
    flag: str | None = None
    """Command-line option, or None."""
    campaign: str | None = None
    """Name in a campaign spec (an override), or None."""
    grid: bool = False
    """The campaign name may also be a grid dimension."""
    scale: float = 1.0
    """SI value = command-line / campaign value × scale."""
    unit: str | None = None
    """Unit of the command-line / campaign value (default: the declared unit)."""
    tests: str = ALL
    """The tests it applies to: all, monotonic or cyclic (a campaign leaves it out of the others)."""
    supported: tuple | None = None
    """(lo, hi) in SI units where the model supports less than the declaration allows."""
    why: str = ""
    """Why the supported range is narrower (shown with a refusal)."""
    default_from: str = PRESET
    """Where the value comes from when nobody gives it: :data:`PAPER` or :data:`PRESET`."""

    @property
    def spec(self) -> Spec:
        """The range the knob accepts, in SI units (declared, narrowed to ``supported``)."""
        if self.supported is None:
            return self.declared
        lo, hi = self.supported
        return dataclasses.replace(self.declared, lo=lo, hi=hi, lo_open=False, hi_open=False)

    @property
    def user_spec(self) -> Spec:
        """The range in the command-line / campaign unit."""
        s = self.spec
        if self.scale == 1.0 or not s.numeric:
            return s
        conv = (lambda x: None if x is None else x / self.scale)
        return dataclasses.replace(s, lo=conv(s.lo), hi=conv(s.hi), unit=self.unit or s.unit)

    @property
    def user_unit(self) -> str:
        return self.unit or self.declared.unit

    @property
    def numeric(self) -> bool:
        return self.declared.numeric


def _declared(cls, name: str) -> Spec:
    return specs(cls)[name]


KNOBS: tuple[Knob, ...] = (
    Knob("test_id", spec(None, "Which test: UC1, UC2, UC3 (undrained monotonic) or UC1-cyclic.", choices=TESTS),
         campaign="test", grid=True),
    Knob("seed", spec("1", "Seed of the random cloud.", ge=0, le=2 ** 63 - 1, integer=True),
         flag="--seed", campaign="seed", grid=True, why="it is stored as a 64-bit integer"),
    Knob("scale", spec(None, "Sample size in particles: " + ", ".join(f"{k} = {n}" for k, n in SCALES.items()) + ".",
                       choices=tuple(SCALES)), flag="--scale", campaign="scale", grid=True),
    Knob("q_amp", _declared(CyclicConfig, "q_amplitude"), flag="--q-amp", campaign="q_amp_kpa", grid=True,
         scale=1e3, unit="kPa", tests=CYCLIC, supported=(1e2, 1e7), default_from=PAPER,
         why="below 0.1 kPa (CSR 5e-4 at 100 kPa) the servo's target is within the noise of q; the amplitude "
             "is also at most 10 p'0 (checked with p'0)"),
    Knob("csr", spec("1", "Cyclic stress ratio CSR = q_amp/(2 p'0): the amplitude follows p'0; give it or q_amp, "
                          "not both.", gt=0.0, le=5.0),
         flag="--csr", campaign="csr", tests=CYCLIC, supported=(5e-4, 5.0), default_from=PAPER,
         why="the amplitude is at most 10 p'0 (no sample carries more) and at least 0.1 kPa at 100 kPa"),
    Knob("mu_prep", _declared(PreparationConfig, "mu_prep"), flag="--mu-prep", campaign="mu_prep", grid=True,
         supported=(0.0, TABLE1.friction), default_from=PAPER,
         why="the friction during the compression to 20 kPa is lowered below the test's 0.32 to make the "
             "sample denser (0: frictionless, the densest)"),
    Knob("boundary", _declared(PreparationConfig, "boundary"), flag="--boundary", campaign="boundary", grid=True),
    Knob("lever_arm", _declared(RollingResistance, "lever_arm"), flag="--lever-arm", campaign="lever_arm",
         grid=True),
    Knob("dt_fraction", _declared(Integration, "dt_fraction"), flag="--dt-fraction", campaign="dt_fraction",
         grid=True, supported=(1e-3, 0.5),
         why="at 0.4 of the stable step preparations already fail to converge (the book's time-step check); "
             "below 1e-3 a test takes hundreds of times the default's steps"),
    Knob("rolling_radius", _declared(RollingResistance, "radius"), flag="--rolling-radius",
         campaign="rolling_radius", grid=True),
    Knob("initial_solid_fraction", _declared(PreparationConfig, "initial_solid_fraction"),
         flag="--initial-solid-fraction", campaign="initial_solid_fraction", grid=True, supported=(0.2, 0.62),
         why="below 0.2 the compression from the cloud costs over four times the steps of the 0.45 cloud, "
             "its volumetric strain ln(0.57/φ0) growing as the cloud thins"),
    Knob("rest_speed_ratio", _declared(PreparationConfig, "rest_speed_ratio"), flag="--rest-speed-ratio",
         campaign="rest_speed_ratio", grid=True, supported=(0.01, 100.0),
         why="below 0.01 the rest takes ~100 times the steps of the ratio 1 (the speed decays as 1/t)"),
    Knob("preparation_inertial_number", _declared(PreparationConfig, "inertial_number"),
         flag="--preparation-inertial-number", campaign="preparation_inertial_number", grid=True,
         supported=(1e-5, 1e-2),
         why="above 1e-2 the compression is not quasi-static (the book's rate check); below 1e-5 a preparation "
             "takes a hundred times the default's steps"),
    Knob("monotonic_inertial_number", _declared(MonotonicConfig, "inertial_number"), flag="--inertial-number",
         campaign="monotonic_inertial_number", grid=True, tests=MONOTONIC, supported=(1e-5, 0.1),
         why="the quasi-static regime lies below 1e-3; below 1e-5 a test takes a hundred times the default's steps"),
    Knob("n_particles", _declared(PreparationConfig, "n_particles"), flag="--n-particles", campaign="n_particles",
         supported=(50, 1_000_000),
         why="beyond a million spheres a test needs days on a workstation and the pair arrays tens of GB"),
    Knob("mu_prep_source", spec(None, "Where mu_prep comes from: calibrated (the calibration record of the "
                                      "boundary and lever arm, with its cloud) or paper (the paper's 0.12 / 0.18 "
                                      "/ 0.20 with the default cloud).", choices=MU_PREP_SOURCES),
         flag="--mu-prep-source", campaign="mu_prep_source"),
    Knob("wall_friction", _declared(PreparationConfig, "wall_friction"), flag="--wall-friction",
         campaign="wall_friction", supported=(0.0, 1.0),
         why="a friction coefficient of the walls above 1 is not a lubricated or a rough platen"),
    Knob("rearrangement", _declared(PreparationConfig, "rearrangement"), flag="--rearrangement",
         campaign="rearrangement"),
    Knob("p0", _declared(PreparationConfig, "p_high"), flag="--p0", campaign="p0_kpa", scale=1e3, unit="kPa",
         supported=(1e3, 1e6), default_from=PAPER,
         why="below 1 kPa the preparation does not converge, above 1 MPa the contact overlaps leave the "
             "small-overlap Hertz law (no grain crushing in the model)"),
    Knob("axial_strain_max", _declared(MonotonicConfig, "axial_strain_max"), flag="--axial-strain-max",
         campaign="axial_strain_max", tests=MONOTONIC, supported=(1e-4, 0.6),
         why="the compressive axial strain at which a monotonic test ends: below 1e-4 it records nothing"),
    Knob("max_cycles", _declared(CyclicConfig, "max_cycles"), flag="--max-cycles", campaign="max_cycles",
         tests=CYCLIC, supported=(1, 100_000), why="a cyclic test of more cycles runs for weeks"),
    Knob("cyclic_inertial_number", _declared(CyclicConfig, "inertial_number"), flag="--cyclic-inertial-number",
         campaign="cyclic_inertial_number", tests=CYCLIC, supported=(1e-5, 0.1),
         why="the cap on the cyclic strain rate through I; below 1e-5 a cycle takes a hundred times the default's"),
    Knob("stage_timing", _declared(PreparationConfig, "stage_timing"), flag="--stage-timing",
         campaign="stage_timing", grid=True),
    Knob("rolling_limit_scale", _declared(RollingResistance, "limit_scale"), flag="--rolling-limit-scale",
         campaign="rolling_limit_scale", grid=True, supported=(0.05, 5.0),
         why="the readings the paper leaves open span s of about 0.2 (length) to 1 (contact_radius) in the yield "
             "rotation θ_y; below 0.05 the rolling limit is near zero (free rolling), above 5 near locked"),
)


"""The table: every knob of a case, in the order of a campaign's grid dimensions first."""


def knobs() -> tuple[Knob, ...]:
    """The table :data:`KNOBS`."""
    return KNOBS


def get(name: str) -> Knob:
    """The knob of the case argument ``name``."""
    for k in knobs():
        if k.name == name:
            return k
    raise KeyError(name)


def by_campaign_name() -> dict[str, Knob]:
    return {k.campaign: k for k in knobs() if k.campaign}


def grid_names() -> tuple[str, ...]:
    """The campaign names that may be gridded, in table order: the order of a combined campaign's
    dimensions and of its case folders' names (so the table's order of these knobs is fixed)."""
    return tuple(k.campaign for k in knobs() if k.grid)


def override_names() -> tuple[str, ...]:
    """The campaign names that may be overrides (every campaign knob but the case's identity)."""
    return tuple(k.campaign for k in knobs() if k.campaign and k.name not in ("test_id", "scale", "seed"))


def _range_text(k: Knob, s: Spec) -> str:
    return s.allowed() + (f" {k.user_unit}" if k.numeric and k.user_unit not in ("", "1") else "")


def check(name: str, value, label: str | None = None):
    """``value`` (SI) if the knob ``name`` accepts it (−0.0 as 0.0), else :class:`ParameterError` naming
    ``label`` (default: the case argument), the range and, for a supported range, why."""
    k = get(name)
    return _check(k, k.spec, value, label or name)


def _check(k: Knob, s: Spec, value, label: str):
    if k.numeric and isinstance(value, float) and value == 0.0 and math.copysign(1.0, value) < 0:
        value = 0.0                        # −0.0 is 0, so it names the same sample as 0
    try:
        check_spec(s, value, label)
    except ParameterError as exc:
        msg = str(exc)
        unit = s.unit if k.numeric and s.unit not in ("", "1") else ""
        if unit and " is outside the allowed range " in msg:
            head, rng = msg.split(" is outside the allowed range ", 1)
            msg = f"{head} {unit} is outside the allowed range {rng} {unit}"
        raise ParameterError(msg + (f": {k.why}" if k.why and k.supported is not None else "")) from None
    return value


def check_user(k: Knob, value, label: str):
    """The SI value of a command-line / campaign ``value`` of knob ``k``, checked in the user's unit."""
    value = _check(k, k.user_spec, value, label)
    if k.numeric and k.scale != 1.0:
        return value * k.scale
    return value


def help_text(k: Knob, default_text: str | None = None, extra: str = "") -> str:
    """The command-line help of a knob: its meaning (and ``extra``), its range in the option's unit, its
    default."""
    doc = k.declared.doc.rstrip(".")
    doc = doc[:1].lower() + doc[1:] + (f" ({extra})" if extra else "")
    allowed = _range_text(k, k.user_spec)
    rng = "" if not k.numeric else (f", {allowed}" if allowed.startswith("an integer") else f", in {allowed}")
    return f"{doc}{rng}" + (f" (default: {default_text})" if default_text else "")


def option_dest(k: Knob) -> str:
    """The attribute of an argparse namespace that holds the knob's option."""
    return k.flag.lstrip("-").replace("-", "_")


def add_options(parser, names, defaults: dict | None = None, texts: dict | None = None) -> None:
    """Add the options of the knobs ``names`` to an argparse ``parser``.

    An option's value is None when it is not given, unless ``defaults`` has one for the knob;
    ``texts[name]`` is (default text, extra words) for the help, where the plain default does not say
    enough (a calibrated value, a list of readings)."""
    defaults, texts = defaults or {}, texts or {}
    for name in names:
        k = get(name)
        d = defaults.get(name)
        default_text, extra = texts.get(name, (None if d is None else str(d), ""))
        kw = {"default": d, "help": help_text(k, default_text, extra), "dest": option_dest(k)}
        if k.declared.choices is not None:
            kw["choices"] = k.declared.choices
        elif k.declared.integer:
            kw.update(type=int, metavar="N")
        else:
            kw.update(type=float, metavar=(k.user_unit.upper() if k.user_unit not in ("", "1") else "VALUE"))
        parser.add_argument(k.flag, **kw)


def given_of_args(args, names) -> dict[str, Given]:
    """{case argument: :class:`Given`} of the knob options ``names`` set in an argparse namespace, each checked
    once here, in the option's unit, and named by its flag."""
    out = {}
    for name in names:
        k = get(name)
        v = getattr(args, option_dest(k), None)
        if v is not None:
            out[name] = Given(check_user(k, v, k.flag), k.flag)
    return out


def case_kwargs_of_args(args, names) -> dict:
    """{case argument: SI value} of the knob options ``names`` set in an argparse namespace, each checked."""
    return {n: g.value for n, g in given_of_args(args, names).items()}


def reads_as_number(text) -> bool:
    """True if ``float(text)`` accepts it (``'1e9'``, ``'-inf'``, ``'nan'``)."""
    try:
        float(text)
    except (TypeError, ValueError):
        return False
    return True


def not_a_number(value, what: str = "a number") -> str:
    """Why a spec value is refused where a number is expected; a text that reads as a number is YAML 1.1's
    exponent without a decimal point (``1e9``), which PyYAML loads as a string."""
    if isinstance(value, str) and reads_as_number(value):
        if "e" in value.lower() and not any(w in value.lower() for w in ("inf", "nan")):
            return (f"{shown(value)} is text, not {what}: YAML reads an exponent without a decimal point (1e9) as "
                    f"text; write it with one (1.0e9)")
        return f"{shown(value)} is text (quoted), not {what}: write it without quotes"
    return f"{shown(value)} is not {what}"


def check_campaign(campaign_name: str, value, where: str):
    """A campaign value of knob ``campaign_name`` as stored in a spec (float for a number that is not an
    integer knob), or :class:`ParameterError` naming ``where`` (e.g. ``campaign spec: grid.seed``)."""
    k = by_campaign_name()[campaign_name]
    if k.numeric and (isinstance(value, bool) or not isinstance(value, (int, float))):
        raise ParameterError(f"{where}: {not_a_number(value)}")
    value = _check(k, k.user_spec, value, where)          # −0.0 as 0.0: one case, one key
    if k.numeric and not k.declared.integer:
        return float(value)
    return value


def _campaign_si(values: dict):
    """(knob, campaign name, SI value) of the campaign values {campaign name: value} that apply to the point's
    test (a knob of the other protocol is left out)."""
    test = values.get("test", "UC1")
    kind = CYCLIC if test == "UC1-cyclic" else MONOTONIC
    names = by_campaign_name()
    for n, v in values.items():
        if v is None or n not in names or names[n].tests not in (ALL, kind):
            continue
        k = names[n]
        yield k, n, (v * k.scale if (k.numeric and k.scale != 1.0) else v)


def campaign_case_kwargs(values: dict) -> dict:
    """Arguments of :func:`liqdem.presets.case` (SI) for campaign values {campaign name: value} (grid point
    and overrides together); a knob that does not apply to the point's test is left out."""
    return {k.name: v for k, _, v in _campaign_si(values)}


def campaign_given(values: dict, labels: dict) -> dict[str, Given]:
    """:class:`Given` values of a campaign point for :func:`liqdem.presets.resolve`: the values {campaign name:
    value} as :func:`check_campaign` accepted them, each named ``labels[name]`` (a name without a label is a
    default of the campaign, a preset)."""
    return {k.name: Given(v, labels.get(n, f"campaign spec: {n}"), USER if n in labels else PRESET)
            for k, n, v in _campaign_si(values)}


def campaign_names_text(width: int = 76) -> tuple[str, str]:
    """The grid names and the override names of a campaign spec, as the words of ``liqdem campaign --help``."""
    import textwrap
    wrap = (lambda names: "\n".join(textwrap.wrap(", ".join(names), width)))
    return wrap(grid_names()), wrap(override_names() + ("prepare_only",))
