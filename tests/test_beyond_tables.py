"""The tables, numbers and figures of the chapter 'Beyond the paper' (liqdem.studies.robustness_tables,
resistance_curve, size_tables, ensemble_figures, tables), on hand-made files and on the committed ones."""

import json
from pathlib import Path

import matplotlib
import numpy as np
import pytest
import xarray as xr

from liqdem.claims.responses import RESPONSES
from liqdem.studies import (ensemble_figures, outcomes, resistance_curve, robustness_tables,
                             size_tables, tables)

matplotlib.use("Agg")
BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"
nan = np.nan


# --------------------------------------------------------------------------- robustness

def _robustness(e, q_peak, outcome):
    """A robustness-like file: e and q_peak (Pa) over (seed, test_all), claim outcome codes over (seed, claim)."""
    tests = ["UC1", "UC2", "UC3", "UC1-cyclic"]
    return xr.Dataset({"void_ratio_before_shear": (("seed", "test_all"), np.array(e, float)),
                       "q_peak": (("seed", "test_all"), np.array(q_peak, float)),
                       "claim_outcome": (("seed", "claim"), np.array(outcome, np.int8)),
                       "cyc_initial_liquefaction_cycle": ("seed", np.array([12.0, nan]))},
                      coords={"seed": [1, 2], "test_all": tests, "claim": ["a", "b"]},
                      attrs={"config_mu_prep": json.dumps({"UC1": [0.15], "UC2": [0.2], "UC3": [0.2245]})})


def test_the_void_ratio_table_gives_each_seed_the_mean_and_the_spread():
    rob = _robustness([[0.70, 0.80, 0.81, 0.70], [0.72, 0.83, 0.82, 0.72]], np.ones((2, 4)), [[2, 2], [2, 0]])
    rows = robustness_tables.void_ratio_rows(rob)
    assert rows[0] == ["UC1", "0.7000", "0.7200", "0.7100", f"{np.std([0.70, 0.72], ddof=1):.4f}"]
    assert [r[0] for r in rows] == ["UC1", "UC2", "UC3"]


def test_the_spread_counts_claims_seeds_and_ranges_from_the_file():
    rob = _robustness([[0.70, 0.80, 0.81, 0.70], [0.72, 0.83, 0.82, 0.72]],
                      [[1.2e6, 3e5, 1e5, 0], [1.0e6, 6e5, 8e4, 0]], [[2, 2], [2, 0]])
    column = {"a": {"reproduced": 2, "decided": 2}, "b": {"reproduced": 1, "decided": 2},
              "c": {"reproduced": 0, "decided": 2}, "d": {"reproduced": 0, "decided": 0}}
    v = robustness_tables.spread(rob, column)
    assert v["rob_nl"] == "12, –" and v["rob_all_hold"] == 1 and v["rob_n_claims"] == 2
    assert v["n_swapped"] == 1                                # seed 2: UC2 looser than UC3
    assert v["e_std_max"] == pytest.approx(np.std([0.80, 0.83], ddof=1))
    assert (v["uc1_qmax_lo"], v["uc1_qmax_hi"], v["uc23_q_lo"], v["uc23_q_hi"]) == (1000, 1200, 80, 600)
    assert v["claims_every"] == [{"name": "a", "k": 2, "n": 2}] and v["claims_some"] == [{"name": "b", "k": 1, "n": 2}]
    assert v["claims_never"] == [{"name": "c", "k": 0, "n": 2}]   # an undecided claim is in no list
    assert robustness_tables.mu_prep_gap(rob) == pytest.approx(0.0245)
    del rob.attrs["config_mu_prep"]
    assert robustness_tables.mu_prep_gap(rob) is None


def test_a_file_that_records_no_configuration_is_stale():
    ds = xr.Dataset(attrs={"runs": 3, "compute_s": 7200.0, "source_commits": "abc"})
    (p,) = robustness_tables.provenance({"x": ds})
    assert (p["runs"], p["core_hours"], p["commits"]) == (3, 2.0, "abc")
    assert robustness_tables.stale({"x": ds}) == {"x": [("unrecorded", None, None, None)]}


def test_the_committed_robustness_file_gives_the_book_s_headline():
    rob = xr.load_dataset(BEYOND / "robustness.nc")
    h = robustness_tables.headline(rob)
    assert repr(h["b_resp"]) == "UC1 DDDDD, UC2 QQQQQ, UC3 FQFFF" and repr(h["b_nl"]) == "15 / 12 / 13 / 12 / 15"
    assert robustness_tables.stale({"robustness": rob}) == {}
    assert outcomes.n_l_span(rob) == "12–15" and outcomes.n_l_span(None) == "–"


