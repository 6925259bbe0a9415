"""Void ratio of a region of a walled specimen from the exact volume of each sphere inside it.

The region is an axis-aligned box inset from the walls; a sphere that crosses the region's faces
counts with the part of its volume inside (a measurement region of PFC counts the same way).  The
void ratio of a region of volume V holding solid volume V_s is e = V/V_s − 1.

The volume of a sphere inside a box is ∫ A(z) dz over the slices z of the sphere, A the area of the
slice's disk inside the box's rectangle, which has a closed form (:func:`disk_in_rectangle`); the
integral is taken by Gauss–Legendre quadrature on the pieces between the heights where the slice's
disk starts or stops crossing an edge or a corner of the rectangle, with a cosine substitution
that smooths the square-root ends of each piece.  Tested against the sphere, the spherical cap and
Monte Carlo (tests/physics/test_porosity.py); the quadrature error is below 1e-9 of a sphere's volume.
"""

from __future__ import annotations

import math

import numpy as np

from .kernels.libm import acos_each, asin_each
from .packing import cubes, elementwise

NODES = 24
"""Gauss–Legendre nodes per piece of a sphere's z-range."""


def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (ascending) and weights of the n-point Gauss–Legendre rule on [−1, 1], by Newton's method on
    the three-term recurrence of P_n (Abramowitz and Stegun 25.4.29-30) in plain floating point, so the
    rule is the same on every CPU (numpy's ``leggauss`` goes through LAPACK, whose kernels are the CPU's)."""
    x, w = np.empty(n), np.empty(n)
    for i in range(n):
        z = math.cos(math.pi * (i + 0.75) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, z
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * z * p1 - (k - 1) * p0) / k
            dp = n * (z * p1 - p0) / (z * z - 1.0)
            step = p1 / dp
            z -= step
            if abs(step) < 1e-16:
                break
        x[n - 1 - i], w[n - 1 - i] = z, 2.0 / ((1.0 - z * z) * dp * dp)
    return x, w


_X, _W = gauss_legendre(NODES)
_THETA = 0.5 * math.pi * (_X + 1.0)
"""The nodes mapped to θ ∈ [0, π] (the cosine substitution of :func:`sphere_in_box`)."""
_ONE_MINUS_COS, _SIN = 1.0 - elementwise(math.cos, _THETA), elementwise(math.sin, _THETA)


def _half_disk(c, rho):
    """Area of the part x ≥ c of a disk of radius ``rho`` centred at 0 (arrays broadcast)."""
    u = np.clip(c / np.where(rho > 0, rho, 1.0), -1.0, 1.0)
    return np.where(rho > 0, rho * rho * (acos_each(u) - u * np.sqrt(1.0 - u * u)), 0.0)


def _quadrant(a, b, rho):
    """Area of the part x ≥ a, y ≥ b of a disk of radius ``rho`` centred at 0, for a, b ≥ 0."""
    inside = a * a + b * b < rho * rho
    rr = rho * rho
    xm = np.sqrt(np.maximum(rr - b * b, 0.0))

    def prim(x):    # ∫ sqrt(ρ² − x²) dx
        s = np.sqrt(np.maximum(rr - x * x, 0.0))
        return 0.5 * (x * s + rr * asin_each(np.clip(x / np.where(rho > 0, rho, 1.0), -1.0, 1.0)))
    return np.where(inside, prim(xm) - prim(a) - b * (xm - a), 0.0)


def _corner(a, b, rho):
    """Area of the part x ≥ a, y ≥ b of a disk of radius ``rho`` centred at 0 (any signs)."""
    # reflect negative bounds: {x ≥ a} = all − {x < a}, and {x < a} mirrors to {x > −a}
    a_neg, b_neg = a < 0, b < 0
    aa, bb = np.abs(a), np.abs(b)
    q = _quadrant(aa, bb, rho)
    ha, hb = _half_disk(aa, rho), _half_disk(bb, rho)
    both = np.pi * rho * rho - ha - hb + q       # a < 0 and b < 0
    return np.where(a_neg & b_neg, both, np.where(a_neg, hb - q, np.where(b_neg, ha - q, q)))


def disk_in_rectangle(rho, x0, x1, y0, y1):
    """Area of a disk of radius ``rho`` centred at 0 inside [x0, x1] × [y0, y1] (arrays broadcast)."""
    return (_corner(x0, y0, rho) - _corner(x1, y0, rho) - _corner(x0, y1, rho) + _corner(x1, y1, rho))


def sphere_in_box(centres, radii, lo, hi) -> np.ndarray:
    """Volume (m³) of each sphere inside the box [lo, hi] (3-vectors, m): ``centres`` (N, 3), ``radii`` (N,)."""
    c = np.asarray(centres, float)
    r = np.asarray(radii, float)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    d_lo, d_hi = c - lo, hi - c                       # distances to the faces (negative: outside)
    full = np.all((d_lo >= r[:, None]) & (d_hi >= r[:, None]), axis=1)
    out_ = np.any((d_lo <= -r[:, None]) | (d_hi <= -r[:, None]), axis=1)
    vol = np.where(full, (4.0 / 3.0) * math.pi * cubes(r), 0.0)
    cut = np.flatnonzero(~full & ~out_)
    if cut.size == 0:
        return vol
    cc, rc = c[cut], r[cut]
    x0, x1 = lo[0] - cc[:, 0], hi[0] - cc[:, 0]       # the rectangle in the sphere's frame
    y0, y1 = lo[1] - cc[:, 1], hi[1] - cc[:, 1]
    z0 = np.maximum(lo[2] - cc[:, 2], -rc)
    z1 = np.minimum(hi[2] - cc[:, 2], rc)
    # heights where the slice's radius ρ(z) = sqrt(r² − z²) equals a distance to an edge or a corner
    dists = [np.abs(x0), np.abs(x1), np.abs(y0), np.abs(y1)]
    dists += [np.hypot(dx, dy) for dx in (x0, x1) for dy in (y0, y1)]
    breaks = [z0, z1]
    for d in dists:
        zb = np.sqrt(np.maximum(rc * rc - d * d, 0.0))
        for s in (zb, -zb):
            breaks.append(np.clip(s, z0, z1))
    zs = np.sort(np.stack(breaks, axis=1), axis=1)    # (M, K) piece ends
    a, b = zs[:, :-1], zs[:, 1:]
    # cosine substitution z = a + (b − a)(1 − cos θ)/2, θ ∈ [0, π], then Gauss–Legendre in θ
    wt = 0.5 * math.pi * _W
    z = a[..., None] + (b - a)[..., None] * 0.5 * _ONE_MINUS_COS
    jac = (b - a)[..., None] * 0.5 * _SIN
    rho = np.sqrt(np.maximum(rc[:, None, None] ** 2 - z * z, 0.0))
    area = disk_in_rectangle(rho, x0[:, None, None], x1[:, None, None], y0[:, None, None], y1[:, None, None])
    vol[cut] = np.sum(area * jac * wt, axis=(1, 2))
    return vol


def inset_box(sim, inset: float) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of the box inset by ``inset`` (m) from each wall of a walled ``sim``."""
    pos = sim.walls.pos
    return pos[0::2] + inset, pos[1::2] - inset


