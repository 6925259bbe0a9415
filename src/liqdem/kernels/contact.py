"""Pair kernel: simplified Hertz–Mindlin (PFC3D 4.0) with rolling resistance.

For a pair (i, j) of the half neighbour list with branch d = x_j − x_i (minimum
image), distance ℓ = |d|, unit normal n = d/ℓ and overlap δ = R_i + R_j − ℓ > 0:

* R* = R_iR_j/(R_i+R_j), a = √(R*δ), E* = G/(1−ν)
* F_n = (4/3)·E*·√R*·δ^{3/2} = (4/3)·E*·a·δ                     (Hertz, compressive only)
* k_s = 4·G·a/(2−ν)                                             (Mindlin tangent stiffness)
* F_s (on i): rotated onto the current tangent plane (projected, magnitude kept),
  F_s ← F_s − k_s·v_t·Δt, capped at |F_s| ≤ μ·F_n (no rescaling when F_n drops, as PFC 4.0)
* rolling: ω_r = (ω_i − ω_j)_⊥n, M_r ← M_r − k_r·ω_r·Δt with k_r = J_n·k_s·R_r²,
  capped at |M_r| ≤ L_r·F_n (L_r = μ_r·a, μ_r·R* or a fixed length)

Sources: PFC3D 4.0 Hertz model as given in physics.md §2 (Mechanics of Asphalt §9.2.2.2),
Iwashita & Oda (1998) and Ai et al. (2011) for the rolling spring.

Per-pair outputs (consumed by the particle kernel): ``pf[p, 0:3]`` the total force on i (N),
``pf[p, 3:6]`` the torque on i and ``pf[p, 6:9]`` the torque on j (N m); force on j is −pf[p,0:3].
``pfn[p]`` = F_n (N, 0 when open); ``pst[p]`` bit 0 = sliding, bit 1 = rolling at its limit.
History ``hist[p, 0:3]`` = F_s (N), ``hist[p, 3:6]`` = M_r (N m); zeroed when the contact opens.

Blocks of ``BLOCK`` consecutive pairs are processed serially inside and in parallel across,
and reduce into ``bsum[b]`` = (Σ −F_x d_x, Σ −F_y d_y, Σ −F_z d_z, max ω², worst overlap ratio, pair)
so every result is independent of the thread count.
"""

import math

import numpy as np
from numba import njit, prange

BLOCK = 2048
NB = 6  # columns of bsum

LEVER_CONTACT_RADIUS, LEVER_RADIUS, LEVER_LENGTH = 0, 1, 2
RADIUS_RI_RJ, RADIUS_R_STAR, RADIUS_R_TILDE = 0, 1, 2


@njit(cache=True, inline="always")
def _matvec(h, a0, a1, a2):
    return (h[0, 0] * a0 + h[0, 1] * a1 + h[0, 2] * a2,
            h[1, 0] * a0 + h[1, 1] * a1 + h[1, 2] * a2,
            h[2, 0] * a0 + h[2, 1] * a1 + h[2, 2] * a2)


@njit(cache=True, inline="always")
def branch(s, h, i, j):
    """Minimum-image branch vector d = x_j − x_i (m) from fractional positions s (N, 3)."""
    d0 = s[j, 0] - s[i, 0]
    d1 = s[j, 1] - s[i, 1]
    d2 = s[j, 2] - s[i, 2]
    d0 -= np.rint(d0)
    d1 -= np.rint(d1)
    d2 -= np.rint(d2)
    return _matvec(h, d0, d1, d2)


# fastmath: contraction into FMA and reciprocal approximations only; never "nnan"/"ninf", so the
# non-finite checks downstream stay meaningful (results stay deterministic: the code is fixed).
FAST = {"contract", "arcp"}