def test_glue_all_hands_every_value_over_without_display():
    got = []
    tables.glue_all({"a": 1, "b": "x"}, glue=lambda k, v, display: got.append((k, v, display)))
    assert got == [("a", 1, False), ("b", "x", False)]


# --------------------------------------------------------------------------- resistance curve

def _csr(n_liq, run, ru, q_kpa=(40, 50, 60)):
    q = np.array(q_kpa, float) * 1e3
    return xr.Dataset({"n_liq": (("q_amp", "seed"), np.array(n_liq, float)),
                       "cycles_run": (("q_amp", "seed"), np.array(run, float)),
                       "ru_last_cycle": (("q_amp", "seed"), np.array(ru, float)),
                       "csr": ("q_amp", q / 2e5)}, coords={"q_amp": q, "seed": [1, 2]})


CSR = _csr([[nan, nan], [20, nan], [8, 5]], [[60, 60], [20, 60], [8, 5]], [[0.1, 0.2], [0.9, 0.5], [1, 1]])


def test_the_resistance_table_marks_runs_without_liquefaction_and_medians_the_liquefied():
    rows = resistance_curve.table_rows(CSR)
    assert rows[0] == ["40", "0.200", "> 60", "> 60", "–"]
    assert rows[1] == ["50", "0.250", "20", "> 60", "20.0"] and rows[2][-1] == "6.5"
    assert resistance_curve.amplitudes(CSR, [30, 40, 50, 60]) == {"ran": [40, 50, 60], "left": [30], "seeds": [1, 2]}


def test_the_power_law_fit_recovers_its_exponent():
    n = np.array([[nan, nan], [100.0, 100.0], [10.0, 10.0]])
    ds = _csr(n, n, np.ones((3, 2)))
    ds["csr"] = ("q_amp", np.array([0.2, 0.5 * 100 ** -0.2, 0.5 * 10 ** -0.2]))
    fit = resistance_curve.power_law(ds)
    assert fit["b"] == pytest.approx(0.2) and fit["a"] == pytest.approx(0.5) and fit["runs"] == 4
    assert resistance_curve.power_law(_csr([[nan, nan], [nan, nan], [8, 5]], np.ones((3, 2)), np.ones((3, 2)))) is None


def test_the_threshold_is_the_largest_amplitude_without_liquefaction():
    th = resistance_curve.threshold(CSR)
    assert th["csr_none_max"] == 0.2 and th["csr_liq_min"] == 0.25 and th["csr_cap"] == 60
    assert th["csr_none_q"] == 40 and th["csr_none_ru"] == "0.10–0.20" and th["low"] is None
    two = resistance_curve.threshold(_csr([[nan, nan], [nan, nan], [8, 5]], [[60, 60], [60, 60], [8, 5]],
                                          [[0.1, 0.2], [0.3, 0.4], [1, 1]]))
    assert two["csr_none_q"] == 50 and two["csr_none_ru"] == "0.30–0.40" and two["low"] == (40, 0.2)
    assert resistance_curve.seed_thresholds(CSR) == [(1, 40, 50), (2, 50, 60)]


# --------------------------------------------------------------------------- size check

def _size():
    """Two tests × two scales × two seeds; UC3 at quick ran for seed 1 only."""
    dims = ("size_test", "scale", "seed")
    e = np.array([[[0.70, 0.72], [0.75, 0.75]], [[0.90, 0.92], [0.80, nan]]])
    resp = np.array([[[0, 0], [0, 0]], [[3, 1], [1, -1]]], np.int8)   # RESPONSES: D Q S F
    q = np.zeros(e.shape + (2,))
    q[..., 1] = [[[1e6, 2e6], [1.5e6, 1.5e6]], [[1e5, 3e5], [2e5, nan]]]
    q[1, 1, 1] = nan                                            # UC3 at paper, seed 2: not run
    out = np.array([[[2, 0], [1, -1]], [[2, 2], [2, 2]]])      # (scale, seed, claim)
    return xr.Dataset({"void_ratio_before_shear": (dims, e), "void_ratio_interior_before_shear": (dims, e - 0.1),
                       "response": (dims, resp), "size_q": (dims + ("gamma",), q),
                       "claim_outcome": (("scale", "seed", "claim"), out),
                       "n_particles": ("scale", [1000, 13528]),
                       "cyclic_initial_liquefaction_cycle": (("scale", "seed"), [[9, nan], [nan, nan]]),
                       "cyclic_cycles_run": (("scale", "seed"), [[9, 30], [nan, nan]]),
                       "test_wall_s": (dims, np.full(e.shape, 60.0)), "preparation_wall_s": (dims, np.full(e.shape, 120.0)),
                       "cyclic_test_wall_s": (("scale", "seed"), [[nan, nan], [600.0, nan]])},
                      coords={"size_test": ["UC1", "UC3"], "scale": ["ci", "paper"], "seed": [1, 2],
                              "claim": ["UC1-no-liquefaction", "UC3-static-liquefaction"], "gamma": [0.0, 0.1]})


