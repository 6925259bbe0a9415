"""liqdem.studies.study: the model-form study's rows, distances and choice, on hand-made campaign files."""

import numpy as np
import xarray as xr

from liqdem.studies import study
from liqdem.claims.responses import RESPONSES


def _campaign(arm, e_by_boundary, responses, nl):
    tests, seeds, bounds = ["UC1", "UC2", "UC3", "UC1-cyclic"], [1, 2, 3], ["periodic", "walls"]
    shape = (4, 3, 1, 2, 1)
    e = np.full(shape, np.nan)
    resp = np.full(shape, -1, np.int8)
    n_l = np.full(shape, -1.0)
    for b, eb in enumerate(bounds):
        for t in range(3):
            e[t, :, 0, b, 0] = e_by_boundary[eb][t]
            resp[t, :, 0, b, 0] = RESPONSES.index(responses[t])
        e[3, :, 0, b, 0] = e_by_boundary[eb][0]
        n_l[3, :, 0, b, 0] = nl
    dims = ("test", "seed", "scale", "boundary", "lever_arm")
    return xr.Dataset({"void_ratio_before_shear": (dims, e), "response": (dims, resp),
                       "void_ratio_interior_before_shear": (dims, e - 0.05),
                       "initial_liquefaction_cycle": (dims, n_l), "status": (dims, np.zeros(shape, np.int8))},
                      coords={"test": tests, "seed": seeds, "scale": ["quick"], "boundary": bounds, "lever_arm": [arm]})


def _paper_walls(arm, e, seeds):
    """A preparation_checks table with ``seeds`` paper-scale walled samples of ``arm`` at void ratios ``e``."""
    n = 3 * seeds
    return xr.Dataset({"group": ("run", np.array(["paper_walls"] * n, object)),
                       "lever_arm": ("run", np.array([arm] * n, object)),
                       "sample": ("run", np.array(["UC1", "UC2", "UC3"] * seeds, object)),
                       "void_ratio": ("run", np.array(list(e) * seeds))})


NEAR = {"periodic": [0.746, 0.782, 0.793], "walls": [0.80, 0.85, 0.86]}


def _two_readings(tmp_path, far_walls):
    """contact_radius far from the paper (periodic), overlap near it: their campaign files in ``tmp_path``."""
    far = {"periodic": [0.70, 0.72, 0.73], "walls": far_walls}
    _campaign("contact_radius", far, ["dilates", "flows", "flows"], [5, 6, 7]).to_netcdf(
        tmp_path / "model_form_contact_radius.nc")
    _campaign("overlap", NEAR, ["dilates", "qss_then_dilation", "flows"], [9, 10, -1]).to_netcdf(
        tmp_path / "model_form_overlap.nc")


def test_rows_distances_and_the_closest_row(tmp_path):
    _two_readings(tmp_path, [0.80, 0.85, 0.86])
    ds = study.load(tmp_path)
    assert list(ds["lever_arm"].values) == ["contact_radius", "overlap"]
    checks = _paper_walls("overlap", [0.75, 0.79, 0.80], 3)
    rows = study.rows(ds, checks)
    by = {(r["boundary"], r["lever_arm"]): r for r in rows}
    assert len(rows) == 6 and [r["run"] for r in rows] == [True] * 4 + [False] * 2   # length: no file
    assert all(np.isnan(by[(b, "length")]["distance"]) for b in study.BOUNDARIES)
    ov = by[("periodic", "overlap")]
    assert np.isclose(ov["distance"], np.mean([0.001, 0.001, 0.001]))
    assert ov["response_matches"] == (9, 9) and ov["n_l_within"] == (2, 3) and all(ov["ordered"])
    assert by[("periodic", "contact_radius")]["response_matches"] == (6, 9)
    w = by[("walls", "overlap")]                       # walls: distance at the paper's size
    assert w["distance_scale"] == "paper" and np.isclose(w["distance"], np.mean([0.005, 0.007, 0.008]))
    assert not np.isfinite(by[("walls", "contact_radius")]["distance"])   # no paper-scale samples
    assert study.closest(rows) is ov
    table = study.table_rows(rows)
    assert len(table) == 6 and all(len(t) == len(study.TABLE_HEADER) for t in table)
    assert table[-1][:3] == ["walls", "length", "not run yet"]
    assert "DDD QQQ FFF" in [t[6] for t in table]


