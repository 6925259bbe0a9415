"""The model-form study of the book's model chapter: which boundary and rolling reading come closest
to the paper, from the paper's own preparation (μ_prep 0.12 / 0.18 / 0.20, no tuning).

Inputs (all in ``book/data/beyond/``):

* ``model_form_<lever_arm>.nc`` – the combined files (kind ``campaign``) of the campaigns
  ``book/campaigns/model_form_<lever_arm>.yaml``: the four tests × seeds × boundary at quick scale;
* ``preparation_checks.nc`` – the walled samples at the paper's size (:mod:`liqdem.studies.preparation_checks`).

A row of the study is a (boundary, lever arm) pair.  Its observables per seed: the void ratio of
the three samples, the response type of UC1, UC2, UC3 (:data:`liqdem.claims.responses.RESPONSES`) and N_L of
UC1-cyclic.  Its distance to the paper is the mean |e − e_paper| over the three samples, at quick
scale for a periodic row (a periodic cell has no wall zone, so its e hardly depends on the size) and
at the paper's size for a walled row (the wall zone's share of the volume shrinks with the size).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..campaign import done_values, liquefied_n_l
from ..claims.responses import LETTER, PAPER_RESPONSE, response_names
from ..paper import TABLE1

SAMPLES = ("UC1", "UC2", "UC3")
PAPER_E = {"UC1": TABLE1.void_ratio_uc1, "UC2": TABLE1.void_ratio_uc2, "UC3": TABLE1.void_ratio_uc3}
PAPER_NL = 9
"""The paper's cycle of initial liquefaction of UC1-cyclic; the target band is ±2."""
LEVER_ARM_ORDER = ("contact_radius", "overlap", "length", "radius")
MIN_SEEDS = 3
"""The seeds a row needs to be ranked: each sample at quick scale and, for walls, at the paper's size."""


def load(beyond: Path | str):
    """The model-form campaign files of ``beyond`` joined along ``lever_arm`` (None if there are none)."""
    import xarray as xr
    files = sorted(Path(beyond).glob("model_form_*.nc"))
    if not files:
        return None
    parts = [xr.load_dataset(f) for f in files]
    ds = xr.concat(parts, dim="lever_arm", data_vars="all", coords="minimal", compat="override", join="outer")
    order = [a for a in LEVER_ARM_ORDER if a in ds["lever_arm"].values]
    return ds.sel(lever_arm=order, scale="quick")


def clouds(beyond: Path | str) -> str:
    """The solid fraction of the initial cloud the model-form campaign files of ``beyond`` ran at (their
    specs' override, else the preparation's default), as few digits as it needs, '0.45'; 'a / b' where the
    files differ; '–' without files."""
    import json
    import xarray as xr
    from ..presets import STUDY_CLOUD
    got = []
    for f in sorted(Path(beyond).glob("model_form_*.nc")):
        with xr.open_dataset(f) as ds:
            over = json.loads(ds.attrs.get("campaign_spec", "{}")).get("overrides", {})
        got.append(float(over.get("initial_solid_fraction", STUDY_CLOUD)))
    return " / ".join(f"{x:g}" for x in sorted(set(got))) or "–"


def paper_scale_walls(checks) -> dict:
    """{lever_arm: {sample: array of global e over seeds}} of the paper-scale walled samples."""
    out: dict = {}
    if checks is None:
        return out
    sel = checks["group"].values == "paper_walls"
    for arm, s, e in zip(checks["lever_arm"].values[sel], checks["sample"].values[sel],
                         checks["void_ratio"].values[sel]):
        out.setdefault(str(arm), {}).setdefault(str(s), []).append(float(e))
    return {a: {s: np.array(v) for s, v in d.items()} for a, d in out.items()}


