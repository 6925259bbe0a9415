"""The contact law of one pair: simplified Hertz–Mindlin (PFC3D 4.0) with a rolling spring.

Formulas and their sources: the book's model chapter (``book/model.md``, sections *Contact law*
and *Damping and time integration*).  For a pair (i, j) with branch d = x_j − x_i (minimum
image), distance ℓ = |d|, unit normal n = d/ℓ and overlap δ = R_i + R_j − ℓ > 0:

* geometry: R* = R_iR_j/(R_i+R_j), a = √(R*δ), lever arms l_i = R_i − δ/2, l_j = R_j − δ/2;
* normal: F_n = (4/3)·E*·√R*·δ^{3/2} = (4/3)·E*·a·δ, compressive only;
* tangential: k_s = 4·G·a/(2−ν); the stored F_s is rotated onto the current tangent plane
  (projected, magnitude kept), F_s ← F_s − k_s·v_t·Δt, capped at |F_s| ≤ μ·F_n (no rescaling
  when F_n drops, as PFC 4.0);
* rolling: ω_r = (ω_i − ω_j)_⊥n, M_r ← M_r − k_r·ω_r·Δt with k_r = J_n·k_s·R_r², capped at
  |M_r| ≤ L_r·F_n (the named readings below: μ_r·a, μ_r·R*, a fixed length, μ_r·δ);
* stiffest mode (for the time step): ω² = max(2E*a·(1/m_i + 1/m_j),
  k_s·(1/m_i + 1/m_j + l_i²/I_i + l_j²/I_j), k_r·(1/I_i + 1/I_j)).

:func:`pair_law` is a pure, branch-free function of one pair (inline), so the pair kernel
(:mod:`liqdem.kernels.contact`) can call it over a block of lanes that LLVM vectorises;
:func:`stiffest_mode` is the ω² above, shared with the automatic time step.
"""

import math

import numpy as np
from numba import njit

LEVER_ARM_READINGS = {
    "contact_radius": "L_r = μ_r·a with a = √(R*δ) the Hertz contact radius",
    "radius": "L_r = μ_r·R* (the usual reading, R* = R_iR_j/(R_i+R_j))",
    "length": "L_r = a fixed length given by RollingResistance.length (m)",
    "overlap": "L_r = μ_r·δ with δ the overlap of the contact",
}
"""Readings of the rolling limit M_max = L_r·F_n, by name."""
LEVER_ARMS = tuple(LEVER_ARM_READINGS)
"""Names of :data:`LEVER_ARM_READINGS`; a reading's code in the kernels is its position here."""
LEVER_CONTACT_RADIUS, LEVER_RADIUS, LEVER_LENGTH, LEVER_OVERLAP = range(4)

ROLLING_RADIUS_READINGS = {
    "ri_rj": "R_r² = R_i·R_j (YADE's alphaKr convention)",
    "r_star": "R_r = R* = R_iR_j/(R_i+R_j) (PFC rrlinear)",
    "r_tilde": "R_r = R̃ = 2R_iR_j/(R_i+R_j)",
}
"""Radius conventions of the rolling stiffness k_r = J_n·k_s·R_r², by name."""
ROLLING_RADII = tuple(ROLLING_RADIUS_READINGS)
"""Names of :data:`ROLLING_RADIUS_READINGS`; a convention's code in the kernels is its position here."""
RADIUS_RI_RJ, RADIUS_R_STAR, RADIUS_R_TILDE = range(3)

# fastmath: contraction into FMA and reciprocal approximations only; never "nnan"/"ninf", so the
# non-finite checks downstream stay meaningful (results stay deterministic: the code is fixed).
FAST = {"contract", "arcp"}


@njit(cache=True, inline="always")
def law_coefficients(cp):
    """The named modes of :class:`~liqdem.kernels.state.ContactParams` ``cp`` as coefficients.

    Returns (E*, k_s/a, μ, J_n, rr_a, rr_b, lev_a, lev_r, lev_l, lev_d) with R_r² = rr_a·R_iR_j + rr_b·R*²
    and L_r = lev_a·a + lev_r·R* + lev_l + lev_d·δ, so the lane loop has no branch on a mode.
    """
    ks_fac = 4.0 * cp.shear_modulus / (2.0 - cp.poisson)
    jn = cp.jn if cp.jn > 0.0 else 0.0
    rr_a = 1.0 if cp.radius_mode == RADIUS_RI_RJ else 0.0
    rr_b = 0.0 if cp.radius_mode == RADIUS_RI_RJ else (1.0 if cp.radius_mode == RADIUS_R_STAR else 4.0)
    lev_a = cp.mu_r if cp.lever_mode == LEVER_CONTACT_RADIUS else 0.0
    lev_r = cp.mu_r if cp.lever_mode == LEVER_RADIUS else 0.0
    lev_l = cp.lever_len if cp.lever_mode == LEVER_LENGTH else 0.0
    lev_d = cp.mu_r if cp.lever_mode == LEVER_OVERLAP else 0.0
    return cp.estar, ks_fac, cp.mu, jn, rr_a, rr_b, lev_a, lev_r, lev_l, lev_d


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def rolling_lever(lev_a, lev_r, lev_l, lev_d, a, rstar, delta):
    """L_r (m) of the rolling limit M_max = L_r·F_n: lev_a·a + lev_r·R* + lev_l + lev_d·δ, with the
    coefficients of :func:`law_coefficients` (so every reading is this one expression); ``a`` contact
    radius, ``rstar`` R*, ``delta`` overlap (m), scalars or arrays alike."""
    return lev_a * a + lev_r * rstar + lev_l + lev_d * delta


