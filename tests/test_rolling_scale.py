"""liqdem.studies.rolling_scale: the map's table, N_L per s and the figure, on hand-made and committed files."""

import math

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import flow_boundary, rolling_scale


def _band(e2, e3):
    dims = ("test", "seed", "scale")
    e_i = np.array([e2, e3])[:, :, None]
    return xr.Dataset({"void_ratio_interior_2d50": (dims, e_i), "void_ratio_before_shear": (dims, e_i + 0.05),
                       "status": (dims, np.zeros(e_i.shape, np.int8))},
                      coords={"test": ["UC2", "UC3"], "seed": [1, 2, 3], "scale": ["paper"]})


def _cyclic(s, n_l, status=None):
    v = np.asarray(n_l, float)[None, :, None, None]
    st = np.zeros(v.shape, np.int8) if status is None else np.asarray(status, np.int8)[None, :, None, None]
    dims = ("test", "seed", "scale", "rolling_limit_scale")
    return xr.Dataset({"initial_liquefaction_cycle": (dims, v), "status": (dims, st)},
                      coords={"test": ["UC1-cyclic"], "seed": [1, 2, 3], "scale": ["quick"], "rolling_limit_scale": [s]})


def test_n_l_per_scale_masks_cases_not_done_and_the_median_skips_seeds_without_liquefaction():
    got = rolling_scale.n_l_per_scale([_cyclic(0.25, [5, 7, 6]), _cyclic(1.0, [14, -1, 99], status=[0, 0, 2])])
    assert list(got) == [0.25, 1.0]
    assert got[0.25].tolist() == [5, 7, 6] and got[1.0][:2].tolist() == [14, -1] and math.isnan(got[1.0][2])
    assert rolling_scale.median_n_l(got[0.25]) == 6 and rolling_scale.median_n_l(got[1.0]) == 14
    assert math.isnan(rolling_scale.median_n_l([-1, -1]))


def test_the_map_table_on_the_committed_map():
    from liqdem.studies.sources import repo_root
    m = xr.load_dataset(repo_root() / "book" / "data" / "beyond" / "rolling_scale_map.nc")
    out = flow_boundary.rule_outcome(m, _band([0.73, 0.735, 0.74], [0.74, 0.745, 0.75]))
    mu = flow_boundary.mu_prep_per_scale([m], {"UC1": 0.7846, "UC2": 0.8262, "UC3": 0.8358})
    rows, header = rolling_scale.map_table(out, mu, {0.25: np.array([5.0, -1.0, np.nan])})
    assert len(header) == len(rows[0]) and [r[0] for r in rows] == ["0.25", "0.4", "0.6", "1"]
    assert rows[0][1] == "5 of 12" and rows[0][2] == f"{out['rows'][0]['interior'].e_b:.4f}"
    assert rows[0][6] == "5 none –" and rows[1][6] == "–"
    assert rows[3][5].startswith("beyond / ")                  # UC1's target lies denser than the sweep at s = 1
    fig = rolling_scale.fig_flow_boundary(out)
    assert fig.axes[0].get_xscale() == "log" and fig.axes[0].get_ylabel()
    n_lines = len(fig.axes[0].get_lines())
    fig = rolling_scale.fig_flow_boundary(out, 0.44)         # no s* on this band: only the N_L line is added
    labels = [h.get_label() for h in fig.axes[0].get_lines()]
    assert len(labels) == n_lines + 1 and any("N_L = 9" in x for x in labels)


def test_stage_b_specs_are_valid_campaign_specs_at_the_rules_mu_prep(tmp_path):
    from liqdem.campaign.spec import load_spec
    specs = rolling_scale.stage_b_specs({0.25: {"UC1": 0.17391, "UC3": 0.3}, 1.0: {"UC1": 0.1561}})
    assert sorted(specs) == ["rolling_scale_cyclic_s0p25.yaml", "rolling_scale_cyclic_s1.yaml"]
    for name, text in specs.items():
        (tmp_path / name).write_text(text)
    spec = load_spec(tmp_path / "rolling_scale_cyclic_s0p25.yaml")
    assert spec.n_cases == 3 and spec.grid["mu_prep"] == (0.1739,) and spec.grid["rolling_limit_scale"] == (0.25,)
    assert spec.grid["test"] == ("UC1-cyclic",) and spec.overrides["dt_fraction"] == 0.2
    with pytest.raises(ValueError, match="beyond the sweep at s = 0.6"):
        rolling_scale.stage_b_specs({0.6: {"UC1": math.nan}})