def row_summary(ds, boundary: str, lever_arm: str, paper_walls: dict) -> dict:
    """Observables of one study row (see the module docstring); NaN / '–' where not run."""
    r = ds.sel(boundary=boundary, lever_arm=lever_arm)
    tests = list(r["test"].values)
    seeds = [int(s) for s in r["seed"].values]
    out = {"boundary": boundary, "lever_arm": lever_arm, "seeds": seeds}
    for s in SAMPLES:
        out[f"e_{s}"] = done_values(r, s, "void_ratio_before_shear")
        if "void_ratio_interior_before_shear" in r:
            out[f"e_interior_{s}"] = done_values(r, s, "void_ratio_interior_before_shear")
        out[f"response_{s}"] = response_names(done_values(r, s, "response") if "response" in r
                                              else np.full(len(seeds), np.nan))
    # a file without a UC1-cyclic column: no reading joined into it has run that test
    out["n_l"] = (done_values(r, "UC1-cyclic", "initial_liquefaction_cycle") if "UC1-cyclic" in tests
                  else np.full(len(seeds), np.nan))
    return _finish(out, paper_walls)


def _finish(out: dict, paper_walls: dict) -> dict:
    """The derived observables of a row dict that holds its per-seed values: the ordering per seed,
    the distance to the paper's e, the responses as the paper's and N_L within its band."""
    boundary, lever_arm, seeds = out["boundary"], out["lever_arm"], out["seeds"]
    e = {s: out[f"e_{s}"] for s in SAMPLES}
    out["ordered"] = [bool(e["UC1"][k] < e["UC2"][k] < e["UC3"][k]) if not np.isnan([e[s][k] for s in SAMPLES]).any()
                      else None for k in range(len(seeds))]
    if boundary == "walls":
        pw = paper_walls.get(lever_arm, {})
        means = {s: float(np.mean(pw[s])) if s in pw and len(pw[s]) else np.nan for s in SAMPLES}
        out["distance_scale"] = "paper"
        out["paper_scale_seeds"] = min((len(pw.get(s, ())) for s in SAMPLES), default=0)
    else:
        means = {s: float(np.nanmean(e[s])) if np.isfinite(e[s]).any() else np.nan for s in SAMPLES}
        out["distance_scale"] = "quick"
    out["e_mean_for_distance"] = means
    out["distance"] = float(np.mean([abs(means[s] - PAPER_E[s]) for s in SAMPLES]))
    matches = [out[f"response_{s}"][k] == PAPER_RESPONSE[s] for s in SAMPLES for k in range(len(seeds))
               if out[f"response_{s}"][k] is not None]
    out["response_matches"] = (int(sum(matches)), len(matches))
    nl = out["n_l"][np.isfinite(out["n_l"])]
    out["n_l_within"] = (int(np.sum(np.abs(nl - PAPER_NL) <= 2)), int(nl.size))
    return out


def size_row(size, boundary: str, lever_arm: str, seeds=(1, 2, 3), scale: str = "quick") -> dict:
    """The row dict (as :func:`row_summary`'s) of the default configuration from the size-check file
    ``size.nc`` (:func:`liqdem.studies.ensemble.size_check`) at ``scale`` for ``seeds``; no distance (the
    calibrated row is matched to the paper's e by construction)."""
    d = size.sel(scale=scale, seed=list(seeds))
    out = {"boundary": boundary, "lever_arm": lever_arm, "seeds": [int(x) for x in seeds], "run": True}
    for s in SAMPLES:
        t = d.sel(size_test=s)
        out[f"e_{s}"] = t["void_ratio_before_shear"].values.astype(float)
        out[f"e_interior_{s}"] = t["void_ratio_interior_before_shear"].values.astype(float)
        out[f"response_{s}"] = response_names(t["response"].values)
    out["n_l"] = d["cyclic_initial_liquefaction_cycle"].values.astype(float)
    return _finish(out, {})


