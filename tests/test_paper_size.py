"""liqdem.studies.paper_size (the decision rule of book/campaigns/paper_size.md) and
liqdem.studies.outcomes (claims per seed from a compact ensemble file), on hand-made files."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from liqdem.claims.responses import RESPONSES
from liqdem.studies import outcomes
from liqdem.studies import paper_size as ps

SAMPLES = ("UC1", "UC2", "UC3")


def _campaign(e_global, e_i3, responses, phi0=(0.4,), lever_arm="contact_radius", rolling_radius="ri_rj"):
    """A combined file over test × seed × scale × φ0: e and responses per (sample, φ0, seed)."""
    tests = list(SAMPLES)
    shape = (3, 3, 1, len(phi0))
    g = np.zeros(shape)
    i3 = np.zeros(shape)
    resp = np.zeros(shape, np.int8)
    for a, s in enumerate(tests):
        for k in range(len(phi0)):
            g[a, :, 0, k] = e_global[s][k]
            i3[a, :, 0, k] = e_i3[s][k]
            resp[a, :, 0, k] = [RESPONSES.index(x) for x in responses[s][k]]
    dims = ("test", "seed", "scale", "initial_solid_fraction")
    ds = xr.Dataset({"void_ratio_before_shear": (dims, g), "void_ratio_interior_3d50": (dims, i3),
                     "response": (dims, resp), "status": (dims, np.zeros(shape, np.int8))},
                    coords={"test": tests, "seed": [1, 2, 3], "scale": ["quick"], "initial_solid_fraction": list(phi0)})
    ds.attrs["campaign_spec"] = json.dumps({"overrides": {"lever_arm": lever_arm, "rolling_radius": rolling_radius}})
    return ds


PAPER = {"UC1": 0.745, "UC2": 0.783, "UC3": 0.792}
D, Q, F = "dilates", "qss_then_dilation", "flows"


def test_the_rule_prefers_eligible_rows_then_responses_then_the_closest_e():
    near = _campaign({s: [PAPER[s] + 0.004] for s in SAMPLES}, {s: [PAPER[s] - 0.05] for s in SAMPLES},
                     {"UC1": [[D, D, D]], "UC2": [[Q, D, D]], "UC3": [[Q, Q, Q]]})
    far = _campaign({s: [PAPER[s] + 0.03] for s in SAMPLES}, {s: [PAPER[s]] for s in SAMPLES},
                    {"UC1": [[D, D, D]], "UC2": [[Q, Q, Q]], "UC3": [[F, F, F]]}, lever_arm="radius")
    rows = ps.candidates(near) + ps.candidates(far)
    g = ps.rank(rows, "G")
    assert [r["lever_arm"] for r in g] == ["contact_radius", "radius"]          # eligibility first
    assert g[0]["eligible"] and not g[1]["eligible"] and g[0]["score"] == (4, 9)
    i = ps.rank(rows, "I")
    assert [r["lever_arm"] for r in i] == ["radius", "contact_radius"] and i[0]["score"] == (9, 9)
    assert i[0]["deviation"] == pytest.approx(0.0, abs=1e-12)


def test_offsets_carry_a_quick_row_to_the_paper_s_size():
    row = ps.candidates(_campaign({s: [PAPER[s] + 0.04] for s in SAMPLES}, {s: [0.7] for s in SAMPLES},
                                  {s: [[D, D, D]] for s in SAMPLES}))[0]
    assert ps.deviation(row, "G") == pytest.approx(0.04)
    assert ps.deviation(row, "G", {s: 0.04 for s in SAMPLES}) == pytest.approx(0.0, abs=1e-12)
    ranked = ps.rank([row], "G", offsets=lambda r: {s: 0.04 for s in SAMPLES})
    assert ranked[0]["eligible"]


def test_the_yield_rotation_of_the_readings_orders_as_their_caps_and_stiffnesses():
    cr, rs, ln = (ps.yield_rotation(a, "ri_rj") for a in ("contact_radius", "radius", "length"))
    assert ln < cr < rs
    assert ps.yield_rotation("contact_radius", "r_star") == pytest.approx(4 * cr)   # R*² = R_iR_j / 4 for equal grains


def test_stage_3_prunes_only_what_the_quick_scale_already_misses_the_way_the_size_makes_worse():
    row = ps.candidates(_campaign({s: [PAPER[s]] for s in SAMPLES}, {s: [0.7] for s in SAMPLES},
                                  {"UC1": [[D, D, D]], "UC2": [[Q, Q, D]], "UC3": [[Q, Q, Q]]}))[0]
    assert set(ps.pruned(row)) == {"UC3"} and ps.pruned(row)["UC3"] == {"flows": 0, "seeds": 3}
    assert ps.pruned({**row, "n_l": np.array([24.0, 27.0, -1.0])})["UC1-cyclic"]["median_n_l"] == 27.0
    assert "UC1-cyclic" not in ps.pruned({**row, "n_l": np.array([9.0, 11.0, -1.0])})   # median 11: in 9 ± 2
    assert "UC1-cyclic" in ps.pruned({**row, "n_l": np.array([12.0, 12.0, 14.0])})
    one_flows = {**row, "responses": {**row["responses"], "UC3": [Q, F, Q]}}
    assert ps.pruned(one_flows) == {}                    # one quick seed flows: UC3 runs at the paper's size
    assert ps.pruned({**row, "responses": {"UC1": [D, D, D]}}) == {}   # not run at quick: not pruned


def test_median_n_l_counts_a_seed_without_liquefaction_as_the_limit():
    row = {"n_l": np.array([8.0, -1.0, 10.0])}
    assert ps.median_n_l(row, 30) == 10.0
    assert math.isnan(ps.median_n_l({"n_l": None}, 30))


def _robustness():
    gam = np.linspace(0.0, 0.3, 301)
    seeds = [1, 2]
    q = np.zeros((3, 2, gam.size))
    p = np.zeros((3, 2, gam.size))
    q[0] = 1e5 + 3e6 * gam                          # UC1 dilates
    p[0] = 1e5 + 1e6 * gam
    q[1] = np.where(gam < 0.03, 3e6 * gam, np.where(gam < 0.08, 9e4 - 6e5 * (gam - 0.03), 6e4 + 5e5 * (gam - 0.08)))
    p[1] = np.where(gam < 0.08, 1e5 - 6e5 * gam, 5.2e4 + 4e5 * (gam - 0.08))
    q[2] = np.where(gam < 0.02, 4e6 * gam, np.maximum(8e4 - 2.0e6 * (gam - 0.02), 500.0))
    p[2] = np.maximum(1e5 - 1.4e6 * gam, 500.0)
    fn = np.broadcast_to(np.linspace(4e-3, 3e-3, gam.size), q.shape).copy()
    cov = np.broadcast_to(np.linspace(0.7, 0.9, gam.size), q.shape).copy()
    ds = xr.Dataset({"rob_q": (("test", "seed", "gamma"), q), "rob_p": (("test", "seed", "gamma"), p),
                     "rob_fn_mean": (("test", "seed", "gamma"), fn), "rob_fn_cov": (("test", "seed", "gamma"), cov),
                     "void_ratio_before_shear": (("test_all", "seed"), np.array([[0.74] * 2, [0.78] * 2, [0.79] * 2,
                                                                                 [0.74] * 2])),
                     "cyc_time": (("seed", "record"), np.full((2, 4), np.nan)),
                     "cyc_initial_liquefaction_cycle": (("seed",), np.array([9.0, np.nan])),
                     "claim_outcome": (("seed", "claim"), np.array([[2, 0], [1, -1]], np.int8))},
                    coords={"test": list(SAMPLES), "test_all": list(SAMPLES) + ["UC1-cyclic"], "seed": seeds,
                            "gamma": gam, "claim": ["UC1-cyclic-force-trends", "fn-tracks-p-over-Z"]})
    for v in ("q", "p", "fn_mean", "fn_cov", "cycle"):
        ds[f"cyc_{v}"] = (("seed", "record"), np.full((2, 4), np.nan))
    ds["cyc_double_amplitude_strain"] = (("seed", "cycle_number"), np.full((2, 3), np.nan))
    return ds


def test_responses_and_claims_are_decided_again_from_the_stored_curves():
    ds = _robustness()
    assert outcomes.responses(ds) == {"UC1": [D, D], "UC2": [Q, Q], "UC3": [F, F]}
    assert outcomes.n_l(ds) == [9, None]
    col = outcomes.column(ds)
    assert col["UC1-no-liquefaction"]["reproduced"] == 2 and col["UC1-no-liquefaction"]["source"] == "recomputed"
    assert col["UC3-static-liquefaction"]["reproduced"] == 2
    # a claim the curves cannot decide keeps the file's stored outcomes, marked as such
    assert col["UC1-cyclic-force-trends"]["source"] == "stored" and col["UC1-cyclic-force-trends"]["symbols"] == "✔ ≈"


def test_linear_interpolates_and_extrapolates_along_the_end_segments():
    assert ps.linear(0.45, [0.3, 0.6], [1.0, 4.0]) == pytest.approx(2.5)
    assert ps.linear(0.2, [0.3, 0.4, 0.6], [1.0, 2.0, 3.0]) == pytest.approx(0.0)    # first segment
    assert ps.linear(0.8, [0.3, 0.4, 0.6], [1.0, 2.0, 3.0]) == pytest.approx(4.0)    # last segment
    assert ps.linear(0.5, [0.3, 0.4], [1.0, float("nan")]) == 1.0
    assert math.isnan(ps.linear(0.5, [], []))


def test_the_calibrated_phi0_meets_the_paper_s_e_on_the_reading_s_curve_with_its_size_offsets():
    # e_s(φ0) = e_paper,s + 0.02 + 0.1 (φ0 − 0.4): every sample on target at φ0 = 0.2 without offsets, and
    # at φ0 = 0.4 with offsets of 0.02
    phis = (0.3, 0.5)
    q = _campaign({s: [PAPER[s] + 0.02 + 0.1 * (f - 0.4) for f in phis] for s in SAMPLES},
                  {s: [0.7, 0.7] for s in SAMPLES}, {s: [[D, D, D]] * 2 for s in SAMPLES}, phi0=phis)
    rows = ps.candidates(q)
    free = ps.calibrated_phi0(rows, "G")
    assert free["phi0"] == pytest.approx(0.2) and free["deviation"] == pytest.approx(0.0, abs=1e-9)
    off = {s: (np.array([0.3, 0.6]), np.array([0.02, 0.02])) for s in SAMPLES}
    cal = ps.calibrated_phi0(rows, "G", off)
    assert cal["phi0"] == pytest.approx(0.4) and cal["deviation"] == pytest.approx(0.0, abs=1e-9)
    assert cal["e"]["UC2"] == pytest.approx(PAPER["UC2"])


def test_offset_curves_are_quick_minus_paper_at_the_paper_s_phi0_and_fill_uc2_by_mu_prep():
    quick = _campaign({s: [0.80, 0.82, 0.84] for s in SAMPLES}, {s: [0.7] * 3 for s in SAMPLES},
                      {s: [[D, D, D]] * 3 for s in SAMPLES}, phi0=(0.3, 0.4, 0.6))
    paper = quick.sel(test=["UC1", "UC3"], initial_solid_fraction=[0.3, 0.6]).copy(deep=True)
    paper["void_ratio_before_shear"].loc[{"test": "UC1"}] -= 0.01
    paper["void_ratio_before_shear"].loc[{"test": "UC3"}] -= 0.03
    paper = paper.assign_coords(scale=["paper"])
    off = ps.offset_curves(quick, paper)
    assert list(off["UC1"][0]) == [0.3, 0.6] and off["UC1"][1] == pytest.approx([0.01, 0.01])
    assert off["UC3"][1] == pytest.approx([0.03, 0.03])
    assert off["UC2"][1] == pytest.approx([0.01 + 0.75 * 0.02] * 2)      # μ_prep 0.18 between 0.12 and 0.20


def test_the_screen_s_cyclic_files_give_their_rows_n_l():
    rows = ps.candidates(_campaign({s: [0.75, 0.76] for s in SAMPLES}, {s: [0.7, 0.7] for s in SAMPLES},
                                   {s: [[D, D, D]] * 2 for s in SAMPLES}, phi0=(0.4, 0.6)))
    dims = ("test", "seed", "scale", "initial_solid_fraction")
    cyc = xr.Dataset({"initial_liquefaction_cycle": (dims, np.array([[[[9.0]], [[11.0]], [[-1.0]]]])),
                      "status": (dims, np.zeros((1, 3, 1, 1), np.int8))},
                     coords={"test": ["UC1-cyclic"], "seed": [1, 2, 3], "scale": ["quick"], "initial_solid_fraction": [0.6]})
    cyc.attrs["campaign_spec"] = json.dumps({"overrides": {"lever_arm": "contact_radius", "rolling_radius": "ri_rj"}})
    other = cyc.copy()
    other.attrs["campaign_spec"] = json.dumps({"overrides": {"lever_arm": "radius", "rolling_radius": "ri_rj"}})
    got = ps.with_n_l(rows, [other, cyc])
    assert got[0]["n_l"] is None and list(got[1]["n_l"]) == [9.0, 11.0, -1.0]
    assert ps.median_n_l(got[1], 30) == 11.0                    # the seed that did not liquefy counts as 30


def test_an_ensemble_file_is_a_row_the_rule_ranks_beside_the_campaign_rows():
    ds = _robustness()
    ds.attrs.update(config_lever_arm='["length"]', config_initial_solid_fraction="[0.45]")
    row = ps.ensemble_row(ds)
    assert (row["lever_arm"], row["rolling_radius"], row["phi0"], row["scale"]) == ("length", "ri_rj", 0.45, "paper")
    assert row["responses"] == {"UC1": [D, D], "UC2": [Q, Q], "UC3": [F, F]}
    assert row["n_l"].tolist() == [9.0, -1.0]                       # the second seed did not liquefy
    assert row["e"]["UC3"]["global"].tolist() == [0.79, 0.79] and np.isnan(row["e"]["UC3"]["3d50"]).all()
    assert ps.matches(row) == (6, 6)
    far = ps.candidates(_campaign({s: [PAPER[s] + 0.02] for s in SAMPLES}, {s: [0.7] for s in SAMPLES},
                                  {"UC1": [[D, D, D]], "UC2": [[Q, Q, Q]], "UC3": [[F, F, F]]}))[0]
    assert [r["lever_arm"] for r in ps.rank([far, row], "G")] == ["length", "contact_radius"]   # eligible first


def test_the_size_change_of_a_row_is_its_e_shift_and_how_its_responses_move():
    quick = ps.candidates(_campaign({s: [PAPER[s] + 0.03] for s in SAMPLES}, {s: [0.7] for s in SAMPLES},
                                    {"UC1": [[D, D, D]], "UC2": [[Q, Q, D]], "UC3": [[Q, Q, F]]}))[0]
    paper = ps.candidates(_campaign({s: [PAPER[s]] for s in SAMPLES}, {s: [0.7] for s in SAMPLES},
                                    {"UC1": [[D, D, D]], "UC2": [[D, Q, Q]], "UC3": [[Q, D, F]]}))[0]
    assert ps.same_row(quick, paper)
    got = ps.size_change([(quick, paper)])
    assert got["e_shift"] == pytest.approx([0.03] * 3)
    assert (got["less_loose"], got["same"], got["looser"]) == (2, 6, 1)    # UC2 s1, UC3 s2 less loose; UC2 s3 looser
