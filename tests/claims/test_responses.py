"""liqdem.claims.responses: the one classifier of a monotonic test, on hand-made q, p' series."""

import json

import numpy as np
import pytest
import xarray as xr

from liqdem.claims.responses import (RESPONSES, classified_by_another, classify, response_attrs, response_code,
                                     response_names, states)


def _history(q_kpa, p_kpa, ea=None, protocol="monotonic"):
    n = len(q_kpa)
    ea = np.linspace(0.0, 0.2, n) if ea is None else ea
    return xr.Dataset({"q": ("record", 1e3 * np.asarray(q_kpa, float)), "p": ("record", 1e3 * np.asarray(p_kpa, float)),
                       "axial_strain": ("record", ea)}, attrs={"p0": 1e5, "protocol": protocol})


x = np.linspace(0.0, 1.0, 200)


def test_a_sample_that_flows_to_zero_flows():
    q = np.where(x < 0.1, 600 * x, np.maximum(60 - 70 * (x - 0.1), 0.5))
    p = np.maximum(100 - 110 * x, 0.5)
    assert classify(_history(q, p)) == "flows"


def test_a_peak_then_a_minimum_then_a_rise_is_a_quasi_steady_state():
    q = np.where(x < 0.1, 700 * x, np.where(x < 0.3, 70 - 100 * (x - 0.1), 50 + 400 * (x - 0.3)))
    p = np.where(x < 0.3, 100 - 150 * x, 55 + 300 * (x - 0.3))
    h = _history(q, p)
    st = states(h)
    assert classify(h) == "qss_then_dilation" and st.peak >= 0 and st.quasi_steady > st.peak


def test_a_peak_and_a_fall_without_recovery_or_flow_softens():
    q = np.where(x < 0.1, 700 * x, 70 - 30 * (x - 0.1))
    p = 100 - 40 * x
    assert classify(_history(q, p)) == "softens"


def test_a_monotonic_rise_dilates_and_so_does_a_late_drop():
    q = 100 + 900 * x
    p = 100 + 300 * x
    assert classify(_history(q, p)) == "dilates"
    late = np.where(x < 0.8, 100 + 900 * x, 820 - 200 * (x - 0.8))     # its peak after ε_a = 0.10
    assert classify(_history(late, p)) == "dilates"


def test_noise_below_the_threshold_is_not_a_state():
    rng = np.random.default_rng(1)
    q = 100 + 900 * x + rng.normal(0.0, 2.0, x.size)
    assert classify(_history(q, 100 + 300 * x)) == "dilates"


def test_codes_and_names_round_trip_and_another_protocol_has_none():
    h = _history(100 + 900 * x, 100 + 300 * x)
    assert RESPONSES[response_code(h)] == "dilates"
    assert response_code(_history(100 + 900 * x, 100 + 300 * x, protocol="cyclic")) == -1
    assert response_names([0.0, 3.0, np.nan, -1]) == ["dilates", "flows", None, None]


@pytest.mark.parametrize("n_l, outcome", [(9, "reproduced"), (7, "reproduced"), (11, "reproduced"),
                                          (12, "not reproduced"), (-1, "not reproduced")])
def test_the_ninth_cycle_claim_is_the_paper_s_cycle_within_two(n_l, outcome):
    from liqdem import claims
    cyc = xr.Dataset({"cycle_number": ("cycle_index", np.arange(1, 31))},
                     attrs={"initial_liquefaction_cycle": n_l, "config": json.dumps({"cyclic": {"max_cycles": 30}})})
    r = claims.get("UC1-cyclic-ninth-cycle").decide({"UC1-cyclic": cyc})
    assert r.outcome == outcome and (str(n_l) in r.our_result if n_l > 0 else "no initial liquefaction" in r.our_result)


def test_the_stress_identity_is_a_verification_apart_from_the_paper_s_claims():
    from liqdem import claims
    assert claims.get("fn-tracks-p-over-Z").topic == "verification"
    assert "fn-tracks-p-over-Z" not in claims.ids("cross-check")


def test_a_combined_file_says_which_classifier_made_its_responses():
    codes = np.array([0, 1, -1], dtype=np.int8)
    today = xr.Dataset({"response": ("case", codes, response_attrs())})
    assert classified_by_another(today) is None
    earlier = today.copy()
    earlier["response"] = ("case", codes.astype(float),
                           {"long_name": "type of the undrained monotonic response (liqdem.calibration.classify)"})
    assert classified_by_another(earlier) == "liqdem.calibration.classify"
    # a file of cyclic tests only has no response to speak of, whatever its attribute says
    cyclic = earlier.copy()
    cyclic["response"] = ("case", np.full(3, np.nan), earlier["response"].attrs)
    assert classified_by_another(cyclic) is None
    assert classified_by_another(xr.Dataset()) is None


def test_a_late_collapse_does_not_hide_an_early_quasi_steady_state():
    # peak 80 kPa at 1 %, down to 40 kPa, up to 130 kPa at 14 %, a larger collapse to 20 kPa, up again:
    # the late collapse follows a peak after LATE_STRAIN, so the state is the early drawdown
    ea = np.linspace(0.0, 0.2, 400)
    q = np.interp(ea, [0, 0.01, 0.08, 0.14, 0.17, 0.2], [0, 80, 40, 130, 20, 90])
    p = np.interp(ea, [0, 0.01, 0.08, 0.14, 0.17, 0.2], [100, 80, 30, 75, 14, 55])
    h = _history(q, p, ea)
    st = states(h)
    assert classify(h) == "qss_then_dilation"
    assert ea[st.peak] <= 0.02 and 0.07 <= ea[st.quasi_steady] <= 0.09


def test_a_dilating_sample_with_only_a_late_wobble_dilates():
    # q rises throughout but for a 3 % dip after 15 %: no state before LATE_STRAIN
    ea = np.linspace(0.0, 0.2, 400)
    q = np.interp(ea, [0, 0.15, 0.16, 0.2], [0, 460, 446, 620])
    p = np.interp(ea, [0, 0.02, 0.15, 0.16, 0.2], [100, 80, 310, 318, 420])
    assert classify(_history(q, p, ea)) == "dilates"
