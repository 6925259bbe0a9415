"""The performance chapter's values for its words (``book/words/performance.yml``): numbers and case codes.

The step checks decide (:mod:`.step_checks`: whether the default step 0.2 is converged against smaller
steps, which means moved beyond the finest step's seed scatter); these functions collect their outcomes
into flat values, and the chapter's words file holds the sentences.
"""

from __future__ import annotations


def timed_values(timed: dict, paper) -> dict:
    """The step check of the timed preparation (:func:`step_checks.timed`) for the chapter's verdict:
    ``case`` ("converged", "not-converged", "pending"), ``moved`` (each mean outside the finest step's seed
    scatter: ``f``, the factor as text, ``observable`` "e_UC3" / "e_UC1" / "n_l", ``shift`` and ``sd``, the
    shift of the mean and the finest step's seed standard deviation, in the observable's unit: void ratio or
    cycles) and ``paper``, whether the same check at the paper's size is committed (``paper``: the dataset
    of ``dt_timed_paper.nc``, None without it)."""
    return {"case": timed["case"], "paper": paper is not None,
            "moved": [{"f": f"{o['dt_fraction']:g}", "observable": o["observable"], "shift": o["shift"], "sd": o["sd"]}
                      for o in timed["outside"]]}
