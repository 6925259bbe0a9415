"""liqdem.studies.status_book: the values and case codes of the chapter 'Status', and its words
(book/words/status.yml) rendered from them, on hand-made inputs for each case and on the committed ensembles."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from liqdem.claims.spec import ClaimResult
from liqdem.studies import beyond_book, status_book, status_tables, words
from liqdem.studies.tables import Plain

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"
NOT_RUN = "the paper-size ensemble has not been run yet"


def _say(section, values):
    return {k: v.text for k, v in words.sentences("status", section, values).items()}


def _hist(scale="quick"):
    return {"UC1": xr.Dataset(attrs={"scale": scale, "n_particles": 4000, "seed": 1})}


def _part_way():
    """An ensemble file combined part way: UC3 ran in seeds 1 and 3, UC1-cyclic in seed 1 only."""
    e = np.array([[0.7, 0.8, 0.8, 0.7], [0.7, 0.8, np.nan, np.nan], [0.7, 0.8, 0.8, np.nan]])
    return xr.Dataset({"void_ratio_before_shear": (("seed", "test_all"), e)},
                      coords={"seed": [1, 2, 3], "test_all": ["UC1", "UC2", "UC3", "UC1-cyclic"]},
                      attrs={"config_boundary": '["walls"]', "config_lever_arm": '["length", "contact_radius"]'})


def _setup(paper_values, stale=(), **mismatch):
    return {**paper_values, "n_held": 4, "stale": [{"file": k, "name": status_tables.ENSEMBLES[k]} for k in stale],
            **{f"{k}_mismatch": beyond_book.mismatch_items(mismatch.get(k)) for k in ("quick", "paper")}}


def test_without_the_paper_size_ensemble():
    got = _say("setup", _setup(status_book.ensemble_values(None)))
    assert (got["paper_held"], got["paper_seeds_text"], got["paper_partial"]) == ("–", "not run yet", "")
    assert got["st_stale"] == ""


def test_an_ensemble_combined_part_way_names_what_it_lacks():
    v = status_book.ensemble_values(_part_way())
    assert v["lacking"] == [{"test": "UC3", "n": 2, "span": "1 / 3"}, {"test": "UC1-cyclic", "n": 1, "span": "1"}]
    got = _say("setup", _setup(v))
    assert got["paper_held"] == "4"
    assert got["paper_seeds_text"] == "seeds 1–3, walls, lever arm length / contact_radius"
    assert got["paper_partial"] == ("; run so far: UC3 seeds 1 / 3, UC1-cyclic seed 1 (the rest of the campaign is "
                                    "still to run)")
    none = {**v, "lacking": [{"test": "UC2", "n": 0, "span": "–"}]}
    assert _say("setup", _setup(none))["st_lacking"] == "UC2 seeds none"


def test_stale_ensembles_are_named_one_a_line():
    v = _setup(status_book.ensemble_values(None), stale=("quick", "paper"), quick=[("unrecorded", None, None, None)],
               paper=[("lever_arm", None, ["length"], ["contact_radius"]), ("mu_prep", "UC3", [0.2], [0.21])])
    assert _say("setup", v)["st_stale"] == (
        "made with another configuration than this build's default: robustness.nc: it was made before the files "
        "recorded their configuration (an earlier default)\n"
        "made with another configuration than this build's default: paper_size_default.nc: lever_arm ['length'] "
        "(default ['contact_radius']); μ_prep of UC3 [0.2] (default [0.21])")


def test_setup_values_of_the_committed_ensembles():
    ens = status_tables.load_ensembles(BEYOND)
    v = status_book.setup_values(_hist(), ens["quick"], ens["paper"], NOT_RUN)
    verdict = status_tables.at_paper_size(ens["paper"])
    assert (v["n_quick"], v["n_paper"], v["scale"]) == (5, 3, "quick") and v["n_held"] == len(verdict["held"])
    assert repr(v["glue"]["paper_not_list"]) == ", ".join(verdict["not"])
    assert v["glue"]["paper_n_claims"] == 12 and "paper_nl" in v["glue"] and "n_particles_paper" in v["glue"]
    assert v["stale"] == [] and _say("setup", v)["paper_seeds_text"].startswith("seeds 1–3, ")
    without = status_book.setup_values(_hist("ci"), ens["quick"], None, NOT_RUN)
    assert without["n_paper"] == 0 and without["glue"]["paper_held_list"] == Plain(NOT_RUN)
    assert _say("setup", without)["paper_held"] == "–"


def _result(cid, outcome, **details):
    return ClaimResult(cid, "the paper says", "we get", outcome, details)


@pytest.mark.parametrize("details, text", [
    ({"pearson_r": {"UC1": 0.99996, "UC3": 0.99991}, "walled_tests": ["UC1", "UC3"]},
     "its ✔ on this build says only that the mean normal force follows p′/Z in every test (Pearson r ≥ 0.9999, "
     "the criterion 0.99); the Love–Weber identity Σ f_n ℓ = 3p′V behind it is not checked on the walled files "
     "(UC1, UC3), whose snapshots hold no ball–wall contacts: it is tested with the wall contacts in "
     "tests/physics/test_walls.py"),
    ({"pearson_r": {"UC1": 0.987654}, "identity_snapshots": 12},
     "the mean normal force follows p′/Z in every test (Pearson r ≥ 0.9876, the criterion 0.99), and the "
     "Love–Weber identity Σ f_n ℓ = 3p′V behind it holds at 12 snapshots")])
def test_the_verification_note_says_what_the_outcome_rests_on(details, text):
    results = [_result("UC1-force-trends", "reproduced"), _result("UC3-force-trends", "partly"),
               _result("fn-tracks-p-over-Z", "reproduced", **details)]
    v = status_book.build_values(results, _hist())
    assert _say("build", v)["verification_note"] == text
    assert v["glue"] == {"n_claims": 2, "n_reproduced": 1, "n_partly": 1, "n_not": 0, "n_particles": 4000,
                         "build_seed": 1, "scale_here": Plain("quick")}


@pytest.mark.parametrize("case, start", [
    ("no-s-star", "no s puts the loose sample's flow boundary"),
    ("pending", "the flow boundary reaches the band at s* = 0.162; the check of N_L there has not run yet"),
    ("fail", "the flow boundary reaches the band at s* = 0.162, where the median N_L at quick scale is 3.6 (the "
             "paper's 9th cycle falls at s ≈ 0.44): one value of s cannot meet both"),
    ("pass", "the flow boundary reaches the band at s* = 0.162, and its quick-scale N_L (3.6) lets the paper-size")])
def test_the_rolling_limit_s_outcome_by_case(case, start):
    v = {"precheck": case, "rs_s_star": "0.162", "rs_nl_at_star": "3.6", "rs_nl_cross": "0.44"}
    assert _say("rolling_scale", v)["st_rs_outcome"].startswith(start)


def test_the_rolling_limit_s_values_of_the_committed_map():
    v = status_book.rolling_scale_values(BEYOND)
    assert v["precheck"] in ("no-s-star", "pending", "fail", "pass")
    assert v["glue"]["st_rs_n_s"] == v["rs_n_s"] and set(v["glue"]) == {f"st_{k}" for k in v if k.startswith("rs_")}
    assert _say("rolling_scale", v)["st_rs_outcome"]
