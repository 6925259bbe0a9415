"""The tables of the model chapter's study 'The paper at its own size', built from the combined files
``paper_size_*.nc`` by the rule of ``book/campaigns/paper_size.md`` (:mod:`liqdem.studies.paper_size`).

The study's rows are candidate rows (:func:`paper_size.candidates`): a reading of the rolling law at a cloud
solid fraction φ0.  The quick-scale screen is carried to the paper's 13 528 particles by the size offsets of
today's reading (quick − paper-size e, seed 1, interpolated in φ0: :func:`paper_size.offset_curves`).
Void ratios are dimensionless, θ_y in rad; N_L counts a seed that did not liquefy within
:data:`MAX_CYCLES` as that many.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from . import paper_size as ps
from .tables import number as book_number
from .figures import MONOTONIC, Plain, seed_span

MAX_CYCLES = 30
"""The screen's cycle limit of UC1-cyclic."""
OFFSET_SEEDS = [1]
"""The seeds whose quick − paper-size e carry the screen to the paper's size (``paper_size_phi0_paper`` ran these)."""
MAPS = ("phi0", "radius_ri_rj", "contact_radius_r_star")
"""The response maps over φ0 of the readings the study compares (``paper_size_<name>.nc``)."""


@dataclass
class Screen:
    """The study's files and what the rule reads from them: ``runs`` ({name: Dataset} of ``paper_size_*``),
    ``maps`` (the response maps), ``cands`` (every map's candidate rows with the screen's N_L), and the size
    offset curves of the global e (``curves``) and of the interior inset 3 d50 (``curves_i``), empty
    without the paper-size file of today's reading."""
    runs: dict
    maps: dict
    cands: list
    curves: dict = field(default_factory=dict)
    curves_i: dict = field(default_factory=dict)

    def offsets_at(self, r: dict) -> dict:
        """{sample: quick − paper-size global e} at the row's φ0."""
        return {s: ps.linear(r["phi0"], *c) for s, c in self.curves.items()}


def load(beyond) -> Screen:
    """The :class:`Screen` of the ``paper_size_*.nc`` files in ``beyond``."""
    runs = ps.load(beyond)
    maps = {k: v for k, v in runs.items() if k in MAPS}
    screens = [v for k, v in runs.items() if k.startswith("screen_")]
    cands = ps.with_n_l([r for ds in maps.values() for r in ps.candidates(ds)], screens)
    if not {"phi0", "phi0_paper"} <= set(runs):
        return Screen(runs, maps, cands)
    quick, paper = runs["phi0"], runs["phi0_paper"]
    return Screen(runs, maps, cands, ps.offset_curves(quick, paper, seeds=OFFSET_SEEDS),
                  ps.offset_curves(quick, paper, var="void_ratio_interior_3d50", seeds=OFFSET_SEEDS))


def reading(r: dict) -> str:
    """'contact_radius / ri_rj': a row's lever arm and radius convention."""
    return f"{r['lever_arm']} / {r['rolling_radius']}"


def fmt_n_l(v) -> str:
    """One seed's N_L, '> 30' where it did not liquefy within the screen's cycles."""
    return str(int(v)) if v > 0 else f"> {MAX_CYCLES}"


def _dash(v, fmt: str) -> str:
    return "–" if not np.isfinite(v) else format(v, fmt)


CANDIDATE_HEADER = ["reading (lever arm / k_r radius)", "θ_y (rad)", "φ0", "G: e UC1 / UC2 / UC3",
                    "I: e (inset 3 d50)", "responses UC1 UC2 UC3 (seeds 1–3)", "as the paper's", "median N_L",
                    "G at the paper's size: largest |Δe|", "I: largest |Δe|"]


