"""Campaigns: a grid of cases run as independent tasks on ``dask.distributed``.

A SPEC file (YAML or TOML) names the grid::

    name: uc1_seeds            # the combined file is OUT/<name>.nc
    out: runs/uc1_seeds        # relative paths are relative to the SPEC file's directory
    grid:                      # any of: test, seed, scale, q_amp_kpa, mu_prep, boundary, lever_arm,
                               # dt_fraction (lists)
      test: [UC1]
      seed: [1, 2, 3]
      scale: [ci]
      mu_prep: [0.12, 0.14]
    overrides:                 # optional, fixed for every case:
      axial_strain_max: 0.05   # max_cycles, axial_strain_max, n_particles, p0_kpa, lever_arm, boundary,
                               # mu_prep_source, initial_solid_fraction, wall_friction,
                               # cyclic_inertial_number (UC1-cyclic only: its cap on I)

Unlisted grid names take one value: test UC1, seed 1, scale quick, and the preset's q amplitude
and mu_prep (those two are then not dimensions).  ``max_cycles`` applies to UC1-cyclic only and
``axial_strain_max`` to the monotonic tests only; ``q_amp_kpa`` may only be gridded when every
gridded test is UC1-cyclic.

Samples are prepared once per distinct preparation (seed, scale, sample, mu_prep, ...) as tasks of
their own, in ``OUT/samples/`` or in the folder named by an optional top-level ``samples:`` field
(relative to the SPEC file; two campaigns that name the same folder share their samples).  Each case
then runs ``api.run_case`` on its sample in its own directory ``OUT/cases/<key>/`` (``<test>.nc``).
A case whose ``<test>.nc`` validates against the schema (and was made with the same configuration) is
skipped, and a case killed part way continues from its checkpoint, so a campaign is resumable.  A failing case (or a failing preparation, which fails the cases
that need it) is reported with its error; the others go on; failures are listed in
``OUT/failures.json``.

The combined result ``OUT/<name>.nc`` (schema kind ``campaign``) is a CF-style xarray Dataset with
the gridded names as dimensions (and coordinates), one scalar summary per case as variables
(``q_peak``, ``p_final``, ``void_ratio_before_shear``, ``initial_liquefaction_cycle``, ...; NaN where
a case failed or is missing) and ``status`` (0 done, 1 failed, 2 missing).  Every numeric variable
has a ``units`` attribute.  It is written atomically (temporary file + ``os.replace``).

``--scheduler ADDRESS`` is probed (:func:`liqdem.preflight.check_scheduler`) before anything
runs, so an unreachable scheduler is one line, not a half-minute wait and a traceback.
"""

from __future__ import annotations

import json
import logging
import math
import os
import re
import time
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path

from .params import ParameterError

GRID_NAMES = ("test", "seed", "scale", "q_amp_kpa", "mu_prep", "boundary", "lever_arm", "dt_fraction")
GRID_DEFAULTS = {"test": "UC1", "seed": 1, "scale": "quick", "q_amp_kpa": None, "mu_prep": None,
                 "boundary": None, "lever_arm": None, "dt_fraction": None}
OVERRIDES = ("max_cycles", "axial_strain_max", "n_particles", "p0_kpa", "lever_arm", "boundary",
             "mu_prep_source", "initial_solid_fraction", "wall_friction", "cyclic_inertial_number")
SUMMARY_VARS = {  # name: (units, long_name)
    "void_ratio_before_shear": ("1", "void ratio before shear (e0)"),
    "void_ratio_interior_before_shear": ("1", "void ratio of the interior region before shear (walls only)"),
    "q_peak": ("Pa", "peak deviator stress"),
    "q_min_after_peak": ("Pa", "minimum deviator stress after the peak"),
    "q_final": ("Pa", "final deviator stress"),
    "p_final": ("Pa", "final mean effective stress"),
    "axial_strain_final": ("1", "final axial strain"),
    "records": ("1", "number of recorded steps"),
    "n_particles": ("1", "number of particles"),
    "initial_liquefaction_cycle": ("1", "cycle of initial liquefaction (-1: none or monotonic)"),
    "cycles": ("1", "number of load cycles"),
}
RESPONSES = ("dilates", "qss_then_dilation", "softens", "flows")
"""Response types of a monotonic test (:func:`liqdem.calibration.classify`), in the order of the
``response`` variable's flag values: dilative; quasi-steady state then dilation; softening without
flow; flow to p' ≈ 0 (static liquefaction)."""

