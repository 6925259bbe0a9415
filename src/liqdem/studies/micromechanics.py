"""The micromechanics of the onset as the chapter's numbers: the force-trend claims over the builds and
ensembles, the distribution of the normal forces at a snapshot, the coordination number and the
fractions of sliding and rolling-limited contacts.

Inputs: the history files of one build (``{test: Dataset}``) and the compact ensemble files
``robustness.nc`` and ``paper_size_default.nc``.  Forces in N, fractions in %.
"""

from __future__ import annotations

import numpy as np

from .. import claims
from .outcomes import column
from .paper_size import yield_rotation
from .sources import MONOTONIC, TESTS
from .tables import Plain

FORCE_CLAIMS = tuple(c.claim_id for c in claims.REGISTRY if isinstance(c, claims.TrendClaim))
"""The force-trend claims of the registry (its before/after trend claims), in registry order."""
BINS = np.linspace(0, 5, 26)
"""Bins of f_n/⟨f_n⟩ for the force distributions."""


def headline(hist: dict, ens: dict) -> dict:
    """The summary box's numbers: ``m_build`` (force-trend claims reproduced by this build), ``m_scale``,
    and per ensemble ``name`` of ``ens`` ``m_<name>``: per force-trend claim in it {"test", "k", "n"} (the
    claim reproduced in k of n seeds; none without the file), for the chapter to list
    (:func:`liqdem.studies.tables.listing`)."""
    here = {r.claim_id: r.outcome for r in claims.evaluate(hist)}
    out = {"m_build": sum(here[c] == "reproduced" for c in FORCE_CLAIMS), "m_scale": Plain(hist["UC1"].attrs["scale"])}
    for name, ds in ens.items():
        col = column(ds)
        out[f"m_{name}"] = [{"test": c.removesuffix("-force-trends"), "k": col[c]["reproduced"], "n": col[c]["decided"]}
                            for c in FORCE_CLAIMS if c in col]
    return out


def force_claim_count() -> dict:
    """How many force-trend claims the chapter covers (:data:`FORCE_CLAIMS`), by glue name: ``m_n`` ('4') and
    ``m_n_words`` ('four')."""
    from .tables import number
    return {"m_n": Plain(str(len(FORCE_CLAIMS))), "m_n_words": Plain(number(len(FORCE_CLAIMS)))}


def density(fn: np.ndarray, bins: np.ndarray = BINS) -> np.ndarray:
    """Probability density of f_n/⟨f_n⟩ in ``bins`` (NaN in an empty bin, so a log axis skips it)."""
    h, _ = np.histogram(fn / fn.mean(), bins=bins, density=True)
    return np.where(h > 0, h, np.nan)


def reversal_picks(cyc, most: int = 8) -> list[tuple[int, int, int]]:
    """(index among the reversals at q = +q_amp, cycle, snapshot index) of up to ``most`` reversals spread
    evenly over the cyclic test, those that have a snapshot."""
    srec = cyc["snapshot_record"].values
    cn, rec = claims.reversal_records(cyc, +1)
    pick = np.unique(np.linspace(0, cn.size - 1, min(cn.size, most)).round().astype(int)) if cn.size else []
    out = []
    for i in pick:
        k = np.flatnonzero(srec == rec[i])
        if k.size:
            out.append((int(i), int(cn[i]), int(k[0])))
    return out


def coordination(hist: dict) -> dict:
    """``zm0_<t>`` and ``zmmin_<t>``: the mechanical coordination number of each test at its start and its
    smallest."""
    out = {}
    for t in TESTS:
        z = hist[t]["mechanical_coordination_number"].values
        out[f"zm0_{t}"], out[f"zmmin_{t}"] = float(z[0]), float(z.min())
    return out


def sliding(hist: dict, lo: float = 2.0, hi: float = 10.0) -> dict:
    """The fractions of sliding and rolling-limited contacts: ``slide_<t>`` and ``roll_<t>``, each monotonic
    test's mean % over shear strains ``lo``–``hi`` % (``slide_band``, '2–10'); ``slide_start`` (UC1's sliding %
    before shear) and the rolling yield rotations ``theta_y_cr`` and ``theta_y_radius`` (rad) of the contact-radius and
    radius readings."""
    out = {}
    for t in MONOTONIC:
        ds = hist[t]
        g = 100 * ds["shear_strain"].values
        k = (g >= lo) & (g <= hi)
        out[f"slide_{t}"] = 100 * float(np.nanmean(ds["sliding_fraction"].values[k]))
        out[f"roll_{t}"] = 100 * float(np.nanmean(ds["rolling_yield_fraction"].values[k]))
    k0 = hist["UC1"]["shear_strain"].values <= 0.0
    return {"theta_y_cr": Plain(f"{yield_rotation('contact_radius', 'ri_rj'):.1e}"),
            "theta_y_radius": Plain(f"{yield_rotation('radius', 'ri_rj'):.1e}"), **out, "slide_band": Plain(f"{lo:g}–{hi:g}"),
            "slide_start": Plain(f"{100 * np.nanmean(hist['UC1']['sliding_fraction'].values[k0]):.0f} %")}