def candidate_rows(sc: Screen) -> list[list[str]]:
    """One table row per candidate: reading, θ_y, φ0, seed-mean e in G and I, responses, cases as the
    paper's, the median N_L, and the largest |Δe| from the paper's in G carried to the paper's size and in I."""
    rows = []
    for r in sc.cands:
        devg = ps.deviation(r, "G", sc.offsets_at(r)) if sc.curves else float("nan")
        hit, done = ps.matches(r)
        rows.append([reading(r), f"{r['theta_y']:.1e}", f"{r['phi0']:.2f}",
                     " / ".join(f"{v:.3f}" for v in ps.e_in(r, "G").values()),
                     " / ".join(f"{v:.3f}" for v in ps.e_in(r, "I").values()),
                     " ".join(ps.letters(r["responses"][s]) for s in r["responses"]), f"{hit} of {done}",
                     _dash(ps.median_n_l(r, MAX_CYCLES), ".0f"), _dash(devg, ".3f"), f"{ps.deviation(r, 'I'):.3f}"])
    return rows


CALIBRATED_HEADER = ["reading", "definition", "φ0 (best)", "e UC1 / UC2 / UC3 there", "largest |Δe|",
                     "eligible (≤ 0.01)"]


def calibrated_phi0(sc: Screen) -> tuple[list[list[str]], dict]:
    """The φ0 that brings each reading closest to the paper's e in each definition
    (:func:`paper_size.calibrated_phi0`, G and I carried to the paper's size by the offsets where there are
    some): (table rows, {(map name, definition): the largest |Δe| there})."""
    rows, closest = [], {}
    for name, ds in sc.maps.items():
        rs = ps.candidates(ds)
        for d, off in (("G", sc.curves), ("I", sc.curves_i)):
            c = ps.calibrated_phi0(rs, d, off or None)
            closest[(name, d)] = c["deviation"]
            rows.append([reading(rs[0]), d + (" at 13 528" if off else " at quick"), f"{c['phi0']:.3f}",
                         " / ".join(f"{c['e'][s]:.3f}" for s in MONOTONIC), f"{c['deviation']:.3f}",
                         "yes" if c["deviation"] <= ps.E_TOL else "no"])
    return rows, closest


def closest_value(closest: dict | None) -> Plain:
    """The closest any row of :func:`calibrated_phi0` comes to the paper's three void ratios (the smallest
    largest |Δe|), to the void ratios' three decimals ("0.020"); "–" without rows."""
    return Plain(f"{min(closest.values()):.3f}" if closest else "–")


def eligible(closest: dict) -> list[tuple[str, str]]:
    """The (map name, definition) of :func:`calibrated_phi0` whose best φ0 meets the rule's tolerance."""
    return [k for k, v in closest.items() if v <= ps.E_TOL]


def pick_values(s3: dict) -> dict:
    """The rule's pick among the rows run at the paper's size (:func:`stage3`): ``ps3_pick`` (the row,
    '(the default)' where it is; '–' before any row has run there) and ``why``, the numbers of why it is
    picked (None before any row has run): ``others`` (the rows prepared with the paper's μ_prep),
    ``eligible`` (how many of them are eligible: every sample's e within ``e_tol`` of the paper's between
    the walls), ``default_eligible`` (the pick is the default, calibrated μ_prep, and eligible),
    ``only_eligible`` and ``deviation`` (the pick's largest |Δe|)."""
    pick = s3["pick"]
    if not pick:
        return {"ps3_pick": Plain("–"), "why": None}
    first = pick[0]
    others = [r for r in pick if not (s3["pick_is_default"] and r is first)]
    why = {"others": len(others), "eligible": sum(r["eligible"] for r in others), "e_tol": ps.E_TOL,
           "default_eligible": bool(s3["pick_is_default"] and first["eligible"]),
           "only_eligible": bool(s3["only_eligible"]), "deviation": float(first["deviation"])}
    return {"ps3_pick": Plain(f"{reading(first)} at φ0 {first['phi0']:.2f}"
                              + (" (the default)" if s3["pick_is_default"] else "")), "why": why}


