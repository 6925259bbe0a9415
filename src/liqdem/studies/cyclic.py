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
from ..paper import LIQUEFACTION_CYCLE
from .outcomes import n_l
from .tables import Plain

N_L_TOLERANCE = 2
"""How far the median N_L may lie from the paper's 9th cycle to count as reproduced."""
CYCLE_HEADER = ["cycle N", "ε_a min (%)", "ε_a max (%)", "DA (%)"]
REVERSAL_HEADER = ["cycle N", "q (kPa)", "p' (kPa)", "mean f_n (mN)", "COV f_n"]


def headline(cyc, ens: dict) -> dict:
    """The summary box: ``values`` by glue name (``c_scale``; ``c_nl_build``, this build's N_L or "none";
    ``c_nl_<name>`` per ensemble of ``ens``, "N_L per seed / … (median m, n seeds)", "not run yet"
    without the file; ``c_median``, the median N_L the verdict is read on), ``where``, the ensemble that
    median is of ("paper" where the paper-size one has one, else "quick") and ``case``: "reproduced" (the
    median within ±:data:`N_L_TOLERANCE` of the paper's cycle), "not reproduced" or "none"."""
    nl_build = int(cyc.attrs["initial_liquefaction_cycle"])
    values = {"c_scale": Plain(cyc.attrs["scale"]), "c_nl_build": Plain(nl_build if nl_build > 0 else "none")}
    medians = {}
    for name, ds in ens.items():
        v = n_l(ds)
        done = [x for x in v if x is not None]
        medians[name] = float(np.median(done)) if done else None
        values[f"c_nl_{name}"] = Plain(" / ".join("–" if x is None else str(x) for x in v)
                                       + f" (median {medians[name]:g}, {len(v)} seeds)" if v else "not run yet")
    where = "paper" if medians.get("paper") is not None else "quick"
    ref = medians.get(where)
    values["c_median"] = Plain("–" if ref is None else f"{ref:g}")
    case = "none" if ref is None else ("reproduced" if abs(ref - LIQUEFACTION_CYCLE) <= N_L_TOLERANCE else "not reproduced")
    return {"values": values, "where": where, "case": case}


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
