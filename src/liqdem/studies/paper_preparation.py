"""The preparation as the paper states it: the φ0 curve at quick scale, the same preparation at the
paper's size, and the rest criterion of the rearrangement, as the chapter's tables and numbers.

Inputs: the combined files of :func:`.paper_size.load` (``phi0``, ``phi0_paper``, ``rest``,
``steps``).  φ0 is the solid fraction of the initial cloud at full radii (–), void ratios are
dimensionless and taken at 100 kPa.
"""

from __future__ import annotations

import numpy as np

from pathlib import Path

from .. import presets
from . import paper_size as ps
from .paper_values import E as PAPER_E, e_text
from .sources import MONOTONIC
from .tables import Plain, seed_span

PHI0_HEADER = ["φ0", "sample", "global e (mean ± sd)", "inset 2 d50", "inset 3 d50", "inset 4 d50", "the paper",
               "responses per seed"]
PAPER_HEADER = ["sample", "φ0", "global e, 13 528", "quick − 13 528", "inset 3 d50, 13 528", "quick − 13 528 ",
                "the paper", "rearrangement steps"]
REST_HEADER = ["sample", "rest criterion (rms speed / walls' speed)", "e (mean of 3 seeds)",
               "change from ratio 1 (± s.e.)"]
PAPER_SAMPLES = ("UC1", "UC3")
"""The samples prepared at the paper's size on the φ0 curve."""


CAMPAIGNS = ("phi0", "phi0_paper", "rest", "steps")
"""The campaigns of the preparation as the paper states it: ``book/campaigns/paper_size_<name>.yaml``."""


def _list(xs) -> str:
    """'0.3, 0.45 and 0.6' of the values ``xs`` (as few digits as they need)."""
    t = [f"{x:g}" for x in xs]
    return t[0] if len(t) == 1 else ", ".join(t[:-1]) + " and " + t[-1]


def campaign_values(campaigns: Path) -> dict:
    """What the campaign specs of :data:`CAMPAIGNS` in the folder ``campaigns`` run, by glue name:
    ``pp_phi0_lo`` and ``pp_phi0_hi`` (the φ0 range of the quick curve), ``pp_seeds`` (its seeds, '1–3'),
    ``pp_big_phi0`` ('0.3, 0.45 and 0.6') and ``pp_big_seeds`` of the paper-size runs, ``pp_rest_ratios``
    ('0.25 and 4': the rest criteria beside ratio 1), ``pp_rest_phi0`` and ``pp_rest_seeds`` (the φ0 and
    the seeds of the rest and fixed-steps runs), and ``pp_fixed_steps``, the fixed rearrangement of the
    default protocol (``PreparationConfig.rearrange_steps``) that the ``steps`` campaign runs."""
    from ..campaign.spec import load_spec
    spec = {n: load_spec(Path(campaigns) / f"paper_size_{n}.yaml") for n in CAMPAIGNS}
    curve, big, rest, steps = (spec[n] for n in CAMPAIGNS)
    if steps.overrides.get("rearrangement") != "steps":  # a spec cannot set the step count: the default's
        raise ValueError("paper_size_steps.yaml does not run the default protocol's fixed rearrangement")
    phi = curve.grid["initial_solid_fraction"]
    return {"pp_phi0_lo": Plain(f"{min(phi):g}"), "pp_phi0_hi": Plain(f"{max(phi):g}"),
            "pp_seeds": Plain(seed_span(curve.grid["seed"])),
            "pp_big_phi0": Plain(_list(big.grid["initial_solid_fraction"])), "pp_big_seeds": Plain(seed_span(big.grid["seed"])),
            "pp_rest_ratios": Plain(_list(rest.grid["rest_speed_ratio"])),
            "pp_rest_phi0": Plain(f"{rest.overrides['initial_solid_fraction']:g}"),
            "pp_rest_seeds": Plain(seed_span(rest.grid["seed"])),
            "pp_fixed_steps": presets.PreparationConfig().rearrange_steps}


