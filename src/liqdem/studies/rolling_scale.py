"""The rolling-limit map of ``book/campaigns/rolling_scale.md`` as the book shows it: the table of the
flow boundary and the rule's μ_prep per s, N_L per s from stage B, and the figure of e_b against s with
the band.  The analysis itself (fits, band, s*) is :mod:`.flow_boundary`."""

from __future__ import annotations

import math

import numpy as np

from ..campaign import liquefied_n_l
from .flow_boundary import OTHER_READING, log_s_where

MAP_HEADER = ["s", "UC3 cases flowing", "e_b, interior (exact volume)", "width w", "e_b, global",
              "μ_prep UC1 / UC2 / UC3 (rule)", "N_L per seed (stage B)"]


def _e(b) -> str:
    return f"{b.e_b:.4f}" if b.inside else f"beyond the sweep ({b.side})"


def n_l_per_scale(files) -> dict:
    """{s: N_L per seed (−1: none within the cycle limit, NaN: not done)} from stage B's combined files
    (UC1-cyclic, one ``rolling_limit_scale`` value each, or several)."""
    out = {}
    for ds in files:
        d = ds.sel(test="UC1-cyclic") if "test" in ds.dims else ds
        d = d.sel(scale=d["scale"].values[0]) if "scale" in d.dims else d
        for s in np.atleast_1d(d["rolling_limit_scale"].values):
            r = d.sel(rolling_limit_scale=s) if "rolling_limit_scale" in d.dims else d
            r = r.squeeze()
            nl = np.where(np.atleast_1d(r["status"].values) == 0,
                          np.atleast_1d(r["initial_liquefaction_cycle"].values).astype(float), np.nan)
            out[float(s)] = nl
    return out


def median_n_l(n_l) -> float:
    """The median N_L of the seeds that liquefied (NaN if none did)."""
    v = liquefied_n_l(n_l)
    return float(np.median(v)) if v.size else math.nan


def n_l_crossing(n_l: dict, target: float) -> dict:
    """Where the median N_L of stage B (``n_l``: :func:`n_l_per_scale`) equals ``target``, interpolated
    linearly in log s between the two neighbouring s that bracket it, as the rule interpolates e_b(s).
    Returns ``{"s": s or NaN, "between": (s_lo, s_hi) or None, "side": "below"/"above"/None}``: ``side``
    says where the target lies when no pair brackets it (every median above it: "below", i.e. a smaller s
    would be needed)."""
    pts = [(s, median_n_l(v)) for s, v in sorted(n_l.items())]
    pts = [(s, m) for s, m in pts if math.isfinite(m)]
    for (s0, m0), (s1, m1) in zip(pts, pts[1:]):
        if min(m0, m1) <= target <= max(m0, m1) and m0 != m1:
            return {"s": log_s_where(s0, m0, s1, m1, target), "between": (s0, s1), "side": None}
    exact = [s for s, m in pts if m == target]
    if exact:
        return {"s": exact[0], "between": (exact[0], exact[0]), "side": None}
    if not pts:
        return {"s": math.nan, "between": None, "side": None}
    # N_L grows with s, so a target below every median needs a weaker limit
    return {"s": math.nan, "between": None, "side": "below" if all(m > target for _, m in pts) else "above"}


ADDITIONS = ("rolling_scale_map_dense.nc", "rolling_scale_map_weak_loose.nc")
"""The prepare-only additions to the maps that bracket a sample's μ_prep target (round 2's dense one, round
3's loose one at the knob's limit)."""

def _mu_prep_limit() -> float:
    from .. import knobs
    return float(knobs.get("mu_prep").supported[1])


MU_PREP_LIMIT = _mu_prep_limit()
"""The largest μ_prep the knob allows (:mod:`liqdem.knobs`): the test's friction, which the preparation only
lowers (the paper's Table 1 value, 0.32)."""

PRECHECK_MIN_N_L = 5.0
"""Rule step 3 of ``book/campaigns/rolling_scale_round3.md``: the smallest quick-scale median N_L at s* for
which stage C runs (the paper's 9 − 2, divided by the default's growth of N_L from quick scale to 13 528
particles, 12 → 17, about 1.4)."""


