"""Claim outcomes per seed, decided at build time by today's criteria from a compact ensemble file.

A compact ensemble file (``robustness.nc``, or a paper-scale ensemble of the same layout, written by
:func:`liqdem.studies.ensemble.robustness`) keeps the curves of each seed: q, p', ⟨f_n⟩ and COV(f_n)
of the monotonic tests on a shear-strain grid, and a thinned series plus the per-cycle table of the
cyclic test.  :func:`histories` rebuilds from them the history Datasets the claims read, and
:func:`outcomes` decides every claim on them; a claim that needs what the file does not keep (the
servo's target at the reversals, the samples' radii) is left undecided (None), and the file's stored
outcome, made with the criteria of its commit, stands beside it.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .. import claims
from ..protocols.undrained import CyclicConfig

MONOTONIC = ("UC1", "UC2", "UC3")
OUTCOME_CODE = {"reproduced": 2, "partly": 1, "not reproduced": 0}


def _monotonic(ds, test: str, seed) -> xr.Dataset | None:
    r = ds.sel(test=test, seed=seed)
    g = ds["gamma"].values
    ok = np.isfinite(r["rob_q"].values) & np.isfinite(r["rob_p"].values)
    if ok.sum() < 3:
        return None
    g = g[ok]
    p = r["rob_p"].values[ok]
    data = {"shear_strain": ("record", g), "axial_strain": ("record", g / 1.5), "q": ("record", r["rob_q"].values[ok]),
            "p": ("record", p), "fn_mean": ("record", r["rob_fn_mean"].values[ok]),
            "fn_cov": ("record", r["rob_fn_cov"].values[ok])}
    e0 = float(ds["void_ratio_before_shear"].sel(test_all=test, seed=seed))
    p0 = float(p[0])
    end = "liquefied" if p[-1] < 0.011 * p0 else "axial_strain_max"
    return xr.Dataset(data, attrs={"protocol": "monotonic", "test_id": test, "p0": p0, "void_ratio_before_shear": e0,
                                   "end_reason": end})


def _cyclic(ds, seed, max_cycles: int) -> xr.Dataset | None:
    r = ds.sel(seed=seed)
    t = r["cyc_time"].values
    ok = np.isfinite(t)
    if ok.sum() < 3:
        return None
    rec = {v: ("record", r[f"cyc_{v}"].values[ok]) for v in ("time", "q", "p", "fn_mean", "fn_cov")}
    rec["cycle"] = ("record", r["cyc_cycle"].values[ok].astype(int))
    da = r["cyc_double_amplitude_strain"].values
    n = int(np.isfinite(da).sum())
    nl = float(r["cyc_initial_liquefaction_cycle"])
    data = {**rec, "cycle_number": ("cycle_index", np.arange(1, n + 1)), "double_amplitude_strain": ("cycle_index", da[:n])}
    e0 = float(ds["void_ratio_before_shear"].sel(test_all="UC1-cyclic", seed=seed))
    return xr.Dataset(data, attrs={"protocol": "cyclic", "test_id": "UC1-cyclic", "void_ratio_before_shear": e0,
                                   "initial_liquefaction_cycle": int(nl) if np.isfinite(nl) else -1,
                                   "config": json.dumps({"cyclic": {"max_cycles": max_cycles}})})


def histories(ds: xr.Dataset, seed, max_cycles: int | None = None) -> dict[str, xr.Dataset]:
    """The history Datasets of one seed rebuilt from the curves of a compact ensemble file (the tests it
    has); ``max_cycles`` of the cyclic test defaults to :class:`~liqdem.protocols.undrained.CyclicConfig`'s."""
    out = {t: h for t in MONOTONIC if (h := _monotonic(ds, t, seed)) is not None}
    cyc = _cyclic(ds, seed, max_cycles or CyclicConfig().max_cycles)
    if cyc is not None:
        out["UC1-cyclic"] = cyc
    return out


