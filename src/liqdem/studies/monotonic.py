"""The undrained monotonic tests UC1–UC3 as the chapter's tables and numbers: the characteristic states
of one build, the responses of the seed ensembles, and the paper-size ensemble with its rate check.

Inputs: the history files of one build (``{test: Dataset}``), the compact ensemble files
``robustness.nc`` (quick scale) and ``paper_size_default.nc`` (the paper's size), and
``paper_size_default_rate.nc`` (UC3 at half the inertial number).  Stresses in the rows are in kPa,
strains in %.
"""

from __future__ import annotations

import numpy as np

from .. import claims
from ..claims.responses import LETTER, PAPER_RESPONSE, classify
from . import rate_check
from .outcomes import responses
from .sources import MONOTONIC
from .tables import Plain, seed_span

STATES_HEADER = ["test", "e before shear", "γ peak (%)", "q peak (kPa)", "γ quasi-steady (%)", "q quasi-steady (kPa)",
                 "smallest p' (kPa)", "final γ (%)", "ended by"]
PAPER_HEADER = ["test", "seed", "e (global)", "e (interior)", "response", "the paper's", "smallest p′ (kPa)",
                "q at the end (kPa)"]
RATE_HEADER = ["seed", "e", "response, I = 1e-3", "smallest p′ (kPa)", "response, I = 5e-4", "smallest p′ (kPa)"]


def headline(hist: dict, ens: dict) -> dict:
    """The summary box's numbers: ``u_scale``; ``u_build``, each test's response letter and e of this
    build ("UC1 D (e = 0.786), …") and ``u_match_build``, how many of the ``u_n_tests`` (3) are the paper's;
    and ``ensembles``, per ensemble ``name`` of ``ens`` ({"quick": Dataset or None, "paper": …}) a (case,
    values) for the chapter to word: ``"not-run"`` without the file, else ``"run"``, with ``letters`` (per
    test, the letters per seed: "UC1 DDD, …") and ``n`` (seeds); in both ``match`` and ``decided`` (how many
    of the decided (test, seed) cases respond as the paper's)."""
    build = {t: classify(hist[t]) for t in MONOTONIC}
    out = {"u_scale": Plain(hist["UC1"].attrs["scale"]),
           "u_build": Plain(", ".join(f"{t} {LETTER[r]} (e = {float(hist[t].attrs['void_ratio_before_shear']):.3f})"
                                      for t, r in build.items())),
           "u_match_build": sum(build[t] == PAPER_RESPONSE[t] for t in build), "u_n_tests": len(build)}
    per = {}
    for name, ds in ens.items():
        resp = responses(ds)
        ok = [x == PAPER_RESPONSE[t] for t, v in resp.items() for x in v if x is not None]
        counts = {"match": sum(ok), "decided": len(ok)}
        per[name] = ("run", {"letters": ", ".join(f"{t} {''.join(LETTER.get(x, '–') for x in v)}" for t, v in resp.items()),
                             "n": len(next(iter(resp.values()))), **counts}) if resp else ("not-run", counts)
    return {"values": out, "ensembles": per}


RESPONSE_CLAIMS = ("UC1-no-liquefaction", "UC2-quasi-steady-state", "UC3-static-liquefaction")
"""The claims on the three responses, in the box's order."""


def verdict_marks(results, ens: dict, words: dict) -> dict:
    """The box's verdicts on :data:`RESPONSE_CLAIMS` as verdict marks, by the scorecard's rule
    (:func:`status_tables.claim_verdicts` of ``results``, this build's claim results, and ``ens``):
    ``u_claims_build`` and ``u_claims_<name>`` per ensemble, worded with the chapter's ``words``
    (:func:`status_tables.claim_marks`)."""
    from .status_tables import claim_marks, claim_verdicts
    got = claim_verdicts(results, ens)
    return {f"u_claims_{scope}": claim_marks(got, RESPONSE_CLAIMS, scope, words) for scope in ("build", *ens)}


def states(hist: dict) -> tuple[list[list[str]], dict]:
    """The characteristic states of each monotonic test: a row per test (:data:`STATES_HEADER`; the q peak
    is the largest q before the smallest p′, as the claims report it) and by glue name ``<t>_e0``,
    ``<t>_qmax``, ``<t>_pmin`` and ``<t>_pend`` (kPa)."""
    rows, values = [], {}
    for t in MONOTONIC:
        ds = hist[t]
        st = claims.states(ds)
        g, p, q = ds["shear_strain"].values, ds["p"].values, ds["q"].values
        pk, qss = st.peak, st.quasi_steady
        e0 = float(ds.attrs["void_ratio_before_shear"])
        q_pk = claims.liquefied(ds)["q_peak"]
        rows.append([t, f"{e0:.3f}", f"{100 * g[pk]:.2f}" if pk >= 0 else "–", f"{q_pk / 1e3:.1f}" if pk >= 0 else "–",
                     f"{100 * g[qss]:.2f}" if qss >= 0 else "–", f"{q[qss] / 1e3:.1f}" if qss >= 0 else "–",
                     f"{p.min() / 1e3:.1f}", f"{100 * g[-1]:.1f}", ds.attrs["end_reason"]])
        values.update({f"{t}_e0": e0, f"{t}_qmax": float(q.max() / 1e3), f"{t}_pmin": float(p.min() / 1e3),
                       f"{t}_pend": float(p[-1] / 1e3)})
    return rows, values


