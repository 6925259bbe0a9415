"""The preparation chapter's values for its words (``book/words/preparation.yml``): numbers, names and
case codes.

Each function gathers what one of the chapter's cells shows and glues: the studies decide (the void
ratios' verdict, the rate check's reading, the φ0 at which the loose sample flows), these functions
collect their outcomes, and the chapter's words file holds the sentences. Each returns ``values``
(glued as they are: numbers the page formats, :class:`~.tables.Plain` texts) beside the flat values
and case codes of its words section, and the rows of the cell's tables. Void ratios are dimensionless.
"""

from __future__ import annotations

from pathlib import Path

from . import paper_preparation as pp, paper_size as ps, paper_size_tables as pst, paper_values, preparation_rate
from . import size_tables, status_tables, void_ratios as vr
from .sources import beyond_dir, load_beyond, repo_root
from .tables import Plain, number
from .verdicts import Mark

ONE_FILE = ("rate_periodic", "rate_walls", "rate_walls_int", "rate_mean_periodic", "rate_mean_walls",
            "rate_mean_walls_int")
"""The rate check's numbers that need its file (None without it): the words say so in their place."""


def seed_count(name: str, n: int | None) -> dict:
    """A count of seeds for the words' seed choice: ``name`` (how many, None where unknown) and
    ``<name>_words`` (:func:`~.tables.number`: 'three'; "" for None)."""
    return {name: n, f"{name}_words": "" if n is None else number(n)}


def verdict_mark(verdict: str | None, said: dict):
    """The verdict of the paper's three void ratios at its size (:data:`void_ratios.VOID_RATIO_CLAIM`,
    scope "paper") as a mark whose text is the chapter's word for it (``said``: {"reproduced": …,
    "not reproduced": …}); a plain "–" without the ensemble (``verdict`` None)."""
    if verdict is None:
        return Plain("–")
    return Mark(vr.VOID_RATIO_CLAIM, "paper", verdict, said[verdict])


def opening(samples: dict, hist: dict, said: dict, beyond: Path | None = None,
            campaigns: Path | None = None) -> dict:
    """The chapter's opening values: ``values`` to glue as they are (the summary box of
    :func:`void_ratios.headline` on the paper-size ensemble and the rows prepared with the paper's μ_prep,
    ``p_verdict`` (:func:`verdict_mark` in the words ``said``), the scales' sizes, the paper's values, the
    preparation campaigns' settings (:func:`paper_preparation.campaign_values` of ``campaigns``,
    ``book/campaigns`` by default), the compressions' settings, ``p_scatter`` (the seed scatter of e at
    quick scale, :func:`size_tables.sd_span`), the void ratios reached (:func:`void_ratios.reached`, but
    its calibration seeds) and the mass-median diameters (mm, :func:`void_ratios.mass_medians`));
    ``reached_rows`` (the rows of the void ratios reached); for the words ``verdict`` (the claim's outcome
    at the paper's size, None without the ensemble) and the calibration's seeds (:func:`seed_count`
    ``cal_seeds``). ``beyond``: the compact files (``book/data/beyond`` by default)."""
    beyond = Path(beyond or beyond_dir())
    _, closest = pst.calibrated_phi0(pst.load(beyond))        # the rows prepared with the paper's mu_prep
    h = vr.headline(samples, hist, load_beyond("paper_size_default.nc", beyond), closest)
    rows, reached = vr.reached(samples, hist)
    cal_seeds = reached.pop("prep_cal_seeds")
    values = {**h["values"], "p_verdict": verdict_mark(h["verdict"], said), **status_tables.scale_sizes(),
              **paper_values.values(), **pp.campaign_values(campaigns or repo_root() / "book" / "campaigns"),
              **pp.paper_pair(), **pp.protocol_values(),
              "p_scatter": size_tables.sd_span(load_beyond("size.nc", beyond), "quick"),
              **reached, **vr.mass_medians(samples)}
    return {"values": values, "reached_rows": rows, "verdict": h["verdict"], **seed_count("cal_seeds", cal_seeds)}


def rate(checks) -> dict:
    """Is the preparation quasi-static? The rate check of ``checks`` (``preparation_checks.nc``, or None;
    :func:`preparation_rate.check`): its tables' rows (``pairs``, None without the file, and ``groups``),
    ``values`` to glue as they are (the bound, seeds, cloud, scatters and standard errors), and for the
    words the numbers that need the file (:data:`ONE_FILE`, each under its glue name without ``rate_``:
    ``periodic`` … ``mean_walls_int``, None where not run), whether each seed-mean shift is within the bound
    (``periodic_within``, ``walls_within``, ``walls_int_within``: True / False / None), the ``reading``
    ("rate-free", "rate-dependent", "not run"), ``trend`` ("some" / "none": whether any walled group ran at
    I/4) with ``trend_k`` of ``trend_n`` groups whose interior shift grows as the rate falls, and the seed
    counts (:func:`seed_count`) of the check (``n_seeds``) and of the walled samples at the paper's size
    (``paper_walls_seeds``)."""
    r = preparation_rate.check(checks)
    k, n = r["trend"] or (None, None)
    return {"pairs": r["pairs"], "groups": r["groups"],
            "values": {key: v for key, v in r["values"].items() if key not in ONE_FILE},
            **{key.removeprefix("rate_"): r["values"][key] for key in ONE_FILE},
            **{f"{b}_within": r["within"][f"rate_mean_{b}_ok"] for b in ("periodic", "walls", "walls_int")},
            "reading": r["reading"], "trend": "none" if r["trend"] is None else "some", "trend_k": k, "trend_n": n,
            **seed_count("n_seeds", r["n_seeds"]), **seed_count("paper_walls_seeds", vr.paper_walls_seeds(checks))}


def as_stated(beyond: Path | None = None) -> dict:
    """The preparation as the paper states it, from the ``paper_size_*`` files of ``beyond``
    (``book/data/beyond`` by default; :data:`paper_preparation.CAMPAIGNS`): the files for the figure
    (``curve``, the φ0 curve at quick scale, and ``big``, the paper-size runs; None where missing), the
    rows of the three tables (``phi0_rows``, ``paper_rows``, ``rest_rows``, None without their files) and
    the headers of the last two (``paper_header``, ``rest_header``); ``values`` to glue as they are (the
    curve's profile, :func:`paper_preparation.phi0_profile`; the numbers at the paper's size
    (:func:`paper_preparation.at_paper_size`: φ0 and e at the two ends, floats, NaN without the files),
    ``rest_steps``); and for the words ``flows`` and ``flow_phi0`` (whether UC3 flows at some φ0 of the
    curve, and at which), ``uc3_max`` and ``offset`` (the paper-size UC3's largest e and the range of the
    global offsets, None without the files)."""
    runs = ps.load(beyond or beyond_dir())
    curve, big, rest, steps = (runs.get(k) for k in pp.CAMPAIGNS)
    phi0_rows, flow = pp.phi0_rows(curve)
    paper_rows, at_paper = pp.at_paper_size(curve, big)
    rest_rows, at_rest = pp.rest_rows(curve, rest, steps)
    return {"curve": curve, "big": big, "phi0_rows": phi0_rows, "paper_rows": paper_rows, "rest_rows": rest_rows,
            "paper_header": pp.paper_header(big), "rest_header": pp.rest_header(curve, rest, steps),
            "values": {**pp.phi0_profile(curve), **{k: v for k, v in at_paper.items()
                                                    if k not in ("paper_uc3_max", "offset_g")}, **at_rest},
            **flow, "uc3_max": at_paper["paper_uc3_max"], "offset": at_paper["offset_g"]}
