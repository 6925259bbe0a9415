"""The numbers and tables of the model chapter: the lever arm of the ``contact_radius`` reading at the
start of shearing, the model-form study's summary (:mod:`liqdem.studies.study`), and the calibrated rows
(the records of :mod:`liqdem.studies.seed_calibration` and their samples at the paper's size).

Lengths are returned in units of R* = d50/4 (the R* of two grains of diameter d50), forces in mN,
stresses in kPa; void ratios are dimensionless.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from ..claims.responses import classified_by_another
from ..paper import ROLLING_LENGTH, TABLE1
from ..presets import MU_PREP
from ..params import Material
from . import study
from .ensemble import sample_void_ratios
from .tables import number
from .figures import Plain


def contact_radius_lever(uc1: xr.Dataset) -> dict:
    """The ``contact_radius`` lever arm L_r = μ_r a at the start of UC1's shear, for two grains of diameter
    d50 carrying the mean normal force ⟨f_n⟩ of the first snapshot.

    With R* = d50/4 the Hertz overlap is δ = (3⟨f_n⟩ / (4 E* √R*))^(2/3) and the contact radius a = √(R*δ).
    Returns ``fn0_mN`` (⟨f_n⟩, mN), ``p0_kPa`` (p′ before shear), ``a_over_R`` (a/R*), ``delta_over_R``,
    ``lr_over_R`` (μ_r a/R*), ``lr_over_Rg`` (μ_r a in grain radii, d50/2), ``ratio_radius`` (the
    ``radius`` reading's μ_r R* over μ_r a) and ``length_over_R`` (the ``length`` reading's fixed L_r in R*)."""
    fn0 = float(uc1["contact_normal_force"].values[: int(uc1["snapshot_offset"].values[1])].mean())
    rstar = TABLE1.d50 / 4
    delta = (3 * fn0 / (4 * Material().effective_modulus * math.sqrt(rstar))) ** (2 / 3)
    a = math.sqrt(rstar * delta)
    mu_r = TABLE1.rolling_resistance_coefficient
    return {"fn0_mN": fn0 * 1e3, "p0_kPa": float(uc1.attrs["p0"]) / 1e3, "a_over_R": a / rstar,
            "lr_over_R": mu_r * a / rstar, "delta_over_R": delta / rstar, "lr_over_Rg": mu_r * a / (2 * rstar),
            "ratio_radius": mu_r * rstar / (mu_r * a), "length_over_R": ROLLING_LENGTH / rstar}


def _listing(rows: list[dict], key: str) -> list[dict]:
    return [{"name": study.name(r), "k": r[key][0], "n": r[key][1]} for r in rows]


def model_form_values(study_rows: list[dict]) -> dict:
    """The model-form study's summary: ``mf_rows_done`` and ``mf_rows_complete`` (:func:`study.counts`) of
    ``mf_rows_total`` (boundaries × readings), ``mf_best`` and ``mf_best_distance`` (the :func:`study.closest`
    row and its distance; None / '–' without one), ``mf_nl_rows`` and ``mf_resp_rows`` (the rows of
    :func:`study.best_on_n_l` and :func:`study.best_on_responses`, each {"name", "k", "n"}: k of n met, for
    the chapter to list, :func:`liqdem.studies.tables.listing`),
    and ``mf_rows_total_words`` ('six'); whether that row is today's default and which rows come near the
    paper's e: :func:`default_and_near`."""
    done, complete = study.counts(study_rows)
    best = study.closest(study_rows)
    return {"mf_rows_done": done, "mf_rows_complete": complete,
            "mf_rows_total": len(study.BOUNDARIES) * len(study.STUDY_LEVER_ARMS),
            "mf_rows_total_words": Plain(number(len(study.BOUNDARIES) * len(study.STUDY_LEVER_ARMS))),
            "mf_best": None if best is None else Plain(study.name(best)),
            "mf_best_distance": Plain("–" if best is None else f"{best['distance']:.3f}"),
            "mf_nl_rows": _listing(study.best_on_n_l(study_rows), "n_l_within"),
            "mf_resp_rows": _listing(study.best_on_responses(study_rows), "response_matches")}


def default_and_near(study_rows: list[dict]) -> dict:
    """``best_is_default``: whether the :func:`study.closest` row is today's ``default`` (boundary / reading;
    None without a closest row); ``near``: the rows whose every sample's seed-mean e (at the size its
    distance is measured) lies within ``e_tol`` (the rule's tolerance) of the paper's."""
    from .. import presets
    from .paper_size import E_TOL, PAPER_E
    best = study.closest(study_rows)
    default = f"{presets.DEFAULT_BOUNDARY} / {presets.ROLLING_LEVER_ARM}"
    near = [study.name(r) for r in study_rows if r.get("e_mean_for_distance")
            and all(abs(r["e_mean_for_distance"][s] - PAPER_E[s]) <= E_TOL for s in PAPER_E)]
    return {"best_is_default": None if best is None else study.name(best) == default, "default": default,
            "near": near, "e_tol": E_TOL}


