"""Export of a liqdem file for ParaView (VTK) and OVITO (extended XYZ).

One *state* is what a file holds at one instant: a ``sample`` file holds one (its complete
state), a ``history`` file one per contact snapshot (schema 1.1 and later store the particle
positions with each snapshot; older files hold only the contacts and cannot be placed in space).

For every state two data sets are written, both in SI units with positions wrapped into the
periodic cell:

* **particles**: position (m), ``radius`` (m), ``coordination`` (contacts with F_n > 0), ``id``;
  from a sample file also ``velocity`` (m s-1: fluctuating velocity plus the affine field
  L·x of the cell), ``fluctuating_velocity`` (m s-1) and ``angular_velocity`` (rad s-1), which
  history snapshots do not store;
* **contacts**: one segment per contact with F_n > 0, from the centre of i to the centre of i
  plus the branch vector (so a contact across the periodic boundary is drawn where it acts, not
  across the box), with ``normal_force`` F_n (N), ``shear_force`` |F_s| (N), ``sliding`` and
  ``rolling_at_limit`` (0/1), ``particle_i``, ``particle_j``.

``vtk`` writes ``<stem>_particles[_rNNNNNN].vtu`` (vertex cells), ``<stem>_contacts[...].vtu``
(line cells) and ``<stem>_cell[...].vtu`` (the periodic cell as one hexahedron) with :mod:`meshio`,
and for a history file without ``record`` one ``.pvd`` series per data set (time step = simulated time, s) so that ParaView plays the snapshots.  ``xyz``
writes ``<stem>_particles.xyz`` and ``<stem>_contacts.xyz`` (one frame per state; a contact is
an entry at the midpoint of its segment, with the branch vector) with :mod:`extxyz`.  Every file
is written to a temporary name in the output directory and renamed, so none is ever half written.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .kernels.sums import cell_inverse, rows_times_transpose
from .params import ParameterError

FORMATS = ("vtk", "xyz")
#: extxyz column formats: 17 significant digits, so every float64 is written exactly
XYZ_FORMAT = {"R": "%24.16e", "I": "%8d", "S": "%s", "L": "%s"}


@dataclass
class State:
    """One instant of a file, ready to be written (SI units)."""

    label: str                 # file-name suffix, e.g. "_r000006" ("" for a sample)
    time: float                # s, simulated time
    info: dict                 # scalars describing the state (record, strains, stage)
    cell: np.ndarray           # (3, 3) m, columns = cell vectors
    position: np.ndarray       # (N, 3) m, wrapped into the cell
    radius: np.ndarray         # (N,) m
    particle: dict             # extra per-particle arrays, name -> (N,) or (N, 3)
    i: np.ndarray              # (C,) int32
    j: np.ndarray              # (C,) int32
    fn: np.ndarray             # (C,) N
    fs: np.ndarray             # (C,) N, magnitude of the tangential force
    status: np.ndarray         # (C,) int8, bit 0 sliding, bit 1 rolling at its limit
    branch: np.ndarray         # (C, 3) m, x_j - x_i (minimum image)

    def coordination(self) -> np.ndarray:
        n = self.position.shape[0]
        return np.bincount(np.concatenate([self.i, self.j]), minlength=n).astype(np.int32)


def wrap_into_cell(x: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Cartesian positions ``x`` (N, 3) moved by cell vectors of ``h`` into the cell (m)."""
    s = rows_times_transpose(np.ascontiguousarray(x, dtype=np.float64), cell_inverse(h))
    return rows_times_transpose(s - np.floor(s), h)


def _sample_state(ds) -> State:
    """The one state of a sample Dataset (or of a checkpoint's, :func:`liqdem.protocols.history.checkpoint_sample`)."""
    from .state_file import from_dataset
    from .measure import contact_arrays
    sim, attrs = from_dataset(ds), dict(ds.attrs)
    c = contact_arrays(sim)
    x = wrap_into_cell(sim.positions, sim.h)
    strain = sim.strain
    return State(label="", time=float(sim.time), cell=sim.h.copy(), position=x, radius=sim.radius.copy(),
                 info={"stage": str(attrs.get("stage", "")), "step": int(sim.step),
                       "axial_strain": float(strain[2]), "void_ratio": float(attrs.get("void_ratio", np.nan))},
                 particle={"velocity": sim.v + rows_times_transpose(x, sim.vgrad), "fluctuating_velocity": sim.v.copy(),
                           "angular_velocity": sim.w.copy()},
                 i=c["i"].astype(np.int32), j=c["j"].astype(np.int32), fn=c["fn"],
                 fs=np.linalg.norm(c["ft"], axis=1), status=c["status"].astype(np.int8), branch=c["branch"])


