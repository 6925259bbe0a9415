"""The book's figures: colours and line styles per test and the paper's figures drawn from the history
files of one data directory (the style and the label check are in :mod:`.figure_style`).

Nothing here holds a number from the paper other than what :mod:`liqdem.presets` states.  The tables
and the glued words are in :mod:`.tables`, the reading of the data in :mod:`.sources`; their names and
those of :mod:`.figure_style` are re-exported here, so that a chapter reaches them as ``figures.<name>``.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .. import claims
from ..protocols.history import snapshot  # noqa: F401 (the chapters read snapshots through figures)
from .figure_style import FIGSIZE, check_labels, style  # noqa: F401 (re-exported)
from .sources import (MONOTONIC, TESTS, data_dir, load_histories, load_samples,  # noqa: F401 (re-exported)
                      preparation_stages, repo_root, require_data)
from .tables import (OUTCOME_STYLE, Plain, claims_table, fmt_value, html_table,  # noqa: F401 (re-exported)
                     seed_span, short_commit, table1_rows)

COLORS = {"UC1": "#0072B2", "UC2": "#E69F00", "UC3": "#D55E00", "UC1-cyclic": "#009E73"}
"""Okabe–Ito colours (distinct for the common colour-vision deficiencies), one per test."""
LINESTYLES = {"UC1": "-", "UC2": "--", "UC3": "-.", "UC1-cyclic": ":"}
"""A line style per test, so the curves stay apart in grey print too."""
LABELS = {"UC1": "UC1 (dense)", "UC2": "UC2 (medium)", "UC3": "UC3 (loose)", "UC1-cyclic": "UC1-cyclic"}
PAPER_STYLE = {"color": "0.35", "ls": (0, (1, 2)), "lw": 1.2}
"""How a value the paper states is drawn on our figures (a thin dotted grey line)."""
FIGSIZE_PAIR = (9.5, 4)


def paper_void_ratio(test: str) -> float:
    """The void ratio before shear the paper reports for a test (Table 1; UC1-cyclic shears the UC1 sample)."""
    from ..presets import TARGET_VOID_RATIO
    return TARGET_VOID_RATIO["UC1" if test == "UC1-cyclic" else test]


def label(test: str, ds: xr.Dataset | None = None, paper: bool = False) -> str:
    """A test's legend entry, with its void ratio before shear when its history is given, and the paper's
    beside it with ``paper``."""
    if ds is None or "void_ratio_before_shear" not in ds.attrs:
        return LABELS[test]
    out = f"{LABELS[test]}, e = {float(ds.attrs['void_ratio_before_shear']):.3f}"
    return out + f" (paper {paper_void_ratio(test):.3f})" if paper else out


def line(test: str) -> dict:
    """Colour and line style of a test's curves."""
    return {"color": COLORS[test], "ls": LINESTYLES[test]}


# --------------------------------------------------------------------------- figures

def _paper_p0():
    from ..paper import TABLE1
    return TABLE1.p0 / 1e3


