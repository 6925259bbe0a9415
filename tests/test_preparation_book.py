"""liqdem.studies.preparation_book: the preparation chapter's values and case codes, and its words rendered
from them (book/words/preparation.yml)."""

import pytest

from liqdem.studies import paper_preparation as pp, preparation_book as book, preparation_rate, words
from liqdem.studies.sources import beyond_dir, load_beyond
from liqdem.studies.tables import Plain

MET = {"reproduced": "met", "not reproduced": "not met"}


@pytest.mark.parametrize("n, text", [(None, "–"), (0, "no seeds"), (1, "one seed"), (3, "three seeds"), (12, "12 seeds")])
def test_seed_counts_in_words(n, text):
    got = words.sentences("preparation", "setup", {"verdict": None, **book.seed_count("cal_seeds", n)})
    assert got["prep_cal_seeds"].text == text


@pytest.mark.parametrize("verdict, within", [(None, "–"), ("reproduced", "within"), ("not reproduced", "outside")])
def test_the_void_ratio_verdict_and_its_mark(verdict, within):
    got = words.sentences("preparation", "setup", {"verdict": verdict, **book.seed_count("cal_seeds", 3)})
    assert got["p_within"].text == within
    mark = book.verdict_mark(verdict, MET)
    if verdict is None:
        assert mark == Plain("–")
    else:
        assert repr(mark) == MET[verdict] and mark.claim == "paper-void-ratios" and mark.scope == "paper"
        assert f'data-verdict="{"reproduced" if verdict == "reproduced" else "not"}"' in mark._repr_html_()


def test_the_rate_check_without_its_file_says_so_in_every_place():
    r = book.rate(None)
    assert r["pairs"] is None and r["reading"] == "not run" and r["trend"] == "none"
    assert set(r["values"]) & set(book.ONE_FILE) == set()
    got = words.sentences("preparation", "rate", r)
    for key in book.ONE_FILE + ("rate_mean_reading",):
        assert got[key].text == "– (not run yet)"
    assert {got[f"rate_mean_{b}_ok"].text for b in ("periodic", "walls", "walls_int")} == {"–"}
    assert got["rate_int_trend"].text == "– (not run at I/4)"
    assert got["rate_nseeds"].text == "no seeds" and got["pw_nseeds"].text == "–"


def test_the_rate_check_on_the_committed_file():
    checks = load_beyond("preparation_checks.nc")
    r, check = book.rate(checks), preparation_rate.check(checks)
    got = words.sentences("preparation", "rate", r)
    for key in book.ONE_FILE:
        assert got[key].text == check["values"][key].text        # every number of the file is there
    for b in ("periodic", "walls", "walls_int"):
        ok = check["within"][f"rate_mean_{b}_ok"]
        assert got[f"rate_mean_{b}_ok"].text == {True: "within", False: "outside"}[ok]
    assert got["rate_int_trend"].text == "{} of {}".format(*check["trend"])
    assert got["rate_mean_reading"].text.startswith({"rate-free": "the global void ratio, the one compared",
                                                     "rate-dependent": "the global void ratio depends"}[check["reading"]])
    assert r["values"]["rate_bound"] == check["values"]["rate_bound"] and len(r["pairs"]) == len(check["pairs"])


def test_the_preparation_as_stated_without_its_files(tmp_path):
    st = book.as_stated(tmp_path)
    assert st["curve"] is None and st["phi0_rows"] is None and st["paper_rows"] is None and st["rest_rows"] is None
    got = words.sentences("preparation", "as_stated", st)
    assert got["uc3_flow_phi0"].text == "no φ0 of the curve makes the loose sample flow"
    assert got["paper_uc3_max"].text == got["offset_g"].text == "– (paper_size_phi0_paper not run yet)"
    assert st["values"]["lo_phi"] != st["values"]["lo_phi"]                     # NaN without the files


def test_the_preparation_as_stated_on_the_committed_files():
    st = book.as_stated()
    runs = {k: load_beyond(f"paper_size_{k}.nc") for k in pp.CAMPAIGNS}
    rows, flow = pp.phi0_rows(runs["phi0"])
    _, at_paper = pp.at_paper_size(runs["phi0"], runs["phi0_paper"])
    got = words.sentences("preparation", "as_stated", st)
    assert st["phi0_rows"] == rows and st["flows"] == flow["flows"]
    assert got["uc3_flow_phi0"].text == ("the loose sample flows in some seeds at φ0 = " + flow["flow_phi0"]
                                         if flow["flows"] else "no φ0 of the curve makes the loose sample flow")
    assert got["paper_uc3_max"].text == at_paper["paper_uc3_max"].text
    assert got["offset_g"].text == at_paper["offset_g"].text
    assert st["values"]["lo_phi"] == at_paper["lo_phi"] and "paper_uc3_max" not in st["values"]


def test_the_opening_on_the_quick_data_set():
    from liqdem.studies import figures
    try:
        d = figures.require_data(figures.repo_root() / "data" / "quick", tests=figures.MONOTONIC)
    except FileNotFoundError:
        pytest.skip("no quick data set (make data)")
    samples, hist = figures.load_samples(d), figures.load_histories(d, figures.MONOTONIC)
    o = book.opening(samples, hist, MET, beyond_dir())
    assert "prep_cal_seeds" not in o["values"] and len(o["reached_rows"]) == len(samples)
    assert {"p_verdict", "p_scatter", "e_UC1", "d50_UC1", "n_particles_paper", "pp_fixed_steps"} <= set(o["values"])
    got = words.sentences("preparation", "setup", o)
    assert got["p_within"].text == {None: "–", "reproduced": "within", "not reproduced": "outside"}[o["verdict"]]