def test_the_size_table_has_one_row_per_scale_and_test_that_ran():
    assert RESPONSES[0] == "dilates" and RESPONSES[3] == "flows"
    rows = size_tables.table_rows(_size())
    assert rows[0] == ["ci", 1000, "UC1", 2, "0.710 ± 0.014", "0.610 ± 0.014", "DD", "1500 ± 707", "✔≈"]
    assert rows[1][-1] == "✘–"
    assert rows[3] == ["paper", 13528, "UC3", 1, "0.800", "0.700", "Q", "200 ± 0", "✔"]
    assert size_tables.mean_sd([nan]) == "–"


def test_the_largest_scale_is_compared_with_the_paper_s_responses():
    v = size_tables.against_paper(_size())
    assert v == {"scale": "paper", "as_paper": ["UC1"], "differ": [("UC3", "Q", "F")]}


def test_the_size_values_quote_means_over_the_scales_and_claim_counts():
    v = size_tables.values(_size())
    assert repr(v["size_e_global"]) == "UC1 0.710 → 0.750; UC3 0.910 → 0.800" and repr(v["size_scales"]) == "ci → paper"
    assert v["sd_UC3_ci"] == pytest.approx(np.std([0.90, 0.92], ddof=1)) and np.isnan(v["sd_UC3_paper"])
    assert repr(v["resp_UC3_ci"]) == "FQ" and v["frac_ci"] == "1 of 3" and v["frac_paper"] == "4 of 4"
    assert size_tables.cyclic_n_l(_size(), "ci") == "9, none in 30"
    assert size_tables.cyclic_n_l(_size(), "paper") == "not run" and size_tables.cyclic_n_l(_size(), "quick") == "–"


def test_the_seed_scatter_is_quoted_as_its_range_over_the_tests():
    assert repr(size_tables.sd_span(_size(), "ci")) == f"{np.std([0.70, 0.72], ddof=1):.3f}"  # both tests' sd agree
    size = _size()
    size["void_ratio_before_shear"][1, 0, 1] = 0.95
    assert repr(size_tables.sd_span(size, "ci")) == f"{np.std([0.70, 0.72], ddof=1):.3f}–{np.std([0.90, 0.95], ddof=1):.3f}"
    assert repr(size_tables.sd_span(_size(), "paper")) == f"{0.0:.3f}"  # UC1's two seeds alone
    assert repr(size_tables.sd_span(_size(), "quick")) == "–" and repr(size_tables.sd_span(None, "ci")) == "–"


def test_the_wall_times_are_those_of_the_paper_scale_runs_in_minutes():
    rows = size_tables.wall_time_rows(_size())
    assert rows[0] == ["UC1", 1, "2.0", "1.0"] and rows[-1] == ["UC1-cyclic", 1, "(UC1's sample)", "10.0"]
    assert len(rows) == 5


# --------------------------------------------------------------------------- figures

def test_a_band_is_drawn_only_where_every_seed_has_data():
    ok, lo, hi, mean = ensemble_figures.band_stats([[1.0, 2.0, nan], [3.0, 6.0, 5.0]])
    assert ok.tolist() == [True, True, False] and lo.tolist() == [1, 2] and hi.tolist() == [3, 6]
    assert mean.tolist() == [2, 4]


