"""Property-based tests of the validators and the CLI (hypothesis): random finite, infinite, NaN, huge
and negative values for every option give either one line, a non-zero exit and nothing written, or
reach the computation with nothing written yet and every value inside its documented range.

The computation itself is replaced by a stub that stops the command (``_Reached``), so every example
costs milliseconds; corrupted files are checked the same way against ``info`` and ``validate``.
"""

import contextlib
import io
import math
from pathlib import Path

import numba
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from liqdem import api, knobs, preflight, presets
from liqdem.campaign import case_kwargs, parse_spec
from liqdem.cli import main
from liqdem.ncio import write_dataset
from liqdem.params import ParameterError

FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                   st.sampled_from(["nan", "inf", "-inf", "1e400", "-0", "0", "1e-3", "5", "100", "1e300"]))
INTS = st.one_of(st.integers(min_value=-(2**70), max_value=2**70).map(str),
                 st.sampled_from(["0", "-1", "1", "2", str(2**63 - 1), str(2**63), str(2**64), "1.5", "nan"]))
OPTIONS = {"--seed": INTS, "--p0": FLOATS, "--mu-prep": FLOATS, "--q-amp": FLOATS, "--max-cycles": INTS,
           "--axial-strain-max": FLOATS, "--threads": INTS, "--checkpoint-every": FLOATS, "--n-particles": INTS,
           "--wall-friction": FLOATS, "--initial-solid-fraction": FLOATS, "--dt-fraction": FLOATS}
SETTINGS = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
ARGS = st.lists(st.sampled_from(sorted(OPTIONS)), unique=True, max_size=4).flatmap(
    lambda keys: st.fixed_dictionaries({k: st.one_of(OPTIONS[k], FLOATS) for k in keys}))
"""Up to four options, each with a value of its own type or any float (which an integer option refuses)."""


class _Reached(Exception):
    """The command got past its checks: the computation would start here."""


def _stop(*a, **k):
    raise _Reached


def _parsed(option, raw):
    """The value argparse makes of ``raw`` for ``option``, or None if it rejects it."""
    kind = int if OPTIONS[option] is INTS else float
    try:
        return kind(raw)
    except ValueError:
        return None


def _documented_ok(test, opts) -> bool:
    """Whether the options are inside the ranges the CLI documents (independent of its code paths)."""
    v = {k: _parsed(k, raw) for k, raw in opts.items()}
    p0 = v.get("--p0", 100.0)
    if not math.isfinite(p0):
        return False
    cyclic_only = {"--q-amp", "--max-cycles"}
    if test != "UC1-cyclic" and cyclic_only & set(v):
        return False
    if test in ("UC1-cyclic", "all") and "--axial-strain-max" in v:
        return False
    knob = {k.flag: k for k in knobs.knobs() if k.flag}
    for k, x in v.items():
        if k == "--threads":
            ok = 1 <= x <= numba.config.NUMBA_NUM_THREADS
        elif k == "--checkpoint-every":
            ok = math.isfinite(x) and 0.0 <= x <= preflight.CHECKPOINT_EVERY_MAX_S
        else:                                # a knob: its documented range (liqdem.knobs), in the option's unit
            s = knob[k].user_spec
            ok = math.isfinite(x) and s.lo <= x <= s.hi and not (s.lo_open and x == s.lo)
            if k == "--q-amp":
                ok = ok and x <= preflight.Q_AMP_MAX_OVER_P0 * p0
        if not ok:
            return False
    return True


def _run_main(argv):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc, how = main(argv), "returned"
        except SystemExit as exc:
            rc, how = exc.code, "argparse"
        except _Reached:
            rc, how = None, "reached"
    return rc, how, err.getvalue().strip().splitlines()


@SETTINGS
@given(test=st.sampled_from(["UC1", "UC3", "UC1-cyclic", "all"]), cmd=st.sampled_from(["run", "prepare"]),
       opts=ARGS)
def test_every_option_is_checked_before_anything_is_written(tmp_path_factory, monkeypatch, test, cmd, opts):
    opts = {k: raw for k, raw in opts.items() if cmd == "run" or k not in ("--q-amp", "--max-cycles",
                                                                           "--axial-strain-max",
                                                                           "--checkpoint-every")}
    if cmd == "prepare" and test not in ("UC1", "UC3"):
        test = "UC1"
    monkeypatch.setattr(api, "run_case", _stop)
    monkeypatch.setattr(api, "prepare_case", _stop)
    where = tmp_path_factory.mktemp("prop")
    out = where / "out" / ("UC1.sample.nc" if cmd == "prepare" else "D")
    argv = [cmd, test, "--scale", "ci", "--out", str(out), "--quiet"]
    for k, raw in opts.items():
        argv += [f"{k}={raw}"]
    rc, how, err = _run_main(argv)
    event(how)
    assert not any(where.iterdir()), "something was written before the checks finished"
    argparse_ok = all(_parsed(k, raw) is not None for k, raw in opts.items())
    if how == "reached":
        assert argparse_ok and _documented_ok(test, opts), opts
    elif how == "argparse":
        assert rc == 2 and not argparse_ok and err[-1].startswith("liqdem ") and "error: argument" in err[-1]
    else:
        assert rc == 2 and len(err) == 1 and err[0].startswith("liqdem: "), err
        assert not (argparse_ok and _documented_ok(test, opts)), (opts, err)