def campaign_row(ds, boundary: str) -> dict:
    """The row dict of a campaign file over test × seed × scale × lever_arm (one reading, one
    boundary, e.g. ``book/campaigns/calibrated_length.yaml``); no distance, as :func:`size_row`."""
    ds = ds.sel(scale="quick") if "scale" in ds.dims else ds
    arm = str(ds["lever_arm"].values[0])
    return {**row_summary(ds.expand_dims(boundary=[boundary]), boundary, arm, {}), "run": True}


STUDY_LEVER_ARMS = ("contact_radius", "overlap", "length")
"""The readings of μ_r = 12 the study compares (``book/campaigns/model_form_<lever_arm>.yaml``)."""
BOUNDARIES = ("periodic", "walls")


def _not_run(boundary: str, lever_arm: str) -> dict:
    nan3 = np.full(3, np.nan)
    out = {"boundary": boundary, "lever_arm": lever_arm, "seeds": [], "n_l": np.array([]), "ordered": [],
           "distance": np.nan, "distance_scale": "paper" if boundary == "walls" else "quick",
           "paper_scale_seeds": 0, "response_matches": (0, 0), "n_l_within": (0, 0), "run": False}
    for s in SAMPLES:
        out[f"e_{s}"], out[f"e_interior_{s}"], out[f"response_{s}"] = nan3, nan3, []
    return out


def rows(ds, checks=None) -> list[dict]:
    """Every (boundary, lever arm) row of the study, in :data:`STUDY_LEVER_ARMS` × :data:`BOUNDARIES`
    order; a row whose campaign file is not there has ``run`` False and NaN observables."""
    pw = paper_scale_walls(checks)
    have = set(ds["lever_arm"].values) if ds is not None else set()
    arms = list(STUDY_LEVER_ARMS) + [a for a in (ds["lever_arm"].values if ds is not None else ())
                                     if a not in STUDY_LEVER_ARMS]
    return [{**row_summary(ds, b, a, pw), "run": True} if a in have else _not_run(b, a)
            for a in arms for b in BOUNDARIES]


def ranked(r: dict) -> bool:
    """Whether a row takes part in the choice: its three samples ran for at least :data:`MIN_SEEDS` seeds
    (and, for walls, at the paper's size)."""
    return (np.isfinite(r["distance"]) and min(int(np.isfinite(r[f"e_{s}"]).sum()) for s in SAMPLES) >= MIN_SEEDS
            and (r["distance_scale"] == "quick" or r.get("paper_scale_seeds", 0) >= MIN_SEEDS))


def closest(study_rows: list[dict]) -> dict | None:
    """The :func:`ranked` row with the smallest distance to the paper's void ratios; None if there is none."""
    ok = [r for r in study_rows if ranked(r)]
    return min(ok, key=lambda r: r["distance"]) if ok else None


def name(r: dict) -> str:
    """'walls / contact_radius'."""
    return f"{r['boundary']} / {r['lever_arm']}"


def _seeds_with(r: dict, key: str) -> int:
    return int(np.isfinite(np.asarray(r[key], float)).sum())


def counts(study_rows: list[dict]) -> tuple[int, int]:
    """(rows whose three samples ran for ≥ :data:`MIN_SEEDS` seeds, of those the rows whose UC1-cyclic ran
    for as many)."""
    done = [r for r in study_rows if r["run"] and min(_seeds_with(r, f"e_{s}") for s in SAMPLES) >= MIN_SEEDS]
    return len(done), sum(1 for r in done if _seeds_with(r, "n_l") >= MIN_SEEDS)


def runner_up(study_rows: list[dict]) -> dict | None:
    """The :func:`ranked` row second closest to the paper; None if fewer than two rows are ranked."""
    ok = sorted((r for r in study_rows if ranked(r)), key=lambda r: r["distance"])
    return ok[1] if len(ok) > 1 else None


def quick_scale_delta(r: dict, ref: dict) -> np.ndarray | None:
    """Mean quick-scale e of ``r`` minus that of ``ref``, per sample (shape (3,)); None where a sample
    of ``r`` has not run.  How a walled row without paper-scale samples compares with a ranked one."""
    if not r["run"] or min(_seeds_with(r, f"e_{s}") for s in SAMPLES) == 0:
        return None
    return np.array([np.nanmean(r[f"e_{s}"]) - np.nanmean(ref[f"e_{s}"]) for s in SAMPLES])


