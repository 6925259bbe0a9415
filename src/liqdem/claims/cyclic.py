"""The paper's claims on the undrained cyclic test UC1-cyclic (q = ±q_amp on the dense sample)."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..paper import LIQUEFACTION_CYCLE
from .criteria import DA_RATIO, FIRST_LOADING_RTOL, MIN_POINTS, N_L_BAND, outcome_of, trend
from .report import pct, trend_phrase
from .spec import FunctionClaim
from .trendclaim import Frame, TrendClaim, TrendFindings, Window


def reversal_records(cyc: xr.Dataset, sign: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """(cycle numbers, record indices) of the load reversals at q = sign·q_amp, one per cycle.

    The reversal of a cycle is its last record with q_target of that sign (the servo switches there).
    """
    cyc_no = cyc["cycle"].values
    qt = cyc["q_target"].values
    cycles, recs = [], []
    for c in np.unique(cyc_no):
        idx = np.flatnonzero((cyc_no == c) & (np.sign(qt) == sign))
        if idx.size and (idx[-1] + 1 < cyc_no.size and np.sign(qt[idx[-1] + 1]) != sign):
            cycles.append(int(c))
            recs.append(int(idx[-1]))
    return np.asarray(cycles, dtype=int), np.asarray(recs, dtype=int)


def cycle_means(cyc: xr.Dataset, var: str) -> tuple[np.ndarray, np.ndarray]:
    """(cycle numbers, time average of ``var`` over each cycle's records)."""
    cn = cyc["cycle"].values
    t = cyc["time"].values
    y = cyc[var].values
    cycles, vals = [], []
    for c in np.unique(cn):
        idx = np.flatnonzero(cn == c)
        tt = t[idx]
        if idx.size >= 2 and tt[-1] > tt[0]:
            vals.append(float(np.trapezoid(y[idx], tt) / (tt[-1] - tt[0])))
        else:
            vals.append(float(y[idx].mean()))
        cycles.append(int(c))
    return np.asarray(cycles), np.asarray(vals)


def liquefaction_cycle(cyc: xr.Dataset) -> int:
    """The file's cycle of initial liquefaction (-1: none)."""
    return int(cyc.attrs.get("initial_liquefaction_cycle", -1))


def max_cycles(cyc: xr.Dataset) -> int:
    """The cycle limit of the run (from its configuration; else the last cycle recorded)."""
    try:
        return int(json.loads(cyc.attrs["config"])["cyclic"]["max_cycles"])
    except (KeyError, TypeError, ValueError):
        return int(cyc["cycle"].values.max())


# --------------------------------------------------------------------------- liquefaction and DA

def _liquefaction(hist, samples=None) -> dict:
    cyc = hist["UC1-cyclic"]
    nl = liquefaction_cycle(cyc)
    cn = cyc["cycle_number"].values if "cycle_number" in cyc else np.array([], int)
    da = cyc["double_amplitude_strain"].values if "double_amplitude_strain" in cyc else np.array([])
    f = {"initial_liquefaction_cycle": nl, "max_cycles": max_cycles(cyc),
         "criterion": cyc.attrs.get("liquefaction_criterion", ""), "cycles": cn.tolist(),
         "double_amplitude_strain": da.tolist(),
         "liquefaction_cycle_ru": int(cyc.attrs.get("liquefaction_cycle_ru", -1)),
         "liquefaction_cycle_da": int(cyc.attrs.get("liquefaction_cycle_da", -1)), "_da": da}
    if nl < 1:
        return f
    before, after = da[cn < nl], da[cn >= nl]
    ratio = float(after.min() / before.max()) if before.size and after.size and before.max() > 0 else float("nan")
    return {**f, "da_max_before": float(before.max()) if before.size else float("nan"),
            "da_min_after": float(after.min()) if after.size else float("nan"), "da_ratio": ratio,
            "_n_before": before.size, "_n_after": after.size}


def _liquefaction_verdict(f: dict) -> str:
    if f["initial_liquefaction_cycle"] < 1:
        return "not reproduced"
    return outcome_of([True, f["_n_before"] >= 1 and f["_n_after"] >= 1 and f["da_ratio"] >= DA_RATIO])


def _liquefaction_text(f: dict) -> str:
    da = f["_da"]
    if f["initial_liquefaction_cycle"] < 1:
        return f"no initial liquefaction within {f['max_cycles']} cycles (largest DA {pct(da.max() if da.size else 0)})"
    return (f"initial liquefaction in cycle {f['initial_liquefaction_cycle']} (limit {f['max_cycles']}; paper: 9th); "
            f"DA before it at most {pct(f['da_max_before']) if f['_n_before'] else 'n/a'}, from it on at least "
            f"{pct(f['da_min_after']) if f['_n_after'] else 'n/a'} (ratio {f['da_ratio']:.3g}, needed ≥ {DA_RATIO:g}: "
            f"{'met' if f['da_ratio'] >= DA_RATIO else 'not met'})")


LIQUEFACTION = FunctionClaim(
    claim_id="UC1-cyclic-liquefaction", tests=("UC1-cyclic",), topic="cyclic",
    statement="Dense UC1-cyclic (q = ±60 kPa): initial liquefaction (p' = q = 0) is reached (9th cycle); "
              "the DA of the cycles after it is much larger than before.",
    criterion=f"initial liquefaction within the cycle limit, at least one cycle before it, and the smallest DA "
              f"from it on ≥ {DA_RATIO:g} × the largest DA before.",
    detect=_liquefaction, verdict=_liquefaction_verdict, text=_liquefaction_text)


def _liquefaction_cycle(hist, samples=None) -> dict:
    cyc = hist["UC1-cyclic"]
    return {"initial_liquefaction_cycle": liquefaction_cycle(cyc), "max_cycles": max_cycles(cyc),
            "paper": LIQUEFACTION_CYCLE, "band": N_L_BAND}


def _liquefaction_cycle_text(f: dict) -> str:
    nl = f["initial_liquefaction_cycle"]
    if nl < 1:
        return f"no initial liquefaction within {f['max_cycles']} cycles (paper: cycle {f['paper']})"
    return f"initial liquefaction in cycle {nl} (paper: {f['paper']}; {nl - f['paper']:+d} cycles)"


LIQUEFACTION_CYCLE_CLAIM = FunctionClaim(
    claim_id="UC1-cyclic-ninth-cycle", tests=("UC1-cyclic",), topic="cyclic",
    statement=f"Dense UC1-cyclic (q = ±60 kPa) reaches initial liquefaction in the {LIQUEFACTION_CYCLE}th cycle.",
    criterion=f"the cycle of initial liquefaction N_L lies within {LIQUEFACTION_CYCLE} ± {N_L_BAND}.",
    detect=_liquefaction_cycle, text=_liquefaction_cycle_text,
    verdict=lambda f: ("reproduced" if f["initial_liquefaction_cycle"] >= 1
                       and abs(f["initial_liquefaction_cycle"] - f["paper"]) <= f["band"] else "not reproduced"))

# --------------------------------------------------------------------------- force trends at the reversals


def reversals_before_liquefaction(cyc: xr.Dataset) -> Frame:
    """Cycle number and the force series at the q = +q_amp reversals before initial liquefaction (all if none)."""
    nl = liquefaction_cycle(cyc)
    cyc_no, rec = reversal_records(cyc, +1)
    keep = cyc_no < nl if nl > 0 else np.ones_like(cyc_no, bool)
    cyc_no, rec = cyc_no[keep], rec[keep]
    m, c, q = (cyc[v].values[rec] for v in ("fn_mean", "fn_cov", "q"))
    return Frame(cyc_no, {"fn_mean": m, "fn_cov": c}, cyc_no.size - 1, True,
                 {"cycles": cyc_no.tolist(), "records": rec.tolist(), "fn_mean": m.tolist(), "fn_cov": c.tolist(),
                  "q": q.tolist(), "initial_liquefaction_cycle": nl})


def _few_reversals(f: TrendFindings) -> str:
    x = f.frame.x
    if x.size >= 2:
        return (f"only {x.size} reversals before initial liquefaction (a trend needs {MIN_POINTS}): from cycle "
                f"{x[0]} to {x[-1]} the mean changes by {f.ends['mean'] * 1e3:+.3g} mN and the COV by "
                f"{f.ends['cov']:+.3g}")
    return (f"only {x.size} reversal(s) before initial liquefaction (cycle "
            f"{f.frame.facts['initial_liquefaction_cycle']}): no trend can be assessed")


FORCES = TrendClaim(
    claim_id="UC1-cyclic-force-trends", test="UC1-cyclic", topic="cyclic",
    statement="UC1-cyclic: over the cycles before initial liquefaction, the mean of contact normal forces at a "
              "given q (e.g. q = 60 kPa) decreases and the COV increases.",
    criterion=f"at the q = +q_amp reversals of the cycles before initial liquefaction, the mean falls and the COV "
              f"rises against cycle number; under {MIN_POINTS} reversals the signs of last − first give at most partly.",
    frame=reversals_before_liquefaction,
    windows=(Window("mean", "fn_mean", "all", -1), Window("cov", "fn_cov", "all", 1)),
    headline=lambda fr: f"at the q = +q_amp reversals of cycles {fr.x.min()}–{fr.x.max()}",
    labels={"all": ""}, sep=": ", short_text=_few_reversals, trailing=("initial_liquefaction_cycle",))

# --------------------------------------------------------------------------- mean–COV path like UC3's


def _path_like_uc3(hist, samples=None) -> dict:
    cyc, uc3 = hist["UC1-cyclic"], hist["UC3"]
    nl = liquefaction_cycle(cyc)
    cm, m = cycle_means(cyc, "fn_mean")
    _, c = cycle_means(cyc, "fn_cov")
    sel = cm <= nl if nl > 0 else np.ones_like(cm, bool)
    g = uc3["shear_strain"].values
    return {"cyclic_mean": trend(cm[sel], m[sel]), "cyclic_cov": trend(cm[sel], c[sel]),
            "uc3_mean": trend(g, uc3["fn_mean"].values), "uc3_cov": trend(g, uc3["fn_cov"].values),
            "cycles": cm[sel].tolist(), "cycle_fn_mean": m[sel].tolist(), "cycle_fn_cov": c[sel].tolist(),
            "_last": int(cm[sel].max()) if sel.any() else 0}


def _path_like_uc3_text(f: dict) -> str:
    return (f"UC1-cyclic, per-cycle averages of cycles 1–{f['_last']}: " + trend_phrase("fn_mean", f["cyclic_mean"])
            + "; " + trend_phrase("fn_cov", f["cyclic_cov"]) + ". UC3 over its test: "
            + trend_phrase("fn_mean", f["uc3_mean"]) + "; " + trend_phrase("fn_cov", f["uc3_cov"]) + ".")


PATH_LIKE_UC3 = FunctionClaim(
    claim_id="UC1-cyclic-path-like-UC3", tests=("UC1-cyclic", "UC3"), topic="cyclic",
    statement="UC1-cyclic: the overall mean-versus-COV trend is a decreasing mean and an increasing COV, "
              "like the loose UC3 (Fig. 7).",
    criterion="per-cycle time averages over cycles 1 … N_liq: the mean falls and the COV rises against cycle "
              "number; UC3's mean falls and COV rises against γ over its test.",
    detect=_path_like_uc3, text=_path_like_uc3_text,
    verdict=lambda f: outcome_of([f["cyclic_mean"].direction == -1, f["cyclic_cov"].direction == 1,
                                  f["uc3_mean"].direction == -1, f["uc3_cov"].direction == 1]))

# --------------------------------------------------------------------------- first loading like UC1


def _first_loading(hist, samples=None) -> dict:
    cyc, uc1 = hist["UC1-cyclic"], hist["UC1"]
    _, rec = reversal_records(cyc, +1)
    q_amp = float(cyc.attrs.get("q_amplitude", 60e3))
    end = int(rec[0]) + 1 if rec.size else int(np.argmax(cyc["q"].values)) + 1
    qc = cyc["q"].values[:end]
    mc, cc = cyc["fn_mean"].values[:end], cyc["fn_cov"].values[:end]
    q1 = uc1["q"].values
    ncut = int(np.argmax(q1 >= q_amp)) + 1 if np.any(q1 >= q_amp) else q1.size
    q1, m1, c1 = q1[:ncut], uc1["fn_mean"].values[:ncut], uc1["fn_cov"].values[:ncut]
    mono = np.maximum.accumulate(q1)
    keep = np.concatenate([[True], mono[1:] > mono[:-1]])
    sel = (qc > 0.05 * q_amp) & (qc <= mono.max())
    if sel.sum() < 2 or keep.sum() < 2:
        return {"_enough": False}
    m_uc1 = np.interp(qc[sel], mono[keep], m1[keep])
    c_uc1 = np.interp(qc[sel], mono[keep], c1[keep])
    return {"max_rel_diff_mean": float(np.max(np.abs(mc[sel] / m_uc1 - 1))),
            "max_rel_diff_cov": float(np.max(np.abs(cc[sel] / c_uc1 - 1))), "n": int(sel.sum()), "_enough": True}


def _first_loading_verdict(f: dict) -> str:
    if not f["_enough"]:
        return "not reproduced"
    return outcome_of([f["max_rel_diff_mean"] < FIRST_LOADING_RTOL, f["max_rel_diff_cov"] < FIRST_LOADING_RTOL])


def _first_loading_text(f: dict) -> str:
    if not f["_enough"]:
        return "too few records on the first loading to compare"
    return (f"over {f['n']} records of the first loading, fn_mean differs from UC1's at equal q by at most "
            f"{pct(f['max_rel_diff_mean'])} and fn_cov by at most {pct(f['max_rel_diff_cov'])} "
            f"(tolerance {pct(FIRST_LOADING_RTOL)})")


FIRST_LOADING = FunctionClaim(
    claim_id="UC1-cyclic-first-loading", tests=("UC1-cyclic", "UC1"), topic="cyclic",
    statement="UC1-cyclic: the mean-versus-COV response during the initial loading of the 1st cycle is identical "
              "to that of UC1 (same sample).",
    criterion=f"on the first loading (before the first reversal, q > 5 % of q_amp), fn_mean and fn_cov differ from "
              f"UC1's at equal q (its rising branch up to q_amp) by less than {100 * FIRST_LOADING_RTOL:g} %.",
    detect=_first_loading, verdict=_first_loading_verdict, text=_first_loading_text)

CLAIMS = (LIQUEFACTION, LIQUEFACTION_CYCLE_CLAIM, FORCES, PATH_LIKE_UC3, FIRST_LOADING)
"""The cyclic claims, in the order of the status table."""
