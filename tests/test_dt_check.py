"""liqdem.dt_check: the time-step convergence verdict, on hand-made campaign files."""

import numpy as np
import pytest
import xarray as xr

from liqdem import dt_check
from liqdem.campaign import RESPONSES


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
    table, header = dt_check.table(rows)
    assert len(header) == len(table[0]) and table[0][-1] == "reference"
    assert table[1][-1] == "same within the seed scatter" and table[1][6] == "14 13 13" and table[1][8] == "0.50"


def test_an_unfinished_factor_has_no_verdict_and_a_missing_reference_is_refused():
    st = np.zeros((2, 3, 1, 2), np.int8)
    st[1, 2, 0, 1] = 2                                     # the third seed's cyclic test at 0.4 not run yet
    ds = _campaign([[0.78, 0.79, 0.80]] * 2, [[0.74, 0.75, 0.76]] * 2, [[15, 12, 13]] * 2, [FLOWS, FLOWS], st)
    c = dt_check.compare(dt_check.rows(ds))
    assert not c[1]["complete"] and c[1]["safe"] is None
    assert dt_check.table(dt_check.rows(ds))[0][1][-1] == "not complete"
    with pytest.raises(ValueError, match="reference 0.3"):
        dt_check.compare(dt_check.rows(ds), reference=0.3)
    st[1, 1, 0, 1] = 1                                     # the second seed's cyclic test at 0.4 failed
    ds = _campaign([[0.78, 0.79, 0.80]] * 2, [[0.74, 0.75, 0.76]] * 2, [[15, 12, 13]] * 2, [FLOWS, FLOWS], st)
    c = dt_check.compare(dt_check.rows(ds))
    assert c[1]["failed"] == 1 and c[1]["safe"] is False
    assert dt_check.table(dt_check.rows(ds))[0][1][-1] == "1 case failed"
