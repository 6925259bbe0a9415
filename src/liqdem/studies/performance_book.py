"""The performance chapter's values for its words (``book/words/performance.yml``): numbers and case codes.

The step checks decide (:mod:`.step_checks`: whether the default step 0.2 is converged against smaller
steps, which means moved beyond the finest step's seed scatter); these functions collect their outcomes
into flat values, and the chapter's words file holds the sentences.
"""

from __future__ import annotations


def _moved(outside: list[dict]) -> list[dict]:
    return [{"f": f"{o['dt_fraction']:g}", "observable": o["observable"], "shift": o["shift"], "sd": o["sd"]}
            for o in outside]


def timed_values(timed: dict, paper: dict | None) -> dict:
    """The step check of the timed preparation (:func:`step_checks.timed`) for the chapter's verdict:
    ``case`` ("converged", "not-converged", "pending"), ``moved`` (each mean outside the finest step's seed
    scatter: ``f``, the factor as text, ``observable`` "e_UC3" / "e_UC1" / "n_l", ``shift`` and ``sd``, the
    shift of the mean and the finest step's seed standard deviation, in the observable's unit: void ratio or
    cycles); and the same check at the paper's size (:func:`step_checks.timed_paper`, None or without rows
    when ``dt_timed_paper.nc`` is not committed): ``paper`` (committed or not), ``paper_case``,
    ``paper_done`` of ``paper_cases`` (cases finished), ``paper_moved`` and ``paper_judged``: the comparisons of
    the paper-size check whose factors are both complete (``label`` such as "0.2 against 0.1", ``same`` True /
    False) and ``paper_has_judged``, so that a pending check says what it has already found."""
    committed = paper is not None and paper.get("rows") is not None
    judged = [{"label": label, "same": bool(v)} for label, v in (paper or {}).get("verdicts", []) if v is not None]
    return {"case": timed["case"], "moved": _moved(timed["outside"]), "paper": committed,
            "paper_judged": judged if committed else [], "paper_has_judged": committed and bool(judged),
            "paper_case": paper["case"] if committed else "pending",
            "paper_done": paper["done"] if committed else 0, "paper_cases": paper["cases"] if committed else 0,
            "paper_moved": _moved(paper["outside"]) if committed else []}
