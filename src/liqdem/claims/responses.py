"""The response of an undrained monotonic test: its characteristic states and its type, read once.

Every reader of a monotonic history asks the same questions through this module: the claims (peak,
quasi-steady state, liquefaction), the campaigns' ``response`` variable, the ensembles and the
book's studies (the response letters).  The criteria are those of :mod:`liqdem.claims.criteria`:

* :func:`states` – peak, quasi-steady state and p' minimum, located on the running mean of q over
  ``SMOOTH`` records: the peak is the maximum of smoothed q before its largest drawdown below the
  running maximum (the largest below a peak before ε_a = ``LATE_STRAIN``, when the largest of all
  follows a later peak and that earlier one exceeds the threshold: a late collapse does not hide an
  early state); a quasi-steady state is the end of that drawdown when it exceeds the threshold
  max(``NOISE_FACTOR``·σ_q, 2 % of the peak), σ_q the record-to-record noise of q, and q later
  rises again by as much;
* :func:`liquefied` – p' falls to ≤ ``LIQUEFIED_P``·p'0 and q at that record to ≤ ``LIQUEFIED_Q``·q_peak;
* :func:`classify` – the type, in this order: ``flows`` (liquefied: static liquefaction); ``dilates``
  when q has no peak, or its peak comes after ε_a = ``LATE_STRAIN`` (a late drop of a dilating sample
  is not a peak state); ``qss_then_dilation`` (a quasi-steady state); ``softens`` (a drawdown above
  the threshold without a later rise); else ``dilates``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .criteria import LIQUEFIED_P, LIQUEFIED_Q, NOISE_FACTOR, SMOOTH, noise, smooth

RESPONSES = ("dilates", "qss_then_dilation", "softens", "flows")
"""Response types of a monotonic test, in the order of a campaign's ``response`` codes: dilative;
quasi-steady state then dilation; softening without flow or recovery; flow to p' ≈ 0 (static
liquefaction)."""
LETTER = {"dilates": "D", "qss_then_dilation": "Q", "softens": "S", "flows": "F"}
"""One letter per response type, as the book's tables write them."""
PAPER_RESPONSE = {"UC1": "dilates", "UC2": "qss_then_dilation", "UC3": "flows"}
"""The paper's response of each monotonic test (§3)."""
LATE_STRAIN = 0.10
"""Axial strain (1) after which a peak of q counts as the late softening of a dilating sample."""
QSS_DROP = 0.02
"""Smallest drawdown of q below its running maximum, as a fraction of the peak, that is a state."""


@dataclass(frozen=True)
class States:
    """Characteristic states of a monotonic test (record indices; -1 where absent); q figures in Pa."""

    peak: int
    quasi_steady: int
    p_min: int
    drawdown: float
    rise_after: float
    q_noise: float
    threshold: float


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
    iq = _early_drawdown(qs, run_max, draw, ds["axial_strain"].values, sig) if "axial_strain" in ds else -1
    iq = int(np.argmax(draw)) if iq < 0 else iq
    ipk = int(np.argmax(qs[:iq + 1])) if iq > 0 else int(np.argmax(qs))
    dd = float(draw[iq])
    rise = float(qs[iq:].max() - qs[iq]) if iq < qs.size else 0.0
    thr = _threshold(sig, qs[ipk])
    qss = iq if (dd > thr and rise > thr and iq < qs.size - 1) else -1
    if qss < 0 and dd <= thr:
        ipk = int(np.argmax(qs))
    if qss < 0 and ipk >= qs.size - SMOOTH:
        ipk = -1          # q still rising at the end: no peak
    return States(peak=ipk, quasi_steady=qss, p_min=int(np.argmin(smooth(p))), drawdown=dd,
                  rise_after=rise, q_noise=sig, threshold=thr)


