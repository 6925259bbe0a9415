"""The paper's claims, decided from our history files.

One function per claim.  Each takes the xarray Datasets of the history files (kind
``history``, see ``data_schema/``) and returns a :class:`ClaimResult`: the paper's
statement, what we get (with numbers), an outcome — ``"reproduced"``, ``"partly"`` or
``"not reproduced"`` — and the numbers behind it in ``details``.

Criteria are stated in each docstring and are noise-aware:

* **Trend** of a series ``y(x)`` over a window (:func:`trend`): the least-squares slope,
  the difference between the medians of the last and the first third of the window,
  and the record-to-record noise σ (robust, from second differences, so a linear trend
  does not count as noise).  The series *rises* (direction +1) when the slope and the
  thirds difference are both positive and the thirds difference exceeds
  ``NOISE_FACTOR``·σ; *falls* (−1) likewise; else it is *flat* (0).  A window needs at
  least ``MIN_POINTS`` records, else the trend is undecided (``None``).
* **States** of a monotonic test (:func:`states`) are located on the running mean of q
  over ``SMOOTH`` records.  The peak is the maximum of smoothed q before the largest
  drawdown below its running maximum; a quasi-steady state is the end of that drawdown
  when it exceeds ``NOISE_FACTOR``·σ_q and 2 % of the peak, and q later rises again by
  as much.
* **Liquefaction** of a monotonic test: p' falls to ≤ ``LIQUEFIED_P`` ·p'0 and q at
  that record to ≤ ``LIQUEFIED_Q``·q_peak.  No liquefaction: p' never falls below
  ``NOT_LIQUEFIED_P``·p'0 after the first record.
* **Cyclic**: initial liquefaction is the file's ``initial_liquefaction_cycle`` (criterion
  in its ``liquefaction_criterion`` attribute); "much larger" DA means the smallest DA
  of the cycles from initial liquefaction on is at least ``DA_RATIO`` times the largest
  DA before it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

OUTCOMES = ("reproduced", "partly", "not reproduced")
MIN_POINTS = 5
"""Fewest records in a window for a trend to be decided."""
NOISE_FACTOR = 2.0
"""A change counts when it exceeds this many times the record-to-record noise."""
SMOOTH = 5
"""Records in the running mean used to locate peaks and minima."""
LIQUEFIED_P = 0.05
"""p'/p'0 at or below which a monotonic test counts as liquefied."""
LIQUEFIED_Q = 0.10
"""q/q_peak at or below which (together with LIQUEFIED_P) a monotonic test counts as liquefied."""
NOT_LIQUEFIED_P = 0.20
"""A test whose p' never falls below this fraction of p'0 has not liquefied."""
DA_RATIO = 3.0
"""'Much larger' DA: min DA after initial liquefaction ≥ DA_RATIO × max DA before."""
CORRELATION_MIN = 0.99
"""Pearson r of fn_mean against p'/Z needed for '⟨f_n⟩ tracks p'/Z'."""
IDENTITY_RTOL = 1e-8
"""Relative tolerance of the stress-trace identity Σ (f_n ℓ − F_s·d) = 3 p' V per snapshot (rounding of the sums over contacts)."""
NORMAL_PART_RTOL = 1e-4
"""Relative tolerance of its normal part Σ f_n ℓ = 3 p' V (the shear force is not exactly normal to d)."""
FIRST_LOADING_RTOL = 0.05
"""UC1-cyclic's first loading matches UC1 when fn_mean and fn_cov at equal q differ by less than this."""

TESTS = ("UC1", "UC2", "UC3", "UC1-cyclic")


@dataclass
class ClaimResult:
    """One claim of the paper and what our data say about it."""

    claim_id: str
    paper_statement: str
    our_result: str
    outcome: str
    details: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.outcome not in OUTCOMES:
            raise ValueError(f"outcome {self.outcome!r} is not one of {OUTCOMES}")

    @property
    def symbol(self) -> str:
        """✔ reproduced, ≈ partly, ✘ not reproduced."""
        return {"reproduced": "✔", "partly": "≈", "not reproduced": "✘"}[self.outcome]

    def as_dict(self) -> dict:
        return {"claim_id": self.claim_id, "paper_statement": self.paper_statement,
                "our_result": self.our_result, "outcome": self.outcome, "details": self.details}


# --------------------------------------------------------------------------- helpers

def smooth(y, n: int = SMOOTH) -> np.ndarray:
    """Centred running mean over ``n`` records (shorter windows at the ends)."""
    y = np.asarray(y, dtype=float)
    if y.size == 0 or n <= 1:
        return y.copy()
    h = n // 2
    c = np.concatenate([[0.0], np.cumsum(y)])
    lo = np.clip(np.arange(y.size) - h, 0, y.size)
    hi = np.clip(np.arange(y.size) + h + 1, 0, y.size)
    return (c[hi] - c[lo]) / (hi - lo)


