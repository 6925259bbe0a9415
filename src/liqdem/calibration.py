"""Calibration of the sample preparation against the paper's void ratios, per rolling-lever-arm reading.

The paper gives μ_prep = 0.12 / 0.18 / 0.20 and the void ratios they gave in PFC (0.745 / 0.783 /
0.792 at p' = 100 kPa) but not the density of the initial cloud.  Here, for each reading of
μ_r (:data:`liqdem.params.LEVER_ARMS`):

1. :func:`paper_check` prepares the samples with the paper's μ_prep and the default cloud, plus
   μ_prep = μ = 0.32 (the loosest the paper's rule "μ is then *increased* to 0.32" allows);
2. :func:`calibrate` finds, by safeguarded secant (regula falsi with bisection fallback) on
   μ_prep ∈ [0, 0.32], the value whose void ratio at 100 kPa is within ``tol`` of each target,
   with the cloud at ``initial_solid_fraction`` (the paper's unstated knob);
3. :func:`run_tests` runs UC1/UC2/UC3 (undrained monotonic) on those samples and
   :func:`classify` names the response: ``flows`` / ``qss_then_dilation`` / ``dilates`` / ``softens``.

Only the preparation is calibrated; the shear parameters (G, ν, μ, J_n, μ_r, damping) are Table 1's.
Stresses are in Pa, strains and void ratios dimensionless, times in seconds (wall clock).

Command line: ``python -m liqdem.calibration --scale ci --lever-arms contact_radius`` (``--help``); the
record goes to ``data/calibration/calibration_<scale>.json``.  This is a single-seed exploration; the
calibration the presets use is made on a seed ensemble by :mod:`liqdem.seed_calibration`, which
shares this module's secant (:func:`_propose`) and whose records are package data.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from . import api, presets

EXPECTED = {"UC1": "dilates", "UC2": "qss_then_dilation", "UC3": "flows"}
"""The paper's response of each monotonic test (§3.1, Fig. 3)."""

MU_MAX = presets.TABLE1.friction
"""Upper bound of μ_prep (1): the paper raises μ to 0.32 after the 20 kPa stage."""

DE_DMU = 0.9
"""Typical de/dμ_prep (1) with the dilute cloud (ci: e = 0.69 / 0.87 at μ_prep = 0.10 / 0.32)."""

MAX_STEP = 0.03
"""Largest μ_prep step (1) of an extrapolation outside a bracket."""

DILUTE_CLOUD = 0.30
"""Solid fraction (1) of the initial cloud this exploration searches with by default
(``--initial-solid-fraction``); the record stores it."""


def _case(test, scale, seed, mu_prep, lever_arm, isf=None):
    """The case with the given μ_prep, lever arm and cloud solid fraction (None = config default), in a
    periodic cell (this exploration's boundary)."""
    return presets.case(test, scale, seed, mu_prep=mu_prep, lever_arm=lever_arm, mu_prep_source="paper",
                        initial_solid_fraction=isf, boundary="periodic")


def void_ratio(mu_prep: float, lever_arm: str, work_dir, scale: str = "ci", seed: int = 1,
               initial_solid_fraction: float | None = None) -> dict:
    """Prepare (or reuse) one sample; returns {mu_prep, e (1), p (Pa), converged, wall_s (s), path}."""
    c = _case("UC3", scale, seed, float(mu_prep), lever_arm, initial_solid_fraction)
    tag = "default" if initial_solid_fraction is None else f"{initial_solid_fraction:.3f}"
    path = Path(work_dir) / lever_arm / f"mu{mu_prep:.5f}_isf{tag}.sample.nc"
    path.parent.mkdir(parents=True, exist_ok=True)
    _, attrs = api.prepare_case(c, path, reuse=True)
    return {"mu_prep": float(mu_prep), "e": float(attrs["void_ratio"]), "p": float(attrs["p"]),
            "converged": bool(attrs.get("preparation_converged", 1)),
            "wall_s": float(attrs.get("preparation_wall_s", 0.0)), "path": str(path)}


def void_ratios(mu_preps, lever_arm, work_dir, scale="ci", seed=1, initial_solid_fraction=None, log=print):
    """:func:`void_ratio` for a list of μ_prep values."""
    out = [void_ratio(mu, lever_arm, work_dir, scale, seed, initial_solid_fraction) for mu in mu_preps]
    for r in out:
        log(f"  [{lever_arm}] mu_prep={r['mu_prep']:.4f} isf={initial_solid_fraction} -> e={r['e']:.4f}")
    return out