def fig3(hist):
    """Fig. 3: (a) q vs γ and (b) stress paths q–p' of UC1, UC2, UC3; peak and quasi-steady states marked,
    the paper's p'0 drawn."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    labelled = set()
    for t in MONOTONIC:
        ds = hist[t]
        g, p, q = 100 * ds["shear_strain"].values, ds["p"].values / 1e3, ds["q"].values / 1e3
        a.plot(g, q, label=label(t, ds, paper=True), **line(t))
        b.plot(p, q, **line(t))
        st = claims.states(ds)
        marks = ([(st.peak, "^", "peak")] if st.peak >= 0 else []) + \
            ([(st.quasi_steady, "o", "quasi-steady state")] if st.quasi_steady >= 0 else [])
        if ds.attrs.get("end_reason") == "liquefied":
            marks.append((g.size - 1, "X", "liquefied (steady state)"))
        for i, m, lab in marks:
            kw = dict(color="k", ms=8, mfc="none", mew=1.5, zorder=5, ls="none")
            a.plot(g[i], q[i], m, label=None if lab in labelled else lab, **kw)
            b.plot(p[i], q[i], m, **kw)
            labelled.add(lab)
    b.axvline(_paper_p0(), label="p'0 (paper)", **PAPER_STYLE)
    a.set(xlabel="shear strain γ (%)", ylabel="deviator stress q (kPa)", title="(a) stress–strain")
    b.set(xlabel="mean effective stress p' (kPa)", ylabel="deviator stress q (kPa)", title="(b) stress paths")
    a.set_xlim(left=0)
    b.set_xlim(left=0)
    a.legend(loc="best")
    b.legend(loc="upper left")
    return fig


def fig3_early(hist):
    """Fig. 3 at a readable scale: the first 10 % of shear strain and p' up to 1.5 p'0, q up to 1.1 times
    the largest q of the three tests in that range."""
    from .monotonic import early_limits
    fig = fig3(hist)
    a, b = fig.axes
    p0 = hist["UC1"].attrs["p0"] / 1e3
    qmax = early_limits(hist, "q") / 1e3
    a.set_xlim(0, 10)
    a.set_ylim(0, 1.1 * qmax)
    b.set_xlim(0, 1.5 * p0)
    b.set_ylim(0, 1.1 * qmax)
    a.set_title("(a) stress–strain, γ ≤ 10 %")
    b.set_title("(b) stress paths, p' ≤ 1.5 p'0")
    return fig


def fig4(hist):
    """Fig. 4: (a) mean and (b) COV of contact normal forces vs γ for UC1, UC2, UC3."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    for t in MONOTONIC:
        ds = hist[t]
        g = 100 * ds["shear_strain"].values
        m, c = 1e3 * ds["fn_mean"].values, ds["fn_cov"].values
        a.plot(g, m, label=label(t, ds), **line(t))
        b.plot(g, c, **line(t))
        st = claims.states(ds)
        marks = ([(st.peak, "^")] if st.peak >= 0 else []) + ([(st.quasi_steady, "o")] if st.quasi_steady >= 0 else [])
        for i, mk in marks:
            for ax, y in ((a, m), (b, c)):
                ax.plot(g[i], y[i], mk, color="k", ms=8, mfc="none", mew=1.5, zorder=5)
    a.set(xlabel="shear strain γ (%)", ylabel="mean normal force ⟨f_n⟩ (mN)", title="(a) mean")
    b.set(xlabel="shear strain γ (%)", ylabel="COV of f_n (–)", title="(b) coefficient of variation")
    a.set_xlim(left=0)
    b.set_xlim(left=0)
    a.legend(loc="best")
    return fig


def fig4_early(hist):
    """Fig. 4 over the first 10 % of shear strain, the mean up to 1.1 times its largest value there."""
    from .monotonic import early_limits
    fig = fig4(hist)
    for ax in fig.axes:
        ax.set_xlim(0, 10)
    fig.axes[0].set_ylim(0, 1.1 * early_limits(hist, "fn_mean") * 1e3)
    fig.axes[0].set_title("(a) mean, γ ≤ 10 %")
    fig.axes[1].set_title("(b) COV, γ ≤ 10 %")
    return fig


def cycle_coordinate(cyc: xr.Dataset) -> np.ndarray:
    """Continuous cycle coordinate: cycle n runs from n−1 to n, linear in time within the cycle."""
    c = cyc["cycle"].values
    t = cyc["time"].values
    x = np.empty_like(t)
    for n in np.unique(c):
        idx = np.flatnonzero(c == n)
        t0 = t[idx[0] - 1] if idx[0] > 0 else t[idx[0]]
        t1 = t[idx[-1]]
        x[idx] = (n - 1) + (t[idx] - t0) / (t1 - t0 if t1 > t0 else 1.0)
    return x


def _paper_cycle():
    from ..paper import LIQUEFACTION_CYCLE
    return LIQUEFACTION_CYCLE


