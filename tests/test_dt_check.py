"""liqdem.studies.dt_check: the time-step convergence verdict, on hand-made campaign files."""

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import dt_check, step_checks
from liqdem.claims.responses import RESPONSES

WORDS = {case: case + " {failed}" for case in ("reference", "one-failed", "failed", "same", "differs", "incomplete")}
"""A chapter's words for :func:`dt_check.reading`'s cases: the case itself and the count of failed cases."""


def _campaign(e3, e1, nl, resp, status=None):
    """A dt_convergence-like Dataset: per factor (0.2, 0.4) and seed (1-3) the given values."""
    f = [0.2, 0.4]
    shape = (2, 3, 1, 2)                       # test (UC3, UC1-cyclic), seed, scale, dt_fraction
    e = np.full(shape, np.nan)
    n_l = np.full(shape, -1.0)
    code = np.full(shape, -1, np.int8)
    for k in range(2):
        e[0, :, 0, k], e[1, :, 0, k], n_l[1, :, 0, k] = e3[k], e1[k], nl[k]
        code[0, :, 0, k] = [RESPONSES.index(x) for x in resp[k]]
    st = np.zeros(shape, np.int8) if status is None else status
    dims = ("test", "seed", "scale", "dt_fraction")
    return xr.Dataset({"void_ratio_before_shear": (dims, e), "initial_liquefaction_cycle": (dims, n_l),
                       "response": (dims, code), "status": (dims, st)},
                      coords={"test": ["UC3", "UC1-cyclic"], "seed": [1, 2, 3], "scale": ["quick"], "dt_fraction": f})


FLOWS = ["flows", "flows", "qss_then_dilation"]


def test_a_factor_within_the_seed_scatter_is_safe_and_one_outside_is_not():
    ref_e3, ref_e1, ref_nl = [0.78, 0.79, 0.80], [0.74, 0.75, 0.76], [15, 12, 13]
    ds = _campaign([ref_e3, [0.785, 0.79, 0.80]], [ref_e1, [0.745, 0.75, 0.76]], [ref_nl, [14, 13, 13]], [FLOWS, FLOWS])
    rows = dt_check.rows(ds)
    assert [r["dt_fraction"] for r in rows] == [0.2, 0.4] and rows[1]["response_UC3"] == FLOWS
    c = dt_check.compare(rows)
    assert c[0]["safe"] and c[1]["safe"]
    assert np.isclose(c[1]["e_UC3"]["shift"], 0.005 / 3) and np.isclose(c[1]["e_UC3"]["ref_sd"], 0.01)
    assert np.isclose(c[1]["n_l"]["shift"], 0.0) and np.isclose(c[1]["n_l"]["ref_sd"], np.std(ref_nl, ddof=1))
    # N_L two seed-sd later: differs
    late = dt_check.compare(dt_check.rows(_campaign([ref_e3, ref_e3], [ref_e1, ref_e1], [ref_nl, [19, 17, 17]], [FLOWS, FLOWS])))
    assert late[1]["safe"] is False
    # two seeds change their response type: differs, although every mean is within the scatter
    dil = ["dilates", "dilates", "qss_then_dilation"]
    resp = dt_check.compare(dt_check.rows(_campaign([ref_e3, ref_e3], [ref_e1, ref_e1], [ref_nl, ref_nl], [FLOWS, dil])))
    assert resp[1]["safe"] is False and resp[1]["counts"]["dilates"] == 2
    # two seeds that no longer liquefy (N_L = -1): differs
    none = dt_check.compare(dt_check.rows(_campaign([ref_e3, ref_e3], [ref_e1, ref_e1], [ref_nl, [13, -1, -1]], [FLOWS, FLOWS])))
    assert none[1]["liquefied"] == 1 and none[1]["safe"] is False
    assert [dt_check.reading(x) for x in c] == ["reference", "same"]
    assert [dt_check.reading(x) for x in late + resp + none][1::2] == ["differs"] * 3
    table, header = dt_check.table(rows, WORDS)
    assert len(header) == len(table[0]) and table[0][-1] == "reference 0"
    assert table[1][-1] == "same 0" and table[1][6] == "14 13 13" and table[1][8] == "0.50"


