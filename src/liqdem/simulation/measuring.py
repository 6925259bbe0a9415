"""Forces and measurements of a Simulation's current state, without changing its history, and the
wall-clock time they take."""

from __future__ import annotations

import time

import numpy as np

from ..kernels.contact import pack_particles, pair_forces
from ..kernels.walls import reduce_wall_blocks, wall_forces
from ..tables import PairTable


class Measuring:
    """Mixin of :class:`~liqdem.simulation.Simulation`: pair forces for measurement, the pair table, and
    :meth:`measure` / :meth:`load_state` (:mod:`liqdem.measure`), timed."""

    def refresh_forces(self):
        """Evaluate pair forces at the current state without changing the history (for measurement)."""
        self._ensure_list()
        if self._forces_valid:
            return
        pack_particles(self.particles, self.scratch.pk)
        pair_forces(self.scratch, self.cell, self.pairs._replace(hist=self.pairs.hist.copy()), 0.0,
                    self.contact_params)
        wl = self.walls
        if wl.active:
            nb = wall_forces(self.particles, wl._replace(hist=wl.hist.copy(), touch=wl.touch.copy()),
                             self.contact_params, wl.friction, 0.0)
            reduce_wall_blocks(wl.bsum, nb, wl.sums)
        self._forces_valid = True

    def pair_table(self) -> PairTable:
        """Every pair of the neighbour list with its forces and history at the current state (copies)."""
        self.refresh_forces()
        pl, sc = self.pairs, self.scratch
        i = np.repeat(np.arange(self.n_particles, dtype=np.int64), np.diff(pl.rowptr))
        return PairTable(i=i, j=pl.col.astype(np.int64), touching=sc.pfn > 0.0, normal_force=sc.pfn.copy(),
                         force_on_i=sc.pf[:, 0:3].copy(), torque_on_i=sc.pf[:, 3:6].copy(),
                         torque_on_j=sc.pf[:, 6:9].copy(), shear_force=pl.hist[:, 0:3].copy(),
                         rolling_moment=pl.hist[:, 3:6].copy(), sliding=(sc.pst & 1) != 0,
                         rolling_at_limit=(sc.pst & 2) != 0)

    def measure(self):
        """All measurements of :class:`liqdem.measure.Measurements` for the current state."""
        from ..measure import measure
        return self._timed_measurement(measure)

    def load_state(self):
        """p', q and the strains of the current state (:class:`liqdem.measure.LoadState`): what the test
        loops decide on, equal bit for bit to the same fields of :meth:`measure`, at a small part of its cost."""
        from ..measure import load_state
        return self._timed_measurement(load_state)

    def _timed_measurement(self, fn):
        t0, nl0 = time.perf_counter(), self.timings.neighbour_list
        try:
            return fn(self)
        finally:  # a rebuild triggered by the measurement counts as neighbour_list only
            self.timings.measurement += time.perf_counter() - t0 - (self.timings.neighbour_list - nl0)