@njit(cache=True, inline="always", error_model="numpy")
def hertz_overlap(estar, rstar, fn):
    """The overlap δ (m) of a contact from its normal force ``fn`` (N) > 0: the normal law of :func:`pair_law`,
    F_n = (4/3)·E*·√R*·δ^{3/2}, inverted (``estar`` E*, Pa; ``rstar`` R*, m; scalars or arrays alike).  It gives
    the δ that force evaluation used, to a few ulp, without the positions it was made at: the particle update
    that follows it moves the branch, not F_n (used by :func:`liqdem.measure.limit_status`)."""
    return (3.0 * fn / (4.0 * estar * np.sqrt(rstar))) ** (2.0 / 3.0)


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def stiffest_mode(estar, a, ks, kr, ms, ii, ij, li, lj):
    """ω² (s-2) of the stiffest mode of a contact: normal 2E*a·Σ1/m, tangential with rotation, rolling.

    ``a`` contact radius (m), ``ks``, ``kr`` the tangential (N m-1) and rolling (N m rad-1)
    stiffness, ``ms`` = 1/m_i + 1/m_j (kg-1), ``ii``, ``ij`` = 1/I (kg-1 m-2), ``li``, ``lj`` lever arms (m).
    """
    om2 = max(2.0 * estar * a * ms, ks * (ms + li * li * ii + lj * lj * ij))
    return max(om2, kr * (ii + ij))


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _spring(h0, h1, h2, n0, n1, n2, u0, u1, u2, un, kdt, cap, touch):
    """Incremental tangential spring, branch-free (shear force and rolling moment alike).

    The stored vector h is rotated onto the plane normal to n keeping its magnitude, incremented by
    −kdt·(u − (u·n) n) (u: relative velocity or rolling angular velocity, ``un`` = u·n) and capped at
    magnitude ``cap``; zero when the pair does not touch.  Returns (h0, h1, h2, capped).
    """
    old2 = h0 * h0 + h1 * h1 + h2 * h2
    hdn = h0 * n0 + h1 * n1 + h2 * n2
    h0 -= hdn * n0
    h1 -= hdn * n1
    h2 -= hdn * n2
    new2 = h0 * h0 + h1 * h1 + h2 * h2
    sc = math.sqrt(old2 / new2) if new2 > 0.0 else 1.0
    h0 = h0 * sc - kdt * (u0 - un * n0)
    h1 = h1 * sc - kdt * (u1 - un * n1)
    h2 = h2 * sc - kdt * (u2 - un * n2)
    s2 = h0 * h0 + h1 * h1 + h2 * h2
    capped = s2 > cap * cap
    sc = cap / math.sqrt(s2) if capped else 1.0
    return (h0 * sc if touch else 0.0), (h1 * sc if touch else 0.0), (h2 * sc if touch else 0.0), capped


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def pair_law(e0, e1, e2, ri, rj, dv0, dv1, dv2, wi0, wi1, wi2, wj0, wj1, wj2, ms, ii, ij,
             fs0, fs1, fs2, mr0, mr1, mr2, h, vgrad, dt, coef):
    """One time step of the contact law for one pair, branch-free.

    Inputs: ``e`` = s_j − s_i (fractional, not yet wrapped); radii ``ri``, ``rj`` (m);
    ``dv`` = v_i − v_j (fluctuating, m s-1); spins ``wi``, ``wj`` (rad s-1); ``ms`` = 1/m_i + 1/m_j,
    ``ii``, ``ij`` = 1/I (SI); the stored shear force ``fs`` (N) and rolling moment ``mr`` (N m);
    the cell ``h`` (3, 3) m and its velocity gradient ``vgrad`` (3, 3) s-1; ``dt`` (s);
    ``coef`` from :func:`law_coefficients`.

    Returns 22 values: the new F_s (3) and M_r (3) (zero when open); the total force on i (3, N);
    the torques on i (3) and on j (3) (N m); F_n (N); the status (bit 0 sliding, bit 1 rolling at its
    limit, 0 when open); ω² of the stiffest mode (0 when open); δ/min(R_i, R_j) (0 when open);
    the pair's Love–Weber terms −F_k d_k, k = x, y, z (N m).
    """
    estar, ks_fac, mu, jn, rr_a, rr_b, lev_a, lev_r, lev_l, lev_d = coef
    # geometry: minimum image, normal, overlap
    e0 -= np.rint(e0)
    e1 -= np.rint(e1)
    e2 -= np.rint(e2)
    d0 = h[0, 0] * e0 + h[0, 1] * e1 + h[0, 2] * e2
    d1 = h[1, 0] * e0 + h[1, 1] * e1 + h[1, 2] * e2
    d2 = h[2, 0] * e0 + h[2, 1] * e1 + h[2, 2] * e2
    dist2 = d0 * d0 + d1 * d1 + d2 * d2
    rsum = ri + rj
    touch = dist2 < rsum * rsum
    dist = math.sqrt(dist2)
    inv = 1.0 / dist
    n0 = d0 * inv
    n1 = d1 * inv
    n2 = d2 * inv
    delta = rsum - dist if touch else 0.0
    rstar = ri * rj / rsum
    a = math.sqrt(rstar * delta)
    # normal force (Hertz) and tangential stiffness (Mindlin)
    fn = (4.0 / 3.0) * estar * a * delta
    ks = ks_fac * a
    li = ri - 0.5 * delta
    lj = rj - 0.5 * delta
    # relative velocity of i's contact point with respect to j's (affine field included)
    ld0 = vgrad[0, 0] * d0 + vgrad[0, 1] * d1 + vgrad[0, 2] * d2
    ld1 = vgrad[1, 0] * d0 + vgrad[1, 1] * d1 + vgrad[1, 2] * d2
    ld2 = vgrad[2, 0] * d0 + vgrad[2, 1] * d1 + vgrad[2, 2] * d2
    c0 = li * wi0 + lj * wj0
    c1 = li * wi1 + lj * wj1
    c2 = li * wi2 + lj * wj2
    vr0 = dv0 - ld0 + (c1 * n2 - c2 * n1)
    vr1 = dv1 - ld1 + (c2 * n0 - c0 * n2)
    vr2 = dv2 - ld2 + (c0 * n1 - c1 * n0)
    vn = vr0 * n0 + vr1 * n1 + vr2 * n2
    # shear force: rotate, increment, Coulomb cap |F_s| ≤ μ F_n
    f0, f1, f2, slide = _spring(fs0, fs1, fs2, n0, n1, n2, vr0, vr1, vr2, vn, ks * dt, mu * fn, touch)
    x0 = n1 * f2 - n2 * f1
    x1 = n2 * f0 - n0 * f2
    x2 = n0 * f1 - n1 * f0
    # rolling: k_r = J_n k_s R_r², R_r² = rr_a·R_iR_j + rr_b·R*²; rotate, increment, cap |M_r| ≤ L_r F_n
    kr = jn * ks * (rr_a * ri * rj + rr_b * rstar * rstar)
    om2 = stiffest_mode(estar, a, ks, kr, ms, ii, ij, li, lj)
    wr0 = wi0 - wj0
    wr1 = wi1 - wj1
    wr2 = wi2 - wj2
    wn = wr0 * n0 + wr1 * n1 + wr2 * n2
    m0, m1, m2, roll = _spring(mr0, mr1, mr2, n0, n1, n2, wr0, wr1, wr2, wn, kr * dt,
                               rolling_lever(lev_a, lev_r, lev_l, lev_d, a, rstar, delta) * fn, touch)
    # outputs
    fx = f0 - fn * n0
    fy = f1 - fn * n1
    fz = f2 - fn * n2
    status = ((1.0 if slide else 0.0) + (2.0 if roll else 0.0)) if touch else 0.0
    return (f0, f1, f2, m0, m1, m2, fx, fy, fz,
            li * x0 + m0, li * x1 + m1, li * x2 + m2, lj * x0 - m0, lj * x1 - m1, lj * x2 - m2,
            fn, status, om2 if touch else 0.0, delta / min(ri, rj), -fx * d0, -fy * d1, -fz * d2)


@njit(cache=True, fastmath=FAST, error_model="numpy")
def pair_omega2(ri, rj, overlap, ms, ii, ij, cp):
    """ω² (s-2) of the stiffest mode of a pair of radii ``ri``, ``rj`` (m) at ``overlap`` (m).

    ``ms`` = 1/m_i + 1/m_j (kg-1), ``ii``, ``ij`` = 1/I (kg-1 m-2), ``cp`` the ContactParams.
    The same formulas as :func:`pair_law` (used for the automatic time step's reference).
    """
    estar, ks_fac, mu, jn, rr_a, rr_b, lev_a, lev_r, lev_l, lev_d = law_coefficients(cp)
    rstar = ri * rj / (ri + rj)
    a = math.sqrt(rstar * overlap)
    ks = ks_fac * a
    kr = jn * ks * (rr_a * ri * rj + rr_b * rstar * rstar)
    return stiffest_mode(estar, a, ks, kr, ms, ii, ij, ri - 0.5 * overlap, rj - 0.5 * overlap)