def n_l_at(n_l: dict, s: float) -> float:
    """The median N_L of stage B (``n_l``: :func:`n_l_per_scale`) at ``s``, linear in ln s between the two
    neighbouring s around it whose medians are known (rule step 3 of round 3); the median itself where s
    was run; NaN where no known median lies on one side of s."""
    pts = sorted((k, median_n_l(v)) for k, v in n_l.items())
    pts = [(k, m) for k, m in pts if math.isfinite(m)]
    for k, m in pts:
        if k == s:
            return m
    lo = [(k, m) for k, m in pts if k < s]
    hi = [(k, m) for k, m in pts if k > s]
    if not (lo and hi) or not math.isfinite(s):
        return math.nan
    (s0, m0), (s1, m1) = lo[-1], hi[0]
    return m0 + (m1 - m0) * (math.log(s) - math.log(s0)) / (math.log(s1) - math.log(s0))


def precheck(n_l: dict, s_star: float, minimum: float = PRECHECK_MIN_N_L) -> dict:
    """Rule step 3 of round 3: ``{"case", "n_l"}`` with the case ``"no-s-star"`` (the rule picked none),
    ``"pending"`` (a neighbour's median is not known yet), ``"pass"`` (the interpolated quick median
    N_L at s* is at least ``minimum``: stage C runs) or ``"fail"`` (below it: stage C does not run)."""
    if not math.isfinite(s_star):
        return {"case": "no-s-star", "n_l": math.nan}
    v = n_l_at(n_l, s_star)
    if not math.isfinite(v):
        return {"case": "pending", "n_l": v}
    return {"case": "pass" if v >= minimum else "fail", "n_l": v}


def map_table(outcome: dict, mu_prep: dict, n_l: dict | None = None) -> tuple[list[list[str]], list[str]]:
    """(rows, header) of the map: per s of ``outcome`` (:func:`.flow_boundary.rule_outcome`) the flowing
    count, the interior and global boundary, the rule's μ_prep per sample (``mu_prep``:
    :func:`.flow_boundary.mu_prep_per_scale`; "beyond" where the target lies outside the sweep) and
    N_L per seed (``n_l``: :func:`n_l_per_scale`; "–" where stage B has not run)."""
    rows = []
    for r in outcome["rows"]:
        s, i, g = r["s"], r["interior"], r["global"]
        m = mu_prep.get(s, {})
        mus = " / ".join("beyond" if not math.isfinite(m.get(k, math.nan)) else f"{m[k]:.3f}"
                         for k in ("UC1", "UC2", "UC3"))
        nl = (n_l or {}).get(s)
        nl_text = "–" if nl is None else " ".join("–" if not math.isfinite(x) else ("none" if x <= 0 else f"{int(x)}")
                                                  for x in nl)
        rows.append([f"{s:g}", f"{i.n_flow} of {i.n}", _e(i), f"{i.w:.4f}" if i.inside else "–", _e(g), mus, nl_text])
    return rows, list(MAP_HEADER)


def fig_flow_boundary(outcome: dict, n_l_cross: float = math.nan):
    """e_b (interior, exact volume) against s on a log axis, with the band of the rule (the default's UC2
    and UC3 interior e at the paper's size, and its middle), the other reading's range, the rule's s* where
    there is one, and ``n_l_cross`` (:func:`n_l_crossing`'s s, where stage B's median N_L is the paper's)
    where finite: the two targets' values of s side by side."""
    import matplotlib.pyplot as plt

    from .. import paper
    from . import figures
    pts = [(r["s"], r["interior"].e_b) for r in outcome["rows"] if r["interior"].inside]
    fig, ax = plt.subplots(figsize=figures.FIGSIZE)
    lo, hi = sorted(outcome["edges"])
    ax.axhspan(lo, hi, color="#0072B2", alpha=0.18, label="band: UC2 – UC3 interior e at 13 528 (default)")
    ax.axhline(outcome["pick"]["middle"], color="#0072B2", lw=1, label="its middle (the rule's target)")
    ax.axhspan(*OTHER_READING, color="0.6", alpha=0.25, hatch="//", label="the other reading of e (item 7)")
    if pts:
        s, e = zip(*pts)
        ax.plot(s, e, "o-", color="#D55E00", label="flow boundary e_b (quick, 3 seeds × 4 μ_prep)")
    if math.isfinite(outcome["pick"]["s"]):
        ax.axvline(outcome["pick"]["s"], color="#D55E00", ls="--", lw=1,
                   label=f"s* = {outcome['pick']['s']:.3g}: the boundary at the band's middle")
    if math.isfinite(n_l_cross):
        ax.axvline(n_l_cross, color="#009E73", ls=":", lw=1.5,
                   label=f"s ≈ {n_l_cross:.2f}: median N_L = {paper.LIQUEFACTION_CYCLE} (the paper's) at quick "
                         "scale, stage B")
    ax.set_xscale("log")
    ax.set_xticks([r["s"] for r in outcome["rows"]], [f"{r['s']:g}" for r in outcome["rows"]])
    ax.minorticks_off()
    ax.set_xlabel("rolling-limit factor s (1 = the default)")
    ax.set_ylabel("interior void ratio e (inset 2 d50)")
    ax.legend(fontsize=8, loc="best")
    figures.check_labels(fig)
    return fig


