"""The state file: a Simulation to a *sample* NetCDF file and back, bit for bit (samples and checkpoints).

The sample file (schema kind ``sample``, see ``data_schema/``) holds the complete state: every
persistent field of the state containers (:mod:`liqdem.kernels.state`) — particles, cell,
neighbour list with the contact history and the state at its build, clock — plus the parameters
and the controller.  :data:`STATE_VARIABLES` maps container fields to file variables, and
both directions loop over it, so a new state array is one new line there (and in the schema).
A run restarted from the file follows the uninterrupted run exactly.
"""

from __future__ import annotations

import json
import os

import numpy as np
import xarray as xr

from .control import CellControl, WallControl
from .kernels.state import T_DT, T_OM2, T_P, T_Q, T_TIME, Walls
from .kernels.walls import NWB
from .kernels.integrate import PBLOCK
from .measure import void_ratio
from .ncio import read_dataset, write_dataset
from .params import integration_from_dict, material_from_dict, to_dict
from .simulation import Simulation

_P3 = ("particle", "xyz")
_M3 = ("xyz", "xyz_col")
STATE_VARIABLES = (
    # (container, field, columns or None, file variable, dimensions)
    ("particles", "s", None, "fractional_position", _P3),
    ("particles", "v", None, "velocity", _P3),
    ("particles", "w", None, "angular_velocity", _P3),
    ("particles", "radius", None, "radius", ("particle",)),
    ("particles", "mass", None, "mass", ("particle",)),
    ("particles", "inertia", None, "moment_of_inertia", ("particle",)),
    ("cell", "h", None, "cell", _M3),
    ("cell", "vgrad", None, "cell_velocity_gradient", _M3),
    ("cell", "h_ref", None, "reference_cell", _M3),
    ("pairs", "hist", slice(0, 3), "pair_shear_force", ("pair", "xyz")),
    ("pairs", "hist", slice(3, 6), "pair_rolling_moment", ("pair", "xyz")),
    ("pairs", "s_build", None, "build_fractional_position", _P3),
    ("pairs", "h_build", None, "build_cell", _M3),
)
"""Persistent state arrays and their sample-file variables.  Also stored: the list's rows as
``pair_i``/``pair_j``, the clock as ``step``, ``time``, ``dt`` and, in the ``controller_state``
attribute, the slots of :data:`CLOCK_STATE` and the cell's imposed off-diagonal gradient."""
WALL_VARIABLES = (
    # Walls field, file variable, dimensions (wall-bounded specimens only)
    ("pos", "wall_position", ("wall",)),
    ("vel", "wall_velocity", ("wall",)),
    ("pos_ref", "wall_reference_position", ("wall",)),
    ("hist", "wall_shear_force", ("particle", "wall", "xyz")),
)
CLOCK_VARIABLES = {"time": T_TIME, "dt": T_DT}
CLOCK_STATE = {"last_q": T_Q, "last_p": T_P, "last_omega2": T_OM2}


def to_dataset(sim: Simulation, *, seed: int = -1, stage: str = "", attrs: dict | None = None) -> xr.Dataset:
    """The sample Dataset of ``sim`` (no I/O)."""
    sim.refresh_forces()
    n = sim.n_particles
    data = {}
    for container, name, cols, var, dims in STATE_VARIABLES:
        a = getattr(getattr(sim, container), name)
        data[var] = (dims, (a if cols is None else a[:, cols]).copy())
    data["position"] = (_P3, sim.positions)
    data["pair_i"] = (("pair",), np.repeat(np.arange(n, dtype=np.int32), np.diff(sim.pairs.rowptr)))
    data["pair_j"] = (("pair",), sim.pairs.col.astype(np.int32))
    data["step"] = ((), np.int64(sim.step))
    for var, slot in CLOCK_VARIABLES.items():
        data[var] = ((), np.float64(sim.clock.values[slot]))
    if sim.walls.active:
        for name, var, dims in WALL_VARIABLES:
            data[var] = (dims, getattr(sim.walls, name).copy())
    config = {"material": to_dict(sim.material), "integration": to_dict(sim.integration),
              "control": sim.control.to_dict()}
    if sim.walls.active:
        config["walls"] = {"friction": float(sim.walls.friction)}
    state = {key: float(sim.clock.values[slot]) for key, slot in CLOCK_STATE.items()}
    state.update({"n_rebuilds": int(sim.n_rebuilds), "list_valid": bool(sim._list_valid),
                  "vgrad_off": sim.cell.vgrad_off.tolist()})
    ds = xr.Dataset(data, attrs={"kind": "sample", "n_particles": int(n), "seed": int(seed),
                                 "config": json.dumps(config, sort_keys=True),
                                 "controller_state": json.dumps(state), "stage": stage,
                                 "boundary": sim.boundary,
                                 "void_ratio": void_ratio(sim), "p": float(sim.measure().p)})
    if attrs:
        ds.attrs.update(attrs)
    return ds


