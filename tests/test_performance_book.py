"""liqdem.studies.performance_book: the performance chapter's values and case codes, and its words rendered
from them (book/words/performance.yml)."""

import pytest

from liqdem.studies import performance_book as book, step_checks, words
from liqdem.studies.sources import load_beyond

STEP_WORDS = {"reference": "reference", "one-failed": "1 case failed", "failed": "{failed} cases failed",
              "same": "same", "differs": "differs", "incomplete": "not complete"}


def _timed(case, outside=()):
    return {"case": case, "outside": [{"dt_fraction": f, "observable": o, "shift": s, "sd": sd} for f, o, s, sd in outside]}


def test_the_timed_check_names_what_moved():
    v = book.timed_values(_timed("converged", [(0.1, "n_l", -0.667, 0.577), (0.2, "e_UC3", 0.0123, 0.004)]), None)
    assert v["paper"] is False and [m["f"] for m in v["moved"]] == ["0.1", "0.2"]
    got = words.sentences("performance", "timed", v)
    assert got["timed_moved"].text == ("the mean N_L at 0.1 (moved -0.67 against a seed standard deviation of 0.58); "
                                       "UC3's e at 0.2 (moved +0.012 against a seed standard deviation of 0.004)")
    assert got["timed_verdict"].text.startswith("0.2 gives the same e, UC3 responses and N_L as both smaller steps")
    assert got["timed_verdict"].text.endswith("outside the finest step's seed scatter: " + got["timed_moved"].text)
    assert got["timed_paper"].text == "has not been committed yet"


def _paper(case, done=5, cases=18, outside=()):
    return {**_timed(case, outside), "rows": [], "done": done, "cases": cases}


@pytest.mark.parametrize("case, start, paper", [
    ("not-converged", "0.2 differs from a smaller step",
     "its verdict waits for the cases still running (they resume where they stopped)"),
    ("pending", "the check is not complete yet", "0.2 gives the same e, UC3 responses and N_L as both smaller steps "
                                                 "at the paper's size too (outside the finest step's seed scatter: "
                                                 "UC3's e at 0.1 (moved +0.005 against a seed standard deviation of "
                                                 "0.002))")])
def test_the_timed_check_s_other_cases(case, start, paper):
    at_paper = _paper("pending") if case == "not-converged" else _paper("converged", 18, 18, [(0.1, "e_UC3", 0.005, 0.002)])
    got = words.sentences("performance", "timed", book.timed_values(_timed(case), at_paper))
    assert got["timed_verdict"].text.startswith(start) and got["timed_moved"].text == "nothing"
    n = "5 of its 18" if case == "not-converged" else "18 of its 18"
    assert got["timed_paper"].text.startswith(f"is in dt_timed_paper.nc, {n} cases finished so far")
    assert got["timed_paper"].text.endswith(paper)


def test_the_timed_check_on_the_committed_files():
    timed = step_checks.timed(*(load_beyond(f) for f in step_checks.TIMED_FILES), STEP_WORDS)
    v = book.timed_values(timed, step_checks.timed_paper(load_beyond(step_checks.TIMED_PAPER_FILE), STEP_WORDS))
    assert v["case"] == timed["case"] and len(v["moved"]) == len(timed["outside"])
    got = words.sentences("performance", "timed", v)
    assert got["timed_moved"].text.count(" (moved ") == len(timed["outside"])


def test_a_pending_paper_check_says_what_it_has_judged():
    """While some factors are incomplete, the comparisons whose factors are both complete are said."""
    paper = {**_paper("pending", 12, 18), "verdicts": [("0.1 against 0.05", None), ("0.2 against 0.05", None),
                                                      ("0.2 against 0.1", True)]}
    got = words.sentences("performance", "timed", book.timed_values(_timed("converged"), paper))
    assert got["timed_paper"].text.endswith("its verdict waits for the cases still running (they resume where they "
                                            "stopped); judged so far: 0.2 against 0.1, the same within the seed scatter")
    paper["verdicts"] = [("0.1 against 0.05", False), ("0.2 against 0.05", None), ("0.2 against 0.1", None)]
    got = words.sentences("performance", "timed", book.timed_values(_timed("converged"), paper))
    assert got["timed_paper"].text.endswith("judged so far: 0.1 against 0.05, not the same")
    paper["verdicts"] = [("0.2 against 0.1", None)]
    got = words.sentences("performance", "timed", book.timed_values(_timed("converged"), paper))
    assert got["timed_paper"].text.endswith("(they resume where they stopped)")
