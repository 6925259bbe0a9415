"""The flow boundary fit and the μ_prep interpolation of the rolling-scale rule (book/campaigns/rolling_scale.md)."""

import math

import numpy as np
import pytest

from liqdem.studies.flow_boundary import fit, mu_prep_for, pick_scale


def test_the_fit_recovers_the_boundary_and_width_of_a_known_logistic():
    rng = np.random.default_rng(4)
    e = rng.uniform(0.70, 0.80, 4000)
    p = 1.0 / (1.0 + np.exp(-(e - 0.745) / 0.006))
    b = fit(e, rng.uniform(size=e.size) < p)
    assert b.inside and b.e_b == pytest.approx(0.745, abs=1e-3) and b.w == pytest.approx(0.006, rel=0.15)


def test_separated_cases_give_the_middle_of_the_gap():
    b = fit([0.72, 0.73, 0.74, 0.76, 0.78], [False, False, False, True, True])
    assert (b.e_b, b.w, b.side, b.n, b.n_flow) == (pytest.approx(0.75), 0.0, "", 5, 2)


def test_all_or_none_flowing_is_beyond_the_sweep_on_its_side():
    assert fit([0.7, 0.8], [True, True]).side == "below" and math.isnan(fit([0.7, 0.8], [True, True]).e_b)
    assert fit([0.7, 0.8], [False, False]).side == "above"
    assert fit([np.nan, 0.75, 0.76], [True, False, True]).n == 2          # NaN e left out


def test_mu_prep_is_interpolated_between_its_bracket_and_never_extrapolated():
    mu, e = [0.16, 0.21, 0.26, 0.31], [0.78, 0.80, 0.82, 0.84]
    assert mu_prep_for(mu, e, 0.81) == pytest.approx(0.235)
    assert mu_prep_for(mu, e, 0.80) == pytest.approx(0.21)
    assert math.isnan(mu_prep_for(mu, e, 0.85)) and math.isnan(mu_prep_for(mu, e, 0.77))
    assert mu_prep_for([0.31, 0.16, 0.21], [0.84, 0.78, np.nan], 0.81) == pytest.approx(0.235)   # order, NaN


def test_the_scale_is_where_the_boundary_crosses_the_middle_of_the_band_in_log_s():
    from liqdem.studies.flow_boundary import Boundary
    rows = [{"s": s, "interior": Boundary(e, 0.0, "", 12, 6)} for s, e in ((0.25, 0.73), (1.0, 0.75))]
    got = pick_scale(rows, (0.726, 0.734))        # middle 0.730: at s = 0.25
    assert got["s"] == pytest.approx(0.25)
    got = pick_scale(rows, (0.738, 0.742))        # middle 0.740: halfway in log s: sqrt(0.25 * 1.0)
    assert got["s"] == pytest.approx(0.5)
    none = pick_scale(rows, (0.76, 0.77))
    assert math.isnan(none["s"]) and "below" in none["why"]


def test_denser_cases_flowing_more_often_have_no_boundary():
    b = fit([0.70, 0.71, 0.72, 0.73, 0.74, 0.75], [True, True, False, True, False, False])
    assert b.side == "reversed" and math.isnan(b.e_b)


def _map_file():
    import xarray as xr
    from liqdem.claims.responses import RESPONSES
    seeds, mus, scales = [1, 2], [0.16, 0.26], [0.25, 1.0]
    shape = (1, 2, 1, 2, 2)
    e = np.array([[0.78, 0.82], [0.79, 0.83]])[None, :, None, :, None].repeat(2, axis=4)
    flows, dil = RESPONSES.index("flows"), RESPONSES.index("dilates")
    resp = np.full(shape, dil, np.int8)
    resp[0, :, 0, 1, :] = flows                       # the looser μ_prep flows at both s
    status = np.zeros(shape, np.int8)
    status[0, 1, 0, 0, 1] = 2                          # one case not done
    dims = ("test", "seed", "scale", "mu_prep", "rolling_limit_scale")
    ds = xr.Dataset({"void_ratio_before_shear": (dims, e), "void_ratio_interior_2d50": (dims, e - 0.06),
                     "response": (dims, resp), "status": (dims, status)},
                    coords={"test": ["UC3"], "seed": seeds, "scale": ["quick"], "mu_prep": mus,
                            "rolling_limit_scale": scales})
    return ds, scales


