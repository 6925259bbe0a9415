"""Calibration of μ_prep for one row of the model-form study, on a seed ensemble.

The model chapter's rule: if no row of the study comes within ±0.01 of the paper's void
ratios with the paper's μ_prep, the chosen row's μ_prep is calibrated, on at least three seeds at
``quick`` scale.  A *row* is a boundary (``periodic`` or ``walls``) and a reading of the rolling
lever arm; its preparation is the study's (cloud solid fraction 0.45, the protocol's inertial number).

What is matched is the **seed mean** of the void ratio at 100 kPa: one packing is one draw of a
chaotic system, so a single seed's e is not a property of μ_prep.  The search is the safeguarded
secant of :func:`_propose` (regula falsi inside a bracket, bounded extrapolation
outside one) on μ_prep ∈ [0, 0.32], run for the three samples in lock step: each iteration proposes
one μ_prep per sample still outside ``tol`` and prepares every (μ_prep, seed) of the iteration in
parallel; all evaluations are shared among the samples (same cloud, same seeds).

Targets: the paper's e (0.745 / 0.783 / 0.792) plus an optional offset per sample.  A walled row is
judged at the paper's size, where the wall zone is a smaller share of the box than at quick scale;
its quick-scale targets are the paper's e plus the *size offset* (quick − paper-scale global e,
measured with the paper's μ_prep on the same seeds: :func:`size_offsets`), which the record keeps
beside the targets.  The calibrated μ_prep is then to be checked at the paper's size.

Samples go to ``--samples`` (shared with the study's campaigns, named by their preparation, so the
paper-μ_prep samples the study made are reused); the record (JSON) to ``--out``.  Run::

    python -m liqdem.studies.seed_calibration --boundary walls --lever-arm contact_radius --seeds 1,2,3 \\
        --target-offsets auto --workers 2
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..paper import TABLE1
from ..presets import STUDY_CLOUD  # the cloud of book/campaigns/model_form_*.yaml

SAMPLES = ("UC1", "UC2", "UC3")

MU_MAX = TABLE1.friction
"""Upper bound of μ_prep (1): the paper raises μ to 0.32 after the 20 kPa stage."""

DE_DMU = 0.9
"""Typical de/dμ_prep (1) with the dilute cloud (ci: e = 0.69 / 0.87 at μ_prep = 0.10 / 0.32)."""

MAX_STEP = 0.03
"""Largest μ_prep step (1) of an extrapolation outside a bracket."""


@dataclass(frozen=True)
class Row:
    """The configuration calibrated: boundary, lever-arm reading, scale, seeds and cloud."""

    boundary: str = "periodic"
    lever_arm: str = "contact_radius"
    scale: str = "quick"
    seeds: tuple = (1, 2, 3)
    initial_solid_fraction: float = STUDY_CLOUD


def _measured(sample_file, mu: float, seed: int) -> dict:
    """e and interior e at 100 kPa of one prepared sample file."""
    from ..state_file import from_dataset
    from ..schema import open_checked
    ds, problems = open_checked(sample_file, "sample")
    if ds is None or problems:
        raise ValueError(f"{sample_file}: {problems[0] if problems else 'not a sample file'}")
    m = from_dataset(ds).measure()
    return {"mu_prep": float(mu), "seed": int(seed), "e": float(m.void_ratio),
            "e_interior": float(getattr(m, "void_ratio_interior", float("nan"))),
            "converged": bool(int(ds.attrs.get("preparation_converged", 1))),
            "wall_s": float(ds.attrs.get("preparation_wall_s", 0.0)), "file": Path(sample_file).name}


def case_kwargs(row: Row, sample: str, seed: int, mu_prep: float) -> dict:
    """The arguments of :func:`liqdem.presets.case` preparing ``sample``'s label with ``mu_prep`` on ``row``."""
    return {"test_id": sample, "scale": row.scale, "seed": int(seed), "mu_prep": float(mu_prep),
            "mu_prep_source": "paper", "initial_solid_fraction": row.initial_solid_fraction,
            "boundary": row.boundary, "lever_arm": row.lever_arm}


