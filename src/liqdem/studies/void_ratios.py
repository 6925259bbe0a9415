"""The void ratios of the book's samples: the build's, the stages that led to them, and the paper-size
ensemble's against the paper's.

Inputs: the sample files of one build (``{sample: Dataset}``, :func:`.sources.load_samples`), the
history files of the monotonic tests, and the compact ensemble file of the default configuration at
the paper's size (``book/data/beyond/paper_size_default.nc``, :func:`.ensemble.robustness` layout).
Void ratios are dimensionless; pressures in the rows are in kPa.
"""

from __future__ import annotations

import json

import numpy as np

from .. import presets
from ..packing import mass_median_diameter
from .ensemble import sample_void_ratios
from .paper_size_tables import closest_value
from .paper_values import mu_text
from .sources import MONOTONIC, preparation_stages
from .tables import Plain

STAGE_HEADER = ["sample", "stage", "steps", "p' (kPa)", "void ratio", "unbalanced force ratio", "converged"]
REACHED_HEADER = ["sample", "μ_prep (paper)", "μ_prep (used)", "cloud solid fraction", "void ratio (ours)",
                  "interior void ratio (walls)", "void ratio (paper)", "difference"]
PAPER_WALLS_HEADER = ["sample", "lever arm", "seeds", "e between the walls", "interior e", "paper", "difference",
                      "minutes per preparation (1 thread)"]
E_TOL = 0.01
"""How close the paper-size seed means must come to the paper's void ratios (the brief's ±0.01)."""


VOID_RATIO_CLAIM = "paper-void-ratios"
"""The verdict mark's claim of the preparation's box: the paper's three void ratios at its size (no claim of
:mod:`liqdem.claims`, whose claims are on the tests; a mark so that no other page can state it otherwise)."""


def headline(samples: dict, hist: dict, paper, closest: dict | None = None) -> dict:
    """The numbers of the chapter's summary box, by glue name: ``p_scale`` and ``p_n`` (scale and particles
    of the build), ``p_e_build`` (its void ratios, "e1 / e2 / e3"), ``p_e_target`` (the paper's), ``p_e_paper`` (seed means of the
    paper-size ensemble ``paper``, "–" unless all three samples are in it) and ``p_e_interior`` (of its
    interior e, "–" where it has none), ``p_n_seeds`` (seeds per sample), ``p_worst`` (largest |seed mean −
    paper's e|, a float), ``p_tol`` (the ±:data:`E_TOL` asked); ``p_mu_paper`` (the paper's μ_prep) and
    ``p_mu_used`` (the ensemble's, from its ``config_mu_prep``, "–" where not recorded); ``p_closest``, the
    closest the rows prepared with the paper's μ_prep come to its three void ratios (the smallest value of
    ``closest``, :func:`paper_size_tables.calibrated_phi0`; "–" without); and ``verdict``, the outcome of
    :data:`VOID_RATIO_CLAIM` at the paper's size ("reproduced" where ``p_worst`` is within ``p_tol``, else
    "not reproduced"; None without the ensemble), for the chapter to word and mark."""
    e_build = {s: float(samples[s].attrs["void_ratio"]) for s in samples}
    pe = sample_void_ratios(paper) if paper is not None else {}
    used = json.loads(paper.attrs.get("config_mu_prep", "{}")) if paper is not None else {}
    out = {"p_scale": Plain(hist["UC1"].attrs["scale"]), "p_n": int(samples["UC1"].attrs["n_particles"]),
           "p_e_build": Plain(" / ".join(f"{e_build[s]:.3f}" for s in MONOTONIC)),
           "p_e_target": Plain(" / ".join(f"{presets.TARGET_VOID_RATIO[s]:.3f}" for s in MONOTONIC)),
           "p_e_paper": Plain("–"), "p_e_interior": Plain("–"), "p_n_seeds": Plain("–"), "p_worst": float("nan"),
           "p_tol": Plain(f"{E_TOL:g}"),
           "p_mu_paper": Plain(" / ".join(mu_text(presets.MU_PREP[s]) for s in MONOTONIC)),
           "p_mu_used": Plain(" / ".join(" or ".join(f"{m:g}" for m in used[s]) for s in MONOTONIC)
                              if all(used.get(s) for s in MONOTONIC) else "–"),
           "p_closest": closest_value(closest)}
    if len(pe) == len(MONOTONIC):
        means = {s: float(np.mean(pe[s][1])) for s in MONOTONIC}
        inner = {s: float(np.mean(pe[s][2])) for s in MONOTONIC}
        worst = max(abs(means[s] - presets.TARGET_VOID_RATIO[s]) for s in means)
        ok = worst <= E_TOL
        out.update(p_e_paper=Plain(" / ".join(f"{means[s]:.3f}" for s in MONOTONIC)),
                   p_e_interior=Plain(" / ".join(f"{inner[s]:.3f}" for s in MONOTONIC)
                                      if all(np.isfinite(v) for v in inner.values()) else "–"),
                   p_n_seeds=Plain(" / ".join(map(str, sorted({len(pe[s][0]) for s in MONOTONIC})))),
                   p_worst=worst)
        return {"values": out, "verdict": "reproduced" if ok else "not reproduced"}
    return {"values": out, "verdict": None}