def snapshot_records(ds) -> list[int]:
    """Record indices of the snapshots of a history Dataset (empty if it has none)."""
    return [int(r) for r in ds["snapshot_record"].values] if "snapshot_record" in ds else []


def _history_states(path: Path, ds, record: int | None) -> list[State]:
    recs = snapshot_records(ds)
    if not recs:
        raise ParameterError(f"{path}: this history file holds no contact snapshot, so there is nothing to export")
    if "snapshot_position" not in ds:
        raise ParameterError(f"{path}: its snapshots hold no particle positions (schema "
                             f"{ds.attrs.get('schema_version')}; positions are stored since 1.1.0): "
                             f"rerun the test with this liqdem (liqdem run ... --force) to export it")
    if record is None:
        ks = range(len(recs))
    elif record in recs:
        ks = [recs.index(record)]
    else:
        raise ParameterError(f"--record must be a record with a snapshot, one of {recs}; got {record}")
    from .protocols.history import snapshot
    radius = ds["radius"].values
    out = []
    for k in ks:
        s = snapshot(ds, k)
        r = s["record"]
        h = ds["snapshot_cell"].values[k]
        info = {"record": r, **{v: float(ds[v].values[r]) for v in ("axial_strain", "shear_strain", "p", "q")
                                if v in ds}}
        if "cycle" in ds:
            info["cycle"] = int(ds["cycle"].values[r])
        out.append(State(label=f"_r{r:06d}", time=float(ds["time"].values[r]), info=info, cell=h,
                         position=wrap_into_cell(ds["snapshot_position"].values[k], h), radius=radius, particle={},
                         i=s["i"], j=s["j"], fn=s["fn"], fs=np.linalg.norm(s["ft"], axis=1), status=s["status"],
                         branch=s["branch"]))
    return out


def states(path, record: int | None = None) -> list[State]:
    """The states of a sample file (one) or of a history file (every snapshot, or the one at ``record``)."""
    from .ncio import read_dataset
    path = Path(path)
    ds = read_dataset(path)
    kind = ds.attrs.get("kind")
    if kind in ("sample", "checkpoint"):
        if record is not None:
            raise ParameterError(f"--record applies to history files; {path}, a {kind} file, holds one state")
        if kind == "checkpoint":
            from .protocols.history import checkpoint_sample
            ds = checkpoint_sample(ds)
        return [_sample_state(ds)]
    if kind != "history":
        raise ParameterError(f"{path} is a liqdem {kind} file, which holds no particles to export; export a sample, "
                             "checkpoint or history file")
    return _history_states(path, ds, record)


# --------------------------------------------------------------------------- writers

def _atomic(path: Path, write) -> Path:
    """Call ``write(tmp)`` for a temporary file beside ``path``, then rename it onto ``path``."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _segments(st: State) -> np.ndarray:
    """(2C, 3) end points: x_i, then x_i + branch, for every contact."""
    a = st.position[st.i]
    return np.stack([a, a + st.branch], axis=1).reshape(-1, 3)


def _contact_fields(st: State) -> dict:
    return {"normal_force": st.fn, "shear_force": st.fs,
            "sliding": (st.status & 1).astype(np.int32), "rolling_at_limit": ((st.status >> 1) & 1).astype(np.int32),
            "particle_i": st.i.astype(np.int32), "particle_j": st.j.astype(np.int32)}


def _particle_fields(st: State) -> dict:
    n = st.position.shape[0]
    return {"radius": st.radius, "coordination": st.coordination(), "id": np.arange(n, dtype=np.int32),
            **st.particle}


#: corners of the unit cube in VTK's hexahedron order (fractional coordinates)
_HEX = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)


def cell_corners(h: np.ndarray) -> np.ndarray:
    """(8, 3) corners of the periodic cell ``h`` (m) in VTK hexahedron order."""
    return rows_times_transpose(_HEX, np.asarray(h, dtype=np.float64))


def _write_vtu(path: Path, points, cells, point_data=None, cell_data=None) -> Path:
    import meshio
    mesh = meshio.Mesh(points, cells, point_data=point_data or {},
                       cell_data={k: [v] for k, v in (cell_data or {}).items()})
    return _atomic(path, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


def _write_pvd(path: Path, entries) -> Path:
    """A ParaView collection: ``entries`` = [(time, file name)]."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for t, name in entries:
        ET.SubElement(coll, "DataSet", timestep=repr(float(t)), group="", part="0", file=name)
    tree = ET.ElementTree(root)
    ET.indent(tree)
    return _atomic(path, lambda tmp: tree.write(tmp, encoding="utf-8", xml_declaration=True))


