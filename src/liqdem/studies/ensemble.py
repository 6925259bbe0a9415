"""Ensembles of runs: the seed spread of the claims, the liquefaction-resistance curve, a size check.

The campaigns in ``book/campaigns/`` (run by ``make beyond``) write one history file per case under
``data/beyond/``.  :func:`build` reads those files and writes three compact CF-style NetCDF files
that the book's "Beyond the paper" chapter plots, so the chapter does not need the full histories:

``robustness.nc``
    the monotonic curves of UC1–UC3 for every seed on one shear-strain grid (``rob_q``, ``rob_p``,
    ``rob_fn_mean``, ``rob_fn_cov``, dims ``(test, seed, gamma)``), the UC1-cyclic series thinned to at
    most :data:`CYCLIC_RECORDS` records (dims ``(seed, record)``) and the outcome of every claim of
    :mod:`liqdem.claims` for every seed (``claim_outcome``, dims ``(seed, claim)``).
``csr.nc``
    cycles to initial liquefaction ``n_liq`` against the cyclic amplitude (dims ``(q_amp, seed)``;
    NaN where the test did not liquefy within ``cycles_run``).
``size.nc``
    UC1, UC2 and UC3 curves for every scale and seed (dims ``(size_test, scale, seed, gamma)``), their
    void ratios (global and interior), response types, wall times and the claims about each test
    (dims ``(size_test, scale, seed)`` / ``(scale, seed, claim)``), and UC1-cyclic's cycle of initial
    liquefaction per scale and seed.

Interpolation onto the grid is linear in the recorded shear strain (monotone in these tests); grid
points past the end of a run are NaN.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from .. import claims
from ..campaign import case_kwargs, is_done, load_spec
from ..ncio import provenance, read_dataset, write_dataset

MONOTONIC = ("UC1", "UC2", "UC3")
SIZE_TESTS = MONOTONIC
SIZE_CLAIMS = tuple(c.claim_id for c in claims.select("monotonic") if len(c.tests) == 1 and c.tests[0] in SIZE_TESTS)
"""The claims about one monotonic test alone (static liquefaction, quasi-steady state, no liquefaction,
force trends), in registry order."""
CYCLIC_RECORDS = 3000
"""Most records of a cyclic series kept in robustness.nc (uniform thinning, last record kept)."""
OUTCOME_CODE = {"reproduced": 2, "partly": 1, "not reproduced": 0}
OUTCOME_SYMBOL = {2: "✔", 1: "≈", 0: "✘", -1: "–"}
"""How the book writes a stored outcome code (−1: not evaluated)."""
CURVE_VARS = {"q": ("Pa", "deviator stress"), "p": ("Pa", "mean effective stress"),
              "fn_mean": ("N", "mean contact normal force"), "fn_cov": ("1", "COV of contact normal forces")}


COUNT_COORDS = {"seed": "seed of the random cloud", "cycle_number": "loading cycle number"}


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


CLAIM_IDS = claims.ids()
"""Claim ids in the order of :func:`liqdem.claims.evaluate` (the registry's)."""


def _curves(hists: dict, tests, seeds, grid, prefix: str, dims: tuple) -> dict:
    data = {}
    for var, (units, long_name) in CURVE_VARS.items():
        arr = np.full((len(tests), len(seeds), grid.size), np.nan)
        for a, t in enumerate(tests):
            for b, s in enumerate(seeds):
                if (t, s) in hists:
                    arr[a, b] = on_grid(hists[t, s], var, grid)
        data[f"{prefix}{var}"] = (dims, arr, {"units": units, "long_name": long_name})
    return data


def _thin(n: int, most: int) -> np.ndarray:
    if n <= most:
        return np.arange(n)
    return np.unique(np.concatenate([np.linspace(0, n - 1, most).round().astype(int), [n - 1]]))


def robustness(spec_path) -> xr.Dataset:
    """Curves, cyclic series and per-seed claim outcomes of the robustness campaign."""
    files = case_files(spec_path)
    seeds = sorted({k[1] for k in files})
    hists = {(k[0], k[1]): read_dataset(f, "history") for k, f in files.items()}
    grid = gamma_grid()
    data = _curves(hists, MONOTONIC, seeds, grid, "rob_", ("test", "seed", "gamma"))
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
            idx = _thin(cyc.sizes["record"], CYCLIC_RECORDS)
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
    coords = {"test": list(MONOTONIC), "test_all": list(MONOTONIC) + ["UC1-cyclic"], "seed": _seed_coord(seeds),
              "gamma": ("gamma", grid, {"units": "1", "long_name": "shear strain"}), "claim": list(CLAIM_IDS),
              "cycle_number": ("cycle_number", np.arange(1, ncyc + 1), {"units": "1", "long_name": "loading cycle number"})}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(_provenance(files))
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
               "seed": _seed_coord(seeds)})
    ds["csr"] = ds["q_amp"] / (2 * ds["p0"].mean("seed"))
    ds["csr"].attrs.update({"units": "1", "long_name": "cyclic stress ratio q_amp / (2 p0)"})
    ds.attrs.update(_provenance(files))
    return ds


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
    ds = xr.Dataset(data, coords={"size_test": list(SIZE_TESTS), "scale": scales, "seed": _seed_coord(seeds),
                                  "gamma": ("gamma", grid, {"units": "1", "long_name": "shear strain"}),
                                  "claim": list(SIZE_CLAIMS)})
    ds.attrs.update(_provenance({**files, **{("UC1-cyclic", *k): f for k, f in cyclic.items()}}))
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


