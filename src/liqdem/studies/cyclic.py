"""The cyclic test UC1-cyclic as the chapter's numbers and tables: its cycle of initial liquefaction in
this build and in the seed ensembles, the loading and its rate, and the records per cycle.

Inputs: the history file of UC1-cyclic (``cyc``, a Dataset) and the compact ensemble files
``robustness.nc`` and ``paper_size_default.nc``.  Stresses in the rows in kPa, strains in %, forces
in mN.
"""

from __future__ import annotations

import json

import numpy as np

from .. import claims
from ..claims.criteria import DA_RATIO, N_L_BAND
from ..paper import LIQUEFACTION_CYCLE
from . import verdicts
from .outcomes import histories, n_l
from .tables import Plain, say

NINTH = "UC1-cyclic-ninth-cycle"
"""The claim of the paper's cycle of initial liquefaction."""
DA_CLAIM = "UC1-cyclic-liquefaction"
"""The claim of initial liquefaction with a much larger double amplitude (DA) from it on."""
CYCLE_HEADER = ["cycle N", "ε_a min (%)", "ε_a max (%)", "DA (%)"]
REVERSAL_HEADER = ["cycle N", "q (kPa)", "p' (kPa)", "mean f_n (mN)", "COV f_n"]


def headline(cyc, ens: dict) -> dict:
    """The summary box: ``values`` by glue name (``c_scale``; ``c_nl_build``, this build's N_L or "none";
    ``c_median``, the median N_L of the ensemble the verdict is read on, "–" without one); ``where``, that
    ensemble ("paper" where the paper-size one has an N_L, else "quick"); ``ensembles``, per ensemble
    ``name`` of ``ens`` a (case, values): ``"not-run"`` without the file, else ``"run"`` with ``n_l`` (N_L
    per seed, "8 / – / 11"), ``median`` and ``n`` (seeds); and ``band``, (case, values) of the ensemble
    the verdict is read on: ``"none"`` without an N_L there, else ``"some"`` with ``k``, in how many of its
    ``n`` seeds N_L lies within the paper's cycle ± the claim's band.  The chapter words both
    (:func:`liqdem.studies.tables.say`); the verdict itself is :func:`verdict`'s."""
    nl_build = int(cyc.attrs["initial_liquefaction_cycle"])
    values = {"c_scale": Plain(cyc.attrs["scale"]), "c_nl_build": Plain(nl_build if nl_build > 0 else "none")}
    medians, band, per = {}, {}, {}
    for name, ds in ens.items():
        v = n_l(ds)
        done = [x for x in v if x is not None]
        medians[name] = float(np.median(done)) if done else None
        band[name] = {"k": sum(abs(x - LIQUEFACTION_CYCLE) <= N_L_BAND for x in done), "n": len(v)}
        per[name] = ("run", {"n_l": " / ".join("–" if x is None else str(x) for x in v),
                             "median": "–" if medians[name] is None else f"{medians[name]:g}",
                             "n": len(v)}) if v else ("not-run", {})
    where = "paper" if medians.get("paper") is not None else "quick"
    ref = medians.get(where)
    values["c_median"] = Plain("–" if ref is None else f"{ref:g}")
    return {"values": values, "where": where, "ensembles": per,
            "band": ("some", band[where]) if ref is not None else ("none", {})}


def verdict(h: dict, got: dict, words: dict):
    """The box's verdict on the paper's cycle: the mark of :data:`NINTH` at the scope ``h["where"]`` of
    :func:`headline`, decided by the scorecard's rule (``got``: :func:`status_tables.claim_verdicts`), its
    text the chapter's ``words`` for that scope ({scope: text}, :func:`liqdem.studies.tables.say`) with the
    fields ``verdict`` (:data:`verdicts.WORDS`), ``cycle`` and ``band`` (the paper's cycle and the claim's
    band), ``k`` and ``n`` (the headline's ``band``) and ``median``; "–" (plain) where that ensemble does
    not decide it."""
    scope = h["where"]
    v = got.get(scope, {}).get(NINTH)
    if v is None:
        return Plain("–")
    text = say(words, scope, verdict=verdicts.WORDS[v], cycle=LIQUEFACTION_CYCLE, band=N_L_BAND,
               median=h["values"]["c_median"], **h["band"][1]).text
    return verdicts.Mark(NINTH, scope, v, text)