def region_void_ratio(sim, inset_d50: float) -> float:
    """Void ratio (1) of the region inset by ``inset_d50``·d50 from every wall, from the exact volume of
    the spheres inside it; NaN for a periodic cell or a region that vanishes."""
    if not sim.walls.active:
        return math.nan
    lo, hi = inset_box(sim, inset_d50 * sim.d50)
    if np.any(hi <= lo):
        return math.nan
    vs = float(np.sum(sphere_in_box(sim.positions, sim.radius, lo, hi)))
    return float(np.prod(hi - lo)) / vs - 1.0 if vs > 0 else math.nan


def void_ratio_profile(sim, shell_d50: float = 1.0, shells: int | None = None) -> np.ndarray:
    """Void ratio (1) of nested shells ``shell_d50``·d50 thick, from the walls inward: shell k lies
    between the boxes inset by k and k + 1 shell widths.  ``shells`` (default: as many as fit) fixes
    the length; shells that do not fit are NaN.  A periodic cell has no walls: ``shells`` NaNs (empty
    without ``shells``), so a campaign that grids the boundary keeps one shape per case."""
    if not sim.walls.active:
        return np.full(0 if shells is None else int(shells), np.nan)
    w = shell_d50 * sim.d50
    fit = int(np.floor(float(np.min(sim.box_lengths)) / (2.0 * w)))
    n = fit if shells is None else int(shells)
    out = np.full(n, np.nan)
    x, r = sim.positions, sim.radius
    outer_v = outer_s = None
    for k in range(min(n, fit) + 1):
        lo, hi = inset_box(sim, k * w)
        if np.any(hi <= lo):
            v, s = 0.0, 0.0
        else:
            v, s = float(np.prod(hi - lo)), float(np.sum(sphere_in_box(x, r, lo, hi)))
        if k > 0 and k - 1 < n:
            dv, ds = outer_v - v, outer_s - s
            out[k - 1] = dv / ds - 1.0 if ds > 0 else math.nan
        outer_v, outer_s = v, s
    return out
