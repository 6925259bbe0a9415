"""The figures of the chapter 'Beyond the paper': the paper's Figs 3, 4 and 7 over the seeds of the
robustness campaign, the liquefaction resistance curve and the size check, from the compact files
``robustness.nc``, ``csr.nc`` and ``size.nc``.

Each ``*_figure`` function draws one figure and returns it; what it draws comes from a function that
returns the arrays (:func:`band_stats`, :func:`resistance_curve.liquefied_median`).  Strains are drawn in %,
stresses in kPa, forces in mN.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import claims
from . import outcomes
from .figures import COLORS, FIGSIZE, FIGSIZE_PAIR, LABELS, LINESTYLES, MONOTONIC
from .resistance_curve import liquefied_median

SCALE_COLORS = {"ci": "C2", "quick": "C0", "paper": "k"}


def band_stats(Y) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(ok, min, max, mean) over the seeds (axis 0) of ``Y`` (seed, x); ``ok`` (x,) marks the x where every
    seed has a finite value, and the three curves are given at those x only."""
    Y = np.asarray(Y, float)
    ok = np.all(np.isfinite(Y), axis=0)
    return ok, np.min(Y[:, ok], axis=0), np.max(Y[:, ok], axis=0), np.mean(Y[:, ok], axis=0)


def band(ax, x, Y, color, label, lw=1.8, ls="-") -> np.ndarray:
    """Draw the seed mean of ``Y`` (seed, x) as a line and the range between the seeds shaded, where every
    seed has data; returns that mask (:func:`band_stats`)."""
    ok, lo, hi, mean = band_stats(Y)
    ax.fill_between(x[ok], lo, hi, color=color, alpha=0.25, lw=0)
    ax.plot(x[ok], mean, color=color, lw=lw, ls=ls, label=label)
    return ok


def _curves(rob, var, t, scale=1.0):
    return scale * rob[var].sel(test=t).values


def stress_figure(rob: xr.Dataset):
    """Fig. 3 over the seeds: (a) q against γ, mean and range (dotted: the mean where some seeds have
    stopped), (b) the stress paths, one line per seed."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    g, n = 100 * rob["gamma"].values, rob.sizes["seed"]
    for t in MONOTONIC:
        q, p = _curves(rob, "rob_q", t, 1e-3), _curves(rob, "rob_p", t, 1e-3)
        ok = band(a, g, q, COLORS[t], LABELS[t], ls=LINESTYLES[t])
        some = ~ok & np.any(np.isfinite(q), axis=0)
        a.plot(g[some], np.nanmean(q[:, some], axis=0), ":", color=COLORS[t], lw=1.2)
        for k in range(n):
            b.plot(p[k], q[k], color=COLORS[t], ls=LINESTYLES[t], lw=0.9, alpha=0.8, label=LABELS[t] if k == 0 else None)
    a.set(xlabel="shear strain γ (%)", ylabel="deviator stress q (kPa)",
          title=f"(a) stress–strain: mean and range of {n} seeds")
    b.set(xlabel="mean effective stress p' (kPa)", ylabel="deviator stress q (kPa)",
          title="(b) stress paths, one line per seed")
    a.set_xlim(0, 30)
    a.set_ylim(bottom=0)
    b.set_xlim(left=0)
    b.set_ylim(bottom=0)
    a.legend(loc="upper left")
    return fig


def force_figure(rob: xr.Dataset):
    """Fig. 4 over the seeds: (a) the mean and (b) the COV of the contact normal forces against γ, mean
    and range of the seeds."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    g = 100 * rob["gamma"].values
    for t in MONOTONIC:
        band(a, g, _curves(rob, "rob_fn_mean", t, 1e3), COLORS[t], LABELS[t], ls=LINESTYLES[t])
        band(b, g, _curves(rob, "rob_fn_cov", t), COLORS[t], LABELS[t], ls=LINESTYLES[t])
    a.set(xlabel="shear strain γ (%)", ylabel="mean normal force ⟨f_n⟩ (mN)", title="(a) mean")
    b.set(xlabel="shear strain γ (%)", ylabel="COV of f_n (–)", title="(b) coefficient of variation")
    for ax in (a, b):
        ax.set_xlim(0, 30)
    a.legend(loc="best")
    return fig


def cycle_points(rob: xr.Dataset, seed) -> tuple[np.ndarray, np.ndarray]:
    """(COV, mean in mN) of the contact normal forces of UC1-cyclic of one seed, one point per cycle (its
    means over the cycle, :func:`liqdem.claims.cycle_means`), from the records with contacts."""
    cyc = outcomes.histories(rob, seed)["UC1-cyclic"]
    cyc = cyc.isel(record=np.flatnonzero(cyc["fn_mean"].values > 0))
    _, m = claims.cycle_means(cyc, "fn_mean")
    _, c = claims.cycle_means(cyc, "fn_cov")
    return np.asarray(c), 1e3 * np.asarray(m)


