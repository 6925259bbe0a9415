"""``size.nc``: UC1, UC2 and UC3 at ci, quick and paper scale, with UC1-cyclic beside them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .. import claims
from ..ncio import read_dataset
from .ensemble_cases import CURVE_VARS, MONOTONIC, OUTCOME_CODE, case_files, gamma_grid, on_grid, seed_coord
from .ensemble_config import file_provenance

SIZE_TESTS = MONOTONIC
SIZE_CLAIMS = tuple(c.claim_id for c in claims.select("monotonic") if len(c.tests) == 1 and c.tests[0] in SIZE_TESTS)
"""The claims about one monotonic test alone (static liquefaction, quasi-steady state, no liquefaction,
force trends), in registry order."""


def size_check(size_ci_spec, robustness_spec, paper_dir) -> xr.Dataset:
    """UC1, UC2 and UC3 at ci, quick and paper scale: curves, void ratios (global and, with walls,
    interior), response types and the claims about each test (``paper_dir`` None: no paper scale)."""
    from ..claims.responses import response_attrs, response_code
    files = {}
    for spec in (size_ci_spec, robustness_spec):
        for (t, s, sc, _), f in case_files(spec).items():
            if t in SIZE_TESTS:
                files[(t, s, sc)] = f
    for t in SIZE_TESTS if paper_dir is not None else ():
        f = Path(paper_dir) / f"{t}.nc"
        if f.is_file():
            with xr.open_dataset(f) as h:
                files[(t, int(h.attrs["seed"]), "paper")] = f
    scales = [s for s in ("ci", "quick", "paper") if any(k[2] == s for k in files)]
    seeds = sorted({k[1] for k in files})
    grid = gamma_grid()
    data = {}
    for var, (units, long_name) in CURVE_VARS.items():
        arr = np.full((len(SIZE_TESTS), len(scales), len(seeds), grid.size), np.nan)
        data[f"size_{var}"] = (("size_test", "scale", "seed", "gamma"), arr, {"units": units, "long_name": long_name})
    e0 = np.full((len(SIZE_TESTS), len(scales), len(seeds)), np.nan)
    e_in = np.full_like(e0, np.nan)
    wall = np.full_like(e0, np.nan)
    prep_wall = np.full_like(e0, np.nan)
    response = np.full(e0.shape, -1, dtype=np.int8)
    npart = np.full(len(scales), np.nan)
    outcome = np.full((len(scales), len(seeds), len(SIZE_CLAIMS)), -1, dtype=np.int8)
    for (t, s, sc), f in files.items():
        h = read_dataset(f, "history")
        a, b, c = SIZE_TESTS.index(t), scales.index(sc), seeds.index(s)
        for var in CURVE_VARS:
            data[f"size_{var}"][1][a, b, c] = on_grid(h, var, grid)
        e0[a, b, c] = float(h.attrs["void_ratio_before_shear"])
        if "void_ratio_interior" in h:
            e_in[a, b, c] = float(h["void_ratio_interior"].values[0])
        wall[a, b, c] = float(h.attrs.get("test_wall_s", np.nan))
        prep_wall[a, b, c] = float(h.attrs.get("preparation_wall_s", np.nan))
        response[a, b, c] = response_code(h)
        npart[b] = int(h.attrs["n_particles"])
        for k, cid in enumerate(SIZE_CLAIMS):
            if claims.get(cid).tests == (t,):
                outcome[b, c, k] = OUTCOME_CODE[claims.get(cid).decide({t: h}).outcome]
    data["void_ratio_before_shear"] = (("size_test", "scale", "seed"), e0, {"units": "1", "long_name": "void ratio before shear"})
    data["void_ratio_interior_before_shear"] = (("size_test", "scale", "seed"), e_in, {
        "units": "1", "long_name": "void ratio of the interior region before shear (walls; NaN for a periodic cell)"})
    data["response"] = (("size_test", "scale", "seed"), response, response_attrs())
    data["test_wall_s"] = (("size_test", "scale", "seed"), wall, {
        "units": "s", "long_name": "wall time of the test (its preparation not included)"})
    data["preparation_wall_s"] = (("size_test", "scale", "seed"), prep_wall, {
        "units": "s", "long_name": "wall time of the preparation of the test's sample"})
    cyclic, cyclic_data = _size_cyclic(robustness_spec, paper_dir, scales, seeds)
    data.update(cyclic_data)
    data["n_particles"] = (("scale",), npart, {"units": "1", "long_name": "number of particles"})
    data["claim_outcome"] = (("scale", "seed", "claim"), outcome, {"units": "1", "long_name": "claim outcome",
                             "flag_values": np.array([-1, 0, 1, 2], np.int8),
                             "flag_meanings": "not_evaluated not_reproduced partly reproduced"})
    ds = xr.Dataset(data, coords={"size_test": list(SIZE_TESTS), "scale": scales, "seed": seed_coord(seeds),
                                  "gamma": ("gamma", grid, {"units": "1", "long_name": "shear strain"}),
                                  "claim": list(SIZE_CLAIMS)})
    ds.attrs.update(file_provenance({**files, **{("UC1-cyclic", *k): f for k, f in cyclic.items()}}))
    return ds


def _size_cyclic(robustness_spec, paper_dir, scales, seeds) -> tuple[dict, dict]:
    """UC1-cyclic beside the size check: ({(seed, scale): file}, data variables on (scale, seed)) from
    the robustness campaign (quick) and ``paper_dir``, for the scales and seeds of the monotonic runs."""
    files = {(s, sc): f for (t, s, sc, _), f in case_files(robustness_spec).items() if t == "UC1-cyclic"}
    f = None if paper_dir is None else Path(paper_dir) / "UC1-cyclic.nc"
    if f is not None and f.is_file():
        with xr.open_dataset(f) as h:
            files[(int(h.attrs["seed"]), "paper")] = f
    files = {k: f for k, f in files.items() if k[1] in scales and k[0] in seeds}
    n_l, n_cyc, wall = (np.full((len(scales), len(seeds)), np.nan) for _ in range(3))
    for (s, sc), f in files.items():
        h = read_dataset(f, "history")
        b, c = scales.index(sc), seeds.index(s)
        nl = int(h.attrs.get("initial_liquefaction_cycle", -1))
        n_l[b, c] = nl if nl > 0 else np.nan
        n_cyc[b, c] = int(h["cycle_number"].values.max()) if h.sizes.get("cycle_index", 0) else 0
        wall[b, c] = float(h.attrs.get("test_wall_s", np.nan))
    dims = ("scale", "seed")
    return files, {
        "cyclic_initial_liquefaction_cycle": (dims, n_l, {
            "units": "1", "long_name": "cycle of initial liquefaction of UC1-cyclic (NaN: none, or not run)"}),
        "cyclic_cycles_run": (dims, n_cyc, {"units": "1", "long_name": "cycles UC1-cyclic ran (NaN: not run)"}),
        "cyclic_test_wall_s": (dims, wall, {"units": "s", "long_name": "wall time of UC1-cyclic"})}