def evaluate(row: Row, jobs: dict, samples_dir, workers: int = 2, quiet: bool = True) -> list[dict]:
    """Prepare every seed of ``row`` at each μ_prep of ``jobs`` ({μ_prep: sample label}) on the campaign
    runner (:func:`liqdem.campaign.prepare_samples`: Dask, ``workers`` processes; the samples named by their
    preparation in ``samples_dir`` and reused); returns one point per μ_prep: ``e`` is the seed mean,
    ``e_seeds`` the draws.  Raises RuntimeError if a preparation failed."""
    from ..campaign import prepare_samples
    tasks = [(mu, seed, case_kwargs(row, label, seed, mu)) for mu, label in jobs.items() for seed in row.seeds]
    done = prepare_samples([kw for *_, kw in tasks], samples_dir, workers=workers, quiet=quiet,
                           desc=f"mu_prep {row.boundary}/{row.lever_arm}")
    failed = sorted({e for _, e in done if e})
    if failed:
        raise RuntimeError("; ".join(failed))
    res = [_measured(f, mu, seed) for (mu, seed, _), (f, _) in zip(tasks, done)]
    out = []
    for mu in jobs:
        r = [x for x in res if x["mu_prep"] == float(mu)]
        e = np.array([x["e"] for x in r])
        ei = np.array([x["e_interior"] for x in r])
        out.append({"mu_prep": float(mu), "e": float(e.mean()), "e_std": float(e.std(ddof=1)) if e.size > 1 else 0.0,
                    "e_seeds": [float(x) for x in e], "e_interior": float(ei.mean()) if np.isfinite(ei).all() else None,
                    "seeds": [x["seed"] for x in r], "converged": all(x["converged"] for x in r),
                    "wall_s": float(sum(x["wall_s"] for x in r)), "files": [x["file"] for x in r]})
    return out


def _propose(points, target, lo, hi):
    """Next μ_prep: secant through the bracketing points (or the two nearest), kept inside [lo, hi]."""
    below = [r for r in points if r["e"] < target]
    above = [r for r in points if r["e"] > target]
    if below and above:
        a = max(below, key=lambda r: r["mu_prep"])
        b = min(above, key=lambda r: r["mu_prep"])
    else:
        near = sorted(points, key=lambda r: abs(r["e"] - target))[:2]
        if len(near) < 2:
            return float(np.clip(near[0]["mu_prep"] + (target - near[0]["e"]) / DE_DMU, lo, hi))
        a, b = sorted(near, key=lambda r: r["mu_prep"])
    slope = (b["e"] - a["e"]) / (b["mu_prep"] - a["mu_prep"]) if b["mu_prep"] != a["mu_prep"] else 0.0
    if below and above:  # regula falsi: stay strictly inside the bracket, else bisect
        ma, mb = a["mu_prep"], b["mu_prep"]
        x = ma + (target - a["e"]) / slope if slope > 0 else 0.5 * (ma + mb)
        if not (ma + 0.05 * (mb - ma) < x < mb - 0.05 * (mb - ma)):
            x = 0.5 * (ma + mb)
    else:  # extrapolate with a positive slope no smaller than half the typical one, step ≤ MAX_STEP
        ref = near[0]
        x = ref["mu_prep"] + (target - ref["e"]) / max(slope, 0.5 * DE_DMU)
        x = float(np.clip(x, ref["mu_prep"] - MAX_STEP, ref["mu_prep"] + MAX_STEP))
    return float(np.clip(round(x, 4), lo, hi))


