"""High-level entry points: prepare a sample, run a test, write schema-valid files.

>>> from liqdem import api, presets
>>> c = presets.case("UC3", scale="ci", seed=1)
>>> hist = api.run_case(c, "data/ci")          # prepares or reuses data/ci/UC3.sample.nc

A run with ``resume=True`` continues the checkpoint ``<out>.ckpt.nc`` of a killed run only if it
belongs to the run asked for: the same full configuration and the same sample (preparation key
and the digest of the sample's state, :func:`sample_digest`); otherwise it refuses with
:class:`RunRefused` naming what differs (``restart=True`` discards the checkpoint instead).
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import hashlib
import json
import os
import time
import warnings
from pathlib import Path

import numba
import numpy as np
import xarray as xr

from .state_file import from_dataset, save_sample
from .ncio import interrupts_deferred, read_dataset, remove_stale_temps, write_dataset
from .presets import Case, sample_of
from .protocols.history import CheckpointTarget, read_checkpoint, remove_partial
from .protocols.preparation import prepare
from .protocols.undrained import run_cyclic, run_monotonic
from .schema import content_digest, open_checked


THREADS: int | None = None
"""Thread count for runs; None = all numba threads from 3000 particles on, else 1."""


class RunRefused(ValueError):
    """A run that cannot go on as asked (a checkpoint of another run, an unusable sample); one line."""


@contextlib.contextmanager
def output_lock(path):
    """Hold an advisory lock (``fcntl.flock`` on ``.<name>.lock`` beside ``path``) while this process
    writes ``path``: a second liqdem that would write the same output is refused at once, in one line
    naming the holder's pid.  The lock goes with the process, however it ends; the small lock file stays."""
    path = Path(path)
    lock = path.with_name(f".{path.name}.lock")
    lock.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
        os.close(fd)
        raise RunRefused(f"{path} is being written by another liqdem process (pid {holder}); wait for it to "
                         "finish, or write to another folder") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    try:
        yield
    finally:
        os.close(fd)


class PreparationWarning(UserWarning):
    """About a case's sample: its preparation stopped at a step limit before reaching its stress
    target, or a sample of another preparation was moved aside (kept under its own name)."""


def check_case(c: Case) -> Case:
    """``c``: kept for callers of earlier versions.  A case is checked once, when it is made
    (:class:`~liqdem.presets.Case`: by its knobs' ranges where the values are read, and by
    :func:`~liqdem.presets.check_rules`), so nothing is left to check here."""
    return c


def default_threads(n_particles: int) -> int:
    """Two threads pay off from a few thousand particles on; below that one is faster."""
    if THREADS is not None:
        return THREADS
    return numba.config.NUMBA_NUM_THREADS if n_particles >= 3000 else 1


def sample_key(c: Case) -> str:
    from .protocols.preparation import PROTOCOL_VERSION
    cfg = json.loads(c.config)
    return json.dumps({"material": cfg["material"], "integration": cfg["integration"],
                       "preparation": cfg["preparation"], "seed": c.seed,
                       "protocol_version": PROTOCOL_VERSION}, sort_keys=True)


def sample_path(c: Case, out_dir) -> Path:
    """Where :func:`run_case` keeps the case's sample by default: ``out_dir/<sample>.sample.nc``."""
    return Path(out_dir) / f"{sample_of(c.test_id)}.sample.nc"


def _named(sample: str, seed, key: str, directory) -> Path:
    digest = hashlib.sha1(key.encode()).hexdigest()[:12]
    return Path(directory) / f"{sample}-seed{seed}-{digest}.sample.nc"


def shared_sample_path(c: Case, samples_dir) -> Path:
    """A sample file named by its preparation: ``samples_dir/<sample>-seed<seed>-<digest>.sample.nc``.

    Cases that need the same sample (same material, integration, preparation and seed, e.g. UC1 and
    UC1-cyclic, or a cyclic test at several amplitudes) get the same name, so a campaign prepares it once.
    """
    return _named(sample_of(c.test_id), c.seed, sample_key(c), samples_dir)


def sample_digest(ds: xr.Dataset) -> str:
    """The digest of the state a sample Dataset holds (:func:`liqdem.schema.content_digest` over every data
    variable and the ``config`` and ``controller_state`` attributes): the identity a checkpoint and a
    history record of the sample they started from."""
    return content_digest(ds, ("config", "controller_state"))


def _read_sample(path: Path) -> xr.Dataset:
    ds, problems = open_checked(path, "sample")
    if ds is None or problems:
        raise RunRefused(f"the sample file {path} cannot be used: {problems[0]} Delete it to prepare a new one.")
    return ds


def _loaded(ds: xr.Dataset, path: Path):
    attrs = dict(ds.attrs)
    attrs["sample_digest"] = sample_digest(ds)
    attrs["sample_file"] = str(path)
    return from_dataset(ds), attrs


