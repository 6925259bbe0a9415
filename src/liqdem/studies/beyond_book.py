"""The values of the chapter 'Beyond the paper' (``book/beyond.md``) for its words (``book/words/beyond.yml``):
numbers, names, case codes and the rows of its tables.

Each ``*_values`` function gathers what one of the chapter's cells glues: the studies
(:mod:`.robustness_tables`, :mod:`.resistance_curve`, :mod:`.size_tables`) decide, these functions
flatten their outcomes, and the chapter's words file holds the sentences.  A function's ``glue`` entry
holds the numbers the chapter's roles read as they are (some with a format of their own,
``{glue:text}`e_std_max:.3f```); everything else is a value or a case code of the words.  Stresses in kPa.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from . import resistance_curve, robustness_tables, size_tables
from .tables import Plain, html_table, number

FILES = ("robustness", "csr", "size")
"""The chapter's three compact files in ``book/data/beyond/`` (``<name>.nc``)."""

SIZES = ("ci", "quick", "paper")
"""The scales of the size check the chapter quotes."""

SIZE_HEADER = ["scale", "N", "test", "seeds", "e before shear (global)", "interior e", "response per seed",
               "q peak (kPa)", "claims: response / force trends"]
"""The size table's header (the rows: :func:`.size_tables.table_rows`)."""

WALL_TIME_HEADER = ["test", "seed", "preparation (min)", "test (min)"]
"""The header of the paper-scale wall times (the rows: :func:`.size_tables.wall_time_rows`)."""

STALE_FIGURE_NOTE = "made with another configuration than the default"
"""The resistance figure's note when ``csr.nc`` was made with another configuration than the default."""


def load(beyond) -> tuple[dict[str, xr.Dataset], xr.Dataset | None]:
    """The chapter's files of ``beyond``: ({name: Dataset} of :data:`FILES`, the default's paper-size
    ensemble ``paper_size_default.nc`` or None)."""
    from .status_tables import load_ensembles
    beyond = Path(beyond)
    return {name: xr.load_dataset(beyond / f"{name}.nc") for name in FILES}, load_ensembles(beyond)["paper"]


def mismatch_items(why) -> list[dict]:
    """How a file differs from today's default (:func:`.robustness_tables.stale`'s ``(setting, sample, got,
    default)`` tuples; None or [] for none) as items for the words: ``kind`` (the setting, "unrecorded" for
    a file that does not record its configuration, "mu_prep" for one sample's μ_prep), ``sample``, ``got``,
    ``want``."""
    return [{"kind": k, "sample": s, "got": got, "want": want} for k, s, got, want in why or ()]


def seed_count(prefix: str, n: int) -> dict:
    """A count of seeds for the words: ``<prefix>`` (the count) and ``<prefix>_words`` ('five')."""
    return {prefix: int(n), f"{prefix}_words": number(int(n))}


def setup_values(files: dict[str, xr.Dataset], uc1: xr.Dataset) -> dict:
    """The chapter's opening values: the seed counts (``rob_n``, ``csr_n``, ``size_n_<scale>`` of
    :data:`SIZES`, 0 where the scale did not run; each with its ``_words``), the CSRs of ``csr.nc``
    (``csr_values``: items with ``csr``), the files made with another configuration than today's default
    (``stale``: items with ``file`` and ``name``, ``all_default``; ``<file>_mismatch``:
    :func:`mismatch_items` of each of :data:`FILES`) and ``glue``: the particles of every scale, the
    paper's targets, the seed lists of the size check (``size_seedlist_<scale>``), the time-step fraction
    ``study_dt`` and the ``contact_radius`` lever arm at the start of ``uc1``, UC1's history
    (:func:`.model_tables.contact_radius_lever`)."""
    from ..presets import STUDY_DT_FRACTION
    from .model_tables import contact_radius_lever
    from .status_tables import scale_sizes
    counts = size_tables.seed_counts(files["size"])
    stale = robustness_tables.stale(files)
    out = {"glue": {**contact_radius_lever(uc1), **scale_sizes(), **size_tables.paper_targets(),
                    **{k: v for k, v in counts.items() if k.startswith("size_seedlist_")},
                    "study_dt": Plain(f"{STUDY_DT_FRACTION:g}")},
           **seed_count("rob_n", files["robustness"].sizes["seed"]), **seed_count("csr_n", files["csr"].sizes["seed"]),
           "csr_values": [{"csr": float(x)} for x in files["csr"]["csr"].values],
           "stale": [{"file": k, "name": k} for k in stale], "all_default": not stale}
    for sc in SIZES:
        out.update(seed_count(f"size_n_{sc}", counts.get(f"size_nseeds_{sc}", 0)))
    for k in FILES:
        out[f"{k}_mismatch"] = mismatch_items(stale.get(k))
    return out


