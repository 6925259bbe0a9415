"""The micromechanics chapter's section on the sliding-fraction check: its tables and the values of its
sentences, read from ``book/data/beyond/sliding_check.json`` (written by :mod:`liqdem.studies.sliding_check`).

Each ``*_table`` returns ``(rows, header)`` for :func:`liqdem.studies.tables.html_table`; :func:`book_values`
returns the glued values and the verdict's case.  Fractions are shown in %, differences in points (of %),
p' in kPa, strains γ in %.  A record of the shared case counts as *live* while p' in both codes is at least
:data:`LIVE` of its value after the relaxation; past that the packing has liquefied.
"""

from __future__ import annotations

import math
from pathlib import Path

from .sources import beyond_dir, load_json
from .tables import Plain, short_commit

FILE = "sliding_check.json"
TOLERANCE = "0.001"
"""The tolerance ε of the chapter's ``sliding_fraction`` (|F_s| ≥ (1 − ε)·μF_n), as keyed in the file."""
EXACT, NEAR = "0.0", "1e-09"
"""The exact cap test and the cap to rounding (ε = 1e-9, which counts what the kernel flagged)."""
LIVE = 0.05
"""A shared-case record is live while p' ≥ LIVE × p' after the relaxation, in both codes."""
AGREE_POINTS = 3.0
"""The two codes agree when no live fraction differs by more than this (points): about three standard
deviations of the difference of two independent counts of a fraction near 30 % among ~4500 contacts."""
BAND = (0.02, 0.10)
"""The chapter's band of shear strain (1) for the sliding fraction (micromechanics.sliding)."""

ROLLING_WORDS = {"paper": "rolling, L_r = μ_r·a", "radius": "rolling, L_r = μ_r·R*", "mu_r_0.12": "rolling, μ_r read as 0.12"}
"""The variants' rolling springs as the table names them (:data:`liqdem.studies.sliding_check.ROLLING`)."""

SHARED_STRAINS = (0.0, 0.005, 0.01, 0.02, 0.04, 0.10)
"""γ (1) of the records shown for the shared case without rolling resistance."""
VARIANT_PICKS = (("base", 0.01), ("drained", 0.01), ("drained", 0.10), ("mu_0.5", 0.02), ("drained_mu_0.5", 0.10),
                 ("damping_0.2", 0.01), ("slow_rate", 0.01), ("rolling_paper", 0.01), ("rolling_paper", 0.10),
                 ("drained_rolling_paper", 0.10), ("rolling_radius", 0.02), ("rolling_mu_r_0.12", 0.01))
"""(variant, γ) of the variants table's rows: the record nearest γ in each."""


def load(d=None) -> dict | None:
    """The check's record from ``book/data/beyond`` (or the folder ``d``); None when it is not there."""
    return load_json(Path(beyond_dir() if d is None else d) / FILE)


def _pc(x, f=".1f") -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(100.0 * x, f)


def _span(xs, f=".0f", scale=100.0) -> Plain:
    """"lo–hi" of the values ``xs`` times ``scale`` (fractions in %), or one value when they round alike."""
    lo, hi = format(scale * min(xs), f), format(scale * max(xs), f)
    return Plain(lo if lo == hi else f"{lo}–{hi}")