def _reusable(c: Case, path: Path, key: str) -> xr.Dataset | None:
    """The sample of ``key`` at ``path``, or kept beside it; a sample of another preparation found at
    ``path`` is moved aside to its own name (``<sample>-seed<seed>-<digest>.sample.nc``), never overwritten."""
    if path.exists():
        ds = _read_sample(path)
        if ds.attrs.get("preparation_key") == key:
            return ds
        other = ds.attrs.get("preparation_key")
        other = other if isinstance(other, str) else f"state {sample_digest(ds)}"  # a sample made otherwise
        stem = path.name.removesuffix(".nc").removesuffix(".sample")
        aside = _named(stem, ds.attrs.get("seed"), other, path.parent)
        os.replace(path, aside)
        warnings.warn(PreparationWarning(f"{path} held the sample of another preparation (seed "
                                         f"{ds.attrs.get('seed')}); kept as {aside.name}"), stacklevel=3)
    kept = _named(path.name.removesuffix(".nc").removesuffix(".sample"), c.seed, key, path.parent)
    if kept.exists() and kept != path:
        ds = _read_sample(kept)
        if ds.attrs.get("preparation_key") == key:
            os.replace(kept, path)
            return ds
    return None


def unconverged_stages(attrs: dict) -> list[str]:
    """One phrase per preparation stage of a sample's attributes that stopped before converging."""
    try:
        stages = json.loads(attrs.get("preparation_stages", "[]"))
    except (TypeError, ValueError):
        stages = []
    out = [f"{s.get('name')} stopped after {s.get('steps')} steps at p' = {float(s.get('p', float('nan'))) / 1e3:.3g} kPa "
           f"(unbalanced force ratio {float(s.get('unbalanced_force_ratio', float('nan'))):.2g})"
           for s in stages if isinstance(s, dict) and not s.get("converged", True)]
    if not out and int(attrs.get("preparation_converged", 1)) == 0:
        out = ["a compression stage stopped before reaching its target"]
    return out


def prepare_case(c: Case, path, progress=None, reuse=True):
    """Prepare (or reuse, if the file was made with the same configuration) the case's sample.

    A file at ``path`` made by another preparation is kept under its own name beside it (see
    :func:`shared_sample_path`) and reused from there when that preparation is asked for again.
    Returns (Simulation, attrs of the sample file plus ``sample_digest`` and ``sample_file``).
    A preparation that stops at its step limit warns with :class:`PreparationWarning`.  A Ctrl-C
    (in the main thread) stops it at the next check of a stage (:func:`liqdem.ncio.interrupts_deferred`).
    """
    path = Path(path)
    key = sample_key(c)
    if reuse:
        ds = _reusable(c, path, key)
        if ds is not None:
            return _loaded(ds, path)
    with interrupts_deferred(), output_lock(path):
        return _prepare_and_save(c, path, key, progress)


def _prepare_and_save(c: Case, path: Path, key: str, progress):
    numba.set_num_threads(default_threads(c.preparation.n_particles))
    t0 = time.perf_counter()
    out = prepare(c.preparation, c.material, c.integration, c.seed, progress=progress)
    wall = time.perf_counter() - t0
    stages = [dataclasses.asdict(s) for s in out.stages]
    attrs = {"test_id": sample_of(c.test_id), "preparation_key": key, "preparation_stages": json.dumps(stages),
             "preparation_phase_wall_s": json.dumps(out.sim.timings.as_dict()),
             "preparation_wall_s": wall, "preparation_converged": int(out.converged), "scale": c.scale}
    save_sample(out.sim, path, seed=c.seed, stage="isotropic_p0", attrs=attrs)
    if not out.converged:
        warnings.warn(PreparationWarning(f"the preparation of {path} did not converge: "
                                         + "; ".join(unconverged_stages(attrs))), stacklevel=2)
    # continue from the file, so a fresh and a reused sample give the same test bit for bit
    return _loaded(read_dataset(path, "sample"), path)


def config_differences(old: dict, new: dict, most: int = 3) -> list[str]:
    """'name: A in the checkpoint, B asked' for each leaf of two nested configuration dicts that differs."""
    def leaves(d, prefix=""):
        out = {}
        for k, v in d.items():
            if isinstance(v, dict):
                out.update(leaves(v, f"{prefix}{k}."))
            else:
                out[prefix + k] = v
        return out
    a, b = leaves(old), leaves(new)
    diffs = [f"{k}: {a.get(k, '(none)')!r} in the checkpoint, {b.get(k, '(none)')!r} asked"
             for k in sorted(set(a) | set(b)) if a.get(k, ...) != b.get(k, ...)]
    return diffs[:most] + ([f"and {len(diffs) - most} more"] if len(diffs) > most else [])


