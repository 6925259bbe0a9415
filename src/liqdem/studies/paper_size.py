"""The paper at its own size: the φ0 curves, the rest criterion, the readings' response maps,
the size offsets and the decision rule written in ``book/campaigns/paper_size.md``, as tables.

Inputs: the combined files (kind ``campaign``) of the specs ``book/campaigns/paper_size_*.yaml``, in
``book/data/beyond/``.  A *candidate row* is a reading of the rolling law (lever arm, radius convention
of k_r) at one cloud solid fraction φ0, with its samples' void ratios (global, and of the interior
regions inset 2 / 3 / 4 d50, exact sphere volumes) and its responses per (sample, seed).  A row's void
ratio is read in a *definition*: ``G`` the global e between the walls, ``I`` the interior inset 3 d50.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..campaign import done_values
from ..claims.criteria import N_L_BAND
from ..claims.responses import LETTER, PAPER_RESPONSE, RESPONSES, response_names
from ..paper import LIQUEFACTION_CYCLE, SAMPLES, TABLE1

PAPER_E = {"UC1": TABLE1.void_ratio_uc1, "UC2": TABLE1.void_ratio_uc2, "UC3": TABLE1.void_ratio_uc3}
E_VARS = {"global": "void_ratio_before_shear", "2d50": "void_ratio_interior_2d50",
          "3d50": "void_ratio_interior_3d50", "4d50": "void_ratio_interior_4d50"}
"""The void ratios a sample is measured by: between the walls, and in the regions inset 2, 3, 4 d50."""
DEFINITIONS = {"G": "global", "I": "3d50"}
"""The readings of the paper's e: the global value, or the interior region inset 3 d50."""
E_TOL = 0.01
"""A row is eligible when every sample's seed-mean e lies within this of the paper's."""


def load(beyond) -> dict:
    """{name: combined Dataset} of the ``paper_size_*.nc`` files in ``beyond`` (name without the prefix)."""
    import xarray as xr
    return {f.stem.removeprefix("paper_size_"): xr.load_dataset(f) for f in sorted(Path(beyond).glob("paper_size_*.nc"))}


def reading_of(ds) -> tuple[str, str]:
    """(lever arm, radius convention of k_r) of a combined file, from its spec (the defaults where unset)."""
    from ..paper import ROLLING_LEVER_ARM, ROLLING_RADIUS
    spec = json.loads(ds.attrs.get("campaign_spec", "{}"))
    ov = spec.get("overrides", {})
    return ov.get("lever_arm", ROLLING_LEVER_ARM), ov.get("rolling_radius", ROLLING_RADIUS)


def yield_rotation(lever_arm: str, rolling_radius: str, p: float = TABLE1.p0, phi: float = 0.57,
                   z: float = 4.5) -> float:
    """θ_y = L_r·F_n/k_r (rad) of a contact of two d50 grains carrying the mean normal force at p′
    (F_n = πp′d50²/(φZ), from ⟨f_n ℓ⟩ = 3p′V/N_c with ℓ = d50), by the formulas of the contact law."""
    from ..paper import ROLLING_LENGTH
    g, nu, d = TABLE1.shear_modulus, TABLE1.poisson_ratio, TABLE1.d50
    r = d / 2.0
    rstar = r / 2.0
    fn = math.pi * p * d * d / (phi * z)
    delta = (fn / (4.0 / 3.0 * g / (1.0 - nu) * math.sqrt(rstar))) ** (2.0 / 3.0)
    a = math.sqrt(rstar * delta)
    ks = 4.0 * g * a / (2.0 - nu)
    rr2 = {"ri_rj": r * r, "r_star": rstar * rstar, "r_tilde": 4.0 * rstar * rstar}[rolling_radius]
    mu_r = TABLE1.rolling_resistance_coefficient
    lever = {"contact_radius": mu_r * a, "radius": mu_r * rstar, "length": ROLLING_LENGTH,
             "overlap": mu_r * delta}[lever_arm]
    return lever * fn / (TABLE1.rolling_stiffness_coefficient * ks * rr2)