def test_an_unfinished_factor_has_no_verdict_and_a_missing_reference_is_refused():
    st = np.zeros((2, 3, 1, 2), np.int8)
    st[1, 2, 0, 1] = 2                                     # the third seed's cyclic test at 0.4 not run yet
    ds = _campaign([[0.78, 0.79, 0.80]] * 2, [[0.74, 0.75, 0.76]] * 2, [[15, 12, 13]] * 2, [FLOWS, FLOWS], st)
    c = dt_check.compare(dt_check.rows(ds))
    assert not c[1]["complete"] and c[1]["safe"] is None
    assert dt_check.reading(c[1]) == "incomplete" and dt_check.table(dt_check.rows(ds), WORDS)[0][1][-1] == "incomplete 0"
    with pytest.raises(ValueError, match="reference 0.3"):
        dt_check.compare(dt_check.rows(ds), reference=0.3)
    st[1, 1, 0, 1] = 1                                     # the second seed's cyclic test at 0.4 failed
    ds = _campaign([[0.78, 0.79, 0.80]] * 2, [[0.74, 0.75, 0.76]] * 2, [[15, 12, 13]] * 2, [FLOWS, FLOWS], st)
    c = dt_check.compare(dt_check.rows(ds))
    assert c[1]["failed"] == 1 and c[1]["safe"] is False
    assert dt_check.reading(c[1]) == "one-failed" and dt_check.table(dt_check.rows(ds), WORDS)[0][1][-1] == "one-failed 1"
    assert dt_check.reading({**c[1], "failed": 2}) == "failed"


def test_the_size_claim_table_counts_each_file_per_seed():
    def size_like(outcomes, e, resp, f=None):
        ds = xr.Dataset({"claim_outcome": (("scale", "seed", "claim"), np.array([outcomes], np.int8)),
                         "void_ratio_before_shear": (("size_test", "scale", "seed"), np.array([[e]])),
                         "response": (("size_test", "scale", "seed"), np.array([[resp]], np.int8)),
                         "n_particles": (("scale",), np.array([1000.0]))},
                        coords={"scale": ["ci"], "seed": [1, 2, 3], "claim": ["A", "B"], "size_test": ["UC1"]})
        if f is not None:
            ds.attrs["config_dt_fraction"] = f"[{f}]"
        return ds
    old = size_like([[2, 1], [2, 2], [0, -1]], [0.84, 0.85, 0.86], [0, 1, 3])
    new = size_like([[2, 2], [1, 2], [2, 2]], [0.85, 0.86, np.nan], [0, 0, -1], 0.3)
    rows, header = dt_check.size_claims(old, new, "ci")
    assert header == ["ci scale, N = 1000", "per seed, f = 0.2", "reproduced, f = 0.2", "per seed, f = 0.3",
                      "reproduced, f = 0.3"]                                    # 0.2: no attribute
    assert rows[0] == ["A", "✔ ✔ ✘", "2 of 3", "✔ ≈ ✔", "2 of 3"]
    assert rows[1] == ["B", "≈ ✔ –", "1 of 2", "✔ ✔ ✔", "3 of 3"]
    assert rows[2] == ["response, UC1", "DQF", "", "DD–", ""]
    assert rows[3] == ["void ratio before shear, UC1", "0.840 0.850 0.860", "0.850 ± 0.010", "0.850 0.860", "0.855 ± 0.007"]


