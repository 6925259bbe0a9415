"""liqdem.studies.cyclic_book: the cyclic chapter's values and case codes, and its words rendered from them
(book/words/cyclic.yml)."""

import json
from types import SimpleNamespace

import xarray as xr

from liqdem import claims
from liqdem.studies import cyclic, cyclic_book as book, rate_check, words
from liqdem.studies.sources import beyond_dir, load_beyond

SAID = {"paper": "{verdict} at the paper's size ({k} of {n}, median {median})", "quick": "{verdict} at quick scale"}
HALVING = {"not-run": "not run", "same": "same in {n}", "no-liquefaction": "none in {n}",
           "within-one": "within one ({shifts})", "differs": "differs ({same} of {n}: {shifts})"}


def test_the_ensembles_words_for_each_case():
    h = {"ensembles": {"quick": ("not-run", {}), "paper": ("run", {"n_l": "8 / – / 11", "median": "9.5", "n": 3})}}
    da = {"build_met": False, "ensembles": {"quick": ("not-run", {"n": 0, "met": 0, "liq": 0}),
                                            "paper": ("run", {"ratios": "2.19 / 2.16 / 2.47", "n": 3, "met": 1, "liq": 3})}}
    v = book.ensemble_values(h, da)
    assert v["quick_nl"] == "not-run" and v["paper_nl"] == "run" and v["paper_da_met"] == 1
    got = words.sentences("cyclic", "setup", v)
    assert got["c_nl_quick"].text == "not run yet" and got["c_nl_paper"].text == "8 / – / 11 (median 9.5, 3 seeds)"
    assert got["c_da_build_met"].text == "not met" and got["c_da_paper"].text == "2.19 / 2.16 / 2.47"
    assert got["c_da_paper_met"].text == "1 of 3 seeds" and got["c_liq_paper"].text == "3 of 3 seeds"
    da = {"build_met": True, "ensembles": {"paper": ("not-run", {"n": 0, "met": 0, "liq": 0})}}
    got = words.sentences("cyclic", "setup", book.ensemble_values({"ensembles": {"quick": ("not-run", {}),
                                                                                 "paper": ("not-run", {})}}, da))
    assert got["c_nl_paper"].text == got["c_da_paper"].text == "not run yet"
    assert got["c_da_build_met"].text == "met" and got["c_da_paper_met"].text == "0 of 0 seeds"


def _cyc(n_l=5):
    cfg = {"cyclic": {"q_amplitude": 60e3, "max_cycles": 30}}
    return xr.Dataset({"cycle_number": ("c", [1, 2, 3, 4, 5, 6])},
                      attrs={"config": json.dumps(cfg), "initial_liquefaction_cycle": n_l, "scale": "quick",
                             "liquefaction_criterion": "r_u ≥ 0.95", "end_reason": "liquefied"})


def test_the_opening_on_the_committed_paper_size_ensemble(monkeypatch):
    paper = load_beyond("paper_size_default.nc")
    da = SimpleNamespace(claim_id=cyclic.DA_CLAIM, outcome="partly", details={"da_ratio": 2.5,
                                                                              "initial_liquefaction_cycle": 5})
    monkeypatch.setattr(claims, "evaluate", lambda hist, topic: [da])
    o = book.opening({"UC1-cyclic": _cyc()}, SAID, {"quick": None, "paper": paper})
    h = cyclic.headline(_cyc(), {"quick": None, "paper": paper})
    assert o["results"] == [da] and o["build_met"] == (2.5 >= claims.DA_RATIO)
    v = o["values"]
    assert repr(v["c_da_build"]) == "2.50" and repr(v["narrow_da"]) == f"{cyclic.NARROW_DA:g}" and v["q_amp"] == 60
    assert repr(v["c_nl_build"]) == "5" and "paper_nl" in v and "c_in_band" not in v
    k, n = h["band"][1]["k"], h["band"][1]["n"]
    assert repr(v["c_verdict"]).endswith(f"at the paper's size ({k} of {n}, median {h['values']['c_median']!r})")
    got = words.sentences("cyclic", "setup", o)
    n_l, median, seeds = (h["ensembles"]["paper"][1][x] for x in ("n_l", "median", "n"))
    assert got["c_nl_paper"].text == f"{n_l} (median {median}, {seeds} seeds)" and got["c_nl_quick"].text == "not run yet"
    assert got["c_liq_paper"].text.endswith(f"of {seeds} seeds")


def test_the_rate_readings_are_the_table_s():
    r = book.rate(HALVING)
    rows, header = rate_check.table(beyond_dir(), HALVING)
    assert r["rows"] == rows and r["header"] == header
    readings = [r["values"][k].text for k in ("rate_periodic", "rate_walls", "rate_default")]
    assert readings == [row[-1] for row in rows if row[-1]]          # the table's column, configuration by configuration
    assert repr(r["values"]["rate_seeds"]) == "1–3" and "→" in repr(r["values"]["rate_caps"])
