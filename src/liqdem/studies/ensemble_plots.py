"""Figures of the seed ensembles: the monotonic curves of a compact ensemble file (``robustness.nc``
layout: ``rob_q``, ``rob_p`` on the shear-strain grid ``gamma``)."""

from __future__ import annotations

import numpy as np

from .ensemble import sample_void_ratios
from .figures import COLORS, FIGSIZE_PAIR, LINESTYLES
from .sources import MONOTONIC


def _seeds(ds):
    return [int(x) for x in ds["seed"].values]


def _curve(ds, test: str, seed: int):
    """(q, p′) of one case in kPa on the file's grid."""
    return ds["rob_q"].sel(test=test, seed=seed).values / 1e3, ds["rob_p"].sel(test=test, seed=seed).values / 1e3


def paper_size_curves(paper, half=None):
    """(a) q against γ and (b) the stress paths of every seed of the paper-size ensemble ``paper``, UC3 at
    half the rate (``half``) dashed grey; panel (b) zoomed to p′ ≤ 1.5 p′0 and 1.5 times the largest q of
    UC2 and UC3 up to γ = 10 %.  None without the ensemble."""
    import matplotlib.pyplot as plt
    if paper is None:
        return None
    e_s = sample_void_ratios(paper)
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    g = 100 * paper["gamma"].values
    q_early = 0.0
    for t in MONOTONIC:
        for k, s in enumerate(_seeds(paper)):
            q, p = _curve(paper, t, s)
            if not np.isfinite(q).any():
                continue
            lab = f"{t} (e = {np.mean(e_s[t][1]):.3f}, {len(e_s[t][0])} seeds)" if k == 0 and t in e_s else None
            if t != "UC1":
                q_early = max(q_early, float(np.nanmax(np.where(g <= 10.0, q, np.nan))))
            a.plot(g, q, color=COLORS[t], ls=LINESTYLES[t], lw=1.2, label=lab)
            b.plot(p, q, color=COLORS[t], ls=LINESTYLES[t], lw=1.2)
    if half is not None:
        for k, s in enumerate(_seeds(half)):
            q, p = _curve(half, "UC3", s)
            if np.isfinite(q).any():
                a.plot(g, q, color="0.3", lw=0.8, ls=(0, (4, 2)), label="UC3 at half the rate" if k == 0 else None)
                b.plot(p, q, color="0.3", lw=0.8, ls=(0, (4, 2)))
    a.set_xlabel("shear strain γ (%)")
    a.set_ylabel("deviator stress q (kPa)")
    b.set_xlabel("mean effective stress p′ (kPa)")
    b.set_ylabel("q (kPa)")
    a.set_title("(a) stress–strain, 13 528 particles")
    p0 = float(paper["rob_p"].sel(test="UC3").values[:, 0].mean()) / 1e3
    b.set_title(f"(b) stress paths, p′ ≤ {1.5 * p0:.0f} kPa")
    b.set_xlim(0, 1.5 * p0)
    b.set_ylim(0, 1.5 * q_early)
    a.legend(fontsize=8)
    return fig


def calibration(rec, boundary: str, lever_arm: str):
    """The calibration of μ_prep of one model-form row (``rec``, an entry of
    :data:`liqdem.presets.CALIBRATIONS`, or None): the seed mean ± sd of the global e at 100 kPa at each
    μ_prep evaluated, with the paper's three void ratios dotted, each line labelled with its sample."""
    import matplotlib.pyplot as plt
    from ..presets import TARGET_VOID_RATIO
    from .figures import FIGSIZE, PAPER_STYLE
    from .tables import seed_span
    fig, ax = plt.subplots(figsize=FIGSIZE)
    if rec is not None:
        ev = sorted(rec["evaluations"], key=lambda p: p["mu_prep"])
        mu, e, sd = (np.array([p[k] for p in ev]) for k in ("mu_prep", "e", "e_std"))
        ax.errorbar(mu, e, yerr=sd, fmt="o-", color=COLORS["UC1"], capsize=3,
                    label=f"seed mean ± sd (seeds {seed_span(rec['row']['seeds'])}, {rec['row']['scale']})")
        for s in MONOTONIC:
            e_s = TARGET_VOID_RATIO[s]
            ax.axhline(e_s, **PAPER_STYLE)
            ax.annotate(f"{s}: the paper's e = {e_s:.3f}", (0.99, e_s), xycoords=("axes fraction", "data"), ha="right",
                        xytext=(0, 2), textcoords="offset points", va="bottom", fontsize=9, color="0.25")
    ax.set(xlabel="μ_prep, friction of the compression to 20 kPa (–)", ylabel="void ratio e at 100 kPa (–)",
           title=f"{boundary}, {lever_arm}: global e against μ_prep")
    ax.legend(loc="upper left")
    return fig