def _da(result) -> tuple[float, bool]:
    """(the DA ratio, whether initial liquefaction was reached) of a result of :data:`DA_CLAIM`."""
    d = result.details
    return float(d.get("da_ratio", float("nan"))), int(d.get("initial_liquefaction_cycle", -1)) >= 1


def da_jump(result, ens: dict, got: dict) -> dict:
    """The double-amplitude part of :data:`DA_CLAIM` as the box states it: ``values`` by glue name,
    ``c_da_threshold`` (``DA_RATIO``: the smallest DA from initial liquefaction on over the largest before it
    must reach it), ``c_da_build`` (this build's ratio, ``result`` its result; 2 decimals, "–" without
    initial liquefaction) and per scope ``c_da_verdict_<scope>``, the claim's verdict mark by the
    scorecard's rule (``got``: :func:`status_tables.claim_verdicts`; "–" plain where undecided);
    ``build_met``, whether this build's ratio reaches the threshold; and ``ensembles``, per ensemble
    ``name`` of ``ens`` a (case, values): ``"not-run"`` where it has no UC1-cyclic, else ``"run"``, with
    ``ratios`` (per seed, "2.19 / 2.16 / 2.47"), and in both ``met`` and ``liq`` (in how many of its ``n``
    seeds the threshold is met, initial liquefaction reached)."""
    thr = DA_RATIO
    r, _ = _da(result)
    values = {"c_da_threshold": Plain(f"{thr:g}"), "c_da_build": Plain("–" if np.isnan(r) else f"{r:.2f}")}
    per_ens = {}
    for name, ds in ens.items():
        per = []
        if ds is not None:
            for s in (int(x) for x in ds["seed"].values):
                h = histories(ds, s)
                if "UC1-cyclic" in h:
                    per.append(_da(claims.get(DA_CLAIM).decide(h, None)))
        counts = {"n": len(per), "met": sum(x >= thr for x, _ in per), "liq": sum(liq for _, liq in per)}
        per_ens[name] = (("run", {"ratios": " / ".join("–" if np.isnan(x) else f"{x:.2f}" for x, _ in per), **counts})
                         if per else ("not-run", counts))
    for scope in ("build", *ens):
        values[f"c_da_verdict_{scope}"] = verdicts.stated(DA_CLAIM, scope, got.get(scope, {}).get(DA_CLAIM), missing="–")
    return {"values": values, "build_met": bool(r >= thr), "ensembles": per_ens}


def loading(cyc) -> dict:
    """The loading of the test by glue name: ``q_amp`` (kPa), ``max_cycles``, ``n_cycles`` (cycles run),
    ``n_liq`` (N_L or "none"), ``criterion`` and ``end_reason``."""
    cfg = json.loads(cyc.attrs["config"])["cyclic"]
    nl = int(cyc.attrs["initial_liquefaction_cycle"])
    return {"q_amp": cfg["q_amplitude"] / 1e3, "max_cycles": int(cfg["max_cycles"]),
            "n_cycles": int(cyc["cycle_number"].values.max()), "n_liq": Plain(nl if nl > 0 else "none"),
            "criterion": Plain(cyc.attrs["liquefaction_criterion"]), "end_reason": Plain(cyc.attrs["end_reason"])}


