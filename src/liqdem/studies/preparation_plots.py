"""The figures of the preparation chapter, each drawn from the data of :mod:`.void_ratios` and
:mod:`.paper_preparation` or from the sample and history files; each returns its matplotlib figure."""

from __future__ import annotations

import numpy as np

from .. import presets
from ..protocols.history import snapshot
from .figures import COLORS, FIGSIZE_PAIR, LABELS, PAPER_STYLE, line
from .paper_preparation import PAPER_SAMPLES, phi0_curves
from .sources import MONOTONIC
from .void_ratios import compressions, mass_passing


def void_ratio_stages(samples: dict):
    """The void ratio at the end of the two compressions of each sample, the paper's e dotted."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for s, st in compressions(samples).items():
        ax.plot(range(len(st)), [e for _, e in st], "o", label=LABELS[s], **line(s))
        ax.axhline(presets.TARGET_VOID_RATIO[s], color=COLORS[s], **{k: v for k, v in PAPER_STYLE.items() if k != "color"})
    ax.set_xticks(range(len(st)), [name.replace("_", " ") for name, _ in st])
    ax.set_xlim(-0.3, len(st) - 0.7)
    ax.set(ylabel="void ratio e (–)", xlabel="end of stage", title="void ratio after each compression")
    ax.legend(title="dotted: the paper, before shear", fontsize=9)
    return fig


def phi0_figure(curve, big):
    """(a) global and inset-3-d50 e against φ0 (the paper-size samples of ``big`` as diamonds); (b) UC3's
    shell void ratios from the walls inward, one line per φ0.  None without the curve's file."""
    import matplotlib.pyplot as plt
    if curve is None:
        return None
    c = phi0_curves(curve)
    phis = c["phi0"]
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    for s in MONOTONIC:
        a.plot(phis, c["global"][s], "o", label=f"{s} between the walls", **line(s))
        a.plot(phis, c["inset3"][s], "s", mfc="none", label=f"{s} inset 3 d50", color=COLORS[s], ls=":")
        a.axhline(presets.TARGET_VOID_RATIO[s], **PAPER_STYLE)
    a.set(xlabel="solid fraction of the initial cloud φ0 (–)", ylabel="void ratio e at 100 kPa (–)",
          title="(a) void ratio against φ0 (dotted grey: the paper)")
    a.legend(fontsize=8, ncol=2)
    for (phi, m), ls in zip(c["shells"], ("-", "--", "-.", ":")):
        k = np.isfinite(m)
        b.plot(np.arange(1, m.size + 1)[k] - 0.5, m[k], "o", ls=ls, color=COLORS["UC3"],
               alpha=0.4 + 0.6 * (phi - min(phis)) / max(max(phis) - min(phis), 1e-9), label=f"φ0 = {phi:.1f}")
    if big is not None:   # the same preparation at the paper's size (seed 1)
        for s in PAPER_SAMPLES:
            r = big.sel(test=s, seed=1, scale="paper")
            a.plot(big["initial_solid_fraction"].values, r["void_ratio_before_shear"].values, "D", ms=7,
                   mec="black", label=f"{s} at the paper's size", **line(s))
        a.set_title("(a) e against φ0 (dotted grey: the paper; ◆ 13 528 particles)")
    b.axhline(presets.TARGET_VOID_RATIO["UC3"], **PAPER_STYLE)
    b.set(xlabel="distance from the walls (d50)", ylabel="void ratio of the shell (–)",
          title="(b) UC3: shells of 1 d50 from the walls inward")
    b.legend(fontsize=9)
    return fig


def packing(sample):
    """The particle centres of a sample in 3-D, coloured by height, marker area by projected area (mm)."""
    import matplotlib.pyplot as plt
    x, r, h = sample["position"].values * 1e3, sample["radius"].values * 1e3, sample["cell"].values * 1e3
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.scatter(x[:, 0], x[:, 1], x[:, 2], s=(r / r.max()) ** 2 * 30, c=x[:, 2], cmap="viridis", depthshade=True)
    ax.set(xlabel="x (mm)", ylabel="y (mm)", zlabel="z (mm)")
    ax.set_box_aspect(np.diag(h).copy())
    return fig


def _network(ax, sample, hist_ds, test: str, slab: float = 1.0) -> None:
    """The normal forces of the first snapshot of ``hist_ds`` in a slab ``slab`` d50 either side of the
    cell's mid-plane normal to y, as lines between the centres, width proportional to f_n."""
    snap = snapshot(hist_ds, 0)
    pos, cell = sample["position"].values, sample["cell"].values
    xi = pos[snap["i"]]
    xj = xi + snap["branch"]
    sel = np.abs(0.5 * (xi[:, 1] + xj[:, 1]) - 0.5 * cell[1, 1]) < slab * presets.TABLE1.d50
    fn = snap["fn"][sel]
    for a, b, w in zip(xi[sel], xj[sel], 4.0 * fn / fn.max()):
        ax.plot([a[0] * 1e3, b[0] * 1e3], [a[2] * 1e3, b[2] * 1e3], color="k", lw=w, solid_capstyle="round")
    ax.set_aspect("equal")
    ax.set(xlabel="x (mm)", ylabel="z (mm)", title=f"{test}: {sel.sum()} contacts, max f_n {fn.max() * 1e3:.1f} mN")


def contact_networks(samples: dict, hist: dict, tests=("UC3", "UC1")):
    """The contact-force network at the start of shearing of each of ``tests``, side by side."""
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, len(tests), figsize=(10, 5))
    for ax, t in zip(axs, tests):
        _network(ax, samples[presets.sample_of(t)], hist[t], t)
    return fig


def size_distribution(samples: dict):
    """The mass passing of each sample's grains against diameter, the target gradation curve and UC1's
    number passing."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for s, ds in samples.items():
        d, mass, _ = mass_passing(ds)
        ax.plot(d * 1e3, 100 * mass, color=COLORS[s], label=f"{s} (mass passing)")
    t = presets.TABLE1
    ax.plot(np.array([t.d_min, t.d50, t.d_max]) * 1e3, [0, 50, 100], "k--o", lw=1, label="target curve")
    d, _, number = mass_passing(samples["UC1"])
    ax.plot(d * 1e3, 100 * number, color="0.5", lw=1, label="UC1 (number passing)")
    ax.set(xlabel="diameter d (mm)", ylabel="percentage passing (%)")
    ax.legend()
    return fig
