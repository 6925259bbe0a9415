"""Ball–wall contacts of a box of six rigid planar walls (the wall-bounded specimen, as PFC builds one).

The walls are axis-aligned planes inside a fixed, larger periodic cell that only serves the
neighbour search (its images are farther apart than any cutoff, so no pair crosses it).  Wall
``w`` = 2k + side bounds axis k (x, y, z): side 0 is the low wall at ``pos[w]`` with inward normal
+e_k, side 1 the high wall with inward normal −e_k.  Particles move only through contacts.

Contact rule (PFC3D 4.0 Hertz model, ball–wall; the book's model chapter, *Walls*): the wall is
replaced by an identical ball mirrored about the wall plane, so the ball–ball law applies with
R̃ = R_ball and the overlap U = 2δ, δ = R − d the ball–wall overlap (d the distance of the centre
from the plane).  With R* = R/2 this is, per ball–wall overlap δ and a = √(Rδ):

* F_n = (4/3)·E*·√(R/2)·(2δ)^{3/2} = (8/3)·E*·a·δ — the Hertz solution of an elastic sphere on a
  rigid plane (E*_wall = 2G/(1−ν));
* k_s = 8·G·a/(2−ν) per unit relative tangential displacement of ball and wall (the mirror ball
  moves by the opposite amount, the pair's k_s = 4Ga/(2−ν) acts on twice it);
* F_s incremental with the Coulomb cap |F_s| ≤ μ_w·F_n (μ_w = 0: frictionless walls, the default);
  no rolling resistance at walls; contact point on the wall plane, lever arm l = R − δ.
"""

import math

import numpy as np
from numba import njit, prange

from .contact_law import FAST, _spring
from .integrate import PBLOCK

N_WALLS = 6
# columns of Walls.bsum (per particle block)
WB_FORCE = 0      # 6: Σ F_n on each wall's contacts (N)
WB_KN = 6         # 6: Σ dF_n/dδ of each wall's contacts (N m-1), for the PFC servo gain
WB_COUNT = 12     # 6: number of contacts of each wall
WB_OM2 = 18       # max ω² of the ball–wall contacts (s-2)
WB_LW = 19        # 3: Love–Weber diagonal of the wall contacts Σ F_n·l·n_k² (N m)
WB_RATIO = 22     # worst δ/R
NWB = 23


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def wall_law(dist, r, u0, u1, u2, h0, h1, h2, n0, n1, n2, estar, ks_fac, mu_w, dt, minv, iinv):
    """One ball–wall contact, branch-free.  ``dist`` distance of the centre from the plane (m), ``r`` the
    radius (m), ``n`` the inward wall normal, ``u`` the velocity of the contact point (m s-1; the wall
    moves along n only, so u's tangential part is the relative one), ``h`` the stored shear force (N),
    ``ks_fac`` = 4G/(2−ν), ``minv``, ``iinv`` the ball's 1/m, 1/I.

    Returns (F_n, new F_s (3), tangent normal stiffness dF_n/dδ, ω² of the stiffest mode, lever arm l,
    δ/R, sliding); F_n, F_s and ω² are zero when the ball does not touch.
    """
    touch = dist < r
    delta = r - dist if touch else 0.0
    a = math.sqrt(r * delta)
    fn = (8.0 / 3.0) * estar * a * delta
    ks = 2.0 * ks_fac * a
    lever = r - delta
    un = u0 * n0 + u1 * n1 + u2 * n2
    f0, f1, f2, slide = _spring(h0, h1, h2, n0, n1, n2, u0, u1, u2, un, ks * dt, mu_w * fn, touch)
    kn = 4.0 * estar * a
    om2 = max(kn * minv, ks * (minv + lever * lever * iinv))
    return fn, f0, f1, f2, kn, (om2 if touch else 0.0), lever, delta / r, slide and touch


