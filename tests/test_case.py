"""The resolved case: built once from the paper, the presets, the calibration and the user's values, each
value's source recorded, each range checked once on every path (Python API, command line, campaign)."""

import dataclasses
import json

import pytest

from liqdem import api, knobs, presets
from liqdem.campaign import parse_spec
from liqdem.cli import _case, _cases, build_parser
from liqdem.params import ParameterError


def test_a_case_records_where_each_value_came_from():
    c = presets.case("UC1-cyclic", "ci", 2, p0=80e3, mu_prep_source="paper")
    s = c.sources
    assert s["p0"] == "user (p0)" and s["seed"] == "user (seed)" and s["mu_prep_source"] == "user (mu_prep_source)"
    assert s["mu_prep"] == s["q_amp"] == "paper"                 # the paper's 0.12 and CSR 0.3
    assert s["boundary"] == s["dt_fraction"] == s["n_particles"] == "preset"
    assert "axial_strain_max" not in s                            # a knob of the monotonic tests
    cal = presets.case("UC2", "paper").sources
    assert cal["mu_prep"].startswith("calibration (calibration_") and cal["initial_solid_fraction"] == cal["mu_prep"]
    assert cal["n_particles"] == "paper" and cal["seed"] == "preset"


def test_the_sources_are_no_part_of_the_configuration():
    a = presets.case("UC3", "ci", 1)
    b = presets.case("UC3", scale="ci", seed=1, boundary="walls", dt_fraction=0.2)
    assert a.sources != b.sources
    assert a == b and a.config == b.config == json.dumps(a.to_dict(), sort_keys=True)
    assert "sources" not in a.to_dict()


def _counting(monkeypatch):
    """The labels of every range check made from now on."""
    calls = []
    check = knobs._check
    monkeypatch.setattr(knobs, "_check", lambda k, s, v, label: calls.append(label) or check(k, s, v, label))
    return calls


def test_each_value_is_checked_once_on_every_path(monkeypatch):
    calls = _counting(monkeypatch)
    c = api.check_case(presets.case("UC1", "ci", 1, mu_prep=0.1, mu_prep_source="paper"))
    assert calls.count("mu_prep") == 1 and c.sources["mu_prep"] == "user (mu_prep)"
    calls.clear()
    ns = build_parser().parse_args(["run", "UC1", "--out", "o", "--mu-prep", "0.1", "--mu-prep-source", "paper"])
    c = _case(ns, "UC1")
    assert calls == ["--mu-prep", "--mu-prep-source"] and c.sources["mu_prep"] == "user (--mu-prep)"
    calls.clear()
    ns = build_parser().parse_args(["run", "all", "--out", "o", "--p0", "80"])
    assert list(_cases(ns, presets.TESTS)) == list(presets.TESTS)
    assert calls[0] == "--p0" and len(calls) == 5        # the option once for the four tests, and the value
    assert all(c.startswith("mu_prep of sample UC") for c in calls[1:])   # read from the calibration once each
    calls.clear()
    spec = parse_spec({"name": "x", "out": "o", "grid": {"mu_prep": [0.1, 0.11]},
                       "overrides": {"mu_prep_source": "paper"}})
    cases = [spec.case(pt) for pt in spec.cases()]
    assert sorted(calls) == ["campaign spec: grid.mu_prep"] * 2 + ["campaign spec: overrides.mu_prep_source"]
    assert cases[1].sources["mu_prep"] == "user (campaign spec: grid.mu_prep)"
    assert cases[1].preparation.mu_prep == 0.11 and cases[1].sources["test_id"] == "preset"


def test_the_amplitude_rule_names_the_value_as_the_user_gave_it():
    with pytest.raises(ParameterError, match=r"^q_amp = 1200 kPa is above 10 p'0 = 1000 kPa \(CSR <= 5\)"):
        presets.case("UC1-cyclic", "ci", 1, q_amp=1.2e6)
    ns = build_parser().parse_args(["run", "UC1-cyclic", "--out", "o", "--q-amp", "600", "--p0", "50"])
    with pytest.raises(ParameterError, match=r"^--q-amp = 600 kPa is above 10 p'0 = 500 kPa"):
        _case(ns, "UC1-cyclic")
    spec = parse_spec({"name": "x", "out": "o", "grid": {"test": ["UC1-cyclic"], "q_amp_kpa": [600]},
                       "overrides": {"p0_kpa": 50}})
    with pytest.raises(ParameterError, match=r"^campaign spec: grid.q_amp_kpa = 600 kPa is above"):
        spec.case(spec.cases()[0])


def test_a_case_built_by_hand_checks_itself_once():
    c = presets.case("UC1", "ci", 1)
    fields = {f.name: getattr(c, f.name) for f in dataclasses.fields(c) if f.name != "sources"}
    with pytest.raises(ParameterError, match="mu_prep = 0.3 is above mu_final = 0.2"):
        presets.Case(**{**fields, "preparation": c.preparation.replace(mu_prep=0.3, mu_final=0.2)})
    with pytest.raises(ParameterError, match=r"p0 = 5000000.0 Pa is outside the allowed range \[1000.0, 1000000.0\]"):
        presets.Case(**{**fields, "preparation": c.preparation.replace(p_high=5e6)})
    assert presets.Case(**fields) == c and not presets.Case(**fields).sources


def test_campaign_help_lists_every_grid_and_override_name():
    from liqdem.cli_parser import CAMPAIGN_EPILOG
    words = set(CAMPAIGN_EPILOG.replace(",", " ").split())
    assert set(knobs.grid_names()) <= words and set(knobs.override_names()) <= words
    assert {"rolling_limit_scale", "stage_timing", "prepare_only"} <= words


def test_each_parameter_object_of_a_case_is_made_and_checked_once(monkeypatch):
    import collections

    from liqdem import paramspec
    made = collections.Counter()
    validate = paramspec.validate
    monkeypatch.setattr(paramspec, "validate", lambda obj: made.update([type(obj).__name__]) or validate(obj))
    presets.case("UC1", "ci", 1, p0=80e3, mu_prep=0.1, preparation_inertial_number=1e-4, axial_strain_max=0.1)
    presets.case("UC1-cyclic", "ci", 1, max_cycles=5, cyclic_inertial_number=1e-4)
    assert made == {"PreparationConfig": 2, "MonotonicConfig": 1, "CyclicConfig": 1, "Integration": 2,
                    "RollingResistance": 2, "Material": 2}