def stage_b_specs(mu_prep: dict, seeds=(1, 2, 3), stage: str = "Stage B of book/campaigns/rolling_scale.md",
                  sources: str = "rolling_scale_map.nc and rolling_scale_map_dense.nc") -> dict:
    """Stage B's campaign specs, written mechanically from the rule's μ_prep (``mu_prep``:
    :func:`.flow_boundary.mu_prep_per_scale`): one spec per s, UC1-cyclic at quick scale on the UC1 sample
    at its μ_prep (rounded to 4 decimals, as the calibration records), at the map's step.  ``stage`` and
    ``sources`` name the plan's stage and the files the μ_prep came from, in the spec's header.  Returns
    {file name: YAML text}; an s whose UC1 μ_prep is beyond the sweep gets no spec (ValueError lists it)."""
    missing = [s for s, m in mu_prep.items() if not math.isfinite(m.get("UC1", math.nan))]
    if missing:
        raise ValueError(f"UC1's mu_prep is beyond the sweep at s = {', '.join(f'{s:g}' for s in missing)}: "
                         "add a preparation that brackets it before writing stage B")
    out = {}
    for s, m in sorted(mu_prep.items()):
        tag = f"{s:g}".replace(".", "p")
        out[f"rolling_scale_cyclic_s{tag}.yaml"] = "\n".join([
            f"# {stage} at s = {s:g}: UC1-cyclic at quick scale on the UC1 sample",
            f"# at the rule's mu_prep {m['UC1']:.4f} (written by liqdem.studies.rolling_scale.stage_b_specs from",
            f"# {sources}).  {len(seeds)} cases.",
            f"# Run: liqdem campaign book/campaigns/rolling_scale_cyclic_s{tag}.yaml --workers 2   (resumable)",
            f"name: rolling_scale_cyclic_s{tag}",
            f"out: ../../data/beyond/rolling_scale_cyclic_s{tag}",
            "samples: ../../data/beyond/samples",
            "grid:",
            "  test: [UC1-cyclic]",
            f"  seed: [{', '.join(str(k) for k in seeds)}]",
            "  scale: [quick]",
            f"  mu_prep: [{m['UC1']:.4f}]",
            f"  rolling_limit_scale: [{s:g}]",
            "overrides:",
            "  dt_fraction: 0.2          # the step of stage A",
            ""])
    return out


CALIBRATION_TARGETS = ("UC1", "UC2", "UC3")


