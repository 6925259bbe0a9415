"""The tables and numbers of the robustness campaign (five seeds at quick scale) in the chapter
'Beyond the paper', read from the compact file ``robustness.nc`` (:func:`liqdem.studies.ensemble.robustness`).

Every function takes the file as an :class:`xarray.Dataset` and returns data: rows of a table (lists of
strings), numbers, or the listings the chapter's sentences quote.  Void ratios are dimensionless, stresses
in the file in Pa and returned in kPa where the name says so.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..claims.responses import LETTER
from . import outcomes
from .ensemble import default_mismatch
from .figures import Plain

MONOTONIC = ("UC1", "UC2", "UC3")


def provenance(files: dict[str, xr.Dataset]) -> list[dict]:
    """One dict per compact file of ``files`` ({name: Dataset}): ``name``, ``runs`` (int), ``core_hours``
    (the runs' compute time, h), ``commits`` (the attribute as stored) and ``mismatch``, how the file differs
    from today's default configuration (:func:`~liqdem.studies.ensemble.default_mismatch`; None if it does not)."""
    return [{"name": name, "runs": int(ds.attrs["runs"]), "core_hours": float(ds.attrs["compute_s"]) / 3600,
             "commits": ds.attrs["source_commits"], "mismatch": default_mismatch(ds)} for name, ds in files.items()]


def stale(files: dict[str, xr.Dataset | None]) -> dict[str, list[tuple]]:
    """{name: how it differs} of the files of ``files`` made with another configuration than today's default
    (:func:`~liqdem.studies.ensemble.default_mismatch`); a name without a file (None) is left out."""
    return {name: why for name, ds in files.items() if ds is not None and (why := default_mismatch(ds))}


def void_ratio_rows(rob: xr.Dataset) -> list[list[str]]:
    """Rows (sample, e per seed, mean, standard deviation with ddof 1) of the void ratios before shear of
    the three monotonic samples, four decimals."""
    e = rob["void_ratio_before_shear"]
    rows = []
    for t in MONOTONIC:
        v = e.sel(test_all=t)
        rows.append([t] + [f"{x:.4f}" for x in v.values] + [f"{float(v.mean()):.4f}", f"{float(v.std(ddof=1)):.4f}"])
    return rows


def claim_rows(rob: xr.Dataset, column: dict | None = None) -> list[list]:
    """Rows (claim, seeds reproduced, seeds decided, outcome symbol per seed) of :func:`outcomes.column`
    (today's criteria on the stored curves); a trailing ' *' marks a claim whose outcomes are the stored ones."""
    col = outcomes.column(rob) if column is None else column
    return [[cid, c["reproduced"], c["decided"], c["symbols"] + (" *" if c["source"] == "stored" else "")]
            for cid, c in col.items()]


def marked_claim_rows(rob: xr.Dataset, column: dict | None = None, scope: str = "quick") -> list[list]:
    """:func:`claim_rows` as HTML (``html_table(..., escape=False)``), each claim's name a verdict mark of the
    file's verdict (:func:`verdicts.ensemble`, scope ``scope``: ``quick`` for ``robustness.nc``)."""
    import html
    from . import verdicts
    col = outcomes.column(rob) if column is None else column
    rows = []
    for cid, *rest in claim_rows(rob, col):
        v = verdicts.ensemble(col[cid])
        rows.append([html.escape(cid) if v is None else verdicts.span(cid, scope, v, cid)]
                    + [html.escape(str(x)) for x in rest])
    return rows


def headline(rob: xr.Dataset) -> dict:
    """The chapter's summary: ``b_resp``, the response letters per seed of each monotonic test by today's
    classifier ('UC1 DDDDD, …'), and ``b_nl``, UC1-cyclic's N_L per seed ('15 / 12 / …', '–' where none)."""
    resp = outcomes.responses(rob)
    return {"b_resp": Plain(", ".join(f"{t} " + "".join(LETTER.get(x, "–") for x in v) for t, v in resp.items())),
            "b_nl": Plain(" / ".join("–" if x is None else str(x) for x in outcomes.n_l(rob)))}


def _claims_listing(counts: dict, n_seeds: int, keep) -> list[dict]:
    return [{"name": cid, "k": k, "n": n_seeds} for cid, k in counts.items() if keep(k)]


def spread(rob: xr.Dataset, column: dict | None = None) -> dict:
    """What the seeds' spread says, as the chapter quotes it.

    ``rob_nl`` N_L per seed (str, '–' where none); ``rob_all_hold`` how many claims the stored outcomes
    reproduce in every seed, of ``rob_n_claims``; ``e_std_max`` the largest standard deviation of e between
    the seeds over the three samples; ``n_swapped`` the seeds in which UC2 came out looser than UC3;
    ``uc1_qmax_lo``/``_hi`` the range of UC1's largest q over the seeds (kPa) and ``uc23_q_lo``/``_hi``
    that of UC2's and UC3's peaks; ``claims_every``/``_some``/``_never`` the claims reproduced (today's
    criteria, :func:`outcomes.column`) in every, some and no seed, each claim {"name", "k", "n"} (k of n
    seeds), for the chapter to list (:func:`liqdem.studies.tables.listing`)."""
    nl = rob["cyc_initial_liquefaction_cycle"].values
    o = rob["claim_outcome"].values
    ev = rob["void_ratio_before_shear"]
    qp1 = rob["q_peak"].sel(test_all="UC1").values / 1e3
    qp23 = rob["q_peak"].sel(test_all=["UC2", "UC3"]).values / 1e3
    col = outcomes.column(rob) if column is None else column
    counts = {cid: c["reproduced"] for cid, c in col.items() if c["decided"]}
    n = int(rob.sizes["seed"])
    return {"rob_nl": ", ".join("–" if not np.isfinite(x) else str(int(x)) for x in nl),
            "rob_all_hold": int((o == 2).all(axis=0).sum()), "rob_n_claims": int(o.shape[1]),
            "e_std_max": float(ev.sel(test_all=list(MONOTONIC)).std("seed", ddof=1).max()),
            "n_swapped": int((ev.sel(test_all="UC2") > ev.sel(test_all="UC3")).sum()),
            "uc1_qmax_lo": float(qp1.min()), "uc1_qmax_hi": float(qp1.max()),
            "uc23_q_lo": float(qp23.min()), "uc23_q_hi": float(qp23.max()),
            "claims_every": _claims_listing(counts, n, lambda k: k == n),
            "claims_some": _claims_listing(counts, n, lambda k: 0 < k < n),
            "claims_never": _claims_listing(counts, n, lambda k: k == 0)}


def mu_prep_gap(rob: xr.Dataset) -> float | None:
    """|μ_prep(UC3) − μ_prep(UC2)| of the file's runs (its ``config_mu_prep`` attribute); None if not recorded."""
    if "config_mu_prep" not in rob.attrs:
        return None
    mp = json.loads(rob.attrs["config_mu_prep"])
    return abs(mp["UC3"][0] - mp["UC2"][0])


def protocol_values(csr: xr.Dataset, planned_kpa) -> dict:
    """The protocol's and the paper's numbers the chapter 'Beyond the paper' quotes, by glue name:
    ``b_stop_p`` (kPa: a monotonic test stops as liquefied below this p′) and ``b_ru_stop``, ``b_da_stop``
    (the cyclic test's criteria of initial liquefaction, r_u and DA in %; the protocols' defaults, which
    the campaigns keep); ``b_q_borrowed``, the amplitudes of ``csr`` (the resistance curve's file) that its
    campaign's grid ``planned_kpa`` does not run (kPa: the robustness campaign's UC1-cyclic, "–" for none);
    ``b_paper_nl``, the paper's cycle of initial liquefaction, and ``b_paper_resp``, its responses
    ("UC1 D, UC2 Q, UC3 F")."""
    from ..claims.responses import PAPER_RESPONSE
    from ..paper import LIQUEFACTION_CYCLE
    from ..protocols.undrained import CyclicConfig, MonotonicConfig
    mono, cyc = MonotonicConfig(), CyclicConfig()
    borrowed = [q / 1e3 for q in csr["q_amp"].values if q / 1e3 not in {float(x) for x in planned_kpa}]
    return {"b_stop_p": Plain(f"{mono.p_liquefied / 1e3:g}"), "b_ru_stop": Plain(f"{cyc.ru_liquefied:g}"),
            "b_da_stop": Plain(f"{100 * cyc.da_liquefied:g} %"),
            "b_q_borrowed": Plain(", ".join(f"{q:g}" for q in borrowed) or "–"),
            "b_paper_nl": Plain(str(LIQUEFACTION_CYCLE)),
            "b_paper_resp": Plain(", ".join(f"{t} {LETTER[r]}" for t, r in PAPER_RESPONSE.items()))}
