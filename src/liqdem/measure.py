"""Measurements of a packing: stress, density, coordination, contact-force statistics.

All quantities are computed from the pair outputs of the last force evaluation
(vectorised numpy, deterministic), in SI units with compression positive.

* Love–Weber stress σ = (1/V)·Σ_c (−f_i^c ⊗ d^c) with f_i the contact force on i and
  d = x_j − x_i, plus the kinetic part (1/V)·Σ_p m v⊗v (fluctuating velocities).
* p' = tr σ / 3, q = σ_a − σ_r with axial = z and σ_r = (σ_xx + σ_yy)/2.
* void ratio e = V/V_s − 1 with V_s = Σ (4/3)πR³ (overlaps neglected).
* Z = 2N_c/N; mechanical Z_m = (2N_c − N_1)/(N − N_0 − N_1) (Thornton 2000: rattlers with 0 or 1
  contact excluded).
* fn_mean, fn_cov = std/mean (population) over contacts with F_n > 0.
* unbalanced-force ratio = mean_i |F_net,i| / mean_c |f^c|.
* inertial number I = |ε̇_a|·d50·√(ρ_eff/p') with ρ_eff the (scaled) particle density.

:func:`measure` gives all of them (one record of a test history); :func:`load_state` gives only p', q
and the strains, the same bits at a small part of the cost (what the test loops decide on between records).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .kernels.integrate import net_forces
from .kernels.sums import outer_sum, rows_times_transpose, weighted_outer_sum


@dataclass(frozen=True)
class Measurements:
    """One record of a test history (SI units; compression positive)."""

    time: float
    step: int
    dt: float
    stress: np.ndarray            # (3, 3) Pa, contact part
    kinetic_stress: np.ndarray    # (3, 3) Pa
    p: float
    q: float
    sigma_axial: float
    sigma_radial: float
    axial_strain: float
    radial_strain: float
    volumetric_strain: float
    shear_strain: float
    axial_strain_rate: float
    void_ratio: float
    n_contacts: int
    coordination_number: float
    mechanical_coordination_number: float
    fn_mean: float
    fn_cov: float
    sliding_fraction: float
    rolling_yield_fraction: float
    unbalanced_force_ratio: float
    kinetic_energy: float
    inertial_number: float
    p_love_weber: float = math.nan
    p_interior: float = math.nan
    q_interior: float = math.nan
    void_ratio_interior: float = math.nan
    """Walls only (NaN for a periodic cell): p' of the Love–Weber sum over all contacts, wall contacts
    included, over the box volume; p', q and e of the interior region (see :func:`interior`)."""

    def scalars(self) -> dict:
        d = asdict(self)
        d.pop("stress")
        d.pop("kinetic_stress")
        return d


def contact_arrays(sim, status: bool = True):
    """Contacts with F_n > 0 of the last force evaluation.

    Returns a dict of arrays over contacts: ``i``, ``j`` (int32), ``fn`` (N), ``force_i`` (C, 3) total
    force on i (N), ``ft`` (C, 3) tangential force on i (N), ``branch`` (C, 3) d = x_j − x_i (m),
    ``mr`` (C, 3) rolling moment on i (N m), ``status`` (int8: bit 0 sliding, bit 1 rolling at its limit,
    from the stored state: :func:`limit_status`),
    ``pair`` (index into the list).  ``status=False`` leaves ``status`` out (the other arrays are the
    same, bit for bit).
    """
    sim.refresh_forces()
    pl, sc = sim.pairs, sim.scratch
    pair = np.flatnonzero(sc.pfn > 0.0)
    rows = np.repeat(np.arange(sim.n_particles, dtype=np.int32), np.diff(pl.rowptr))
    i = rows[pair]
    j = pl.col[pair]
    ds = sim.s[j] - sim.s[i]
    ds -= np.rint(ds)
    d = rows_times_transpose(ds, sim.h)
    c = {"pair": pair, "i": i, "j": j.astype(np.int32), "fn": sc.pfn[pair], "force_i": sc.pf[pair, :3],
         "ft": pl.hist[pair, :3], "mr": pl.hist[pair, 3:], "branch": d}
    if status:
        c["status"] = limit_status(sim, c)
    return c


