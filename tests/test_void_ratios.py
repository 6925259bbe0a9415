"""The preparation chapter's tables and numbers (liqdem.studies.void_ratios, preparation_rate,
paper_preparation) on hand-made samples and on the committed campaign files."""

import json

import numpy as np
import pytest
import xarray as xr

from liqdem import presets
from liqdem.studies import paper_preparation as pp
from liqdem.studies import paper_size as ps
from liqdem.studies import preparation_checks as pc
from liqdem.studies import preparation_rate, void_ratios as vr
from liqdem.studies.sources import beyond_dir, load_beyond

E = {"UC1": 0.75, "UC2": 0.79, "UC3": 0.80}


def _sample(s, boundary="walls"):
    stages = [{"name": "compression_low", "steps": 100, "p": 20e3, "void_ratio": E[s] + 0.01,
               "unbalanced_force_ratio": 5e-5, "converged": True},
              {"name": "compression_high", "steps": 50, "p": 100.4e3, "void_ratio": E[s],
               "unbalanced_force_ratio": 2e-4, "converged": False}]
    key = {"preparation": {"mu_prep": 0.15, "initial_solid_fraction": 0.45, "boundary": boundary},
           "material": {"rolling": {"lever_arm": "contact_radius"}}}
    return xr.Dataset({"radius": ("particle", np.full(10, 0.086e-3))},
                      attrs={"void_ratio": E[s], "n_particles": 10, "preparation_stages": json.dumps(stages),
                             "preparation_key": json.dumps(key)})


SAMPLES = {s: _sample(s) for s in E}
HIST = {"UC1": xr.Dataset(attrs={"scale": "quick"})}


def _ensemble(e_by_test, seeds=(1, 2)):
    tests = ["UC1", "UC2", "UC3", "UC1-cyclic"]
    v = np.array([e_by_test.get(t, [np.nan] * len(seeds)) for t in tests], float)
    return xr.Dataset({"void_ratio_before_shear": (("test_all", "seed"), v)},
                      coords={"test_all": tests, "seed": list(seeds)})


def test_headline_reads_the_build_and_the_paper_size_means():
    t = presets.TARGET_VOID_RATIO
    paper = _ensemble({"UC1": [t["UC1"] - 0.002, t["UC1"] + 0.004], "UC2": [t["UC2"]] * 2, "UC3": [t["UC3"] + 0.02] * 2})
    got = vr.headline(SAMPLES, HIST, paper)
    h = got["values"]
    assert repr(h["p_e_build"]) == "0.750 / 0.790 / 0.800" and h["p_n"] == 10 and repr(h["p_scale"]) == "quick"
    assert repr(h["p_e_paper"]) == f"{t['UC1'] + 0.001:.3f} / {t['UC2']:.3f} / {t['UC3'] + 0.02:.3f}"
    assert repr(h["p_n_seeds"]) == "2"
    assert h["p_worst"] == pytest.approx(0.02) and got["verdict"] == "not reproduced"
    close = vr.headline(SAMPLES, HIST, _ensemble({s: [t[s] + 0.005] * 2 for s in ("UC1", "UC2", "UC3")}))
    assert close["values"]["p_worst"] == pytest.approx(0.005) and close["verdict"] == "reproduced"
    assert repr(h["p_mu_paper"]) == "0.12 / 0.18 / 0.20"  # the paper's two decimals
    assert repr(h["p_mu_used"]) == "–" and repr(h["p_e_interior"]) == "–" and repr(h["p_closest"]) == "–"
    assert repr(vr.headline(SAMPLES, HIST, paper, {"a": 0.03, "b": 0.021})["values"]["p_closest"]) == "0.021"
    assert repr(vr.headline(SAMPLES, HIST, paper, {"a": 0.0200183})["values"]["p_closest"]) == "0.020"


def test_the_box_states_the_calibrated_mu_prep_and_the_interior_of_the_committed_paper_size_ensemble():
    paper = load_beyond("paper_size_default.nc")
    got = vr.headline(SAMPLES, HIST, paper)
    h = got["values"]
    used = json.loads(paper.attrs["config_mu_prep"])
    assert repr(h["p_mu_used"]) == " / ".join(f"{used[s][0]:g}" for s in ("UC1", "UC2", "UC3"))
    inner = paper["void_ratio_interior_before_shear"]
    assert repr(h["p_e_interior"]) == " / ".join(f"{float(inner.sel(test_all=s).mean()):.3f}" for s in ("UC1", "UC2", "UC3"))
    assert got["verdict"] == "reproduced" and repr(h["p_tol"]) == "0.01" and repr(h["p_e_target"]) == "0.745 / 0.783 / 0.792"