def test_pooled_responses_join_files_and_the_count_shift_scales_with_the_seeds():
    size = xr.Dataset({"response": (("size_test", "scale", "seed"), np.array([[[3, 3, 1]]], np.int8))},
                      coords={"size_test": ["UC3"], "scale": ["quick"], "seed": [1, 2, 3]})
    camp = _campaign([[0.8] * 3] * 2, [[0.8] * 3] * 2, [[10] * 3] * 2, [FLOWS, ["flows", "dilates", "dilates"]])
    camp = camp.assign_coords(seed=[4, 5, 6])
    pooled = dt_check.pooled_responses("UC3", [size, camp])
    assert sorted(pooled) == [0.2, 0.4] and sorted(pooled[0.2]) == [1, 2, 3, 4, 5, 6]
    assert [pooled[0.2][s] for s in (1, 2, 3, 4, 6)] == ["flows", "flows", "qss_then_dilation", "flows",
                                                          "qss_then_dilation"]
    c = {r["dt_fraction"]: r for r in dt_check.count_shift(pooled, "flows")}
    assert (c[0.2]["count"], c[0.2]["n"], c[0.4]["count"], c[0.4]["n"]) == (4, 6, 1, 3)
    p = 5 / 9
    assert np.isclose(c[0.4]["tolerance"], np.sqrt(p * (1 - p) * (1 / 6 + 1 / 3)))
    assert np.isclose(c[0.4]["shift"], 1 / 3 - 4 / 6) and c[0.4]["within"] is True and c[0.2]["within"] is True
    # three seeds a side at an even split: the tolerance is 1.2 seeds, so one seed more is within, two are not
    even = {0.2: {1: "flows", 2: "dilates", 3: "dilates"}, 0.3: {1: "flows", 2: "flows", 3: "dilates"}}
    assert dt_check.count_shift(even, "flows")[1]["within"] is True
    assert np.isclose(3 * dt_check.count_shift(even, "flows")[1]["tolerance"], 1.2247, atol=1e-4)
    two = {0.2: {1: "dilates", 2: "dilates", 3: "dilates"}, 0.3: {1: "flows", 2: "flows", 3: "dilates"}}
    assert dt_check.count_shift(two, "flows")[1]["within"] is False
    with pytest.raises(ValueError, match="seed 4"):
        other = size.assign_coords(seed=[4, 5, 6])                    # seed 4: dilates here, flows in camp
        dt_check.pooled_responses("UC3", [other.assign(response=other["response"] * 0), camp])


def _one_test(test, seeds, factors, values, var):
    """A campaign Dataset of one test: ``values`` (n_seeds, n_factors) of ``var`` (NaN: not done)."""
    v = np.asarray(values, float)[None, :, None, :]
    st = np.where(np.isfinite(v), 0, 2).astype(np.int8)
    dims = ("test", "seed", "scale", "dt_fraction")
    data = {var: (dims, v), "status": (dims, st)}
    if test == "UC3":
        data["response"] = (dims, np.where(np.isfinite(v), RESPONSES.index("flows"), -1).astype(np.int8))
    else:
        data["initial_liquefaction_cycle"] = (dims, np.full(v.shape, 12.0))
    return xr.Dataset(data, coords={"test": [test], "seed": seeds, "scale": ["quick"], "dt_fraction": factors})