def _seed_coord(seeds) -> tuple:
    """The ``seed`` coordinate, with its CF attributes (a count: units "1")."""
    return ("seed", np.asarray(seeds), {"units": "1", "long_name": "seed of the random cloud"})


CONFIG_ATTRS = ("boundary", "lever_arm", "rolling_radius", "rearrangement", "initial_solid_fraction", "dt_fraction")
"""The settings a compact file records (``config_<name>`` attributes, JSON lists of the values its runs
used, and ``config_mu_prep`` per sample), so the book can tell a file made with another configuration
than today's default (the time-step factor: files built before 2026-12-18 do not record it; they were
made at 0.2)."""


def _provenance(files: dict) -> dict:
    """Which runs a compact file was made from: code versions, compute time, and the configuration
    (boundary, lever arm, μ_prep per sample, cloud, time-step factor) the runs used."""
    commits, walls, used = set(), 0.0, {k: set() for k in CONFIG_ATTRS}
    mu = {}
    for f in files.values():
        with xr.open_dataset(f) as h:
            commits.add(str(h.attrs.get("git_commit", "unknown")))
            walls += float(h.attrs.get("test_wall_s", 0.0)) + float(h.attrs.get("preparation_wall_s", 0.0))
            cfg = json.loads(h.attrs["config"])
            prep = cfg["preparation"]
            used["boundary"].add(prep.get("boundary", "periodic"))
            used["lever_arm"].add(cfg["material"]["rolling"]["lever_arm"])
            used["rolling_radius"].add(cfg["material"]["rolling"].get("radius", "ri_rj"))
            used["rearrangement"].add(prep.get("rearrangement", "steps"))
            used["initial_solid_fraction"].add(prep["initial_solid_fraction"])
            used["dt_fraction"].add(cfg["integration"]["dt_fraction"])
            sample = "UC1" if cfg["test_id"] == "UC1-cyclic" else cfg["test_id"]
            mu.setdefault(sample, set()).add(prep["mu_prep"])
    conf = {f"config_{k}": json.dumps(sorted(v)) for k, v in used.items()}
    conf["config_mu_prep"] = json.dumps({s: sorted(v) for s, v in sorted(mu.items())})
    return {"kind": "ensemble", "Conventions": "CF-1.8", "runs": len(files), "source_commits": ", ".join(sorted(commits)),
            "compute_s": walls, "note": "compact file for the book, built by liqdem.studies.ensemble.build", **conf,
            **provenance()}


CONFIG_BEFORE = {"rolling_radius": ["ri_rj"], "rearrangement": ["steps"]}
"""What a file made before it recorded a setting used: the only value the code then had."""


def default_config() -> tuple[dict, dict]:
    """({setting: [value]}, {sample: [μ_prep]}) of today's default cases (:func:`liqdem.presets.case`)."""
    from .. import presets
    cases = {s: presets.case(s, "quick") for s in MONOTONIC}
    c = cases["UC1"]
    settings = {"boundary": [c.preparation.boundary], "lever_arm": [c.material.rolling.lever_arm],
                "rolling_radius": [c.material.rolling.radius], "rearrangement": [c.preparation.rearrangement],
                "initial_solid_fraction": [c.preparation.initial_solid_fraction]}
    return settings, {s: [cases[s].preparation.mu_prep] for s in MONOTONIC}


def recorded_config(ds: xr.Dataset, key: str) -> list | None:
    """The values of setting ``key`` a compact file's runs used (its ``config_<key>`` attribute), the
    :data:`CONFIG_BEFORE` value for a file made before it recorded that setting, else None."""
    name = f"config_{key}"
    return json.loads(ds.attrs[name]) if name in ds.attrs else CONFIG_BEFORE.get(key)