def test_headline_without_all_three_samples_decides_nothing():
    for paper in (None, _ensemble({"UC1": [0.74, 0.75]})):
        got = vr.headline(SAMPLES, HIST, paper)
        h = got["values"]
        assert repr(h["p_e_paper"]) == "–" and np.isnan(h["p_worst"]) and got["verdict"] is None


def test_stage_rows_and_reached(monkeypatch):
    rows = vr.stage_rows(SAMPLES)
    assert len(rows) == 6 and len(rows[0]) == len(vr.STAGE_HEADER)
    assert rows[1] == ["UC1", "compression_high", 50, "100.40", "0.7500", "2.0e-04", "NO"]
    monkeypatch.setattr(vr, "interior_void_ratio", lambda ds: 0.70 if ds.attrs["void_ratio"] < 0.8 else np.nan)
    rows, values = vr.reached(SAMPLES, HIST)
    assert rows[0][4:] == ["0.7500", "0.7000", f"{presets.TARGET_VOID_RATIO['UC1']:.3f}",
                           f"{0.75 - presets.TARGET_VOID_RATIO['UC1']:+.4f}"]
    assert rows[2][5] == "–"
    assert values["e_UC2"] == 0.79 and values["de_UC3"] == pytest.approx(0.80 - presets.TARGET_VOID_RATIO["UC3"])
    assert repr(values["prep_boundary"]) == "walls" and repr(values["prep_lever_arm"]) == "contact_radius"
    assert rows[2][1] == "0.20"  # the paper's μ_prep of UC3 to its two decimals
    cal = presets.CALIBRATIONS[("walls", "contact_radius")]["row"]
    assert repr(values["prep_cal_scale"]) == cal["scale"] and values["prep_cal_seeds"] == len(cal["seeds"])


def test_compressions_and_mass_passing():
    assert vr.compressions(SAMPLES)["UC3"] == [("compression_low", 0.81), ("compression_high", 0.80)]
    s = xr.Dataset({"radius": ("p", [2.0, 1.0])})            # diameters 2 and 4: masses 8 and 64
    d, mass, number = vr.mass_passing(s)
    np.testing.assert_allclose(d, [2.0, 4.0])
    np.testing.assert_allclose(mass, [8 / 72, 1.0])
    np.testing.assert_allclose(number, [0.5, 1.0])
    assert vr.mass_medians(SAMPLES)["d50_UC1"] == pytest.approx(0.172)


def test_paper_walls_rows_group_by_lever_arm_and_sample():
    n = 4
    checks = xr.Dataset({"group": ("run", ["paper_walls", "paper_walls", "rate", "paper_walls"]),
                         "sample": ("run", ["UC1", "UC1", "UC1", "UC3"]), "lever_arm": ("run", ["radius"] * n),
                         "seed": ("run", [1, 2, 1, 1]), "void_ratio": ("run", [0.74, 0.76, 0.9, 0.8]),
                         "void_ratio_interior": ("run", [0.70, 0.72, 0.9, 0.77]),
                         "preparation_wall_s": ("run", [60.0, 120.0, 1.0, 30.0])})
    rows = vr.paper_walls_rows(checks)
    assert rows[0] == ["UC1", "radius", "1, 2", "0.7500 [0.7400–0.7600]", "0.7100",
                       f"{presets.TARGET_VOID_RATIO['UC1']:.3f}", f"{0.75 - presets.TARGET_VOID_RATIO['UC1']:+.4f}", "1.5"]
    assert [r[0] for r in rows] == ["UC1", "UC3"]
    assert vr.paper_walls_rows(checks.isel(run=[2])) is None and vr.paper_walls_rows(None) is None