@njit(cache=True, parallel=True, fastmath=FAST, error_model="numpy")
def wall_forces(pa, wl, cp, mu_w, dt):
    """Forces of the six walls on every particle; per-block sums for the walls and the controller.

    ``pa`` Particles (Cartesian positions x = h·s with the fixed container cell ``wl.h``),
    ``wl`` :class:`~liqdem.kernels.state.Walls` (reads ``pos``; updates ``hist`` and ``touch``; writes
    ``force`` (N, 6) = force (N) and torque (N m) on each particle, and ``bsum``; a particle with
    ``touch`` 0 that touches no wall is skipped, its zero rows left as they are), ``cp`` ContactParams
    (E*, G, ν of the grains), ``mu_w`` wall friction (1), ``dt`` (s).  Returns the number of blocks.
    """
    s, v, w, r, minv, iinv = pa.s, pa.v, pa.w, pa.radius, pa.minv, pa.iinv
    h, pos, hist, force, touch, bsum = wl.h, wl.pos, wl.hist, wl.force, wl.touch, wl.bsum
    ks_fac = 4.0 * cp.shear_modulus / (2.0 - cp.poisson)
    estar = cp.estar
    n = r.shape[0]
    nb = (n + PBLOCK - 1) // PBLOCK
    for b in prange(nb):
        for c in range(NWB):
            bsum[b, c] = 0.0
        for i in range(b * PBLOCK, min(n, (b + 1) * PBLOCK)):
            x0 = h[0, 0] * s[i, 0] + h[0, 1] * s[i, 1] + h[0, 2] * s[i, 2]
            x1 = h[1, 0] * s[i, 0] + h[1, 1] * s[i, 1] + h[1, 2] * s[i, 2]
            x2 = h[2, 0] * s[i, 0] + h[2, 1] * s[i, 1] + h[2, 2] * s[i, 2]
            # most particles touch no wall now and touched none at the last evaluation: their rows of
            # hist and force are zero already (the invariant of ``touch``), so there is nothing to do
            ri = r[i]
            if (touch[i] == 0 and x0 - pos[0] >= ri and pos[1] - x0 >= ri and x1 - pos[2] >= ri
                    and pos[3] - x1 >= ri and x2 - pos[4] >= ri and pos[5] - x2 >= ri):
                continue
            any_touch = False
            fx0 = fx1 = fx2 = 0.0
            tq0 = tq1 = tq2 = 0.0
            for wi in range(N_WALLS):
                k = wi // 2
                sign = 1.0 if wi % 2 == 0 else -1.0          # inward normal ±e_k
                n0 = sign if k == 0 else 0.0
                n1 = sign if k == 1 else 0.0
                n2 = sign if k == 2 else 0.0
                xk = x0 if k == 0 else (x1 if k == 1 else x2)
                dist = sign * (xk - pos[wi])
                if dist >= r[i]:  # not touching (most particles, most walls): no force, no history
                    hist[i, wi, 0] = 0.0
                    hist[i, wi, 1] = 0.0
                    hist[i, wi, 2] = 0.0
                    continue
                # velocity of the contact point, at −l·n from the centre
                lev = min(r[i], dist)
                c0 = -lev * n0
                c1 = -lev * n1
                c2 = -lev * n2
                u0 = v[i, 0] + (w[i, 1] * c2 - w[i, 2] * c1)
                u1 = v[i, 1] + (w[i, 2] * c0 - w[i, 0] * c2)
                u2 = v[i, 2] + (w[i, 0] * c1 - w[i, 1] * c0)
                fn, f0, f1, f2, kn, om2, lever, ratio, slide = wall_law(
                    dist, r[i], u0, u1, u2, hist[i, wi, 0], hist[i, wi, 1], hist[i, wi, 2],
                    n0, n1, n2, estar, ks_fac, mu_w, dt, minv[i], iinv[i])
                hist[i, wi, 0] = f0
                hist[i, wi, 1] = f1
                hist[i, wi, 2] = f2
                if fn > 0.0:
                    any_touch = True
                    fx0 += fn * n0 + f0
                    fx1 += fn * n1 + f1
                    fx2 += fn * n2 + f2
                    # torque of F_s applied at −l·n: (−l n) × F_s
                    tq0 -= lever * (n1 * f2 - n2 * f1)
                    tq1 -= lever * (n2 * f0 - n0 * f2)
                    tq2 -= lever * (n0 * f1 - n1 * f0)
                    bsum[b, WB_FORCE + wi] += fn
                    bsum[b, WB_KN + wi] += kn
                    bsum[b, WB_COUNT + wi] += 1.0
                    bsum[b, WB_OM2] = max(bsum[b, WB_OM2], om2)
                    bsum[b, WB_LW + k] += fn * lever
                    bsum[b, WB_RATIO] = max(bsum[b, WB_RATIO], ratio)
            force[i, 0] = fx0
            force[i, 1] = fx1
            force[i, 2] = fx2
            force[i, 3] = tq0
            force[i, 4] = tq1
            force[i, 5] = tq2
            touch[i] = 1 if any_touch else 0
    return nb


@njit(cache=True)
def reduce_wall_blocks(bsum, nb, out):
    """Sum the per-block wall sums in block order into ``out`` (NWB,) (max for ω² and δ/R)."""
    for c in range(NWB):
        out[c] = 0.0
    for b in range(nb):
        for c in range(NWB):
            if c == WB_OM2 or c == WB_RATIO:
                out[c] = max(out[c], bsum[b, c])
            else:
                out[c] += bsum[b, c]


@njit(cache=True)
def box_lengths(pos, out):
    """Box edge lengths L_k = pos[2k+1] − pos[2k] (m) into ``out`` (3,)."""
    for k in range(3):
        out[k] = pos[2 * k + 1] - pos[2 * k]