def test_a_campaign_of_the_monotonic_tests_only_gives_a_row_without_n_l(tmp_path):
    """A reading whose monotonic tests ran first (no UC1-cyclic column yet) still gives its e,
    responses and distance; N_L is missing, not zero."""
    _campaign("contact_radius", NEAR, ["dilates", "flows", "flows"], [5, 6, 7]).to_netcdf(
        tmp_path / "model_form_contact_radius.nc")
    _campaign("length", NEAR, ["dilates", "qss_then_dilation", "flows"], [9, 9, 9]).sel(
        test=["UC1", "UC2", "UC3"]).to_netcdf(tmp_path / "model_form_length.nc")
    rows = {(r["boundary"], r["lever_arm"]): r for r in study.rows(study.load(tmp_path))}
    ln = rows[("periodic", "length")]
    assert ln["run"] and np.isclose(ln["distance"], 0.001) and ln["response_matches"] == (9, 9)
    assert np.isnan(ln["n_l"]).all() and ln["n_l_within"] == (0, 0)
    assert rows[("periodic", "contact_radius")]["n_l_within"] == (1, 3)     # 7 is within 9 ± 2
    assert "– – –" in [t[7] for t in study.table_rows(list(rows.values()))]
    # a walled row with one paper-scale seed shows its distance but is not ranked
    checks = _paper_walls("length", [0.745, 0.783, 0.792], 1)
    srows = study.rows(study.load(tmp_path), checks)
    w = next(r for r in srows if (r["boundary"], r["lever_arm"]) == ("walls", "length"))
    assert w["paper_scale_seeds"] == 1 and np.isclose(w["distance"], 0.0)
    assert study.closest(srows)["lever_arm"] != "length" or study.closest(srows)["boundary"] != "walls"
    assert "0.000 (paper, 1 seed: not ranked)" in [t[8] for t in study.table_rows(srows)]


def test_counts_runner_up_and_the_other_observables(tmp_path):
    """What the model chapter says beside the table comes from these functions, on hand-made rows."""
    _two_readings(tmp_path, [0.76, 0.80, 0.81])
    mid = {"periodic": [0.736, 0.772, 0.783], "walls": [0.78, 0.84, 0.87]}
    _campaign("length", mid, ["dilates", "qss_then_dilation", "dilates"], [8, 9, 30]).sel(
        test=["UC1", "UC2", "UC3"]).to_netcdf(tmp_path / "model_form_length.nc")
    checks = _paper_walls("overlap", [0.75, 0.79, 0.80], 3)
    rows = study.rows(study.load(tmp_path), checks)
    by = {study.name(r): r for r in rows}
    assert study.counts(rows) == (6, 4)                 # the length campaign has no UC1-cyclic
    assert study.closest(rows) is by["periodic / overlap"]
    assert study.runner_up(rows) is by["walls / overlap"]                      # 0.0067 < periodic / length 0.01
    assert study.runner_up([by["periodic / overlap"]]) is None
    # N_L within 9 ± 2 in most seeds: overlap (9, 10 of 3 seeds, the third never liquefies)
    assert [study.name(r) for r in study.best_on_n_l(rows)] == ["periodic / overlap", "walls / overlap"]
    assert [study.name(r) for r in study.best_on_responses(rows)] == ["periodic / overlap", "walls / overlap"]
    # walled rows not ranked, against a walled best row: per-sample quick-scale Δe
    best = by["walls / overlap"]
    other = study.unranked_walls(rows, best)
    assert [study.name(r) for r, _ in other] == ["walls / contact_radius", "walls / length"]
    d = study.quick_scale_delta(by["walls / contact_radius"], best)
    assert np.allclose(d, [-0.04, -0.05, -0.05])
    assert [study.denser(d) for _, d in other] == [True, False]                # length: +0.01 in UC3
    assert study.denser(None) is None
    assert study.unranked_walls(rows, by["periodic / overlap"]) == []          # a periodic best: not comparable
    assert study.unranked_walls(rows, None) == []


