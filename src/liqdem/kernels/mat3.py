"""3×3 matrix helpers for the cell (numba's np.linalg would pull in SciPy's LAPACK)."""

import numpy as np
from numba import njit


@njit(cache=True)
def det3(a):
    """Determinant of a 3×3 matrix."""
    return (a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
            - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
            + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]))


@njit(cache=True)
def inv3(a):
    """Inverse of a 3×3 matrix by the adjugate (exact for diagonal matrices up to one rounding)."""
    out = np.empty((3, 3))
    out[0, 0] = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    out[0, 1] = a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]
    out[0, 2] = a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]
    out[1, 0] = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    out[1, 1] = a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]
    out[1, 2] = a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]
    out[2, 0] = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    out[2, 1] = a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]
    out[2, 2] = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    d = det3(a)
    for i in range(3):
        for j in range(3):
            out[i, j] /= d
    return out


@njit(cache=True)
def affine_bound(h, h_build, hinv):
    """‖(h − h_b)·h⁻¹‖_F: bounds |(h − h_b)·h⁻¹·d|/|d|, the change of a branch d by cell deformation."""
    acc = 0.0
    for i in range(3):
        for j in range(3):
            g = 0.0
            for k in range(3):
                g += (h[i, k] - h_build[i, k]) * hinv[k, j]
            acc += g * g
    return np.sqrt(acc)


@njit(cache=True, inline="always")
def build_displacement2(s, s_build, h_build, i):
    """|h_b·(s_i − s_b,i)|² (m²): particle i's displacement since the list build, in the build cell."""
    e0 = s[i, 0] - s_build[i, 0]
    e1 = s[i, 1] - s_build[i, 1]
    e2 = s[i, 2] - s_build[i, 2]
    x0 = h_build[0, 0] * e0 + h_build[0, 1] * e1 + h_build[0, 2] * e2
    x1 = h_build[1, 0] * e0 + h_build[1, 1] * e1 + h_build[1, 2] * e2
    x2 = h_build[2, 0] * e0 + h_build[2, 1] * e1 + h_build[2, 2] * e2
    return x0 * x0 + x1 * x1 + x2 * x2