def default_mismatch(ds: xr.Dataset) -> str | None:
    """Why the runs of a compact file are not today's default configuration (boundary, rolling law,
    rearrangement, cloud and μ_prep of :func:`default_config`), or None if they are.  The time step is
    not compared: the committed files keep theirs on purpose (:data:`liqdem.presets.STUDY_DT_FRACTION`)."""
    if "config_boundary" not in ds.attrs:
        return "it was made before the files recorded their configuration (an earlier default)"
    settings, mu = default_config()
    why = []
    for k, want in settings.items():
        got = recorded_config(ds, k)
        if got is not None and got != want:
            why.append(f"{k} {got} (default {want})")
    got_mu = json.loads(ds.attrs["config_mu_prep"])
    why += [f"μ_prep of {s} {v} (default {mu.get(s)})" for s, v in got_mu.items() if s in mu and v != mu[s]]
    return "; ".join(why) or None


ENSEMBLE_FILES = ("robustness", "csr", "size", "dt_convergence_size", "paper_size_default", "paper_size_default_rate")
DT_SIZE_VARS = ("void_ratio_before_shear", "void_ratio_interior_before_shear", "response", "claim_outcome",
                "n_particles")
"""What dt_convergence_size.nc keeps of the size check's variables: the monotonic tests at ci and quick
scale at the larger time step its spec grids (0.3), whose counterpart at the default step is size.nc."""


def check_only(only) -> None:
    """Refuse names in ``only`` that are not one of :data:`ENSEMBLE_FILES` (ValueError naming them)."""
    unknown = set(only) - set(ENSEMBLE_FILES)
    if unknown:
        raise ValueError(f"only: {', '.join(sorted(unknown))} not one of {', '.join(ENSEMBLE_FILES)}")


def build(campaigns_dir, paper_dir, out_dir, only=ENSEMBLE_FILES) -> dict[str, Path]:
    """Write robustness.nc, csr.nc, size.nc, dt_convergence_size.nc, paper_size_default.nc (the default
    configuration's paper-size ensemble, the layout of robustness.nc) and paper_size_default_rate.nc (its
    UC3 at half the inertial number, the same layout) — those named in ``only`` — into ``out_dir`` from
    the campaign outputs."""
    c = Path(campaigns_dir)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    check_only(only)
    makers = {"robustness": lambda: robustness(c / "robustness.yaml"),
              "csr": lambda: csr_curve(c / "csr.yaml", c / "robustness.yaml"),
              "size": lambda: size_check(c / "size_ci.yaml", c / "robustness.yaml", paper_dir),
              "dt_convergence_size": lambda: size_check(c / "dt_convergence_size.yaml", c / "dt_convergence_size.yaml",
                                                        None)[list(DT_SIZE_VARS)],
              "paper_size_default": lambda: robustness(c / "paper_size_default.yaml"),
              "paper_size_default_rate": lambda: robustness(c / "paper_size_default_rate.yaml")}
    made = {name: makers[name]() for name in ENSEMBLE_FILES if name in only}
    paths = {}
    for name, ds in made.items():
        for coord, long_name in COUNT_COORDS.items():  # every numeric variable has units (kind ensemble)
            if coord in ds.coords:
                ds[coord].attrs = {"units": "1", "long_name": long_name, **ds[coord].attrs}
        paths[name] = out_dir / f"{name}.nc"
        write_dataset(ds, paths[name], "ensemble")
    return paths


def claim_table(ds: xr.Dataset) -> list[list[str]]:
    """Rows (claim, ✔ count, ≈ count, ✘ count, per-seed symbols) of robustness.nc's claim outcomes."""
    rows = []
    for k, cid in enumerate(ds["claim"].values):
        o = ds["claim_outcome"].values[:, k]
        rows.append([str(cid), str(int((o == 2).sum())), str(int((o == 1).sum())), str(int((o == 0).sum())),
                     " ".join(OUTCOME_SYMBOL[int(x)] for x in o)])
    return rows


def main(argv=None) -> int:  # pragma: no cover - used by `make beyond`
    import argparse
    ap = argparse.ArgumentParser(prog="python -m liqdem.studies.ensemble",
                                 description="Build the compact ensemble files of the book's 'Beyond the paper' chapter.")
    ap.add_argument("--campaigns", default="book/campaigns", help="folder of the campaign specs (default: book/campaigns)")
    ap.add_argument("--paper", default="data/paper", help="paper-scale data folder for the size check (default: data/paper)")
    ap.add_argument("--out", default="book/data/beyond", help="output folder (default: book/data/beyond)")
    ap.add_argument("--only", default=",".join(ENSEMBLE_FILES),
                    help=f"comma-separated files to build, of {', '.join(ENSEMBLE_FILES)} (default: all)")
    a = ap.parse_args(argv)
    only = tuple(x.strip() for x in a.only.split(",") if x.strip())
    try:
        check_only(only)
    except ValueError as exc:
        ap.error(f"--{exc}")
    for name, p in build(a.campaigns, a.paper, a.out, only).items():
        print(f"{name}: {p} ({p.stat().st_size / 1e3:.0f} kB)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