@njit(cache=True, parallel=True, fastmath=FAST, error_model="numpy")
def pair_forces(s, v, w, r, minv, iinv, h, vgrad, rowptr, col, hist, pf, pfn, pst, bsum,
                dt, estar, shear_mod, poisson, mu, jn, mu_r, lever_mode, lever_len, radius_mode):
    """Compute all pair forces and update the contact history (one time step).

    Shapes: s, v, w (N, 3); r, minv, iinv (N,); h, vgrad (3, 3); rowptr (N+1,) int64;
    col (M,) int32; hist (M, 6); pf (M, 9); pfn (M,); pst (M,) int8; bsum (nblocks, NB).
    ``vgrad`` is the cell velocity gradient L = ḣ·h⁻¹ (s-1); ``dt`` in s.
    """
    n = r.shape[0]
    m = col.shape[0]
    nblocks = (m + BLOCK - 1) // BLOCK
    ks_fac = 4.0 * shear_mod / (2.0 - poisson)
    # rows of each pair are found by walking rowptr; precompute the first row of each block
    for b in prange(nblocks):
        p0 = b * BLOCK
        p1 = min(m, p0 + BLOCK)
        # row containing p0: binary search in rowptr
        lo = 0
        hi = n
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if rowptr[mid] <= p0:
                lo = mid
            else:
                hi = mid
        i = lo
        sxx = 0.0
        syy = 0.0
        szz = 0.0
        om2 = 0.0
        worst = 0.0
        worst_p = -1.0
        for p in range(p0, p1):
            while rowptr[i + 1] <= p:
                i += 1
            j = np.int64(col[p])
            d0, d1, d2 = branch(s, h, i, j)
            dist2 = d0 * d0 + d1 * d1 + d2 * d2
            rsum = r[i] + r[j]
            if dist2 >= rsum * rsum:
                for k in range(6):
                    hist[p, k] = 0.0
                for k in range(9):
                    pf[p, k] = 0.0
                pfn[p] = 0.0
                pst[p] = 0
                continue
            dist = math.sqrt(dist2)
            n0 = d0 / dist
            n1 = d1 / dist
            n2 = d2 / dist
            delta = rsum - dist
            rstar = r[i] * r[j] / rsum
            a = math.sqrt(rstar * delta)
            fn = (4.0 / 3.0) * estar * a * delta
            ks = ks_fac * a
            li = r[i] - 0.5 * delta
            lj = r[j] - 0.5 * delta
            # relative velocity of i's contact point with respect to j's (affine field included)
            ld0, ld1, ld2 = _matvec(vgrad, d0, d1, d2)
            # omega_i x (li n) + omega_j x (lj n)
            c0 = li * w[i, 0] + lj * w[j, 0]
            c1 = li * w[i, 1] + lj * w[j, 1]
            c2 = li * w[i, 2] + lj * w[j, 2]
            vr0 = v[i, 0] - v[j, 0] - ld0 + (c1 * n2 - c2 * n1)
            vr1 = v[i, 1] - v[j, 1] - ld1 + (c2 * n0 - c0 * n2)
            vr2 = v[i, 2] - v[j, 2] - ld2 + (c0 * n1 - c1 * n0)
            vn = vr0 * n0 + vr1 * n1 + vr2 * n2
            vt0 = vr0 - vn * n0
            vt1 = vr1 - vn * n1
            vt2 = vr2 - vn * n2
            # rotate the stored shear force onto the current tangent plane, keeping its magnitude
            f0 = hist[p, 0]
            f1 = hist[p, 1]
            f2 = hist[p, 2]
            old2 = f0 * f0 + f1 * f1 + f2 * f2
            if old2 > 0.0:
                fdn = f0 * n0 + f1 * n1 + f2 * n2
                f0 -= fdn * n0
                f1 -= fdn * n1
                f2 -= fdn * n2
                new2 = f0 * f0 + f1 * f1 + f2 * f2
                if new2 > 0.0:
                    sc = math.sqrt(old2 / new2)
                    f0 *= sc
                    f1 *= sc
                    f2 *= sc
            f0 -= ks * vt0 * dt
            f1 -= ks * vt1 * dt
            f2 -= ks * vt2 * dt
            status = 0
            fs2 = f0 * f0 + f1 * f1 + f2 * f2
            fmax = mu * fn
            if fs2 > fmax * fmax:
                sc = fmax / math.sqrt(fs2)
                f0 *= sc
                f1 *= sc
                f2 *= sc
                status = 1
            hist[p, 0] = f0
            hist[p, 1] = f1
            hist[p, 2] = f2
            # torques of the shear force: t_i = li n x Fs, t_j = lj n x Fs
            x0 = n1 * f2 - n2 * f1
            x1 = n2 * f0 - n0 * f2
            x2 = n0 * f1 - n1 * f0
            ti0 = li * x0
            ti1 = li * x1
            ti2 = li * x2
            tj0 = lj * x0
            tj1 = lj * x1
            tj2 = lj * x2
            om2_p = 2.0 * estar * a * (minv[i] + minv[j])  # tangent normal stiffness dF_n/dδ = 2E*a
            om2_t = ks * (minv[i] + minv[j] + li * li * iinv[i] + lj * lj * iinv[j])
            if om2_t > om2_p:
                om2_p = om2_t
            if jn > 0.0:
                if radius_mode == RADIUS_RI_RJ:
                    rr2 = r[i] * r[j]
                elif radius_mode == RADIUS_R_STAR:
                    rr2 = rstar * rstar
                else:
                    rr2 = 4.0 * rstar * rstar
                kr = jn * ks * rr2
                om2_r = kr * (iinv[i] + iinv[j])
                if om2_r > om2_p:
                    om2_p = om2_r
                wr0 = w[i, 0] - w[j, 0]
                wr1 = w[i, 1] - w[j, 1]
                wr2 = w[i, 2] - w[j, 2]
                wn = wr0 * n0 + wr1 * n1 + wr2 * n2
                wr0 -= wn * n0
                wr1 -= wn * n1
                wr2 -= wn * n2
                m0 = hist[p, 3]
                m1 = hist[p, 4]
                m2 = hist[p, 5]
                old2 = m0 * m0 + m1 * m1 + m2 * m2
                if old2 > 0.0:
                    mdn = m0 * n0 + m1 * n1 + m2 * n2
                    m0 -= mdn * n0
                    m1 -= mdn * n1
                    m2 -= mdn * n2
                    new2 = m0 * m0 + m1 * m1 + m2 * m2
                    if new2 > 0.0:
                        sc = math.sqrt(old2 / new2)
                        m0 *= sc
                        m1 *= sc
                        m2 *= sc
                m0 -= kr * wr0 * dt
                m1 -= kr * wr1 * dt
                m2 -= kr * wr2 * dt
                if lever_mode == LEVER_CONTACT_RADIUS:
                    mmax = mu_r * a * fn
                elif lever_mode == LEVER_RADIUS:
                    mmax = mu_r * rstar * fn
                else:
                    mmax = lever_len * fn
                mr2 = m0 * m0 + m1 * m1 + m2 * m2
                if mr2 > mmax * mmax:
                    sc = mmax / math.sqrt(mr2)
                    m0 *= sc
                    m1 *= sc
                    m2 *= sc
                    status |= 2
                hist[p, 3] = m0
                hist[p, 4] = m1
                hist[p, 5] = m2
                ti0 += m0
                ti1 += m1
                ti2 += m2
                tj0 -= m0
                tj1 -= m1
                tj2 -= m2
            # total force on i: repulsion along -n plus the shear force
            fx = -fn * n0 + f0
            fy = -fn * n1 + f1
            fz = -fn * n2 + f2
            pf[p, 0] = fx
            pf[p, 1] = fy
            pf[p, 2] = fz
            pf[p, 3] = ti0
            pf[p, 4] = ti1
            pf[p, 5] = ti2
            pf[p, 6] = tj0
            pf[p, 7] = tj1
            pf[p, 8] = tj2
            pfn[p] = fn
            pst[p] = status
            sxx -= fx * d0
            syy -= fy * d1
            szz -= fz * d2
            if om2_p > om2:
                om2 = om2_p
            ratio = delta / min(r[i], r[j])
            if ratio > worst:
                worst = ratio
                worst_p = p
        bsum[b, 0] = sxx
        bsum[b, 1] = syy
        bsum[b, 2] = szz
        bsum[b, 3] = om2
        bsum[b, 4] = worst
        bsum[b, 5] = worst_p
    return nblocks
