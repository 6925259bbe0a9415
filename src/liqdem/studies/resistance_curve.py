"""The liquefaction resistance curve of the chapter 'Beyond the paper': UC1-cyclic at several cyclic
stress ratios CSR = q_amp / (2 p'0) and seeds, read from the compact file ``csr.nc``
(:func:`liqdem.studies.ensemble.csr_curve`).

The file holds, over (q_amp, seed), ``n_liq`` the cycle of initial liquefaction (NaN: none, or not run),
``cycles_run`` the cycles a run went through (NaN: not run), ``ru_last_cycle`` the pore-pressure ratio of
its last cycle, and ``csr`` over q_amp.  q_amp is stored in Pa and returned in kPa.
"""

from __future__ import annotations

import numpy as np
import xarray as xr


def amplitudes(csr: xr.Dataset, planned_kpa) -> dict:
    """The amplitudes run and those of the campaign's grid not run yet: ``ran`` and ``left`` (sorted, kPa),
    ``seeds`` (the file's seeds, ints); ``planned_kpa`` is the spec's ``q_amp_kpa`` grid."""
    ran = sorted(float(q) / 1e3 for q in csr["q_amp"].values)
    return {"ran": ran, "left": [q for q in sorted(float(q) for q in planned_kpa) if q not in ran],
            "seeds": [int(s) for s in csr["seed"].values]}


def liquefied_median(csr: xr.Dataset) -> np.ndarray:
    """Per amplitude (shape (q_amp,)) the median N_L of the seeds that liquefied; NaN where none did."""
    return np.array([np.median(v[np.isfinite(v)]) if np.isfinite(v).any() else np.nan for v in csr["n_liq"].values])


def table_rows(csr: xr.Dataset) -> list[list[str]]:
    """Rows (q_amp in kPa, CSR, one cell per seed, median of the liquefied seeds) of the resistance table; a
    seed's cell is its N_L, '> n' when it did not liquefy within the n cycles it ran, '–' when not run."""
    n, run, x = csr["n_liq"].values, csr["cycles_run"].values, csr["csr"].values
    med = liquefied_median(csr)
    rows = []
    for a, q in enumerate(csr["q_amp"].values):
        cells = [str(int(v)) if np.isfinite(v) else (f"> {int(r)}" if np.isfinite(r) else "–")
                 for v, r in zip(n[a], run[a])]
        rows.append([f"{q / 1e3:.0f}", f"{x[a]:.3f}"] + cells + [f"{med[a]:.1f}" if np.isfinite(med[a]) else "–"])
    return rows


def power_law(csr: xr.Dataset) -> dict | None:
    """The least-squares fit of log CSR = log a − b log N_L through every liquefied run (all seeds):
    {"a", "b", "runs"}; None with liquefied runs at fewer than two amplitudes."""
    n, x = csr["n_liq"].values, csr["csr"].values
    k, _ = np.nonzero(np.isfinite(n))
    if len(set(k)) < 2:
        return None
    slope, icpt = np.polyfit(np.log(n[np.isfinite(n)]), np.log(x[k]), 1)
    return {"a": float(np.exp(icpt)), "b": float(-slope), "runs": int(k.size)}


def threshold(csr: xr.Dataset) -> dict:
    """Where the curve starts: ``csr_none_max`` the largest CSR at which no seed liquefied (of the amplitudes
    run), ``csr_liq_min`` the smallest at which one did, ``csr_cap`` the most cycles any run went through;
    at the largest amplitude without liquefaction ``csr_none_q`` (kPa) and ``csr_none_ru`` the range of r_u
    of the last cycle over the seeds ('0.07–0.08'); ``low``, (q_amp in kPa, the largest r_u) at the smallest
    amplitude without liquefaction, None when it is that same amplitude.  NaN / '–' / None where there is none."""
    n, run, x = csr["n_liq"].values, csr["cycles_run"].values, csr["csr"].values
    ru, qa = csr["ru_last_cycle"].values, csr["q_amp"].values / 1e3
    liq_any = np.isfinite(n).any(axis=1)
    none = ~liq_any & np.isfinite(run).any(axis=1)
    out = {"csr_none_max": float(x[none].max()) if none.any() else float("nan"),
           "csr_liq_min": float(x[liq_any].min()) if liq_any.any() else float("nan"),
           "csr_cap": int(np.nanmax(run)), "csr_none_q": "–", "csr_none_ru": "–", "low": None}
    if none.any():
        k, k0 = int(np.flatnonzero(none)[-1]), int(np.flatnonzero(none)[0])
        out.update(csr_none_q=float(qa[k]), csr_none_ru=f"{np.nanmin(ru[k]):.2f}–{np.nanmax(ru[k]):.2f}")
        if k0 != k:
            out["low"] = (float(qa[k0]), float(np.nanmax(ru[k0])))
    return out


def seed_thresholds(csr: xr.Dataset) -> list[tuple[int, float | None, float | None]]:
    """Per seed that ran at two amplitudes or more: (seed, the largest amplitude below its smallest
    liquefied one at which it did not liquefy, that smallest liquefied amplitude), kPa; (seed, None, None)
    where it has no such pair.  A seed with one amplitude only (the robustness runs) is left out."""
    n, run, qa = csr["n_liq"].values, csr["cycles_run"].values, csr["q_amp"].values / 1e3
    out = []
    for b, seed in enumerate(int(s) for s in csr["seed"].values):
        done = np.isfinite(run[:, b])
        if done.sum() < 2:
            continue
        liq = done & np.isfinite(n[:, b])
        lo = qa[done & ~liq & (qa < (qa[liq].min() if liq.any() else np.inf))]
        out.append((seed, float(lo.max()), float(qa[liq].min())) if liq.any() and lo.size else (seed, None, None))
    return out
