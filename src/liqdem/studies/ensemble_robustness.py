"""``robustness.nc`` (and the files of its layout: the paper-size ensembles): per seed, the monotonic
curves on one grid, the thinned UC1-cyclic series and the outcome of every claim; and what the book reads
of such a file."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import claims
from ..ncio import read_dataset
from .ensemble_cases import (CLAIM_IDS, MONOTONIC, OUTCOME_CODE, OUTCOME_SYMBOL, case_files, curves,
                             gamma_grid, seed_coord, thin)
from .ensemble_config import file_provenance

CYCLIC_RECORDS = 3000
"""Most records of a cyclic series kept in robustness.nc (uniform thinning, last record kept)."""


def robustness(spec_path) -> xr.Dataset:
    """Curves, cyclic series and per-seed claim outcomes of the robustness campaign."""
    files = case_files(spec_path)
    seeds = sorted({k[1] for k in files})
    hists = {(k[0], k[1]): read_dataset(f, "history") for k, f in files.items()}
    grid = gamma_grid()
    data = curves(hists, MONOTONIC, seeds, grid, "rob_", ("test", "seed", "gamma"))
    # cyclic series, thinned
    series = {v: np.full((len(seeds), CYCLIC_RECORDS + 1), np.nan) for v in ("time", "q", "p", "fn_mean", "fn_cov", "cycle")}
    ncyc = 40
    table = {v: np.full((len(seeds), ncyc), np.nan) for v in ("double_amplitude_strain",)}
    scal = {v: np.full((len(MONOTONIC) + 1, len(seeds)), np.nan)
            for v in ("void_ratio_before_shear", "void_ratio_interior_before_shear", "q_peak")}
    n_liq = np.full(len(seeds), np.nan)
    outcome = np.full((len(seeds), len(CLAIM_IDS)), -1, dtype=np.int8)
    for b, s in enumerate(seeds):
        for a, t in enumerate(MONOTONIC + ("UC1-cyclic",)):
            if (t, s) in hists:
                scal["void_ratio_before_shear"][a, b] = float(hists[t, s].attrs["void_ratio_before_shear"])
                if "void_ratio_interior" in hists[t, s]:
                    scal["void_ratio_interior_before_shear"][a, b] = float(hists[t, s]["void_ratio_interior"].values[0])
                scal["q_peak"][a, b] = float(hists[t, s]["q"].max())
        cyc = hists.get(("UC1-cyclic", s))
        if cyc is not None:
            idx = thin(cyc.sizes["record"], CYCLIC_RECORDS)
            for v in series:
                series[v][b, :idx.size] = cyc[v].values[idx]
            nl = int(cyc.attrs.get("initial_liquefaction_cycle", -1))
            n_liq[b] = nl if nl > 0 else np.nan
            da = cyc["double_amplitude_strain"].values[:ncyc]
            table["double_amplitude_strain"][b, :da.size] = da
        if all((t, s) in hists for t in claims.TESTS):
            res = claims.evaluate({t: hists[t, s] for t in claims.TESTS}, None)
            for r in res:
                outcome[b, CLAIM_IDS.index(r.claim_id)] = OUTCOME_CODE[r.outcome]
    units = {"time": "s", "q": "Pa", "p": "Pa", "fn_mean": "N", "fn_cov": "1", "cycle": "1"}
    for v, arr in series.items():
        data[f"cyc_{v}"] = (("seed", "record"), arr, {"units": units[v], "long_name": f"UC1-cyclic {v} (thinned)"})
    data["cyc_double_amplitude_strain"] = (("seed", "cycle_number"), table["double_amplitude_strain"],
                                           {"units": "1", "long_name": "double-amplitude axial strain of each cycle"})
    data["cyc_initial_liquefaction_cycle"] = (("seed",), n_liq, {"units": "1", "long_name": "cycle of initial liquefaction (NaN: none)"})
    for v, arr in scal.items():
        data[v] = (("test_all", "seed"), arr, {"units": "1" if v.startswith("void") else "Pa", "long_name": v.replace("_", " ")
                                               + (" (walls; NaN for a periodic cell)" if "interior" in v else "")})
    data["claim_outcome"] = (("seed", "claim"), outcome, {"units": "1", "long_name": "claim outcome per seed",
                             "flag_values": np.array([-1, 0, 1, 2], np.int8),
                             "flag_meanings": "not_evaluated not_reproduced partly reproduced"})
    coords = {"test": list(MONOTONIC), "test_all": list(MONOTONIC) + ["UC1-cyclic"], "seed": seed_coord(seeds),
              "gamma": ("gamma", grid, {"units": "1", "long_name": "shear strain"}), "claim": list(CLAIM_IDS),
              "cycle_number": ("cycle_number", np.arange(1, ncyc + 1), {"units": "1", "long_name": "loading cycle number"})}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(file_provenance(files))
    return ds


def sample_void_ratios(ds: xr.Dataset) -> dict:
    """{sample: (seeds, global e, interior e)} of the monotonic samples of a compact ensemble file
    (:func:`robustness`): the seeds whose case is in the file and their void ratios before shear (1),
    as arrays; the interior is NaN where the file has none (a periodic cell, or an older file).  UC1's
    sample is also UC1-cyclic's: a seed with only the cyclic test counts for it."""
    out = {}
    inner = ds.get("void_ratio_interior_before_shear")

    def values(var, t):
        v = var.sel(test_all=t).values.astype(float)
        return np.where(np.isfinite(v), v, var.sel(test_all="UC1-cyclic").values) if t == "UC1" else v
    for t in MONOTONIC:
        e = values(ds["void_ratio_before_shear"], t)
        done = np.isfinite(e)
        ei = values(inner, t) if inner is not None else np.full(e.shape, np.nan)
        if done.any():
            out[t] = (ds["seed"].values[done].astype(int), e[done], ei[done])
    return out


def seeds_per_test(ds: xr.Dataset) -> dict[str, list[int]]:
    """{test: the seeds whose case is in a compact ensemble file (:func:`robustness`)}, for the three
    monotonic tests and UC1-cyclic; a campaign combined part way has fewer for some tests."""
    e = ds["void_ratio_before_shear"]
    return {str(t): [int(s) for s, v in zip(ds["seed"].values, e.sel(test_all=t).values) if np.isfinite(v)]
            for t in ds["test_all"].values}



def claim_table(ds: xr.Dataset) -> list[list[str]]:
    """Rows (claim, ✔ count, ≈ count, ✘ count, per-seed symbols) of robustness.nc's claim outcomes."""
    rows = []
    for k, cid in enumerate(ds["claim"].values):
        o = ds["claim_outcome"].values[:, k]
        rows.append([str(cid), str(int((o == 2).sum())), str(int((o == 1).sum())), str(int((o == 0).sum())),
                     " ".join(OUTCOME_SYMBOL[int(x)] for x in o)])
    return rows