def calibrate(row: Row, targets: dict, samples_dir, tol: float = 0.005, max_iter: int = 6,
              start: dict | None = None, lo: float = 0.0, hi: float | None = None, workers: int = 2,
              log=print) -> dict:
    """μ_prep ∈ [lo, hi] whose seed-mean e lies within ``tol`` of each target (``targets``: sample → e).

    ``start`` maps sample → first μ_prep (default: the paper's).  Returns the record's core:
    {"evaluations": [points sorted by μ_prep], "samples": {sample: {target_e, mu_prep, e, e_seeds,
    within_tol, ...}}, "iterations": n}."""
    from .. import presets
    hi = MU_MAX if hi is None else hi
    start = dict(start or presets.MU_PREP)
    pts: list[dict] = []

    def known(mu):
        return any(abs(p["mu_prep"] - mu) < 1e-9 for p in pts)

    def hit(s):
        return any(abs(p["e"] - targets[s]) <= tol for p in pts)

    def run(jobs):
        jobs = {mu: lab for mu, lab in jobs.items() if not known(mu)}
        if jobs:
            new = evaluate(row, jobs, samples_dir, workers)
            for p in new:
                log(f"  [{row.boundary}/{row.lever_arm}] mu_prep={p['mu_prep']:.4f} -> e = {p['e']:.4f} "
                    f"(seeds {', '.join(f'{x:.4f}' for x in p['e_seeds'])})")
            pts.extend(new)

    run({float(start[s]): s for s in targets})
    it, stuck = 0, set()
    while it < max_iter:
        todo = [s for s in targets if not hit(s) and s not in stuck]
        if not todo:
            break
        jobs = {}
        for s in todo:
            x = _propose(pts, targets[s], lo, hi)
            if known(x):                  # at a bound already tried: the target is out of reach
                stuck.add(s)
            elif x not in jobs:           # (a μ_prep proposed for two samples is prepared once)
                jobs[x] = s
        if not jobs:
            break
        run(jobs)
        it += 1
    samples = {}
    for s, target in targets.items():
        best = min(pts, key=lambda p: abs(p["e"] - target))
        samples[s] = {"target_e": float(target), "mu_prep": best["mu_prep"], "e": best["e"], "e_std": best["e_std"],
                      "e_seeds": best["e_seeds"], "e_interior": best["e_interior"],
                      "within_tol": bool(abs(best["e"] - target) <= tol), "converged": best["converged"]}
        log(f"  [{row.boundary}/{row.lever_arm}] {s}: target {target:.4f} -> mu_prep = {best['mu_prep']:.4f}, "
            f"e = {best['e']:.4f}")
    return {"evaluations": sorted(({k: v for k, v in p.items() if k != "files"} for p in pts),
                                  key=lambda p: p["mu_prep"]),
            "samples": samples, "iterations": it}


def size_offsets(study_ds, checks, lever_arm: str = "contact_radius") -> dict:
    """Per sample, mean quick-scale walled e − mean paper-scale walled e, both with the paper's μ_prep
    (``study_ds``: :func:`liqdem.studies.study.load`; ``checks``: ``preparation_checks.nc``), over the seeds both
    have.  The wall zone's share of the box shrinks with size, so this is positive."""
    return {s: float(np.mean([q - p for q, p in pairs.values()]))
            for s, pairs in _offset_pairs(study_ds, checks, lever_arm).items()}


def size_offset_seeds(study_ds, checks, lever_arm: str = "contact_radius") -> list[int]:
    """The seeds :func:`size_offsets` averages over (those of any sample), sorted."""
    return sorted({k for pairs in _offset_pairs(study_ds, checks, lever_arm).values() for k in pairs})


def _offset_pairs(study_ds, checks, lever_arm: str) -> dict[str, dict[int, tuple[float, float]]]:
    """{sample: {seed: (quick-scale walled e, paper-scale walled e)}} over the seeds both have."""
    from .study import paper_scale_walls
    pw = paper_scale_walls(checks).get(lever_arm, {})
    if lever_arm not in study_ds["lever_arm"].values or not pw:
        raise ValueError(f"size offsets of lever_arm={lever_arm!r} need its quick walled row and its paper-scale "
                         "walled samples (python -m liqdem.studies.preparation_checks)")
    sel = checks["group"].values == "paper_walls"
    out = {}
    for s in SAMPLES:
        seeds_paper = [int(k) for k, smp, arm in zip(checks["seed"].values[sel], checks["sample"].values[sel],
                                                     checks["lever_arm"].values[sel]) if smp == s and arm == lever_arm]
        r = study_ds.sel(boundary="walls", lever_arm=lever_arm, test=s)
        quick = {int(k): float(e) for k, e, st in zip(r["seed"].values, r["void_ratio_before_shear"].values,
                                                      r["status"].values) if st == 0}
        common = [k for k in seeds_paper if k in quick]
        if not common:
            raise ValueError(f"no seed of {s} ({lever_arm}) has both a quick and a paper-scale walled sample")
        paper = dict(zip(seeds_paper, pw[s]))
        out[s] = {k: (quick[k], paper[k]) for k in common}
    return out


TABLE_HEADER = ["μ_prep", "e per seed", "seed mean ± sd", "interior e (mean)", "chosen for (target e)"]


def table_rows(rec: dict) -> list[list[str]]:
    """The book's table of a record: one line per evaluated μ_prep, marking where each sample landed."""
    chosen = {}
    for s, r in rec["samples"].items():
        chosen.setdefault(r["mu_prep"], []).append(
            f"{s} ({r['target_e']:.3f}{'' if r['within_tol'] else ', missed'})")
    return [[f"{p['mu_prep']:.4f}", ", ".join(f"{x:.4f}" for x in p["e_seeds"]), f"{p['e']:.4f} ± {p['e_std']:.4f}",
             "–" if p.get("e_interior") is None else f"{p['e_interior']:.4f}", ", ".join(chosen.get(p["mu_prep"], []))]
            for p in rec["evaluations"]]