def e_scatter(quick: xr.Dataset, paper: xr.Dataset | None) -> dict:
    """The standard deviation of e before shear between the seeds (ddof 1), lowest–highest over the three
    samples: ``e_sd_quick`` of the robustness campaign, ``e_sd_paper`` of the default's paper-size ensemble
    ('–' without it), three decimals."""
    def span(ds):
        if ds is None:
            return "–"
        sd = [float(ds["void_ratio_before_shear"].sel(test_all=t).std(ddof=1)) for t in ("UC1", "UC2", "UC3")]
        return f"{min(sd):.3f}–{max(sd):.3f}"
    return {"e_sd_quick": Plain(span(quick)), "e_sd_paper": Plain(span(paper))}


def classified_earlier(beyond) -> dict[str, str]:
    """{file name: the classifier it names} of the model-form files whose responses were classified by
    another rule than today's (:func:`liqdem.claims.responses.classified_by_another`)."""
    return {f.name: c for f in sorted(Path(beyond).glob("model_form_*.nc"))
            if (c := classified_by_another(xr.load_dataset(f)))}


def calibration_rows(rec: dict, default: dict | None = None) -> list[list[str]]:
    """Rows (sample, the paper's μ_prep, [the default row's calibrated μ_prep,] the calibrated μ_prep, the seed
    mean of e, the target e, 'yes' / 'NO' within the tolerance) of a calibration record; ``default`` (the
    default row's record) adds its μ_prep beside this one's."""
    return [[s, f"{MU_PREP[s]:.2f}"] + ([f"{default['samples'][s]['mu_prep']:.4f}"] if default else [])
            + [f"{r['mu_prep']:.4f}", f"{r['e']:.4f}", f"{r['target_e']:.4f}", "yes" if r["within_tol"] else "NO"]
            for s, r in rec["samples"].items()]


def calibrated_at_paper_size(checks: xr.Dataset | None, paper: xr.Dataset | None) -> tuple[str | None, dict]:
    """The calibrated default's samples at the paper's size: (source, {sample: (seeds, global e, interior e)}),
    from the ``paper_default`` group of the preparation checks (source ``"checks"``) or else from the
    default's paper-size ensemble (``"ensemble"``, :func:`~liqdem.studies.ensemble.sample_void_ratios`);
    (None, {}) without either."""
    if checks is not None and np.any(checks["group"].values == "paper_default"):
        d = checks.isel(run=np.nonzero(checks["group"].values == "paper_default")[0])
        return "checks", {s: (d["seed"].values[sel].astype(int), d["void_ratio"].values[sel].astype(float),
                              d["void_ratio_interior"].values[sel].astype(float))
                          for s in study.SAMPLES if (sel := d["sample"].values == s).any()}
    if paper is not None:
        return "ensemble", sample_void_ratios(paper)
    return None, {}


def paper_size_rows(at_paper: dict) -> list[list[str]]:
    """Rows (sample, seeds, mean and range of the global e, mean interior e or '–', the paper's e, mean −
    paper) of :func:`calibrated_at_paper_size`'s samples."""
    return [[s, ", ".join(str(k) for k in seeds), f"{eg.mean():.4f}", f"{eg.min():.4f}–{eg.max():.4f}",
             f"{np.nanmean(ei):.4f}" if np.isfinite(ei).any() else "–", f"{study.PAPER_E[s]:.3f}",
             f"{eg.mean() - study.PAPER_E[s]:+.4f}"] for s, (seeds, eg, ei) in at_paper.items()]


def interior_shift(rec: dict, at_paper: dict) -> str:
    """The interior e of each calibrated sample, seed mean at quick scale → at the paper's size
    ('UC1 0.690 → 0.685; …'); '' where neither size has one."""
    out = []
    for s, (_, _, ei) in at_paper.items():
        quick = rec["samples"][s].get("e_interior")
        if np.isfinite(ei).any() and quick is not None:
            out.append(f"{s} {quick:.3f} → {np.nanmean(ei):.3f}")
    return "; ".join(out)


def calibrated_table(study_rows: list[dict]) -> tuple[list[list[str]], list[str]]:
    """(rows, header) of :func:`study.table_rows` for calibrated rows: without the distance to the paper's e
    (matched by construction) and the order of the samples per seed, up to the responses as the paper's."""
    k = study.TABLE_HEADER.index("distance to the paper's e")
    return ([t[:k] + t[k + 1:k + 2] for t in study.table_rows(study_rows)],
            study.TABLE_HEADER[:k] + study.TABLE_HEADER[k + 1:k + 2])


