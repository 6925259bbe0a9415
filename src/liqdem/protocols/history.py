"""Recording a test: history records, contact-force snapshots, checkpoints, the output file.

A :class:`Recorder` collects one row of scalars per record (the variables of the
``history`` kind in ``data_schema/``) and optional snapshots of every contact and particle.  For a
resumable run it writes, at chosen checks, ONE checkpoint file ``<out>.ckpt.nc`` (schema kind
``checkpoint``): the simulation state (what :func:`liqdem.state_file.to_dataset` stores), the
records so far, the protocol state and the identity of the run.  The file is written to a
temporary name and renamed over the previous one, so a kill at any moment leaves either the
previous checkpoint or the new one, whole.  :func:`load_partial` restores it.
"""

from __future__ import annotations

import json
import os
import time
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from ..state_file import from_dataset, to_dataset
from ..measure import contact_arrays
from ..ncio import write_dataset
from ..schema import SchemaError, open_checked

SCALARS = ("time", "step", "dt", "axial_strain", "radial_strain", "volumetric_strain", "shear_strain",
           "p", "q", "sigma_axial", "sigma_radial", "void_ratio", "coordination_number",
           "mechanical_coordination_number", "fn_mean", "fn_cov", "sliding_fraction",
           "rolling_yield_fraction", "inertial_number", "unbalanced_force_ratio", "kinetic_energy",
           "axial_strain_rate")
SNAP_VARS = ("contact_snapshot", "contact_i", "contact_j", "contact_normal_force",
             "contact_tangential_force", "contact_branch")
SNAP_KEYS = ("i", "j", "fn", "ft", "branch")
REC = "rec_"
"""Prefix of the record columns in a checkpoint file (its sample part has ``step``, ``time``, ``dt``)."""


class Recorder:
    """Rows of scalars plus optional extra columns (e.g. ``cycle``, ``q_target``) and snapshots."""

    def __init__(self, extra: tuple[str, ...] = ()):
        self.extra = tuple(extra)
        self.rows: dict[str, list] = {k: [] for k in SCALARS + self.extra}
        self.snap_records: list[int] = []
        self.snaps: list[dict] = []
        self.radius = None  # (N,) m, taken at the first snapshot (constant during a test)

    def __len__(self):
        return len(self.rows["step"])

    def record(self, m, **extra):
        d = m.scalars()
        for k in SCALARS:
            self.rows[k].append(d[k])
        for k in self.extra:  # extra columns: given here, or a field of the measurements (walls)
            self.rows[k].append(extra[k] if k in extra else d[k])

    def snapshot(self, sim):
        """Store every contact of the current state and the particle positions, tied to the last record."""
        c = contact_arrays(sim)
        self.snap_records.append(len(self) - 1)
        self.snaps.append({"i": c["i"].astype(np.int32), "j": c["j"].astype(np.int32), "fn": c["fn"].copy(),
                           "ft": c["ft"].copy(), "branch": c["branch"].copy(),
                           "status": c["status"].astype(np.int8), "x": sim.positions, "cell": sim.h.copy()})
        if self.radius is None:
            self.radius = sim.radius.copy()

    def _snapshot_vars(self) -> dict:
        """The snapshots in the CSR layout of the ``history`` kind (empty if there are none)."""
        if not self.snaps:
            return {}
        sizes = np.array([s["fn"].size for s in self.snaps], dtype=np.int64)
        cat = {k: np.concatenate([s[k] for s in self.snaps]) for k in SNAP_KEYS}
        return {"snapshot_record": (("snapshot",), np.asarray(self.snap_records, dtype=np.int64)),
                "snapshot_offset": (("snapshot",), np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)),
                "contact_snapshot": (("snapshot_contact",), np.repeat(np.arange(len(self.snaps), dtype=np.int32), sizes)),
                "contact_i": (("snapshot_contact",), cat["i"]), "contact_j": (("snapshot_contact",), cat["j"]),
                "contact_normal_force": (("snapshot_contact",), cat["fn"]),
                "contact_tangential_force": (("snapshot_contact", "xyz"), cat["ft"]),
                "contact_branch": (("snapshot_contact", "xyz"), cat["branch"]),
                **(self._particle_vars() if all("x" in s for s in self.snaps) else {})}

    def _particle_vars(self) -> dict:
        """The ``snapshot_particles`` group (schema 1.1): positions, cells, radii, contact status.
        (A run resumed from a checkpoint of schema 1.0 has none.)"""
        return {"snapshot_position": (("snapshot", "particle", "xyz"), np.stack([s["x"] for s in self.snaps])),
                "snapshot_cell": (("snapshot", "xyz", "xyz_col"), np.stack([s["cell"] for s in self.snaps])),
                "radius": (("particle",), self.radius),
                "contact_status": (("snapshot_contact",), np.concatenate([s["status"] for s in self.snaps]))}

    # ------------------------------------------------------------------ dataset
    def dataset(self, p0: float, attrs: dict, cycle_table: dict | None = None) -> xr.Dataset:
        """The history Dataset (SI units; ``units`` attributes come from the schema on writing)."""
        data = {}
        for k in SCALARS:
            dtype = np.int64 if k == "step" else np.float64
            data[k] = (("record",), np.asarray(self.rows[k], dtype=dtype))
        for k in self.extra:
            dtype = np.int32 if k == "cycle" else np.float64
            data[k] = (("record",), np.asarray(self.rows[k], dtype=dtype))
        p = data["p"][1]
        q = data["q"][1]
        du = (q - q[0]) / 3.0 - (p - p[0])
        data["pore_pressure_ratio"] = (("record",), du / p0)
        data.update(self._snapshot_vars())
        if cycle_table:
            for k, v in cycle_table.items():
                data[k] = (("cycle_index",), np.asarray(v, dtype=np.int32 if k == "cycle_number" else np.float64))
        return xr.Dataset(data, attrs={"kind": "history", **attrs})

    # ------------------------------------------------------------------ checkpoint part
    def checkpoint_vars(self) -> dict:
        """The records so far (``rec_<column>``) and the snapshots, for a checkpoint file."""
        data = {REC + k: (("record",), np.asarray(v, dtype=np.int64 if k in ("step", "cycle") else np.float64))
                for k, v in self.rows.items()}
        data.update(self._snapshot_vars())
        data.pop("radius", None)  # the checkpoint's sample part holds the radii
        return data

    @classmethod
    def from_checkpoint(cls, ds: xr.Dataset) -> "Recorder":
        rec = cls(tuple(json.loads(ds.attrs["recorder_columns"])["extra"]))
        for k in rec.rows:
            vals = ds[REC + k].values
            rec.rows[k] = [int(x) for x in vals] if k in ("step", "cycle") else [float(x) for x in vals]
        if "snapshot_record" in ds:
            rec.snap_records = [int(x) for x in ds["snapshot_record"].values]
            bounds = list(ds["snapshot_offset"].values) + [ds.sizes["snapshot_contact"]]
            names = dict(zip(SNAP_KEYS, ("contact_i", "contact_j", "contact_normal_force",
                                         "contact_tangential_force", "contact_branch")))
            positions = "snapshot_position" in ds
            for n, (a, b) in enumerate(zip(bounds[:-1], bounds[1:])):
                rec.snaps.append({k: np.array(ds[v].values[a:b]) for k, v in names.items()})
                if positions:
                    rec.snaps[-1].update(status=np.array(ds["contact_status"].values[a:b]),
                                         x=np.array(ds["snapshot_position"].values[n]),
                                         cell=np.array(ds["snapshot_cell"].values[n]))
            if positions:
                rec.radius = np.array(ds["radius"].values)
        return rec


