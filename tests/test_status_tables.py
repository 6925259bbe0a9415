"""liqdem.studies.status_tables: the scorecard of the chapter 'Status', on hand-made results and files
and on the committed paper-size ensemble."""

from pathlib import Path

import numpy as np
import xarray as xr

from liqdem import claims
from liqdem.claims.spec import ClaimResult
from liqdem.studies import outcomes, status_tables

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"


def _result(cid, outcome, **details):
    return ClaimResult(cid, "the paper says", "we get", outcome, details)


def test_a_claim_holds_in_an_ensemble_when_reproduced_in_most_decided_seeds():
    col = {"a": {"reproduced": 2, "decided": 3}, "b": {"reproduced": 1, "decided": 2}, "c": {"reproduced": 0, "decided": 0}}
    assert status_tables.holds(col, "a") and not status_tables.holds(col, "b")
    assert not status_tables.holds(col, "c") and not status_tables.holds(col, "d")


def test_the_committed_paper_size_ensemble_holds_four_claims_and_partly_reproduces_six():
    paper = status_tables.load_ensembles(BEYOND)["paper"]
    v = status_tables.at_paper_size(paper)
    assert v["n_claims"] == 12 and len(v["held"]) == 4 and len(v["partly"]) == 6
    assert v["not"] == ["UC3-static-liquefaction", "UC1-cyclic-ninth-cycle"]
    assert "UC2-quasi-steady-state" in v["held"] and "UC3-force-trends" in v["partly"]  # ≈ ≈ ≈: partly, not 'not'
    groups = v["held"] + v["partly"] + v["not"]
    assert len(set(groups)) == len(groups) == 12 and "fn-tracks-p-over-Z" not in groups
    assert all(status_tables.holds(outcomes.column(paper), c) for c in v["held"])
    assert status_tables.at_paper_size(None) == {"n_claims": 12, "verdict": {}, "held": [], "partly": [], "not": []}
    marks = status_tables.verdict_marks(v, "not")
    assert repr(marks) == "UC3-static-liquefaction, UC1-cyclic-ninth-cycle"
    assert marks._repr_html_().count('data-scope="paper" data-verdict="not"') == 2


def test_the_scorecard_marks_every_outcome_with_its_scope():
    ens = status_tables.load_ensembles(BEYOND)
    results = [_result("UC3-static-liquefaction", "reproduced"),
               _result("fn-tracks-p-over-Z", "reproduced", pearson_r={"UC1": 0.99, "UC3": 0.97}, walled_tests=["UC1"])]
    rows = status_tables.scorecard(results, ens["quick"], ens["paper"])
    assert rows[0][0] == "UC3-static-liquefaction" and rows[1][0].endswith("(correlation only, see below)")
    assert 'data-scope="build" data-verdict="reproduced">✔</span>' in rows[0][1]
    assert 'data-scope="paper" data-verdict="not">0 of 3  (✘ ✘ ✘)</span>' in rows[0][3]
    assert 'data-claim="UC3-static-liquefaction" data-scope="quick" data-verdict="reproduced"' in rows[0][2]


def test_a_chapter_s_claim_verdicts_are_the_scorecard_s_and_its_marks_carry_their_scope():
    ens = status_tables.load_ensembles(BEYOND)
    got = status_tables.claim_verdicts([_result("UC3-static-liquefaction", "partly")], ens)
    assert got["build"] == {"UC3-static-liquefaction": "partly"}
    assert {c: got["paper"][c] for c in status_tables.at_paper_size(ens["paper"])["verdict"]} == \
        status_tables.at_paper_size(ens["paper"])["verdict"]  # the one rule of every page
    words = {"mark": "{claim}: {verdict}", "none": "none here"}
    m = status_tables.claim_marks(got, ["UC1-no-liquefaction", "UC3-static-liquefaction"], "paper", words)
    assert [(x.claim, x.verdict) for x in m.marks] == [("UC1-no-liquefaction", "reproduced"),
                                                        ("UC3-static-liquefaction", "not reproduced")]
    assert 'data-scope="paper" data-verdict="not">UC3-static-liquefaction: not reproduced<' in m._repr_html_()
    assert status_tables.claim_marks(got, ["UC1-no-liquefaction"], "build", words).marks == []
    assert status_tables.claim_verdicts([], {"paper": None})["paper"] == {}


def test_the_verification_note_says_what_the_outcome_rests_on():
    walled = _result("fn-tracks-p-over-Z", "reproduced", pearson_r={"UC1": 0.99, "UC3": 0.97}, walled_tests=["UC1", "UC3"])
    v = status_tables.verification(walled)
    assert v == {"r_min": 0.97, "identity_checked": False, "walled": ["UC1", "UC3"], "snapshots": 0}
    w = status_tables.verification_of([_result("UC1-force-trends", "reproduced"), walled])
    assert w == {**v, "symbol": "✔", "r_floor": 0.97, "criterion": claims.CORRELATION_MIN}
    periodic = _result("fn-tracks-p-over-Z", "reproduced", pearson_r={"UC1": 0.987654}, identity_snapshots=12)
    assert status_tables.verification(periodic)["identity_checked"]
    p = status_tables.verification_of([periodic])
    assert (p["identity_checked"], p["snapshots"], p["r_floor"]) == (True, 12, 0.9876)     # rounded down
    assert status_tables.verification(_result("UC1-force-trends", "reproduced")) is None


def test_the_sizes_of_the_scales_are_written_as_the_book_writes_them():
    assert {k: repr(v) for k, v in status_tables.scale_sizes().items()} == {
        "n_particles_paper": "13 528", "n_particles_quick": "4000", "n_particles_ci": "1000"}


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
    assert len(c) == 12 and repr(c["QSS_DROP"]) == "2 %"


def test_the_registry_rows_and_the_details_of_each_result():
    rows = status_tables.registry_rows()
    assert len(rows) == len(claims.REGISTRY)
    assert [r for r in rows if r[0] == "fn-tracks-p-over-Z"][0][1].endswith(" (+ samples)")
    lines = status_tables.details([_result("UC3-force-trends", "partly", n=3, trend=[1, 2], r=0.5)])
    assert lines == ["≈ UC3-force-trends: partly", "    n: 3", "    r: 0.5"]


def test_the_default_calibration_is_named_by_its_record(monkeypatch):
    from liqdem import presets
    from liqdem.studies.tables import number
    rec = presets.CALIBRATIONS[(presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)]["row"]
    v = {k: repr(x) for k, x in status_tables.default_calibration().items()}
    n = len(rec["seeds"])
    assert v == {"dc_seeds": f"{number(n)} seed{'s' if n != 1 else ''}",
                 "dc_scale": rec["scale"], "dc_n_particles": status_tables.particles(presets.SCALES[rec["scale"]])}
    assert status_tables.particles(13528) == "13 528" and status_tables.particles(4000) == "4000"
    monkeypatch.setattr(presets, "CALIBRATIONS", {})
    assert {repr(x) for x in status_tables.default_calibration().values()} == {"–"}
