"""The numbers of the undrained, cyclic and micromechanics chapters (liqdem.studies.monotonic, cyclic,
micromechanics, specimen) on histories rebuilt from the committed paper-size ensemble and on hand-made
ones."""

import json
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from liqdem import claims
from liqdem.claims.responses import LETTER, PAPER_RESPONSE, classify
from liqdem.paper import LIQUEFACTION_CYCLE
from liqdem.studies import cyclic, micromechanics as micro, monotonic, outcomes, specimen, verdicts
from liqdem.studies.sources import load_beyond

PAPER = load_beyond("paper_size_default.nc")


@pytest.fixture(scope="module")
def hist():
    h = outcomes.histories(PAPER, 1)
    for ds in h.values():
        ds.attrs["scale"] = "paper"
    return h


def test_monotonic_headline_counts_the_paper_responses(hist):
    h = monotonic.headline(hist, {"paper": PAPER, "quick": None})
    v = h["values"]
    build = {t: classify(hist[t]) for t in ("UC1", "UC2", "UC3")}
    assert v["u_match_build"] == sum(build[t] == PAPER_RESPONSE[t] for t in build) and v["u_n_tests"] == 3
    assert repr(v["u_build"]).startswith(f"UC1 {LETTER[build['UC1']]} (e = ")
    resp = outcomes.responses(PAPER)
    ok = sum(x == PAPER_RESPONSE[t] for t, xs in resp.items() for x in xs)
    case, paper = h["ensembles"]["paper"]
    assert case == "run" and (paper["match"], paper["decided"], paper["n"]) == (ok, 9, 3)
    assert paper["letters"] == ", ".join(f"{t} " + "".join(LETTER[x] for x in xs) for t, xs in resp.items())
    assert h["ensembles"]["quick"] == ("not-run", {"match": 0, "decided": 0})


def test_the_undrained_box_marks_the_response_claims_by_the_scorecard_s_rule(hist):
    from liqdem.studies import status_tables
    results = claims.evaluate(hist, topic="monotonic")
    v = monotonic.verdict_marks(results, {"paper": PAPER, "quick": None}, {"mark": "{claim} {verdict}", "none": "–"})
    at_paper = status_tables.at_paper_size(PAPER)["verdict"]
    assert repr(v["u_claims_paper"]) == ", ".join(f"{c} {verdicts.WORDS[at_paper[c]]}" for c in monotonic.RESPONSE_CLAIMS)
    assert v["u_claims_paper"]._repr_html_().count('data-scope="paper"') == 3
    build = {r.claim_id: r.outcome for r in results}
    assert f'data-claim="UC1-no-liquefaction" data-scope="build" data-verdict="{verdicts.code(build["UC1-no-liquefaction"])}"' \
        in v["u_claims_build"]._repr_html_()
    assert v["u_claims_quick"].marks == []


def test_states_rows_follow_the_classifier(hist):
    rows, v = monotonic.states(hist)
    for row, t in zip(rows, ("UC1", "UC2", "UC3")):
        ds, st = hist[t], claims.states(hist[t])
        assert row[0] == t and row[6] == f"{ds['p'].values.min() / 1e3:.1f}" and row[8] == ds.attrs["end_reason"]
        assert row[2] == (f"{100 * ds['shear_strain'].values[st.peak]:.2f}" if st.peak >= 0 else "–")
        assert v[f"{t}_pend"] == pytest.approx(ds["p"].values[-1] / 1e3)
        assert v[f"{t}_qmax"] == pytest.approx(ds["q"].values.max() / 1e3)
    assert monotonic.early_limits(hist, "q", 0.10) == pytest.approx(
        max(np.nanmax(np.where(hist[t]["shear_strain"].values < 0.10, hist[t]["q"].values, np.nan)) for t in hist
            if t != "UC1-cyclic"))


def test_claim_counts():
    r = [SimpleNamespace(outcome=o) for o in ("reproduced", "partly", "reproduced", "not reproduced")]
    assert monotonic.claim_counts(r) == {"n_mono_ok": 2, "n_mono": 4}


def test_paper_size_rows_and_rate():
    rows = monotonic.paper_size_rows(PAPER)
    assert len(rows) == 9 and rows[0][:3] == ["UC1", 1, f"{float(PAPER['void_ratio_before_shear'].sel(test_all='UC1', seed=1)):.4f}"]
    assert monotonic.paper_size_rows(None) is None
    half = load_beyond("paper_size_default_rate.nc")
    r = monotonic.rate(PAPER, half)
    assert r["case"] in ("rate-free", "rate-dependent") and len(r["rows"]) == r["values"]["ps_n"]
    assert repr(r["values"]["ps_seeds"]) == "1–3"
    none = monotonic.rate(PAPER, None)
    assert none["case"] == "none" and none["rows"] is None and "ps_same" not in none["values"]
    assert monotonic.rate(None, half)["values"] == {}