def test_map_rows_read_a_campaign_file_per_scale():
    from liqdem.studies.flow_boundary import map_rows
    ds, scales = _map_file()
    rows = map_rows(ds)
    assert [r["s"] for r in rows] == scales
    assert rows[0]["interior"].e_b == pytest.approx(0.5 * (0.73 + 0.76)) and rows[0]["interior"].n == 4
    assert rows[1]["interior"].n == 3 and rows[1]["per_mu_prep"][0]["done"] == 1
    assert rows[0]["per_mu_prep"][1] == {"mu_prep": 0.26, "e": pytest.approx(0.825),
                                         "e_interior": pytest.approx(0.765), "done": 2, "flowed": 2}


def test_the_fit_does_not_depend_on_the_order_of_the_cases():
    """Exactly rounded sums: the same boundary bit for bit whatever order the cases come in."""
    e = np.array([0.74, 0.75, 0.752, 0.755, 0.757, 0.76, 0.762, 0.77, 0.745, 0.765])
    y = np.array([0, 0, 1, 0, 1, 0, 1, 1, 0, 1], bool)
    ref = fit(e, y)
    assert ref.inside and ref.w > 0
    for k in range(5):
        perm = np.random.default_rng(k).permutation(e.size)
        got = fit(e[perm], y[perm])
        assert (got.e_b, got.w) == (ref.e_b, ref.w)


def _prep_file(test, seeds, mus, scales, e, status=None):
    import xarray as xr
    e = np.asarray(e, float)
    st = np.zeros(e.shape, np.int8) if status is None else status
    dims = ("test", "seed", "scale", "mu_prep", "rolling_limit_scale")
    return xr.Dataset({"void_ratio_before_shear": (dims, e), "status": (dims, st)},
                      coords={"test": [test], "seed": seeds, "scale": ["quick"], "mu_prep": mus,
                              "rolling_limit_scale": scales})


def test_mu_prep_per_scale_brackets_a_target_with_an_added_denser_sweep_point():
    from liqdem.studies.flow_boundary import mu_prep_per_scale, seed_mean_e
    # the map: μ_prep 0.16 / 0.21 at s = 0.6, seeds 1-2, seed means 0.79 / 0.80
    sweep = _prep_file("UC3", [1, 2], [0.16, 0.21], [0.6], np.array([[0.785, 0.795], [0.795, 0.805]])[None, :, None, :, None])
    # the addition: μ_prep 0.11, seed mean 0.77 (one seed not done)
    status = np.zeros((1, 3, 1, 1, 1), np.int8)
    status[0, 2] = 2
    dense = _prep_file("UC1", [1, 2, 3], [0.11], [0.6], np.array([0.765, 0.775, 0.9])[None, :, None, None, None], status)
    assert seed_mean_e(dense) == {0.6: {0.11: pytest.approx(0.77)}}
    alone = mu_prep_per_scale([sweep], {"UC1": 0.78, "UC3": 0.795})
    assert math.isnan(alone[0.6]["UC1"]) and alone[0.6]["UC3"] == pytest.approx(0.185)
    both = mu_prep_per_scale([sweep, dense], {"UC1": 0.78, "UC3": 0.795})
    assert both[0.6]["UC1"] == pytest.approx(0.135) and both[0.6]["UC3"] == pytest.approx(0.185)