def sci(x: float) -> str:
    """A number as the chapter writes a power of ten: 5·10⁻² (one significant digit)."""
    m, e = f"{x:.0e}".split("e")
    sup = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    return f"{m}·10{str(int(e)).translate(sup)}"


def knob_values(lever: dict) -> dict:
    """The numbers of the model chapter's text on the rolling limit and the time step: ``s_length``, the
    factor s that gives the ``contact_radius`` reading the yield rotation of the ``length`` reading (their
    lever arms' ratio at the start of shear, :func:`contact_radius_lever`), ``s_lo`` / ``s_hi`` (the range
    the knob supports, :mod:`liqdem.knobs`), ``theta_radius_rstar`` (θ_y of ``radius`` with R*², pruned as
    locked rolling, :func:`paper_size.yield_rotation`), ``dt_fraction`` and ``wall_servo_gain`` (the
    defaults of :class:`~liqdem.params.Integration` and :class:`~liqdem.protocols.preparation.PreparationConfig`)."""
    from .. import knobs
    from ..params import Integration
    from ..protocols.preparation import PreparationConfig
    from .paper_size import yield_rotation
    lo, hi = knobs.get("rolling_limit_scale").supported
    return {"s_length": Plain(f"{lever['length_over_R'] / lever['lr_over_R']:.1f}"), "s_lo": Plain(f"{lo:g}"),
            "s_hi": Plain(f"{hi:g}"), "theta_radius_rstar": Plain(sci(yield_rotation("radius", "r_star"))),
            "dt_fraction": Plain(f"{Integration().dt_fraction:g}"),
            "wall_servo_gain": Plain(f"{PreparationConfig().wall_servo_gain:g}")}


def dt_tried(beyond) -> dict:
    """What the time-step check of the performance chapter found for the factors other than the default's,
    from the files of ``beyond``: a factor is the same as the default when :func:`dt_check.compare` finds it
    safe on ``dt_convergence.nc`` and, where the pooled UC3 seeds are there (``size.nc``,
    ``dt_convergence_size.nc``, ``dt_convergence_uc3.nc``), the fraction of seeds that flow does not move
    beyond its tolerance (:func:`dt_check.count_shift`).  Returns ``tried`` (the factors, as written:
    ['0.3', '0.4']), ``same`` (those found the same) and ``case``: "not-run" (no dt_convergence.nc),
    "unfinished" (a factor not complete), "none-same" or "some-same"."""
    from . import dt_check
    beyond = Path(beyond)
    if not (beyond / "dt_convergence.nc").exists():
        return {"tried": [], "same": [], "case": "not-run"}
    dt = xr.load_dataset(beyond / "dt_convergence.nc")
    got = [c for c in dt_check.compare(dt_check.rows(dt)) if not np.isclose(c["dt_fraction"], dt_check.REFERENCE)]
    pool = [beyond / f for f in ("size.nc", "dt_convergence_size.nc", "dt_convergence_uc3.nc")]
    flows = {}
    if all(f.exists() for f in pool):
        pooled = dt_check.pooled_responses("UC3", [xr.load_dataset(f) for f in pool] + [dt])
        flows = {r["dt_fraction"]: r["within"] for r in dt_check.count_shift(pooled, "flows")}
    same = {c["dt_fraction"]: None if c["safe"] is None else bool(c["safe"] and flows.get(c["dt_fraction"], True) is not False)
            for c in got}
    case = "unfinished" if None in same.values() else "some-same" if any(same.values()) else "none-same"
    return {"tried": [f"{f:g}" for f in same], "same": [f"{f:g}" for f, v in same.items() if v], "case": case}


def seed_values(study_rows: list[dict], calibrations: dict, calibrated_rows: list[dict]) -> dict:
    """The seeds the model chapter's sentences name: ``mf_seeds`` (the model-form rows'), ``cal_nseeds`` and
    ``cal_seeds`` (the default row's calibration record), ``len_seeds`` (the ``length`` row's record) and
    ``calrows_seeds`` (the calibrated rows' tests), '1–3' / 'three'."""
    from .. import presets
    from .tables import number
    from .figures import seed_span
    rec = calibrations[(presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)]["row"]["seeds"]
    return {"mf_seeds": Plain(seed_span([s for r in study_rows for s in r.get("seeds", [])])),
            "cal_nseeds": Plain(number(len(rec))), "cal_seeds": Plain(seed_span(rec)),
            "len_seeds": Plain(seed_span(calibrations[("walls", "length")]["row"]["seeds"])),
            "calrows_seeds": Plain(seed_span([s for r in calibrated_rows for s in r.get("seeds", [])]))}
