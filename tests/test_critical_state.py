"""The critical state line and the state parameter ψ of the rolling-limit map
(liqdem.studies.critical_state)."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import critical_state as cs
from liqdem.studies.critical_state import end_state, fit_csl


def test_the_line_recovers_a_known_gamma_and_lambda():
    p = np.array([60.0, 120.0, 250.0, 400.0, 800.0])
    got = fit_csl(0.95 - 0.03 * np.log(p), p)
    assert (got.gamma, got.lam, got.n) == (pytest.approx(0.95, abs=1e-12), pytest.approx(0.03, abs=1e-12), 5)
    assert got.rms < 1e-12 and got.e_cs(100.0) == pytest.approx(0.95 - 0.03 * math.log(100.0))
    rng = np.random.default_rng(2)
    p = rng.uniform(50, 1000, 400)
    noisy = fit_csl(0.9 - 0.025 * np.log(p) + rng.normal(0, 0.003, p.size), p)
    assert noisy.gamma == pytest.approx(0.9, abs=3e-3) and noisy.lam == pytest.approx(0.025, abs=6e-4)
    assert noisy.rms == pytest.approx(0.003, rel=0.15)


def test_the_line_leaves_out_bad_points_and_needs_two_pressures():
    got = fit_csl([0.8, 0.7, np.nan, 0.5], [math.e, math.e ** 2, 10.0, -1.0])      # NaN e and p' <= 0 out
    assert (got.gamma, got.lam, got.n) == (pytest.approx(0.9), pytest.approx(0.1), 2)
    assert math.isnan(fit_csl([0.8], [100.0]).lam) and math.isnan(fit_csl([0.8, 0.7], [100.0, 100.0]).gamma)


def test_the_line_does_not_depend_on_the_order_of_the_points():
    rng = np.random.default_rng(7)
    p, e = rng.uniform(50, 900, 30), rng.uniform(0.75, 0.85, 30)
    ref = fit_csl(e, p)
    for k in range(4):
        i = np.random.default_rng(k).permutation(p.size)
        got = fit_csl(e[i], p[i])
        assert (got.gamma, got.lam) == (ref.gamma, ref.lam)


def _history(strain, p, q, e=0.8):
    strain = np.asarray(strain, float)
    return {"axial_strain": strain, "p": np.asarray(p, float), "q": np.asarray(q, float),
            "void_ratio": np.full(strain.size, e), "p_interior": 0.9 * np.asarray(p, float),
            "q_interior": 0.9 * np.asarray(q, float)}


def test_the_end_state_is_the_strain_weighted_mean_of_the_last_two_percent():
    # records every 0.001 up to 0.08, then unevenly spaced in the window [0.08, 0.10]: an arithmetic mean of
    # the records would be pulled toward the densely recorded start
    strain = np.concatenate([np.arange(0.0, 0.08, 0.001), np.linspace(0.08, 0.085, 26), [0.09, 0.095, 0.10]])
    p = 100e3 + 1e6 * strain                     # linear: the mean over [0.08, 0.10] is p at 0.09, 190 kPa
    q = 1.4 * p
    q[strain < 0.0795] = 5e6                     # nothing before the window counts
    st = end_state(_history(strain, p, q))
    assert st.p == pytest.approx(190e3, rel=1e-12) and st.q == pytest.approx(1.4 * 190e3, rel=1e-12)
    assert st.e == pytest.approx(0.8) and st.p_interior == pytest.approx(0.9 * 190e3)
    assert st.eta == pytest.approx(1.4) and st.eta_change == pytest.approx(0.0, abs=1e-12)
    assert st.p_change == pytest.approx(20e3 / 190e3) and st.p_min == pytest.approx(180e3)
    assert st.strain == pytest.approx(0.10) and st.usable and st.why == ""


def test_a_flowing_history_is_not_a_critical_state():
    strain = np.linspace(0.0, 0.04, 41)
    p = 100e3 * np.exp(-strain / 0.006) + 500.0          # p' -> 0: the test stops near 1 kPa
    q = np.minimum(0.3 + 40 * strain, 1.2) * p
    st = end_state(_history(strain, p, q))
    assert not st.usable and "flow" in st.why and st.p_min < cs.P_FLOOR


def test_a_drifting_stress_ratio_or_a_short_test_is_not_a_critical_state():
    strain = np.linspace(0.0, 0.2, 201)
    p = 300e3 + 0 * strain
    eta = 1.2 + 5.0 * np.maximum(strain - 0.18, 0.0)                           # q/p' 1.2 -> 1.3 in the window
    drifting = end_state(_history(strain, p, eta * p))                         # halves 1.225, 1.275: 4 %
    assert not drifting.usable and "q/p'" in drifting.why
    steady = end_state(_history(strain, p, (1.0 + 0.05 * strain) * p))       # 0.1 % change: usable
    assert steady.usable
    short = end_state(_history(strain[:16], p[:16], 1.4 * p[:16]))           # ends at 0.015 < 0.02
    assert not short.usable and "before the window" in short.why


def _write_case(folder, s, mu, seed, strain, p, q, e, commit="abc1234"):
    folder.mkdir(parents=True)
    rolling = {"coefficient": 12.0} if s == 1.0 else {"coefficient": 12.0, "limit_scale": s}
    cfg = {"material": {"rolling": rolling}, "preparation": {"mu_prep": mu}, "seed": seed}
    h = _history(strain, p, q, e)
    ds = xr.Dataset({k: ("record", v) for k, v in h.items()})
    ds.attrs = {"kind": "history", "protocol": "monotonic", "test_id": "UC3", "config": json.dumps(cfg),
                "p0": 100e3, "void_ratio_before_shear": e, "end_reason": "axial_strain_max", "git_commit": commit}
    ds.to_netcdf(folder / "UC3.nc")


def test_the_derived_file_round_trips_through_the_command(tmp_path, capsys):
    cases = tmp_path / "map" / "cases"
    strain = np.linspace(0.0, 0.2, 201)
    _write_case(cases / "a", 0.25, 0.16, 1, strain, np.full(201, 500e3), np.full(201, 700e3), 0.78)
    _write_case(cases / "b", 1.0, 0.31, 2, strain[:30], np.linspace(100e3, 800.0, 30), np.linspace(0, 1e3, 30), 0.86)
    (cases / "c").mkdir()
    xr.Dataset(attrs={"kind": "sample"}).to_netcdf(cases / "c" / "sample.nc")     # not a history: skipped
    out = tmp_path / "derived" / "cs.nc"
    assert cs.main([str(cases), "--out", str(out)]) == 0
    assert "2 cases, 1 usable" in capsys.readouterr().out
    assert [f.name for f in out.parent.iterdir()] == ["cs.nc"]              # no temporary file left
    d = xr.load_dataset(out)
    assert list(d["rolling_limit_scale"].values) == [0.25, 1.0]             # s = 1: the unrecorded default
    assert list(d["mu_prep"].values) == [0.16, 0.31] and list(d["seed"].values) == [1, 2]
    assert list(d["usable"].values) == [1, 0] and "flow" in str(d["why"].values[1])
    assert d["p_end"].values[0] == pytest.approx(500e3) and d["q_end"].values[0] == pytest.approx(700e3)
    assert d["void_ratio_end"].values[0] == pytest.approx(0.78) and d["p_end"].attrs["units"] == "Pa"
    assert d.attrs["source"] == cs.MODULE and d.attrs["cases_git_commit"] == "abc1234"


def _map(scales, mus, seeds, e_int, flows):
    """A combined map file (test × seed × scale × mu_prep × rolling_limit_scale) with the given interior e
    and flowing cases (both indexed [seed, mu_prep, s])."""
    from liqdem.claims.responses import RESPONSES
    dims = ("test", "seed", "scale", "mu_prep", "rolling_limit_scale")
    resp = np.where(flows, RESPONSES.index("flows"), RESPONSES.index("dilates")).astype(np.int8)[None, :, None]
    return xr.Dataset({"void_ratio_interior_2d50": (dims, np.asarray(e_int, float)[None, :, None]),
                       "response": (dims, resp), "status": (dims, np.zeros(resp.shape, np.int8))},
                      coords={"test": ["UC3"], "seed": seeds, "scale": ["quick"], "mu_prep": mus,
                              "rolling_limit_scale": scales})


def test_psi_and_the_flow_boundary_in_psi_on_a_known_line():
    gamma, lam = 0.95, 0.03                          # the line every non-flowing end state lies on
    e_cs100 = gamma - lam * math.log(100.0)          # 0.8118
    scales, mus, seeds = [0.5], [0.16, 0.21, 0.26, 0.31], [1, 2]
    e0 = np.array([[0.78, 0.80, 0.825, 0.84], [0.785, 0.805, 0.83, 0.845]])   # [seed, mu]
    flows = e0 > 0.82                                # flow above e = 0.82: ψ > 0.82 − e_cs100
    rows = []
    for i, seed in enumerate(seeds):
        for j, mu in enumerate(mus):
            if flows[i, j]:
                st = cs.EndState(20e3, 15e3, e0[i, j], 18e3, 13e3, 0.75, -0.1, -2.0, 800.0, 0.03, False, "flow")
            else:
                p = 1e3 * math.exp((gamma - e0[i, j]) / lam)          # on the line
                st = cs.EndState(p, 1.4 * p, e0[i, j], 0.9 * p, 1.3 * p, 1.4, 0.0, 0.15, 0.9 * p, 0.2, True, "")
            rows.append({"rolling_limit_scale": 0.5, "mu_prep": mu, "seed": seed, "test": "UC3", "end": st,
                         "p0": 100e3, "void_ratio_before_shear": e0[i, j], "end_reason": "", "git_commit": "x"})
    end = cs.end_states_dataset(rows)
    got = cs.analyse(end, _map(scales, mus, seeds, (e0 - 0.04)[:, :, None], flows[:, :, None]))
    r = got["rows"][0]
    assert (r.s, r.n, r.n_usable) == (0.5, 8, 4)
    assert r.csl.gamma == pytest.approx(gamma) and r.csl.lam == pytest.approx(lam)
    assert r.e_cs == pytest.approx(e_cs100)
    assert np.allclose(r.psi, e0.ravel() - e_cs100)
    # separated: ψ_b is the middle of the gap between the loosest still (0.805) and the densest flowing (0.825)
    assert r.boundary.inside and r.boundary.e_b == pytest.approx(0.815 - e_cs100) and r.boundary.n_flow == 4
    # the interior line: e_int = e0 − 0.04 against 0.9 p′ — λ the same, Γ shifted by −0.04 − λ ln 0.9
    assert r.csl_interior.lam == pytest.approx(lam)
    assert r.csl_interior.gamma == pytest.approx(gamma - 0.04 + lam * math.log(0.9))
    assert r.boundary_interior.e_b == pytest.approx(0.815 - 0.04 - r.e_cs_interior)
    assert got["pooled"].e_b == pytest.approx(r.boundary.e_b) and got["pooled"].n == 8


def test_the_book_table_reads_the_analysis():
    from liqdem.studies.critical_state_book import csl_table
    from liqdem.studies.flow_boundary import Boundary
    line = cs.CSL(0.95, 0.03, 7, 0.005)
    r = cs.ScaleResult(0.25, 12, 7, line, line, 0.8118, 0.8118, np.zeros(12), np.zeros(12), np.zeros(12, bool),
                       np.zeros(12, bool), np.zeros(12), np.zeros(12), Boundary(-0.0123, 0.004, "", 12, 5),
                       Boundary(float("nan"), float("nan"), "above", 12, 0), 1.41, (0.10, 0.25))
    rows, header = csl_table({"rows": [r]})
    assert len(header) == len(rows[0])
    assert rows[0][:6] == ["0.25", "7 of 12", "0.9500", "0.0300", "0.8118", "-0.0123 (w 0.0040)"]
    assert rows[0][7] == "beyond the sweep (above)" and rows[0][-1] == "10–25 %"


def test_the_committed_end_states_give_the_chapter_one_row_per_s():
    from liqdem.studies import critical_state_book
    from liqdem.studies.sources import repo_root
    v = critical_state_book.book_values(repo_root() / "book" / "data" / "beyond")
    rows, header = v["table"]
    scales = [r[0] for r in rows]
    assert scales == sorted(scales, key=float) and {"0.25", "0.4", "0.6", "1"} <= set(scales)
    assert len(header) == len(rows[0])
    end = v["end"]
    assert end.attrs["source"] == "liqdem.studies.critical_state" and end.sizes["case"] >= 48
    usable = end["usable"].values == 1
    assert (end["p_min_window"].values[usable] >= critical_state_book.P_FLOOR).all()
    assert v["usable_case"] in ("exact", "mixed") and all(math.isfinite(r.csl.lam) for r in v["result"]["rows"])


def test_the_derived_file_names_its_sources_by_campaign_and_records_its_own_commit(tmp_path):
    d = tmp_path / "machine" / "specific" / "rolling_scale_map" / "cases"
    d.mkdir(parents=True)
    assert cs.source_name(d) == "rolling_scale_map/cases"
    st = cs.EndState(20e3, 15e3, 0.8, 18e3, 13e3, 0.75, -0.1, -2.0, 800.0, 0.03, False, "flow")
    row = {"rolling_limit_scale": 1.0, "mu_prep": 0.2, "seed": 1, "test": "UC3", "end": st, "p0": 100e3,
           "void_ratio_before_shear": 0.8, "end_reason": "", "git_commit": "abc"}
    ds = cs.end_states_dataset([row], sources=[cs.source_name(d)])
    assert ds.attrs["sources"] == "rolling_scale_map/cases" and str(tmp_path) not in str(ds.attrs)
    assert ds.attrs["cases_git_commit"] == "abc" and ds.attrs["git_commit"] and ds.attrs["created"]


def test_the_derived_file_is_valid_against_the_schema(tmp_path):
    from liqdem.schema import validate_dataset
    st = cs.EndState(20e3, 15e3, 0.8, 18e3, 13e3, 0.75, -0.1, -2.0, 800.0, 0.03, False, "flow")
    row = {"rolling_limit_scale": 1.0, "mu_prep": 0.2, "seed": 1, "test": "UC3", "end": st, "p0": 100e3,
           "void_ratio_before_shear": 0.8, "end_reason": "", "git_commit": "abc"}
    assert validate_dataset(cs.end_states_dataset([row], sources=["rolling_scale_map/cases"])) == []