def test_the_band_is_the_seed_mean_of_the_done_samples_per_test():
    import xarray as xr
    from liqdem.studies.flow_boundary import band
    e_i = np.array([[0.73, 0.74, 0.75], [0.74, 0.745, 0.76]])[:, :, None]
    status = np.zeros(e_i.shape, np.int8)
    status[1, 2, 0] = 2                                   # UC3 seed 3 not done
    dims = ("test", "seed", "scale")
    ds = xr.Dataset({"void_ratio_interior_2d50": (dims, e_i), "void_ratio_before_shear": (dims, e_i + 0.05),
                     "status": (dims, status)}, coords={"test": ["UC2", "UC3"], "seed": [1, 2, 3], "scale": ["paper"]})
    b = band(ds)
    assert b["UC2"]["e_interior"] == pytest.approx(0.74) and b["UC2"]["seeds"] == [1, 2, 3]
    assert b["UC3"]["e_interior"] == pytest.approx(0.7425) and b["UC3"]["seeds"] == [1, 2]
    assert b["UC3"]["e"] == pytest.approx(0.7925)


def test_the_rule_outcome_reads_the_band_from_its_file_and_finds_no_scale_when_all_lie_above(capsys):
    import xarray as xr
    from liqdem.studies.flow_boundary import rule_outcome
    ds, _ = _map_file()                                  # interior boundaries 0.745 at both s
    dims = ("test", "seed", "scale")
    e_i = np.array([[0.70, 0.71], [0.72, 0.73]])[:, :, None]
    bd = xr.Dataset({"void_ratio_interior_2d50": (dims, e_i), "void_ratio_before_shear": (dims, e_i + 0.05),
                     "status": (dims, np.zeros(e_i.shape, np.int8))},
                    coords={"test": ["UC2", "UC3"], "seed": [1, 2], "scale": ["paper"]})
    out = rule_outcome(ds, bd)
    assert out["edges"] == (pytest.approx(0.705), pytest.approx(0.725))
    assert math.isnan(out["pick"]["s"]) and "above" in out["pick"]["why"] and out["other_reading"] == []


def test_the_rule_reads_several_map_files_and_refuses_one_scale_twice(tmp_path):
    import xarray as xr
    from liqdem.studies.flow_boundary import main, rule_outcome
    strong, _ = _map_file()                              # s = 0.25 and 1.0: interior boundaries 0.745
    weak = strong.assign_coords(rolling_limit_scale=[0.05, 0.1])
    weak["void_ratio_interior_2d50"] = weak["void_ratio_interior_2d50"] - 0.03
    # interior boundaries: 0.745 at s = 0.25, 0.74 at 1.0 (a case not done), 0.715 at 0.05, 0.71 at 0.1
    dims = ("test", "seed", "scale")
    e_i = np.array([[0.72, 0.72], [0.74, 0.74]])[:, :, None]                          # middle 0.73
    bd = xr.Dataset({"void_ratio_interior_2d50": (dims, e_i), "void_ratio_before_shear": (dims, e_i + 0.05),
                     "status": (dims, np.zeros(e_i.shape, np.int8))},
                    coords={"test": ["UC2", "UC3"], "seed": [1, 2], "scale": ["paper"]})
    out = rule_outcome([strong, weak], bd)
    assert [r["s"] for r in out["rows"]] == [0.05, 0.1, 0.25, 1.0]
    # the middle 0.73 between e_b 0.71 at s = 0.1 and 0.745 at s = 0.25, linear in ln s
    assert out["pick"]["s"] == pytest.approx(0.1 * 2.5 ** ((0.73 - 0.71) / 0.035), rel=1e-9)
    assert math.isnan(rule_outcome(strong, bd)["pick"]["s"])
    with pytest.raises(ValueError, match="same rolling_limit_scale"):
        rule_outcome([strong, strong], bd)
    for name, ds in (("a.nc", strong), ("b.nc", weak), ("band.nc", bd)):
        ds.to_netcdf(tmp_path / name)
    assert main([str(tmp_path / "a.nc"), str(tmp_path / "b.nc"), str(tmp_path / "band.nc")]) == 0
