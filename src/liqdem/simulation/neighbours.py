"""The neighbour list of a Simulation: its rebuild with the contact history carried over, and the per-pair
scratch arrays of the force evaluation."""

from __future__ import annotations

import time

import numpy as np

from ..kernels import neighbors as nb
from ..kernels.contact import BLOCK, NB, PK
from ..kernels.integrate import PBLOCK
from ..kernels.state import PairList, Scratch
from .errors import NumericalInstability


class NeighbourList:
    """Mixin of :class:`~liqdem.simulation.Simulation`: the half neighbour list and its rebuilds."""

    def rebuild(self):
        """Wrap positions, rebuild the neighbour list and carry the contact history over."""
        t0 = time.perf_counter()
        nb.wrap_positions(self.s)
        try:
            rowptr, col = nb.build_list(self.s, self.radius, self.h, self.skin, self.cutoff_max)
        except ValueError as exc:
            raise NumericalInstability(
                f"step {self.step}: {exc} (cell widths {nb.perpendicular_widths(self.h)} m, "
                f"cutoff {self.cutoff_max:.3e} m): the sample is too small for periodic boundaries") from None
        old = self.pairs
        hist = np.zeros((col.shape[0], 6))
        nb.merge_history(old.rowptr, old.col, old.hist, rowptr, col, hist)
        self.set_pairs(rowptr, col, hist, self.s.copy(), self.h.copy())
        self.n_rebuilds += 1
        self._list_valid = True
        self.timings.neighbour_list += time.perf_counter() - t0

    def set_pairs(self, rowptr, col, hist, s_build, h_build):
        """Install a neighbour list with its history (rebuild, checkpoint restore); the pair outputs are
        reset to zero (an invariant the pair kernel relies on: see ``kernels/contact.py``)."""
        tptr, tidx = nb.transpose_index(rowptr, col, self.n_particles)
        self.pairs = PairList(rowptr, col, tptr, tidx, hist, s_build, h_build)
        self.scratch = self._new_scratch()
        self._forces_valid = False

    def _new_scratch(self) -> Scratch:
        m = self.pairs.col.shape[0]
        n = self.n_particles
        old = getattr(self, "scratch", None)
        pk = old.pk if old is not None and old.pk.shape[0] == n else np.zeros((n, PK))
        return Scratch(pk, np.zeros((m, 9)), np.zeros(m), np.zeros(m, dtype=np.int8),
                       np.zeros((max(1, (m + BLOCK - 1) // BLOCK), NB)),
                       np.zeros(((n + PBLOCK - 1) // PBLOCK, 2)), np.zeros(4))

    def _ensure_list(self):
        pl = self.pairs
        if not self._list_valid or nb.needs_rebuild(self.s, pl.s_build, self.h, pl.h_build,
                                                    self.skin, self.cutoff_max):
            self.rebuild()