def write_vtk(sts: list[State], out: Path, stem: str, series: bool, written: list | None = None) -> list[Path]:
    """The VTK files of the states ``sts`` (and the .pvd series when ``series``); ``written`` (a list, if
    given) receives each file as soon as it is complete."""
    written = [] if written is None else written
    entries = {"particles": [], "contacts": [], "cell": []}
    for st in sts:
        n = st.position.shape[0]
        files = {"particles": _write_vtu(out / f"{stem}_particles{st.label}.vtu", st.position,
                                         [("vertex", np.arange(n).reshape(-1, 1))], point_data=_particle_fields(st)),
                 "contacts": _write_vtu(out / f"{stem}_contacts{st.label}.vtu", _segments(st),
                                        [("line", np.arange(2 * st.i.size).reshape(-1, 2))],
                                        cell_data=_contact_fields(st)),
                 "cell": _write_vtu(out / f"{stem}_cell{st.label}.vtu", cell_corners(st.cell),
                                    [("hexahedron", np.arange(8).reshape(1, 8))])}
        for part, f in files.items():
            written.append(f)
            entries[part].append((st.time, f.name))
    if series:
        written += [_write_pvd(out / f"{stem}_{part}.pvd", e) for part, e in entries.items()]
    return written


def write_xyz(sts: list[State], out: Path, stem: str, written: list | None = None) -> list[Path]:
    import extxyz
    pbc = np.ones(3, dtype=bool)
    parts = {"particles": [], "contacts": []}
    for st in sts:
        info = {"Time": st.time, **st.info}
        pf = _particle_fields(st)
        velo = {"velo": pf.pop("velocity")} if "velocity" in pf else {}
        parts["particles"].append(extxyz.Frame(natoms=st.position.shape[0], cell=st.cell, pbc=pbc, info=info,
                                               arrays={"pos": st.position, **velo, **pf}))
        mid = st.position[st.i] + 0.5 * st.branch
        parts["contacts"].append(extxyz.Frame(natoms=st.i.size, cell=st.cell, pbc=pbc, info=info,
                                              arrays={"pos": wrap_into_cell(mid, st.cell), "branch": st.branch,
                                                      **_contact_fields(st)}))
    # the pure-Python writer: the C writer rounds the comment line (time, Lattice) to 8 decimals (1e-8 m)
    written = [] if written is None else written
    for part, frames in parts.items():
        written.append(_atomic(out / f"{stem}_{part}.xyz", lambda tmp, fr=frames: extxyz.write_dicts(
            tmp, fr, use_cextxyz=False, format_dict=XYZ_FORMAT)))
    return written


def export(path, fmt: str, out, record: int | None = None) -> list[Path]:
    """Write the states of ``path`` in format ``fmt`` ("vtk" or "xyz") into the directory ``out``.

    Returns the files written.  Raises :class:`~liqdem.params.ParameterError` (one line) for a bad
    format, an ``out`` that is an existing file, a ``record`` without a snapshot, or a history file
    whose snapshots hold no positions.
    """
    if fmt not in FORMATS:
        raise ParameterError(f"--format must be one of {', '.join(FORMATS)}; got {fmt!r}")
    path, out = Path(path), Path(out)
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out must be a directory; {out} is an existing file")
    sts = states(path, record)
    out.mkdir(parents=True, exist_ok=True)
    from .ncio import remove_stale_temps
    remove_stale_temps(out)                       # what a killed export left
    stem = path.name[:-3] if path.name.endswith(".nc") else path.stem
    done: list[Path] = []
    try:
        if fmt == "vtk":
            return write_vtk(sts, out, stem, series=len(sts) > 1 or (record is None and sts[0].label != ""),
                             written=done)
        return write_xyz(sts, out, stem, written=done)
    except OSError as exc:                        # a series is whole or not there: remove what this export wrote
        for f in done:
            f.unlink(missing_ok=True)
        raise OSError(exc.errno, f"{exc.strerror or exc} while exporting {path} into {out}; the files of this "
                                 "export were removed", str(out)) from None