def paper_pair() -> dict:
    """The paper's void ratios of :data:`PAPER_SAMPLES` and their spread, as the chapter quotes them:
    ``pp_paper_pair`` ('0.745 and 0.792') and ``pp_paper_spread`` ('0.047')."""
    a, b = (PAPER_E[s] for s in PAPER_SAMPLES)
    return {"pp_paper_pair": Plain(f"{e_text(a)} and {e_text(b)}"), "pp_paper_spread": Plain(e_text(b - a))}


def phi0_rows(curve) -> tuple[list[list[str]], dict]:
    """The φ0 curve: a row per (φ0, sample) with the global e (seed mean ± sd), the seed means inset 2, 3
    and 4 d50, the paper's e and the responses per seed; and ``{"flow_phi0": "0.3, 0.4", "flows": True}``,
    the φ0 at which UC3 flows in some seed and whether there is one.  None and no φ0 without the file."""
    if curve is None:
        return None, {"flow_phi0": "", "flows": False}
    rows = []
    for r in ps.candidates(curve):
        for s in MONOTONIC:
            e = r["e"][s]
            rows.append([f"{r['phi0']:.2f}", s, f"{ps.seed_mean(e['global']):.4f} ± {ps.seed_sd(e['global']):.4f}",
                         f"{ps.seed_mean(e['2d50']):.4f}", f"{ps.seed_mean(e['3d50']):.4f}", f"{ps.seed_mean(e['4d50']):.4f}",
                         f"{presets.TARGET_VOID_RATIO[s]:.3f}", ps.letters(r["responses"][s])])
    flows = [f"{r['phi0']:.1f}" for r in ps.candidates(curve) if "flows" in r["responses"]["UC3"]]
    return rows, {"flow_phi0": ", ".join(flows), "flows": bool(flows)}


def phi0_curves(curve) -> dict:
    """The curve for its figure: ``phi0`` (the φ0 values), ``global`` and ``inset3`` ({sample: seed means
    of e per φ0}), ``shells`` ([(φ0, mean shell e of UC3 from the walls inward)])."""
    cands = ps.candidates(curve)
    return {"phi0": [r["phi0"] for r in cands],
            "global": {s: [ps.seed_mean(r["e"][s]["global"]) for r in cands] for s in MONOTONIC},
            "inset3": {s: [ps.seed_mean(r["e"][s]["3d50"]) for r in cands] for s in MONOTONIC},
            "shells": [(r["phi0"], ps.profile(curve, "UC3", initial_solid_fraction=r["phi0"])[0]) for r in cands]}


def at_paper_size(curve, big) -> tuple[list[list[str]] | None, dict]:
    """The φ0 preparation at 13 528 particles (seed 1) beside the quick curve: rows per (sample, φ0) of
    the global e, quick − paper-size e, the interior e inset 3 d50 and its offset, the paper's e and the
    rearrangement steps; values by glue name: ``paper_uc3_max`` (UC3's largest e and its φ0),
    ``offset_g`` (range of the global offsets), and at the lowest and highest φ0 (``lo_phi``, ``hi_phi``,
    floats) UC1's and UC3's e (``lo_uc1`` …) and their spread (``lo_spread``, ``hi_spread``).  Without the
    files: no rows, the two ranges None and the numbers NaN."""
    if curve is None or big is None:
        numbers = {f"{end}_{k}": float("nan") for end in ("lo", "hi") for k in ("phi", "uc1", "uc3", "spread")}
        return None, {"paper_uc3_max": None, "offset_g": None, **numbers}
    off_g = ps.offset_curves(curve, big, seeds=[1])
    off_i = ps.offset_curves(curve, big, var="void_ratio_interior_3d50", seeds=[1])
    rows = []
    for s in PAPER_SAMPLES:
        for k, phi in enumerate(big["initial_solid_fraction"].values):
            r = big.sel(test=s, seed=1, scale="paper", initial_solid_fraction=phi)
            rows.append([s, f"{phi:.2f}", f"{float(r['void_ratio_before_shear']):.4f}",
                         f"{off_g[s][1][k]:+.4f}", f"{float(r['void_ratio_interior_3d50']):.4f}", f"{off_i[s][1][k]:+.4f}",
                         f"{presets.TARGET_VOID_RATIO[s]:.3f}", f"{float(r['rearrangement_steps']):,.0f}"])
    g = big["void_ratio_before_shear"].sel(seed=1, scale="paper")
    uc3 = g.sel(test="UC3")
    allg = np.concatenate([off_g[s][1] for s in PAPER_SAMPLES])
    values = {"paper_uc3_max": Plain(f"{float(uc3.max()):.3f} (φ0 = {float(uc3.idxmax()):.2f})"),
              "offset_g": Plain(f"{allg.min():.3f} to {allg.max():.3f}")}
    for end, phi in (("lo", float(g["initial_solid_fraction"].min())), ("hi", float(g["initial_solid_fraction"].max()))):
        e1, e3 = (float(g.sel(test=s, initial_solid_fraction=phi)) for s in PAPER_SAMPLES)
        values.update({f"{end}_phi": phi, f"{end}_uc1": e1, f"{end}_uc3": e3, f"{end}_spread": e3 - e1})
    return rows, values