def _cycle_colours(n_max: int):
    """A colour per cycle from the dark part of viridis (no pale yellow on white) and its ScalarMappable."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap(plt.get_cmap("viridis")(np.linspace(0.0, 0.8, 256)))
    norm = plt.Normalize(1, max(n_max, 2))
    return (lambda k: cmap(norm(k))), plt.cm.ScalarMappable(cmap=cmap, norm=norm)


def _by_cycle(fig, ax, cyc, x, lw, cycles=None, colorbar=True) -> float:
    """q (kPa) against ``x`` on ``ax``, one colour per cycle (each cycle drawn from the last record of the
    one before; only ``cycles`` where given), the ±q_amp lines and a colour bar; returns q_amp (kPa)."""
    q, cc = cyc["q"].values / 1e3, cyc["cycle"].values
    colour, sm = _cycle_colours(int(cc.max()))
    for k in np.unique(cc) if cycles is None else cycles:
        s = np.flatnonzero(cc == k)
        if not s.size:
            continue
        s = np.concatenate([[s[0] - 1], s]) if s[0] > 0 else s
        ax.plot(x[s], q[s], color=colour(k), lw=lw)
    qa = float(cyc.attrs.get("q_amplitude", 60e3)) / 1e3
    for y in (qa, -qa):
        ax.axhline(y, **PAPER_STYLE)
    if colorbar:
        fig.colorbar(sm, ax=ax if colorbar is True else colorbar, label="cycle N")
    return qa


def fig5(cyc):
    """Fig. 5: (a) ε_a max/min per cycle and DA vs N; (b) stress path q–p'; initial liquefaction, the
    paper's 9th cycle and its ±q_amp drawn."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    n = cyc["cycle_number"].values
    a.plot(n, 100 * cyc["axial_strain_max"].values, "^-", color=COLORS["UC3"], label="ε_a max")
    a.plot(n, 100 * cyc["axial_strain_min"].values, "v--", color=COLORS["UC1"], label="ε_a min")
    a.plot(n, 100 * cyc["double_amplitude_strain"].values, "s-", color="k", label="DA")
    nl = int(cyc.attrs.get("initial_liquefaction_cycle", -1))
    if nl > 0:
        a.axvline(nl, color="k", ls="--", lw=1.2, label=f"initial liquefaction (cycle {nl})")
    a.axvline(_paper_cycle(), label=f"the paper's cycle {_paper_cycle()}", **PAPER_STYLE)
    if "void_ratio_before_shear" in cyc.attrs:
        a.plot([], [], " ", label=label("UC1-cyclic", cyc, paper=True).replace("UC1-cyclic, ", ""))
    a.set(xlabel="number of cycles N", ylabel="axial strain (%)", title="(a) strain per cycle")
    a.legend(loc="best")
    qa = _by_cycle(fig, b, cyc, cyc["p"].values / 1e3, lw=1.0)
    b.axvline(_paper_p0(), label="p'0 (paper)", **PAPER_STYLE)
    b.set(xlabel="mean effective stress p' (kPa)", ylabel="deviator stress q (kPa)",
          title=f"(b) stress path (q = ±{qa:g} kPa dotted)")
    b.set_xlim(left=0)
    b.legend(loc="upper left")
    return fig