def test_rate_check_of_the_committed_file_matches_its_pairs():
    checks = load_beyond("preparation_checks.nc")
    r = preparation_rate.check(checks)
    pairs = pc.rate_pairs(checks)
    assert len(r["pairs"]) == len(pairs) and all(len(x) == len(preparation_rate.PAIR_HEADER) for x in r["pairs"])
    worst = max(abs(p["de"]) for p in pairs if p["boundary"] == "periodic")
    assert repr(r["values"]["rate_periodic"]) == f"{worst:.4f}"
    w = pc.worst_mean_shift(pc.seed_mean_changes(pairs), "walls")
    assert r["within"]["rate_mean_walls_ok"] == (w < pc.RATE_BOUND)
    assert r["reading"] in ("rate-free", "rate-dependent")
    seeds = sorted({k for g in pc.seed_mean_changes(pairs) for k in g["seeds"]})
    assert r["n_seeds"] == len(seeds)
    assert repr(r["values"]["rate_bound"]) == f"{pc.RATE_BOUND:g}" and repr(r["values"]["rate_cloud"]) == f"{presets.STUDY_CLOUD:g}"
    assert vr.paper_walls_seeds(checks) == 3 and vr.paper_walls_seeds(None) is None
    empty = preparation_rate.check(None)
    assert empty["pairs"] is None and empty["reading"] == "not run"
    assert empty["values"]["rate_walls"] is None and empty["within"]["rate_mean_walls_ok"] is None
    assert empty["trend"] is None and empty["n_seeds"] == 0


def test_pair_and_group_rows_lay_out_the_shifts():
    p = {"sample": "UC1", "boundary": "walls", "seed": 1, "inertial_number": 1e-3, "de": 0.002,
         "e": {1.0: 0.75, 0.5: 0.752, 0.25: 0.751}, "e_interior": {1.0: 0.7, 0.5: 0.71, 0.25: 0.72},
         "steps_low": {1.0: 100, 0.5: 200, 0.25: 400}}
    row = preparation_rate.pair_rows([p])[0]
    assert row[6:] == ["+0.0020", "0.7510 (-0.0010)", "0.7000 → 0.7100 → 0.7200", "100 → 200 → 400"]
    g = {"sample": "UC1", "boundary": "walls", "seeds": [1, 2], "scatter": 0.003,
         "shift": {0.5: 0.001}, "sem": {0.5: 0.0005}}
    rows = preparation_rate.group_rows({False: [g], True: []})
    assert rows == [["UC1", "walls", 2, "0.0030", "+0.0010 ± 0.0005", "–", "–", "–", "–"]]


def test_the_paper_size_preparation_against_the_committed_files():
    runs = ps.load(beyond_dir())
    curve, big = runs["phi0"], runs["phi0_paper"]
    rows, flow = pp.phi0_rows(curve)
    assert len(rows) == 3 * curve.sizes["initial_solid_fraction"]
    assert flow["flows"] == any("F" in r[-1] for r in rows if r[1] == "UC3")
    rows, v = pp.at_paper_size(curve, big)
    g = big["void_ratio_before_shear"].sel(seed=1, scale="paper")
    lo = float(g["initial_solid_fraction"].min())
    assert v["lo_phi"] == lo and v["lo_uc1"] == float(g.sel(test="UC1", initial_solid_fraction=lo))
    assert v["hi_spread"] == pytest.approx(v["hi_uc3"] - v["hi_uc1"])
    assert len(rows) == 2 * big.sizes["initial_solid_fraction"]
    assert repr(v["paper_uc3_max"]).startswith(f"{float(g.sel(test='UC3').max()):.3f}")
    rows, r = pp.rest_rows(curve, runs["rest"], runs["steps"])
    assert len(rows) == 2 * (2 + runs["rest"].sizes["rest_speed_ratio"]) and rows[0][-1] == "–"
    lo_steps = min(np.nanmin(runs["rest"]["rearrangement_steps"].values),
                   np.nanmin(curve["rearrangement_steps"].sel(initial_solid_fraction=0.4).values))
    assert repr(r["rest_steps"]).startswith(f"{lo_steps:,.0f} to ")
    c = pp.phi0_curves(curve)
    assert len(c["phi0"]) == len(c["global"]["UC3"]) == len(c["shells"])


