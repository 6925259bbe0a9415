"""The figures of the micromechanics chapter, drawn from the history files of one build."""

from __future__ import annotations

from .. import claims
from ..protocols.history import snapshot
from .figures import COLORS, LABELS, cycle_coordinate, label, line
from .micromechanics import BINS, density, reversal_picks
from .sources import MONOTONIC, TESTS


def fn_against_p_over_z(hist: dict):
    """⟨f_n⟩ (mN) against p′/Z (kPa) of every record of every test with contacts."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for t in TESTS:
        ds = hist[t]
        z = ds["coordination_number"].values
        ok = z > 0
        ax.plot(ds["p"].values[ok] / z[ok] / 1e3, 1e3 * ds["fn_mean"].values[ok], ".", ms=3, color=COLORS[t],
                label=label(t, ds))
    ax.set(xlabel="p'/Z (kPa)", ylabel="mean normal force ⟨f_n⟩ (mN)")
    ax.legend()
    return fig


def force_distributions(hist: dict):
    """The density of f_n/⟨f_n⟩ at every snapshot of each monotonic test and at the reversals q = +q_amp
    of the cyclic test (:func:`.micromechanics.reversal_picks`), log scale."""
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(2, 2, figsize=(10, 8), sharex=True)
    centres = 0.5 * (BINS[1:] + BINS[:-1])
    for ax, t in zip(axs.flat, MONOTONIC):
        ds = hist[t]
        ns = ds.sizes["snapshot"]
        cmap = plt.get_cmap("plasma")
        for k in range(ns):
            s = snapshot(ds, k)
            g = 100 * float(ds["shear_strain"].values[s["record"]])
            ax.semilogy(centres, density(s["fn"]), color=cmap(k / max(ns, 1)), label=f"γ = {g:.1f} %")
        ax.set(title=LABELS[t], ylabel="probability density (–)")
        ax.legend(fontsize=9)
    cyc = hist["UC1-cyclic"]
    n_rev = claims.reversal_records(cyc, +1)[0].size
    ax = axs[1, 1]
    cmap = plt.get_cmap("viridis")
    for i, n, k in reversal_picks(cyc):
        ax.semilogy(centres, density(snapshot(cyc, k)["fn"]), color=cmap(i / max(n_rev - 1, 1)), label=f"N = {n}")
    ax.set(title="UC1-cyclic at q = +q_amp", ylabel="probability density (–)")
    ax.legend(fontsize=9)
    for ax in axs[1]:
        ax.set_xlabel("f_n / ⟨f_n⟩ (–)")
    return fig


def coordination(hist: dict):
    """Z_m and the sliding and rolling-limited fractions (%): the monotonic tests over the first 10 % of
    shear strain (left), the cyclic test through its cycles (right)."""
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(3, 2, figsize=(10, 10), sharex="col")
    cyc = hist["UC1-cyclic"]
    x = cycle_coordinate(cyc)
    rows = [("mechanical_coordination_number", 1.0, "Z_m (–)"), ("sliding_fraction", 100.0, "sliding contacts (%)"),
            ("rolling_yield_fraction", 100.0, "at rolling limit (%)")]
    for (var, f, lab), (a, b) in zip(rows, axs):
        for t in MONOTONIC:
            ds = hist[t]
            a.plot(100 * ds["shear_strain"].values, f * ds[var].values, label=label(t, ds), **line(t))
        b.plot(x, f * cyc[var].values, lw=1, label="UC1-cyclic", **line("UC1-cyclic"))
        a.set_ylabel(lab)
        b.set_ylabel(lab)
        a.set_xlim(0, 10)
    axs[0, 0].legend(fontsize=9)
    axs[0, 1].legend(fontsize=9)
    axs[-1, 0].set_xlabel("shear strain γ (%)")
    axs[-1, 1].set_xlabel("number of cycles N")
    return fig