def fig_pore_pressure(cyc):
    """The excess pore-pressure ratio r_u = Δu/p'0 against the cycle coordinate, with the criterion of
    initial liquefaction and the paper's cycle."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=FIGSIZE)
    x = cycle_coordinate(cyc)
    ax.plot(x, cyc["pore_pressure_ratio"].values, lw=0.9, **line("UC1-cyclic"))
    ru = json.loads(cyc.attrs.get("config", "{}")).get("cyclic", {}).get("ru_liquefied", 0.95)
    ax.axhline(ru, color="k", ls="--", lw=1.0, label=f"r_u = {ru:g} (initial liquefaction)")
    nl = int(cyc.attrs.get("initial_liquefaction_cycle", -1))
    if nl > 0:
        ax.axvspan(nl - 1, nl, color="0.88", zorder=0, label=f"cycle {nl}: initial liquefaction")
    ax.axvline(_paper_cycle(), label=f"the paper's cycle {_paper_cycle()}", **PAPER_STYLE)
    ax.set(xlabel="number of cycles N", ylabel="excess pore-pressure ratio r_u = Δu/p'0 (–)", ylim=(-0.2, 1.05),
           xlim=(0, float(x.max())))
    ax.legend(loc="lower right")
    return fig


def fig_loops(cyc):
    """The q–ε_a loops of the cyclic test, one colour per cycle, with ±q_amp: one panel per entry of
    :func:`liqdem.studies.cyclic.loop_panels`, each with its own strain axis: every cycle across the top,
    and below it the zooms on the cycles before initial liquefaction and on the narrow loops."""
    import matplotlib.pyplot as plt
    from .cyclic import loop_panels
    panels = loop_panels(cyc)
    below = [chr(ord("b") + i) for i in range(len(panels) - 1)]
    layout = [["a"] * max(len(below), 1)] + ([below] if below else [])
    fig, named = plt.subplot_mosaic(layout, figsize=(FIGSIZE_PAIR[0], 4.0 + 3.4 * bool(below)))
    axs = [named[k] for k in ["a"] + below]
    ea = 100 * cyc["axial_strain"].values
    for i, (ax, (title, ks)) in enumerate(zip(axs, panels)):
        qa = _by_cycle(fig, ax, cyc, ea, lw=0.9, cycles=ks, colorbar=axs if i == len(axs) - 1 else False)
        ax.set(xlabel="axial strain ε_a (%)", ylabel="deviator stress q (kPa)", title=f"({'abc'[i]}) {title}")
    fig.suptitle(f"q–ε_a loops, one strain axis per panel (q = ±{qa:g} kPa dotted)", fontsize=12)
    return fig


def fig_inertial(cyc, first: int, cap: float):
    """The inertial number of the cyclic test against time (ms), its cap and the record ``first`` at which
    a liquefaction criterion is first met (none drawn when it is past the last record)."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=FIGSIZE)
    t = cyc["time"].values * 1e3
    ax.semilogy(t, cyc["inertial_number"].values, lw=0.8, **line("UC1-cyclic"))
    ax.axhline(cap, color="k", ls=":", lw=1, label="cap")
    if first < t.size:
        ax.axvline(t[first], color="0.5", ls="--", lw=1, label="criterion first met")
    ax.set(xlabel="time (ms)", ylabel="inertial number I (–)")
    ax.legend()
    return fig


def fig6(cyc):
    """Fig. 6: (a) mean and (b) COV of f_n through the cycles; reversals at +q_amp marked."""
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    x = cycle_coordinate(cyc)
    m, c = 1e3 * cyc["fn_mean"].values, cyc["fn_cov"].values
    a.plot(x, m, lw=1, **line("UC1-cyclic"))
    b.plot(x, c, lw=1, **line("UC1-cyclic"))
    _, rec = claims.reversal_records(cyc, +1)
    if rec.size:
        a.plot(x[rec], m[rec], "o", color="k", ms=5, label="q = +q_amp")
        b.plot(x[rec], c[rec], "o", color="k", ms=5, label="q = +q_amp")
    nl = int(cyc.attrs.get("initial_liquefaction_cycle", -1))
    for ax in (a, b):
        if nl > 0:
            ax.axvspan(nl - 1, nl, color="0.85", zorder=0, label=f"cycle {nl}: initial liquefaction")
        ax.axvline(_paper_cycle(), label=f"the paper's cycle {_paper_cycle()}", **PAPER_STYLE)
        ax.set_xlabel("number of cycles N")
        ax.set_xlim(left=0)
    a.set(ylabel="mean normal force ⟨f_n⟩ (mN)", title="(a) mean")
    b.set(ylabel="COV of f_n (–)", title="(b) coefficient of variation")
    before = cyc["cycle"].values < nl if nl > 1 else np.zeros(c.size, bool)
    if before.any() and c.max() > 1.5 * c[before].max():
        top = 1.5 * c[before].max()
        b.set_ylim(0, top)
        b.set_title(f"(b) coefficient of variation (axis cut at {top:.2f})")
    a.legend(loc="best")
    return fig