def _sci(x: float) -> str:
    """10⁻⁷ or 3.5 × 10⁻⁴ (x > 0)."""
    e = math.floor(math.log10(x) + 1e-12)
    m = x / 10.0 ** e
    sup = str(e).translate(str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"))
    return f"10{sup}" if abs(m - 1.0) < 1e-9 else f"{m:.2g} × 10{sup}"


def _eps_header(d: dict) -> list[str]:
    return [f"ε = {_sci(t) if t > 0 else 0}" for t in d["tolerances"]]


def nearest(records: list[dict], g: float) -> dict:
    """The record with γ nearest ``g`` (1)."""
    return min(records, key=lambda r: abs(r["shear_strain"] - g))


def band(d: dict, lo: float = BAND[0], hi: float = BAND[1]) -> list[tuple[str, dict]]:
    """(test, snapshot) of the chapter's histories with lo ≤ γ ≤ hi (a little slack for the snapshot steps)."""
    return [(t, r) for t, h in d["histories"].items() for r in h["snapshots"]
            if lo - 0.002 <= r["shear_strain"] <= hi + 0.002]


def pairs(d: dict, variants=None, live: bool | None = True, g_min: float = 0.0):
    """(variant, liqdem record, YADE record) of the shared case at the same step, γ ≥ ``g_min``: the live ones
    (``live`` True), the liquefied ones (False) or all (None)."""
    for v, x in d["shared_case"].items():
        if (variants is not None and v not in variants) or not x.get("yade"):
            continue
        p0 = min(x["liqdem"][0]["p"], x["yade"][0]["p"])
        for a, b in zip(x["liqdem"], x["yade"]):
            alive = min(a["p"], b["p"]) >= LIVE * p0
            if a["shear_strain"] >= g_min - 1e-9 and (live is None or alive == live):
                yield v, a, b


def max_difference(d: dict, variants=None, live: bool | None = True) -> float:
    """The largest |liqdem − YADE| (1) of the fraction at the cap over the tolerances and the records of
    :func:`pairs` (NaN when there is none)."""
    diffs = [abs(a["fractions"][t] - b["fractions"][t]) for _, a, b in pairs(d, variants, live) for t in a["fractions"]]
    return max(diffs) if diffs else math.nan


def label(case: dict, base: dict) -> str:
    """A variant's name from its settings: drained or undrained, then what differs from ``base``."""
    words = ["drained" if case["drained"] else "undrained"]
    words += [f"μ = {case['mu']:g}"] if case["mu"] != base["mu"] else []
    words += [f"α = {case['damping']:g}"] if case["damping"] != base["damping"] else []
    words += [f"ε̇_a = {case['erate']:g} s⁻¹"] if case["erate"] != base["erate"] else []
    words += [ROLLING_WORDS.get(case["rolling"], f"rolling {case['rolling']}")] if case["rolling"] else []
    return ", ".join(words)


def tolerance_table(d: dict) -> tuple[list, list]:
    """The chapter's snapshots in :data:`BAND`: test, γ, p', the fractions (%) by tolerance, strong / weak
    (ε = 1e-9) and the rolling-limit fraction (%)."""
    rows = [[t, f"{100 * r['shear_strain']:.1f}", f"{r['p'] / 1e3:.1f}", *(_pc(f) for f in r["fractions"].values()),
             f"{_pc(r['strong_fraction'])} / {_pc(r['weak_fraction'])}", _pc(r["rolling_limit_fraction"])]
            for t, r in band(d)]
    return rows, ["test", "γ (%)", "p' (kPa)", *_eps_header(d), "strong / weak",
                  "rolling limit"]


def shared_table(d: dict, variant: str = "base", strains=SHARED_STRAINS) -> tuple[list, list]:
    """The shared case ``variant`` in both codes at the records nearest ``strains``: code, γ, p', the fractions (%)
    by tolerance, the kernel's (YADE's isSliding) flag, strong / weak at ε = 1e-9 (%) and the mean |F_s|/(μF_n)."""
    x, rows = d["shared_case"][variant], []
    for g in strains:
        for code, name in (("liqdem", "liqdem"), ("yade", "YADE")):
            if x.get(code):
                r = nearest(x[code], g)
                rows.append([name, f"{100 * r['shear_strain']:.2g}", f"{r['p'] / 1e3:.1f}",
                             *(_pc(f) for f in r["fractions"].values()), _pc(r["kernel_flag_fraction"]),
                             f"{_pc(r['strong_fraction'])} / {_pc(r['weak_fraction'])}", f"{r['mean_ratio']:.3f}"])
    return rows, ["code", "γ (%)", "p' (kPa)", *_eps_header(d), "trial > cap",
                  "strong / weak", "mean ratio"]


def variant_table(d: dict, picks=VARIANT_PICKS) -> tuple[list, list]:
    """One row per (variant, γ) of ``picks``: the variant's name, γ, then p' and all / strong / weak at ε = 1e-3
    (%) in liqdem and in YADE ("–" where a code has no records)."""
    sc, rows = d["shared_case"], []
    for v, g in picks:
        a = nearest(sc[v]["liqdem"], g)
        row = [label(sc[v]["case"], sc["base"]["case"]), f"{100 * a['shear_strain']:.1f}"]
        for code in ("liqdem", "yade"):
            r = nearest(sc[v][code], g) if sc[v].get(code) else None
            row += ["–", "–"] if r is None else [f"{r['p'] / 1e3:.1f}", " / ".join(
                _pc(x) for x in (r["fractions"][TOLERANCE], r["strong_fraction"], r["weak_fraction"]))]
        rows.append(row)
    return rows, ["variant", "γ (%)", "liqdem p'", "liqdem all / strong / weak", "YADE p'", "YADE all / strong / weak"]


def rolling_count_table(d: dict, sample: str = "UC3_rolling") -> tuple[list, list]:
    """The rolling-limit fraction (%) three ways in a sample sheared with its spring, γ > 0: measured
    (``measure.limit_status`` at the data's commit: δ from the current branch before the fix of the overlap it reads), δ from F_n
    (that of the last force evaluation, what ``limit_status`` takes since the fix), and the kernel's flag."""
    rows = [[f"{100 * r['shear_strain']:.0f}", f"{r['p'] / 1e3:.1f}", _pc(r["rolling_limit_fraction"]),
             _pc(r["rolling_limit_fraction_fn_overlap"]), _pc(r["rolling_kernel_flag_fraction"])]
            for r in d["samples"][sample]["records"] if r["shear_strain"] > 0.0]
    return rows, ["γ (%)", "p' (kPa)", "measured", "δ from F_n", "kernel flag"]


def measured_as_fixed(d: dict, sample: str = "UC3_rolling") -> bool:
    """Whether the file's measured rolling-limit fraction is that of the fixed ``measure.limit_status`` (δ from
    F_n): True when it equals the δ-from-F_n count at every record of ``sample`` (a file made after the fix),
    False when any record differs (made before it)."""
    return all(r["rolling_limit_fraction"] == r["rolling_limit_fraction_fn_overlap"]
               for r in d["samples"][sample]["records"])


def _liquefaction(x: dict) -> tuple[float, float]:
    """(γ from which p' stays below LIVE × p'₀ in both codes, the largest p' (Pa) from there on) of a variant."""
    recs = [(a["shear_strain"], max(a["p"], b["p"])) for a, b in zip(x["liqdem"], x["yade"])]
    p0 = min(x["liqdem"][0]["p"], x["yade"][0]["p"])
    for k, (g, _) in enumerate(recs):
        if all(p < LIVE * p0 for _, p in recs[k:]):
            return g, max(p for _, p in recs[k:])
    return math.nan, math.nan


def book_values(d: dict) -> dict:
    """{"values": the glued values (``sc_*``; ``sc_band``: :data:`BAND` in %, '2 and 10'), "case": the verdict}: ``"spring"`` when the codes agree within
    :data:`AGREE_POINTS` on every live record and every live fraction with Table 1's spring is above every
    one without rolling resistance; ``"agree"`` when they agree but the spring does not lift the fraction;
    ``"differ"`` when they do not agree."""
    sc, at = d["shared_case"], lambda v: [r for _, a, b in pairs(d, v, g_min=0.01) for r in (a, b)]
    free, roll = at(("base", "drained")), at(("rolling_paper", "drained_rolling_paper"))
    snaps = [r for _, r in band(d)]
    case0 = sc["base"]["case"]
    s, h = d["samples"], d["histories"]
    g_liq, p_liq = _liquefaction(sc["base"])
    diff = max_difference(d)
    pn = [abs(r["fractions"][NEAR] - r["kernel_flag_fraction"]) for x in sc.values()
          for c in ("liqdem", "yade") for r in x.get(c) or ()]
    damp_rate = [abs(r["fractions"][TOLERANCE] - q["fractions"][TOLERANCE]) for c in ("liqdem", "yade")
                 for v in ("damping_0.2", "slow_rate") for r, q in zip(sc[v][c], sc["base"][c])
                 if r["shear_strain"] > 0.0 and min(r["p"], q["p"]) >= LIVE * sc["base"][c][0]["p"]]
    v = dict(
        sc_max_diff=Plain(_pc(diff)), sc_max_diff_liq=Plain(_pc(max_difference(d, live=False))),
        sc_roll_diff=Plain(_pc(max_difference(d, [k for k in sc if "rolling" in k]))),
        sc_free=_span([r["fractions"][TOLERANCE] for r in free]), sc_roll=_span([r["fractions"][TOLERANCE] for r in roll]),
        sc_free_strong=_span([r["strong_fraction"] for r in free]), sc_roll_strong=_span([r["strong_fraction"] for r in roll]),
        sc_radius=_span([r["fractions"][TOLERANCE] for r in at(("rolling_radius",))]),
        sc_mur=_span([r["fractions"][TOLERANCE] for r in at(("rolling_mu_r_0.12",))]),
        sc_mu5=_span([r["fractions"][TOLERANCE] for r in at(("mu_0.5", "drained_mu_0.5"))]),
        sc_mu5_strong=_span([r["strong_fraction"] for r in at(("mu_0.5", "drained_mu_0.5"))]),
        sc_flag_diff=Plain(_pc(max(pn), ".2f")), sc_damp_rate=Plain(_pc(max(damp_rate), ".0f")),
        sc_liq_g=Plain(f"{100 * g_liq:.0f}"), sc_liq_p=Plain(f"{p_liq / 1e3:.0f}"),
        sc_tol_add=_span([r["fractions"][TOLERANCE] - r["fractions"][NEAR] for r in snaps], ".1f"),
        sc_exact_miss=_span([1 - r["fractions"][EXACT] / r["fractions"][NEAR] for r in snaps]),
        sc_mean_ratio=_span([r["mean_ratio"] for r in snaps], ".2f", 1.0),
        sc_max_excess=Plain(_sci(max(max(r["max_ratio"] - 1.0, 1e-16) for x in h.values()
                                     for r in x["snapshots"] if r["shear_strain"] > 0.0))),
        sc_roll_limit=_span([r["rolling_limit_fraction"] for r in roll]),
        sc_roll_undrained=_span([r["fractions"][TOLERANCE] for r in at(("rolling_paper",))]),
        sc_roll_drained=_span([r["fractions"][TOLERANCE] for r in at(("drained_rolling_paper",))]),
        sc_eps=Plain(_sci(float(TOLERANCE))), sc_near=Plain(_sci(float(NEAR))), sc_agree=Plain(f"{AGREE_POINTS:g}"),
        sc_band=Plain(f"{100 * BAND[0]:g} and {100 * BAND[1]:g}"),
        sc_mu=Plain(f"{case0['mu']:g}"), sc_alpha=Plain(f"{case0['damping']:g}"), sc_dt=Plain(_sci(case0["dt"])),
        sc_relax=Plain(f"{case0['relax_steps']:d}"), sc_erate=Plain(f"{case0['erate']:g}"),
        sc_lateral=Plain(f"{case0['lateral_stress'] / 1e3:.0f}"), sc_every=Plain(f"{case0['rolling_every']:d}"),
        sc_p0=_span([sc["base"][c][0]["p"] for c in ("liqdem", "yade")], ".1f", 1e-3),
        sc_s_roll=Plain(_pc(nearest(s["UC1_rolling"]["records"], 0.01)["fractions"][TOLERANCE])),
        sc_s_hist=Plain(_pc(nearest(h["UC1"]["snapshots"], 0.01)["fractions"][TOLERANCE])),
        sc_s_free=Plain(_pc(nearest(s["UC1_free"]["records"], 0.01)["fractions"][TOLERANCE])),
        sc_s_strong_roll=Plain(_pc(nearest(s["UC1_rolling"]["records"], 0.01)["strong_fraction"])),
        sc_s_strong_free=Plain(_pc(nearest(s["UC1_free"]["records"], 0.01)["strong_fraction"])),
        sc_yade=Plain(d["provenance"]["yade_version"]), sc_commit=Plain(short_commit(d["provenance"]["git_commit"])),
        sc_hist_commit=Plain(short_commit(next(iter(h.values()))["band_2_10"]["git_commit"])),
        **{f"sc_liq_{t}": Plain(" ".join(f"{100 * r['shear_strain']:.1f}" for r in s[f"{t}_free"]["records"]
                                         if r["liquefied"]) or "–") for t in ("UC1", "UC2", "UC3")})
    agree = diff <= AGREE_POINTS / 100.0
    case = "differ" if not agree else "spring" if min(r["fractions"][TOLERANCE] for r in roll) > max(
        r["fractions"][TOLERANCE] for r in free) else "agree"
    return {"values": v, "case": case}


def pack_values(path) -> dict:
    """``sc_pack_n`` (spheres), ``sc_pack_e`` (void ratio) and ``sc_pack_p`` (mean stress, kPa) from the header of a
    bench packing text file (``# N``, ``# porosity``, ``# stress_xx_yy_zz_Pa``)."""
    import gzip
    head = {}
    with (gzip.open if str(path).endswith(".gz") else open)(path, "rt") as f:
        for line in f:
            if not line.startswith("#"):
                break
            k, *vals = line[1:].split()
            head[k] = [float(x) for x in vals]
    n = head["porosity"][0]
    return dict(sc_pack_n=Plain(f"{head['N'][0]:.0f}"), sc_pack_e=Plain(f"{n / (1.0 - n):.3f}"),
                sc_pack_p=Plain(f"{sum(head['stress_xx_yy_zz_Pa']) / 3e3:.0f}"))


def verification(d: dict, pack_n) -> tuple[str, dict]:
    """What the model chapter's *Verification* says of the comparison with YADE: (case, values), the case
    ``"differ"`` (liqdem's fraction of sliding contacts on the shared case lies further from YADE's than
    :data:`AGREE_POINTS` somewhere) or ``"agree"``; the values those of :func:`book_values` and ``pack_n``,
    the number of spheres of the shared packing."""
    r = book_values(d)
    return ("differ" if r["case"] == "differ" else "agree"), {**r["values"], "pack_n": pack_n}