def test_two_files_with_different_seed_sets_are_judged_each_on_its_own_seeds():
    uc3 = _one_test("UC3", list(range(1, 6)), [0.05, 0.1, 0.2],
                    [[0.80, 0.80, 0.81], [0.82, 0.82, 0.82], [0.81, 0.81, 0.81], [0.83, 0.83, 0.83],
                     [0.80, 0.80, 0.80]], "void_ratio_before_shear")
    cyc = _one_test("UC1-cyclic", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[0.78, 0.78, 0.78], [0.79, 0.79, 0.79], [0.77, 0.77, np.nan]], "void_ratio_before_shear")
    rows = dt_check.rows(uc3, cyc)
    assert [r["dt_fraction"] for r in rows] == [0.05, 0.1, 0.2]
    assert rows[0]["seeds"] == [1, 2, 3, 4, 5] and rows[0]["seeds_of"]["e_UC1"] == [1, 2, 3]
    assert len(rows[0]["e_UC3"]) == 5 and len(rows[0]["e_UC1"]) == 3
    c = dt_check.compare(rows, reference=0.05)
    assert c[1]["complete"] and c[1]["safe"] is True                 # 0.1: every seed done, nothing moved
    assert not c[2]["complete"] and c[2]["safe"] is None             # 0.2: a cyclic seed not done yet
    assert np.isclose(c[2]["e_UC3"]["shift"], 0.002)                 # (0.81 - 0.80) / 5
    table, _ = dt_check.table(rows, WORDS, reference=0.05)
    assert table[0][0] == "0.05" and table[0][-1] == "reference 0" and table[2][-1] == "incomplete 0"
    with pytest.raises(ValueError, match="test UC3 is in two of the files"):
        dt_check.rows(uc3, uc3)


def test_the_timed_check_compares_against_the_finest_step_and_counts_the_seeds_done():
    from liqdem.studies import step_checks
    uc3 = _one_test("UC3", [1, 2, 3, 4], [0.05, 0.1, 0.2],
                    [[0.80, 0.80, 0.80], [0.82, 0.82, 0.82], [0.81, 0.81, 0.81], [np.nan, np.nan, 0.83]],
                    "void_ratio_before_shear")
    cyc = _one_test("UC1-cyclic", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[0.78, 0.78, 0.78], [0.79, 0.79, 0.79], [0.77, 0.77, 0.77]], "void_ratio_before_shear")
    t = step_checks.timed(uc3, cyc, WORDS)
    assert t["rows"][0][0] == "0.05" and t["rows"][0][-1] == "reference 0"
    assert t["values"]["timed_uc3_0.2"].text == "4 of 4" and t["values"]["timed_uc3_0.05"].text == "3 of 4"
    assert t["values"]["timed_cyclic_0.1"].text == "3 of 3"
    assert t["verdicts"] == [("0.1 against 0.05", None), ("0.2 against 0.05", None),   # seed 4 not done at 0.05
                             ("0.2 against 0.1", None)]                                 # nor at 0.1
    assert step_checks.timed(None, cyc, WORDS)["rows"] is None


def test_the_timed_check_names_the_default_s_case_and_what_moved_outside_the_scatter():
    from liqdem.studies import step_checks
    uc3 = _one_test("UC3", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[0.80, 0.80, 0.80], [0.82, 0.82, 0.82], [0.81, 0.81, 0.81]], "void_ratio_before_shear")
    cyc = _one_test("UC1-cyclic", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[0.78, 0.78, 0.78], [0.79, 0.79, 0.79], [0.77, 0.77, 0.77]], "void_ratio_before_shear")
    cyc["initial_liquefaction_cycle"].loc[dict(dt_fraction=0.1)] = [[[14.0], [13.0], [12.0]]]
    cyc["initial_liquefaction_cycle"].loc[dict(dt_fraction=0.05)] = [[[13.0], [14.0], [14.0]]]
    t = step_checks.timed(uc3, cyc, WORDS)
    # N_L 13 at 0.1 against 13.67 ± 0.577 at 0.05: outside; 12 at 0.2 against it: outside too
    assert [(o["dt_fraction"], o["observable"]) for o in t["outside"]] == [(0.1, "n_l"), (0.2, "n_l")]
    assert t["outside"][0]["shift"] == pytest.approx(-2 / 3) and t["outside"][0]["sd"] == pytest.approx(3 ** -0.5)
    assert t["case"] == "not-converged"
    cyc["initial_liquefaction_cycle"].loc[dict(dt_fraction=0.2)] = [[[13.0], [14.0], [14.0]]]
    t = step_checks.timed(uc3, cyc, WORDS)
    assert t["case"] == "converged" and [o["dt_fraction"] for o in t["outside"]] == [0.1]
    uc3["status"].loc[dict(seed=3, dt_fraction=0.05)] = 2
    assert step_checks.timed(uc3, cyc, WORDS)["case"] == "pending"