def record_file(row: Row) -> Path:
    """Default record path: :func:`liqdem.presets.calibration_file`, the package data presets reads."""
    from ..presets import calibration_file
    return calibration_file(row.boundary, row.lever_arm, row.scale)


def _parse_offsets(text: str, row: Row, beyond: Path) -> tuple[dict, str]:
    if text == "none":
        return {s: 0.0 for s in SAMPLES}, "none"
    if text == "auto":
        if row.boundary != "walls":
            return {s: 0.0 for s in SAMPLES}, "none (a periodic row is compared at its own scale)"
        import xarray as xr

        from .study import load
        ds, checks = load(beyond), xr.load_dataset(beyond / "preparation_checks.nc")
        return size_offsets(ds, checks, row.lever_arm), f"size offsets from {beyond}/model_form_*.nc and preparation_checks.nc"
    out = {}
    for item in text.split(","):
        k, _, v = item.partition("=")
        if k.strip() not in SAMPLES:
            raise SystemExit(f"--target-offsets: {k!r} is not one of {', '.join(SAMPLES)}")
        out[k.strip()] = float(v)
    return {s: out.get(s, 0.0) for s in SAMPLES}, "given on the command line"


def main(argv=None) -> int:
    from .. import presets
    ap = argparse.ArgumentParser(prog="python -m liqdem.studies.seed_calibration", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--boundary", default="periodic", choices=("periodic", "walls"))
    ap.add_argument("--lever-arm", default="contact_radius", choices=tuple(presets.LEVER_ARMS),
                    help="reading of the rolling lever arm")
    ap.add_argument("--scale", default="quick", choices=tuple(presets.SCALES))
    ap.add_argument("--seeds", default="1,2,3", help="comma-separated seeds (≥ 3 for a calibration the book uses)")
    ap.add_argument("--initial-solid-fraction", type=float, default=STUDY_CLOUD, help="cloud solid fraction (1)")
    ap.add_argument("--tol", type=float, default=0.005, help="tolerance on the seed-mean void ratio (1)")
    ap.add_argument("--max-iter", type=int, default=6, help="secant iterations after the paper's μ_prep")
    ap.add_argument("--target-offsets", default="auto",
                    help="added to the paper's e per sample: 'auto' (walls: the measured size offset, "
                         "periodic: none), 'none', or UC1=0.04,UC2=0.04,UC3=0.04")
    ap.add_argument("--beyond", default="book/data/beyond", help="where the study's files are (for 'auto')")
    ap.add_argument("--samples", default="data/beyond/samples", help="sample folder (shared with the campaigns)")
    ap.add_argument("--workers", type=int, default=2, help="processes, one numba thread each")
    ap.add_argument("--out", default=None, help="JSON record (default src/liqdem/data/calibration_<scale>_<boundary>_<lever>.json)")
    a = ap.parse_args(argv)
    seeds = tuple(int(x) for x in a.seeds.split(",") if x.strip())
    if not seeds:
        raise SystemExit("--seeds: give at least one seed")
    row = Row(a.boundary, a.lever_arm, a.scale, seeds, a.initial_solid_fraction)
    offsets, source = _parse_offsets(a.target_offsets, row, Path(a.beyond))
    targets = {s: presets.TARGET_VOID_RATIO[s] + offsets[s] for s in SAMPLES}
    t0 = time.perf_counter()
    rec = {"row": {**asdict(row), "seeds": list(seeds)}, "paper_e": dict(presets.TARGET_VOID_RATIO),
           "target_offsets": offsets, "target_offsets_source": source, "targets": targets, "tol": a.tol,
           "paper_mu_prep": dict(presets.MU_PREP)}
    rec.update(calibrate(row, targets, Path(a.samples), a.tol, a.max_iter, workers=a.workers))
    rec["compute_s"] = float(sum(p["wall_s"] for p in rec["evaluations"]))
    rec["command"] = "python -m liqdem.studies.seed_calibration " + " ".join(sys.argv[1:] if argv is None else argv)
    rec["wall_s"] = time.perf_counter() - t0
    from ..ncio import git_commit
    rec["git_commit"] = git_commit()
    out = Path(a.out) if a.out else record_file(row)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(json.dumps(rec, indent=1) + "\n")
    os.replace(tmp, out)
    print(f"wrote {out} ({rec['wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