def outcomes(ds: xr.Dataset, max_cycles: int | None = None) -> dict[str, list]:
    """{claim id: [outcome per seed, or None where the file does not keep what the claim reads]}, in
    registry order, for every seed of the file."""
    seeds = [int(s) for s in ds["seed"].values]
    out: dict[str, list] = {c.claim_id: [] for c in claims.REGISTRY}
    for s in seeds:
        hist = histories(ds, s, max_cycles)
        for c in claims.REGISTRY:
            try:
                out[c.claim_id].append(c.decide(hist, None).outcome if all(t in hist for t in c.tests) else None)
            except (KeyError, ValueError, IndexError, TypeError):
                out[c.claim_id].append(None)
    return out


def stored(ds: xr.Dataset) -> dict[str, list]:
    """{claim id: [the outcome the file stores per seed, None where it stores none]} (criteria of its commit)."""
    names = {v: k for k, v in OUTCOME_CODE.items()}
    out = {}
    for k, cid in enumerate(ds["claim"].values):
        out[str(cid)] = [names.get(int(x)) for x in ds["claim_outcome"].values[:, k]]
    return out


def counts(values: list) -> tuple[int, int]:
    """(reproduced, decided) over the seeds."""
    got = [v for v in values if v is not None]
    return sum(v == "reproduced" for v in got), len(got)


SYMBOL = {"reproduced": "✔", "partly": "≈", "not reproduced": "✘", None: "–"}


def column(ds: xr.Dataset | None) -> dict[str, dict]:
    """{claim id: {"symbols", "reproduced", "decided", "source"}} of one ensemble file: today's outcome per
    seed where the curves allow it, else the stored one (``source`` "stored"); empty without a file."""
    if ds is None:
        return {}
    now, old = outcomes(ds), stored(ds)
    out = {}
    for cid, vals in now.items():
        src = "recomputed"
        if all(v is None for v in vals) and cid in old:
            vals, src = old[cid], "stored"
        yes, n = counts(vals)
        out[cid] = {"symbols": " ".join(SYMBOL[v] for v in vals), "reproduced": yes, "decided": n, "source": src}
    return out


def headline(results, quick: xr.Dataset | None, paper: xr.Dataset | None) -> list[list[str]]:
    """Rows (claim, this build, quick-scale seeds, paper-size seeds) of the status table: this build's
    outcome and, per ensemble, the seeds in which the claim holds ('k of n', the per-seed symbols; a
    trailing * where the outcomes are the file's stored ones)."""
    q, p = column(quick), column(paper)

    def cell(col, cid):
        c = col.get(cid)
        if c is None or c["decided"] == 0:
            return "–"
        return f"{c['reproduced']} of {c['decided']}  ({c['symbols']})" + (" *" if c["source"] == "stored" else "")
    return [[r.claim_id, SYMBOL[r.outcome], cell(q, r.claim_id), cell(p, r.claim_id)] for r in results]


def responses(ds: xr.Dataset | None) -> dict[str, list]:
    """{test: [response name per seed, None where not run]} of the monotonic tests of an ensemble file,
    by today's classifier on its stored curves; empty without a file."""
    from ..claims.responses import classify
    if ds is None:
        return {}
    out: dict[str, list] = {t: [] for t in MONOTONIC}
    for s in (int(x) for x in ds["seed"].values):
        for t in MONOTONIC:
            h = _monotonic(ds, t, s)
            out[t].append(None if h is None else classify(h))
    return out


def n_l(ds: xr.Dataset | None) -> list:
    """N_L per seed of an ensemble file (None where the seed did not liquefy or was not run)."""
    if ds is None:
        return []
    v = ds["cyc_initial_liquefaction_cycle"].values
    return [int(x) if np.isfinite(x) and x > 0 else None for x in v]


def n_l_span(ds: xr.Dataset | None) -> str:
    """The range of N_L over the seeds that liquefied ('12–15'), '–' where none did."""
    got = [x for x in n_l(ds) if x is not None]
    return "–" if not got else f"{min(got)}–{max(got)}"
