"""The model chapter's values for its words (``book/words/model.yml``): numbers, names and case codes.

Each function gathers what one of the chapter's cells glues: the studies decide (which row is
closest, whether a sample is denser, whether a premise holds), these functions collect their
outcomes into flat values, and the chapter's words file holds the sentences.
"""

from __future__ import annotations

from pathlib import Path

from . import study
from .tables import and_list, number


def setup_values(beyond) -> dict:
    """The chapter's opening values: the default reading (``reading``, ``lever_arm``, ``rolling_radius``),
    ``boundary`` ("walls" / "periodic"), and what the time-step check tried (:func:`model_tables.dt_tried`):
    ``dt_list`` (the factors, "0.1 and 0.05"), ``dt_list_case`` ("some", or the check's case when it tried
    none), ``dt_case``, ``dt_n_tried`` and ``dt_same`` (the factors found the same, joined by "and")."""
    from .. import presets
    from ..params import LEVER_ARM_READINGS
    from .model_tables import dt_tried
    tried = dt_tried(beyond)
    return {"reading": LEVER_ARM_READINGS[presets.ROLLING_LEVER_ARM], "lever_arm": presets.ROLLING_LEVER_ARM,
            "rolling_radius": presets.ROLLING_RADIUS, "boundary": presets.DEFAULT_BOUNDARY,
            "dt_list": and_list(tried["tried"]), "dt_list_case": "some" if tried["tried"] else tried["case"],
            "dt_case": tried["case"], "dt_n_tried": len(tried["tried"]), "dt_same": " and ".join(tried["same"])}


def behaviour_item(r: dict) -> dict:
    """One row's observables for a sentence (:func:`study.behaviour`): ``name``, ``matches``/``of``
    (responses as the paper's of those run), ``liquefied`` of ``ran`` seeds, ``within`` (seeds with N_L
    within ``paper_nl`` ± 2)."""
    b = study.behaviour(r)
    return {"name": study.name(r), "matches": b["matches"][0], "of": b["matches"][1], "liquefied": b["liquefied"],
            "ran": b["ran"], "within": b["within"], "paper_nl": study.PAPER_NL}


def model_form_values(srows: list[dict], beyond) -> dict:
    """The model-form study's outcomes for the chapter's sentences, from its rows (:func:`study.rows`):
    the closest row and the runner-up (``has_best``, ``best_name``, ``has_second``, ``second_name``,
    ``second_distance``, ``second_delta``), the unranked walled rows against the closest
    (``other_walls``: items with ``name``, ``case`` "not-run" / "denser" / "not-denser", ``deltas``),
    whether the walled rows keep their order of density at the paper's size (``order_case`` "none" /
    "same" / "different", ``order_quick``, ``order_paper``), the two readings' contrast per boundary
    (``length_contrast``: :func:`study.reading_contrast` items), the best two rows' behaviour
    (``best_two``: :func:`behaviour_item` items), the rows near the paper's void ratios (``n_near``
    0 / 1 / 2 for "two or more", ``near_rows``), whether the closest is today's default
    (``best_is_default``, ``default``) and the files classified by an earlier rule (``earlier_case``,
    ``earlier_files``, ``earlier_rules``)."""
    from .model_tables import classified_earlier, default_and_near, model_form_values as summary
    mf = summary(srows)
    near = default_and_near(srows)
    best, second = study.closest(srows), study.runner_up(srows)
    others = [{"name": study.name(r), "deltas": "" if d is None else " / ".join(f"{x:+.3f}" for x in d),
               "case": "not-run" if d is None else "denser" if study.denser(d) else "not-denser"}
              for r, d in study.unranked_walls(srows, best)]
    order = study.walls_size_order(srows)
    earlier = classified_earlier(beyond)
    return {**{k: v for k, v in mf.items() if k != "mf_best"},
            "has_best": mf["mf_best"] is not None, "best_name": mf["mf_best"],
            "has_second": second is not None, "second_name": None if second is None else study.name(second),
            "second_distance": None if second is None else second["distance"],
            "second_delta": None if second is None else second["distance"] - best["distance"],
            "other_walls": others,
            "order_case": "none" if order is None else "same" if order["same"] else "different",
            "order_quick": "" if order is None else ", ".join(order["quick"]),
            "order_paper": "" if order is None else ", ".join(order["paper"]),
            "length_contrast": study.reading_contrast(srows, "length", "contact_radius"),
            "best_two": [behaviour_item(r) for r in (best, second) if r is not None],
            "best_is_default": near["best_is_default"], "default": near["default"],
            "n_near": min(len(near["near"]), 2), "near_rows": ", ".join(near["near"]), "e_tol": near["e_tol"],
            "earlier_case": "some" if earlier else "none", "earlier_files": ", ".join(earlier),
            "earlier_rules": ", ".join(sorted(set(earlier.values())))}