def check_resume(c: Case, out_dir) -> bool:
    """Raise :class:`RunRefused` (or ``CheckpointError``) unless the checkpoint in ``out_dir``, if any,
    can be resumed as ``c``; True if there is one.  Reads the checkpoint only, prepares nothing."""
    return _checkpoint_to_resume(c, Path(out_dir) / f"{c.test_id}.nc", False) is not None


def _checkpoint_to_resume(c: Case, out: Path, restart_on_mismatch: bool) -> xr.Dataset | None:
    ck = read_checkpoint(out)
    if ck is None:
        return None
    diffs = config_differences(json.loads(ck.attrs["run_config"]), json.loads(c.config))
    if diffs and restart_on_mismatch:
        remove_partial(out)
        return None
    if diffs:
        raise RunRefused(f"{out}.ckpt.nc belongs to another run ({'; '.join(diffs)}); "
                         "--restart discards it and starts afresh")
    return ck


def run_case(c: Case, out_dir, *, resume=False, restart=False, restart_on_mismatch=False,
             allow_unconverged=False, checkpoint_every_s: float | None = 120.0,
             progress_prepare=None, progress_test=None, sample_file=None) -> xr.Dataset:
    """Prepare or reuse the sample, run the test, write ``out_dir/<test_id>.nc``; returns the Dataset.

    The sample is kept in ``sample_file`` if given, else at :func:`sample_path` in ``out_dir``.
    ``resume`` continues a checkpoint of this very run (else :class:`RunRefused`, or, with
    ``restart_on_mismatch``, a fresh start); ``restart`` discards any checkpoint first.  Checkpoints are
    written every ``checkpoint_every_s`` wall-clock seconds (0: at every decision, None: never), further
    apart (up to 10 min) when writing them would take more than 5 % of the run (:class:`.undrained.Checkpointer`).  A sample whose
    preparation did not converge is refused unless ``allow_unconverged``.  Temporary files that killed
    processes left in ``out_dir`` are removed.  Optional progress callbacks (the CLI's bars):
    ``progress_prepare(stage, steps, measurements)`` with a :class:`liqdem.measure.Measurements`, and
    ``progress_test(fraction, state)`` (monotonic; the fraction of axial_strain_max reached) or
    ``progress_test(cycle, state)`` (cyclic) with a :class:`liqdem.measure.LoadState` (p', q, strains).
    A Ctrl-C (in the main thread, e.g. a notebook's interrupt) raises KeyboardInterrupt at the next
    decision of the test, never inside a write, so the last checkpoint stays whole and resumes
    (:func:`liqdem.ncio.interrupts_deferred`; a second Ctrl-C stops at once).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / f"{c.test_id}.nc"
    with interrupts_deferred(), output_lock(out):
        return _run_case(c, out_dir, out, resume, restart, restart_on_mismatch, allow_unconverged,
                         checkpoint_every_s, progress_prepare, progress_test, sample_file)


def _run_case(c, out_dir, out, resume, restart, restart_on_mismatch, allow_unconverged, checkpoint_every_s,
              progress_prepare, progress_test, sample_file) -> xr.Dataset:
    remove_stale_temps(out_dir)
    if restart:
        remove_partial(out)
    ck = _checkpoint_to_resume(c, out, restart_on_mismatch) if resume and not restart else None
    spath = Path(sample_file) if sample_file is not None else sample_path(c, out_dir)
    spath.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temps(spath.parent)
    sim, sattrs = prepare_case(c, spath, progress=progress_prepare)
    if not allow_unconverged and int(sattrs.get("preparation_converged", 1)) == 0:
        raise RunRefused(f"the preparation of {spath} did not converge ({'; '.join(unconverged_stages(sattrs))}), "
                         "so the test would start out of equilibrium; --allow-unconverged runs it anyway")
    if ck is not None and (ck.attrs["sample_digest"], ck.attrs["sample_key"]) != (
            sattrs["sample_digest"], sattrs.get("preparation_key", "")):
        if not restart_on_mismatch:
            raise RunRefused(f"{out}.ckpt.nc started from another sample than {spath} holds now (state digest "
                             f"{ck.attrs['sample_digest']} in the checkpoint, {sattrs['sample_digest']} in the file); "
                             "--restart discards the checkpoint and starts afresh")
        remove_partial(out)
        ck = None
    numba.set_num_threads(default_threads(sim.n_particles))
    e0 = float(sattrs["void_ratio"])
    t0 = time.perf_counter()
    config = c.config
    target = CheckpointTarget(out, {"run_config": config, "test_id": c.test_id, "sample_file": spath.name,
                                    "sample_key": sattrs.get("preparation_key", ""),
                                    "sample_digest": sattrs["sample_digest"]})
    resumed_at = int(ck["step"].values) if ck is not None else -1
    common = dict(checkpoint_to=target, checkpoint_every_s=checkpoint_every_s, resume=ck is not None, seed=c.seed)
    if c.cyclic is not None:
        sim, rec, state = run_cyclic(sim, c.cyclic, progress=progress_test, **common)
        table = state.table()
        extra = {"initial_liquefaction_cycle": int(state.initial_liquefaction_cycle),
                 "liquefaction_cycle_ru": int(state.liquefaction_cycle_ru),
                 "liquefaction_cycle_da": int(state.liquefaction_cycle_da),
                 "liquefaction_criterion": c.cyclic.criterion, "q_amplitude": c.cyclic.q_amplitude,
                 **amplitude_reached(rec.rows["cycle"], state)}
    else:
        sim, rec, state = run_monotonic(sim, c.monotonic, progress=progress_test, **common)
        table = None
        extra = {"liquefaction_criterion": f"p' < {c.monotonic.p_liquefied:g} Pa (the test stops)"}
    wall = time.perf_counter() - t0
    rr = c.material.rolling
    attrs = {"test_id": c.test_id, "protocol": c.protocol, "scale": c.scale, "boundary": sim.boundary,
             "n_particles": int(sim.n_particles), "seed": int(c.seed), "void_ratio_before_shear": e0,
             "rolling_lever_arm": rr.lever_arm if rr else "none", "p0": float(state.p0),
             "end_reason": state.end, "test_wall_s": wall,
             "preparation_wall_s": float(sattrs.get("preparation_wall_s", 0.0)),
             "preparation_stages": sattrs.get("preparation_stages", "[]"),
             "preparation_phase_wall_s": sattrs.get("preparation_phase_wall_s", "{}"),
             "preparation_converged": int(sattrs.get("preparation_converged", 1)),
             "sample_digest": sattrs["sample_digest"], "resumed_at_step": resumed_at,
             "phase_wall_s": json.dumps(sim.timings.as_dict()),
             "threads": int(numba.get_num_threads()), "numba_threading_layer": str(numba.config.THREADING_LAYER),
             "config": config, **extra}
    if c.cyclic is None:
        attrs["initial_liquefaction_cycle"] = -1
    ds = rec.dataset(float(state.p0), attrs, table)
    written = write_dataset(ds, out, "history")
    remove_partial(out)
    return written


def amplitude_reached(cycles, state) -> dict:
    """Whether the cyclic test loaded the sample through one full cycle of ±q_amp.

    The servo moves on to the next cycle only once q has reached +q_amp and then −q_amp, so cycle 1
    was completed unless the test ended in it at the axial strain limit.  Returns
    ``q_amplitude_reached`` (1 or 0) and, when 0, ``end_reason`` ``"amplitude_not_reached"`` and
    ``initial_liquefaction_cycle`` −1 unless the pore-pressure rule (r_u) was met in cycle 1: a sample
    that cannot carry the load fails in its first loading, which the double-amplitude rule would
    otherwise report as liquefaction in cycle 1.
    """
    if max(cycles) > 1 or state.end != "axial_strain_limit":
        return {"q_amplitude_reached": 1}
    out = {"q_amplitude_reached": 0, "end_reason": "amplitude_not_reached"}
    if int(state.liquefaction_cycle_ru) != 1:
        out["initial_liquefaction_cycle"] = -1
    return out


def summary(ds: xr.Dataset) -> dict:
    """Key results of a history Dataset (SI units)."""
    q = ds["q"].values
    p = ds["p"].values
    out = {"test_id": ds.attrs.get("test_id"), "n_particles": ds.attrs.get("n_particles"),
           "void_ratio_before_shear": ds.attrs.get("void_ratio_before_shear"),
           "records": int(q.size), "q_peak": float(q.max()), "p_final": float(p[-1]),
           "q_final": float(q[-1]), "axial_strain_final": float(ds["axial_strain"].values[-1]),
           "end_reason": ds.attrs.get("end_reason", "")}
    if "void_ratio_interior" in ds:
        out["void_ratio_interior_before_shear"] = float(ds["void_ratio_interior"].values[0])
    ipk = int(np.argmax(q))
    after = q[ipk:]
    out["q_min_after_peak"] = float(after.min())
    imin = int(np.argmin(p))
    out["p_min"] = float(p[imin])
    out["axial_strain_at_p_min"] = float(ds["axial_strain"].values[imin])
    if ds.attrs.get("protocol") == "cyclic":
        out["initial_liquefaction_cycle"] = int(ds.attrs["initial_liquefaction_cycle"])
        out["cycles"] = int(ds["cycle"].values.max())
    return out