def _slice(ds, **sel):
    return ds.sel({k: v for k, v in sel.items() if k in ds.dims})


def candidates(ds, scale: str = "quick") -> list[dict]:
    """One candidate row per φ0 of a combined file: per sample the seed values of every e (:data:`E_VARS`,
    NaN where not done) and the response names; UC1-cyclic's N_L per seed where the file has it."""
    arm, radius = reading_of(ds)
    phis = [float(x) for x in ds["initial_solid_fraction"].values] if "initial_solid_fraction" in ds.dims else [
        float(json.loads(ds.attrs["campaign_spec"])["overrides"]["initial_solid_fraction"])]
    out = []
    for phi in phis:
        r = _slice(ds, initial_solid_fraction=phi, scale=scale)
        seeds = [int(s) for s in r["seed"].values]
        row = {"lever_arm": arm, "rolling_radius": radius, "phi0": phi, "scale": scale, "seeds": seeds,
               "theta_y": yield_rotation(arm, radius), "e": {}, "responses": {}, "n_l": None}
        for s in SAMPLES:
            if s not in r["test"].values:
                continue
            row["e"][s] = {k: done_values(r, s, v) for k, v in E_VARS.items() if v in r}
            row["responses"][s] = response_names(done_values(r, s, "response"))
        if "UC1-cyclic" in r["test"].values:
            row["n_l"] = done_values(r, "UC1-cyclic", "initial_liquefaction_cycle")
        out.append(row)
    return out


def ensemble_row(ds) -> dict:
    """A candidate row (scale ``paper``) of a compact ensemble file in the layout of ``robustness.nc``, such as
    the default's paper-size ensemble: its configuration from the ``config_*`` attributes, the global e per
    (sample, seed), the responses by today's classifier on the stored curves and N_L per seed (−1: did not
    liquefy).  The interior values are NaN: such a file keeps only the history's own interior measure
    (centres in the region), not the exact-volume insets of :data:`E_VARS`."""
    from ..paper import ROLLING_LEVER_ARM, ROLLING_RADIUS
    from .ensemble import recorded_config, sample_void_ratios
    from .outcomes import n_l, responses

    def config(key, default):
        v = recorded_config(ds, key)
        return v[0] if isinstance(v, list) and len(v) == 1 else default
    seeds = [int(x) for x in ds["seed"].values]
    e = {}
    for s, (have, values, _inner) in sample_void_ratios(ds).items():
        by_seed = dict(zip((int(x) for x in have), values))
        g = np.array([by_seed.get(k, math.nan) for k in seeds], float)
        e[s] = {"global": g, **{k: np.full(len(seeds), math.nan) for k in E_VARS if k != "global"}}
    arm, radius = config("lever_arm", ROLLING_LEVER_ARM), config("rolling_radius", ROLLING_RADIUS)
    return {"lever_arm": arm, "rolling_radius": radius, "phi0": float(config("initial_solid_fraction", math.nan)),
            "scale": "paper", "seeds": seeds, "theta_y": yield_rotation(arm, radius), "e": e,
            "responses": responses(ds), "n_l": np.array([-1.0 if x is None else float(x) for x in n_l(ds)])}


def seed_mean(values) -> float:
    v = np.asarray(values, float)
    return float(np.nanmean(v)) if np.isfinite(v).any() else math.nan


def seed_sd(values) -> float:
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return float(np.std(v, ddof=1)) if v.size > 1 else math.nan


def letters(names) -> str:
    """Response names as the book's letters, '–' for a case not done."""
    return "".join(LETTER.get(x, "·") if x else "–" for x in names)


def matches(row: dict) -> tuple[int, int]:
    """(cases whose response is the paper's, cases done) of a candidate row."""
    got = [x == PAPER_RESPONSE[s] for s, names in row["responses"].items() for x in names if x is not None]
    return int(sum(got)), len(got)