COORD_ATTRS = {"test": ("", "test id"), "seed": ("1", "seed of the random cloud"),
               "scale": ("", "sample scale"), "q_amp_kpa": ("kPa", "cyclic deviator amplitude (CSR x 2 p0)"),
               "mu_prep": ("1", "friction during the compression to 20 kPa"),
               "boundary": ("", "specimen boundary (periodic or walls)"),
               "lever_arm": ("", "reading of the rolling lever arm"),
               "dt_fraction": ("1", "time step as a fraction of the stable step of the stiffest mode")}


def response_code(history) -> int:
    """Index into :data:`RESPONSES` of a monotonic history's response (−1 for another protocol)."""
    from .calibration import classify
    if history.attrs.get("protocol") != "monotonic":
        return -1
    return RESPONSES.index(classify(history["q"].values, history["p"].values,
                                    history["axial_strain"].values)["classification"])


def response_attrs() -> dict:
    """CF attributes of a ``response`` variable: int8 codes into :data:`RESPONSES`, −1 where there is none."""
    import numpy as np
    return {"units": "1", "long_name": "type of the undrained monotonic response (liqdem.calibration.classify)",
            "flag_values": np.arange(len(RESPONSES), dtype=np.int8), "flag_meanings": " ".join(RESPONSES),
            "_FillValue": np.int8(-1)}


@dataclass
class Spec:
    name: str
    out: Path
    grid: dict = field(default_factory=dict)  # gridded names -> tuple of values, GRID_NAMES order
    overrides: dict = field(default_factory=dict)
    samples: Path | None = None  # shared sample folder; None = out/samples

    @property
    def samples_dir(self) -> Path:
        return self.samples if self.samples is not None else self.out / "samples"

    def cases(self) -> list[dict]:
        """Every grid point as a dict of all grid names (defaults filled in)."""
        names = list(self.grid)
        out = []
        for values in product(*(self.grid[n] for n in names)):
            pt = dict(GRID_DEFAULTS)
            pt.update(zip(names, values))
            out.append(pt)
        return out

    def key(self, pt: dict) -> str:
        """Filesystem-safe directory name of a grid point (from its gridded values)."""
        parts = [f"{n}={pt[n]}" for n in (self.grid or {"test": 0})]
        return re.sub(r"[^A-Za-z0-9._=+-]", "_", "__".join(parts))


def _err(field_, msg):
    raise ParameterError(f"campaign spec: {field_}: {msg}")


def _check_choice(where, name, v):
    from .kernels.contact_law import LEVER_ARMS
    from .presets import MU_PREP_SOURCES
    from .protocols.preparation import BOUNDARIES
    allowed = {"lever_arm": LEVER_ARMS, "boundary": BOUNDARIES, "mu_prep_source": MU_PREP_SOURCES}[name]
    if v not in allowed:
        _err(where, f"{v!r} is not one of {', '.join(allowed)}")


def _check_value(name, v):
    from .presets import SCALES, TESTS
    if name == "test":
        if v not in TESTS:
            _err("grid.test", f"{v!r} is not one of {', '.join(TESTS)}")
    elif name == "scale":
        if v not in SCALES:
            _err("grid.scale", f"{v!r} is not one of {', '.join(SCALES)}")
    elif name == "seed":
        if isinstance(v, bool) or not isinstance(v, int):
            _err("grid.seed", f"{v!r} is not an integer")
    elif name in ("boundary", "lever_arm"):
        _check_choice(f"grid.{name}", name, v)
        return v
    elif isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        _err(f"grid.{name}", f"{v!r} is not a finite number")
    if name == "dt_fraction" and not 0 < v <= 1:
        _err("grid.dt_fraction", f"{v!r} must be in (0, 1]")
    return float(v) if name in ("q_amp_kpa", "mu_prep", "dt_fraction") else v


