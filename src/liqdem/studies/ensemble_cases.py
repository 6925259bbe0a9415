"""What the compact ensemble files are built from: the campaigns' finished case files, read onto one
shear-strain grid, and the codes the files store.

Interpolation onto the grid is linear in the recorded shear strain (monotone in these tests); grid
points past the end of a run are NaN.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .. import claims
from ..campaign import case_kwargs, is_done, load_spec

MONOTONIC = ("UC1", "UC2", "UC3")
OUTCOME_CODE = {"reproduced": 2, "partly": 1, "not reproduced": 0}
OUTCOME_SYMBOL = {2: "✔", 1: "≈", 0: "✘", -1: "–"}
"""How the book writes a stored outcome code (−1: not evaluated)."""
CURVE_VARS = {"q": ("Pa", "deviator stress"), "p": ("Pa", "mean effective stress"),
              "fn_mean": ("N", "mean contact normal force"), "fn_cov": ("1", "COV of contact normal forces")}
CLAIM_IDS = claims.ids()
"""Claim ids in the order of :func:`liqdem.claims.evaluate` (the registry's)."""


def gamma_grid() -> np.ndarray:
    """Shear-strain grid (1): steps of 0.02 % up to 5 %, then 0.1 % up to 30 %."""
    return np.unique(np.concatenate([np.arange(0, 0.05, 2e-4), np.arange(0.05, 0.30 + 1e-9, 1e-3)]))


def on_grid(ds: xr.Dataset, var: str, grid: np.ndarray) -> np.ndarray:
    """``ds[var]`` interpolated at shear strains ``grid``; NaN beyond the recorded range."""
    g = ds["shear_strain"].values
    y = ds[var].values
    keep = np.concatenate([[True], np.diff(g) > 0])  # interp needs increasing abscissae
    return np.interp(grid, g[keep], y[keep], left=np.nan, right=np.nan)


def case_files(spec_path) -> dict[tuple, Path]:
    """{(test, seed, scale, q_amp_kpa): history file} of every finished case of a campaign spec.

    A case counts when its file is schema-valid and was made with the spec's present configuration
    (:func:`liqdem.campaign.is_done`), so results left over from an earlier version of the spec are ignored.
    """
    spec = load_spec(spec_path)
    out = {}
    for pt in spec.cases():
        d = Path(spec.out) / "cases" / spec.key(pt)
        if is_done(d, case_kwargs(pt, spec.overrides)):
            out[(pt["test"], pt["seed"], pt["scale"], pt["q_amp_kpa"])] = d / f"{pt['test']}.nc"
    return out



def curves(hists: dict, tests, seeds, grid, prefix: str, dims: tuple) -> dict:
    data = {}
    for var, (units, long_name) in CURVE_VARS.items():
        arr = np.full((len(tests), len(seeds), grid.size), np.nan)
        for a, t in enumerate(tests):
            for b, s in enumerate(seeds):
                if (t, s) in hists:
                    arr[a, b] = on_grid(hists[t, s], var, grid)
        data[f"{prefix}{var}"] = (dims, arr, {"units": units, "long_name": long_name})
    return data


def thin(n: int, most: int) -> np.ndarray:
    if n <= most:
        return np.arange(n)
    return np.unique(np.concatenate([np.linspace(0, n - 1, most).round().astype(int), [n - 1]]))


def seed_coord(seeds) -> tuple:
    """The ``seed`` coordinate, with its CF attributes (a count: units "1")."""
    return ("seed", np.asarray(seeds), {"units": "1", "long_name": "seed of the random cloud"})


