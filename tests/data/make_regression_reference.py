"""Regenerate the frozen regression reference (run only when a change of results is intended).

    python tests/data/make_regression_reference.py

Writes ``tests/data/regression_reference.nc``: a small packing (N = 300, prepared once by the
paper's protocol and stored here as plain arrays, so later changes of the preparation do not move
it), then the contact forces, contact history, stress and particle state after
``REFERENCE_STEPS`` steps of a mixed stress/strain-controlled loading with friction and rolling
resistance at a fixed time step.  ``tests/physics/test_regression.py`` runs the same steps and
compares.  Commit the new file together with the change that made it, and say why in the message.
"""

from pathlib import Path

import numba
import numpy as np
import xarray as xr

HERE = Path(__file__).resolve().parent
START = HERE / "regression_start.nc"
REFERENCE = HERE / "regression_reference.nc"
REFERENCE_STEPS = 400


def make_start():
    """The start packing: N = 300 prepared at 100 kPa (μ_prep 0.12), velocities kept (not at rest)."""
    from liqdem.params import Integration, Material
    from liqdem.protocols.preparation import PreparationConfig, prepare

    cfg = PreparationConfig(n_particles=300, mu_prep=0.12, servo_gain=50.0)
    sim = prepare(cfg, Material(), Integration(), seed=11).sim
    ds = xr.Dataset({"position": (("particle", "xyz"), sim.positions),
                     "radius": (("particle",), sim.radius.copy()),
                     "velocity": (("particle", "xyz"), sim.v.copy()),
                     "angular_velocity": (("particle", "xyz"), sim.w.copy()),
                     "cell": (("xyz", "xyz_col"), sim.h.copy())},
                    attrs={"note": "start packing of the frozen regression test; see make_regression_reference.py"})
    ds.to_netcdf(START)


def start_simulation():
    """The reference run's Simulation at step 0 (shared with the test)."""
    from liqdem.control import AxisControl, CellControl
    from liqdem.params import Integration, Material
    from liqdem.simulation import Simulation

    with xr.open_dataset(START) as ds:
        ds = ds.load()
    control = CellControl(x=AxisControl.stress(110e3, gain=50.0, max_rate=5.0),
                          y=AxisControl.isochoric(), z=AxisControl.strain_rate(2.0))
    sim = Simulation.from_packing(ds["position"].values, ds["radius"].values, ds["cell"].values,
                                  Material(friction=0.32), Integration(dt=6.0e-8), control)
    sim.v[:] = ds["velocity"].values
    sim.w[:] = ds["angular_velocity"].values
    return sim


def _kernel_flags(sim, c):
    t = sim.pair_table()
    return (t.sliding[c["pair"]].astype(np.int8) | (t.rolling_at_limit[c["pair"]].astype(np.int8) << 1))


def state_after_steps(sim, steps=REFERENCE_STEPS) -> xr.Dataset:
    """Run ``steps`` steps and collect what the reference compares (touching contacts sorted by (i, j))."""
    from liqdem.measure import contact_arrays, stress_tensor

    sim.run(steps)
    c = contact_arrays(sim)
    order = np.lexsort((c["j"], c["i"]))
    return xr.Dataset({
        "contact_i": (("contact",), c["i"][order].astype(np.int32)),
        "contact_j": (("contact",), c["j"][order].astype(np.int32)),
        "normal_force": (("contact",), c["fn"][order]),
        "force_on_i": (("contact", "xyz"), c["force_i"][order]),
        "shear_force": (("contact", "xyz"), c["ft"][order]),
        "rolling_moment": (("contact", "xyz"), c["mr"][order]),
        # the pair kernel's own flags (cap reached at this step): bit 0 sliding, bit 1 rolling
        "contact_status": (("contact",), _kernel_flags(sim, c)[order]),
        "stress": (("xyz", "xyz_col"), stress_tensor(sim, c)),
        "position": (("particle", "xyz"), sim.positions),
        "velocity": (("particle", "xyz"), sim.v.copy()),
        "angular_velocity": (("particle", "xyz"), sim.w.copy()),
        "cell": (("xyz", "xyz_col"), sim.h.copy()),
    }, attrs={"steps": int(steps), "dt": sim.dt, "cpu": host_cpu()})


def host_cpu() -> str:
    """The CPU the compiled kernels target (LLVM's name and feature string): runs on the same CPU and
    compiler are bit-identical, so the test compares exactly there."""
    from numba.core.codegen import CPUCodegen  # noqa: F401 (initialises LLVM's native target)
    import llvmlite.binding as ll
    return f"{ll.get_host_cpu_name()} {ll.get_host_cpu_features().flatten()}"


if __name__ == "__main__":
    numba.set_num_threads(1)
    if not START.exists():
        make_start()
    ref = state_after_steps(start_simulation())
    ref.to_netcdf(REFERENCE)
    print(f"{REFERENCE}: {ref.sizes['contact']} contacts after {ref.attrs['steps']} steps")