AT_LIMIT_TOLERANCE = 1e-3
"""ε of "at the limit": a contact slides when |F_s| ≥ (1 − ε)·μF_n and rolls at its limit when
|M_r| ≥ (1 − ε)·L_r F_n (from the stored state; ε allows for the rounding of the cap)."""


def limit_status(sim, c) -> np.ndarray:
    """Status bits (int8) of the contacts ``c`` from the stored state: bit 0 sliding, bit 1 rolling at its
    limit, by :data:`AT_LIMIT_TOLERANCE` (see the book's model chapter, *Contact law*).

    F_n, F_s and M_r are those of the last force evaluation, and so is the overlap δ of the rolling lever
    L_r(δ): it is taken from F_n (:func:`~liqdem.kernels.contact_law.hertz_overlap`), as the kernel capped M_r
    with it, not from the branch ``c["branch"]``, which is at the positions of the particle update after
    that evaluation (where δ changes fast, at low p', a capped spring would read below its limit by more
    than ε)."""
    from .kernels.contact_law import hertz_overlap, law_coefficients, rolling_lever
    fn = c["fn"]
    k = 1.0 - AT_LIMIT_TOLERANCE
    mat = sim.material
    slide = np.linalg.norm(c["ft"], axis=1) >= k * mat.friction * fn
    status = slide.astype(np.int8)
    cp = sim.contact_params
    if cp.jn > 0.0 and fn.size > 0:
        ri, rj = sim.radius[c["i"]], sim.radius[c["j"]]
        rstar = ri * rj / (ri + rj)
        delta = hertz_overlap(cp.estar, rstar, fn)
        lev = law_coefficients(cp)[6:]
        lever = rolling_lever(*lev, np.sqrt(rstar * delta), rstar, delta)
        roll = np.linalg.norm(c["mr"], axis=1) >= k * lever * fn
        status |= (roll.astype(np.int8) << 1)
    return status


def stress_tensor(sim, c=None) -> np.ndarray:
    """Contact stress (3, 3), Pa, compression positive: the Love–Weber sum over the contacts for a
    periodic cell; for a wall-bounded specimen the wall stresses σ_kk = (F_lo + F_hi)/(2A_k), what
    PFC users report (see :func:`love_weber` for the sum over the particles)."""
    if sim.walls.active:
        sim.refresh_forces()
        return np.diag(wall_stresses(sim).mean(axis=1))
    c = contact_arrays(sim) if c is None else c
    return -outer_sum(c["force_i"], c["branch"]) / sim.volume


INTERIOR_MARGIN_D50 = 2.0
"""Inset of the interior measurement region from each wall, in mass-median diameters d50.  The region
means something only in a box many grains wide: at ci scale (1000 particles) it is about 6 d50 wide,
at quick 11, at the paper's size 17; in a box of a few hundred particles it is under 2 d50 wide and
its void ratio is noise."""


def wall_stresses(sim) -> np.ndarray:
    """(3, 2) normal stress (Pa) on the low and the high wall of each axis: F_w/A_k."""
    lk = sim.box_lengths
    area = np.array([lk[1] * lk[2], lk[2] * lk[0], lk[0] * lk[1]])
    return sim.walls.sums[:6].reshape(3, 2) / area[:, None]


def love_weber(sim, c=None) -> np.ndarray:
    """Love–Weber stress (3, 3), Pa, over all contacts including the ball–wall ones (diagonal part of
    those: F_n·l·n⊗n) divided by the box volume; equals the wall stress in static equilibrium."""
    c = contact_arrays(sim) if c is None else c
    sig = -outer_sum(c["force_i"], c["branch"])
    sig[np.diag_indices(3)] += sim.walls.sums[19:22]
    return sig / sim.volume