def stage_rows(samples: dict) -> list[list[str]]:
    """One row per sample and preparation stage: sample, stage, steps, p′ (kPa, 2 decimals), void ratio,
    unbalanced-force ratio and whether the stage converged ("yes" / "NO")."""
    return [[s, st["name"], st["steps"], f"{st['p'] / 1e3:.2f}", f"{st['void_ratio']:.4f}",
             f"{st['unbalanced_force_ratio']:.1e}", "yes" if st["converged"] else "NO"]
            for s, ds in samples.items() for st in preparation_stages(ds)]


def interior_void_ratio(sample) -> float:
    """The void ratio of a walled sample's interior (its measure's ``void_ratio_interior``); NaN for a
    periodic cell."""
    from ..state_file import from_dataset
    return float(getattr(from_dataset(sample).measure(), "void_ratio_interior", float("nan")))


def reached(samples: dict, hist: dict) -> tuple[list[list[str]], dict]:
    """The void ratios reached, as (rows, glue values).  A row per sample: the paper's μ_prep, the μ_prep
    and cloud solid fraction used, our global and interior void ratio (4 decimals, "–" where the cell is
    periodic), the paper's and the difference.  Values: ``e_<s>`` and ``de_<s>`` (floats), ``n_particles``,
    ``prep_boundary`` (boundary of the last sample), ``prep_lever_arm`` (UC1's rolling lever arm),
    ``scale``, and the seeds and scale of that row's μ_prep calibration (``prep_cal_seeds``, how many, None,
    and ``prep_cal_scale``, "–", where the row has none; from :data:`liqdem.presets.CALIBRATIONS`)."""
    target = presets.TARGET_VOID_RATIO
    rows, values = [], {}
    for s, ds in samples.items():
        e = float(ds.attrs["void_ratio"])
        used = json.loads(ds.attrs["preparation_key"])["preparation"]
        e_int = interior_void_ratio(ds)
        rows.append([s, mu_text(presets.MU_PREP[s]), f"{used['mu_prep']:.4g}", f"{used['initial_solid_fraction']:.2f}",
                     f"{e:.4f}", "–" if np.isnan(e_int) else f"{e_int:.4f}", f"{target[s]:.3f}", f"{e - target[s]:+.4f}"])
        values[f"e_{s}"] = e
        values[f"de_{s}"] = e - target[s]
    values["n_particles"] = int(samples["UC1"].attrs["n_particles"])
    values["prep_boundary"] = Plain(used.get("boundary", "periodic"))
    values["prep_lever_arm"] = Plain(json.loads(samples["UC1"].attrs["preparation_key"])["material"]["rolling"]["lever_arm"])
    values["scale"] = Plain(str(hist["UC1"].attrs["scale"]))
    cal = presets.CALIBRATIONS.get((str(values["prep_boundary"]), str(values["prep_lever_arm"])))
    values["prep_cal_seeds"] = len(cal["row"]["seeds"]) if cal else None
    values["prep_cal_scale"] = Plain(cal["row"]["scale"] if cal else "–")
    return rows, values


def compressions(samples: dict) -> dict:
    """{sample: [(stage name, void ratio)] of its last two stages, the two compressions}."""
    return {s: [(st["name"], st["void_ratio"]) for st in preparation_stages(ds)[-2:]] for s, ds in samples.items()}


def mass_passing(sample) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(diameters sorted (m), fraction of the mass passing (0–1), fraction of the number passing) of a
    sample's grains."""
    d = np.sort(2 * sample["radius"].values)
    return d, np.cumsum(d ** 3) / np.sum(d ** 3), np.arange(1, d.size + 1) / d.size


def mass_medians(samples: dict) -> dict:
    """``{d50_<s>: mass-median diameter (mm)}`` of each sample."""
    return {f"d50_{s}": mass_median_diameter(2 * ds["radius"].values) * 1e3 for s, ds in samples.items()}


def paper_walls_seeds(checks) -> int | None:
    """How many seeds the walled samples at the paper's size of ``preparation_checks.nc`` ran; None without
    the file or the group."""
    if checks is None or not np.any(checks["group"].values == "paper_walls"):
        return None
    return len(set(checks["seed"].values[checks["group"].values == "paper_walls"].tolist()))


def paper_walls_rows(checks) -> list[list[str]] | None:
    """The walled samples at the paper's size of ``preparation_checks.nc`` (group ``paper_walls``), one row
    per lever arm and sample: seeds, mean [min–max] global e, mean interior e, the paper's e, the
    difference of the means and the minutes per preparation (1 thread); None when the file or the group
    is missing."""
    if checks is None or not np.any(checks["group"].values == "paper_walls"):
        return None
    pw = checks.isel(run=np.nonzero(checks["group"].values == "paper_walls")[0])
    arms = [a for a in ("contact_radius", "overlap", "length", "radius") if a in set(pw["lever_arm"].values)]
    rows = []
    for arm, s in ((a, s) for a in arms for s in MONOTONIC):
        sel = (pw["sample"].values == s) & (pw["lever_arm"].values == arm)
        e_g, e_i = pw["void_ratio"].values[sel], pw["void_ratio_interior"].values[sel]
        if e_g.size:
            rows.append([s, arm, ", ".join(str(int(x)) for x in pw["seed"].values[sel]),
                         f"{e_g.mean():.4f} [{e_g.min():.4f}–{e_g.max():.4f}]", f"{e_i.mean():.4f}",
                         f"{presets.TARGET_VOID_RATIO[s]:.3f}", f"{e_g.mean() - presets.TARGET_VOID_RATIO[s]:+.4f}",
                         f"{np.mean(pw['preparation_wall_s'].values[sel]) / 60:.1f}"])
    return rows