def median_n_l(row: dict, max_cycles: int) -> float:
    """Median N_L over the seeds, a seed that did not liquefy counting as the cycle limit (NaN if not run)."""
    if row["n_l"] is None:
        return math.nan
    nl = np.asarray(row["n_l"], float)
    nl = nl[np.isfinite(nl)]
    if nl.size == 0:
        return math.nan
    return float(np.median(np.where(nl > 0, nl, max_cycles)))


def e_in(row: dict, definition: str, offsets: dict | None = None) -> dict:
    """{sample: seed-mean e} of a row in ``definition`` (G or I); ``offsets`` ({sample: quick − paper})
    carries a quick-scale row to the paper's size."""
    key = DEFINITIONS[definition]
    out = {}
    for s in SAMPLES:
        if s in row["e"] and key in row["e"][s]:
            out[s] = seed_mean(row["e"][s][key]) - (offsets or {}).get(s, 0.0)
    return out


def deviation(row: dict, definition: str, offsets: dict | None = None) -> float:
    """The largest |e − e_paper| over the three samples (NaN if one is missing)."""
    e = e_in(row, definition, offsets)
    if any(s not in e or not np.isfinite(e[s]) for s in SAMPLES):
        return math.nan
    return float(max(abs(e[s] - PAPER_E[s]) for s in SAMPLES))


def rank(rows: list[dict], definition: str, max_cycles: int = 30, offsets=None) -> list[dict]:
    """The rows ordered by the rule of ``book/campaigns/paper_size.md``: eligible first (every sample's
    seed-mean e within :data:`E_TOL` in ``definition``), then the most (sample, seed) cases with the
    paper's response, then the median N_L closest to the paper's 9th cycle, then the smallest largest
    |Δe|.  ``offsets`` carries quick-scale rows to the paper's size: a {sample: quick − paper} dict, or a
    function of the row giving one (None: no offset).  Each row comes back with its ``eligible``,
    ``score``, ``n_l_gap`` and ``deviation``."""
    out = []
    for r in rows:
        dev = deviation(r, definition, offsets(r) if callable(offsets) else offsets)
        gap = abs(median_n_l(r, max_cycles) - LIQUEFACTION_CYCLE)
        out.append({**r, "definition": definition, "deviation": dev, "eligible": bool(dev <= E_TOL),
                    "score": matches(r), "n_l_gap": gap})
    inf = float("inf")
    return sorted(out, key=lambda r: (not r["eligible"], -r["score"][0],
                                      r["n_l_gap"] if np.isfinite(r["n_l_gap"]) else inf,
                                      r["deviation"] if np.isfinite(r["deviation"]) else inf))


def pruned(row: dict, max_cycles: int = 30) -> dict:
    """The tests of a quick-scale row that addendum 4 of ``book/campaigns/paper_size.md`` does not run at
    the paper's size, each with the numbers that prune it: ``UC3`` when no quick seed flows ({"flows",
    "seeds"}), ``UC1-cyclic`` when the median N_L (a seed that does not liquefy counting as
    ``max_cycles``) lies above the paper's cycle + :data:`~liqdem.claims.criteria.N_L_BAND`
    ({"median_n_l", "n_l"}).  A test the row has not run at quick is never pruned."""
    out = {}
    uc3 = [x for x in row["responses"].get("UC3", []) if x is not None]
    if uc3 and "flows" not in uc3:
        out["UC3"] = {"flows": 0, "seeds": len(uc3)}
    m = median_n_l(row, max_cycles)
    if np.isfinite(m) and m > LIQUEFACTION_CYCLE + N_L_BAND:
        out["UC1-cyclic"] = {"median_n_l": m, "n_l": [int(x) for x in np.asarray(row["n_l"], float) if np.isfinite(x)]}
    return out


def same_row(a: dict, b: dict) -> bool:
    """Whether two candidate rows are one reading at one φ0 (at any scale)."""
    return (a["lever_arm"], a["rolling_radius"], a["phi0"]) == (b["lever_arm"], b["rolling_radius"], b["phi0"])


