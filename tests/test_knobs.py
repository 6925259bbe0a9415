"""liqdem.knobs: one range per knob, the same on the command line, in a campaign spec and in presets.case."""

import math

import pytest

from liqdem import knobs, presets
from liqdem.campaign import OVERRIDES, case_kwargs, parse_spec
from liqdem.cli import PREPARATION_KNOBS, TEST_KNOBS, build_parser
from liqdem.params import ParameterError


def _test_of(k):
    return "UC1-cyclic" if k.tests == knobs.CYCLIC else "UC1"


def _outside(k):
    """A value (in the user's unit) just outside the knob's range, or None if it has no finite bound."""
    s = k.user_spec
    if s.hi is not None and math.isfinite(s.hi):
        return s.hi * 2 + 1 if s.integer else s.hi * 1.5 + 1e-9
    if s.lo is not None and s.lo > 0:
        return s.lo / 2 if not s.integer else None
    return -1 if s.lo is not None else None


NUMERIC = [k for k in knobs.KNOBS if k.numeric and k.name not in ("seed",)]


@pytest.mark.parametrize("k", NUMERIC, ids=lambda k: k.name)
def test_a_value_outside_a_knob_s_range_is_refused_everywhere_with_the_same_range(k):
    bad = _outside(k)
    assert bad is not None
    rng = k.user_spec.interval() if not k.user_spec.integer else str(int(k.user_spec.hi))
    with pytest.raises(ParameterError) as e:          # Python API, SI units
        presets.case(_test_of(k), "ci", 1, **{k.name: bad * k.scale})
    assert k.name in str(e.value)
    if k.campaign in OVERRIDES:
        with pytest.raises(ParameterError) as e:      # campaign spec, the knob's unit
            parse_spec({"name": "x", "out": "o", "grid": {"test": [_test_of(k)]}, "overrides": {k.campaign: bad}})
        assert f"overrides.{k.campaign}" in str(e.value) and rng in str(e.value)
    if k.flag:                                        # command line, the knob's unit: checked by the case it builds
        from liqdem.cli import _case
        ns = build_parser().parse_args(["run", _test_of(k), "--out", "o", k.flag, str(bad)])
        with pytest.raises(ParameterError) as e:
            _case(ns, _test_of(k))
        assert k.flag in str(e.value) and rng in str(e.value)


def test_every_knob_with_a_flag_is_an_option_of_run_and_every_campaign_name_maps_to_the_case():
    flags = {k.flag for k in knobs.KNOBS if k.flag}
    assert flags == {knobs.get(n).flag for n in PREPARATION_KNOBS + TEST_KNOBS}
    pt = {"test": "UC1-cyclic", "seed": 2, "scale": "ci", "q_amp_kpa": 50.0, "mu_prep": 0.15}
    kw = case_kwargs(pt, {"p0_kpa": 80, "max_cycles": 5, "axial_strain_max": 0.1})
    assert kw == {"test_id": "UC1-cyclic", "seed": 2, "scale": "ci", "q_amp": 50e3, "mu_prep": 0.15, "p0": 80e3,
                  "max_cycles": 5}       # axial_strain_max is a monotonic knob: left out of the cyclic case


def test_minus_zero_names_the_same_sample_as_zero():
    a = presets.case("UC1", "ci", 1, mu_prep=0.0, wall_friction=0.0)
    b = presets.case("UC1", "ci", 1, mu_prep=-0.0, wall_friction=-0.0)
    assert a.to_dict() == b.to_dict()
    assert math.copysign(1.0, b.preparation.wall_friction) == 1.0


def test_the_grid_order_of_a_campaign_is_the_table_s():
    from liqdem.campaign import GRID_NAMES
    assert GRID_NAMES[:8] == ("test", "seed", "scale", "q_amp_kpa", "mu_prep", "boundary", "lever_arm", "dt_fraction")