def parse_spec(d: dict, base: Path | str = ".") -> Spec:
    """Validate a spec mapping; relative ``out`` is taken relative to ``base``."""
    if not isinstance(d, dict):
        _err("(top level)", "must be a mapping with name, out and grid")
    unknown = set(d) - {"name", "out", "grid", "overrides", "samples"}
    if unknown:
        _err(", ".join(sorted(unknown)), "unknown field(s); allowed: name, out, grid, overrides, samples")
    name = d.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9._-]+", name):
        _err("name", f"{name!r} must be a non-empty string of letters, digits, '.', '_' or '-'")
    if not isinstance(d.get("out"), str) or not d["out"]:
        _err("out", "must be a directory path (string)")
    out = Path(d["out"])
    out = out if out.is_absolute() else Path(base) / out
    samples = d.get("samples")
    if samples is not None:
        if not isinstance(samples, str) or not samples:
            _err("samples", "must be a directory path (string)")
        samples = Path(samples) if Path(samples).is_absolute() else Path(base) / samples
    grid_in = d.get("grid")
    if not isinstance(grid_in, dict) or not grid_in:
        _err("grid", f"must be a non-empty mapping of any of {', '.join(GRID_NAMES)} to lists")
    bad = set(grid_in) - set(GRID_NAMES)
    if bad:
        _err(f"grid.{sorted(bad)[0]}", f"unknown grid name; allowed: {', '.join(GRID_NAMES)}")
    grid = {}
    for n in (n for n in GRID_NAMES if n in grid_in):
        vals = grid_in[n] if isinstance(grid_in[n], list) else [grid_in[n]]
        _ = vals or _err(f"grid.{n}", "is an empty list")
        vals = tuple(_check_value(n, v) for v in vals)
        _ = len(set(vals)) == len(vals) or _err(f"grid.{n}", f"has repeated values {list(vals)}")
        grid[n] = vals
    if "q_amp_kpa" in grid and any(t != "UC1-cyclic" for t in grid.get("test", (GRID_DEFAULTS["test"],))):
        _err("grid.q_amp_kpa", "applies to UC1-cyclic only; set grid.test to [UC1-cyclic]")
    ov = d.get("overrides") or {}
    _ = isinstance(ov, dict) or _err("overrides", "must be a mapping")
    for k, v in ov.items():
        if k not in OVERRIDES:
            _err(f"overrides.{k}", f"unknown; allowed: {', '.join(OVERRIDES)}")
        if k in grid:
            _err(f"overrides.{k}", "is also in the grid; give it in one place")
        if k in ("lever_arm", "boundary", "mu_prep_source"):
            _check_choice(f"overrides.{k}", k, v)
        elif k == "wall_friction":
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v < math.inf:
                _err("overrides.wall_friction", f"{v!r} must be a finite number >= 0")
        elif k == "initial_solid_fraction":
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= 0.62:
                _err("overrides.initial_solid_fraction", f"{v!r} must be in (0, 0.62]")
        elif k == "cyclic_inertial_number":
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= 0.1:
                _err("overrides.cyclic_inertial_number", f"{v!r} must be in (0, 0.1]")
        elif k in ("max_cycles", "n_particles"):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                _err(f"overrides.{k}", f"{v!r} must be an integer >= 1")
        elif isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v < math.inf:
            _err(f"overrides.{k}", f"{v!r} must be a finite number > 0")
    return Spec(name=name, out=out, grid=grid, overrides=dict(ov), samples=samples)


def load_spec(path) -> Spec:
    """Read a YAML (``.yaml``/``.yml``) or TOML (``.toml``) spec file."""
    path = Path(path)
    text = path.read_text()
    try:
        if path.suffix == ".toml":
            import tomllib
            d = tomllib.loads(text)
        else:
            import yaml
            d = yaml.safe_load(text)
    except Exception as exc:  # noqa: BLE001 - a syntax error in the user's file
        raise ParameterError(f"campaign spec {path}: cannot be parsed: {exc}") from None
    return parse_spec(d, base=path.parent)


def case_kwargs(pt: dict, overrides: dict) -> dict:
    """Arguments of :func:`liqdem.presets.case` for one grid point (SI units)."""
    cyclic = pt["test"] == "UC1-cyclic"
    kw = {"test_id": pt["test"], "scale": pt["scale"], "seed": pt["seed"]}
    if pt["mu_prep"] is not None:
        kw["mu_prep"] = pt["mu_prep"]
    if pt["q_amp_kpa"] is not None:
        kw["q_amp"] = pt["q_amp_kpa"] * 1e3
    for k in ("boundary", "lever_arm", "dt_fraction"):
        if pt.get(k) is not None:
            kw[k] = pt[k]
    for k, v in overrides.items():
        if k == "p0_kpa":
            kw["p0"] = v * 1e3
        elif (k in ("max_cycles", "cyclic_inertial_number") and not cyclic) or (k == "axial_strain_max" and cyclic):
            continue
        else:
            kw[k] = v
    return kw


def is_done(case_dir: Path, kw: dict) -> bool:
    """True if ``case_dir/<test>.nc`` validates and was made with this configuration."""
    from .presets import case
    from .schema import open_checked
    f = Path(case_dir) / f"{kw['test_id']}.nc"
    if not f.is_file():
        return False
    ds, problems = open_checked(f, "history")
    if ds is None or problems:
        return False
    try:
        return ds.attrs.get("config") == json.dumps(case(**kw).to_dict(), sort_keys=True)
    except ParameterError:
        return False