def interior(sim, c=None, margin_d50: float = INTERIOR_MARGIN_D50) -> dict:
    """p', q (Pa) and void ratio of the region inset by ``margin_d50``·d50 from every wall.

    A particle belongs to the region when its centre does (its whole volume counts: unbiased on
    average for a region many grains wide); a contact's Love–Weber term −f⊗d is shared between its two
    particles in proportion to their lever arms l_i/ℓ, l_j/ℓ (the contact point splits the branch).
    """
    c = contact_arrays(sim) if c is None else c
    x = sim.positions
    pos = sim.walls.pos
    inset = margin_d50 * sim.d50
    lo, hi = pos[0::2] + inset, pos[1::2] - inset
    if np.any(hi <= lo):
        return {"p": math.nan, "q": math.nan, "void_ratio": math.nan}
    inside = np.all((x >= lo) & (x <= hi), axis=1)
    volume = float(np.prod(hi - lo))
    r = sim.radius
    ell = np.linalg.norm(c["branch"], axis=1)
    delta = r[c["i"]] + r[c["j"]] - ell
    wi = (r[c["i"]] - 0.5 * delta) / ell
    weight = wi * inside[c["i"]] + (1.0 - wi) * inside[c["j"]]
    sig = -weighted_outer_sum(c["force_i"], c["branch"], weight) / volume
    vs = (4.0 / 3.0) * math.pi * float(np.sum(sim.radius_cubed[inside]))
    return {"p": float(np.trace(sig) / 3.0), "q": float(sig[2, 2] - 0.5 * (sig[0, 0] + sig[1, 1])),
            "void_ratio": volume / vs - 1.0 if vs > 0 else math.nan}


def kinetic_stress(sim) -> np.ndarray:
    return weighted_outer_sum(sim.v, sim.v, sim.mass) / sim.volume


def kinetic_energy(sim) -> float:
    """Translational (fluctuating) plus rotational kinetic energy (J), with the simulated masses."""
    return float(0.5 * np.sum(sim.mass * np.sum(sim.v ** 2, axis=1))
                 + 0.5 * np.sum(sim.inertia * np.sum(sim.w ** 2, axis=1)))


def elastic_energy(sim) -> float:
    """Hertz normal elastic energy Σ (8/15)·E*·√R*·δ^{5/2} at the current positions plus the shear
    springs Σ |F_s|²/(2k_s) of the stored history (J)."""
    sim.refresh_forces()
    hist = sim.pairs.hist
    i = np.repeat(np.arange(sim.n_particles), np.diff(sim.pairs.rowptr))
    j = sim.pairs.col.astype(np.int64)
    ds = sim.s[j] - sim.s[i]
    ds -= np.rint(ds)
    dist = np.linalg.norm(rows_times_transpose(ds, sim.h), axis=1)
    ri, rj = sim.radius[i], sim.radius[j]
    delta = ri + rj - dist
    on = delta > 0
    rstar = (ri * rj / (ri + rj))[on]
    delta = delta[on]
    m = sim.material
    un = (8.0 / 15.0) * m.effective_modulus * np.sqrt(rstar) * delta ** 2.5
    ks = 4.0 * m.shear_modulus * np.sqrt(rstar * delta) / (2.0 - m.poisson_ratio)
    us = np.sum(hist[on, :3] ** 2, axis=1) / (2.0 * ks)
    return float(un.sum() + us.sum())


def void_ratio(sim) -> float:
    vs = (4.0 / 3.0) * math.pi * np.sum(sim.radius_cubed)
    return float(sim.volume / vs - 1.0)


def coordination(n: int, c) -> tuple[int, float, float]:
    """(N_c, Z, Z_m) from the contact arrays of :func:`contact_arrays`."""
    nc = int(c["fn"].shape[0])
    count = np.bincount(np.concatenate([c["i"], c["j"]]), minlength=n)
    n0 = int(np.sum(count == 0))
    n1 = int(np.sum(count == 1))
    z = 2.0 * nc / n
    denom = n - n0 - n1
    zm = (2.0 * nc - n1) / denom if denom > 0 else 0.0
    return nc, z, zm