def size_change(pairs) -> dict:
    """How a row changes from quick scale to the paper's size, over ``pairs`` of (quick row, paper-size
    row): ``e_shift``, quick − paper-size seed-mean global e of every sample prepared at both sizes, and
    the counts of (sample, seed) cases run at both whose response is ``less_loose``, ``same`` or
    ``looser`` at the paper's size, in the order of :data:`~liqdem.claims.responses.RESPONSES`
    (dilates < quasi-steady state < softens < flows)."""
    shift, moves = [], []
    for quick, paper in pairs:
        eq, ep = e_in(quick, "G"), e_in(paper, "G")
        shift += [eq[s] - ep[s] for s in SAMPLES if np.isfinite(ep.get(s, math.nan)) and np.isfinite(eq.get(s, math.nan))]
        moves += [RESPONSES.index(b) - RESPONSES.index(a) for s in SAMPLES
                  for a, b in zip(quick["responses"].get(s, []), paper["responses"].get(s, [])) if a and b]
    return {"e_shift": shift, "less_loose": sum(m < 0 for m in moves), "same": sum(m == 0 for m in moves),
            "looser": sum(m > 0 for m in moves)}


def profile(ds, sample: str, **sel) -> tuple[np.ndarray, np.ndarray]:
    """(mean, sd over the seeds) of the shell void ratios of ``sample`` from the walls inward."""
    r = _slice(ds, **sel).sel(test=sample)
    v = np.where((r["status"].values == 0)[..., None], r["void_ratio_shell"].values, np.nan)
    v = v.reshape(-1, v.shape[-1])
    n = np.sum(np.isfinite(v), axis=0)
    total = np.where(n > 0, np.nansum(v, axis=0), np.nan)
    mean = total / np.maximum(n, 1)
    dev = np.where(np.isfinite(v), v - mean, 0.0)
    sd = np.where(n > 1, np.sqrt(np.sum(dev * dev, axis=0) / np.maximum(n - 1, 1)), np.nan)
    return mean, sd


def size_offsets(quick, paper, phi0: float, var: str = "void_ratio_before_shear", seeds=None) -> dict:
    """{sample: quick − paper-size e} at φ0 (seed means over the seeds both files have)."""
    out = {}
    for s in SAMPLES:
        if s not in paper["test"].values or s not in quick["test"].values:
            continue
        q = _slice(quick, initial_solid_fraction=phi0, scale="quick")
        p = _slice(paper, initial_solid_fraction=phi0, scale="paper")
        common = sorted(set(int(x) for x in q["seed"].values) & set(int(x) for x in p["seed"].values))
        common = [k for k in common if seeds is None or k in seeds]
        if not common:
            continue
        out[s] = seed_mean(done_values(q.sel(seed=common), s, var)) - seed_mean(done_values(p.sel(seed=common), s, var))
    return out


PHI0_RANGE = (0.2, 0.62)
"""φ0 a calibration may pick: the knob's supported range (:mod:`liqdem.knobs`)."""