def test_book_values_apply_the_rule_to_the_files_of_a_folder(tmp_path):
    import shutil
    from liqdem.studies.sources import repo_root
    shutil.copy(repo_root() / "book" / "data" / "beyond" / "rolling_scale_map.nc", tmp_path)
    _band([0.73, 0.735, 0.74], [0.74, 0.745, 0.75]).to_netcdf(tmp_path / "rolling_scale_band.nc")
    _cyclic(0.25, [5, 7, 6]).to_netcdf(tmp_path / "rolling_scale_cyclic_s0p25.nc")
    v = rolling_scale.book_values(tmp_path)
    assert v["case"] == "none" and v["values"]["rs_s_star"] == "none"     # every boundary of the map lies above 0.74
    assert v["values"]["rs_middle"] == "0.7400" and v["values"]["rs_band_seeds"] == "1 / 2 / 3"
    assert v["values"]["rs_n_seeds"] == "three" and v["values"]["rs_n_s"] == "four"
    assert v["values"]["rs_n_cases"] == 48 and v["values"]["rs_s_min"] == "0.25"
    assert float(v["values"]["rs_gap"]) > 0 and v["n_l"][0.25].tolist() == [5, 7, 6]
    assert v["values"]["rs_nl_medians"] == "6 at s = 0.25"
    assert v["table"][0][0][6] == "5 7 6" and math.isfinite(v["mu_prep"][0.25]["UC1"])


def test_n_l_crossing_interpolates_in_log_s_and_says_the_side_when_nothing_brackets():
    n_l = {0.25: np.array([5.0, 6, 5]), 0.4: np.array([8.0, 10, 8]), 1.0: np.array([13.0, 12, 11])}
    c = rolling_scale.n_l_crossing(n_l, 9.0)
    assert c["between"] == (0.4, 1.0)
    # median 8 at 0.4 and 12 at 1.0: a quarter of the way in ln s
    assert c["s"] == pytest.approx(0.4 * (1.0 / 0.4) ** 0.25, rel=1e-12)
    low = rolling_scale.n_l_crossing(n_l, 3.0)
    assert math.isnan(low["s"]) and low["between"] is None and low["side"] == "below"
    assert rolling_scale.n_l_crossing(n_l, 20.0)["side"] == "above"
    assert rolling_scale.n_l_crossing({0.4: np.array([9.0, 9, 8])}, 9.0)["s"] == 0.4
    assert math.isnan(rolling_scale.n_l_crossing({}, 9.0)["s"])
    # a seed that did not liquefy (NaN) does not enter the median
    assert rolling_scale.n_l_crossing({0.25: np.array([5.0, np.nan, 7]), 1.0: np.array([11.0, 11, 11])},
                                      9.0)["between"] == (0.25, 1.0)


def test_stage_b_specs_name_their_stage_and_sources_in_the_header():
    specs = rolling_scale.stage_b_specs({0.1: {"UC1": 0.19}}, stage="Stage B' of book/campaigns/rolling_scale_round3.md",
                                        sources="rolling_scale_map_weak.nc")
    (text,) = specs.values()
    assert text.startswith("# Stage B' of book/campaigns/rolling_scale_round3.md at s = 0.1:")
    assert "rolling_scale_map_weak.nc" in text and "mu_prep: [0.1900]" in text and "rolling_limit_scale: [0.1]" in text


def test_the_precheck_interpolates_the_median_n_l_at_s_star_between_its_neighbours():
    n_l = {0.25: np.array([5.0, 6, 5]), 1.0: np.array([13.0, 12, 11])}
    assert math.isnan(rolling_scale.n_l_at(n_l, 0.162))                      # no neighbour below s* yet
    assert rolling_scale.precheck(n_l, 0.162) == {"case": "pending", "n_l": pytest.approx(math.nan, nan_ok=True)}
    assert rolling_scale.precheck(n_l, math.nan)["case"] == "no-s-star"
    assert rolling_scale.n_l_at(n_l, 0.25) == 5
    assert rolling_scale.n_l_at(n_l, 0.5) == pytest.approx(5 + 7 * 0.5, rel=1e-12)   # halfway in ln s
    n_l[0.1] = np.array([3.0, 2, 3])
    got = rolling_scale.precheck(n_l, 0.1 * 2.5 ** 0.5)                       # halfway between 0.1 and 0.25
    assert got["case"] == "fail" and got["n_l"] == pytest.approx(4.0, rel=1e-12)
    n_l[0.1] = np.array([5.0, 6, 5])
    assert rolling_scale.precheck(n_l, 0.162) == {"case": "pass", "n_l": pytest.approx(5.0)}
    assert rolling_scale.precheck(n_l, 0.162, minimum=6)["case"] == "fail"
