"""Run a simulation in chunks until a stage's criterion holds (shared by all protocols).

Decisions are taken only at absolute step numbers that are multiples of ``check_every``,
so a run resumed from a checkpoint taken at such a step makes the same decisions as
the uninterrupted one.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..control import CellControl
from ..ncio import raise_if_interrupted


@dataclass
class StageResult:
    """What one preparation or loading stage did."""

    name: str
    steps: int
    wall_s: float
    converged: bool
    p: float
    void_ratio: float
    unbalanced_force_ratio: float


def stress_converged(m, target: float, stress_tol: float, ufr_tol: float) -> bool:
    """All three normal stresses within ``stress_tol`` (relative) of ``target`` and UFR below ``ufr_tol``."""
    sig = np.diag(m.stress)
    return bool(np.all(np.abs(sig - target) <= stress_tol * target) and m.unbalanced_force_ratio <= ufr_tol)


def run_until(sim, name: str, done, max_steps: int, check_every: int = 200, progress=None) -> StageResult:
    """Advance ``sim`` until ``done(measurements)`` is true at a check, or ``max_steps`` are used.

    ``progress`` is an optional callable(steps_done, measurements) for progress bars.
    """
    t0 = time.perf_counter()
    start = sim.step
    m = sim.measure()
    ok = bool(done(m))
    while not ok and sim.step - start < max_steps:
        to_boundary = check_every - sim.step % check_every
        sim.run(to_boundary)
        raise_if_interrupted()
        m = sim.measure()
        ok = bool(done(m))
        if progress is not None:
            progress(sim.step - start, m)
    return StageResult(name, sim.step - start, time.perf_counter() - t0, ok, m.p, m.void_ratio,
                       m.unbalanced_force_ratio)


def isotropic(target: float, gain: float, max_rate: float) -> CellControl:
    return CellControl.isotropic_stress(target, gain, max_rate)
