"""The critical state of the rolling-limit map as the model chapter shows it: the table per s (Γ, λ, the
usable end states, the flow boundary in ψ), the figure of e against ln p′ and the glue values.  The
analysis itself (end states, the line, ψ) is :mod:`.critical_state`."""

from __future__ import annotations

import math

import numpy as np

from .critical_state import ETA_TOL, P_FLOOR, P_REF, WINDOW, analyse
from .flow_boundary import fit

FILE = "critical_state_map.nc"
"""The derived file of the map's end states in ``book/data/beyond`` (written by the module's CLI)."""

MAPS = ("rolling_scale_map.nc", "rolling_scale_map_weak.nc")
"""The map files whose responses and interior e the chapter joins to the end states, where present."""

TABLE_HEADER = ["s", "usable end states", "Γ", "λ", "e_cs(100 kPa)", "ψ_b (global e)",
                "Γ, λ (interior e)", "ψ_b (interior e)", "q/p′ at the end", "p′ gain over the last 2 %"]


def _psi_b(b) -> str:
    """A boundary in ψ as the table writes it: ψ_b (width), or "beyond the sweep (side)"."""
    if not b.inside:
        return f"beyond the sweep ({b.side})"
    return f"{b.e_b:+.4f}" + (f" (w {b.w:.4f})" if b.w > 0 else " (separated)")


def _f(x: float, fmt: str) -> str:
    return format(x, fmt) if math.isfinite(x) else "–"


def csl_table(result: dict) -> tuple[list[list[str]], list[str]]:
    """(rows, header) of :func:`.critical_state.analyse`'s ``result``: per s, the usable end states of the
    done cases, Γ and λ of the line in the global e (p′ in kPa), e_cs at p′0 = 100 kPa, the flow boundary in
    ψ (global e), the line and boundary in the exact-volume interior e, the usable end states' mean q/p′ and
    the range of their p′ gain across the window (percent)."""
    rows = []
    for r in result["rows"]:
        c, ci = r.csl, r.csl_interior
        rows.append([f"{r.s:g}", f"{r.n_usable} of {r.n}", _f(c.gamma, ".4f"), _f(c.lam, ".4f"), _f(r.e_cs, ".4f"),
                     _psi_b(r.boundary), f"{_f(ci.gamma, '.4f')}, {_f(ci.lam, '.4f')}", _psi_b(r.boundary_interior),
                     _f(r.eta, ".3f"), f"{_f(100 * r.p_change[0], '.0f')}–{_f(100 * r.p_change[1], '.0f')} %"])
    return rows, list(TABLE_HEADER)