def void_ratio_table(rob: xr.Dataset) -> tuple[list, list]:
    """(rows, header) of the void ratios before shear per seed (:func:`.robustness_tables.void_ratio_rows`)."""
    return (robustness_tables.void_ratio_rows(rob),
            ["sample"] + [f"seed {s}" for s in rob["seed"].values] + ["mean", "std"])


def claim_table(rob: xr.Dataset, column: dict) -> tuple[list, list]:
    """(rows, header) of how often each claim holds over the seeds (:func:`.robustness_tables.marked_claim_rows`,
    HTML: ``html_table(..., escape=False)``); ``column`` is :func:`.outcomes.column` of ``rob``."""
    seeds = ", ".join(map(str, rob["seed"].values))
    return (robustness_tables.marked_claim_rows(rob, column),
            ["claim", "✔ seeds", "seeds decided", f"per seed ({seeds})"])


def spread_values(rob: xr.Dataset, column: dict) -> dict:
    """What the seeds' spread says (:func:`.robustness_tables.spread`): the claims reproduced in every, some and
    no seed (``claims_every``, ``claims_some``, ``claims_never``: items with ``name``, ``k`` of ``n``) and
    ``glue``, the spread's numbers (N_L per seed, counts, e's standard deviation, q in kPa)."""
    sp = robustness_tables.spread(rob, column)
    lists = ("claims_every", "claims_some", "claims_never")
    return {"glue": {k: v for k, v in sp.items() if k not in lists}, **{k: sp[k] for k in lists}}


def grid_values(amps: dict) -> dict:
    """The amplitudes of the resistance curve's file (:func:`.resistance_curve.amplitudes`) for the words:
    ``ran`` and ``left`` (items with ``q``, kPa), ``seeds`` (items with ``seed``) and ``has_left``."""
    return {"ran": [{"q": q} for q in amps["ran"]], "left": [{"q": q} for q in amps["left"]],
            "seeds": [{"seed": s} for s in amps["seeds"]], "has_left": bool(amps["left"])}


def csr_values(csr: xr.Dataset, spec) -> dict:
    """The resistance curve's runs against its campaign's grid (``spec``, the campaign file ``csr.yaml``):
    :func:`grid_values`; whether ``csr.nc`` was made with another configuration than the default
    (``csr_stale``, ``csr_mismatch``: :func:`mismatch_items`; ``figure_note``, the figure's note, "" for
    none); ``table`` (rows, header: :func:`.resistance_curve.table_rows`) and ``glue``, the protocol's and
    the paper's numbers (:func:`.robustness_tables.protocol_values`)."""
    from ..campaign.spec import load_spec
    planned = load_spec(spec).grid["q_amp_kpa"]
    why = robustness_tables.stale({"csr": csr}).get("csr")
    header = ["q_amp (kPa)", "CSR"] + [f"seed {s}" for s in csr["seed"].values] + ["median (liquefied)"]
    return {**grid_values(resistance_curve.amplitudes(csr, planned)), "csr_stale": bool(why),
            "csr_mismatch": mismatch_items(why), "figure_note": STALE_FIGURE_NOTE if why else "",
            "table": (resistance_curve.table_rows(csr), header),
            "glue": robustness_tables.protocol_values(csr, planned)}


def fit_values(fit: dict | None) -> dict:
    """The power law CSR = a N_L^-b through the liquefied runs (:func:`.resistance_curve.power_law`; None
    without one) for the words: ``has_fit``, ``a``, ``b``, ``runs``; ``glue``: ``csr_b`` (NaN without a fit)."""
    fit = fit or {}
    return {"has_fit": bool(fit), "a": fit.get("a"), "b": fit.get("b"), "runs": fit.get("runs"),
            "glue": {"csr_b": fit.get("b", float("nan"))}}


def threshold_values(threshold: dict, seeds: list[tuple]) -> dict:
    """Where the curve starts (:func:`.resistance_curve.threshold`, ``threshold``) and each seed's last
    amplitude without and first with liquefaction (:func:`.resistance_curve.seed_thresholds`, ``seeds``):
    ``has_low``, ``low_q`` (kPa) and ``low_ru`` (the smallest amplitude without liquefaction when it is not
    the largest one), ``seed_thresholds`` (items with ``seed``, ``has_pair``, ``lo``, ``hi``, kPa) and
    ``glue``, the threshold's numbers."""
    low = threshold.get("low")
    return {"has_low": low is not None, "low_q": None if low is None else low[0],
            "low_ru": None if low is None else low[1],
            "seed_thresholds": [{"seed": s, "has_pair": hi is not None, "lo": lo, "hi": hi} for s, lo, hi in seeds],
            "glue": {k: v for k, v in threshold.items() if k != "low"}}