def test_the_paper_size_check_reads_one_file_with_both_tests_and_counts_its_cases():
    from liqdem.studies import step_checks
    uc3 = _one_test("UC3", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[np.nan, 0.797, 0.792], [np.nan, np.nan, 0.796], [np.nan, np.nan, 0.792]],
                    "void_ratio_before_shear")
    cyc = _one_test("UC1-cyclic", [1, 2, 3], [0.05, 0.1, 0.2],
                    [[np.nan, np.nan, 0.744], [np.nan, np.nan, 0.744], [np.nan, np.nan, 0.743]],
                    "void_ratio_before_shear")
    both = xr.merge([uc3, cyc], join="outer", compat="no_conflicts")
    t = step_checks.timed_paper(both, WORDS)
    assert (t["done"], t["cases"]) == (7, 18)                    # UC3 1 + 3, UC1-cyclic 3 of 9 + 9
    assert t["values"]["timed_paper_uc3_0.1"].text == "1 of 3" and t["values"]["timed_paper_cyclic_0.2"].text == "3 of 3"
    assert t["case"] == "pending" and [v for _, v in t["verdicts"]] == [None, None, None]
    assert [r[0] for r in t["rows"]] == ["0.05", "0.1", "0.2"]
    none = step_checks.timed_paper(None, WORDS)
    assert none["rows"] is None and (none["done"], none["cases"]) == (0, 0)


def test_the_paper_size_seed_table_gives_each_finished_case_and_dashes_the_rest():
    dims = ("test", "seed", "scale", "dt_fraction")
    shape = (2, 2, 1, 2)                                  # UC3 and UC1-cyclic, seeds 1-2, factors 0.1 and 0.2
    st = np.full(shape, 2, np.int8)
    st[0, 0, 0, 0] = st[1, 0, 0, 0] = st[0, 1, 0, 1] = 0  # done: both tests of seed 1 at 0.1, UC3 of seed 2 at 0.2
    e = np.full(shape, 0.79)
    e[1] = 0.744
    ds = xr.Dataset({"status": (dims, st), "void_ratio_before_shear": (dims, e),
                     "void_ratio_interior_2d50": (dims, e - 0.045), "p_min": (dims, np.full(shape, 33.1e3)),
                     "response": (dims, np.full(shape, RESPONSES.index("qss_then_dilation"), np.int8)),
                     "initial_liquefaction_cycle": (dims, np.where(np.arange(2)[None, :, None, None] == 0, 16.0, -1.0)
                                                    * np.ones(shape))},
                    coords={"test": ["UC3", "UC1-cyclic"], "seed": [1, 2], "scale": ["paper"], "dt_fraction": [0.1, 0.2]})
    t = step_checks.paper_seeds(ds)
    assert t["header"] == step_checks.PAPER_SEEDS_HEADER
    assert t["rows"] == [["0.1", "1", "0.7900", "0.7450", "Q", "0.331", "0.7440", "0.6990", "16"],
                         ["0.2", "2", "0.7900", "0.7450", "Q", "0.331", "–", "–", "–"]]
    ds["status"][1, 1, 0, 1] = 0                          # seed 2's cyclic test done without liquefying
    assert step_checks.paper_seeds(ds)["rows"][1][-3:] == ["0.7440", "0.6990", "none"]
    ds.attrs["campaign_spec"] = '{"overrides": {"p0_kpa": 200}}'
    assert step_checks.paper_seeds(ds)["rows"][0][5] == "0.166"       # p'min over the campaign's own p'0
    assert step_checks.paper_seeds(None)["rows"] is None