def ranking(sc: Screen) -> dict[str, list[dict]]:
    """{definition: the candidates in the rule's order (:func:`paper_size.rank`)}; G carried to the paper's size."""
    return {d: ps.rank(sc.cands, d, offsets=sc.offsets_at if d == "G" and sc.curves else None) for d in ("G", "I")}


RANK_HEADER = ["rank", "reading", "φ0", "eligible (|Δe| ≤ 0.01)", "responses as the paper's", "|median N_L − 9|",
               "largest |Δe|"]


def rank_rows(ranked: list[dict], top: int = 5) -> list[list]:
    """Table rows of the first ``top`` ranked rows: rank, reading, φ0, eligible, score, N_L gap, |Δe|."""
    return [[k + 1, reading(x), f"{x['phi0']:.2f}", "yes" if x["eligible"] else "no",
             f"{x['score'][0]} of {x['score'][1]}", _dash(x["n_l_gap"], ".0f"), f"{x['deviation']:.3f}"]
            for k, x in enumerate(ranked[:top])]


def screen_values(sc: Screen, ranked_g: list[dict]) -> dict:
    """What the screen says: ``ps_screen_rows`` (each screened row's N_L per seed), ``ps_screen_best`` (the
    smallest median N_L), ``ps_screen_ei`` (the range of UC1's seed-mean interior e inset 3 d50) and
    ``ps_top2`` (the rule's first two rows, 'reading at φ0 …') and ``ps_screen_seeds`` (the number of seeds of
    a screened row, 'three'), ``ps_screen_seedlist`` (their seeds, '1–3'), ``ps_max_cycles`` and
    ``ps_offset_seeds`` (:data:`MAX_CYCLES`, :data:`OFFSET_SEEDS`); '–' / 'not run yet' without a screen."""
    screened = [r for r in sc.cands if r["n_l"] is not None]
    gaps = [ps.median_n_l(r, MAX_CYCLES) for r in screened]
    e_i = [ps.e_in(r, "I")["UC1"] for r in screened]
    per_row = [f"{reading(r)} at φ0 {r['phi0']:.1f}: " + ", ".join(fmt_n_l(v) for v in r["n_l"]) for r in screened]
    return {"ps_screen_rows": Plain("; ".join(per_row) or "not run yet"),
            "ps_screen_best": Plain(f"{min(gaps):.0f}" if gaps else "–"),
            "ps_screen_ei": Plain(f"{min(e_i):.2f}–{max(e_i):.2f}" if e_i else "–"),
            "ps_top2": Plain(" and ".join(f"{reading(x)} at φ0 {x['phi0']:.2f}" for x in ranked_g[:2])),
            "ps_screen_seeds": Plain(" / ".join(book_number(n) for n in sorted({len(r["n_l"]) for r in screened}))
                                     or "–"),
            "ps_screen_seedlist": Plain(seed_span([x for r in screened for x in r["seeds"]])),
            "ps_max_cycles": MAX_CYCLES, "ps_offset_seeds": Plain(seed_span(OFFSET_SEEDS))}


def _ran(r: dict, test: str) -> bool:
    return any(x is not None for x in r["responses"].get(test, []))


def _cells(r: dict, label: str, size: str, pruned: dict | None = None) -> list[str]:
    pruned = pruned or {}

    def e(d):
        return " / ".join(_dash(v, ".3f") for v in (ps.e_in(r, d).get(s, np.nan) for s in MONOTONIC))
    letters = " ".join("·" * len(r["seeds"]) if s in pruned and not _ran(r, s) else ps.letters(r["responses"].get(s, []))
                       for s in MONOTONIC)
    nl = ("pruned" if "UC1-cyclic" in pruned else "–" if r["n_l"] is None or not np.isfinite(r["n_l"]).any()
          else ", ".join(fmt_n_l(v) for v in r["n_l"] if np.isfinite(v)))
    hit, done = ps.matches(r)
    return [label, size, e("G"), e("I"), letters, f"{hit} of {done}", nl]


STAGE3_HEADER = ["row", "size (particles)", "G: e UC1 / UC2 / UC3", "I: e (inset 3 d50)",
                 "responses UC1 UC2 UC3 (seeds 1–3; · not run: pruned)", "as the paper's", "N_L per seed"]


