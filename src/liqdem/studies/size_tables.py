"""The size check of the chapter 'Beyond the paper': the monotonic tests at ci, quick and paper scale,
read from the compact file ``size.nc`` (:func:`liqdem.studies.ensemble.size_check`).

The file holds, over (size_test, scale, seed), the void ratios before shear (global and of the interior
region), the response code (:data:`~liqdem.claims.responses.RESPONSES`), q on a shear-strain grid (Pa),
the claims' outcome codes (2 ✔, 1 ≈, 0 ✘, −1 not decided), the wall times (s) and UC1-cyclic's N_L per
(scale, seed).  A (test, scale, seed) case ran when its void ratio is finite.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..claims.responses import LETTER, PAPER_RESPONSE, RESPONSES
from .ensemble import OUTCOME_SYMBOL
from .figures import Plain, seed_span
from .study import PAPER_E, fmt_seeds


def _cases(size, var, t, sc) -> np.ndarray:
    return size[var].sel(size_test=t, scale=sc).values


def letters(size: xr.Dataset, t: str, sc: str) -> str:
    """The response letters (D Q S F) of test ``t`` at scale ``sc``, one per seed that ran."""
    ok = np.isfinite(_cases(size, "void_ratio_before_shear", t, sc))
    return "".join(LETTER[RESPONSES[int(v)]] for v in _cases(size, "response", t, sc)[ok])


def mean_sd(v) -> str:
    """'mean ± sd' (ddof 1) of the finite values, three decimals; the value alone for one, '–' for none."""
    return fmt_seeds(v, lambda x: f"{x.mean():.3f} ± {x.std(ddof=1):.3f}")


def seed_mean(size: xr.Dataset, var: str, t: str, sc: str) -> float:
    """Mean over the seeds that ran of ``var`` (NaN if none ran)."""
    v = _cases(size, var, t, sc)
    v = v[np.isfinite(v)]
    return float(v.mean()) if v.size else float("nan")


def seed_sd(size: xr.Dataset, t: str, sc: str) -> float:
    """Standard deviation (ddof 1) of the global e before shear between the seeds (NaN below two)."""
    v = _cases(size, "void_ratio_before_shear", t, sc)
    v = v[np.isfinite(v)]
    return float(v.std(ddof=1)) if v.size > 1 else float("nan")


def sd_span(size: xr.Dataset | None, sc: str) -> Plain:
    """The range of :func:`seed_sd` over the tests at scale ``sc``, three decimals ("0.005–0.007", one value
    where they agree to three decimals); "–" without the file, the scale or two seeds."""
    if size is None or sc not in size["scale"].values:
        return Plain("–")
    sd = [x for x in (seed_sd(size, str(t), sc) for t in size["size_test"].values) if np.isfinite(x)]
    if not sd:
        return Plain("–")
    lo, hi = f"{min(sd):.3f}", f"{max(sd):.3f}"
    return Plain(lo if lo == hi else f"{lo}–{hi}")


def table_rows(size: xr.Dataset) -> list[list]:
    """Rows (scale, particles, test, seeds run, global e, interior e, responses, q peak in kPa as
    mean ± sd, the claims' symbols per seed) of every (scale, test) that ran; the claims of a test are
    those whose id starts with it, joined by ' / '."""
    rows = []
    for sc in size["scale"].values:
        for t in size["size_test"].values:
            ok = np.isfinite(_cases(size, "void_ratio_before_shear", t, sc))
            if not ok.any():
                continue
            qpk = np.nanmax(_cases(size, "size_q", t, sc)[ok], axis=1) / 1e3
            oc = size["claim_outcome"].sel(scale=sc)
            outs = " / ".join("".join(OUTCOME_SYMBOL[int(v)] for v in oc.sel(claim=c).values[ok])
                              for c in size["claim"].values if c.startswith(t + "-"))
            rows.append([sc, int(size["n_particles"].sel(scale=sc)), t, int(ok.sum()),
                         mean_sd(_cases(size, "void_ratio_before_shear", t, sc)),
                         mean_sd(_cases(size, "void_ratio_interior_before_shear", t, sc)), letters(size, t, sc),
                         f"{qpk.mean():.0f} ± {qpk.std(ddof=1) if ok.sum() > 1 else 0:.0f}", outs])
    return rows


def largest(size: xr.Dataset) -> str:
    """The largest scale of the file: 'paper' if it has one, else its last."""
    scales = list(size["scale"].values)
    return "paper" if "paper" in scales else str(scales[-1])


def against_paper(size: xr.Dataset) -> dict:
    """The responses at the largest scale against the paper's (UC1 D, UC2 Q, UC3 F): ``scale``,
    ``as_paper`` (the tests every seed of which responds as the paper's) and ``differ``, a list of
    (test, its letters, the paper's letter) for the others."""
    big = largest(size)
    tests = [str(t) for t in size["size_test"].values]
    same = [t for t in tests if letters(size, t, big) and set(letters(size, t, big)) == {LETTER[PAPER_RESPONSE[t]]}]
    return {"scale": big, "as_paper": same,
            "differ": [(t, letters(size, t, big), LETTER[PAPER_RESPONSE[t]]) for t in tests if t not in same]}


def values(size: xr.Dataset) -> dict:
    """The numbers the chapter's list of what the sizes say quotes: ``sd_<test>_<scale>`` (:func:`seed_sd`),
    ``resp_<test>_<scale>`` (:func:`letters`, '–' for none), ``size_big`` (:func:`largest`), ``size_scales``
    ('ci → quick → paper'), ``size_e_global`` and ``size_e_interior`` (seed-mean e of each test over the
    scales, 'UC1 0.845 → 0.783 → 0.744; …'), ``size_paper_e`` (the paper's e, 'a / b / c') and
    ``frac_<scale>``, 'k of n' (seed, claim) pairs reproduced of those decided."""
    scales = [str(s) for s in size["scale"].values]
    tests = [str(t) for t in size["size_test"].values]

    def over_scales(var):
        return Plain("; ".join(f"{t} " + " → ".join(f"{seed_mean(size, var, t, sc):.3f}" for sc in scales)
                               for t in tests))
    out = {}
    for t in tests:
        for sc in scales:
            out[f"sd_{t}_{sc}"] = seed_sd(size, t, sc)
            out[f"resp_{t}_{sc}"] = Plain(letters(size, t, sc) or "–")
    out.update(size_big=Plain(largest(size)), size_e_global=over_scales("void_ratio_before_shear"),
               size_e_interior=over_scales("void_ratio_interior_before_shear"),
               size_scales=Plain(" → ".join(scales)), size_paper_e=Plain(" / ".join(f"{PAPER_E[t]:.3f}" for t in tests)))
    for sc in scales:
        o = size["claim_outcome"].sel(scale=sc).values
        decided = o[o >= 0]
        out[f"frac_{sc}"] = f"{(decided == 2).sum()} of {decided.size}"
    return out


def cyclic_n_l(size: xr.Dataset, sc: str) -> str:
    """UC1-cyclic's N_L per seed that ran at scale ``sc``: '15, 12', 'none in 30' for a seed that did not
    liquefy in its 30 cycles; 'not run' if none ran, '–' if the file has no cyclic test or no such scale."""
    if "cyclic_initial_liquefaction_cycle" not in size or sc not in size["scale"].values:
        return "–"
    nl = size["cyclic_initial_liquefaction_cycle"].sel(scale=sc).values
    run = size["cyclic_cycles_run"].sel(scale=sc).values
    out = [str(int(n)) if np.isfinite(n) else f"none in {int(r)}" for n, r in zip(nl, run) if np.isfinite(r)]
    return ", ".join(out) or "not run"


def wall_time_rows(size: xr.Dataset) -> list[list]:
    """Rows (test, seed, preparation, test) of the paper-scale runs, wall times in minutes (one decimal);
    UC1-cyclic's preparation is UC1's sample.  Empty without paper-scale runs."""
    if "paper" not in size["scale"].values or "test_wall_s" not in size:
        return []
    seeds = size["seed"].values
    rows = []
    for t in size["size_test"].values:
        w, pw = _cases(size, "test_wall_s", t, "paper"), _cases(size, "preparation_wall_s", t, "paper")
        rows += [[t, int(seeds[k]), f"{pw[k] / 60:.1f}", f"{w[k] / 60:.1f}"] for k in np.flatnonzero(np.isfinite(w))]
    cw = size["cyclic_test_wall_s"].sel(scale="paper").values
    rows += [["UC1-cyclic", int(seeds[k]), "(UC1's sample)", f"{cw[k] / 60:.1f}"] for k in np.flatnonzero(np.isfinite(cw))]
    return rows


def seed_counts(size: xr.Dataset) -> dict:
    """The seeds each scale of the size check ran (a seed counts when any test ran in it):
    ``size_nseeds_<scale>`` (how many, for the chapter to word) and ``size_seedlist_<scale>`` ('1–5', '1')."""
    out = {}
    for sc in (str(x) for x in size["scale"].values):
        ran = np.isfinite(size["void_ratio_before_shear"].sel(scale=sc).values).any(axis=0)
        got = [int(x) for x, ok in zip(size["seed"].values, ran) if ok]
        out[f"size_nseeds_{sc}"] = len(got)
        out[f"size_seedlist_{sc}"] = Plain(seed_span(got))
    return out


def paper_targets() -> dict:
    """The paper's void ratios the chapter quotes: ``paper_e_uc3`` (the loose sample's) and ``paper_e_gap_23``
    (loose − medium), three decimals."""
    return {"paper_e_uc3": Plain(f"{PAPER_E['UC3']:.3f}"), "paper_e_gap_23": Plain(f"{PAPER_E['UC3'] - PAPER_E['UC2']:.3f}")}


def paper_evidence(size: xr.Dataset, paper: xr.Dataset | None) -> dict:
    """What the size check's verdict at the paper's size rests on: ``own``, the size check's own
    paper-scale runs, and ``ensemble``, the default's paper-size ensemble ``paper`` (a compact ensemble
    file), each None where there is none, else ``n`` (seeds), ``seeds`` ('1–3') and ``uc3`` (the loose
    sample's response letter per seed)."""
    from . import outcomes
    own = ens = None
    if "paper" in size["scale"].values:
        ran = np.isfinite(size["void_ratio_before_shear"].sel(scale="paper").values).any(axis=0)
        got = [int(x) for x, ok in zip(size["seed"].values, ran) if ok]
        own = {"n": len(got), "seeds": seed_span(got), "uc3": letters(size, "UC3", "paper")}
    if paper is not None:
        ens = {"n": int(paper.sizes["seed"]), "seeds": seed_span(paper["seed"].values),
               "uc3": "".join(LETTER.get(x, "–") for x in outcomes.responses(paper)["UC3"])}
    return {"own": own, "ensemble": ens}