def prepare_one(kw: dict, sample_file: str):
    """Worker task: prepare (or reuse) one sample; returns None or the error message."""
    try:
        import numba
        from . import api, presets
        numba.set_num_threads(1)
        api.THREADS = 1
        api.prepare_case(presets.case(**kw), sample_file)
        return None
    except Exception as exc:  # noqa: BLE001 - reported with every case that needs the sample
        return f"preparation of {Path(sample_file).name} failed: {type(exc).__name__}: {exc}"


def run_one(key: str, kw: dict, case_dir: str, sample_file: str | None = None, sample_error: str | None = None):
    """Worker task: run one case; returns (key, "done", seconds) or (key, "failed", message).

    ``sample_error`` is the result of the :func:`prepare_one` task this case waits for.
    """
    if sample_error:
        return key, "failed", sample_error
    t0 = time.perf_counter()
    try:
        import numba
        from . import api, presets
        numba.set_num_threads(1)
        api.THREADS = 1
        # a case killed part way (worker lost, campaign interrupted) continues from its checkpoint; one
        # left by another configuration of the spec is discarded
        api.run_case(presets.case(**kw), case_dir, sample_file=sample_file, resume=True, restart_on_mismatch=True)
        return key, "done", time.perf_counter() - t0
    except Exception as exc:  # noqa: BLE001 - reported, the campaign goes on
        return key, "failed", f"{type(exc).__name__}: {exc}"


def _client(scheduler, workers):
    from dask.distributed import Client, LocalCluster
    from .preflight import SCHEDULER_TIMEOUT_S
    if scheduler:  # probed by run_campaign already; the timeout covers a scheduler that accepts but hangs
        try:
            return Client(scheduler, timeout=SCHEDULER_TIMEOUT_S), None
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"cannot reach the dask scheduler at {scheduler} ({' '.join(str(exc).split())})") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.WARNING)
    return Client(cluster), cluster


def run_campaign(spec: Spec | str | os.PathLike, *, scheduler: str | None = None, workers: int = 2,
                 quiet: bool = False, combine_only: bool = False) -> dict:
    """Run (or resume) a campaign and write the combined Dataset.

    ``combine_only``: run nothing, only combine the cases finished so far (the others get status
    "missing"), e.g. to use part of a long campaign while the rest waits for another session.
    Returns ``{"total", "run", "skipped", "failed", "missing", "failures": [{key, error, ...}], "dataset": path}``.
    """
    from .preflight import check_output_dir, check_scheduler
    spec = spec if isinstance(spec, Spec) else load_spec(spec)
    if workers < 1:
        raise ParameterError(f"workers = {workers} must be >= 1")
    check_output_dir(spec.out, "campaign spec: out")
    check_output_dir(spec.samples_dir, "campaign spec: samples")
    if scheduler:
        check_scheduler(scheduler)
    out = Path(spec.out)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    points = {spec.key(pt): pt for pt in spec.cases()}
    todo, skipped = {}, 0
    for key, pt in points.items():
        kw = case_kwargs(pt, spec.overrides)
        if is_done(out / "cases" / key, kw):
            skipped += 1
        else:
            todo[key] = kw
    failures, ran = [], 0
    if combine_only:
        ds_path = out / f"{spec.name}.nc"
        combine(spec, missing=set(todo)).pipe(_write_nc, ds_path)
        return {"total": len(points), "run": 0, "skipped": skipped, "failed": 0, "missing": len(todo),
                "failures": [], "dataset": ds_path}
    # one preparation task per distinct sample; a case that cannot even be configured fails here
    from .api import check_case, shared_sample_path
    from .presets import case
    sample_of_key, bad = {}, {}
    for key, kw in todo.items():
        try:
            sample_of_key[key] = str(shared_sample_path(check_case(case(**kw)), spec.samples_dir))
        except ParameterError as exc:
            bad[key] = f"ParameterError: {exc}"
    for key, msg in bad.items():
        del todo[key]
        failures.append({"key": key, "error": msg, **points[key]})
    bar = None
    if not quiet:
        import sys
        from tqdm import tqdm
        bar = tqdm(total=len(points), initial=skipped + len(failures), desc=f"campaign {spec.name}",
                   unit="case", dynamic_ncols=True, file=sys.stderr)
    if todo:
        client, cluster = _client(scheduler, workers)
        try:
            from dask.distributed import as_completed
            slots = max(1, sum(client.nthreads().values()))
            Path(spec.samples_dir).mkdir(parents=True, exist_ok=True)
            preps = {}
            for k, kw in todo.items():
                sf = sample_of_key[k]
                if sf not in preps:
                    preps[sf] = client.submit(prepare_one, kw, sf, key=f"liqdem-sample-{Path(sf).name}", pure=False)
            futs = [client.submit(run_one, k, kw, str(out / "cases" / k), sample_of_key[k], preps[sample_of_key[k]],
                                  key=f"liqdem-case-{k}", pure=False)
                    for k, kw in todo.items()]
            left = len(futs)

            def post():
                if bar is not None:
                    bar.set_postfix(done=skipped + ran, running=min(left, slots), failed=len(failures))
            post()
            for fut in as_completed(futs):
                left -= 1
                try:
                    key, status, info = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. a worker died
                    key, status, info = fut.key.removeprefix("liqdem-case-"), "failed", f"{type(exc).__name__}: {exc}"
                if status == "done":
                    ran += 1
                else:
                    failures.append({"key": key, "error": info, **points[key]})
                if bar is not None:
                    bar.update(1)
                    post()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    if bar is not None:
        bar.close()
    failures.sort(key=lambda f: f["key"])
    _write_json(out / "failures.json", failures)
    ds_path = out / f"{spec.name}.nc"
    combine(spec, failed={f["key"] for f in failures}).pipe(_write_nc, ds_path)
    return {"total": len(points), "run": ran, "skipped": skipped, "failed": len(failures), "missing": 0,
            "failures": failures, "dataset": ds_path}