class CheckpointError(ValueError):
    """A checkpoint that cannot be resumed (unreadable, of an older format); the message is one line."""


class CheckpointWarning(UserWarning):
    """A periodic checkpoint could not be written; the test goes on."""


IDENTITY = ("run_config", "sample_key", "sample_digest", "sample_file")
"""Attributes naming the run a checkpoint belongs to (see :class:`CheckpointTarget`)."""
OWN_ATTRS = IDENTITY + ("test_id", "protocol", "protocol_state", "recorder_columns")


class CheckpointTarget(os.PathLike):
    """The final output path of a test together with the identity its checkpoints record.

    Passed as ``checkpoint_to`` to the protocols, which treat it as the path; :func:`save_partial`
    writes ``identity`` (``run_config``, ``sample_key``, ``sample_digest``, ``sample_file``,
    ``test_id``) into every checkpoint so that a resume can check it belongs to the run asked for.
    """

    def __init__(self, path, identity: dict):
        self.path = Path(path)
        self.identity = dict(identity)

    def __fspath__(self) -> str:
        return str(self.path)

    def __repr__(self) -> str:
        return f"CheckpointTarget({str(self.path)!r})"


def checkpoint_paths(out) -> tuple[Path, Path]:
    """(checkpoint, legacy records file) of the output ``out``: ``<out>.ckpt.nc``, ``<out>.partial.nc``.

    The second is what liqdem before schema 1.1.0 wrote beside the first; it is only ever removed.
    """
    out = Path(out)
    return out.with_name(out.name + ".ckpt.nc"), out.with_name(out.name + ".partial.nc")


