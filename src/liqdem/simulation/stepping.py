"""Running a Simulation: the time loop of :mod:`liqdem.kernels.stepper` in chunks, rebuilding the neighbour
list when the stepper asks, and turning blow-ups into :class:`NumericalInstability` errors."""

from __future__ import annotations

import time

import numpy as np

from ..kernels.control_law import STOP_KINDS
from ..kernels.integrate import PBLOCK
from ..kernels.state import I_RATIO, I_STEP, I_WHERE, ControlParams
from ..kernels.stepper import NONFINITE, OVERLAP, REBUILD, STOPPED, advance
from ..params import ParameterError
from .errors import NumericalInstability


class Stepping:
    """Mixin of :class:`~liqdem.simulation.Simulation`: :meth:`run`."""

    def run(self, nsteps: int, stop: tuple[str, float] | None = None) -> bool:
        """Advance ``nsteps`` steps, or fewer if ``stop`` = (kind, value) is met first.

        ``stop`` kinds (:data:`liqdem.kernels.control_law.STOP_KINDS`): "q_above", "q_below" (deviator, Pa),
        "axial_strain_above", "axial_strain_below" (compressive log strain of z), "p_below" (Pa).
        Returns True if the stop condition ended the run.  Raises
        :class:`NumericalInstability` with the step, particle ids and overlap on a blow-up.
        """
        nsteps = int(nsteps)
        if nsteps < 0:
            raise ParameterError(f"run: nsteps = {nsteps} must be ≥ 0")
        kind, value = (None, 0.0) if stop is None else stop
        if kind not in STOP_KINDS:
            raise ParameterError(f"run: stop kind {kind!r} is not one of {', '.join(k for k in STOP_KINDS if k)}")
        self._ensure_list()
        cp = self.contact_params
        sp = self._step_params()
        ctl = ControlParams(*self._packed_control, STOP_KINDS[kind], float(value))
        done = 0
        while done < nsteps:
            t0 = time.perf_counter()
            k, code = advance(nsteps - done, self.particles, self.cell, self.pairs, self.scratch, self.clock,
                              self.walls, cp, ctl, sp)
            self.timings.stepping += time.perf_counter() - t0
            done += k
            if k > 0:
                self._forces_valid = True
            if code == REBUILD:
                if done < nsteps:
                    self.rebuild()
                else:
                    self._list_valid = False
            elif code == STOPPED:
                return True
            elif code == OVERLAP:
                self._blowup_overlap()
            elif code == NONFINITE:
                self._blowup_nonfinite()
        return False

    def _blowup_overlap(self):
        info = self.scratch.info
        p = int(info[I_WHERE])
        if p < 0:
            raise NumericalInstability(
                f"step {int(info[I_STEP])}: runaway overlap of a particle with a wall: δ/R = {info[I_RATIO]:.3g} > "
                f"overlap_limit {self._integration.overlap_limit} (dt = {self.dt:.3e} s; reduce the wall speed)")
        i = int(np.searchsorted(self.pairs.rowptr, p, side="right") - 1)
        j = int(self.pairs.col[p])
        raise NumericalInstability(
            f"step {int(info[I_STEP])}: runaway overlap between particles {i} and {j}: "
            f"δ/min(R_i,R_j) = {info[I_RATIO]:.3g} > overlap_limit {self._integration.overlap_limit} "
            f"(dt = {self.dt:.3e} s; reduce the time step, --dt-fraction (Integration.dt_fraction), or the loading rate)")

    def _blowup_nonfinite(self):
        info = self.scratch.info
        b0 = int(info[I_WHERE])
        bad = [i for i in range(b0, min(self.n_particles, b0 + PBLOCK))
               if not (np.all(np.isfinite(self.s[i])) and np.all(np.isfinite(self.v[i]))
                       and np.all(np.isfinite(self.w[i])))]
        raise NumericalInstability(
            f"step {int(info[I_STEP])}: non-finite position or velocity of particles {bad[:10]} "
            f"(dt = {self.dt:.3e} s)")