def rest_rows(curve, rest, steps) -> tuple[list[list[str]] | None, dict]:
    """The rest criterion at φ0 = 0.4: a row per (sample, criterion) with the seed-mean e and its change
    from the default ratio 1 (± standard error), for the ratios of ``rest`` and the fixed steps of
    ``steps`` (``PreparationConfig.rearrange_steps``); and ``{"rest_steps": range of the rearrangement steps under the rest criterion}``.  None
    and "–" when a file is missing."""
    if curve is None or rest is None or steps is None:
        return None, {"rest_steps": Plain("–")}
    rows = []
    for s in PAPER_SAMPLES:
        ref = curve["void_ratio_before_shear"].sel(test=s, initial_solid_fraction=0.4).values.ravel()
        cells = {"1 (default of the paper's reading)": ref}
        for ratio in rest["rest_speed_ratio"].values:
            cells[f"{ratio:g}"] = rest["void_ratio_before_shear"].sel(test=s, rest_speed_ratio=ratio).values.ravel()
        cells[f"fixed {presets.PreparationConfig().rearrange_steps} steps"] = steps["void_ratio_before_shear"].sel(test=s).values.ravel()
        for name, v in cells.items():
            d = v - ref
            rows.append([s, name, f"{np.mean(v):.4f}", f"{np.mean(d):+.4f} ± {np.std(d, ddof=1) / np.sqrt(d.size):.4f}"
                         if name[0] != "1" else "–"])
    n_rest = np.concatenate([rest["rearrangement_steps"].values.ravel(),
                             curve["rearrangement_steps"].sel(initial_solid_fraction=0.4).values.ravel()])
    return rows, {"rest_steps": Plain(f"{np.nanmin(n_rest):,.0f} to {np.nanmax(n_rest):,.0f}")}


def protocol_values() -> dict:
    """The compressions' settings of :class:`~liqdem.protocols.preparation.PreparationConfig` (its defaults)
    as the chapter quotes them: ``prep_I`` (the inertial number, '1·10⁻³'), ``prep_rate_low`` and
    ``prep_rate_high`` (the servo's largest strain rate I·√(σ_t/ρ)/d50 (1/s) at the two targets, with
    Table 1's d50 and the particle density, no density scaling; whole numbers), ``prep_stress_tol`` ('0.5 %')
    and ``prep_ufr_tol`` ('1·10⁻⁴'), the stage's end: every normal stress within the first of the target and
    the unbalanced-force ratio below the second."""
    from .model_tables import sci
    cfg = presets.PreparationConfig()
    rate = {t: cfg.inertial_number * np.sqrt(p / presets.TABLE1.density) / cfg.d50
            for t, p in (("low", cfg.p_low), ("high", cfg.p_high))}
    return {"prep_I": Plain(sci(cfg.inertial_number)), "prep_rate_low": Plain(f"{rate['low']:.0f}"),
            "prep_rate_high": Plain(f"{rate['high']:.0f}"), "prep_stress_tol": Plain(f"{100 * cfg.stress_tol:g} %"),
            "prep_ufr_tol": Plain(sci(cfg.ufr_tol))}