def test_the_figures_draw_the_seed_means_and_the_medians():
    rob = xr.load_dataset(BEYOND / "robustness.nc")
    fig = ensemble_figures.stress_figure(rob)
    a = fig.axes[0]
    q = rob["rob_q"].sel(test="UC1").values / 1e3
    ok = np.all(np.isfinite(q), axis=0)
    assert np.allclose(a.lines[0].get_ydata(), q[:, ok].mean(axis=0))
    fig = ensemble_figures.resistance_figure(CSR)
    median = [ln for ln in fig.axes[0].lines if ln.get_label() == "median of the liquefied seeds"][0]
    assert median.get_xdata().tolist() == [20, 6.5] and median.get_ydata().tolist() == [0.25, 0.3]
    assert ensemble_figures.resistance_figure(CSR, note="a note").axes[0].get_title().endswith("\na note")
    fig = ensemble_figures.size_figure(_size().assign(size_fn_cov=_size()["size_q"] * 0))
    labels = [ln.get_label() for ln in fig.axes[2].lines]
    assert "paper (13528 particles), 1 seed" in labels and "ci (1000 particles)" in labels


def test_fig_7_gets_one_point_per_cycle_of_the_cyclic_test():
    rob = xr.load_dataset(BEYOND / "robustness.nc")
    c, m = ensemble_figures.cycle_points(rob, 1)
    cycles = rob["cyc_cycle"].sel(seed=1).values
    fn = rob["cyc_fn_mean"].sel(seed=1).values
    assert len(c) == len(m) == np.unique(cycles[np.isfinite(cycles) & (fn > 0)]).size
    assert np.all(m > 0.1) and np.all(m < 100)              # mN
    fig = ensemble_figures.mean_cov_figure(rob)
    assert fig.axes[0].get_xscale() == "log" and len(fig.axes[0].lines) == 3 * 5 + 5


# --------------------------------------------------------------------------- counts, evidence, marks

def test_the_seeds_each_file_ran_are_counted_from_the_file():
    size = xr.load_dataset(BEYOND / "size.nc")
    c = size_tables.seed_counts(size)
    assert (c["size_nseeds_ci"], c["size_nseeds_quick"], c["size_nseeds_paper"]) == (5, 5, 1)
    assert repr(c["size_seedlist_paper"]) == "1" and repr(c["size_seedlist_ci"]) == "1–5"
    t = {k: repr(v) for k, v in size_tables.paper_targets().items()}
    assert t == {"paper_e_uc3": "0.792", "paper_e_gap_23": "0.009"}


def test_the_verdict_at_the_paper_s_size_rests_on_the_size_check_and_the_ensemble():
    size = xr.load_dataset(BEYOND / "size.nc")
    paper = xr.load_dataset(BEYOND / "paper_size_default.nc")
    assert size_tables.paper_evidence(size, paper) == {"own": {"n": 1, "seeds": "1", "uc3": "Q"},
                                                       "ensemble": {"n": 3, "seeds": "1–3", "uc3": "QQQ"}}
    assert size_tables.paper_evidence(size.sel(scale=["ci", "quick"]), None) == {"own": None, "ensemble": None}


def test_the_claims_of_the_robustness_table_carry_the_file_s_verdict():
    rob = xr.load_dataset(BEYOND / "robustness.nc")
    col = outcomes.column(rob)
    rows = robustness_tables.marked_claim_rows(rob, col)
    plain = robustness_tables.claim_rows(rob, col)
    assert [r[1:] for r in rows] == [[str(x) for x in r[1:]] for r in plain]
    first = rows[0][0]
    assert first.startswith('<span class="claim-verdict" data-claim="UC3-static-liquefaction" data-scope="quick"')
    assert first.endswith('data-verdict="reproduced">UC3-static-liquefaction</span>')


def test_the_chapter_s_protocol_numbers_come_from_the_code_and_the_files():
    from liqdem.campaign.spec import load_spec
    from liqdem.protocols.undrained import CyclicConfig, MonotonicConfig
    beyond = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"
    csr = xr.load_dataset(beyond / "csr.nc")
    grid = load_spec(beyond.parents[1] / "campaigns" / "csr.yaml").grid["q_amp_kpa"]
    v = robustness_tables.protocol_values(csr, grid)
    assert repr(v["b_stop_p"]) == f"{MonotonicConfig().p_liquefied / 1e3:g}" == "1"
    assert repr(v["b_ru_stop"]) == "0.95" == f"{CyclicConfig().ru_liquefied:g}" and repr(v["b_da_stop"]) == "5 %"
    assert repr(v["b_q_borrowed"]) == "60"  # the robustness campaign's amplitude, not in csr.yaml's grid
    assert repr(robustness_tables.protocol_values(csr, [q / 1e3 for q in csr["q_amp"].values])["b_q_borrowed"]) == "–"
    assert repr(v["b_paper_nl"]) == "9" and repr(v["b_paper_resp"]) == "UC1 D, UC2 Q, UC3 F"