def paper_check(lever_arm, work_dir, scale="ci", seed=1, log=print) -> dict:
    """e at 100 kPa with the paper's μ_prep and the default cloud, and with μ_prep = 0.32 (the bound)."""
    mus = [presets.MU_PREP[s] for s in ("UC1", "UC2", "UC3")] + [MU_MAX]
    pts = void_ratios(mus, lever_arm, work_dir, scale, seed, None, log)
    return {"initial_solid_fraction": presets.PreparationConfig().initial_solid_fraction,
            "paper_mu_prep": {s: {"mu_prep": p["mu_prep"], "e": p["e"]} for s, p in zip(("UC1", "UC2", "UC3"), pts)},
            "e_at_mu_max": pts[-1]["e"], "mu_max": MU_MAX, "wall_s": sum(p["wall_s"] for p in pts)}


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


def calibrate(targets: dict, lever_arm, work_dir, scale="ci", seed=1, initial_solid_fraction=DILUTE_CLOUD,
              tol=0.005, max_iter=6, start: dict | None = None, lo=0.0, hi=MU_MAX, log=print) -> dict:
    """μ_prep ∈ [lo, hi] landing within ``tol`` of each target void ratio (1).

    ``targets`` maps sample → e; ``start`` maps sample → first μ_prep to try (default: the paper's).
    All evaluations of one lever arm are shared among the targets (same cloud, same seed).
    Returns {"evaluations": [...], "samples": {sample: {target_e, mu_prep, e, within_tol, ...}}}.
    """
    start = start or presets.MU_PREP
    pts: list[dict] = []

    def ev(mu):
        if not any(abs(r["mu_prep"] - mu) < 1e-9 for r in pts):
            pts.extend(void_ratios([mu], lever_arm, work_dir, scale, seed, initial_solid_fraction, log))

    samples = {}
    for s, target in targets.items():
        def hit():
            return any(abs(r["e"] - target) <= tol for r in pts)
        n = 0 if hit() else (ev(float(start[s])) or 1)
        while not hit() and n < max_iter:
            x = _propose(pts, target, lo, hi)
            if any(abs(r["mu_prep"] - x) < 1e-9 for r in pts):  # at a bound already tried: unreachable
                break
            ev(x)
            n += 1
        best = min(pts, key=lambda r: abs(r["e"] - target))
        samples[s] = {"target_e": target, "mu_prep": best["mu_prep"], "e": best["e"],
                      "within_tol": abs(best["e"] - target) <= tol, "converged": best["converged"],
                      "new_evaluations": n, "path": best["path"]}
        log(f"  [{lever_arm}] {s}: target {target:.3f} -> mu_prep={best['mu_prep']:.4f}, e={best['e']:.4f}")
    return {"initial_solid_fraction": initial_solid_fraction, "tol": tol,
            "evaluations": sorted(({k: v for k, v in r.items() if k != "path"} for r in pts),
                                  key=lambda r: r["mu_prep"]),
            "samples": samples}