def stage3(sc: Screen, ranked_g: list[dict], default: xr.Dataset | None) -> dict:
    """Stage 3: the rule's first two rows at quick scale and at the paper's size, beside the default's
    paper-size ensemble ``default`` (a compact ensemble file, :func:`paper_size.ensemble_row`).

    Returns ``rows`` (the table, :data:`STAGE3_HEADER`); ``pruned``, a list of (test, row label, the
    numbers that pruned it, :func:`paper_size.pruned`) of the tests not run at the paper's size; ``uc3``
    (the first row's UC3 responses at the paper's size, those not run left out), ``uc3_letters`` and
    ``uc3_flows`` (how many flow); ``premise_holds``, whether none flows, the premise of the pruning (None
    if none ran); ``e_shift`` (quick − paper-size seed-mean global e of every sample run at both sizes) and
    ``denser`` (whether every one is denser at the paper's size; None without any); ``moves``, the counts
    ``ps3_less_loose``, ``ps3_same``, ``ps3_looser`` of (sample, seed) responses at the paper's size against
    quick (:func:`paper_size.size_change`), their sum ``ps3_cases`` and the seeds run there, ``ps3_seeds``; ``pick`` (the rows run at the
    paper's size and the default's in the rule's order, G), ``pick_is_default`` and ``only_eligible``
    (whether the rule's pick is the default's row, and the one eligible row)."""
    at_paper = [r for k, ds in sc.runs.items() if k.startswith("stage3_") for r in ps.candidates(ds, scale="paper")]
    default_row = ps.ensemble_row(default) if default is not None else None
    pairs = [(x, next((r for r in at_paper if ps.same_row(r, x)), None)) for x in ranked_g[:2]]
    rows, pruned = [], []
    for x, paper_r in pairs:
        label = f"{reading(x)}, φ0 {x['phi0']:.2f}"
        cut = ps.pruned(x, MAX_CYCLES)
        rows.append(_cells(x, label, "quick (4 000)"))
        if paper_r is not None:
            rows.append(_cells(paper_r, label, "paper (13 528)", cut))
        pruned += [(t, label, why) for t, why in cut.items() if paper_r is None or not _ran(paper_r, t)]
    if default_row is not None:
        rows.append(_cells(default_row, f"the default: {reading(default_row)}, φ0 {default_row['phi0']:.2f}, "
                                        "calibrated μ_prep", "paper (13 528)"))
    first = pairs[0][1] if pairs else None
    uc3 = [x for x in (first["responses"]["UC3"] if first else []) if x is not None]
    change = ps.size_change([(x, r) for x, r in pairs if r is not None])
    moves = {f"ps3_{k}": change[k] for k in ("less_loose", "same", "looser")}
    pick = ps.rank(at_paper + ([default_row] if default_row else []), "G")
    return {"rows": rows, "pruned": pruned, "uc3": uc3, "uc3_letters": ps.letters(uc3), "uc3_flows": uc3.count("flows"),
            "premise_holds": "flows" not in uc3 if uc3 else None, "e_shift": change["e_shift"],
            "denser": min(change["e_shift"]) > 0 if change["e_shift"] else None,
            "moves": {**moves, "ps3_cases": sum(moves.values()),
                      "ps3_seeds": Plain(seed_span([x for r in at_paper for x in r["seeds"]]))}, "pick": pick,
            "pick_is_default": bool(pick and default_row is not None and ps.same_row(pick[0], default_row)),
            "only_eligible": bool(pick and pick[0]["eligible"] and sum(r["eligible"] for r in pick) == 1)}


def default_ensemble(beyond) -> xr.Dataset | None:
    """The default's paper-size ensemble ``paper_size_default.nc`` of ``beyond`` (None if not there)."""
    f = Path(beyond) / "paper_size_default.nc"
    return xr.load_dataset(f) if f.exists() else None
