"""Is the preparation quasi-static?  The rate check of ``preparation_checks.nc`` as the chapter's two
tables and its numbers.

The pairs, seed groups and bounds are those of :mod:`.preparation_checks`; this module only lays
them out: void ratios to 4 decimals, rate factors f of the inertial number I (1, 0.5, 0.25).
"""

from __future__ import annotations

import numpy as np

from . import preparation_checks as pc
from ..presets import STUDY_CLOUD
from .tables import Plain, seed_span

PAIR_HEADER = ["sample", "boundary", "seed", "I", "e at I", "e at I/2", "Δe", "e at I/4 (Δ from I/2)",
               "interior e (walls; I → I/2 → I/4)", "steps to 20 kPa"]
GROUP_HEADER = ["sample", "boundary", "seeds", "seed scatter of e at I", "seed mean of e(I/2) − e(I)",
                "seed mean of e(I/4) − e(I)", "interior: seed scatter at I", "interior: e(I/2) − e(I)",
                "interior: e(I/4) − e(I)"]


def pair_rows(pairs: list[dict]) -> list[list]:
    """One row per (sample, boundary, seed) prepared at I and I/2 (:data:`PAIR_HEADER`)."""
    rows = []
    for p in pairs:
        e, ei, fs = p["e"], p["e_interior"], sorted(p["e"], reverse=True)
        quarter = f"{e[0.25]:.4f} ({e[0.25] - e[0.5]:+.4f})" if 0.25 in e else "–"
        interior = "–" if np.isnan(ei[1.0]) else " → ".join(f"{ei[f]:.4f}" for f in fs)
        rows.append([p["sample"], p["boundary"], p["seed"], f"{p['inertial_number']:.1e}", f"{e[1.0]:.4f}",
                     f"{e[0.5]:.4f}", f"{p['de']:+.4f}", quarter, interior,
                     " → ".join(str(p["steps_low"][f]) for f in fs)])
    return rows


def _pm(g: dict | None, f: float) -> str:
    """A group's seed-mean shift at factor f ± its standard error, "–" where not run."""
    return "–" if g is None or f not in g["shift"] else f"{g['shift'][f]:+.4f} ± {g['sem'][f]:.4f}"


def group_rows(groups: dict) -> list[list]:
    """One row per (sample, boundary) seed group (:data:`GROUP_HEADER`); ``groups`` maps interior (bool)
    to the groups of :func:`.preparation_checks.seed_mean_changes`."""
    rows = []
    for g in groups[False]:
        gi = next((x for x in groups[True] if (x["sample"], x["boundary"]) == (g["sample"], g["boundary"])), None)
        rows.append([g["sample"], g["boundary"], len(g["seeds"]), f"{g['scatter']:.4f}", _pm(g, 0.5), _pm(g, 0.25),
                     "–" if gi is None else f"{gi['scatter']:.4f}", _pm(gi, 0.5), _pm(gi, 0.25)])
    return rows


def _four(x: float) -> Plain | None:
    return None if np.isnan(x) else Plain(f"{x:.4f}")


def _span(values) -> Plain:
    v = [x for x in values if np.isfinite(x)]
    return Plain("–" if not v else f"{min(v):.4f}–{max(v):.4f}")


def check(checks) -> dict:
    """The rate check of ``checks`` (``preparation_checks.nc``, or None): ``pairs`` and ``groups`` (rows
    for the two tables; ``pairs`` None without the file), ``reading`` ("rate-free", "rate-dependent",
    or "not run"), and ``values`` by glue name: the largest single change per boundary (``rate_periodic``,
    ``rate_walls``, ``rate_walls_int``) and the largest seed-mean shift (``rate_mean_*``; each None where not
    run), the bound :data:`.preparation_checks.RATE_BOUND` (``rate_bound``), the seeds (``rate_seeds``,
    '1–3'), the study's cloud the check prepares (``rate_cloud``, :data:`liqdem.presets.STUDY_CLOUD`), the
    seed scatter of e and of the interior e (``rate_scatter``, ``rate_scatter_int``: min–max) and the
    interior's standard errors (``rate_sem_int``); ``within``, whether each seed-mean shift lies within the
    bound, by the glue name of its reading (``rate_mean_*_ok``: True, False, None where not run);
    ``n_seeds``, how many seeds; and ``trend``, (k, n): in k of the n walled groups run at I/4 the interior
    shift grows as the rate falls (None where none ran at I/4)."""
    pairs = [] if checks is None else pc.rate_pairs(checks)
    groups = {False: pc.seed_mean_changes(pairs), True: pc.seed_mean_changes(pairs, True)}
    values, within = {}, {}
    for name, b, interior in (("rate_periodic", "periodic", False), ("rate_walls", "walls", False),
                              ("rate_walls_int", "walls", True)):
        values[name] = _four(pc.worst_rate_change(pairs, b, interior))
        w = pc.worst_mean_shift(groups[interior], b)
        mean = name.replace("rate_", "rate_mean_")
        values[mean] = _four(w)
        within[mean + "_ok"] = None if np.isnan(w) else bool(w < pc.RATE_BOUND)
    seeds = {k for g in groups[False] for k in g["seeds"]}
    values["rate_seeds"] = Plain(seed_span(seeds))
    values["rate_bound"] = Plain(f"{pc.RATE_BOUND:g}")
    values["rate_cloud"] = Plain(f"{STUDY_CLOUD:g}")
    values["rate_scatter"] = _span(g["scatter"] for g in groups[False])
    values["rate_scatter_int"] = _span(g["scatter"] for g in groups[True])
    values["rate_sem_int"] = _span(x for g in groups[True] for x in g["sem"].values())
    trend = [t for t in (pc.grows_as_rate_falls(g) for g in groups[True]) if t is not None]
    wm = [pc.worst_mean_shift(groups[False], b) for b in ("periodic", "walls")]
    reading = "not run" if np.isnan(wm).any() else ("rate-free" if max(wm) < pc.RATE_BOUND else "rate-dependent")
    return {"pairs": None if checks is None else pair_rows(pairs), "groups": group_rows(groups),
            "reading": reading, "values": values, "within": within, "n_seeds": len(seeds),
            "trend": (sum(trend), len(trend)) if trend else None}