def _smooth(x, w=5):
    pad = np.concatenate([np.full(w // 2, x[0]), x, np.full(w // 2, x[-1])])
    return np.convolve(pad, np.ones(w) / w, mode="valid")


def classify(q, p, ea, p_flow=5e3, drop_rel=0.05, drop_abs=2e3, late=0.10) -> dict:
    """Name an undrained response from q, p' (Pa) against axial strain ε_a (1); q smoothed over 5 records.

    * ``flows`` – p' falls below ``p_flow``;
    * ``dilates`` – q never falls more than max(drop_rel·q, drop_abs) below its running maximum
      before ε_a = ``late`` (a later drop is reported as ``late_softening``, not as a peak state);
    * ``qss_then_dilation`` – q peaks, falls to a minimum (quasi-steady state), then rises again by
      more than that margin above the minimum;
    * ``softens`` – peaks and falls without flow or recovery.
    Returns the class, q_peak (first peak), q_min after it, q_final, p_final and p_min (Pa).
    """
    q, p, ea = (np.asarray(x, float) for x in (q, p, ea))
    qs = _smooth(q)
    run = np.maximum.accumulate(qs)
    margin = np.maximum(drop_rel * run, drop_abs)
    drop = np.nonzero(qs < run - margin)[0]
    out = {"q_final": float(q[-1]), "p_final": float(p[-1]), "p_min": float(p.min()), "late_softening": None}
    ipk = int(np.argmax(qs[:drop[0] + 1])) if drop.size else 0
    if drop.size and ea[ipk] > late and p.min() >= p_flow:
        out["late_softening"] = {"axial_strain_at_q_max": float(ea[ipk]), "q_max": float(qs[ipk]),
                                 "q_final_over_q_max": float(qs[-1] / qs[ipk])}
        drop = drop[:0]
    if drop.size == 0:
        out.update(q_peak=float(qs.max()), q_min_after_peak=None,
                   classification="flows" if p.min() < p_flow else "dilates")
        return out
    qmin = float(qs[ipk:].min())
    rise = qs[-1] - qmin > max(drop_rel * qs[ipk], drop_abs)
    cls = "flows" if p.min() < p_flow else ("qss_then_dilation" if rise else "softens")
    out.update(q_peak=float(qs[ipk]), q_min_after_peak=qmin, classification=cls)
    return out


def _reuse_or_run(c, sample, out_dir):
    """The history of case ``c`` in ``out_dir``: reused if made with the same configuration, else run."""
    hist = Path(out_dir) / f"{c.test_id}.nc"
    hist.parent.mkdir(parents=True, exist_ok=True)
    if hist.exists():
        ds = api.open_history(hist)
        if ds.attrs.get("config") == json.dumps(c.to_dict(), sort_keys=True):
            return ds
    shutil.copyfile(sample, api.sample_path(c, out_dir))
    return api.run_case(c, out_dir, checkpoint_every_s=None)


def run_tests(samples: dict, lever_arm, work_dir, scale="ci", seed=1, initial_solid_fraction=DILUTE_CLOUD,
              tests=("UC1", "UC2", "UC3"), log=print) -> dict:
    """Run the monotonic tests on the calibrated samples (copied to ``work_dir/<lever>/tests``)."""
    out_dir, res = Path(work_dir) / lever_arm / "tests", {}
    for t in tests:
        c = _case(t, scale, seed, samples[t]["mu_prep"], lever_arm, initial_solid_fraction)
        ds = _reuse_or_run(c, samples[t]["path"], out_dir)
        r = classify(ds["q"].values, ds["p"].values, ds["axial_strain"].values)
        r.update(axial_strain_final=float(ds["axial_strain"].values[-1]), end_reason=ds.attrs["end_reason"],
                 e0=float(ds.attrs["void_ratio_before_shear"]), wall_s=float(ds.attrs["test_wall_s"]),
                 expected=EXPECTED[t], matches=r["classification"] == EXPECTED[t])
        log(f"  [{lever_arm}] {t}: {r['classification']} (paper: {EXPECTED[t]}), q_peak={r['q_peak']/1e3:.1f} kPa")
        res[t] = r
    return res


def run_cyclic(samples, lever_arm, work_dir, scale="ci", seed=1, initial_solid_fraction=DILUTE_CLOUD,
               max_cycles=15, log=print) -> dict:
    """UC1-cyclic on the calibrated UC1 sample; returns the initial-liquefaction cycle (−1: none)."""
    out_dir = Path(work_dir) / lever_arm / "tests"  # beside the UC1 history
    c = presets.case("UC1-cyclic", scale, seed, mu_prep=samples["UC1"]["mu_prep"], lever_arm=lever_arm,
                     mu_prep_source="paper", initial_solid_fraction=initial_solid_fraction, max_cycles=max_cycles,
                     boundary="periodic")
    ds = _reuse_or_run(c, samples["UC1"]["path"], out_dir)
    s = api.summary(ds)
    r = {"initial_liquefaction_cycle": s["initial_liquefaction_cycle"], "cycles": s["cycles"],
         "max_cycles": max_cycles, "end_reason": ds.attrs["end_reason"], "p_final": s["p_final"],
         "wall_s": float(ds.attrs["test_wall_s"]), "paper_cycle": 9}
    log(f"  [{lever_arm}] UC1-cyclic: initial liquefaction at cycle {r['initial_liquefaction_cycle']} (paper: 9)")
    return r


def probe(test, mu_prep, lever_arm, work_dir, scale="ci", seed=1, initial_solid_fraction=DILUTE_CLOUD, log=print):
    """Run ``test`` on the sample prepared with ``mu_prep`` (to locate the flow / no-flow void ratio)."""
    smp = void_ratio(mu_prep, lever_arm, work_dir, scale, seed, initial_solid_fraction)
    c = _case(test, scale, seed, smp["mu_prep"], lever_arm, initial_solid_fraction)
    ds = _reuse_or_run(c, smp["path"], Path(work_dir) / lever_arm / f"probe_mu{mu_prep:.5f}")
    r = classify(ds["q"].values, ds["p"].values, ds["axial_strain"].values)
    r.update(test=test, mu_prep=smp["mu_prep"], e0=smp["e"], wall_s=float(ds.attrs["test_wall_s"]))
    log(f"  [{lever_arm}] probe {test} at e={smp['e']:.4f}: {r['classification']}")
    return r


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m liqdem.calibration", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--scale", default="ci", choices=tuple(presets.SCALES))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lever-arms", default="contact_radius,radius,length",
                    help="comma-separated readings; each starts its search from the previous one's result")
    ap.add_argument("--initial-solid-fraction", type=float, default=DILUTE_CLOUD, help="cloud solid fraction (1)")
    ap.add_argument("--tol", type=float, default=0.005, help="tolerance on the void ratio (1)")
    ap.add_argument("--no-paper-check", action="store_true", help="skip the paper-μ_prep, default-cloud check")
    ap.add_argument("--no-tests", action="store_true", help="calibrate only")
    ap.add_argument("--cyclic", default="", help="also run UC1-cyclic for this lever arm")
    ap.add_argument("--max-cycles", type=int, default=15)
    ap.add_argument("--probe", default="", help="UC2 on extra samples, as LEVER:MU_PREP[,LEVER:MU_PREP]")
    ap.add_argument("--work-dir", default=None, help="samples and histories (default data/calibration/<scale>)")
    ap.add_argument("--out", default=None,
                    help="JSON file (default: data/calibration/calibration_<scale>.json)")
    a = ap.parse_args(argv)
    work = Path(a.work_dir or f"data/calibration/{a.scale}")
    out = Path(a.out) if a.out else Path("data/calibration") / f"calibration_{a.scale}.json"
    cmd = "python -m liqdem.calibration " + " ".join(sys.argv[1:] if argv is None else argv)
    isf, t_all, start = a.initial_solid_fraction, time.perf_counter(), None
    prev = json.loads(out.read_text()) if out.exists() else {}
    res = {"scale": a.scale, "n_particles": presets.SCALES[a.scale], "seed": a.seed,
           "targets": dict(presets.TARGET_VOID_RATIO), "paper_mu_prep": dict(presets.MU_PREP),
           "expected": EXPECTED, "mu_prep_bounds": [0.0, MU_MAX], "tol": a.tol, "initial_solid_fraction": isf,
           "lever_arms": dict(prev.get("lever_arms", {})) if prev.get("initial_solid_fraction") == isf else {}}
    for lev in [x.strip() for x in a.lever_arms.split(",") if x.strip()]:
        print(f"== {lev}", flush=True)
        r = {"command": cmd}
        if not a.no_paper_check:
            r["paper_check"] = paper_check(lev, work, a.scale, a.seed)
        cal = calibrate(presets.TARGET_VOID_RATIO, lev, work, a.scale, a.seed, isf, a.tol, start=start)
        start = {k: v["mu_prep"] for k, v in cal["samples"].items()}
        r.update(cal)
        if not a.no_tests:
            r["tests"] = run_tests(cal["samples"], lev, work, a.scale, a.seed, isf)
            r["score"] = sum(t["matches"] for t in r["tests"].values())
        if lev == a.cyclic:
            r["cyclic"] = run_cyclic(cal["samples"], lev, work, a.scale, a.seed, isf, a.max_cycles)
        [smp.pop("path", None) for smp in r["samples"].values()]
        r["probes"] = res["lever_arms"].get(lev, {}).get("probes", [])
        # CPU seconds of the work behind this entry (samples and tests, whether made now or reused)
        r["wall_s"] = (sum(e["wall_s"] for e in r["evaluations"]) + r.get("paper_check", {}).get("wall_s", 0)
                       + sum(t["wall_s"] for t in r.get("tests", {}).values()) + r.get("cyclic", {}).get("wall_s", 0))
        res["lever_arms"][lev] = r
    for item in filter(None, a.probe.split(",")):
        lev, mu = item.split(":")
        pr = probe("UC2", float(mu), lev, work, a.scale, a.seed, isf)
        lst = res["lever_arms"][lev].setdefault("probes", [])
        lst[:] = [x for x in lst if x["mu_prep"] != pr["mu_prep"]] + [pr]
    scored = {k: v["score"] for k, v in res["lever_arms"].items() if "score" in v}
    if scored:
        res["scores"], res["best_lever_arms"] = scored, sorted(k for k in scored if scored[k] == max(scored.values()))
    res["chosen_lever_arm"] = presets.ROLLING_LEVER_ARM  # the reading presets.py uses (ties: see its docstring)
    res["last_command"], res["last_run_s"] = cmd, time.perf_counter() - t_all
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(json.dumps(res, indent=1) + "\n")
    os.replace(tmp, out)  # atomic
    print(f"wrote {out} ({res['last_run_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