def combine(spec: Spec, failed=frozenset(), missing=frozenset()):
    """The combined Dataset of a campaign from its case files (NaN where missing or failed); the keys in
    ``missing`` count as missing whatever their folder holds (e.g. a file of another configuration)."""
    import numpy as np, xarray as xr  # noqa: E401
    from .api import summary
    from .schema import open_checked
    dims = list(spec.grid) or ["test"]
    coords = {n: list(spec.grid.get(n, (GRID_DEFAULTS[n],))) for n in dims}
    shape = tuple(len(coords[n]) for n in dims)
    data = {v: np.full(shape, np.nan) for v in SUMMARY_VARS}
    status = np.full(shape, 2, dtype=np.int8)
    end = np.full(shape, "", dtype=object)
    response = np.full(shape, -1, dtype=np.int8)
    for pt in spec.cases():
        key = spec.key(pt)
        idx = tuple(coords[n].index(pt[n]) for n in dims)
        f = Path(spec.out) / "cases" / key / f"{pt['test']}.nc"
        ds, problems = open_checked(f, "history") if f.is_file() else (None, ["missing"])
        if key in failed or key in missing or ds is None or problems:
            status[idx] = 1 if key in failed else 2
            continue
        s = summary(ds)
        s.setdefault("initial_liquefaction_cycle", int(ds.attrs.get("initial_liquefaction_cycle", -1)))
        for v in SUMMARY_VARS:
            if s.get(v) is not None:
                data[v][idx] = float(s[v])
        end[idx] = str(s.get("end_reason", ""))
        response[idx] = response_code(ds)
        status[idx] = 0
    out = xr.Dataset(coords={n: (n, np.array(coords[n], dtype=object if n in ("test", "scale") else None))
                             for n in dims})
    for n in dims:
        out[n].attrs.update({"long_name": COORD_ATTRS[n][1], **({"units": COORD_ATTRS[n][0]} if COORD_ATTRS[n][0] else {})})
    for v, (u, ln) in SUMMARY_VARS.items():
        out[v] = (dims, data[v], {"units": u, "long_name": ln})
    out["status"] = (dims, status, {"units": "1", "long_name": "case status", "flag_values": np.array([0, 1, 2], np.int8),
                                     "flag_meanings": "done failed missing"})
    out["end_reason"] = (dims, end, {"long_name": "why the test ended"})
    out["response"] = (dims, response, response_attrs())
    from .ncio import provenance
    out.attrs.update({"kind": "campaign", "title": f"liqdem campaign {spec.name}", "Conventions": "CF-1.8",
                      "campaign_spec": json.dumps({"name": spec.name, "grid": {k: list(v) for k, v in spec.grid.items()},
                                                   "overrides": spec.overrides}),
                      "note": "combined campaign file (schema kind campaign)", **provenance()})
    return out


def _write_nc(ds, path: Path):
    from .ncio import write_dataset
    return write_dataset(ds, path, "campaign")


def _write_json(path: Path, obj):
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(obj, indent=2, default=str))
    os.replace(tmp, path)