def test_the_default_configuration_is_the_closest_row_of_the_committed_study():
    """presets' default boundary and lever arm are what the study's committed files decide."""
    from liqdem import presets
    from liqdem.studies import figures
    beyond = figures.repo_root() / "book" / "data" / "beyond"
    rows = study.rows(study.load(beyond), xr.load_dataset(beyond / "preparation_checks.nc"))
    best = study.closest(rows)
    assert best is not None
    assert (best["boundary"], best["lever_arm"]) == (presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)
    # no row within ±0.01 of the paper: the reason the default row's μ_prep is calibrated
    assert best["distance"] > 0.01 and (presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM) in presets.CALIBRATIONS


def test_reading_contrast_puts_density_and_n_l_side_by_side(tmp_path):
    _two_readings(tmp_path, [0.80, 0.85, 0.86])
    rows = study.rows(study.load(tmp_path))
    c = study.reading_contrast(rows, "overlap", "contact_radius")
    assert [x["boundary"] for x in c] == ["periodic", "walls"]
    assert np.isclose(c[0]["max_de"], 0.063) and np.isclose(c[1]["max_de"], 0.0)
    assert c[0]["n_l_a"] == "9 10 none" and c[0]["n_l_b"] == "5 6 7"
    assert study.reading_contrast(rows, "length", "contact_radius") == []     # length not run
    by = {study.name(r): r for r in rows}
    assert study.behaviour(by["periodic / overlap"]) == {"matches": (9, 9), "liquefied": 2, "ran": 3, "within": 2}


def test_rows_of_a_calibrated_configuration_from_size_and_campaign_files(tmp_path):
    """The default from the size check's quick scale and another reading from its own campaign file
    come out as rows of the same shape, so the chapter can put them side by side."""
    seeds, scales = [1, 2, 3, 4], ["ci", "quick"]
    e = np.array([0.78, 0.82, 0.83])[:, None, None] + np.zeros((3, 2, 4))
    resp = np.zeros((3, 2, 4), np.float32)
    resp[1], resp[2] = 1, 3                                  # D, Q, F in every seed
    resp[2, 1, 1] = np.nan                                   # a seed whose file had no response
    size = xr.Dataset({"void_ratio_before_shear": (("size_test", "scale", "seed"), e),
                       "void_ratio_interior_before_shear": (("size_test", "scale", "seed"), e - 0.06),
                       "response": (("size_test", "scale", "seed"), resp),
                       "cyclic_initial_liquefaction_cycle": (("scale", "seed"), np.array([[-1.0] * 4, [9, 12, -1, 10]]))},
                      coords={"size_test": ["UC1", "UC2", "UC3"], "scale": scales, "seed": seeds})
    d = study.size_row(size, "walls", "contact_radius")
    assert d["seeds"] == [1, 2, 3] and list(d["n_l"]) == [9, 12, -1] and d["response_UC3"] == ["flows", None, "flows"]
    assert d["response_matches"] == (8, 8) and d["n_l_within"] == (1, 3) and all(d["ordered"])
    assert np.isnan(d["distance"])
    camp = _campaign("length", NEAR, ["dilates", "qss_then_dilation", "flows"], [9, 10, 11]).sel(boundary="walls", drop=True)
    c = study.campaign_row(camp, "walls")
    assert (c["boundary"], c["lever_arm"]) == ("walls", "length") and list(c["n_l"]) == [9, 10, 11]
    assert c["response_matches"] == (9, 9) and np.allclose(c["e_UC2"], 0.85)
    assert len(study.table_rows([d, c])[1]) == len(study.TABLE_HEADER)


