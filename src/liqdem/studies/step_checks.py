"""Is a larger time step safe?  The checks of :mod:`.dt_check` on the committed campaign files, laid out
as the performance chapter's tables.

Inputs (``book/data/beyond``): ``dt_convergence.nc`` (UC3 and UC1-cyclic at the factors 0.2, 0.3, 0.4,
seeds 1–3) and its ``dt_convergence_failures.json``, ``dt_convergence_size.nc`` (the monotonic tests at
0.3, five seeds, ci and quick scale), ``size.nc`` (the same at 0.2) and ``dt_convergence_uc3.nc`` (UC3,
seeds 6–10, both factors).  The factor f is the step over the stable step (–).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..claims.responses import LETTER, response_names
from ..paper import TABLE1
from . import dt_check
from .sources import beyond_dir, load_beyond
from .tables import Plain, seed_span

POOLED_HEADER = ["dt fraction", "seeds", "UC3 response per seed", "seeds that flow", "shift of the fraction that flows",
                 "verdict"]


def convergence(ds, words: dict) -> dict:
    """The three-seed check of ``dt_convergence.nc``: ``rows`` and ``header`` of its table (the readings in
    the chapter's ``words``, :func:`.dt_check.table`) and
    ``verdicts`` {factor: True (the same within the seed scatter) / False / None (not complete)} for every
    factor but the reference; ``rows`` None and no verdicts without the file."""
    if ds is None:
        return {"rows": None, "header": [], "verdicts": {}}
    dt_rows = dt_check.rows(ds)
    rows, header = dt_check.table(dt_rows, words)
    verdicts = {c["dt_fraction"]: c["safe"] for c in dt_check.compare(dt_rows) if c["dt_fraction"] != dt_check.REFERENCE}
    return {"rows": rows, "header": header, "verdicts": verdicts}


def failures(d=None) -> list[dict]:
    """The failed cases of the convergence campaign (each with test, seed, dt_fraction and error); none
    where the record is missing."""
    f = Path(beyond_dir() if d is None else d) / "dt_convergence_failures.json"
    return json.loads(f.read_text()) if f.exists() else []


def size_tables(size_ref, size_new) -> list[tuple[list, list]]:
    """(rows, header) of :func:`.dt_check.size_claims` for every scale of ``size_new`` that ``size_ref``
    has too; none without either file."""
    if size_ref is None or size_new is None:
        return []
    return [dt_check.size_claims(size_ref, size_new, str(sc)) for sc in size_new["scale"].values
            if sc in size_ref["scale"].values]


def pooled_uc3(size_ref, size_new, uc3, dt, words: dict) -> tuple[list[list[str]] | None, dict]:
    """UC3's response pooled over ten seeds per factor: a row per factor (:data:`POOLED_HEADER`; its verdict
    the chapter's ``words`` for True, the shift within its tolerance, and False, beyond it; empty for the
    reference) and ``uc3_flows_<f>`` ("k of n" seeds that flow) by factor; None and no values without a file."""
    if size_ref is None or size_new is None or uc3 is None:
        return None, {}
    # dt_convergence.nc holds seeds 1-3 of both factors again: pooled_responses checks they agree
    pooled = dt_check.pooled_responses("UC3", [size_ref, size_new, uc3, dt])
    rows, values = [], {}
    for r in dt_check.count_shift(pooled, "flows"):
        f = r["dt_fraction"]
        ref = f == dt_check.REFERENCE
        rows.append([f"{f:.1f}", seed_span(r["seeds"]), "".join(LETTER.get(pooled[f][s], "·") for s in r["seeds"]),
                     f"{r['count']} of {r['n']}", "reference" if ref else f"{r['shift']:+.2f} (tolerance {r['tolerance']:.2f})",
                     "" if ref else words[r["within"]]])
        values[f"uc3_flows_{f:.1f}"] = Plain(f"{r['count']} of {r['n']}")
    return rows, values


def load_all() -> dict:
    """The files of the checks by name (``dt``, ``size_new``, ``size_ref``, ``uc3``), None where missing."""
    return {"dt": load_beyond("dt_convergence.nc"), "size_new": load_beyond("dt_convergence_size.nc"),
            "size_ref": load_beyond("size.nc"), "uc3": load_beyond("dt_convergence_uc3.nc")}


TIMED_FILES = ("dt_timed_uc3.nc", "dt_timed_cyclic.nc")
TIMED_PAPER_FILE = "dt_timed_paper.nc"
"""The check of the preparation in physical time: UC3 (quick, seeds 1–10) and UC1-cyclic (quick, seeds 1–3)
at the factors 0.2, 0.1 and 0.05, each file with the seeds it has run so far."""
FINEST = 0.05


def timed(uc3, cyclic, words: dict) -> dict:
    """The step check of the timed preparation (``dt_timed_uc3.nc``, ``dt_timed_cyclic.nc``; None when
    missing): ``rows``/``header`` of :func:`.dt_check.table` (in the chapter's ``words``) against the finest
    factor (:data:`FINEST`), ``verdicts``, a list of (label such as "0.2 against 0.05", True / False / None)
    for each other factor against it and for 0.2 against 0.1 (the rolling-scale plan's wording), ``case``
    ("converged": 0.2 the same as both smaller steps; "not-converged"; "pending" while one is incomplete),
    ``outside`` (:func:`outside_scatter` against the finest factor) and glue ``values``: the seeds done per
    test and factor (``timed_uc3_<f>``, ``timed_cyclic_<f>``: "k of n")."""
    if uc3 is None or cyclic is None:
        return _no_check()
    return _judged(dt_check.rows(uc3, cyclic), words, "timed")


def timed_paper(ds, words: dict) -> dict:
    """The same check at the paper's size, from ``dt_timed_paper.nc`` (UC3 and UC1-cyclic in one campaign
    file, seeds 1–3, the factors 0.2, 0.1 and 0.05; None when not committed): as :func:`timed`, its glue
    values named ``timed_paper_uc3_<f>`` / ``timed_paper_cyclic_<f>``, and ``done`` / ``cases`` (the cases
    finished of the grid's)."""
    if ds is None:
        return {**_no_check(), "done": 0, "cases": 0}
    rows = dt_check.rows(ds)
    out = _judged(rows, words, "timed_paper")
    n = [len(r["seeds_of"][k]) for r in rows for k in ("e_UC3", "n_l")]
    ok = [int(np.isfinite(np.asarray(r[k], float)).sum()) for r in rows for k in ("e_UC3", "n_l")]
    return {**out, "done": sum(ok), "cases": sum(n)}


def _no_check() -> dict:
    return {"rows": None, "header": [], "verdicts": [], "values": {}, "case": "pending", "outside": []}


def _judged(rows: list[dict], words: dict, prefix: str) -> dict:
    """:func:`timed`'s judgement of the rows of :func:`.dt_check.rows`; glue values named ``<prefix>_uc3_<f>``."""
    table, header = dt_check.table(rows, words, reference=FINEST)
    verdicts = [(f"{c['dt_fraction']:g} against {FINEST:g}", c["safe"])
                for c in dt_check.compare(rows, reference=FINEST) if c["dt_fraction"] != FINEST]
    verdicts.append(("0.2 against 0.1", next(c["safe"] for c in dt_check.compare(rows, reference=0.1)
                                               if c["dt_fraction"] == 0.2)))
    done = {}
    for r in rows:
        for k, test in (("e_UC3", "uc3"), ("n_l", "cyclic")):
            ok = [s for s, v in zip(r["seeds_of"][k], r[k]) if v == v]          # NaN: not done
            done[f"{prefix}_{test}_{r['dt_fraction']:g}"] = Plain(f"{len(ok)} of {len(r['seeds_of'][k])}")
    of_default = [v for label, v in verdicts if label.startswith("0.2 ")]
    case = ("pending" if None in of_default else "converged" if all(of_default) else "not-converged")
    return {"rows": table, "header": header, "verdicts": verdicts, "values": done, "case": case,
            "outside": outside_scatter(rows, reference=FINEST)}


def outside_scatter(rows, reference: float) -> list[dict]:
    """Every (factor, observable) of :func:`.dt_check.compare` against ``reference`` whose mean moved by
    more than the reference's seed standard deviation: ``{"dt_fraction", "observable", "shift", "sd"}``
    (observables ``e_UC3``, ``e_UC1``, ``n_l``), in the order of the factors."""
    out = []
    for c in dt_check.compare(rows, reference=reference):
        for k in ("e_UC3", "e_UC1", "n_l"):
            m = c.get(k)
            if m and np.isfinite(m["shift"]) and np.isfinite(m["ref_sd"]) and abs(m["shift"]) > m["ref_sd"]:
                out.append({"dt_fraction": c["dt_fraction"], "observable": k, "shift": float(m["shift"]),
                            "sd": float(m["ref_sd"])})
    return out


PAPER_SEEDS_HEADER = ["dt fraction", "seed", "UC3 e", "UC3 exact interior e", "UC3 response", "UC3 p′min/p′0",
                      "UC1-cyclic e", "UC1-cyclic exact interior e", "N_L"]


def paper_seeds(ds) -> dict:
    """Each seed of the paper-size step check (``dt_timed_paper.nc``; None when missing) at each factor with a
    finished case: ``rows`` under :data:`PAPER_SEEDS_HEADER` (the global e before shear, the exact-volume
    interior e inset 2 d50 from the walls, UC3's response letter and smallest p′ over its p′0, UC1-cyclic's
    initial-liquefaction cycle, "none" within the cycles run; "–" where that test is not done) and
    ``header``; rows None without the file."""
    if ds is None:
        return {"rows": None, "header": PAPER_SEEDS_HEADER}
    ds = ds.sel(scale=ds["scale"].values[0]) if "scale" in ds.dims else ds
    p0 = json.loads(ds.attrs.get("campaign_spec", "{}")).get("overrides", {}).get("p0_kpa")
    p0 = TABLE1.p0 if p0 is None else 1e3 * float(p0)
    tests = [str(t) for t in ds["test"].values]

    def cells(r, test, names):
        if test not in tests or r["status"].values[tests.index(test)] != 0:
            return ["–"] * len(names)
        i = tests.index(test)
        return [fmt(r[v].values[i]) for v, fmt in names]

    def e(x):
        return f"{x:.4f}"

    def letter(code):
        return LETTER.get(response_names([code])[0], "?")

    def ratio(p):
        return f"{p / p0:.3f}"

    def cycle(n):
        return f"{int(n)}" if n > 0 else "none"

    uc3 = [("void_ratio_before_shear", e), ("void_ratio_interior_2d50", e), ("response", letter), ("p_min", ratio)]
    cyc = [("void_ratio_before_shear", e), ("void_ratio_interior_2d50", e), ("initial_liquefaction_cycle", cycle)]
    rows = []
    for f in sorted(float(x) for x in ds["dt_fraction"].values):
        for s in (int(x) for x in ds["seed"].values):
            r = ds.sel(dt_fraction=f, seed=s)
            row = cells(r, "UC3", uc3) + cells(r, "UC1-cyclic", cyc)
            if any(c != "–" for c in row):
                rows.append([f"{f:g}", str(s), *row])
    return {"rows": rows, "header": PAPER_SEEDS_HEADER}
