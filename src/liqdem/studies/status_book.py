"""The values of the chapter 'Status' (``book/status.md``) for its words (``book/words/status.yml``): numbers,
names and case codes.

Each ``*_values`` function gathers what one of the chapter's cells glues: the studies
(:mod:`.status_tables`, :mod:`.rolling_scale`) decide, these functions flatten their outcomes, and the
chapter's words file holds the sentences.  A function's ``glue`` entry holds what the chapter's roles read
as it is (numbers, and the verdict marks of its ``{glue:}`` roles); everything else is a value or a case
code of the words.
"""

from __future__ import annotations

import xarray as xr

from . import status_tables
from .beyond_book import mismatch_items
from .tables import Plain, seed_span

VERDICT_GROUPS = ("held", "partly", "not")
"""The groups of the paper-size verdict the chapter lists (:func:`.status_tables.at_paper_size`)."""


def ensemble_values(paper: xr.Dataset | None) -> dict:
    """What the default's paper-size ensemble ``paper`` holds (:func:`.status_tables.runs`), for the words:
    ``has_paper``, ``seeds`` ('1–3'), ``boundary`` and ``lever_arm`` (its runs' values, joined by " / "),
    ``lacking`` (items with ``test``, ``n`` and ``span`` of its seeds, for a test with fewer seeds than the
    file) and ``has_lacking``."""
    if paper is None:
        return {"has_paper": False, "seeds": None, "boundary": None, "lever_arm": None, "lacking": [],
                "has_lacking": False}
    ran = status_tables.runs(paper)
    return {"has_paper": True, "seeds": ran["seeds"], "boundary": " / ".join(ran["boundary"]),
            "lever_arm": " / ".join(ran["lever_arm"]),
            "lacking": [{"test": t, "n": len(v), "span": seed_span(v)} for t, v in ran["lacking"]],
            "has_lacking": bool(ran["lacking"])}


def stale_values(quick: xr.Dataset | None, paper: xr.Dataset | None) -> dict:
    """The ensemble files made with another configuration than today's default
    (:func:`.robustness_tables.stale` of :data:`.status_tables.ENSEMBLES`): ``stale`` (items with ``file``,
    "quick" / "paper", and ``name``, the file's name) and ``quick_mismatch``, ``paper_mismatch``
    (:func:`.beyond_book.mismatch_items`)."""
    from .robustness_tables import stale
    got = stale({"quick": quick, "paper": paper})
    return {"stale": [{"file": k, "name": status_tables.ENSEMBLES[k]} for k in got],
            **{f"{k}_mismatch": mismatch_items(got.get(k)) for k in ("quick", "paper")}}


def setup_values(hist: dict, quick: xr.Dataset | None, paper: xr.Dataset | None, not_run: str) -> dict:
    """The chapter's opening values: :func:`ensemble_values` of ``paper``, :func:`stale_values`, ``n_held``
    (the claims the paper-size ensemble holds in most seeds), ``scale`` (this build's, from ``hist``, the
    history files), ``n_quick`` and ``n_paper`` (the ensembles' seeds, 0 without a file), and ``glue``: the
    paper-size verdict (``paper_n_claims``; ``paper_<group>_list``, the verdict marks of each of
    :data:`VERDICT_GROUPS`, or ``not_run``, the chapter's words for a missing ensemble), the seed counts, the
    particles of every scale and the paper's values (:func:`.paper_values.values`)."""
    from .paper_values import values
    verdict = status_tables.at_paper_size(paper)
    n_quick, n_paper = (0 if ds is None else int(ds.sizes["seed"]) for ds in (quick, paper))
    lists = {f"paper_{k}_list": status_tables.verdict_marks(verdict, k) if paper is not None else Plain(not_run)
             for k in VERDICT_GROUPS}
    return {**ensemble_values(paper), **stale_values(quick, paper), "n_held": len(verdict["held"]),
            "scale": str(hist["UC1"].attrs["scale"]), "n_quick": n_quick, "n_paper": n_paper,
            "glue": {"paper_n_claims": verdict["n_claims"], **lists, "n_quick": n_quick, "n_paper": n_paper,
                     **status_tables.scale_sizes(), **values()}}


def build_values(results, hist: dict) -> dict:
    """This build's claims (``results``: :func:`liqdem.claims.evaluate_all`; ``hist``: its history files):
    what the verification row rests on (:func:`.status_tables.verification_of`: ``identity_checked``,
    ``symbol``, ``r_floor``, ``criterion``, ``snapshots``, ``walled`` joined by ", ") and ``glue``: the counts
    of the outcomes (:func:`.status_tables.build_counts`), ``n_particles``, ``build_seed`` and ``scale_here``."""
    uc1 = hist["UC1"].attrs
    v = status_tables.verification_of(results)
    return {**v, "walled": ", ".join(v["walled"]),
            "glue": {**status_tables.build_counts(results), "n_particles": int(uc1["n_particles"]),
                     "build_seed": int(uc1["seed"]), "scale_here": Plain(str(uc1["scale"]))}}


def rolling_scale_values(beyond) -> dict:
    """The rolling limit's map (:func:`.rolling_scale.book_values`) for the words: its values (``rs_*``) and
    ``precheck``, the case of the check of N_L at s*; ``glue``: its values as ``st_rs_*``."""
    from .rolling_scale import book_values
    rs = book_values(beyond)
    return {**rs["values"], "precheck": rs["precheck"]["case"], "glue": {f"st_{k}": v for k, v in rs["values"].items()}}