def _cyclic(n_l=5, tail=(3, 2)):
    """Three cycles of a hand-made cyclic history: p' (kPa) ends on ``tail`` in cycle 3."""
    cycle = np.repeat([1, 2, 3], 4)
    p = np.array([100, 95, 90, 88, 85, 80, 78, 75, 60, 30, *tail]) * 1e3
    ea = np.array([0, 1, -1, 0, 1, -1, 0, 0, 2, -2, 3, -3]) * 1e-3
    inum = np.linspace(1e-4, 1.2e-3, 12)
    cfg = {"cyclic": {"q_amplitude": 60e3, "max_cycles": 30, "ru_liquefied": 0.95, "da_liquefied": 0.05,
                      "inertial_number": 1e-3, "min_rate": 5.0}}
    return xr.Dataset({"cycle": ("record", cycle), "p": ("record", p), "axial_strain": ("record", ea),
                       "inertial_number": ("record", inum), "cycle_number": ("c", [1, 2, 3]),
                       "axial_strain_min": ("c", [-1e-3, -1e-3, -3e-3]), "axial_strain_max": ("c", [1e-3, 1e-3, 3e-3]),
                       "double_amplitude_strain": ("c", [2e-3, 2e-3, 6e-3])},
                      attrs={"config": json.dumps(cfg), "initial_liquefaction_cycle": n_l, "scale": "ci",
                             "liquefaction_criterion": "r_u ≥ 0.95", "end_reason": "liquefied"})


def test_cyclic_criterion_rate_and_rows():
    cyc = _cyclic()
    assert cyclic.first_met(cyc) == 10                    # p' = 3 kPa ≤ 5 kPa first at record 10
    assert cyclic.first_met(_cyclic(tail=(10, 12))) == 12    # never met: past the last record
    r = cyclic.rate(cyc)
    assert r["first"] == 10 and r["cap"] == 1e-3
    assert r["values"]["i_before"] == pytest.approx(cyc["inertial_number"].values[9])
    assert r["values"]["i_after"] == pytest.approx(1.2e-3) and repr(r["values"]["cap_I"]) == "0.001"
    v = cyclic.loading(cyc)
    assert v["q_amp"] == 60 and v["n_cycles"] == 3 and repr(v["n_liq"]) == "5" and v["max_cycles"] == 30
    assert repr(cyclic.loading(_cyclic(n_l=-1))["n_liq"]) == "none"
    assert cyclic.cycle_rows(cyc)[2] == [3, "-0.300", "0.300", "0.600"]


def _ens(n_l):
    return xr.Dataset({"cyc_initial_liquefaction_cycle": ("seed", np.array(n_l, float))},
                      coords={"seed": np.arange(1, len(n_l) + 1)})


def test_cyclic_headline_reads_the_paper_size_median_first():
    h = cyclic.headline(_cyclic(), {"quick": _ens([20, 21, 22]), "paper": _ens([8, np.nan, 11])})
    assert h["where"] == "paper" and repr(h["values"]["c_median"]) == "9.5"
    assert h["ensembles"]["paper"] == ("run", {"n_l": "8 / – / 11", "median": "9.5", "n": 3})
    assert h["band"] == ("some", {"k": 2, "n": 3})  # 8 and 11 lie within 9 ± 2
    h = cyclic.headline(_cyclic(n_l=-1), {"quick": _ens([20, 21, 22]), "paper": None})
    assert h["where"] == "quick" and repr(h["values"]["c_nl_build"]) == "none"
    assert h["ensembles"]["paper"] == ("not-run", {}) and h["band"] == ("some", {"k": 0, "n": 3})
    assert cyclic.headline(_cyclic(), {"quick": None, "paper": None})["band"] == ("none", {})