@SETTINGS
@given(value=st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(2**70), 2**70),
                       st.sampled_from([True, None, "x", [1]])),
       field=st.sampled_from(["max_cycles", "axial_strain_max", "n_particles", "p0_kpa", "mu_prep", "q_amp_kpa",
                              "seed"]))
def test_campaign_specs_are_refused_in_one_line_or_give_valid_cases(field, value):
    d = {"name": "p", "out": "o", "grid": {"test": ["UC1-cyclic" if field == "q_amp_kpa" else "UC1"], "scale": ["ci"]}}
    if field in ("mu_prep", "q_amp_kpa", "seed"):
        d["grid"][field] = [value]
    else:
        d["overrides"] = {field: value}
    try:
        spec = parse_spec(d)
    except ParameterError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("campaign spec: ")
        return
    for pt in spec.cases():
        try:
            c = presets.case(**case_kwargs(pt, spec.overrides))
        except ParameterError as exc:  # a case that cannot be configured fails alone, with one line
            assert "\n" not in str(exc)
            continue
        assert c.seed >= 0 and math.isfinite(c.preparation.mu_prep) and math.isfinite(c.preparation.p_high)


def _small_history(path: Path):
    import numpy as np
    import xarray as xr
    n = 6
    data = {k: ("record", np.linspace(0.0, 1.0, n)) for k in (
        "time", "dt", "axial_strain", "radial_strain", "volumetric_strain", "shear_strain", "p", "q",
        "sigma_axial", "sigma_radial", "void_ratio", "pore_pressure_ratio", "coordination_number",
        "mechanical_coordination_number", "fn_mean", "fn_cov", "sliding_fraction", "rolling_yield_fraction",
        "inertial_number", "unbalanced_force_ratio", "kinetic_energy", "axial_strain_rate")}
    data["step"] = ("record", np.arange(n, dtype=np.int64))
    attrs = {"test_id": "UC1", "protocol": "monotonic", "scale": "ci", "n_particles": 10, "seed": 1,
             "void_ratio_before_shear": 0.74, "rolling_lever_arm": "contact_radius", "p0": 1e5,
             "liquefaction_criterion": "p' < 1000 Pa", "config": "{}", "initial_liquefaction_cycle": -1}
    write_dataset(xr.Dataset(data, attrs=attrs), path, "history")


@pytest.fixture(scope="module")
def small_history(tmp_path_factory):
    path = tmp_path_factory.mktemp("hist") / "h.nc"
    _small_history(path)
    return path


@SETTINGS
@given(flips=st.lists(st.tuples(st.floats(0.0, 1.0, exclude_max=True), st.integers(0, 7)), min_size=1, max_size=3),
       cut=st.one_of(st.none(), st.floats(0.0, 1.0)))
def test_corrupted_files_give_lines_not_tracebacks(tmp_path_factory, small_history, flips, cut):
    data = bytearray(small_history.read_bytes())
    for where, bit in flips:
        data[int(where * len(data))] ^= 1 << bit
    if cut is not None:
        data = data[: int(cut * len(data))]
    f = tmp_path_factory.mktemp("bad") / "h.nc"
    f.write_bytes(bytes(data))
    rc, how, err = _run_main(["info", str(f)])
    assert how == "returned" and rc in (0, 1, 2) and len(err) <= 1, err
    rc, how, err = _run_main(["validate", str(f)])
    assert how == "returned" and rc in (0, 1) and all(line.startswith(f"{f}: ") for line in err), err


def test_d50_is_the_mass_median_and_follows_the_radii_when_they_change(sample):
    import numpy as np

    from liqdem.packing import mass_median_diameter
    d = 2.0 * sample.radius
    assert sample.d50 == mass_median_diameter(d)
    mass = d ** 3 / np.sum(d ** 3)                   # half the solid mass below d50, half at or above
    assert np.sum(mass[d < sample.d50]) < 0.5 <= np.sum(mass[d <= sample.d50])
    before = sample.d50
    sample.set_radii(sample.radius * 0.9)            # in place, as the radius expansion does
    assert np.isclose(sample.d50, 0.9 * before, rtol=1e-12)
