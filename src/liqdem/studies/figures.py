"""Plot and table helpers shared by the book's chapters.

Every figure of the book is drawn from the history and sample files of one data
directory (``$LIQDEM_DATA``, default ``<repo>/data/quick``); nothing here holds a
number from the paper other than what :mod:`liqdem.presets` states.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .. import claims
from ..protocols.history import snapshot  # noqa: F401 (the chapters read snapshots through figures)

TESTS = claims.TESTS
MONOTONIC = ("UC1", "UC2", "UC3")
COLORS = {"UC1": "#0072B2", "UC2": "#E69F00", "UC3": "#D55E00", "UC1-cyclic": "#009E73"}
"""Okabe–Ito colours (distinct for the common colour-vision deficiencies), one per test."""
LINESTYLES = {"UC1": "-", "UC2": "--", "UC3": "-.", "UC1-cyclic": ":"}
"""A line style per test, so the curves stay apart in grey print too."""
LABELS = {"UC1": "UC1 (dense)", "UC2": "UC2 (medium)", "UC3": "UC3 (loose)", "UC1-cyclic": "UC1-cyclic"}
PAPER_STYLE = {"color": "0.35", "ls": (0, (1, 2)), "lw": 1.2}
"""How a value the paper states is drawn on our figures (a thin dotted grey line)."""
FIGSIZE = (7, 4)
FIGSIZE_PAIR = (9.5, 4)


def repo_root() -> Path:
    """The repository root (two levels above this package's ``src`` folder)."""
    return Path(__file__).resolve().parents[3]


def data_dir() -> Path:
    """``$LIQDEM_DATA`` or ``<repo>/data/quick``."""
    return Path(os.environ.get("LIQDEM_DATA", str(repo_root() / "data" / "quick"))).resolve()


def require_data(d=None, tests=TESTS, samples=("UC1", "UC2", "UC3")) -> Path:
    """The data directory, or a FileNotFoundError listing every missing file (a book build must fail)."""
    d = data_dir() if d is None else Path(d)
    need = [d / f"{t}.nc" for t in tests] + [d / f"{s}.sample.nc" for s in samples]
    missing = [p.name for p in need if not p.exists()]
    if missing:
        raise FileNotFoundError(f"data directory {d} lacks {', '.join(missing)}: run "
                                f"`liqdem run all --scale <scale> --out {d}` (or `make data`) first")
    return d


def label(test: str, ds: xr.Dataset | None = None) -> str:
    """A test's legend entry, with its void ratio before shear when its history is given."""
    if ds is None or "void_ratio_before_shear" not in ds.attrs:
        return LABELS[test]
    return f"{LABELS[test]}, e = {float(ds.attrs['void_ratio_before_shear']):.3f}"


def line(test: str) -> dict:
    """Colour and line style of a test's curves."""
    return {"color": COLORS[test], "ls": LINESTYLES[test]}


def check_labels(fig) -> None:
    """Raise ValueError unless every visible axes of ``fig`` that shows data has an x and a y label, its
    own or that of an axes it shares the axis with (a column of panels labelled once at the bottom): a
    figure a reader cannot read fails the book's build."""
    def labelled(ax, which):
        get = (lambda a: a.get_xlabel()) if which == "x" else (lambda a: a.get_ylabel())
        shared = (ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()).get_siblings(ax)
        return any(get(a).strip() for a in shared)
    for ax in fig.get_axes():
        if not ax.get_visible() or not ax.has_data() or ax.name != "rectilinear" or ax.get_label() == "<colorbar>":
            continue
        if not (labelled(ax, "x") and labelled(ax, "y")):
            raise ValueError(f"a figure's axes {ax.get_title()!r} lacks an axis label "
                             f"(x: {ax.get_xlabel()!r}, y: {ax.get_ylabel()!r})")


_CHECKED = []


def _check_figures_when_drawn():
    """Run :func:`check_labels` on every figure the book shows (once per process): in ``plt.show``, so that
    the cell fails, and when a figure is printed (a figure shown at the end of a cell: the error then
    stands in the page, which the checks of the built book refuse)."""
    if _CHECKED:
        return
    import matplotlib.pyplot as plt
    from matplotlib.backend_bases import FigureCanvasBase
    plain_print, plain_show = FigureCanvasBase.print_figure, plt.show

    def checked_print(self, *args, **kwargs):
        check_labels(self.figure)
        return plain_print(self, *args, **kwargs)

    def checked_show(*args, **kwargs):
        for num in plt.get_fignums():
            check_labels(plt.figure(num))
        return plain_show(*args, **kwargs)
    FigureCanvasBase.print_figure = checked_print
    plt.show = checked_show
    _CHECKED.append(True)


def style():
    """Matplotlib defaults readable at book width; figures at twice the pixel density (sharp on a
    high-resolution screen); every figure drawn must label its axes (:func:`check_labels`)."""
    import matplotlib as mpl
    try:  # in a notebook kernel, draw inline even when MPLBACKEND=Agg is exported (make book does)
        from IPython import get_ipython
        ip = get_ipython()
        if ip is not None and getattr(ip, "kernel", None) is not None:
            ip.run_line_magic("matplotlib", "inline")
            ip.run_line_magic("config", "InlineBackend.figure_formats = ['retina']")
    except ImportError:
        pass
    _check_figures_when_drawn()
    mpl.rcParams.update({"figure.figsize": FIGSIZE, "font.size": 12, "axes.labelsize": 12,
                         "axes.titlesize": 12, "legend.fontsize": 10, "xtick.labelsize": 11, "ytick.labelsize": 11,
                         "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": 100, "savefig.dpi": 120,
                         "figure.constrained_layout.use": True})


def load_histories(d, tests=TESTS) -> dict[str, xr.Dataset]:
    """The history files of ``tests`` (validated against the schema)."""
    from ..ncio import read_dataset
    return {t: read_dataset(Path(d) / f"{t}.nc", "history") for t in tests}


def load_samples(d) -> dict[str, xr.Dataset]:
    out = {}
    for s in MONOTONIC:
        with xr.open_dataset(Path(d) / f"{s}.sample.nc") as ds:
            out[s] = ds.load()
    return out


# --------------------------------------------------------------------------- tables

class Plain:
    """A string whose text/plain form is itself (no quotes), for MyST-NB ``glue`` of words."""

    def __init__(self, text):
        self.text = str(text)

    def __repr__(self):
        return self.text


def seed_span(seeds) -> str:
    """Seeds as the book writes them: "1–5" for a run of consecutive seeds, "1 / 3 / 7" otherwise,
    "–" for none (sorted, each once)."""
    s = sorted({int(x) for x in seeds})
    if not s:
        return "–"
    return f"{s[0]}–{s[-1]}" if len(s) > 1 and s == list(range(s[0], s[-1] + 1)) else " / ".join(map(str, s))


def table1_rows():
    """(field, value, unit, meaning) for every field of :class:`liqdem.presets.Table1`, from its declarations."""
    from ..paramspec import rows
    from ..presets import TABLE1, Table1
    return [(name, getattr(TABLE1, name), unit, doc) for name, _, unit, _, doc in rows(Table1)]


def html_table(rows, header, escape=True, cls=""):
    """A small HTML table for notebook output (rendered by MyST-NB) in a container that scrolls sideways
    when the table is wider than the page; ``cls`` adds CSS classes."""
    import html as _h
    from IPython.display import HTML
    e = _h.escape if escape else (lambda s: s)
    head = "".join(f"<th>{e(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return HTML(f'<div class="liqdem-scroll" style="overflow-x:auto"><table class="table liqdem-table {cls}">'
                f'<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>')


OUTCOME_STYLE = {"reproduced": ("✔", "#1a7f37"), "partly": ("≈", "#9a6700"), "not reproduced": ("✘", "#cf222e")}


def claims_table(results, scope=None):
    """The claims as an HTML table: outcome (symbol and word, coloured), claim, paper, ours.  With ``scope``
    (:data:`liqdem.studies.verdicts.SCOPES`) each outcome is also a verdict mark of that scope."""
    import html as _h
    from .verdicts import span
    rows = []
    for r in results:
        sym, col = OUTCOME_STYLE[r.outcome]
        word = f"{sym} {_h.escape(r.outcome)}" if scope is None else span(r.claim_id, scope, r.outcome, f"{sym} {r.outcome}")
        badge = f'<span style="color:{col};font-weight:bold;white-space:nowrap">{word}</span>'
        rows.append([f"{badge}<br><code>{_h.escape(r.claim_id)}</code>", _h.escape(r.paper_statement),
                     _h.escape(r.our_result)])
    return html_table(rows, ["outcome and claim", "the paper", "our data"], escape=False, cls="liqdem-claims")


def short_commit(c: str) -> str:
    """First 10 hex digits of a commit, keeping a ``-dirty`` suffix."""
    c = str(c)
    return c[:10] + ("-dirty" if c.endswith("-dirty") else "") if len(c) >= 10 else c


def fmt_value(v) -> str:
    if isinstance(v, int) and not isinstance(v, bool):
        return f"{v:d}"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def preparation_stages(sample: xr.Dataset) -> list[dict]:
    return json.loads(sample.attrs.get("preparation_stages", "[]"))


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
        a.plot(g, q, label=label(t, ds), **line(t))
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


def _by_cycle(fig, ax, cyc, x, lw) -> float:
    """q (kPa) against ``x`` on ``ax``, one colour per cycle (each cycle drawn from the last record of the
    one before), the ±q_amp lines and a colour bar; returns q_amp (kPa)."""
    q, cc = cyc["q"].values / 1e3, cyc["cycle"].values
    colour, sm = _cycle_colours(int(cc.max()))
    for k in np.unique(cc):
        s = np.flatnonzero(cc == k)
        s = np.concatenate([[s[0] - 1], s]) if s[0] > 0 else s
        ax.plot(x[s], q[s], color=colour(k), lw=lw)
    qa = float(cyc.attrs.get("q_amplitude", 60e3)) / 1e3
    for y in (qa, -qa):
        ax.axhline(y, **PAPER_STYLE)
    fig.colorbar(sm, ax=ax, label="cycle N")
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
    a.set(xlabel="number of cycles N", ylabel="axial strain (%)", title="(a) strain per cycle")
    a.legend(loc="best")
    qa = _by_cycle(fig, b, cyc, cyc["p"].values / 1e3, lw=1.0)
    b.set(xlabel="mean effective stress p' (kPa)", ylabel="deviator stress q (kPa)",
          title=f"(b) stress path (q = ±{qa:g} kPa dotted)")
    b.set_xlim(left=0)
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
    """The q–ε_a loops of the cyclic test, one colour per cycle, with ±q_amp."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=FIGSIZE)
    qa = _by_cycle(fig, ax, cyc, 100 * cyc["axial_strain"].values, lw=0.9)
    ax.set(xlabel="axial strain ε_a (%)", ylabel="deviator stress q (kPa)",
           title=f"q–ε_a loops (q = ±{qa:g} kPa dotted)")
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


def fig7(hist):
    """Fig. 7: mean vs COV of f_n for all four tests; (a) whole tests (log axes), the cyclic test as one
    point per cycle (its means over the cycle) up to initial liquefaction; (b) near the start."""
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
            axs[0].plot(cv, 1e3 * mc, marker="o", ms=4, lw=0.8, label=label(t, ds) + " (per cycle)", **line(t))
            axs[1].plot(c, m, lw=0.8, alpha=0.75, label=label(t, ds), **line(t))
            ends = [(cv[0], 1e3 * mc[0]), (cv[-1], 1e3 * mc[-1])]
        else:
            for ax in axs:
                ax.plot(c, m, lw=1.8, label=label(t, ds), **line(t))
            ends = [(c[0], m[0]), (c[-1], m[-1])]
        for ax in axs:
            ax.plot(*ends[0], "o", color=COLORS[t], ms=7, mec="k")
            ax.plot(*ends[1], "s", color=COLORS[t], ms=7, mec="k")
    a, b = axs
    a.set_xscale("log")
    a.set_yscale("log")
    a.set(xlabel="COV of f_n (–)", ylabel="mean normal force ⟨f_n⟩ (mN)", title="(a) whole tests (log axes)")
    xall = np.concatenate(xs)
    b.set_xlim(max(0.0, 0.9 * float(xall.min())), float(np.quantile(xall, 0.99)) * 1.05)
    b.set_ylim(0, ylim)
    b.set(xlabel="COV of f_n (–)", ylabel="mean normal force ⟨f_n⟩ (mN)", title="(b) near the isotropic state")
    a.legend(loc="best", title="● start  ■ end", fontsize=9)
    return fig
