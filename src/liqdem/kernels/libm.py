"""The C library's inverse trigonometric functions of each element of an array, compiled.

numpy's AVX-512 loops of ``arccos`` and ``arcsin`` round some last bits differently from the C library
(the book's appendix, "How this book was checked"), so the porosity's quadrature takes the C library's
values one element at a time.  Compiled without fast-math and without SVML, numba calls the same C
library functions as Python's ``math`` module: these give the bits of ``packing.elementwise(math.acos,
x)`` (tests/physics/test_porosity.py checks it) at compiled speed.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _arc_flat(x, sine):
    """arcsin (``sine`` True) or arccos of each element of the 1-D float64 array ``x``."""
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = math.asin(x[i]) if sine else math.acos(x[i])
    return out


def acos_each(x) -> np.ndarray:
    """arccos (rad) of each element of ``x`` (float64, any shape; values in [−1, 1]) by the C library."""
    a = np.ascontiguousarray(x, dtype=np.float64)
    return _arc_flat(a.ravel(), False).reshape(a.shape)


def asin_each(x) -> np.ndarray:
    """arcsin (rad) of each element of ``x`` (float64, any shape; values in [−1, 1]) by the C library."""
    a = np.ascontiguousarray(x, dtype=np.float64)
    return _arc_flat(a.ravel(), True).reshape(a.shape)