def test_n_l_bracket_of_two_readings():
    """The seed mean counts only seeds that liquefied; the paper's 9 is bracketed only strictly."""
    a = {"lever_arm": "contact_radius", "n_l": np.array([15.0, 12.0, -1.0])}
    b = {"lever_arm": "length", "n_l": np.array([5.0, 5.0, 4.0])}
    none = {"lever_arm": "overlap", "n_l": np.array([-1.0, np.nan, -1.0])}
    assert study.mean_n_l(a) == 13.5 and np.isnan(study.mean_n_l(none))
    means, between = study.n_l_bracket([a, b])
    assert between and np.isclose(means["length"], 14 / 3)
    assert not study.n_l_bracket([a, {"lever_arm": "x", "n_l": np.array([10.0])}])[1]   # both above 9
    assert not study.n_l_bracket([a, {"lever_arm": "x", "n_l": np.array([9.0])}])[1]    # 9 itself: not between
    assert study.n_l_bracket([a, b, none])[1]


def test_walls_size_order_compares_the_ranked_walled_rows_at_both_sizes(tmp_path):
    """contact_radius is the denser walled row at quick scale (0.79 vs 0.80 ...); its paper-scale
    samples decide whether it is still the denser one there."""
    _two_readings(tmp_path, [0.79, 0.84, 0.85])
    ds = study.load(tmp_path)
    one = study.rows(ds, _paper_walls("overlap", [0.75, 0.79, 0.80], 3))
    assert study.walls_size_order(one) is None                       # only one walled row ranked

    def both(e_cr):
        checks = xr.concat([_paper_walls("overlap", [0.75, 0.79, 0.80], 3),
                            _paper_walls("contact_radius", e_cr, 3)], dim="run")
        return study.rows(ds, checks)
    kept = study.walls_size_order(both([0.74, 0.78, 0.79]))
    assert kept == {"quick": ["walls / contact_radius", "walls / overlap"],
                    "paper": ["walls / contact_radius", "walls / overlap"], "same": True}
    swapped = both([0.76, 0.80, 0.81])
    assert study.walls_size_order(swapped) == {"quick": ["walls / contact_radius", "walls / overlap"],
                                               "paper": ["walls / overlap", "walls / contact_radius"], "same": False}


def test_seed_span_writes_a_run_of_seeds_as_a_range_and_others_as_a_list():
    from liqdem.studies.figures import seed_span
    assert seed_span([3, 1, 2, 2]) == "1–3" and seed_span([1, 3, 7]) == "1 / 3 / 7"
    assert seed_span([4]) == "4" and seed_span([]) == "–"


def test_the_study_s_cloud_is_what_its_files_ran_at(tmp_path):
    import json
    from pathlib import Path
    from liqdem.presets import STUDY_CLOUD
    beyond = Path(study.__file__).parents[3] / "book" / "data" / "beyond"
    specs = [json.loads(xr.open_dataset(f).attrs["campaign_spec"])["overrides"] for f in beyond.glob("model_form_*.nc")]
    assert study.clouds(beyond) == " / ".join(sorted({f"{s.get('initial_solid_fraction', STUDY_CLOUD):g}" for s in specs}))
    assert study.clouds(tmp_path) == "–"
    for name, over in (("a", {"initial_solid_fraction": 0.5}), ("b", {})):
        xr.Dataset(attrs={"campaign_spec": json.dumps({"overrides": over})}).to_netcdf(tmp_path / f"model_form_{name}.nc")
    assert study.clouds(tmp_path) == " / ".join(f"{x:g}" for x in sorted({0.5, STUDY_CLOUD}))