def linear(x: float, xs, ys) -> float:
    """Piecewise-linear interpolation of (xs, ys) at x, extrapolated along the end segments (NaN with
    fewer than two finite points; the one value with one)."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    ok = np.isfinite(ys)
    xs, ys = xs[ok], ys[ok]
    order = np.argsort(xs)
    xs, ys = xs[order], ys[order]
    if xs.size == 0:
        return math.nan
    if xs.size == 1:
        return float(ys[0])
    k = int(np.clip(np.searchsorted(xs, x) - 1, 0, xs.size - 2))
    return float(ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k]))


def offset_curves(quick, paper, var: str = "void_ratio_before_shear", seeds=None) -> dict:
    """{sample: (φ0 values, quick − paper-size e)} over the φ0 of the paper-size file, the quick value at a
    φ0 it did not run interpolated along its curve (:func:`linear`); seed means over ``seeds`` (default:
    those both files have).  A sample without paper-size samples gets the offsets of the others
    interpolated linearly in the paper's μ_prep (UC2 between UC1 and UC3)."""
    from ..presets import MU_PREP
    q_phis = [float(x) for x in quick["initial_solid_fraction"].values]
    p_phis = [float(x) for x in paper["initial_solid_fraction"].values]
    common = sorted(set(int(x) for x in quick["seed"].values) & set(int(x) for x in paper["seed"].values))
    common = [k for k in common if seeds is None or k in seeds]
    out = {}
    for s in SAMPLES:
        if s not in paper["test"].values or s not in quick["test"].values or not common:
            continue
        qv = [seed_mean(done_values(_slice(quick, initial_solid_fraction=f, scale="quick").sel(seed=common), s, var))
              for f in q_phis]
        pv = [seed_mean(done_values(_slice(paper, initial_solid_fraction=f, scale="paper").sel(seed=common), s, var))
              for f in p_phis]
        out[s] = (np.array(p_phis), np.array([linear(f, q_phis, qv) - v for f, v in zip(p_phis, pv)]))
    known = [s for s in SAMPLES if s in out]
    for s in SAMPLES:
        if s not in out and len(known) >= 2:
            a, b = known[0], known[-1]
            w = (MU_PREP[s] - MU_PREP[a]) / (MU_PREP[b] - MU_PREP[a])
            out[s] = (out[a][0], out[a][1] + w * (out[b][1] - out[a][1]))
    return out


def calibrated_phi0(rows: list[dict], definition: str = "G", offsets: dict | None = None,
                    step: float = 0.005) -> dict:
    """The φ0 of one reading whose seed-mean e best meets the paper's in ``definition``: the φ0 on a grid of
    ``step`` over :data:`PHI0_RANGE` that minimises the largest |e_s(φ0) − offset_s(φ0) − e_paper,s| over the
    samples, e_s(φ0) interpolated along the reading's candidate rows (:func:`linear`) and ``offsets`` curves
    from :func:`offset_curves` (G at the paper's size; None: none).  Returns {"phi0", "e" (predicted, per
    sample), "deviation", "phis" (the rows' φ0)}."""
    key = DEFINITIONS[definition]
    phis = [r["phi0"] for r in rows]
    curves = {s: [seed_mean(r["e"][s][key]) if s in r["e"] and key in r["e"][s] else math.nan for r in rows]
              for s in SAMPLES}
    best = None
    for f in np.arange(PHI0_RANGE[0], PHI0_RANGE[1] + 1e-9, step):
        e = {s: linear(f, phis, curves[s]) - (linear(f, *offsets[s]) if offsets else 0.0) for s in SAMPLES}
        dev = max(abs(e[s] - PAPER_E[s]) for s in SAMPLES)
        if np.isfinite(dev) and (best is None or dev < best["deviation"] - 1e-12):
            best = {"phi0": round(float(f), 4), "e": e, "deviation": float(dev), "phis": phis}
    return best or {"phi0": math.nan, "e": {}, "deviation": math.nan, "phis": phis}


def with_n_l(rows: list[dict], cyclic_files) -> list[dict]:
    """The rows with the N_L per seed of the UC1-cyclic files (combined campaign files of one reading over φ0,
    the screen's) that match their reading and φ0; rows without a match keep theirs."""
    out = []
    for r in rows:
        n_l = r["n_l"]
        for ds in cyclic_files:
            phis = [float(x) for x in ds["initial_solid_fraction"].values] if "initial_solid_fraction" in ds.dims else []
            if reading_of(ds) == (r["lever_arm"], r["rolling_radius"]) and r["phi0"] in phis:
                c = _slice(ds, initial_solid_fraction=r["phi0"], scale=r["scale"])
                n_l = done_values(c, "UC1-cyclic", "initial_liquefaction_cycle")
        out.append({**r, "n_l": n_l})
    return out
