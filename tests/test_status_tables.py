"""liqdem.studies.status_tables: the scorecard of the chapter 'Status', on hand-made results and files
and on the committed paper-size ensemble."""

from pathlib import Path

import numpy as np
import xarray as xr

from liqdem import claims
from liqdem.claims.spec import ClaimResult
from liqdem.studies import status_tables

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"


def _result(cid, outcome, **details):
    return ClaimResult(cid, "the paper says", "we get", outcome, details)


def test_a_claim_holds_in_an_ensemble_when_reproduced_in_most_decided_seeds():
    col = {"a": {"reproduced": 2, "decided": 3}, "b": {"reproduced": 1, "decided": 2}, "c": {"reproduced": 0, "decided": 0}}
    assert status_tables.holds(col, "a") and not status_tables.holds(col, "b")
    assert not status_tables.holds(col, "c") and not status_tables.holds(col, "d")


def test_the_committed_paper_size_ensemble_holds_four_claims():
    paper = status_tables.load_ensembles(BEYOND)["paper"]
    v = status_tables.at_paper_size(paper)
    assert v["n_claims"] == 12 and len(v["held"]) == 4
    assert "UC2-quasi-steady-state" in v["held"] and "UC3-static-liquefaction" in v["missed"]
    assert not set(v["held"]) & set(v["missed"]) and "fn-tracks-p-over-Z" not in v["held"] + v["missed"]
    assert status_tables.at_paper_size(None) == {"n_claims": 12, "held": [], "missed": []}


def test_the_runs_of_a_file_combined_part_way_name_the_tests_it_lacks():
    e = np.array([[0.7, 0.8, 0.8, 0.7], [0.7, 0.8, np.nan, np.nan], [0.7, 0.8, 0.8, np.nan]])
    ds = xr.Dataset({"void_ratio_before_shear": (("seed", "test_all"), e)},
                    coords={"seed": [1, 2, 3], "test_all": ["UC1", "UC2", "UC3", "UC1-cyclic"]},
                    attrs={"config_boundary": '["walls"]'})
    r = status_tables.runs(ds)
    assert r["seeds"] == "1–3" and r["boundary"] == ["walls"] and r["lever_arm"] == []
    assert r["lacking"] == [("UC3", [1, 3]), ("UC1-cyclic", [1])]


def test_this_build_s_counts_leave_the_verification_out():
    results = [_result("UC3-force-trends", "reproduced"), _result("UC2-force-trends", "partly"),
               _result("UC1-no-liquefaction", "not reproduced"), _result("UC1-force-trends", "reproduced"),
               _result("fn-tracks-p-over-Z", "reproduced")]
    assert status_tables.build_counts(results) == {"n_claims": 4, "n_reproduced": 2, "n_partly": 1, "n_not": 1}


def test_the_criteria_are_written_as_counts_percentages_and_tolerances(monkeypatch):
    monkeypatch.setattr(claims, "LIQUEFIED_P", 0.123)
    monkeypatch.setattr(claims, "IDENTITY_RTOL", 3e-9)
    monkeypatch.setattr(claims, "NOISE_FACTOR", 2.0)
    c = status_tables.criteria()
    assert (repr(c["LIQUEFIED_P"]), repr(c["IDENTITY_RTOL"]), repr(c["NOISE_FACTOR"])) == ("12.3 %", "3e-09", "2")
    assert len(c) == 11


def test_the_registry_rows_and_the_details_of_each_result():
    rows = status_tables.registry_rows()
    assert len(rows) == len(claims.REGISTRY)
    assert [r for r in rows if r[0] == "fn-tracks-p-over-Z"][0][1].endswith(" (+ samples)")
    lines = status_tables.details([_result("UC3-force-trends", "partly", n=3, trend=[1, 2], r=0.5)])
    assert lines == ["≈ UC3-force-trends: partly", "    n: 3", "    r: 0.5"]