def mean_cov_figure(rob: xr.Dataset):
    """Fig. 7 for every seed: the mean against the COV of the normal forces, one line per seed of each
    monotonic test and UC1-cyclic's points per cycle."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=FIGSIZE)
    seeds = rob["seed"].values
    for t in MONOTONIC:
        for k in range(len(seeds)):
            ax.plot(_curves(rob, "rob_fn_cov", t)[k], _curves(rob, "rob_fn_mean", t, 1e3)[k], color=COLORS[t],
                    ls=LINESTYLES[t], lw=1.2, alpha=0.8, label=LABELS[t] if k == 0 else None)
    for seed in seeds:
        c, m = cycle_points(rob, seed)
        ax.plot(c, m, color=COLORS["UC1-cyclic"], marker="o", ms=3, lw=0.6, alpha=0.7,
                label=LABELS["UC1-cyclic"] + " (per cycle)" if seed == seeds[0] else None)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set(xlabel="COV of f_n (–)", ylabel="mean normal force ⟨f_n⟩ (mN)",
           title=f"mean vs COV, {len(seeds)} seeds per test")
    ax.legend(loc="best", fontsize=9)
    return fig


def resistance_figure(csr: xr.Dataset, note: str = ""):
    """CSR against N_L per seed (open ▷: not liquefied when stopped, at the cycles run), the median of the
    liquefied seeds and the paper's point (N = 9 at CSR 0.3); ``note``, the chapter's words, is a second line
    of the title (a file made with another configuration than the default)."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=FIGSIZE)
    n, run, x = csr["n_liq"].values, csr["cycles_run"].values, csr["csr"].values
    for b, s in enumerate(csr["seed"].values):
        ok = np.isfinite(n[:, b])
        colour = list(COLORS.values())[b % len(COLORS)]
        ax.plot(n[ok, b], x[ok], "os^D"[b % 4], color=colour, ms=7, ls="none", label=f"seed {s}")
        cen = ~ok & np.isfinite(run[:, b])
        ax.plot(run[cen, b], x[cen], ">", color=colour, ms=8, mfc="none")
    med = liquefied_median(csr)
    ok = np.isfinite(med)
    ax.plot(med[ok], x[ok], "-", color="k", lw=1.5, label="median of the liquefied seeds")
    ax.set_xscale("log")
    ax.set(xlabel="cycles to initial liquefaction N_L", ylabel="CSR = q_amp / (2 p'₀)",
           title="UC1-cyclic: liquefaction resistance (open ▷: not liquefied when stopped)"
                 + (f"\n{note}" if note else ""))
    ax.plot([9], [0.3], "*", color="k", ms=14, mfc="none", label="the paper (N = 9 at CSR 0.3)")
    ax.legend(loc="best", fontsize=9)
    return fig


def size_figure(size: xr.Dataset):
    """Per monotonic test of the size check: q and the COV of the normal forces against γ at each scale,
    mean and range of the seeds (a single line where one seed ran)."""
    import matplotlib.pyplot as plt
    sg = 100 * size["gamma"].values
    tests = list(size["size_test"].values)
    fig, axs = plt.subplots(len(tests), 2, figsize=(9.5, 3.6 * len(tests)), squeeze=False)
    for r, t in enumerate(tests):
        for sc in size["scale"].values:
            label = f"{sc} ({int(size['n_particles'].sel(scale=sc))} particles)"
            q = size["size_q"].sel(size_test=t, scale=sc).values / 1e3
            c = size["size_fn_cov"].sel(size_test=t, scale=sc).values
            have = np.isfinite(q).any(axis=1)
            if have.sum() > 1:
                band(axs[r, 0], sg, q[have], SCALE_COLORS[sc], label)
                band(axs[r, 1], sg, c[have], SCALE_COLORS[sc], label)
            elif have.any():
                axs[r, 0].plot(sg, q[have][0], color=SCALE_COLORS[sc], lw=1.8, label=label + ", 1 seed")
                axs[r, 1].plot(sg, c[have][0], color=SCALE_COLORS[sc], lw=1.8, label=label + ", 1 seed")
        axs[r, 0].set(ylabel="q (kPa)", title=f"{t}: deviator stress")
        axs[r, 1].set(ylabel="COV of f_n (–)", title=f"{t}: COV of normal forces")
        for ax in axs[r]:
            ax.set_xlim(0, 30)
            ax.set_xlabel("shear strain γ (%)")
    axs[0, 0].legend(fontsize=9)
    return fig