def book_values(beyond) -> dict:
    """Everything the model chapter shows of the map, from the committed files in ``beyond``
    (``rolling_scale_map.nc``, round 3's ``rolling_scale_map_weak.nc`` where present, ``rolling_scale_band.nc``,
    the :data:`ADDITIONS` present and stage B's
    ``rolling_scale_cyclic_s*.nc`` where present): ``outcome`` (:func:`.flow_boundary.rule_outcome`),
    ``mu_prep`` per s, ``n_l`` per s, ``table`` (rows, header), ``case`` ("picked" or "none" over every map
    file), ``precheck`` (:func:`precheck` at s*), ``cases`` (codes for the chapter's words: ``round2``, the
    rule on round 2's map alone; ``gap``, the side of the middle the weakest s's boundary lies on;
    ``cross``, :func:`n_l_crossing` found or its side; ``precheck``; ``other``; ``medians``) and the glue
    ``values`` (numbers as text).  The quick-scale targets of μ_prep are those of the default's calibration record."""
    import json
    from pathlib import Path

    import xarray as xr

    from .. import paper, presets
    from .flow_boundary import mu_prep_per_scale, rule_outcome, seed_mean_e
    beyond = Path(beyond)
    maps = [xr.load_dataset(beyond / f) for f in ("rolling_scale_map.nc", "rolling_scale_map_weak.nc")
            if (beyond / f).exists()]
    m = maps[0]
    band_ds = xr.load_dataset(beyond / "rolling_scale_band.nc")
    out = rule_outcome(maps, band_ds)
    additions = [xr.load_dataset(beyond / f) for f in ADDITIONS if (beyond / f).exists()]
    rec = json.loads(presets.calibration_file("walls", "contact_radius", "quick").read_text())
    targets = {k: rec["targets"][k] for k in CALIBRATION_TARGETS}
    mu = mu_prep_per_scale(maps + additions, targets)
    n_l = n_l_per_scale([xr.load_dataset(f) for f in sorted(beyond.glob("rolling_scale_cyclic_s*.nc"))])
    inside = [r for r in out["rows"] if r["interior"].inside]
    weakest = min(inside, key=lambda r: r["s"]) if inside else None
    b, p = out["band"], out["pick"]
    round2 = rule_outcome(maps[:1], band_ds)
    weak = sorted(float(x) for m_ in maps[1:] for x in m_["rolling_limit_scale"].values)
    from .tables import and_list, number
    values = {"rs_n_cases": int(sum(r["interior"].n for r in out["rows"])),
              "rs_n_seeds": number(int(m.sizes["seed"])), "rs_n_mu": number(int(m.sizes["mu_prep"])),
              "rs_n_s": number(len(out["rows"])), "rs_n_s_round2": number(len(round2["rows"])),
              "rs_weak_s": and_list([f"{x:g}" for x in weak]) or "–",
              "rs_band_seeds": " / ".join(str(k) for k in b["UC3"]["seeds"]),
              "rs_band_uc2": f"{b['UC2']['e_interior']:.4f}", "rs_band_uc3": f"{b['UC3']['e_interior']:.4f}",
              "rs_middle": f"{p['middle']:.4f}", "rs_s_star": f"{p['s']:.3g}" if math.isfinite(p["s"]) else "none",
              "rs_eb_max": f"{max(r['interior'].e_b for r in inside):.4f}" if inside else "–",
              "rs_eb_min": f"{weakest['interior'].e_b:.4f}" if weakest else "–",
              "rs_s_min": f"{weakest['s']:g}" if weakest else "–",
              "rs_gap": f"{abs(weakest['interior'].e_b - p['middle']):.3f}" if weakest else "–",
              "rs_other": ", ".join(f"s = {s:g}" for s in out["other_reading"]),
              "rs_nl_medians": "; ".join(f"{median_n_l(v):g} at s = {s:g}" for s, v in sorted(n_l.items())
                                         if math.isfinite(median_n_l(v))),
              "rs_precheck_min": f"{PRECHECK_MIN_N_L:g}"}
    cross = n_l_crossing(n_l, float(paper.LIQUEFACTION_CYCLE))
    values["rs_nl_cross"] = f"{cross['s']:.2f}" if math.isfinite(cross["s"]) else "–"
    values["rs_nl_cross_between"] = " and ".join(f"{x:g}" for x in cross["between"]) if cross["between"] else "–"
    values["rs_nl_done"] = number(sum(int(np.isfinite(v).all()) for v in n_l.values()))
    loose = {}
    for d in additions:
        for s_, per in seed_mean_e(d).items():
            if max(per) >= MU_PREP_LIMIT:
                loose[s_] = per[max(per)]
    values["rs_loose"] = and_list([f"{e:.4f} at s = {s_:g}" for s_, e in sorted(loose.items())]) or "–"
    values["rs_loose_targets"] = f"{targets['UC2']:.4f} / {targets['UC3']:.4f}"
    values["rs_mu_limit"] = f"{MU_PREP_LIMIT:g}"
    pre = precheck(n_l, p["s"])
    values["rs_nl_at_star"] = f"{pre['n_l']:.1f}" if math.isfinite(pre["n_l"]) else "–"
    cases = {"round2": "picked" if math.isfinite(round2["pick"]["s"]) else "none",
             "gap": ("below" if weakest["interior"].e_b < p["middle"] else "above") if weakest else "none",
             "cross": "found" if math.isfinite(cross["s"]) else (cross["side"] or "none"),
             "precheck": pre["case"], "other": "some" if out["other_reading"] else "none",
             "medians": "some" if values["rs_nl_medians"] else "none", "loose": "some" if loose else "none"}
    return {"outcome": out, "mu_prep": mu, "n_l": n_l, "table": map_table(out, mu, n_l), "n_l_cross": cross["s"],
            "case": "picked" if math.isfinite(p["s"]) else "none", "cases": cases, "precheck": pre, "values": values}
