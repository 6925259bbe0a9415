"""``csr.nc``: cycles to initial liquefaction against the cyclic amplitude."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..ncio import read_dataset
from .ensemble_cases import case_files, seed_coord
from .ensemble_config import file_provenance


def csr_curve(csr_spec, robustness_spec) -> xr.Dataset:
    """Cycles to initial liquefaction against the cyclic amplitude (both campaigns' UC1-cyclic cases)."""
    files = case_files(csr_spec)
    for (t, s, sc, qa), f in case_files(robustness_spec).items():
        if t == "UC1-cyclic":
            with xr.open_dataset(f) as h:
                qa = float(h.attrs["q_amplitude"]) / 1e3
            files[(t, s, sc, qa)] = f
    qs = sorted({float(k[3]) for k in files})
    seeds = sorted({k[1] for k in files})
    n_liq, cycles, e0, p0, ru = (np.full((len(qs), len(seeds)), np.nan) for _ in range(5))
    for (t, s, sc, qa), f in files.items():
        h = read_dataset(f, "history")
        a, b = qs.index(float(qa)), seeds.index(s)
        nl = int(h.attrs.get("initial_liquefaction_cycle", -1))
        n_liq[a, b] = nl if nl > 0 else np.nan
        cycles[a, b] = int(h["cycle_number"].values.max()) if h.sizes.get("cycle_index", 0) else 0
        e0[a, b] = float(h.attrs["void_ratio_before_shear"])
        p0[a, b] = float(h.attrs["p0"])
        last = h["cycle"].values == h["cycle"].values.max()
        ru[a, b] = 1.0 - float(h["p"].values[last].min()) / p0[a, b]
    ds = xr.Dataset({
        "n_liq": (("q_amp", "seed"), n_liq, {"units": "1", "long_name": "cycles to initial liquefaction (NaN: not within cycles_run)"}),
        "cycles_run": (("q_amp", "seed"), cycles, {"units": "1", "long_name": "cycles run"}),
        "void_ratio_before_shear": (("q_amp", "seed"), e0, {"units": "1", "long_name": "void ratio before shear"}),
        "p0": (("q_amp", "seed"), p0, {"units": "Pa", "long_name": "mean effective stress before cyclic loading"}),
        "ru_last_cycle": (("q_amp", "seed"), ru, {"units": "1", "long_name": "largest pore-pressure ratio 1 - p'/p0 "
                                                  "in the last cycle run"}),
    }, coords={"q_amp": ("q_amp", np.array(qs) * 1e3, {"units": "Pa", "long_name": "deviator amplitude"}),
               "seed": seed_coord(seeds)})
    ds["csr"] = ds["q_amp"] / (2 * ds["p0"].mean("seed"))
    ds["csr"].attrs.update({"units": "1", "long_name": "cyclic stress ratio q_amp / (2 p0)"})
    ds.attrs.update(file_provenance(files))
    return ds
