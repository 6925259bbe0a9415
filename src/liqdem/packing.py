"""Particle sizes and random loose clouds (the start of radius expansion).

PSD (paper Table 1: 0.150–0.212 mm, d50 = 0.172 mm).  A number-uniform PSD on that
range has a median of 0.181 mm, so it cannot honour d50.  We read d50 the way a
sieve analysis does — the *mass* median — and use the gradation curve that is linear
between the three stated points, by mass passing:

    (0.150 mm, 0 %), (0.172 mm, 50 %), (0.212 mm, 100 %).

Diameters are drawn from that mass distribution and thinned by (d_min/d)³ to turn it
into a number distribution, so the sample's mass median is d50 (up to sampling noise).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .params import ParameterError


def elementwise(fn, x) -> np.ndarray:
    """``fn`` (a function of the ``math`` module) of each element of ``x`` (float64, shape of ``x``): the C
    library's result, as numpy gives it on a CPU without AVX-512.  numpy's AVX-512 loops of ``power``,
    ``log``, ``arccos`` and ``arcsin`` round the last bit differently, which made the same seed give other
    bits on such a CPU; these paths use this instead (the book's appendix, "How this book was checked")."""
    a = np.asarray(x, dtype=np.float64)
    return np.fromiter(map(fn, a.ravel()), dtype=np.float64, count=a.size).reshape(a.shape)


def cubes(x) -> np.ndarray:
    """x³ of each element by the C library's ``pow`` (:func:`elementwise`)."""
    return elementwise(lambda v: math.pow(v, 3.0), x)


def logs(x) -> np.ndarray:
    """ln of each element by the C library's ``log`` (:func:`elementwise`)."""
    return elementwise(math.log, x)


def gradation_diameters(n: int, rng: np.random.Generator, d_min: float = 0.150e-3,
                        d50: float = 0.172e-3, d_max: float = 0.212e-3) -> np.ndarray:
    """``n`` diameters (m) whose mass-passing curve is linear through (d_min, 0), (d50, ½), (d_max, 1)."""
    if not (0 < d_min < d50 < d_max):
        raise ParameterError(f"PSD: need 0 < d_min < d50 < d_max, got {d_min}, {d50}, {d_max}")
    out = np.empty(0)
    while out.size < n:
        u = rng.random(2 * n)
        d = np.where(u < 0.5, d_min + (d50 - d_min) * (u / 0.5), d50 + (d_max - d50) * ((u - 0.5) / 0.5))
        keep = rng.random(2 * n) < cubes(d_min / d)
        out = np.concatenate([out, d[keep]])
    return out[:n]


def mass_median_diameter(d: np.ndarray) -> float:
    """Diameter below which half of the solid mass lies (m)."""
    order = np.argsort(d)
    ds = d[order]
    cm = np.cumsum(cubes(ds))
    return float(ds[np.searchsorted(cm, 0.5 * cm[-1])])


@njit(cache=True)
def _place(radii, box, gap, seed_pos, max_tries):
    """Random sequential addition in a cubic periodic box; cell grid for overlap checks."""
    n = radii.shape[0]
    rmax = radii.max()
    ng = max(1, int(box / (2.0 * rmax + gap)))
    cell = box / ng
    head = -np.ones(ng * ng * ng, dtype=np.int64)
    nxt = -np.ones(n, dtype=np.int64)
    pos = np.empty((n, 3))
    k = 0
    for i in range(n):
        placed = False
        for t in range(max_tries):
            x = seed_pos[k % seed_pos.shape[0]] * box
            k += 1
            ci = min(int(x[0] / cell), ng - 1)
            cj = min(int(x[1] / cell), ng - 1)
            ck = min(int(x[2] / cell), ng - 1)
            ok = True
            for a in range(-1, 2):
                for b in range(-1, 2):
                    for c in range(-1, 2):
                        q = (((ci + a) % ng) * ng + (cj + b) % ng) * ng + (ck + c) % ng
                        j = head[q]
                        while j >= 0:
                            dd = 0.0
                            for e in range(3):
                                u = pos[j, e] - x[e]
                                u -= box * np.rint(u / box)
                                dd += u * u
                            lim = radii[i] + radii[j] + gap
                            if dd < lim * lim:
                                ok = False
                                break
                            j = nxt[j]
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                pos[i] = x
                q = (ci * ng + cj) * ng + ck
                nxt[i] = head[q]
                head[q] = i
                placed = True
                break
        if not placed:
            return pos, i
    return pos, n


def random_cloud(radii: np.ndarray, solid_fraction: float, seed: int, shrink: float = 0.5):
    """Place spheres of ``radii·shrink`` without overlap in a cube sized so that the full radii
    would fill ``solid_fraction`` of it.

    Returns (positions (N, 3) m, cell (3, 3) m).  Deterministic in ``seed``.
    """
    if not (0 < solid_fraction < 0.74):
        raise ParameterError(f"random_cloud: solid_fraction = {solid_fraction} must be in (0, 0.74)")
    if not (0 < shrink <= 1):
        raise ParameterError(f"random_cloud: shrink = {shrink} must be in (0, 1]")
    radii = np.asarray(radii, dtype=np.float64)
    vs = (4.0 / 3.0) * math.pi * np.sum(cubes(radii))
    box = (vs / solid_fraction) ** (1.0 / 3.0)
    rng = np.random.default_rng(seed)
    trial = rng.random((200 * radii.size + 1000, 3))
    # place large particles first, as sequential addition of small ones is easier
    order = np.argsort(-radii, kind="stable")
    pos, placed = _place(radii[order] * shrink, box, 0.0, trial, 200)
    if placed < radii.size:
        raise ParameterError(f"random_cloud: could only place {placed} of {radii.size} particles; "
                             f"lower solid_fraction or shrink")
    out = np.empty_like(pos)
    out[order] = pos
    return out, np.eye(3) * box


def spatial_order(positions: np.ndarray, cell: np.ndarray, cells_per_side: int = 16) -> np.ndarray:
    """A permutation sorting particles by a coarse cell index (memory locality for the kernels)."""
    from .kernels.sums import cell_inverse, rows_times_transpose
    s = rows_times_transpose(np.ascontiguousarray(positions, dtype=np.float64), cell_inverse(cell))
    s -= np.floor(s)
    c = np.minimum((s * cells_per_side).astype(np.int64), cells_per_side - 1)
    key = (c[:, 0] * cells_per_side + c[:, 1]) * cells_per_side + c[:, 2]
    return np.argsort(key, kind="stable")