def test_the_cyclic_verdicts_are_the_scorecard_s_and_the_da_part_follows_its_threshold():
    from liqdem.studies import status_tables
    got = {"paper": {cyclic.NINTH: "not reproduced", cyclic.DA_CLAIM: "partly"}, "build": {cyclic.DA_CLAIM: "partly"}}
    h = cyclic.headline(_cyclic(), {"paper": _ens([17, 17, 17])})
    words = {"paper": "{verdict} | {cycle} {band} {k} {n} {median}", "quick": "quick"}
    m = cyclic.verdict(h, got, words)
    assert repr(m) == "not reproduced | 9 2 0 3 17"
    assert 'data-claim="UC1-cyclic-ninth-cycle" data-scope="paper" data-verdict="not"' in m._repr_html_()
    assert repr(cyclic.verdict(h, {}, words)) == "–"
    # the committed paper-size ensemble: liquefaction in every seed, the DA ratio below the threshold in every one
    ens = {"paper": PAPER}
    decided = {s: claims.get(cyclic.DA_CLAIM).decide(outcomes.histories(PAPER, s), None) for s in (1, 2, 3)}
    build = decided[1]
    got = status_tables.claim_verdicts([build], ens)
    v = cyclic.da_jump(build, ens, got)
    ratios = [decided[s].details["da_ratio"] for s in (1, 2, 3)]
    assert repr(v["values"]["c_da_threshold"]) == f"{claims.DA_RATIO:g}"
    assert v["ensembles"]["paper"] == ("run", {"ratios": " / ".join(f"{r:.2f}" for r in ratios), "n": 3,
                                               "met": sum(r >= claims.DA_RATIO for r in ratios), "liq": 3})
    assert v["build_met"] == (ratios[0] >= claims.DA_RATIO)
    # below the threshold the DA part is not met; the claim stays partly only because liquefaction is reached
    assert all(r < claims.DA_RATIO for r in ratios) and build.outcome == "partly" and "not met)" in build.our_result
    assert repr(v["values"]["c_da_verdict_paper"]) == "partly reproduced" == repr(v["values"]["c_da_verdict_build"])
    assert 'data-scope="paper" data-verdict="partly"' in v["values"]["c_da_verdict_paper"]._repr_html_()
    assert cyclic.da_jump(build, {"quick": None}, {})["ensembles"]["quick"] == ("not-run", {"n": 0, "met": 0, "liq": 0})


def test_micromechanics_numbers():
    np.testing.assert_allclose(micro.density(np.array([1.0, 1.0, 1.0, 1.0]), np.array([0.0, 0.5, 1.5]))[1], 1.0)
    assert np.isnan(micro.density(np.array([1.0, 3.0]), np.array([0.0, 0.5, 1.0, 2.0]))[0])
    hist = {t: xr.Dataset({"mechanical_coordination_number": ("r", [5.0, 3.0, 4.0]),
                           "shear_strain": ("r", [0.0, 0.05, 0.2]), "sliding_fraction": ("r", [0.1, 0.3, 0.5]),
                           "rolling_yield_fraction": ("r", [0.0, 0.2, 0.4])}) for t in claims.TESTS}
    z = micro.coordination(hist)
    assert z["zm0_UC3"] == 5.0 and z["zmmin_UC1-cyclic"] == 3.0
    s = micro.sliding(hist)
    assert s["slide_UC1"] == pytest.approx(30.0) and s["roll_UC3"] == pytest.approx(20.0)
    assert repr(s["slide_start"]) == "10 %"
    assert float(repr(s["theta_y_radius"])) > float(repr(s["theta_y_cr"])) > 0
    from liqdem.studies import sliding_book
    lo, hi = (100 * x for x in sliding_book.BAND)  # the build's band is the sliding check's
    assert repr(s["slide_band"]) == f"{lo:g}–{hi:g}"
    assert repr(sliding_book.book_values(sliding_book.load())["values"]["sc_band"]) == f"{lo:g} and {hi:g}"


def test_micromechanics_headline_on_a_rebuilt_ensemble(hist, monkeypatch):
    here = {"UC3-force-trends": "reproduced", "UC2-force-trends": "partly", "UC1-force-trends": "reproduced",
            "UC1-cyclic-force-trends": "not reproduced", "UC3-static-liquefaction": "reproduced"}
    monkeypatch.setattr(claims, "evaluate", lambda h: [SimpleNamespace(claim_id=c, outcome=o) for c, o in here.items()])
    v = micro.headline(hist, {"paper": PAPER, "quick": None})
    assert v["m_build"] == 2
    col = outcomes.column(PAPER)
    assert v["m_paper"][0] == {"test": "UC3", "k": col["UC3-force-trends"]["reproduced"],
                               "n": col["UC3-force-trends"]["decided"]}
    assert v["m_quick"] == []


def test_the_force_trend_claims_are_the_registry_s_trend_claims():
    assert micro.FORCE_CLAIMS == ("UC3-force-trends", "UC2-force-trends", "UC1-force-trends", "UC1-cyclic-force-trends")
    assert {k: repr(x) for k, x in micro.force_claim_count().items()} == {"m_n": "4", "m_n_words": "four"}


def test_strong_network_counts_and_shares():
    ds = xr.Dataset({"snapshot_offset": ("snapshot", [0]), "snapshot_record": ("snapshot", [0]),
                     "contact_i": ("c", [0, 1, 2, 3]), "contact_j": ("c", [1, 2, 3, 0]),
                     "contact_normal_force": ("c", [4.0, 3.0, 1.0, 0.0]),
                     "contact_tangential_force": (("c", "xyz"), np.zeros((4, 3))),
                     "contact_branch": (("c", "xyz"), [[0, 0, 1.0], [1.0, 0, 0], [0, 0, 1.0], [0, 0, 1.0]])})
    ds = ds.rename_dims({"c": "snapshot_contact"})
    n, share = specimen.strong_network(ds, 0)
    assert n == 2 and share == pytest.approx(50.0)     # f_n 4 and 3 above the mean 2; one of them vertical
