"""The flow boundary of a material and the μ_prep that gives a sample a target void ratio, as the rule of
``book/campaigns/rolling_scale.md`` states them.

The flow boundary e_b is the void ratio at which half the samples flow: the 50 % point of
P(flow | e) = 1 / (1 + exp(−(e − e_b)/w)), fitted by maximum likelihood over cases (e, flowed).  Where the
flowing and the non-flowing cases do not overlap in e the likelihood grows without bound as w → 0; then
e_b is the middle of the gap between the loosest non-flowing and the densest flowing case, and w = 0.
A boundary outside the sampled range, or a set where all or none flow, is "beyond the sweep" on one side.

Inputs are plain arrays (one value per case); :func:`map_rows` reads them from a combined campaign file
(kind ``campaign``) with the dimensions seed × mu_prep × rolling_limit_scale (``rolling_scale_map.yaml``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

FLOWS = "flows"
"""The response name (:data:`liqdem.claims.responses.RESPONSES`) that counts as flow."""


@dataclass(frozen=True)
class Boundary:
    """A fitted flow boundary: ``e_b`` (void ratio, NaN when beyond the sweep), the width ``w`` of the
    logistic (0 where the cases separate), ``side`` ("" inside the sweep; "below" when every case flows or
    the 50 % point lies below the densest case, "above" when none flows or it lies above the loosest,
    "reversed" when the denser cases flow more often: no boundary of this shape), and
    the number of cases ``n`` and of flowing cases ``n_flow``."""

    e_b: float
    w: float
    side: str
    n: int
    n_flow: int

    @property
    def inside(self) -> bool:
        return self.side == ""


def fit(e, flowed) -> Boundary:
    """The flow boundary of cases with void ratios ``e`` (n,) and outcomes ``flowed`` (n,) bool; NaN values
    of e are left out."""
    e = np.asarray(e, float)
    y = np.asarray(flowed, bool)
    keep = np.isfinite(e)
    e, y = e[keep], y[keep].astype(float)
    n, k = int(e.size), int(y.sum())
    if n == 0 or k == 0:
        return Boundary(math.nan, math.nan, "above", n, k)
    if k == n:
        return Boundary(math.nan, math.nan, "below", n, k)
    loosest_still, densest_flowing = float(e[y == 0].max()), float(e[y == 1].min())
    if loosest_still < densest_flowing:                      # separated: no finite maximum of the likelihood
        return Boundary(0.5 * (loosest_still + densest_flowing), 0.0, "", n, k)
    # overlap: logistic regression P = σ(a + b·z) on the standardised z = (e − mean)/sd, Newton's method on the
    # exact gradient and Hessian (the log-likelihood is concave), each step halved until it does not decrease.
    # Sums are math.fsum (exactly rounded, so the same bits whatever numpy's SIMD or BLAS kernels) and the
    # 2 × 2 Newton system is solved by Cramer's rule.
    mean = math.fsum(e) / n
    sd = math.sqrt(math.fsum((e - mean) ** 2) / n) or 1.0
    z = (e - mean) / sd
    a_, b_ = 0.0, 0.0

    def nll(a0, b0):
        t = a0 + b0 * z
        return math.fsum(np.logaddexp(0.0, t) - y * t)

    for _ in range(100):
        p = 1.0 / (1.0 + np.exp(-(a_ + b_ * z)))
        r, v = p - y, p * (1.0 - p)
        g0, g1 = math.fsum(r), math.fsum(z * r)
        h00, h01, h11 = math.fsum(v) + 1e-12, math.fsum(v * z), math.fsum(v * z * z) + 1e-12
        det = h00 * h11 - h01 * h01
        s0, s1 = (h11 * g0 - h01 * g1) / det, (h00 * g1 - h01 * g0) / det
        t, f0 = 1.0, nll(a_, b_)
        while t > 1e-10 and nll(a_ - t * s0, b_ - t * s1) > f0:
            t *= 0.5
        a_, b_ = a_ - t * s0, b_ - t * s1
        if max(abs(t * s0), abs(t * s1)) < 1e-12:
            break
    beta = (a_, b_)
    x = (mean - sd * beta[0] / beta[1], sd / beta[1]) if beta[1] > 0 else (math.nan, math.nan)
    e_b, w = float(x[0]), float(x[1])
    if not math.isfinite(e_b):              # flowing more often at the denser end: no boundary of this shape
        return Boundary(math.nan, math.nan, "reversed", n, k)
    side = "below" if e_b < e.min() else "above" if e_b > e.max() else ""
    return Boundary(e_b if side == "" else math.nan, w, side, n, k)


def mu_prep_for(mu, e_mean, target: float) -> float:
    """The μ_prep at which the seed-mean void ratio ``e_mean`` (one value per ``mu``, NaN where not done)
    equals ``target``, by linear interpolation between the two bracketing μ_prep values; NaN if the target lies
    outside the values (the rule does not extrapolate)."""
    mu = np.asarray(mu, float)
    e = np.asarray(e_mean, float)
    keep = np.isfinite(e)
    mu, e = mu[keep], e[keep]
    order = np.argsort(mu)
    mu, e = mu[order], e[order]
    for a in range(len(mu) - 1):
        lo, hi = sorted((e[a], e[a + 1]))
        if lo <= target <= hi and e[a] != e[a + 1]:
            return float(mu[a] + (target - e[a]) * (mu[a + 1] - mu[a]) / (e[a + 1] - e[a]))
    return math.nan


def map_rows(ds, interior: str = "void_ratio_interior_2d50") -> list[dict]:
    """One row per rolling-limit scale s of a map file (``rolling_scale_map.yaml``'s combined Dataset): ``s``,
    the boundary in the exact-volume interior e (``interior``) and in the global e, and per μ_prep the
    seed-mean global and interior e and the number of seeds done and flowing.  Cases not done are left out."""
    from ..claims.responses import RESPONSES
    d = ds.sel(test="UC3", scale=ds["scale"].values[0]) if "test" in ds.dims else ds
    code = RESPONSES.index(FLOWS)
    out = []
    for s in d["rolling_limit_scale"].values:
        r = d.sel(rolling_limit_scale=s)
        done = r["status"].values == 0
        flowed = (r["response"].values == code) & done
        e_g = np.where(done, r["void_ratio_before_shear"].values, np.nan)
        e_i = np.where(done, r[interior].values, np.nan)
        mus = [float(m) for m in r["mu_prep"].values]
        axis = list(r["status"].dims).index("mu_prep")
        per = []
        for j, m in enumerate(mus):
            take = (lambda a: np.take(a, j, axis=axis))
            per.append({"mu_prep": m, "e": float(np.nanmean(take(e_g))) if np.isfinite(take(e_g)).any() else math.nan,
                        "e_interior": (float(np.nanmean(take(e_i))) if np.isfinite(take(e_i)).any() else math.nan),
                        "done": int(take(done).sum()), "flowed": int(take(flowed).sum())})
        out.append({"s": float(s), "interior": fit(e_i[done], flowed[done]), "global": fit(e_g[done], flowed[done]),
                    "per_mu_prep": per})
    return out


def log_s_where(s0: float, v0: float, s1: float, v1: float, target: float) -> float:
    """The s between ``s0`` and ``s1`` at which a quantity linear in ln s, ``v0`` at s0 and ``v1`` at s1
    (v0 ≠ v1), equals ``target``: how the rule interpolates e_b(s) and stage B's median N_L(s)."""
    t = (target - v0) / (v1 - v0)
    return math.exp(math.log(s0) + t * (math.log(s1) - math.log(s0)))


def pick_scale(rows: list[dict], band: tuple[float, float]) -> dict:
    """The rule's s*: where the interior boundary e_b(s), linear in log s between the map's values, equals the
    middle of ``band`` (e_UC2,int, e_UC3,int).  Returns ``{"s": s* or NaN, "middle", "why"}``; NaN with the
    reason when every s has its boundary on one side of the middle or beyond the sweep."""
    middle = 0.5 * (band[0] + band[1])
    pts = sorted((r["s"], r["interior"].e_b) for r in rows if r["interior"].inside)
    for (s0, e0), (s1, e1) in zip(pts, pts[1:]):
        if (e0 - middle) * (e1 - middle) <= 0 and e0 != e1:
            return {"s": float(log_s_where(s0, e0, s1, e1, middle)), "middle": middle,
                    "why": f"e_b crosses {middle:.4f} between s = {s0:g} and {s1:g}"}
    sides = sorted({("above" if r["interior"].e_b > middle else "below") if r["interior"].inside else
                    r["interior"].side for r in rows})
    return {"s": math.nan, "middle": middle,
            "why": f"no crossing of {middle:.4f}: " + (f"every boundary of the map lies {sides[0]} it" if sides in (["above"], ["below"])
                                                   else f"the boundaries are {' / '.join(sides) or 'nowhere'}")}


def band(ds, interior: str = "void_ratio_interior_2d50") -> dict:
    """The rule's band (step 1): per test of a band file (``rolling_scale_band.yaml``'s combined Dataset,
    test × seed × scale, prepare-only), the seed mean of the exact-volume interior e (``interior``) and of the
    global e over the done cases: ``{test: {"e_interior", "e", "seeds", "e_interior_seeds"}}``; ``seeds``
    lists the seeds done."""
    d = ds.sel(scale=ds["scale"].values[0]) if "scale" in ds.dims else ds
    out = {}
    for t in d["test"].values:
        r = d.sel(test=t)
        done = r["status"].values == 0
        e_i = r[interior].values[done].astype(float)
        e_g = r["void_ratio_before_shear"].values[done].astype(float)
        out[str(t)] = {"e_interior": math.fsum(e_i) / e_i.size if e_i.size else math.nan,
                       "e": math.fsum(e_g) / e_g.size if e_g.size else math.nan,
                       "seeds": [int(s) for s in r["seed"].values[done]], "e_interior_seeds": [float(x) for x in e_i]}
    return out


def seed_mean_e(ds) -> dict:
    """{s: {μ_prep: seed-mean global e}} of any campaign file with the dimensions mu_prep and
    rolling_limit_scale (a map or a prepare-only addition to it; one test), over its done cases."""
    d = ds.isel(test=0) if "test" in ds.dims else ds
    d = d.sel(scale=d["scale"].values[0]) if "scale" in d.dims else d
    out: dict = {}
    for s in d["rolling_limit_scale"].values:
        for m in d["mu_prep"].values:
            r = d.sel(rolling_limit_scale=s, mu_prep=m)
            e = r["void_ratio_before_shear"].values[r["status"].values == 0].astype(float)
            if e.size:
                out.setdefault(float(s), {})[float(m)] = math.fsum(e) / e.size
    return out


def mu_prep_per_scale(files, targets: dict) -> dict:
    """The rule's μ_prep per s and sample: ``{s: {sample: μ_prep or NaN}}`` for ``targets`` {sample: e}
    (quick-scale targets, the default's calibration record), interpolated by :func:`mu_prep_for` in the
    seed-mean e of every file of ``files`` together (:func:`seed_mean_e`; a μ_prep in two files must be the
    same sweep point, so the first file's mean is kept)."""
    merged: dict = {}
    for ds in files:
        for s, per in seed_mean_e(ds).items():
            for m, e in per.items():
                merged.setdefault(s, {}).setdefault(m, e)
    out = {}
    for s, per in sorted(merged.items()):
        mus = sorted(per)
        out[s] = {k: mu_prep_for(mus, [per[m] for m in mus], t) for k, t in targets.items()}
    return out


OTHER_READING = (0.783, 0.792)
"""The other reading of e: if the paper's e was read in a measurement sphere, the interior boundary must lie in
this range (the paper's UC2 and UC3 e); the map says whether any s puts it there, deciding nothing."""


def rule_outcome(map_ds, band_ds) -> dict:
    """The rule of ``book/campaigns/rolling_scale.md`` applied to a map file (or several, each with its own
    values of s: round 3's ``rolling_scale_map_weak.nc`` beside round 2's map) and a band file: ``rows``
    (:func:`map_rows`), ``band`` (:func:`band`), the band's interior e of UC2 and UC3, ``pick``
    (:func:`pick_scale`) and ``other_reading``: the s whose interior boundary lies in :data:`OTHER_READING`."""
    maps = [map_ds] if hasattr(map_ds, "data_vars") else list(map_ds)
    rows = sorted((r for m in maps for r in map_rows(m)), key=lambda r: r["s"])
    if len({r["s"] for r in rows}) != len(rows):
        raise ValueError("two map files hold the same rolling_limit_scale: combine them into one")
    b = band(band_ds)
    edges = (b["UC2"]["e_interior"], b["UC3"]["e_interior"])
    lo, hi = OTHER_READING
    return {"rows": rows, "band": b, "edges": edges, "pick": pick_scale(rows, edges),
            "other_reading": [r["s"] for r in rows if r["interior"].inside and lo <= r["interior"].e_b <= hi]}


def main(argv=None) -> int:
    """Print the rule's outcome: ``python -m liqdem.studies.flow_boundary MAP.nc [MAP2.nc ...] BAND.nc``."""
    import argparse

    import xarray as xr
    ap = argparse.ArgumentParser(prog="python -m liqdem.studies.flow_boundary",
                                 description="the flow boundary per rolling-limit scale s, the band and the s the rule picks")
    ap.add_argument("map", nargs="+", help="combined file(s) of rolling_scale_map.yaml (and of "
                    "rolling_scale_map_weak.yaml: each file its own values of s)")
    ap.add_argument("band", help="combined file of rolling_scale_band.yaml")
    a = ap.parse_args(argv)
    out = rule_outcome([xr.load_dataset(f) for f in a.map], xr.load_dataset(a.band))
    for r in out["rows"]:
        i, g = r["interior"], r["global"]
        print(f"s = {r['s']:g}: e_b interior {i.e_b:.4f} (w {i.w:.4f}, {i.n_flow}/{i.n} flow{', ' + i.side if i.side else ''}), "
              f"global {g.e_b:.4f}")
    for t, v in out["band"].items():
        print(f"band {t}: interior e {v['e_interior']:.4f} (seeds {v['seeds']}: "
              f"{' '.join(f'{x:.4f}' for x in v['e_interior_seeds'])}), global {v['e']:.4f}")
    p = out["pick"]
    print(f"middle {p['middle']:.4f}: s* = {p['s']:.3g} ({p['why']})")
    print(f"other reading ({OTHER_READING[0]}-{OTHER_READING[1]}): {out['other_reading'] or 'no s'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
