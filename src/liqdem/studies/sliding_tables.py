"""Contact tables of the sliding-fraction check (:mod:`liqdem.studies.sliding_check`): |F_s|/(μF_n), the
fractions at the Coulomb cap by the criterion's tolerance, their histogram, and one record's summary, for
liqdem's contacts and YADE's alike (forces N, strains 1)."""

from __future__ import annotations

import math

import numpy as np

TOLERANCES = (0.0, 1e-9, 1e-6, 1e-3, 1e-2, 0.05)
"""Tolerances ε of the cap criterion |F_s| ≥ (1 − ε)·μF_n (1)."""

HIST_EDGES = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999, 1.0 - 1e-9, math.inf)
"""Bin edges of the histogram of |F_s|/(μF_n) (1); the last bin holds the contacts at the cap to 1e-9."""


def cap_ratio(fn, fs, mu) -> np.ndarray:
    """|F_s|/(μF_n) (1) of the contacts with F_n > 0: ``fn`` (C,) N, ``fs`` (C,) |F_s| or (C, 3) F_s (N),
    ``mu`` the friction coefficient (scalar or (C,))."""
    fn = np.asarray(fn, dtype=float)
    fs = np.asarray(fs, dtype=float)
    if fs.ndim == 2:
        fs = np.linalg.norm(fs, axis=1)
    mu = np.broadcast_to(np.asarray(mu, dtype=float), fn.shape)
    k = fn > 0.0
    return fs[k] / (mu[k] * fn[k])


def cap_fractions(ratio, tolerances=TOLERANCES) -> dict[str, float]:
    """Fraction (1) of the contacts with |F_s| ≥ (1 − ε)·μF_n for each ε of ``tolerances``, keyed by
    ``repr(ε)``; ``ratio`` from :func:`cap_ratio` (NaN when there is no contact)."""
    r = np.asarray(ratio, dtype=float)
    return {repr(float(t)): (float(np.mean(r >= 1.0 - t)) if r.size else math.nan) for t in tolerances}


def ratio_histogram(ratio, edges=HIST_EDGES) -> list[float]:
    """Fractions (1) of the contacts in the bins [edges_k, edges_k+1) of |F_s|/(μF_n)."""
    r = np.asarray(ratio, dtype=float)
    counts, _ = np.histogram(r, bins=np.asarray(edges))
    counts[-1] += int(np.sum(r == math.inf))
    return [float(c) / r.size if r.size else math.nan for c in counts]


def strong_weak(ratio, fn, tolerance: float = 1e-9) -> tuple[float, float]:
    """Fractions (1) at the cap (|F_s| ≥ (1 − ``tolerance``)·μF_n) among the strong contacts (F_n above the
    mean) and among the weak ones; ``ratio`` from :func:`cap_ratio` of the same contacts, ``fn`` their F_n > 0 (N)."""
    r, f = np.asarray(ratio, dtype=float), np.asarray(fn, dtype=float)
    strong = f > f.mean() if f.size else f.astype(bool)
    at = r >= 1.0 - tolerance
    return (float(np.mean(at[strong])) if strong.any() else math.nan,
            float(np.mean(at[~strong])) if (~strong).any() else math.nan)


def summary(ratio, fn=None, **extra) -> dict:
    """One record: n_contacts, the fractions by tolerance, mean and median ratio, the histogram, ``extra``, and
    with ``fn`` (F_n > 0 of the same contacts, N) the strong and weak contacts' fractions (:func:`strong_weak`)."""
    r = np.asarray(ratio, dtype=float)
    if fn is not None:
        extra["strong_fraction"], extra["weak_fraction"] = strong_weak(r, np.asarray(fn, dtype=float))
    return dict(extra, n_contacts=int(r.size), fractions=cap_fractions(r), mean_ratio=float(np.mean(r)) if r.size else math.nan,
                median_ratio=float(np.median(r)) if r.size else math.nan, max_ratio=float(np.max(r)) if r.size else math.nan,
                histogram=ratio_histogram(r))


def shear_strain(edges, edges0) -> float:
    """γ = ε_a − ε_r (1) from the cell edges (3,) and those at the start of shear, log strains, z axial."""
    e = np.log(np.asarray(edges0, dtype=float) / np.asarray(edges, dtype=float))
    return float(e[2] - 0.5 * (e[0] + e[1]))


def yade_records(d: dict) -> list[dict]:
    """One :func:`summary` per record of a ``bench/sliding_yade.py`` output (``sliding_peer.read_npz``),
    with γ, p', q, YADE's own isSliding fraction (its trial force above the cap, as the liqdem kernel flag) and
    the fraction with |M| ≥ (1 − 1e-3)·maxBendPl·F_n (the rolling limit, as liqdem's measurement)."""
    cells, off = d["cell"], d["offset"]
    out = []
    for k, steps in enumerate(d["rec_steps"]):
        s = slice(int(off[k]), int(off[k + 1]))
        out.append(summary(cap_ratio(d["fn"][s], d["fs"][s], d["mu"][s]), fn=d["fn"][s], shear_steps=int(steps),
                           shear_strain=shear_strain(cells[k], cells[0]), p=float(d["p"][k]), q=float(d["q"][k]),
                           kernel_flag_fraction=float(np.mean(d["yade_sliding"][s])) if s.stop > s.start else math.nan,
                           yade_ratio_sliding=float(d["ratio_sliding_law"][k]),
                           rolling_limit_fraction=float(np.mean(d["rolling_ratio"][s] >= 1.0 - 1e-3))
                           if "rolling_ratio" in d and s.stop > s.start else math.nan))
    return out