def _log_ticks(axis, subs) -> None:
    """Plain-number ticks on a log axis (0.5, 1, 2 rather than 5×10⁻¹, 10⁰): major ticks at ``subs`` times
    the powers of ten, labelled with %g, and unlabelled minor ticks at the other integers."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    axis.set_major_locator(LogLocator(base=10, subs=subs))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_locator(LogLocator(base=10, subs=[k for k in range(1, 10) if k not in subs]))
    axis.set_minor_formatter(NullFormatter())


def fig7(hist):
    """Fig. 7: mean vs COV of f_n for all four tests; (a) whole tests (log axes), the cyclic test as one
    point per cycle (its means over the cycle) up to initial liquefaction; (b) near the start, the cyclic
    test record by record as a thin solid line. The legend gives our e and the paper's."""
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 2, figsize=FIGSIZE_PAIR)
    m0 = max(float(hist[t]["fn_mean"].values[0]) for t in TESTS) * 1e3
    ylim = 1.6 * m0
    xs = []
    for t in TESTS:
        ds = hist[t]
        c, m = ds["fn_cov"].values, 1e3 * ds["fn_mean"].values
        ok = m > 0
        c, m = c[ok], m[ok]
        xs.append(c[m <= ylim])
        if t == "UC1-cyclic":
            cn, mc = claims.cycle_means(ds, "fn_mean")
            _, cv = claims.cycle_means(ds, "fn_cov")
            axs[0].plot(cv, 1e3 * mc, marker="o", ms=4, lw=1.2, color=COLORS[t], ls="-",
                        label=label(t, ds, paper=True) + " (per cycle)")
            axs[1].plot(c, m, lw=0.7, color=COLORS[t], ls="-", label=label(t, ds, paper=True))
            ends = [(cv[0], 1e3 * mc[0]), (cv[-1], 1e3 * mc[-1])]
        else:
            for ax in axs:
                ax.plot(c, m, lw=1.8, label=label(t, ds, paper=True), **line(t))
            ends = [(c[0], m[0]), (c[-1], m[-1])]
        for ax in axs:
            ax.plot(*ends[0], "o", color=COLORS[t], ms=7, mec="k")
            ax.plot(*ends[1], "s", color=COLORS[t], ms=7, mec="k")
    a, b = axs
    a.set_xscale("log")
    a.set_yscale("log")
    _log_ticks(a.xaxis, (1.0, 1.5, 2.0, 3.0, 5.0, 7.0))
    _log_ticks(a.yaxis, (1.0, 2.0, 5.0))
    a.set(xlabel="COV of f_n (–), log scale", ylabel="mean normal force ⟨f_n⟩ (mN), log scale",
          title="(a) whole tests")
    xall = np.concatenate(xs)
    b.set_xlim(max(0.0, 0.9 * float(xall.min())), float(np.quantile(xall, 0.99)) * 1.05)
    b.set_ylim(0, ylim)
    b.set(xlabel="COV of f_n (–)", ylabel="mean normal force ⟨f_n⟩ (mN)", title="(b) near the isotropic state")
    a.legend(loc="best", title="● start  ■ end", fontsize=9)
    return fig


def fig_throughput(recs):
    """Throughput (million particle-steps per second) against N of every benchmarked code, one and two
    threads, from the records of ``bench/results.json``."""
    import matplotlib.pyplot as plt
    from .benchmarks import NAMES, throughput
    colour = {"liqdem": COLORS["UC1"], "liqdem-walls": COLORS["UC3"], "liggghts": COLORS["UC2"],
              "yade": COLORS["UC1-cyclic"]}
    fig, ax = plt.subplots(figsize=FIGSIZE)
    curves = throughput(recs)
    for code in ("liqdem", "liqdem-walls", "liggghts", "yade"):
        for th, ls in ((1, "-"), (2, "--")):
            if (code, th) in curves:
                ax.plot(*curves[(code, th)], ls, marker="o", color=colour[code],
                        label=f"{NAMES.get(code, code)}, {th} thread{'s' if th > 1 else ''}")
    ax.set_xscale("log")
    ax.set(xlabel="number of particles N", ylabel="million particle-steps per second",
           title="throughput against size (flat = cost linear in N)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=9, ncol=2)
    return fig