def _threshold(q_noise: float, q_peak: float) -> float:
    """Smallest drawdown (Pa) below a peak ``q_peak`` that is a state: max(NOISE_FACTOR·σ_q, QSS_DROP·peak)."""
    return max(NOISE_FACTOR * q_noise, QSS_DROP * max(float(q_peak), 0.0))


def _early_drawdown(qs: np.ndarray, run_max: np.ndarray, draw: np.ndarray, axial_strain: np.ndarray,
                    q_noise: float) -> int:
    """Record of the largest drawdown below a peak reached before ε_a = LATE_STRAIN, when the largest
    drawdown of all follows a later peak and this earlier one exceeds its threshold; else -1.

    A sample that passes a quasi-steady state, dilates and then collapses late (a small specimen's
    stick-slip) has its peak state in the early drawdown: the late collapse is not a peak state
    (:data:`LATE_STRAIN`), and must not hide the early one."""
    owner = np.maximum.accumulate(np.where(qs >= run_max, np.arange(qs.size), 0))
    early = axial_strain[owner] <= LATE_STRAIN
    i_all = int(np.argmax(draw))
    if early[i_all] or not early.any():
        return -1
    j = int(np.argmax(np.where(early, draw, -np.inf)))
    return j if draw[j] > _threshold(q_noise, qs[owner[j]]) else -1


def liquefied(ds: xr.Dataset) -> dict:
    """The liquefaction figures of a monotonic test (stresses in Pa, ratios 1) and the verdict ``liquefied``.

    ``liquefied``: at the smallest p', p' ≤ LIQUEFIED_P·p'0 and q ≤ LIQUEFIED_Q·q_peak (q_peak: the largest
    q up to that record); ``p_min_after_start_ratio`` is the smallest p'/p'0 after the first record.
    """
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


def classify(ds: xr.Dataset) -> str:
    """The response type (one of :data:`RESPONSES`) of a monotonic history (see the module docstring)."""
    if liquefied(ds)["liquefied"]:
        return "flows"
    st = states(ds)
    if st.peak < 0 or ds["axial_strain"].values[st.peak] > LATE_STRAIN:
        return "dilates"
    if st.quasi_steady >= 0:
        return "qss_then_dilation"
    return "softens" if st.drawdown > st.threshold else "dilates"


def response_code(ds: xr.Dataset) -> int:
    """Index into :data:`RESPONSES` of a history's response; −1 for a history of another protocol."""
    if ds.attrs.get("protocol") != "monotonic":
        return -1
    return RESPONSES.index(classify(ds))


def response_attrs() -> dict:
    """CF attributes of a ``response`` variable: int8 codes into :data:`RESPONSES`, −1 where there is none."""
    return {"units": "1", "long_name": "type of the undrained monotonic response (liqdem.claims.responses.classify)",
            "flag_values": np.arange(len(RESPONSES), dtype=np.int8), "flag_meanings": " ".join(RESPONSES),
            "_FillValue": np.int8(-1)}


def response_names(codes) -> list:
    """Names in :data:`RESPONSES` of float response codes, None for NaN or −1 (the file's _FillValue
    reads back as NaN in a float array)."""
    return [RESPONSES[int(c)] if np.isfinite(c) and c >= 0 else None for c in np.asarray(codes, float)]


def classified_by_another(ds: xr.Dataset) -> str | None:
    """The classifier a combined file's ``response`` names in its long_name when it is not
    :func:`classify` (files combined before the classifiers were merged name
    ``liqdem.calibration.classify``, whose threshold was a drop of 5 % of q or 2 kPa); None when the
    file has no response (none stored, or none of a monotonic test) or names this one."""
    if "response" not in ds or not (np.asarray(ds["response"].values, float) >= 0).any():
        return None
    long_name = str(ds["response"].attrs.get("long_name", ""))
    if long_name == response_attrs()["long_name"]:
        return None
    start, end = long_name.find("("), long_name.rfind(")")
    return long_name[start + 1:end] if 0 <= start < end else (long_name or "an unnamed classifier")
