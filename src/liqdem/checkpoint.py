"""Checkpoint/restart: a Simulation to a *sample* NetCDF file and back, bit for bit.

The sample file (schema kind ``sample``, see ``data_schema/``) holds the complete
state: fractional positions, velocities, angular velocities, radii, masses, the cell,
its velocity gradient and strain origin, the neighbour list with the contact history,
the state at the last list build, the clock and the controller.  A run restarted
from it follows the uninterrupted run exactly.
"""

from __future__ import annotations

import json
import os

import numpy as np
import xarray as xr

from .control import CellControl
from .kernels.stepper import T_DT, T_OM2, T_P, T_Q, T_TIME
from .measure import void_ratio
from .ncio import read_dataset, write_dataset
from .params import integration_from_dict, material_from_dict, to_dict
from .simulation import Simulation


def to_dataset(sim: Simulation, *, seed: int = -1, stage: str = "", attrs: dict | None = None) -> xr.Dataset:
    """The sample Dataset of ``sim`` (no I/O)."""
    sim.refresh_forces()
    n = sim.n_particles
    rows = np.repeat(np.arange(n, dtype=np.int32), np.diff(sim.rowptr))
    mat3 = ("xyz", "xyz_col")
    config = {"material": to_dict(sim.material), "integration": to_dict(sim.integration),
              "control": sim.control.to_dict()}
    state = {"last_q": float(sim.clock[T_Q]), "last_p": float(sim.clock[T_P]),
             "last_omega2": float(sim.clock[T_OM2]), "n_rebuilds": int(sim.n_rebuilds),
             "list_valid": bool(sim._list_valid), "vgrad_off": sim.vgrad_off.tolist()}
    ds = xr.Dataset(
        {
            "fractional_position": (("particle", "xyz"), sim.s.copy()),
            "position": (("particle", "xyz"), sim.positions),
            "velocity": (("particle", "xyz"), sim.v.copy()),
            "angular_velocity": (("particle", "xyz"), sim.w.copy()),
            "radius": (("particle",), sim.radius.copy()),
            "mass": (("particle",), sim.mass.copy()),
            "moment_of_inertia": (("particle",), sim.inertia.copy()),
            "cell": (mat3, sim.h.copy()),
            "cell_velocity_gradient": (mat3, sim.vgrad.copy()),
            "reference_cell": (mat3, sim.h_ref.copy()),
            "pair_i": (("pair",), rows),
            "pair_j": (("pair",), sim.col.astype(np.int32)),
            "pair_shear_force": (("pair", "xyz"), sim.hist[:, :3].copy()),
            "pair_rolling_moment": (("pair", "xyz"), sim.hist[:, 3:].copy()),
            "build_fractional_position": (("particle", "xyz"), sim.s_build.copy()),
            "build_cell": (mat3, sim.h_build.copy()),
            "step": ((), np.int64(sim.step)),
            "time": ((), np.float64(sim.clock[T_TIME])),
            "dt": ((), np.float64(sim.clock[T_DT])),
        },
        attrs={"kind": "sample", "n_particles": int(n), "seed": int(seed),
               "config": json.dumps(config, sort_keys=True), "controller_state": json.dumps(state),
               "stage": stage, "void_ratio": void_ratio(sim), "p": float(sim.measure().p)},
    )
    if attrs:
        ds.attrs.update(attrs)
    return ds


def from_dataset(ds: xr.Dataset) -> Simulation:
    """Rebuild the Simulation stored in a sample Dataset (exact state)."""
    config = json.loads(ds.attrs["config"])
    state = json.loads(ds.attrs["controller_state"])
    sim = Simulation(ds["fractional_position"].values, ds["radius"].values, ds["cell"].values,
                     material_from_dict(config["material"]),
                     integration_from_dict(config["integration"]),
                     CellControl.from_dict(config["control"]),
                     v=ds["velocity"].values, w=ds["angular_velocity"].values)
    # masses are recomputed by the constructor from radius and density; keep the stored bits
    sim.mass = np.ascontiguousarray(ds["mass"].values, dtype=np.float64)
    sim.inertia = np.ascontiguousarray(ds["moment_of_inertia"].values, dtype=np.float64)
    sim.minv = 1.0 / sim.mass
    sim.iinv = 1.0 / sim.inertia
    sim.h_ref = np.array(ds["reference_cell"].values, dtype=np.float64)
    sim.vgrad = np.array(ds["cell_velocity_gradient"].values, dtype=np.float64)
    sim.vgrad_off = np.array(state["vgrad_off"], dtype=np.float64)
    sim.clock[T_TIME] = float(ds["time"].values)
    sim.clock[T_DT] = float(ds["dt"].values)
    sim.clock[T_Q] = state["last_q"]
    sim.clock[T_P] = state["last_p"]
    sim.clock[T_OM2] = state["last_omega2"]
    sim.istate[0] = int(ds["step"].values)
    sim.n_rebuilds = int(state["n_rebuilds"])
    pi = ds["pair_i"].values.astype(np.int64)
    n = sim.n_particles
    rowptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(rowptr, pi + 1, 1)
    sim.rowptr = np.cumsum(rowptr)
    sim.col = np.ascontiguousarray(ds["pair_j"].values, dtype=np.int32)
    sim.hist = np.ascontiguousarray(np.concatenate(
        [ds["pair_shear_force"].values, ds["pair_rolling_moment"].values], axis=1), dtype=np.float64)
    sim.s_build = np.ascontiguousarray(ds["build_fractional_position"].values, dtype=np.float64)
    sim.h_build = np.array(ds["build_cell"].values, dtype=np.float64)
    sim._derive_list_arrays()
    sim._list_valid = bool(state["list_valid"])
    sim._forces_valid = False
    return sim


def save_sample(sim: Simulation, path: str | os.PathLike, **kw) -> xr.Dataset:
    """Validate and write the sample file atomically (temp file + rename)."""
    return write_dataset(to_dataset(sim, **kw), path, "sample")


def load_sample(path: str | os.PathLike) -> tuple[Simulation, dict]:
    """(Simulation, global attributes) from a sample file; raises SchemaError if invalid."""
    ds = read_dataset(path, "sample")
    return from_dataset(ds), dict(ds.attrs)