def first_met(cyc) -> int:
    """The first record at which a liquefaction criterion is met within its cycle: p′ down to
    (1 − r_u) p′0 or the double-amplitude strain of the cycle so far up to DA; the number of records
    when none is."""
    cfg = json.loads(cyc.attrs["config"])["cyclic"]
    ea, p, cyc_no = (cyc[k].values for k in ("axial_strain", "p", "cycle"))
    p0 = float(p[0])
    met = np.zeros(ea.size, bool)
    for k in np.unique(cyc_no):
        idx = np.nonzero(cyc_no == k)[0]
        da_run = np.maximum.accumulate(ea[idx]) - np.minimum.accumulate(ea[idx])
        met[idx] = (np.minimum.accumulate(p[idx]) <= (1 - cfg["ru_liquefied"]) * p0) | (da_run >= cfg["da_liquefied"])
    return int(np.argmax(met)) if met.any() else ea.size


def rate(cyc) -> dict:
    """The loading rate: ``first`` (the record of :func:`first_met`), ``cap`` (the inertial-number cap)
    and ``values`` by glue name: ``cap_I``, ``min_rate`` (s⁻¹, the floor after a criterion is met),
    ``i_before`` and ``i_after`` (the largest recorded inertial number before and from ``first``; NaN
    where there is no such record)."""
    cfg = json.loads(cyc.attrs["config"])["cyclic"]
    inum = cyc["inertial_number"].values
    first = first_met(cyc)
    values = {"cap_I": Plain(f"{cfg['inertial_number']:g}"), "min_rate": float(cfg["min_rate"]),
              "i_before": float(np.max(inum[1:first])) if first > 1 else float("nan"),
              "i_after": float(np.max(inum[first:])) if first < inum.size else float("nan")}
    return {"first": first, "cap": float(cfg["inertial_number"]), "values": values}


def cycle_rows(cyc) -> list[list]:
    """ε_a min, max and DA (%) per cycle (:data:`CYCLE_HEADER`)."""
    return [[int(k), f"{100 * lo:.3f}", f"{100 * hi:.3f}", f"{100 * d:.3f}"]
            for k, lo, hi, d in zip(cyc["cycle_number"].values, cyc["axial_strain_min"].values,
                                    cyc["axial_strain_max"].values, cyc["double_amplitude_strain"].values)]


def reversal_rows(cyc) -> list[list]:
    """q, p′ (kPa), mean f_n (mN) and COV of f_n at each reversal q = +q_amp (:data:`REVERSAL_HEADER`)."""
    cn, rec = claims.reversal_records(cyc, +1)
    return [[int(c), f"{cyc['q'].values[r] / 1e3:.1f}", f"{cyc['p'].values[r] / 1e3:.1f}",
             f"{1e3 * cyc['fn_mean'].values[r]:.3f}", f"{cyc['fn_cov'].values[r]:.3f}"] for c, r in zip(cn, rec)]


NARROW_DA = 2.0
"""A loop counts as narrow while its double-amplitude strain is at most this many times the first cycle's."""


def loop_panels(cyc) -> list[tuple[str, list[int]]]:
    """The panels of the q–ε_a loops, each (title, its cycles), widest first: every cycle; the cycles before
    initial liquefaction; of those, the narrow ones (from cycle 1 up to the last cycle whose DA is at most
    :data:`NARROW_DA` times cycle 1's). A panel with the same cycles as the one before it, or with none, is
    left out, so that each panel zooms in on what the wider one squeezes into a vertical band."""
    n = [int(k) for k in cyc["cycle_number"].values]
    da = dict(zip(n, cyc["double_amplitude_strain"].values))
    nl = int(cyc.attrs.get("initial_liquefaction_cycle", -1))
    before = [k for k in n if nl <= 0 or k < nl]
    narrow = []
    for k in before:
        if da[k] > NARROW_DA * da[before[0]]:
            break
        narrow.append(k)
    span = (lambda ks: f"cycle {ks[0]}" if len(ks) == 1 else f"cycles {ks[0]}–{ks[-1]}")
    panels = [("all cycles", n)]
    if before:
        panels.append((f"before initial liquefaction: {span(before)}", before))
    if narrow:
        panels.append((f"narrow loops: {span(narrow)}", narrow))
    out = []
    for title, ks in panels:
        if ks and (not out or ks != out[-1][1]):
            out.append((title, ks))
    return out