def resistance_values(csr: xr.Dataset) -> tuple[dict, dict]:
    """(:func:`fit_values`, :func:`threshold_values`) of ``csr.nc``."""
    return (fit_values(resistance_curve.power_law(csr)),
            threshold_values(resistance_curve.threshold(csr), resistance_curve.seed_thresholds(csr)))


def evidence_values(evidence: dict) -> dict:
    """What the verdict at the paper's size rests on (:func:`.size_tables.paper_evidence`) for the words: the
    size check's own paper-scale runs (``own_case`` "none" / "one" / "many", ``own_seeds``, ``own_uc3``,
    "–" for no letter) and the default's paper-size ensemble (``has_ens``, ``ens_n`` and ``ens_n_words``
    seeds, 0 without it, ``ens_seeds``, ``ens_uc3``)."""
    own, ens = evidence["own"], evidence["ensemble"]
    return {"own_case": "none" if own is None else "one" if own["n"] == 1 else "many",
            "own_seeds": None if own is None else own["seeds"], "own_uc3": None if own is None else own["uc3"] or "–",
            "has_ens": ens is not None, **seed_count("ens_n", 0 if ens is None else ens["n"]),
            "ens_seeds": None if ens is None else ens["seeds"], "ens_uc3": None if ens is None else ens["uc3"]}


def verdict_values(against: dict) -> dict:
    """The responses at the size check's largest scale against the paper's (:func:`.size_tables.against_paper`)
    for the words: ``scale``, ``differ`` (items with ``test``, ``got``, ``want``), ``as_paper`` (items with
    ``test``), and the counts ``n_differ`` and ``n_as_paper`` (2 for two or more)."""
    return {"scale": against["scale"], "differ": [{"test": t, "got": g, "want": w} for t, g, w in against["differ"]],
            "as_paper": [{"test": t} for t in against["as_paper"]],
            "n_differ": min(len(against["differ"]), 2), "n_as_paper": min(len(against["as_paper"]), 2)}


def size_values(size: xr.Dataset, paper: xr.Dataset | None) -> dict:
    """The size check's outcomes: :func:`evidence_values` and :func:`verdict_values` of ``size.nc`` (and the
    default's paper-size ensemble ``paper``), and ``glue``: the numbers of what the sizes say
    (:func:`.size_tables.values`) and ``b_uc3_paper``, the loose sample's flow at the paper's size as a
    verdict mark (:func:`.verdicts.stated`)."""
    from . import verdicts
    from .status_tables import at_paper_size
    flow = at_paper_size(paper)["verdict"].get("UC3-static-liquefaction")
    return {**evidence_values(size_tables.paper_evidence(size, paper)),
            **verdict_values(size_tables.against_paper(size)),
            "glue": {**size_tables.values(size),
                     "b_uc3_paper": verdicts.stated("UC3-static-liquefaction", "paper", flow)}}


def wall_values(size: xr.Dataset, tts: dict | None) -> dict:
    """The paper-scale run's wall times: ``has_rows`` and ``table`` (the HTML table of
    :func:`.size_tables.wall_time_rows`, None without paper-scale runs), and ``glue``: UC1-cyclic's N_L per
    seed at quick and paper scale (``size_nl_<scale>``, a str: a Plain "15, 12" would read back as a
    tuple) and the clean paper-scale run's record ``tts`` (:func:`.benchmarks.clean_run`)."""
    from .benchmarks import clean_run
    rows = size_tables.wall_time_rows(size)
    return {"has_rows": bool(rows), "table": html_table(rows, WALL_TIME_HEADER) if rows else None,
            "glue": {**{f"size_nl_{sc}": size_tables.cyclic_n_l(size, sc) for sc in ("quick", "paper")},
                     **clean_run(tts)}}


def mu_gap_values(rob: xr.Dataset) -> dict:
    """|μ_prep(UC3) − μ_prep(UC2)| of the robustness runs (:func:`.robustness_tables.mu_prep_gap`): ``has_gap``
    (whether the file records it) and ``gap``."""
    gap = robustness_tables.mu_prep_gap(rob)
    return {"has_gap": gap is not None, "gap": gap}