def claim_counts(results) -> dict:
    """``n_mono_ok`` (claims reproduced in full) and ``n_mono`` (claims) of a list of claim results."""
    return {"n_mono_ok": int(sum(r.outcome == "reproduced" for r in results)), "n_mono": len(results)}


def paper_size_rows(paper) -> list[list[str]] | None:
    """A row per (test, seed) decided in the paper-size ensemble (:data:`PAPER_HEADER`): its global and
    interior e, its response and the paper's, the smallest p′ and the last q (kPa); None without it."""
    if paper is None:
        return None
    resp = {t: dict(zip((int(s) for s in paper["seed"].values), v)) for t, v in responses(paper).items()}
    rows = []
    for t in MONOTONIC:
        for s, r in resp[t].items():
            if r is None:
                continue
            q, p = paper["rob_q"].sel(test=t, seed=s).values, paper["rob_p"].sel(test=t, seed=s).values
            ok = np.isfinite(q) & np.isfinite(p)
            ei = float(paper["void_ratio_interior_before_shear"].sel(test_all=t, seed=s)) \
                if "void_ratio_interior_before_shear" in paper else np.nan
            rows.append([t, s, f"{float(paper['void_ratio_before_shear'].sel(test_all=t, seed=s)):.4f}",
                         f"{ei:.4f}" if np.isfinite(ei) else "–", LETTER[r], LETTER[PAPER_RESPONSE[t]],
                         f"{p[ok].min() / 1e3:.1f}", f"{q[ok][-1] / 1e3:.0f}"])
    return rows


def rate(paper, half) -> dict:
    """UC3 at the paper's size sheared at I = 1e-3 and 5e-4 (:func:`.rate_check.monotonic_pairs`):
    ``rows`` (:data:`RATE_HEADER`, None without both files), ``case`` ("none" not run, "rate-free" or
    "rate-dependent"), and by glue name ``ps_seeds`` (where ``paper`` is there) and, where run, ``ps_same`` and ``ps_count`` (seeds
    with the same response / that flow at half the rate), ``ps_n`` (seeds), ``ps_shift`` and ``ps_tol``
    (the shift of the fraction that flows and its tolerance) and ``ps_dp`` (mean change of the smallest
    p′, kPa, signed)."""
    values = {} if paper is None else {"ps_seeds": Plain(seed_span(paper["seed"].values))}
    pairs = rate_check.monotonic_pairs(paper, half)
    shift = rate_check.monotonic_shift(pairs)
    if shift is None:
        return {"rows": None, "case": "none", "values": values}
    rows = [[r["seed"], f"{r['e']:.4f}" + ("" if r["same_sample"] else " (another sample)"),
             LETTER[r["full"]["response"]], f"{r['full']['p_min'] / 1e3:.1f}", LETTER[r["half"]["response"]],
             f"{r['half']['p_min'] / 1e3:.1f}"] for r in pairs]
    dp = np.mean([r["half"]["p_min"] - r["full"]["p_min"] for r in pairs]) / 1e3
    values.update(ps_same=shift["same"], ps_n=shift["n"], ps_count=shift["count"],
                  ps_shift=float(shift["shift"]), ps_tol=float(shift["tolerance"]), ps_dp=float(dp))
    return {"rows": rows, "case": "rate-free" if shift["within"] else "rate-dependent", "values": values}


def early_limits(hist: dict, var: str = "q", gamma: float = 0.10) -> float:
    """The largest ``var`` of the three tests up to shear strain ``gamma`` (the variable's units)."""
    return max(float(hist[t][var].where(hist[t]["shear_strain"] < gamma).max()) for t in MONOTONIC)


def ensemble_values(h: dict) -> dict:
    """The ensembles of :func:`headline` flattened for the chapter's words: per ensemble ``name``,
    ``<name>_case`` ("run" / "not-run"), ``<name>_decided_any`` and its values as ``<name>_letters``,
    ``<name>_n``, ``<name>_match``, ``<name>_decided``."""
    out = {}
    for name, (case, v) in h["ensembles"].items():
        out.update({f"{name}_{k}": x for k, x in v.items()})
        out.update({f"{name}_case": case, f"{name}_decided_any": v["decided"] > 0})
    return out