def checkpoint_dataset(sim, rec: Recorder, state: dict, seed: int, identity: dict) -> xr.Dataset:
    """The checkpoint Dataset: the sample state of ``sim``, the records, the protocol state, the identity."""
    ds = to_dataset(sim, seed=seed, stage="test-in-progress")
    mine = rec.checkpoint_vars()
    clash = set(mine) & set(ds.variables)
    if clash:  # pragma: no cover - guards the layout against a change of the sample kind
        raise RuntimeError(f"checkpoint variables {sorted(clash)} clash with the sample state")
    ds = ds.assign(mine)
    protocol = "cyclic" if "cycle" in rec.extra else "monotonic"
    ds.attrs.update({"kind": "checkpoint", "test_id": "", "run_config": "{}", "sample_key": "",
                     "sample_digest": "", "sample_file": "", **identity, "protocol": protocol,
                     "protocol_state": json.dumps(state), "recorder_columns": json.dumps({"extra": list(rec.extra)})})
    return ds


def save_partial(out, sim, rec: Recorder, state: dict, seed: int) -> bool:
    """Write the checkpoint of ``out`` (one file, temp + rename); True if written.

    A write that fails (full disk, I/O error, records the schema refuses) warns with
    :class:`CheckpointWarning` and returns False: the previous checkpoint stays, and the test goes on.
    """
    t0 = time.perf_counter()
    ck, legacy = checkpoint_paths(out)
    ds = checkpoint_dataset(sim, rec, state, seed, getattr(out, "identity", {}))
    try:
        write_dataset(ds, ck, "checkpoint")
        if legacy.exists():
            legacy.unlink()  # an older liqdem's half of a pair; the new file replaces both
    except (OSError, RuntimeError, SchemaError) as exc:
        warnings.warn(CheckpointWarning(f"checkpoint {ck} could not be written at step {sim.step} "
                                        f"({' '.join(str(exc).split())}); the previous one stays and the test goes on"),
                      stacklevel=2)
        return False
    finally:
        sim.timings.io += time.perf_counter() - t0
    return True


def read_checkpoint(out) -> xr.Dataset | None:
    """The checkpoint Dataset of ``out`` (validated), or None if there is none.

    Raises :class:`CheckpointError` (one line) if it cannot be read, is invalid or was written by an
    older liqdem (the two-file format).
    """
    ck, legacy = checkpoint_paths(out)
    if not ck.exists():
        if legacy.exists():
            raise CheckpointError(f"{legacy} is the half of an older liqdem's two-file checkpoint, which this "
                                  "version cannot resume; --restart discards it and starts afresh")
        return None
    ds, problems = open_checked(ck)
    if ds is not None and ds.attrs.get("kind") == "sample" and legacy.exists():
        problems = [f"it is an older liqdem's two-file checkpoint (with {legacy.name}), which this version "
                    "cannot resume"]
    elif ds is not None and not problems and ds.attrs.get("kind") != "checkpoint":
        problems = [f"its kind is {ds.attrs.get('kind')!r}, not 'checkpoint'"]
    if problems:
        more = f" (and {len(problems) - 1} more problems)" if len(problems) > 1 else ""
        raise CheckpointError(f"checkpoint {ck} cannot be resumed: {problems[0]}{more}; "
                              "--restart discards it and starts afresh")
    return ds


def checkpoint_sample(ds: xr.Dataset) -> xr.Dataset:
    """The sample state a checkpoint Dataset holds (the test in progress), as a sample Dataset."""
    mine = [v for v in ds.variables if v.startswith(REC) or v in ("snapshot_record", "snapshot_offset") + SNAP_VARS]
    sample = ds.drop_vars(mine)
    sample.attrs = {k: v for k, v in ds.attrs.items() if k not in OWN_ATTRS + ("content_digest",)}
    sample.attrs["kind"] = "sample"
    return sample


def load_partial(out):
    """(sim, recorder, state) from the checkpoint of ``out``, or None if there is none."""
    ds = read_checkpoint(out)
    if ds is None:
        return None
    rec = Recorder.from_checkpoint(ds)
    return from_dataset(checkpoint_sample(ds)), rec, json.loads(ds.attrs["protocol_state"])


def remove_partial(out):
    """Delete the checkpoint of ``out`` (and an older liqdem's records file beside it)."""
    for p in checkpoint_paths(out):
        if p.exists():
            p.unlink()


def snapshot(ds: xr.Dataset, k: int) -> dict:
    """Contacts of snapshot ``k``: i, j, fn (N), ft (C, 3) (N), branch (C, 3) (m), record index; and
    the status flags (int8, bit 0 sliding, bit 1 rolling at its limit) where the file has them."""
    off = np.append(ds["snapshot_offset"].values, ds.sizes["snapshot_contact"])
    a, b = int(off[k]), int(off[k + 1])
    out = {"i": ds["contact_i"].values[a:b], "j": ds["contact_j"].values[a:b],
           "fn": ds["contact_normal_force"].values[a:b], "ft": ds["contact_tangential_force"].values[a:b],
           "branch": ds["contact_branch"].values[a:b], "record": int(ds["snapshot_record"].values[k])}
    if "contact_status" in ds:
        out["status"] = ds["contact_status"].values[a:b]
    return out
