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
from .tables import Plain, and_list, seed_span

PHI0_HEADER = ["φ0", "sample", "global e (mean ± sd)", "inset 2 d50", "inset 3 d50", "inset 4 d50", "the paper",
               "responses per seed"]
PAPER_HEADER = ["sample", "φ0", "global e, {n}", "quick − {n}", "inset 3 d50, {n}", "quick − {n} ",
                "the paper", "rearrangement steps"]
"""The header of :func:`at_paper_size`'s rows, ``{n}`` the paper-size runs' particles (:func:`paper_header`)."""
REST_HEADER = ["sample", "rest criterion (rms speed / walls' speed)", "e ({seeds})",
               "change from ratio 1 (± s.e.)"]
"""The header of :func:`rest_rows`, ``{seeds}`` the seeds its means are over (:func:`rest_header`)."""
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


def phi0_profile(curve) -> dict:
    """How flat the φ0 curve's interior is and how far the global e lies above it, per φ0 of the curve,
    by glue name: ``pp_phi0_all`` ('0.3, 0.4, 0.5 and 0.6'), ``pp_inset_spreads`` (the largest over the
    samples of the range of the seed-mean e inset 2, 3 and 4 d50, three decimals, 'a, b, c and d'),
    ``pp_flat_phi0`` (the φ0 of the smallest of those ranges), ``pp_wall_gaps`` (the largest over the
    samples of the seed-mean global e − the one inset 3 d50) and ``pp_dense_shell``, where the densest
    shell of each sample lies at the lowest φ0, in d50 from the walls ('2–3': shells of 1 d50, the wall
    shell left out); "–" without the file."""
    if curve is None:
        return {k: Plain("–") for k in ("pp_phi0_all", "pp_inset_spreads", "pp_flat_phi0", "pp_wall_gaps",
                                        "pp_dense_shell")}
    cands = ps.candidates(curve)
    spreads, gaps = [], []
    for r in cands:
        insets = {s: [ps.seed_mean(e[k]) for k in ("2d50", "3d50", "4d50")] for s, e in r["e"].items()}
        spreads.append(max(max(v) - min(v) for v in insets.values()))
        gaps.append(max(ps.seed_mean(e["global"]) - ps.seed_mean(e["3d50"]) for e in r["e"].values()))
    return {"pp_phi0_all": Plain(_list(r["phi0"] for r in cands)),
            "pp_inset_spreads": Plain(and_list(f"{x:.3f}" for x in spreads)),
            "pp_flat_phi0": Plain(f"{cands[int(np.argmin(spreads))]['phi0']:g}"),
            "pp_dense_shell": Plain(_dense_shell(curve, cands[0]["phi0"], list(cands[0]["e"]))),
            "pp_wall_gaps": Plain(and_list(f"{x:.3f}" for x in gaps))}


def _dense_shell(curve, phi0: float, samples) -> str:
    """'a–b': the span in d50 from the walls of the densest shell (after the wall shell) of each sample at ``phi0``."""
    shells = curve["shell"].values
    dense = [int(shells[1 + np.nanargmin(ps.profile(curve, s, initial_solid_fraction=phi0)[0][1:])]) for s in samples]
    return f"{min(dense) - 1}–{max(dense)}"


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


def paper_header(big) -> list[str]:
    """:data:`PAPER_HEADER` with the particles of the paper-size runs ``big`` (as the book writes them;
    '–' without the file)."""
    from .status_tables import particles
    n = "–" if big is None else particles(int(np.nanmax(big["n_particles"].values)))
    return [h.format(n=n) for h in PAPER_HEADER]


def rest_header(curve, rest, steps) -> list[str]:
    """:data:`REST_HEADER` with the seeds of :func:`rest_rows`' means: 'mean of 3 seeds' where the three
    files have the same seeds, 'seed mean' otherwise."""
    got = [tuple(int(s) for s in ds["seed"].values) for ds in (curve, rest, steps) if ds is not None]
    n = len(got[0]) if got and len(set(got)) == 1 else None
    return [h.format(seeds="seed mean" if n is None else f"mean of {n} seed{'s' if n != 1 else ''}") for h in REST_HEADER]


def rest_phi0(rest) -> float:
    """The φ0 the rest campaign ran at (its spec's override)."""
    import json
    return float(json.loads(rest.attrs["campaign_spec"])["overrides"]["initial_solid_fraction"])


def rest_rows(curve, rest, steps) -> tuple[list[list[str]] | None, dict]:
    """The rest criterion at the φ0 of ``rest`` (:func:`rest_phi0`): a row per (sample, criterion) with the seed-mean e and its change
    from the default ratio 1 (± standard error), for the ratios of ``rest`` and the fixed steps of
    ``steps`` (``PreparationConfig.rearrange_steps``); and ``{"rest_steps": range of the rearrangement steps under the rest criterion}``.  None
    and "–" when a file is missing."""
    if curve is None or rest is None or steps is None:
        return None, {"rest_steps": Plain("–")}
    rows, phi = [], rest_phi0(rest)
    for s in PAPER_SAMPLES:
        ref = curve["void_ratio_before_shear"].sel(test=s, initial_solid_fraction=phi).values.ravel()
        cells = {"1 (default of the paper's reading)": ref}
        for ratio in rest["rest_speed_ratio"].values:
            cells[f"{ratio:g}"] = rest["void_ratio_before_shear"].sel(test=s, rest_speed_ratio=ratio).values.ravel()
        cells[f"fixed {presets.PreparationConfig().rearrange_steps} steps"] = steps["void_ratio_before_shear"].sel(test=s).values.ravel()
        for name, v in cells.items():
            d = v - ref
            rows.append([s, name, f"{np.mean(v):.4f}", f"{np.mean(d):+.4f} ± {np.std(d, ddof=1) / np.sqrt(d.size):.4f}"
                         if name[0] != "1" else "–"])
    n_rest = np.concatenate([rest["rearrangement_steps"].values.ravel(),
                             curve["rearrangement_steps"].sel(initial_solid_fraction=phi).values.ravel()])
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