def fig_csl(result: dict, end_ds):
    """e (global) against p′ on a log axis, one panel per s: the usable end states (the mean of the last 2 %)
    and the line fitted to them, and every sample's state before shear (p′0, e0), filled where it flowed."""
    import matplotlib.pyplot as plt

    from .figure_style import FIGSIZE
    rows = result["rows"]
    ncol = 2 if len(rows) > 1 else 1
    nrow = math.ceil(len(rows) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(FIGSIZE[0] * 1.35, 3.2 * nrow), sharex=True, sharey=True,
                             squeeze=False)
    d = end_ds.sel(case=end_ds["test"].values == "UC3")
    for ax, r in zip(axes.flat, rows):
        c = d.sel(case=d["rolling_limit_scale"].values == r.s)
        use = c["usable"].values == 1
        ax.plot(c["p_end"].values[use] / 1e3, c["void_ratio_end"].values[use], "ks", ms=4,
                label="end state (last 2 %), usable")
        if math.isfinite(r.csl.lam):
            p = np.geomspace(10.0, 1500.0, 50)
            ax.plot(p, r.csl.e_cs(p), "k-", lw=1, label="critical state line (fit)")
        p0 = np.where(np.isfinite(c["p0"].values), c["p0"].values / 1e3, P_REF)
        ax.plot(p0[~r.flowed], r.e[~r.flowed], "o", mfc="none", color="#0072B2", label="before shear, did not flow")
        ax.plot(p0[r.flowed], r.e[r.flowed], "o", color="#D55E00", label="before shear, flowed")
        ax.set_xscale("log")
        ax.set_title(f"s = {r.s:g}", fontsize=10)
    for ax in axes.flat[len(rows):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("mean effective stress p′ (kPa)")
    for ax in axes[:, 0]:
        ax.set_ylabel("void ratio e (global)")
    axes.flat[0].legend(fontsize=7, loc="upper right")
    from .figure_style import check_labels
    check_labels(fig)
    return fig


def book_values(beyond) -> dict:
    """Everything the model chapter shows of the critical state, from the committed files in ``beyond``
    (:data:`FILE` and the map files of :data:`MAPS` where present): ``result``
    (:func:`.critical_state.analyse`), ``end`` (the derived Dataset), ``table`` (rows, header), the glue
    ``values`` (prefix ``cs_``) and ``usable_case``: "exact" where the usable end states are exactly the
    samples that did not flow, else "mixed"."""
    from pathlib import Path

    import xarray as xr

    from .tables import number
    beyond = Path(beyond)
    end = xr.load_dataset(beyond / FILE)
    maps = [xr.load_dataset(beyond / f) for f in MAPS if (beyond / f).exists()]
    res = analyse(end, maps)
    rows = res["rows"]
    fin = [r for r in rows if math.isfinite(r.csl.lam)]
    lam = [r.csl.lam for r in fin]
    pc = [x for r in rows for x in r.p_change if math.isfinite(x)]
    inside = [r.boundary.e_b for r in rows if r.boundary.inside]
    pooled, pooled_i = res["pooled"], res["pooled_interior"]
    e_b = [b.e_b for b in (fit(r.e, r.flowed) for r in rows) if b.inside]       # the same cases' boundary in e
    p_use = [float(x) for x in end["p_end"].values[end["usable"].values == 1] / 1e3]
    used = [(u, f) for r in rows for u, f, ok in zip(r.usable, r.flowed, np.isfinite(r.e)) if ok]   # done cases
    # how far the fitted e_cs lies below the line through the states the samples were still moving to: the
    # p′ gain of the last 2 % alone, times λ (a lower bound: p′ had not stopped rising)
    bias = [r.csl.lam * math.log1p(x) for r in fin for x in r.p_change if math.isfinite(x) and x > -1]
    values = {"cs_n": number(int(sum(r.n for r in rows))), "cs_n_usable": number(int(sum(r.n_usable for r in rows))),
              "cs_n_s": number(len(rows)), "cs_scales": ", ".join(f"{r.s:g}" for r in rows),
              "cs_window": f"{100 * WINDOW:g} %", "cs_floor": f"{P_FLOOR / 1e3:g} kPa", "cs_eta_tol": f"{100 * ETA_TOL:g} %",
              "cs_commit": " and ".join(c.strip()[:7] for c in end.attrs.get("cases_git_commit", "unknown").split(",")),
              "cs_lam_min": _f(min(lam), ".3f") if lam else "–", "cs_lam_max": _f(max(lam), ".3f") if lam else "–",
              "cs_ecs_min": _f(min(r.e_cs for r in fin), ".3f") if fin else "–",
              "cs_ecs_max": _f(max(r.e_cs for r in fin), ".3f") if fin else "–",
              "cs_eta_min": _f(min(r.eta for r in fin), ".2f") if fin else "–",
              "cs_eta_max": _f(max(r.eta for r in fin), ".2f") if fin else "–",
              "cs_p_gain_min": f"{100 * min(pc):.0f} %" if pc else "–",
              "cs_p_gain_max": f"{100 * max(pc):.0f} %" if pc else "–",
              "cs_bias_min": _f(min(bias), ".3f") if bias else "–", "cs_bias_max": _f(max(bias), ".3f") if bias else "–",
              "cs_psi_min": f"{min(inside):+.3f}" if inside else "–", "cs_psi_max": f"{max(inside):+.3f}" if inside else "–",
              "cs_psi_pooled": _psi_b(pooled), "cs_psi_pooled_interior": _psi_b(pooled_i),
              "cs_pooled_n": number(pooled.n), "cs_pooled_flow": number(pooled.n_flow),
              "cs_eb_min": f"{min(e_b):.3f}" if e_b else "–", "cs_eb_max": f"{max(e_b):.3f}" if e_b else "–",
              "cs_p_lo": f"{min(p_use):.0f} kPa" if p_use else "–", "cs_p_hi": f"{max(p_use):.0f} kPa" if p_use else "–",
              "cs_strain": f"{100 * float(np.median(end['axial_strain_final'].values[end['usable'].values == 1])):.0f} %"
              if p_use else "–",
              "cs_usable_flowed": str(sum(u and f for u, f in used)),
              "cs_still_unusable": str(sum(not u and not f for u, f in used))}
    exact = all(u != f for u, f in used)
    return {"result": res, "end": end, "table": csl_table(res), "values": values,
            "usable_case": "exact" if exact else "mixed"}