@dataclass(frozen=True)
class LoadState:
    """What a test loop decides on at each check (SI units; compression positive): p', q (Pa), the axial
    and the shear strain γ = ε_a − ε_r (–).  Each field equals the same field of :func:`measure` at the
    same state, bit for bit (both come from :func:`_invariants`)."""

    p: float
    q: float
    axial_strain: float
    shear_strain: float


def _invariants(sig, eps) -> tuple[float, float, float, float, float]:
    """(p', q, σ_r, ε_a, ε_r) of the stress ``sig`` (3, 3) and the strain ``eps`` (3,), axial = z."""
    p = float(np.trace(sig) / 3.0)
    s_r = 0.5 * (sig[0, 0] + sig[1, 1])
    q = float(sig[2, 2] - s_r)
    return p, q, float(s_r), float(eps[2]), float(0.5 * (eps[0] + eps[1]))


def load_state(sim) -> LoadState:
    """The :class:`LoadState` of the current state: the contact stress alone (for walls the wall sums,
    for a periodic cell the Love–Weber sum without the contacts' status bits), at a small part of the
    cost of :func:`measure`."""
    sig = stress_tensor(sim) if sim.walls.active else stress_tensor(sim, contact_arrays(sim, status=False))
    p, q, _, e_a, e_r = _invariants(sig, sim.strain)
    return LoadState(p=p, q=q, axial_strain=e_a, shear_strain=e_a - e_r)


def measure(sim) -> Measurements:
    c = contact_arrays(sim)
    sig = stress_tensor(sim, c)
    ksig = kinetic_stress(sim)
    eps = sim.strain
    p, q, s_r, e_a, e_r = _invariants(sig, eps)
    nc, z, zm = coordination(sim.n_particles, c)
    fn = c["fn"]
    if nc > 0:
        fn_mean = float(fn.mean())
        fn_cov = float(fn.std() / fn_mean)
        slide = float(np.mean((c["status"] & 1) != 0))
        roll = float(np.mean((c["status"] & 2) != 0))
        fmag = float(np.mean(np.linalg.norm(c["force_i"], axis=1)))
        net = net_forces(sim.pairs, sim.scratch)
        if sim.walls.active:
            net += sim.walls.force
        ufr = float(np.mean(np.linalg.norm(net[:, :3], axis=1)) / fmag)
    else:
        fn_mean = fn_cov = slide = roll = 0.0
        ufr = float("nan")
    rate = float(-sim.vgrad[2, 2])
    rho = sim.material.density * sim.integration.density_scale
    d50 = sim.d50
    if sim.walls.active:
        lk, ref = sim.box_lengths, sim.walls.pos_ref
        rate = float(sim.walls.vel[4] + sim.walls.vel[5]) / float(lk[2])
        inum = abs(rate) * d50 * math.sqrt(rho / p) if p > 0 else float("inf")
        inner = interior(sim, c)
        extra = {"p_love_weber": float(np.trace(love_weber(sim, c)) / 3.0), "p_interior": inner["p"],
                 "q_interior": inner["q"], "void_ratio_interior": inner["void_ratio"]}
    else:
        inum = abs(rate) * d50 * math.sqrt(rho / p) if p > 0 else float("inf")
        extra = {}
    return Measurements(
        time=sim.time, step=sim.step, dt=sim.dt, stress=sig, kinetic_stress=ksig, p=p, q=q,
        sigma_axial=float(sig[2, 2]), sigma_radial=float(s_r), axial_strain=e_a, radial_strain=e_r,
        volumetric_strain=float(eps.sum()), shear_strain=e_a - e_r, axial_strain_rate=rate,
        void_ratio=void_ratio(sim), n_contacts=nc, coordination_number=z,
        mechanical_coordination_number=zm, fn_mean=fn_mean, fn_cov=fn_cov, sliding_fraction=slide,
        rolling_yield_fraction=roll, unbalanced_force_ratio=ufr, kinetic_energy=kinetic_energy(sim),
        inertial_number=inum, **extra)