def noise(y) -> float:
    """Robust record-to-record noise σ: 1.4826·MAD of second differences / √6."""
    y = np.asarray(y, dtype=float)
    if y.size < 4:
        return 0.0
    d2 = np.diff(y, 2)
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / math.sqrt(6.0))


@dataclass(frozen=True)
class Trend:
    """Trend of y(x) over a window (see the module docstring)."""

    n: int
    slope: float
    change: float
    thirds: float
    noise: float
    direction: int | None

    @property
    def word(self) -> str:
        return {1: "rises", -1: "falls", 0: "shows no clear trend", None: "undecided"}[self.direction]

    def as_dict(self) -> dict:
        return {"n": self.n, "slope": self.slope, "fitted_change": self.change,
                "thirds_difference": self.thirds, "noise": self.noise, "direction": self.direction}


def trend(x, y, sigma: float | None = None) -> Trend:
    """Least-squares slope, last-minus-first-third medians and noise of y(x); direction ±1, 0 or None.

    A window shorter than MIN_POINTS is undecided, unless ``sigma`` (the noise of the whole series)
    is given and it has ≥ 2 records: then the direction is the sign of last − first when that
    difference exceeds NOISE_FACTOR·sigma (a short initial drop or rise can still be told from noise).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    n = int(x.size)
    if n < MIN_POINTS and sigma is not None and n >= 2 and np.ptp(x) > 0:
        d = float(y[-1] - y[0])
        direction = int(np.sign(d)) if abs(d) > NOISE_FACTOR * sigma else 0
        slope = d / float(x[-1] - x[0])
        return Trend(n, slope, d, d, float(sigma), direction)
    if n < MIN_POINTS or np.ptp(x) == 0:
        return Trend(n, float("nan"), float("nan"), float("nan"), float("nan"), None)
    slope = float(np.polyfit(x, y, 1)[0])
    change = slope * float(x.max() - x.min())
    k = max(1, n // 3)
    thirds = float(np.median(y[-k:]) - np.median(y[:k]))
    sig = noise(y)
    direction = 0
    if np.sign(slope) == np.sign(thirds) and abs(thirds) > NOISE_FACTOR * sig and thirds != 0:
        direction = int(np.sign(thirds))
    return Trend(n, slope, change, thirds, sig, direction)


def _fmt_trend(name: str, t: Trend, scale: float = 1.0, unit: str = "") -> str:
    if t.direction is None:
        return f"{name} undecided ({t.n} records)"
    return (f"{name} {t.word} ({t.thirds * scale:+.3g}{unit} last vs first third, "
            f"noise {t.noise * scale:.2g}{unit}, {t.n} records)")


@dataclass(frozen=True)
class States:
    """Characteristic states of a monotonic test (record indices; -1 where absent)."""

    peak: int
    quasi_steady: int
    p_min: int
    drawdown: float
    rise_after: float
    q_noise: float

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def states(ds: xr.Dataset) -> States:
    """Peak, quasi-steady state (q minimum after the peak) and p' minimum of a monotonic test.

    ``peak`` is -1 when q has no peak (its smoothed maximum lies in the last SMOOTH records and no
    quasi-steady state was found); ``quasi_steady`` is -1 when there is none.
    """
    q = ds["q"].values
    p = ds["p"].values
    qs = smooth(q)
    sig = noise(q)
    run_max = np.maximum.accumulate(qs)
    draw = run_max - qs
    iq = int(np.argmax(draw))
    ipk = int(np.argmax(qs[:iq + 1])) if iq > 0 else int(np.argmax(qs))
    dd = float(draw[iq])
    rise = float(qs[iq:].max() - qs[iq]) if iq < qs.size else 0.0
    thr = max(NOISE_FACTOR * sig, 0.02 * max(qs[ipk], 0.0))
    qss = iq if (dd > thr and rise > thr and iq < qs.size - 1) else -1
    if qss < 0 and dd <= thr:
        ipk = int(np.argmax(qs))
    if qss < 0 and ipk >= qs.size - SMOOTH:
        ipk = -1          # q still rising at the end: no peak
    return States(peak=ipk, quasi_steady=qss, p_min=int(np.argmin(smooth(p))), drawdown=dd,
                  rise_after=rise, q_noise=sig)


def _gamma(ds):
    return ds["shear_strain"].values


def _liquefied(ds) -> dict:
    p = ds["p"].values
    q = ds["q"].values
    p0 = float(ds.attrs.get("p0", p[0]))
    i = int(np.argmin(p))
    qpk = float(np.max(q[:i + 1]))
    return {"p0": p0, "p_min": float(p[i]), "p_min_ratio": float(p[i] / p0), "q_at_p_min": float(q[i]),
            "q_peak": qpk, "q_ratio": float(q[i] / qpk) if qpk > 0 else float("nan"),
            "p_min_after_start_ratio": float(p[1:].min() / p0) if p.size > 1 else float("nan"),
            "liquefied": bool(p[i] <= LIQUEFIED_P * p0 and q[i] <= LIQUEFIED_Q * qpk),
            "end_reason": ds.attrs.get("end_reason", "")}


def _outcome(passed: list[bool | None]) -> str:
    """All True: reproduced; some True: partly; none True: not reproduced (None counts as not True)."""
    good = sum(1 for x in passed if x is True)
    if passed and good == len(passed):
        return "reproduced"
    return "partly" if good > 0 else "not reproduced"


def _pct(x):
    return f"{100 * x:.1f} %"


def _kpa(x):
    return f"{x / 1e3:.1f} kPa"


# --------------------------------------------------------------------------- claims: monotonic

def uc3_static_liquefaction(uc3: xr.Dataset) -> ClaimResult:
    """UC3 (loosest): q peaks, then p' and q fall to near zero.

    Criterion: q peaks before the smallest p', and there p' ≤ LIQUEFIED_P·p'0 and q ≤ LIQUEFIED_Q·q_peak
    (q_peak: the largest q before that record).  Both: reproduced; one: partly; none: not reproduced.
    """
    liq = _liquefied(uc3)
    st = states(uc3)
    g = _gamma(uc3)
    i = int(np.argmin(uc3["p"].values))
    peak_before = 0 <= st.peak < i
    p_ok = liq["p_min_ratio"] <= LIQUEFIED_P
    q_ok = liq["q_ratio"] <= LIQUEFIED_Q
    ok = [p_ok, q_ok] if peak_before else [False]
    res = ((f"peak q = {_kpa(liq['q_peak'])} at γ = {_pct(g[st.peak])}; afterwards" if peak_before else
            "no peak of q before the smallest p'; there") + " p' falls to "
           f"{_kpa(liq['p_min'])} ({_pct(liq['p_min_ratio'])} of p'0) with q = {_kpa(liq['q_at_p_min'])} "
           f"({_pct(liq['q_ratio'])} of the peak) at γ = {_pct(g[i])}; test ended by {liq['end_reason']}")
    return ClaimResult("UC3-static-liquefaction",
                       "Loose UC3: q rises to a peak and then p' and q both fall to (near) zero: static liquefaction.",
                       res, _outcome(ok),
                       {**liq, "peak_record": st.peak, "gamma_peak": float(g[st.peak]) if st.peak >= 0 else float("nan"),
                        "gamma_p_min": float(g[i]),
                        "criterion": f"p'_min ≤ {LIQUEFIED_P:g} p'0 and q there ≤ {LIQUEFIED_Q:g} q_peak, after the peak"})


def uc3_force_trends(uc3: xr.Dataset) -> ClaimResult:
    """UC3: fn_mean falls and fn_cov rises with γ, both before and after the peak.

    Criterion: :func:`trend` over [start, peak] and over [peak, end] (the peak record in both).
    """
    st = states(uc3)
    g = _gamma(uc3)
    m = uc3["fn_mean"].values
    c = uc3["fn_cov"].values
    k = st.peak if st.peak >= 0 else g.size - 1
    t = {"mean_before": trend(g[:k + 1], m[:k + 1]), "cov_before": trend(g[:k + 1], c[:k + 1]),
         "mean_after": trend(g[k:], m[k:]), "cov_after": trend(g[k:], c[k:])}
    want = {"mean_before": -1, "cov_before": 1, "mean_after": -1, "cov_after": 1}
    ok = [t[n].direction == want[n] for n in want]
    res = ((f"peak at γ = {_pct(g[k])}" if st.peak >= 0 else "no peak of q (all records count as 'before')")
           + ". Before: " + _fmt_trend("mean", t["mean_before"], 1e3, " mN") + "; "
           + _fmt_trend("COV", t["cov_before"]) + ". After: " + _fmt_trend("mean", t["mean_after"], 1e3, " mN")
           + "; " + _fmt_trend("COV", t["cov_after"]) + ".")
    return ClaimResult("UC3-force-trends",
                       "Loose UC3: the mean of contact normal forces decreases and their COV increases with γ, "
                       "both before and after the peak state.",
                       res, _outcome(ok), {"peak_record": k, **{n: v.as_dict() for n, v in t.items()}})


def uc2_quasi_steady(uc2: xr.Dataset) -> ClaimResult:
    """UC2 (medium): q passes a minimum after its peak (quasi-steady state), then p' and q rise.

    Criterion: :func:`states` finds a quasi-steady state, and over [QSS, end] both p' and q rise
    (:func:`trend`).  If no q minimum exists but p' passes a minimum and then rises together with q
    (a phase-transformation point without a q drop), the outcome is 'partly'.
    """
    st = states(uc2)
    g = _gamma(uc2)
    p = uc2["p"].values
    q = uc2["q"].values
    if st.quasi_steady >= 0:
        k = st.quasi_steady
        tp, tq = trend(g[k:], p[k:]), trend(g[k:], q[k:])
        ok = [True, tp.direction == 1, tq.direction == 1]
        res = (f"peak q = {_kpa(q[st.peak])} at γ = {_pct(g[st.peak])}, quasi-steady state q = {_kpa(q[k])}, "
               f"p' = {_kpa(p[k])} at γ = {_pct(g[k])} (drop {_kpa(st.drawdown)}, noise {_kpa(st.q_noise)}); after it "
               + _fmt_trend("p'", tp, 1e-3, " kPa") + ", " + _fmt_trend("q", tq, 1e-3, " kPa"))
        outcome = _outcome(ok)
    else:
        k = st.p_min
        tp, tq = trend(g[k:], p[k:]), trend(g[k:], q[k:])
        rises = tp.direction == 1 and tq.direction == 1
        res = (f"no q minimum after a peak (largest drop of smoothed q {_kpa(st.drawdown)}, noise {_kpa(st.q_noise)}); "
               f"p' is smallest ({_kpa(p[k])}) at γ = {_pct(g[k])}, after which "
               + _fmt_trend("p'", tp, 1e-3, " kPa") + ", " + _fmt_trend("q", tq, 1e-3, " kPa"))
        outcome = "partly" if rises else "not reproduced"
    return ClaimResult("UC2-quasi-steady-state",
                       "Medium UC2: after a peak q passes a minimum (quasi-steady state), after which p' and q increase.",
                       res, outcome, {"states": st.as_dict(), "p_after": tp.as_dict(), "q_after": tq.as_dict(),
                                      "split_record": k, "gamma_split": float(g[k])})


def uc2_force_trends(uc2: xr.Dataset) -> ClaimResult:
    """UC2: before the quasi-steady state fn_mean falls and fn_cov rises; after it the reverse.

    Criterion: :func:`trend` over [start, QSS] and [QSS, end]; without a quasi-steady state the split
    is at the p' minimum (then at most 'partly').
    """
    st = states(uc2)
    g = _gamma(uc2)
    m = uc2["fn_mean"].values
    c = uc2["fn_cov"].values
    k = st.quasi_steady if st.quasi_steady >= 0 else st.p_min
    t = {"mean_before": trend(g[:k + 1], m[:k + 1]), "cov_before": trend(g[:k + 1], c[:k + 1]),
         "mean_after": trend(g[k:], m[k:]), "cov_after": trend(g[k:], c[k:])}
    want = {"mean_before": -1, "cov_before": 1, "mean_after": 1, "cov_after": -1}
    ok = [t[n].direction == want[n] for n in want]
    where = "quasi-steady state" if st.quasi_steady >= 0 else "p' minimum (no quasi-steady state found)"
    res = (f"split at the {where}, γ = {_pct(g[k])}. Before: " + _fmt_trend("mean", t["mean_before"], 1e3, " mN")
           + "; " + _fmt_trend("COV", t["cov_before"]) + ". After: "
           + _fmt_trend("mean", t["mean_after"], 1e3, " mN") + "; " + _fmt_trend("COV", t["cov_after"]) + ".")
    outcome = _outcome(ok)
    if st.quasi_steady < 0 and outcome == "reproduced":
        outcome = "partly"
    return ClaimResult("UC2-force-trends",
                       "Medium UC2: before the quasi-steady state the mean falls and the COV rises; after it the mean "
                       "rises and the COV falls (forces become more uniform).",
                       res, outcome, {"split_record": k, "quasi_steady_found": st.quasi_steady >= 0,
                                      **{n: v.as_dict() for n, v in t.items()}})


def uc1_no_liquefaction(uc1: xr.Dataset) -> ClaimResult:
    """UC1 (densest): no liquefaction.  Criterion: p' > NOT_LIQUEFIED_P·p'0 at every record after the first."""
    liq = _liquefied(uc1)
    ok = liq["p_min_after_start_ratio"] > NOT_LIQUEFIED_P
    g = _gamma(uc1)
    res = (f"smallest p' = {_kpa(liq['p_min'])} ({_pct(liq['p_min_ratio'])} of p'0); at the end (γ = {_pct(g[-1])}) "
           f"p' = {_kpa(uc1['p'].values[-1])}, q = {_kpa(uc1['q'].values[-1])}")
    return ClaimResult("UC1-no-liquefaction", "Dense UC1 does not liquefy: q keeps rising, p' first falls then rises.",
                       res, "reproduced" if ok else "not reproduced",
                       {**liq, "criterion": f"p' > {NOT_LIQUEFIED_P:g} p'0 throughout"})


def uc1_force_trends(uc1: xr.Dataset) -> ClaimResult:
    """UC1: fn_mean first falls then rises; fn_cov rises.

    Criterion: the minimum of fn_mean (the smallest record near the minimum of smoothed fn_mean) splits
    the test; :func:`trend` of fn_mean falls over [start, min] and rises over [min, end] (a window of
    fewer than MIN_POINTS records is decided against the noise of the whole series); fn_cov rises over
    the whole test.
    """
    g = _gamma(uc1)
    m = uc1["fn_mean"].values
    c = uc1["fn_cov"].values
    ks = int(np.argmin(smooth(m)))
    k = max(0, ks - SMOOTH // 2) + int(np.argmin(m[max(0, ks - SMOOTH // 2): ks + SMOOTH // 2 + 1]))
    sig = noise(m)
    t = {"mean_before": trend(g[:k + 1], m[:k + 1], sigma=sig), "mean_after": trend(g[k:], m[k:], sigma=sig),
         "cov": trend(g, c)}
    want = {"mean_before": -1, "mean_after": 1, "cov": 1}
    ok = [t[n].direction == want[n] for n in want]
    res = (f"smallest mean {m[k] * 1e3:.3g} mN at γ = {_pct(g[k])}; before it "
           + _fmt_trend("mean", t["mean_before"], 1e3, " mN") + "; after it "
           + _fmt_trend("mean", t["mean_after"], 1e3, " mN") + "; over the test " + _fmt_trend("COV", t["cov"]) + ".")
    return ClaimResult("UC1-force-trends",
                       "Dense UC1: the mean of contact normal forces first decreases then increases with γ, "
                       "while the COV increases.",
                       res, _outcome(ok), {"min_record": k, "gamma_min": float(g[k]),
                                           **{n: v.as_dict() for n, v in t.items()}})


# --------------------------------------------------------------------------- claims: cyclic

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


def _liq_cycle(cyc) -> int:
    return int(cyc.attrs.get("initial_liquefaction_cycle", -1))


def _max_cycles(cyc) -> int:
    try:
        return int(json.loads(cyc.attrs["config"])["cyclic"]["max_cycles"])
    except (KeyError, TypeError, ValueError):
        return int(cyc["cycle"].values.max())


def cyclic_liquefaction(cyc: xr.Dataset) -> ClaimResult:
    """UC1-cyclic: initial liquefaction within the cycle limit, and DA much larger from then on.

    Criteria: ``initial_liquefaction_cycle`` ≥ 1; at least one cycle before it; min DA of the
    cycles ≥ N_liq at least DA_RATIO × the max DA of the cycles before.
    """
    nl = _liq_cycle(cyc)
    cn = cyc["cycle_number"].values if "cycle_number" in cyc else np.array([], int)
    da = cyc["double_amplitude_strain"].values if "double_amplitude_strain" in cyc else np.array([])
    limit = _max_cycles(cyc)
    det = {"initial_liquefaction_cycle": nl, "max_cycles": limit, "criterion": cyc.attrs.get("liquefaction_criterion", ""),
           "cycles": cn.tolist(), "double_amplitude_strain": da.tolist(),
           "liquefaction_cycle_ru": int(cyc.attrs.get("liquefaction_cycle_ru", -1)),
           "liquefaction_cycle_da": int(cyc.attrs.get("liquefaction_cycle_da", -1))}
    if nl < 1:
        return ClaimResult("UC1-cyclic-liquefaction", _CYC_STATEMENT,
                           f"no initial liquefaction within {limit} cycles (largest DA {_pct(da.max() if da.size else 0)})",
                           "not reproduced", det)
    before = da[cn < nl]
    after = da[cn >= nl]
    ratio = float(after.min() / before.max()) if before.size and after.size and before.max() > 0 else float("nan")
    det.update({"da_max_before": float(before.max()) if before.size else float("nan"),
                "da_min_after": float(after.min()) if after.size else float("nan"), "da_ratio": ratio})
    ok = [True, before.size >= 1 and after.size >= 1 and ratio >= DA_RATIO]
    res = (f"initial liquefaction in cycle {nl} (limit {limit}; paper: 9th); DA before it at most "
           f"{_pct(det['da_max_before']) if before.size else 'n/a'}, from it on at least "
           f"{_pct(det['da_min_after']) if after.size else 'n/a'} (ratio {ratio:.3g}, needed ≥ {DA_RATIO:g})")
    return ClaimResult("UC1-cyclic-liquefaction", _CYC_STATEMENT, res, _outcome(ok), det)


_CYC_STATEMENT = ("Dense UC1-cyclic (q = ±60 kPa): initial liquefaction (p' = q = 0) is reached (9th cycle); "
                  "the DA of the cycles after it is much larger than before.")


def cyclic_force_trends(cyc: xr.Dataset) -> ClaimResult:
    """UC1-cyclic: before initial liquefaction, at a given q (each q = +q_amp reversal) the mean falls and the COV rises.

    Criterion: over the reversals of cycles 1 … N_liq − 1 (all cycles if none liquefied), :func:`trend`
    of fn_mean against cycle number falls and of fn_cov rises.  Fewer than MIN_POINTS reversals leave the
    trend undecided; then the signs of last − first reversal give at most 'partly' when at least 2 exist.
    """
    nl = _liq_cycle(cyc)
    cyc_no, rec = reversal_records(cyc, +1)
    keep = cyc_no < nl if nl > 0 else np.ones_like(cyc_no, bool)
    cyc_no, rec = cyc_no[keep], rec[keep]
    m = cyc["fn_mean"].values[rec]
    c = cyc["fn_cov"].values[rec]
    q = cyc["q"].values[rec]
    tm, tc = trend(cyc_no, m), trend(cyc_no, c)
    det = {"cycles": cyc_no.tolist(), "records": rec.tolist(), "fn_mean": m.tolist(), "fn_cov": c.tolist(),
           "q": q.tolist(), "mean": tm.as_dict(), "cov": tc.as_dict(), "initial_liquefaction_cycle": nl}
    if tm.direction is not None and tc.direction is not None:
        outcome = _outcome([tm.direction == -1, tc.direction == 1])
        res = (f"at the q = +q_amp reversals of cycles {cyc_no.min()}–{cyc_no.max()}: "
               + _fmt_trend("mean", tm, 1e3, " mN") + "; " + _fmt_trend("COV", tc))
    elif cyc_no.size >= 2:
        dm, dc = m[-1] - m[0], c[-1] - c[0]
        outcome = "partly" if (dm < 0 and dc > 0) else "not reproduced"
        res = (f"only {cyc_no.size} reversals before initial liquefaction (a trend needs {MIN_POINTS}): from cycle "
               f"{cyc_no[0]} to {cyc_no[-1]} the mean changes by {dm * 1e3:+.3g} mN and the COV by {dc:+.3g}")
    else:
        outcome = "not reproduced"
        res = f"only {cyc_no.size} reversal(s) before initial liquefaction (cycle {nl}): no trend can be assessed"
    return ClaimResult("UC1-cyclic-force-trends",
                       "UC1-cyclic: over the cycles before initial liquefaction, the mean of contact normal forces at a "
                       "given q (e.g. q = 60 kPa) decreases and the COV increases.",
                       res, outcome, det)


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


def cyclic_path_like_uc3(cyc: xr.Dataset, uc3: xr.Dataset) -> ClaimResult:
    """UC1-cyclic's mean-vs-COV path trends like UC3's: overall decreasing mean, increasing COV.

    Criterion: :func:`trend` against cycle number of the per-cycle time averages (:func:`cycle_means`)
    of fn_mean (falls) and fn_cov (rises) over cycles 1 … N_liq (all cycles if it did not liquefy); and
    :func:`trend` against γ of UC3's fn_mean (falls) and fn_cov (rises) over its whole test.
    """
    nl = _liq_cycle(cyc)
    cm, m = cycle_means(cyc, "fn_mean")
    _, c = cycle_means(cyc, "fn_cov")
    sel = cm <= nl if nl > 0 else np.ones_like(cm, bool)
    tm, tc = trend(cm[sel], m[sel]), trend(cm[sel], c[sel])
    g = _gamma(uc3)
    um, uc = trend(g, uc3["fn_mean"].values), trend(g, uc3["fn_cov"].values)
    ok = [tm.direction == -1, tc.direction == 1, um.direction == -1, uc.direction == 1]
    last = int(cm[sel].max()) if sel.any() else 0
    res = (f"UC1-cyclic, per-cycle averages of cycles 1–{last}: " + _fmt_trend("mean", tm, 1e3, " mN") + "; "
           + _fmt_trend("COV", tc) + ". UC3 over its test: " + _fmt_trend("mean", um, 1e3, " mN") + "; "
           + _fmt_trend("COV", uc) + ".")
    return ClaimResult("UC1-cyclic-path-like-UC3",
                       "UC1-cyclic: the overall mean-versus-COV trend is a decreasing mean and an increasing COV, "
                       "like the loose UC3 (Fig. 7).",
                       res, _outcome(ok), {"cyclic_mean": tm.as_dict(), "cyclic_cov": tc.as_dict(),
                                           "uc3_mean": um.as_dict(), "uc3_cov": uc.as_dict(),
                                           "cycles": cm[sel].tolist(), "cycle_fn_mean": m[sel].tolist(),
                                           "cycle_fn_cov": c[sel].tolist()})


def cyclic_first_loading_like_uc1(cyc: xr.Dataset, uc1: xr.Dataset) -> ClaimResult:
    """UC1-cyclic's first loading (0 → +q_amp) follows UC1's mean-vs-COV path (same sample).

    Criterion: at the q values of the first loading of UC1-cyclic (records before the first reversal,
    q > 5 % of q_amp), UC1's fn_mean and fn_cov interpolated at the same q (on UC1's rising branch up
    to q_amp) differ by less than FIRST_LOADING_RTOL (relative, largest difference).
    """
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
        return ClaimResult("UC1-cyclic-first-loading", _FIRST_STATEMENT, "too few records on the first loading to compare",
                           "not reproduced", {})
    m_uc1 = np.interp(qc[sel], mono[keep], m1[keep])
    c_uc1 = np.interp(qc[sel], mono[keep], c1[keep])
    dm = float(np.max(np.abs(mc[sel] / m_uc1 - 1)))
    dc = float(np.max(np.abs(cc[sel] / c_uc1 - 1)))
    ok = [dm < FIRST_LOADING_RTOL, dc < FIRST_LOADING_RTOL]
    res = (f"over {int(sel.sum())} records of the first loading, fn_mean differs from UC1's at equal q by at most "
           f"{_pct(dm)} and fn_cov by at most {_pct(dc)} (tolerance {_pct(FIRST_LOADING_RTOL)})")
    return ClaimResult("UC1-cyclic-first-loading", _FIRST_STATEMENT, res, _outcome(ok),
                       {"max_rel_diff_mean": dm, "max_rel_diff_cov": dc, "n": int(sel.sum())})


_FIRST_STATEMENT = ("UC1-cyclic: the mean-versus-COV response during the initial loading of the 1st cycle is identical "
                    "to that of UC1 (same sample).")


# --------------------------------------------------------------------------- cross-checks

def density_ordering(uc1: xr.Dataset, uc2: xr.Dataset, uc3: xr.Dataset) -> ClaimResult:
    """The loosest sample (UC3) liquefies and the densest (UC1) does not; void ratios ordered UC1 < UC2 < UC3."""
    e = {k: float(d.attrs["void_ratio_before_shear"]) for k, d in (("UC1", uc1), ("UC2", uc2), ("UC3", uc3))}
    l3, l1 = _liquefied(uc3), _liquefied(uc1)
    ordered = e["UC1"] < e["UC2"] < e["UC3"]
    ok = [ordered, l3["liquefied"], l1["p_min_after_start_ratio"] > NOT_LIQUEFIED_P]
    res = (f"void ratios UC1 {e['UC1']:.3f}, UC2 {e['UC2']:.3f}, UC3 {e['UC3']:.3f} (paper 0.745, 0.783, 0.792); "
           f"UC3 p'_min/p'0 = {l3['p_min_ratio']:.3g} (liquefied: {l3['liquefied']}); "
           f"UC1 p'_min/p'0 = {l1['p_min_after_start_ratio']:.3g}")
    return ClaimResult("loose-liquefies-dense-does-not",
                       "The loosest sample (UC3) liquefies under monotonic loading, the densest (UC1) does not.",
                       res, _outcome(ok), {"void_ratio": e, "uc3": l3, "uc1": l1, "ordered": ordered})


def fn_tracks_p_over_z(histories: dict[str, xr.Dataset], samples: dict[str, xr.Dataset] | None = None) -> ClaimResult:
    """⟨f_n⟩ tracks p'/Z.

    Criteria: (a) Pearson r ≥ CORRELATION_MIN between fn_mean and p'/Z over the records (Z > 0) of
    every test; (b) where the sample files are given, at every snapshot the trace of the Love–Weber
    stress, Σ_c (f_n ℓ − F_s·d) = 3 p' V, holds to IDENTITY_RTOL (V = (1 + e)·V_s from the record's void
    ratio and the sample's radii), and the normal part alone, Σ_c f_n ℓ = 3 p' V (i.e.
    ⟨f_n ℓ⟩ = 3p'V/N_c), to NORMAL_PART_RTOL (the stored shear force F_s is not exactly normal to the
    branch vector d).
    """
    rs, n_rec = {}, 0
    for k, ds in histories.items():
        z = ds["coordination_number"].values
        ok = z > 0
        x = ds["p"].values[ok] / z[ok]
        y = ds["fn_mean"].values[ok]
        rs[k] = float(np.corrcoef(x, y)[0, 1]) if x.size > 2 else float("nan")
        n_rec += int(ok.sum())
    corr_ok = all(np.isfinite(r) and r >= CORRELATION_MIN for r in rs.values())
    det = {"pearson_r": rs, "records": n_rec}
    ident = None
    if samples:
        exact, normal = [], []
        for k, ds in histories.items():
            s = samples.get("UC1" if k == "UC1-cyclic" else k)
            if s is None or "snapshot_record" not in ds:
                continue
            vs = float(np.sum(4.0 / 3.0 * np.pi * s["radius"].values ** 3))
            off = np.append(ds["snapshot_offset"].values, ds.sizes["snapshot_contact"])
            fn = ds["contact_normal_force"].values
            d = ds["contact_branch"].values
            ell = np.linalg.norm(d, axis=1)
            ftd = np.einsum("ij,ij->i", ds["contact_tangential_force"].values, d)
            p0 = float(ds.attrs.get("p0", 1e5))
            for n, r in enumerate(ds["snapshot_record"].values):
                a, b = off[n], off[n + 1]
                vol = (1.0 + float(ds["void_ratio"].values[r])) * vs
                rhs = 3.0 * float(ds["p"].values[r]) * vol
                if rhs <= 1e-9 * 3.0 * p0 * vol:
                    continue
                fl = float(np.sum(fn[a:b] * ell[a:b]))
                exact.append(abs(fl - float(np.sum(ftd[a:b])) - rhs) / rhs)
                normal.append(abs(fl - rhs) / rhs)
        if exact:
            ident = max(exact) <= IDENTITY_RTOL and max(normal) <= NORMAL_PART_RTOL
            det.update({"identity_snapshots": len(exact), "identity_max_rel_err": float(max(exact)),
                        "normal_part_max_rel_err": float(max(normal))})
    ok = [corr_ok] + ([ident] if ident is not None else [])
    res = "Pearson r(fn_mean, p'/Z): " + ", ".join(f"{k} {v:.4f}" for k, v in rs.items())
    if ident is not None:
        res += (f"; at {det['identity_snapshots']} snapshots Σ(f_n ℓ − F_s·d) = 3p'V holds to "
                f"{det['identity_max_rel_err']:.1e} (tolerance {IDENTITY_RTOL:g}) and Σ f_n ℓ = 3p'V to "
                f"{det['normal_part_max_rel_err']:.1e} (tolerance {NORMAL_PART_RTOL:g})")
    return ClaimResult("fn-tracks-p-over-Z",
                       "Cross-check (physics): the mean normal force follows p'/Z, since ⟨f_n ℓ⟩ = 3p'V/N_c.",
                       res, _outcome(ok), det)


# --------------------------------------------------------------------------- all claims

def load(data_dir) -> tuple[dict[str, xr.Dataset], dict[str, xr.Dataset]]:
    """(histories, samples) of a data directory; raises FileNotFoundError naming what is missing."""
    from .ncio import read_dataset
    d = Path(data_dir)
    missing = [f"{t}.nc" for t in TESTS if not (d / f"{t}.nc").exists()]
    if missing:
        raise FileNotFoundError(f"{d}: missing {', '.join(missing)}; run `liqdem run all --out {d}`")
    hist = {t: read_dataset(d / f"{t}.nc", "history") for t in TESTS}
    samples = {}
    for s in ("UC1", "UC2", "UC3"):
        f = d / f"{s}.sample.nc"
        if f.exists():
            with xr.open_dataset(f) as ds:
                samples[s] = ds[["radius"]].load()
                samples[s].attrs = dict(ds.attrs)
    return hist, samples


def evaluate(hist: dict[str, xr.Dataset], samples: dict[str, xr.Dataset] | None = None) -> list[ClaimResult]:
    """Every claim, from loaded Datasets."""
    u1, u2, u3, cy = (hist[t] for t in TESTS)
    return [uc3_static_liquefaction(u3), uc3_force_trends(u3), uc2_quasi_steady(u2), uc2_force_trends(u2),
            uc1_no_liquefaction(u1), uc1_force_trends(u1), cyclic_liquefaction(cy), cyclic_force_trends(cy),
            cyclic_path_like_uc3(cy, u3), cyclic_first_loading_like_uc1(cy, u1), density_ordering(u1, u2, u3),
            fn_tracks_p_over_z(hist, samples)]


def evaluate_all(data_dir) -> list[ClaimResult]:
    """Every claim of the paper, decided from the history (and sample) files in ``data_dir``."""
    hist, samples = load(data_dir)
    return evaluate(hist, samples)


def main(argv=None) -> int:  # pragma: no cover - convenience
    import sys
    d = (argv or sys.argv[1:] or ["data/ci"])[0]
    for r in evaluate_all(d):
        print(f"{r.symbol} {r.claim_id}: {r.outcome}\n    {r.our_result}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
