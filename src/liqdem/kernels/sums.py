"""Matrix products of the measurements, compiled with a fixed summation order (no BLAS).

numpy hands ``a.T @ b`` to OpenBLAS, whose kernels are chosen by CPU (Haswell, SkylakeX, Zen, ...) and sum
in orders of their own, so the last bits of a Love–Weber stress followed the machine and the import
order (the pin of ``liqdem.BLAS_CORE`` applied only when liqdem was imported before numpy).  These loops
add the terms in index order, one multiply and one add at a time (numba compiles without fast-math, so
without reassociation or fused multiply-adds): the same bits on every x86-64 CPU, whatever BLAS is loaded.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def outer_sum(a, b):
    """Σ_k a_k ⊗ b_k: the (3, 3) matrix Σ_k a[k, i]·b[k, j] of two (N, 3) arrays, summed in k order
    (``a.T @ b``)."""
    out = np.zeros((3, 3))
    for k in range(a.shape[0]):
        for i in range(3):
            for j in range(3):
                out[i, j] += a[k, i] * b[k, j]
    return out


@njit(cache=True)
def weighted_outer_sum(a, b, w):
    """Σ_k w_k·a_k ⊗ b_k for (N, 3) arrays ``a``, ``b`` and weights ``w`` (N,), in k order
    (``(a * w[:, None]).T @ b``, the weight applied to ``a`` first)."""
    out = np.zeros((3, 3))
    for k in range(a.shape[0]):
        for i in range(3):
            ai = a[k, i] * w[k]
            for j in range(3):
                out[i, j] += ai * b[k, j]
    return out


@njit(cache=True)
def rows_times_transpose(x, m):
    """x·mᵀ for x (N, 3) and m (3, 3): row k is m·x_k, each component summed in index order."""
    n = x.shape[0]
    out = np.empty((n, 3))
    for k in range(n):
        for i in range(3):
            out[k, i] = x[k, 0] * m[i, 0] + x[k, 1] * m[i, 1] + x[k, 2] * m[i, 2]
    return out


def cell_inverse(h) -> np.ndarray:
    """Inverse (3, 3) of a cell matrix: 1/h_ii on the diagonal of a diagonal cell (LAPACK's bits for it), the
    adjugate over the determinant otherwise (:func:`liqdem.kernels.mat3.inv3`)."""
    from .mat3 import inv3
    h = np.ascontiguousarray(h, dtype=np.float64)
    if np.count_nonzero(h - np.diag(np.diag(h))) == 0:
        return np.diag(1.0 / np.diag(h))
    return inv3(h)