def unranked_walls(study_rows: list[dict], best: dict | None) -> list[tuple[dict, np.ndarray | None]]:
    """The walled rows that are not ranked yet, each with :func:`quick_scale_delta` against ``best``
    (only when ``best`` is a walled row: a periodic one is not comparable at quick scale)."""
    if best is None or best["boundary"] != "walls":
        return []
    return [(r, quick_scale_delta(r, best)) for r in study_rows
            if r["boundary"] == "walls" and r is not best and not ranked(r)]


def denser(delta: np.ndarray | None) -> bool | None:
    """Whether a :func:`quick_scale_delta` says denser in every sample (None: not run)."""
    return None if delta is None else bool((np.asarray(delta) < 0).all())


def walls_size_order(study_rows: list[dict]) -> dict | None:
    """Does the quick-scale order of density of the ranked walled rows hold at the paper's size?

    Returns {"quick": [names], "paper": [names]} (each densest first, by the mean e over the three
    samples: seed means at quick scale, paper-scale means as the distance uses) and "same" (bool);
    None with fewer than two ranked walled rows."""
    walls = [r for r in study_rows if r["boundary"] == "walls" and ranked(r)]
    if len(walls) < 2:
        return None
    quick = sorted(walls, key=lambda r: np.mean([np.nanmean(r[f"e_{s}"]) for s in SAMPLES]))
    paper = sorted(walls, key=lambda r: np.mean([r["e_mean_for_distance"][s] for s in SAMPLES]))
    return {"quick": [name(r) for r in quick], "paper": [name(r) for r in paper],
            "same": [name(r) for r in quick] == [name(r) for r in paper]}


def best_on_n_l(study_rows: list[dict]) -> list[dict]:
    """The rows whose UC1-cyclic liquefies within the paper's N_L ± 2 in most of their seeds."""
    return [r for r in study_rows if r["run"] and r["n_l_within"][1] and 2 * r["n_l_within"][0] > r["n_l_within"][1]]


def best_on_responses(study_rows: list[dict]) -> list[dict]:
    """The rows with the most monotonic responses as the paper's (D / Q / F), ties all kept."""
    top = max((r["response_matches"][0] for r in study_rows if r["run"] and r["response_matches"][1]), default=None)
    return [] if top is None else [r for r in study_rows
                                   if r["run"] and r["response_matches"][1] and r["response_matches"][0] == top]


def fmt_seeds(v, spread) -> str:
    """The finite values of ``v`` (one per seed) as the book's tables write them: '–' for none, the value
    (three decimals) for one, ``spread(values)`` for more."""
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return "–"
    return spread(v) if v.size > 1 else f"{v[0]:.3f}"


def _fmt_e(v) -> str:
    """'mean [min–max]' over the seeds (:func:`fmt_seeds`)."""
    return fmt_seeds(v, lambda x: f"{x.mean():.3f} [{x.min():.3f}–{x.max():.3f}]")


def _fmt_distance(r: dict) -> str:
    """'0.025 (paper)'; a walled row with fewer than :data:`MIN_SEEDS` paper-scale seeds is shown but not ranked."""
    if not np.isfinite(r["distance"]):
        return "–"
    k = r.get("paper_scale_seeds", 0)
    if r["distance_scale"] == "paper" and k < MIN_SEEDS:
        return f"{r['distance']:.3f} (paper, {k} seed{'s' if k != 1 else ''}: not ranked)"
    return f"{r['distance']:.3f} ({r['distance_scale']})"


def fmt_cycle(x) -> str:
    """One N_L: '10', '–' (not run) or 'none' (no initial liquefaction within the cycle limit, stored as a value ≤ 0)."""
    return "–" if not np.isfinite(x) else (str(int(x)) if x > 0 else "none")