def from_dataset(ds: xr.Dataset) -> Simulation:
    """Rebuild the Simulation stored in a sample Dataset (exact state)."""
    config = json.loads(ds.attrs["config"])
    state = json.loads(ds.attrs["controller_state"])

    def arr(var, dtype=np.float64):
        return np.ascontiguousarray(ds[var].values, dtype=dtype)

    walls = None
    if ds.attrs.get("boundary", "periodic") == "walls":
        n = ds.sizes["particle"]
        walls = Walls(True, float(config["walls"]["friction"]), arr("cell"), arr("wall_position"),
                      arr("wall_velocity"), arr("wall_reference_position"), arr("wall_shear_force"),
                      np.zeros((n, 6)), np.ones(n, dtype=np.int8), np.zeros(((n + PBLOCK - 1) // PBLOCK, NWB)),
                      np.zeros(NWB))
    control = (WallControl if walls is not None else CellControl).from_dict(config["control"])
    sim = Simulation(arr("fractional_position"), arr("radius"), arr("cell"),
                     material_from_dict(config["material"]), integration_from_dict(config["integration"]),
                     control, v=arr("velocity"), w=arr("angular_velocity"), walls=walls)
    n = sim.n_particles
    rowptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(rowptr, ds["pair_i"].values.astype(np.int64) + 1, 1)
    fields = {"hist": np.zeros((ds.sizes.get("pair", 0), 6))}
    for container, name, cols, var, _dims in STATE_VARIABLES:
        if container == "pairs":
            if cols is None:
                fields[name] = arr(var)
            else:
                fields[name][:, cols] = arr(var)
        else:
            getattr(getattr(sim, container), name)[...] = arr(var)
    # the constructor computed masses from radius and density; keep the stored bits
    sim.set_masses(sim.particles.mass, sim.particles.inertia)
    sim.set_pairs(np.cumsum(rowptr), arr("pair_j", np.int32), fields["hist"], fields["s_build"], fields["h_build"])
    sim.cell.vgrad_off[...] = np.array(state["vgrad_off"], dtype=np.float64)
    sim.clock.step[0] = int(ds["step"].values)
    for var, slot in CLOCK_VARIABLES.items():
        sim.clock.values[slot] = float(ds[var].values)
    for key, slot in CLOCK_STATE.items():
        sim.clock.values[slot] = state[key]
    sim.n_rebuilds = int(state["n_rebuilds"])
    sim._list_valid = bool(state["list_valid"])
    return sim


def save_sample(sim: Simulation, path: str | os.PathLike, **kw) -> xr.Dataset:
    """Validate and write the sample file atomically (temp file + rename)."""
    return write_dataset(to_dataset(sim, **kw), path, "sample")


def load_sample(path: str | os.PathLike) -> tuple[Simulation, dict]:
    """(Simulation, global attributes) from a sample file; raises SchemaError if invalid."""
    ds = read_dataset(path, "sample")
    return from_dataset(ds), dict(ds.attrs)