def calibrated_values(cal_rows: list[dict]) -> dict:
    """The calibrated rows' behaviour (``calibrated``: :func:`behaviour_item` items) and whether the paper's
    N_L lies between the two readings' seed means (:func:`study.n_l_bracket`: ``between``, ``means``
    "length 7.3, contact_radius 12.0", ``paper_nl``)."""
    means, between = study.n_l_bracket(cal_rows)
    return {"calibrated": [behaviour_item(r) for r in cal_rows], "between": between, "paper_nl": study.PAPER_NL,
            "means": ", ".join(f"{a} {v:.1f}" for a, v in means.items())}


def stage2_values(closest: dict) -> dict:
    """Whether any row prepared with the paper's μ_prep meets the rule's tolerance at its best φ0
    (:func:`paper_size_tables.eligible`): ``any_eligible`` and ``eligible_rows`` ("reading (definition)")."""
    from .paper_size_tables import eligible
    rows = eligible(closest)
    return {"any_eligible": bool(rows), "eligible_rows": ", ".join(f"{a} ({d})" for a, d in rows)}


def stage3_values(s3: dict, picked: dict) -> dict:
    """Stage 3's outcomes for the sentences (:func:`paper_size_tables.stage3`, :func:`~.pick_values`):
    the size shift of e (``shift_case`` "none" / "denser" / "differs", ``shift_min``, ``shift_max``), the
    loose sample of the first row (``uc3_case`` "not-run" / "run", ``uc3_flows`` of ``uc3_n``,
    ``uc3_letters``, ``premise`` "none" / "holds" / "fails"), the pruned cases (``pruned``: items with
    ``test``, ``label``, ``is_uc3``, ``seeds``, ``median_n_l``) and why the pick (``why_case`` "none" /
    "some", ``eligible_case`` "some" / "neither" / "none", ``n_eligible``, ``n_others`` in words,
    ``plural``, ``default_case`` "not" / "only" / "eligible", ``e_tol``, ``deviation``)."""
    shift, uc3, w = s3["e_shift"], s3["uc3"], picked["why"]
    out = {"shift_case": "none" if not shift else "denser" if s3["denser"] else "differs",
           "shift_min": min(shift) if shift else None, "shift_max": max(shift) if shift else None,
           "uc3_case": "run" if uc3 else "not-run", "uc3_flows": s3["uc3_flows"], "uc3_n": len(uc3),
           "uc3_letters": s3["uc3_letters"],
           "premise": "none" if not uc3 else "holds" if s3["premise_holds"] else "fails",
           "pruned": [{"test": t, "label": label, "is_uc3": t == "UC3", "seeds": why.get("seeds"),
                       "median_n_l": why.get("median_n_l")} for t, label, why in s3["pruned"]],
           "why_case": "none" if w is None else "some", "eligible_case": None, "n_eligible": "", "n_others": "",
           "plural": False, "e_tol": None, "deviation": None, "default_case": "not"}
    if w is not None:
        out.update({"eligible_case": "some" if w["eligible"] else "neither" if w["others"] == 2 else "none",
                    "n_eligible": number(w["eligible"]), "n_others": number(w["others"]),
                    "plural": w["eligible"] > 1, "e_tol": w["e_tol"], "deviation": w["deviation"],
                    "default_case": ("only" if w["only_eligible"] else "eligible") if w["default_eligible"] else "not"})
    return out


def rolling_scale_values(beyond: Path) -> dict:
    """The rolling-scale study (:func:`rolling_scale.book_values`) flattened for the words: its values,
    ``outcome`` (the rule's case) and each sentence's case code (``round2``, ``gap``, ``other``, ``cross``,
    ``medians``, ``loose``, ``precheck``); and the study itself under ``study``."""
    from .rolling_scale import book_values
    rs = book_values(beyond)
    return {**rs["values"], **rs["cases"], "outcome": rs["case"], "study": rs}