def test_the_phi0_profile_is_read_from_the_curve():
    runs = ps.load(beyond_dir())
    curve = runs["phi0"]
    v = {k: repr(x) for k, x in pp.phi0_profile(curve).items()}
    phis = [float(x) for x in curve["initial_solid_fraction"].values]
    assert v["pp_phi0_all"] == pp._list(phis)
    e = {k: curve[f"void_ratio_interior_{k}"].where(curve["status"] == 0).mean("seed") for k in ("2d50", "3d50", "4d50")}
    both = xr.concat(list(e.values()), "inset")
    spread = (both.max("inset") - both.min("inset")).max("test").squeeze()
    assert v["pp_inset_spreads"].split(", ")[0] == f"{float(spread.isel(initial_solid_fraction=0)):.3f}"
    assert v["pp_flat_phi0"] == f"{phis[int(np.argmin(spread.values))]:g}"
    g = curve["void_ratio_before_shear"].where(curve["status"] == 0).mean("seed") - e["3d50"]
    assert v["pp_wall_gaps"].endswith(f" and {float(g.max('test').squeeze().isel(initial_solid_fraction=-1)):.3f}")
    lo, hi = (int(x) for x in v["pp_dense_shell"].split("–"))
    assert 0 <= lo < hi <= curve.sizes["shell"]
    assert {repr(x) for x in pp.phi0_profile(None).values()} == {"–"}


def test_the_tables_headers_name_the_data_they_show():
    runs = ps.load(beyond_dir())
    n = int(runs["phi0_paper"]["n_particles"].max())
    assert pp.paper_header(runs["phi0_paper"])[2] == "global e, " + f"{n:,}".replace(",", " ")
    assert pp.rest_header(runs["phi0"], runs["rest"], runs["steps"])[2] == f"e (mean of {runs['rest'].sizes['seed']} seeds)"
    assert pp.rest_header(runs["phi0"], runs["rest"].isel(seed=[0]), runs["steps"])[2] == "e (seed mean)"
    assert pp.rest_phi0(runs["rest"]) == 0.4 and pp.paper_header(None)[2] == "global e, –"


def test_the_paper_s_preparation_campaigns_are_quoted_from_their_specs(tmp_path):
    from liqdem.campaign.spec import load_spec
    d = beyond_dir().parents[1] / "campaigns"
    v = {k: repr(x) for k, x in pp.campaign_values(d).items()}
    curve = load_spec(d / "paper_size_phi0.yaml").grid
    assert v["pp_phi0_lo"] == f"{min(curve['initial_solid_fraction']):g}" and v["pp_phi0_hi"] == f"{max(curve['initial_solid_fraction']):g}"
    assert v["pp_seeds"] == "1–3" and v["pp_big_phi0"] == "0.3, 0.45 and 0.6" and v["pp_big_seeds"] == "1"
    assert v["pp_rest_ratios"] == "0.25 and 4" and v["pp_rest_phi0"] == "0.4" and v["pp_rest_seeds"] == "1–3"
    assert v["pp_fixed_steps"] == str(presets.PreparationConfig().rearrange_steps)
    for n in pp.CAMPAIGNS:  # a steps campaign that rearranges to rest does not run the fixed steps
        text = (d / f"paper_size_{n}.yaml").read_text()
        (tmp_path / f"paper_size_{n}.yaml").write_text(text.replace("rearrangement: steps", "rearrangement: rest"))
    with pytest.raises(ValueError, match="fixed rearrangement"):
        pp.campaign_values(tmp_path)
    p = {k: repr(x) for k, x in pp.paper_pair().items()}
    assert p == {"pp_paper_pair": "0.745 and 0.792", "pp_paper_spread": "0.047"}


def test_the_compressions_settings_are_the_protocol_s_defaults():
    v = {k: repr(x) for k, x in pp.protocol_values().items()}
    cfg = presets.PreparationConfig()
    assert v["prep_I"] == "1·10⁻³" and v["prep_stress_tol"] == "0.5 %" and v["prep_ufr_tol"] == "1·10⁻⁴"
    rate = cfg.inertial_number * np.sqrt(cfg.p_high / presets.TABLE1.density) / cfg.d50
    assert v["prep_rate_high"] == f"{rate:.0f}" and int(v["prep_rate_low"]) < int(v["prep_rate_high"])


def test_the_paper_size_preparation_without_its_files():
    assert pp.phi0_rows(None) == (None, {"flow_phi0": "", "flows": False})
    rows, v = pp.at_paper_size(None, None)
    assert rows is None and v["offset_g"] is None is v["paper_uc3_max"] and np.isnan(v["lo_phi"])
    assert pp.rest_rows(None, None, None)[0] is None