def fmt_n_l(r: dict) -> str:
    """N_L per seed: '10 8 –', each as :func:`fmt_cycle`."""
    return " ".join(fmt_cycle(x) for x in r["n_l"])


def behaviour(r: dict) -> dict:
    """A row's observables other than the void ratio: ``matches`` (responses as the paper's, of those run),
    ``liquefied`` (seeds whose UC1-cyclic liquefied) of ``ran`` (seeds it ran) and ``within`` (seeds with
    N_L within :data:`PAPER_NL` ± 2)."""
    nl = np.asarray(r["n_l"], float)
    return {"matches": r["response_matches"], "liquefied": int(np.sum(nl > 0)), "ran": int(np.isfinite(nl).sum()),
            "within": r["n_l_within"][0]}


def mean_n_l(r: dict) -> float:
    """Seed mean of a row's N_L over the seeds that liquefied; NaN if none did (or none ran)."""
    hit = liquefied_n_l(r["n_l"])
    return float(hit.mean()) if hit.size else np.nan


def n_l_bracket(study_rows: list[dict]) -> tuple[dict, bool]:
    """({lever arm: :func:`mean_n_l`}, whether the paper's N_L lies strictly between the means of
    exactly two rows that liquefied): do two readings at the same density bracket the paper's cycle?"""
    means = {r["lever_arm"]: mean_n_l(r) for r in study_rows}
    lo_hi = sorted(v for v in means.values() if np.isfinite(v))
    return means, len(lo_hi) == 2 and lo_hi[0] < PAPER_NL < lo_hi[1]


def reading_contrast(study_rows: list[dict], a: str, b: str) -> list[dict]:
    """Per boundary where both readings ``a`` and ``b`` ran: the largest difference of their mean
    quick-scale void ratios over the three samples and their N_L per seed, i.e. how far two readings
    differ in density and how far in the cyclic test."""
    by = {(r["boundary"], r["lever_arm"]): r for r in study_rows if r["run"]}
    out = []
    for bd in BOUNDARIES:
        ra, rb = by.get((bd, a)), by.get((bd, b))
        if ra is None or rb is None:
            continue
        d = quick_scale_delta(ra, rb)
        out.append({"boundary": bd, "max_de": float(np.nanmax(np.abs(d))) if d is not None else np.nan,
                    "n_l_a": fmt_n_l(ra), "n_l_b": fmt_n_l(rb)})
    return out


def table_rows(study_rows: list[dict]) -> list[list[str]]:
    """Rows of the book's table: one line per study row."""
    out = []
    for r in study_rows:
        if not r.get("run", True):
            out.append([r["boundary"], r["lever_arm"], "not run yet"] + ["–"] * (len(TABLE_HEADER) - 3))
            continue
        resp = " ".join("".join(LETTER.get(x, "·") if x else "–" for x in r[f"response_{s}"]) for s in SAMPLES)
        nl = fmt_n_l(r)
        interior = (" / ".join(_fmt_e(r[f"e_interior_{s}"]).split(" ")[0] for s in SAMPLES)
                    if r["boundary"] == "walls" and f"e_interior_UC1" in r else "")
        m = r["response_matches"]
        out.append([r["boundary"], r["lever_arm"]] + [_fmt_e(r[f"e_{s}"]) for s in SAMPLES]
                   + [interior, resp, nl,
                      _fmt_distance(r),
                      f"{m[0]}/{m[1]}" if m[1] else "–",
                      " ".join("✔" if o else ("✘" if o is False else "–") for o in r["ordered"])])
    return out


TABLE_HEADER = ["boundary", "lever arm", "e UC1", "e UC2", "e UC3", "interior e (mean, UC1/UC2/UC3)",
                "responses per seed (UC1 UC2 UC3)", "N_L per seed", "distance to the paper's e",
                "responses as the paper's", "UC1 < UC2 < UC3 per seed"]
