"""The tables and numbers of the model chapter (liqdem.studies.model_tables, paper_size_tables), on
hand-made inputs and on the committed files of book/data/beyond/."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from liqdem import presets
from liqdem.params import Material
from liqdem.studies import model_tables, paper_size_tables, study

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"


# --------------------------------------------------------------------------- the contact_radius lever arm

def test_the_lever_arm_follows_hertz_from_the_mean_normal_force_of_the_first_snapshot():
    r_star = presets.TABLE1.d50 / 4
    delta = 0.01 * r_star                                   # a chosen overlap: F_n = 4/3 E* √R* δ^(3/2)
    fn = 4 / 3 * Material().effective_modulus * math.sqrt(r_star) * delta ** 1.5
    uc1 = xr.Dataset({"contact_normal_force": ("contact", [0.5 * fn, 1.5 * fn, 99.0]),
                      "snapshot_offset": ("snapshot", [0, 2, 3])}, attrs={"p0": 1e5})
    got = model_tables.contact_radius_lever(uc1)             # the second snapshot's contact is left out
    a = math.sqrt(r_star * delta)
    assert got["fn0_mN"] == pytest.approx(1e3 * fn) and got["p0_kPa"] == 100
    assert got["delta_over_R"] == pytest.approx(0.01) and got["a_over_R"] == pytest.approx(0.1)
    assert got["lr_over_R"] == pytest.approx(12 * a / r_star) and got["lr_over_Rg"] == pytest.approx(6 * a / r_star)
    assert got["ratio_radius"] == pytest.approx(r_star / a) and got["length_over_R"] == pytest.approx(12e-6 / r_star)


# --------------------------------------------------------------------------- the model-form study

def _row(boundary, arm, distance, n_l_within=(0, 3), matches=(5, 9), ran=True):
    e = np.full(3, 0.8)
    return {"boundary": boundary, "lever_arm": arm, "run": ran, "distance": distance, "distance_scale": "quick",
            "paper_scale_seeds": 3, "n_l_within": n_l_within, "response_matches": matches,
            **{f"e_{s}": e for s in study.SAMPLES}, "n_l": np.array([9.0, 10.0, 30.0])}


def test_the_model_form_summary_names_the_closest_row_and_the_best_on_each_observable():
    rows = [_row("periodic", "length", 0.03, (2, 3), (7, 9)), _row("walls", "contact_radius", 0.02),
            _row("walls", "overlap", 0.05, (1, 3), (7, 9))]
    v = model_tables.model_form_values(rows)
    assert (v["mf_rows_done"], v["mf_rows_complete"], v["mf_rows_total"]) == (3, 3, 6)
    assert repr(v["mf_best"]) == "walls / contact_radius" and repr(v["mf_best_distance"]) == "0.020"
    assert v["mf_nl_rows"] == [{"name": "periodic / length", "k": 2, "n": 3}]
    assert [(r["name"], r["k"], r["n"]) for r in v["mf_resp_rows"]] == [("periodic / length", 7, 9), ("walls / overlap", 7, 9)]
    assert repr(v["mf_rows_total_words"]) == "six"
    assert model_tables.default_and_near(rows) == {"best_is_default": True, "default": "walls / contact_radius",
                                                   "near": [], "e_tol": 0.01}           # no e_mean_for_distance
    assert model_tables.default_and_near([])["best_is_default"] is None
    none = model_tables.model_form_values([])
    assert none["mf_best"] is None and none["mf_nl_rows"] == []
    assert model_tables.default_and_near([_row("periodic", "length", 0.01)])["best_is_default"] is False
    near = {**_row("walls", "length", 0.004), "e_mean_for_distance": {"UC1": 0.75, "UC2": 0.78, "UC3": 0.80}}
    far = {**_row("walls", "overlap", 0.004), "e_mean_for_distance": {"UC1": 0.75, "UC2": 0.78, "UC3": 0.81}}
    assert model_tables.default_and_near([near, far])["near"] == ["walls / length"]


def test_the_scatter_of_e_between_seeds_at_quick_scale_and_at_the_paper_s_size():
    v = model_tables.e_scatter(xr.load_dataset(BEYOND / "robustness.nc"), paper_size_tables.default_ensemble(BEYOND))
    assert (repr(v["e_sd_quick"]), repr(v["e_sd_paper"])) == ("0.005–0.007", "0.001–0.002")
    assert repr(model_tables.e_scatter(xr.load_dataset(BEYOND / "robustness.nc"), None)["e_sd_paper"]) == "–"


def test_the_committed_model_form_files_were_classified_by_the_earlier_rule():
    earlier = model_tables.classified_earlier(BEYOND)
    assert sorted(earlier) == ["model_form_contact_radius.nc", "model_form_length.nc", "model_form_overlap.nc"]
    assert set(earlier.values()) == {"liqdem.calibration.classify"}


def test_the_calibration_tables_and_the_calibrated_samples_at_the_paper_s_size():
    rec = presets.CALIBRATIONS[("walls", "contact_radius")]
    rows = model_tables.calibration_rows(rec)
    assert [r[0] for r in rows] == ["UC1", "UC2", "UC3"] and rows[0][1] == "0.12" and len(rows[0]) == 6
    assert rows[0][2] == f"{rec['samples']['UC1']['mu_prep']:.4f}" and rows[0][-1] in ("yes", "NO")
    length = model_tables.calibration_rows(presets.CALIBRATIONS[("walls", "length")], rec)
    assert len(length[0]) == 7 and length[0][2] == rows[0][2]      # the default's μ_prep beside
    checks = xr.load_dataset(BEYOND / "preparation_checks.nc")
    source, at_paper = model_tables.calibrated_at_paper_size(checks, None)
    assert source == "checks" and list(at_paper) == ["UC1", "UC2", "UC3"]
    assert model_tables.interior_shift(rec, at_paper) == "UC1 0.690 → 0.685; UC2 0.736 → 0.726; UC3 0.760 → 0.735"
    prow = model_tables.paper_size_rows(at_paper)
    seeds, eg, _ = at_paper["UC2"]
    assert prow[1][:3] == ["UC2", ", ".join(map(str, seeds)), f"{eg.mean():.4f}"]
    assert prow[1][-1] == f"{eg.mean() - 0.783:+.4f}"
    assert model_tables.calibrated_at_paper_size(None, None) == (None, {})


def test_the_ensemble_gives_the_calibrated_samples_where_the_checks_have_none():
    e = np.array([[0.74, 0.78, 0.79, np.nan], [0.75, 0.79, 0.80, np.nan]])
    ds = xr.Dataset({"void_ratio_before_shear": (("seed", "test_all"), e)},
                    coords={"seed": [1, 2], "test_all": ["UC1", "UC2", "UC3", "UC1-cyclic"]})
    source, at_paper = model_tables.calibrated_at_paper_size(None, ds)
    assert source == "ensemble" and at_paper["UC3"][1].tolist() == [0.79, 0.80]
    assert model_tables.paper_size_rows(at_paper)[2][4] == "–"          # no interior in the file


def test_the_calibrated_rows_lose_the_distance_and_the_order_columns():
    rows = [_row("walls", "contact_radius", np.nan)]
    for s in study.SAMPLES:
        rows[0][f"response_{s}"], rows[0][f"e_interior_{s}"] = ["dilates"] * 3, np.full(3, 0.7)
    rows[0]["ordered"] = [False] * 3
    got, header = model_tables.calibrated_table(rows)
    assert header == study.TABLE_HEADER[:8] + ["responses as the paper's"]
    assert len(got[0]) == len(header) and got[0][-1] == "5/9" and got[0][2] == "0.800 [0.800–0.800]"


# --------------------------------------------------------------------------- the paper at its own size

@pytest.fixture(scope="module")
def screen():
    return paper_size_tables.load(BEYOND)


def test_the_rule_sends_two_rows_of_the_committed_screen_to_the_paper_s_size(screen):
    ranked = paper_size_tables.ranking(screen)
    top = [(x["lever_arm"], x["rolling_radius"], x["phi0"]) for x in ranked["G"][:2]]
    assert top == [("contact_radius", "ri_rj", 0.5), ("contact_radius", "r_star", 0.6)]
    rows = paper_size_tables.rank_rows(ranked["G"])
    assert len(rows) == 5 and rows[0][:4] == [1, "contact_radius / ri_rj", "0.50", "no"]
    v = paper_size_tables.screen_values(screen, ranked["G"])
    assert repr(v["ps_screen_best"]) == "27" and repr(v["ps_screen_ei"]) == "0.67–0.70"
    assert repr(v["ps_top2"]) == "contact_radius / ri_rj at φ0 0.50 and contact_radius / r_star at φ0 0.60"
    assert repr(v["ps_screen_rows"]).startswith("contact_radius / r_star at φ0 0.6: 24, 27, > 30; ")
    assert len(paper_size_tables.candidate_rows(screen)[0]) == len(paper_size_tables.CANDIDATE_HEADER)


def test_no_reading_of_the_committed_maps_is_eligible_at_its_best_phi0(screen):
    rows, closest = paper_size_tables.calibrated_phi0(screen)
    assert len(rows) == 2 * len(screen.maps) and paper_size_tables.eligible(closest) == []
    assert f"{min(closest.values()):.3f}" == "0.020"
    sv = paper_size_tables.screen_values(screen, [])
    assert repr(sv["ps_screen_seeds"]) == "three" and repr(sv["ps_screen_seedlist"]) == "1–3"
    assert sv["ps_max_cycles"] == 30 and repr(sv["ps_offset_seeds"]) == "1"
    assert paper_size_tables.eligible({("a", "G"): 0.005, ("a", "I"): 0.02}) == [("a", "G")]


def test_stage_3_of_the_committed_files_keeps_the_default(screen):
    ranked = paper_size_tables.ranking(screen)
    s3 = paper_size_tables.stage3(screen, ranked["G"], paper_size_tables.default_ensemble(BEYOND))
    assert (s3["uc3_letters"], s3["uc3_flows"], s3["premise_holds"]) == ("DQD", 0, True)
    assert {k: v for k, v in s3["moves"].items() if k != "ps3_seeds"} == {
        "ps3_less_loose": 4, "ps3_same": 11, "ps3_looser": 0, "ps3_cases": 15}
    assert repr(s3["moves"]["ps3_seeds"]) == "1–3"
    assert s3["denser"] and f"{min(s3['e_shift']):.3f}–{max(s3['e_shift']):.3f}" == "0.031–0.044"
    assert [(t, label) for t, label, _ in s3["pruned"]] == [
        ("UC1-cyclic", "contact_radius / ri_rj, φ0 0.50"), ("UC3", "contact_radius / r_star, φ0 0.60"),
        ("UC1-cyclic", "contact_radius / r_star, φ0 0.60")]
    assert s3["pick_is_default"] and s3["only_eligible"] and s3["pick"][0]["phi0"] == 0.45
    pv = paper_size_tables.pick_values(s3)
    assert repr(pv["ps3_pick"]) == "contact_radius / ri_rj at φ0 0.45 (the default)"
    assert {k: v for k, v in pv["why"].items() if k != "deviation"} == {
        "others": 2, "eligible": 0, "e_tol": 0.01, "default_eligible": True, "only_eligible": True}
    assert pv["why"]["deviation"] == s3["pick"][0]["deviation"] <= 0.01
    assert paper_size_tables.pick_values({**s3, "pick": []}) == {"ps3_pick": paper_size_tables.Plain("–"), "why": None}
    assert s3["rows"][3][4] == "DDD DDD ···" and s3["rows"][3][6] == "pruned"     # UC3 pruned at the paper's size
    assert s3["rows"][-1][0].startswith("the default: ") and s3["rows"][-1][6] == "17, 17, 17"
    assert paper_size_tables.fmt_n_l(-1) == "> 30" and paper_size_tables.fmt_n_l(12.0) == "12"


def test_counts_are_words_up_to_ten():
    from liqdem.studies import tables
    assert [tables.number(n) for n in (0, 3, 10, 11)] == ["no", "three", "ten", "11"]
    assert [tables.and_list(x) for x in ([], ["a"], ["a", "b"], [1, 2, 3])] == ["", "a", "a and b", "1, 2 and 3"]
    assert [tables.counted(n, "seed", "seeds") for n in (0, 1, 3)] == ["no seeds", "one seed", "three seeds"]
    rows = [{"name": "a", "k": 2, "n": 3}, {"name": "b", "k": 0, "n": 3}]
    assert repr(tables.listing(rows, "{name} ({k} of {n})", "none")) == "a (2 of 3), b (0 of 3)"
    assert repr(tables.listing([], "{name}", "none yet", sep="; ")) == "none yet"


def test_the_rolling_limit_s_numbers_and_the_defaults_the_text_quotes():
    assert model_tables.sci(0.0512) == "5·10⁻²" and model_tables.sci(3.2e-4) == "3·10⁻⁴"
    lever = {"length_over_R": 0.28, "lr_over_R": 1.26}
    v = {k: repr(x) for k, x in model_tables.knob_values(lever).items()}
    assert v == {"s_length": "0.2", "s_lo": "0.05", "s_hi": "5", "theta_radius_rstar": "5·10⁻²",
                 "dt_fraction": "0.2", "wall_servo_gain": "0.5"}


def test_the_time_step_check_found_neither_larger_factor_the_same(tmp_path):
    assert model_tables.dt_tried(BEYOND) == {"tried": ["0.3", "0.4"], "same": [], "case": "none-same"}
    # on dt_convergence.nc alone (no pooled UC3 seeds) 0.3 passes the three-seed rule
    (tmp_path / "dt_convergence.nc").write_bytes((BEYOND / "dt_convergence.nc").read_bytes())
    assert model_tables.dt_tried(tmp_path) == {"tried": ["0.3", "0.4"], "same": ["0.3"], "case": "some-same"}
    assert model_tables.dt_tried(tmp_path / "none") == {"tried": [], "same": [], "case": "not-run"}


def test_the_seeds_the_sentences_name_come_from_the_rows_and_the_records():
    cal = {("walls", "contact_radius"): {"row": {"seeds": [1, 2, 3]}}, ("walls", "length"): {"row": {"seeds": [4, 5]}}}
    v = {k: repr(x) for k, x in model_tables.seed_values([{"seeds": [1, 2]}, {"seeds": [3]}], cal,
                                                          [{"seeds": [1]}, {"seeds": [3]}]).items()}
    assert v == {"mf_seeds": "1–3", "cal_nseeds": "three", "cal_seeds": "1–3", "len_seeds": "4–5",
                 "calrows_seeds": "1 / 3"}
