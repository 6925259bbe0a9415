"""The Simulation object: state containers, parameters, control and the run loop.

Its parts, one module each: :mod:`.core` (the state and construction), :mod:`.parameters` (material,
integration, control, masses, the stiffest mode and the automatic step), :mod:`.views` (read-only views of
the state), :mod:`.neighbours` (the neighbour list), :mod:`.stepping` (:meth:`Simulation.run`) and
:mod:`.measuring` (forces and measurements of the current state, timed).

State (SI units, float64) lives in the named containers of :mod:`liqdem.kernels.state`:

* :attr:`Simulation.particles` – fractional positions ``s`` (N, 3) with Cartesian x = h·s,
  velocities ``v`` relative to the affine field of the cell (m s-1), angular velocities ``w``
  (rad s-1), radii (m), masses m = ρ·(4/3)πR³ and moments of inertia I = (2/5)mR² (times the
  density scale, if any) and their inverses;
* :attr:`Simulation.cell` – the cell matrix h (columns = cell vectors, m), its inverse, the
  velocity gradient L = ḣ·h⁻¹ (s-1) and the strain origin;
* :attr:`Simulation.pairs` – the half neighbour list with the per-pair contact history (shear
  force, rolling moment) and the state at its build;
* :attr:`Simulation.clock` – time, time step, step number and the controller's last readings;
* :attr:`Simulation.scratch` – the per-pair outputs of the last force evaluation (derived).

One step is described in :mod:`liqdem.kernels.stepper`; :meth:`Simulation.run` only
rebuilds the neighbour list when the stepper asks and turns blow-ups into
:class:`NumericalInstability` errors.  Everything is deterministic: the same
inputs give the same bits, for any thread count.
"""

from .core import Simulation
from .errors import NumericalInstability

__all__ = ["Simulation", "NumericalInstability"]
