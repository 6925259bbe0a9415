"""Two-sphere checks of the contact law against closed-form results (the book's model chapter, *Contact law*).

Contacts are read through :meth:`liqdem.simulation.Simulation.pair_table`."""

import math

import numpy as np
import pytest

from liqdem.params import Integration, Material, RollingResistance

from ..helpers import R, hertz_force, two_spheres


@pytest.mark.parametrize("r2", [R, 0.8 * R])
@pytest.mark.parametrize("rel", [1e-4, 1e-3, 6e-3, 2e-2])
def test_hertz_normal_force_matches_formula(rel, r2):
    delta = rel * R
    sim = two_spheres(delta, r2=r2)
    t = sim.pair_table()
    assert len(t) == 1
    expected = hertz_force(delta, R, r2)
    assert t.normal_force[0] == pytest.approx(expected, rel=1e-9)
    # the force on sphere 0 pushes it away from sphere 1 (−x) and nothing else
    assert t.force_on_i[0, 0] == pytest.approx(-expected, rel=1e-9)
    assert abs(t.force_on_i[0, 1]) + abs(t.force_on_i[0, 2]) == 0.0


@pytest.mark.parametrize("r2", [R, 0.8 * R])
@pytest.mark.parametrize("rel", [1e-4, 1e-3, 6e-3, 2e-2])
def test_the_overlap_from_the_normal_force_is_the_kernels(rel, r2):
    """contact_law.hertz_overlap inverts the law's F_n (what measure.limit_status takes the rolling lever's δ from)."""
    from liqdem.kernels.contact_law import hertz_overlap
    from liqdem.measure import contact_arrays
    sim = two_spheres(rel * R, r2=r2)
    c = contact_arrays(sim)                      # a force evaluation at these positions: δ from the branch is its own
    delta = R + r2 - np.linalg.norm(c["branch"][0])
    assert hertz_overlap(sim.contact_params.estar, R * r2 / (R + r2), c["fn"][0]) == pytest.approx(delta, rel=1e-13)


def test_separated_spheres_feel_nothing():
    sim = two_spheres(-0.01 * R)          # a gap inside the skin: listed but not touching
    t = sim.pair_table()
    assert len(t) == 1 and t.normal_force[0] == 0.0 and not t.touching[0]
    assert not (t.force_on_i.any() or t.torque_on_i.any() or t.torque_on_j.any())


def _one_step_shear(v_t, delta=5e-3 * R, material=None):
    mat = material or Material(rolling=None, friction=0.5)
    sim = two_spheres(delta, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.v[0] = (0.0, v_t, 0.0)
    sim.run(1)
    return sim, mat, delta


def test_shear_stiffness_is_mindlin_4Ga_over_2_minus_nu():
    v_t = 1e-6
    sim, mat, delta = _one_step_shear(v_t)
    rstar = R / 2
    a = math.sqrt(rstar * delta)
    ks = 4 * mat.shear_modulus * a / (2 - mat.poisson_ratio)
    t = sim.pair_table()
    fs = t.shear_force[0]
    assert fs[1] == pytest.approx(-ks * v_t * 1e-8, rel=1e-9)
    assert fs[0] == 0.0 and fs[2] == 0.0
    assert not t.sliding[0]      # below the Coulomb limit


def test_slip_exactly_at_coulomb_limit():
    sim, mat, delta = _one_step_shear(100.0)   # one increment of 1e-6 m, far past the limit
    t = sim.pair_table()
    fs = np.linalg.norm(t.shear_force[0])
    assert fs == pytest.approx(mat.friction * hertz_force(delta), rel=1e-12)
    assert t.sliding[0]


def test_frictionless_contact_has_no_shear_force():
    sim, mat, _ = _one_step_shear(100.0, material=Material(rolling=None, friction=0.0))
    assert not sim.pair_table().shear_force.any()


@pytest.mark.parametrize("radius, r2factor", [("ri_rj", lambda r1, r2: r1 * r2),
                                              ("r_star", lambda r1, r2: (r1 * r2 / (r1 + r2)) ** 2),
                                              ("r_tilde", lambda r1, r2: (2 * r1 * r2 / (r1 + r2)) ** 2)])
def test_rolling_stiffness_conventions(radius, r2factor):
    r2 = 0.9 * R
    delta = 4e-3 * R
    rr = RollingResistance(stiffness_coefficient=2.0, coefficient=12.0, radius=radius)
    mat = Material(rolling=rr)
    sim = two_spheres(delta, r2=r2, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    omega = 1e-3
    sim.w[0] = (0.0, 0.0, omega)        # rolling about z, perpendicular to the normal x
    sim.run(1)
    rstar = R * r2 / (R + r2)
    a = math.sqrt(rstar * delta)
    ks = 4 * mat.shear_modulus * a / (2 - mat.poisson_ratio)
    kr = 2.0 * ks * r2factor(R, r2)
    t = sim.pair_table()
    assert t.rolling_moment[0, 2] == pytest.approx(-kr * omega * 1e-8, rel=1e-9)
    assert t.rolling_moment[0, 0] == 0.0 and t.rolling_moment[0, 1] == 0.0
    assert not t.rolling_at_limit[0]


def test_twisting_is_not_resisted():
    mat = Material(rolling=RollingResistance())
    sim = two_spheres(4e-3 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.w[0] = (5.0, 0.0, 0.0)          # spin about the normal
    sim.run(1)
    assert not sim.pair_table().rolling_moment.any()


@pytest.mark.parametrize("lever, length, expected", [
    ("contact_radius", None, lambda a, rstar, mu_r: mu_r * a),
    ("radius", None, lambda a, rstar, mu_r: mu_r * rstar),
    ("length", 12e-6, lambda a, rstar, mu_r: 12e-6),
    ("overlap", None, lambda a, rstar, mu_r: mu_r * a * a / rstar),     # μ_r·δ, δ = a²/R*
])
@pytest.mark.parametrize("scale", [1.0, 0.3, 2.5])
def test_rolling_moment_capped_at_lever_arm_times_fn(lever, length, expected, scale):
    """|M_r| at the cap is s·L_r·F_n for each reading of L_r and the factor s (rolling_limit_scale)."""
    mu_r = 12.0 if lever != "radius" else 0.3
    rr = RollingResistance(coefficient=mu_r if lever != "length" else 12.0, lever_arm=lever, length=length,
                           limit_scale=scale)
    delta = 4e-3 * R
    sim = two_spheres(delta, material=Material(rolling=rr),
                      integration=Integration(local_damping=0.0, dt=1e-8))
    sim.w[0] = (0.0, 1e6, 0.0)          # one rolling increment far past the limit
    sim.run(1)
    rstar = R / 2
    a = math.sqrt(rstar * delta)
    mmax = scale * expected(a, rstar, mu_r) * hertz_force(delta)
    t = sim.pair_table()
    assert np.linalg.norm(t.rolling_moment[0]) == pytest.approx(mmax, rel=1e-12)
    assert t.rolling_at_limit[0]


def _sheared_pair():
    """Two touching spheres after one step of sliding and rolling: the pair carries shear and rolling history."""
    mat = Material(rolling=RollingResistance(), friction=0.5)
    sim = two_spheres(1e-3 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.v[0] = (0.0, 1e-3, 0.0)
    sim.w[0] = (0.0, 0.0, 1e-2)
    sim.run(1)
    t = sim.pair_table()
    assert t.shear_force[0].any() and t.rolling_moment[0].any()
    return sim


def test_contact_history_dropped_when_contact_opens():
    sim = _sheared_pair()
    sim.v[0] = (-5.0, 0.0, 0.0)          # pull sphere 0 away: 5e-8 m per step > the overlap
    sim.w[0] = 0.0
    sim.run(3)
    t = sim.pair_table()
    assert len(t) == 1 and t.normal_force[0] == 0.0
    assert not (t.shear_force.any() or t.rolling_moment.any())


def test_torques_balance_forces():
    """Total torque about the origin of an isolated pair: Σ x×F + T = 0 (angular momentum)."""
    mat = Material(rolling=RollingResistance(), friction=0.3)
    sim = two_spheres(3e-3 * R, r2=0.7 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.v[0] = (0.0, 2e-3, -1e-3)
    sim.w[1] = (3.0, -2.0, 1.0)
    sim.run(1)
    x = sim.positions
    t = sim.pair_table()
    f = t.force_on_i[0]
    total = np.cross(x[0], f) + np.cross(x[1], -f) + t.torque_on_i[0] + t.torque_on_j[0]
    # positions have moved by one step since the force evaluation: use the contact-point form
    scale = np.linalg.norm(f) * R
    assert np.linalg.norm(total) < 1e-6 * scale


@pytest.mark.parametrize("how", ["rebuild", "checkpoint"])
def test_contact_history_dropped_when_contact_opens_right_after_a_rebuild(how, tmp_path):
    """The list's per-pair state is rebuilt (list rebuild, or restart from a file) while a pair still
    carries shear history; if it is open at the very next force evaluation, its history must go too."""
    from liqdem.state_file import load_sample, save_sample
    sim = _sheared_pair()
    # open the contact by a gap smaller than the skin, so the pair stays in the list
    sim.s[0, 0] -= 2e-3 * R / sim.h[0, 0]
    sim.v[0] = 0.0
    sim.w[0] = 0.0
    if how == "rebuild":
        sim.rebuild()
    else:
        save_sample(sim, tmp_path / "s.nc", seed=1, stage="test")
        sim, _ = load_sample(tmp_path / "s.nc")
    sim.run(1)
    t = sim.pair_table()
    assert len(t) == 1 and t.normal_force[0] == 0.0
    assert not (t.shear_force.any() or t.rolling_moment.any())


@pytest.mark.parametrize("r2", [R, 0.7 * R])
def test_a_head_on_collision_lasts_the_analytic_hertz_contact_duration(r2):
    """Two spheres meeting at v0 without damping stay in contact for t_c = 2.9432·δ_max/v0 with
    δ_max = (15 m* v0² / (16 E* √R*))^(2/5) (Hertz's impact, e.g. Johnson, *Contact Mechanics*, §11.4), and
    part at v0 (no energy lost).  Measured from the run, independently of the law's own formulas."""
    mat = Material(rolling=None, friction=0.0)
    v0 = 0.05
    sim = two_spheres(-0.001 * R, r2=r2, material=mat, integration=Integration(local_damping=0.0, dt=2e-9))
    sim.v[0] = (0.5 * v0, 0.0, 0.0)
    sim.v[1] = (-0.5 * v0, 0.0, 0.0)
    rstar = R * r2 / (R + r2)
    m1, m2 = (mat.density * 4.0 / 3.0 * math.pi * r ** 3 for r in (R, r2))
    mstar = m1 * m2 / (m1 + m2)
    dmax = (15.0 * mstar * v0 ** 2 / (16.0 * mat.effective_modulus * math.sqrt(rstar))) ** 0.4
    tc = 2.9432 * dmax / v0
    touching, steps, seen = 0, 0, 0.0
    while steps < 20 * tc / 2e-9:
        sim.run(1)
        steps += 1
        t = sim.pair_table()
        on = bool(t.touching[0])
        seen = max(seen, float(t.normal_force[0]))
        touching += on
        if touching and not on:
            break
    assert touching * 2e-9 == pytest.approx(tc, rel=5e-3)
    assert seen == pytest.approx(hertz_force(dmax, R, r2, mat), rel=1e-2)         # F_max = K δ_max^{3/2}
    assert sim.v[1, 0] - sim.v[0, 0] == pytest.approx(v0, rel=1e-3)                 # elastic: parts at v0


def _stiffness(kind, delta, r2, mat, h=1e-3):
    """A contact stiffness measured from the forces the law computes: normal dF_n/dδ by a central
    difference of two overlaps; tangential and rolling from the increment of one step at a small rate."""
    if kind == "normal":
        f = [two_spheres(d, r2=r2, material=mat).pair_table().normal_force[0] for d in (delta * (1 - h), delta * (1 + h))]
        return (f[1] - f[0]) / (2 * h * delta)
    sim = two_spheres(delta, r2=r2, material=mat, integration=Integration(local_damping=0.0, dt=1e-10))
    if kind == "tangential":
        sim.v[0] = (0.0, 1e-6, 0.0)
        sim.run(1)
        return -sim.pair_table().shear_force[0, 1] / (1e-6 * 1e-10)
    sim.w[0] = (0.0, 0.0, 1e-3)
    sim.run(1)
    return -sim.pair_table().rolling_moment[0, 2] / (1e-3 * 1e-10)


@pytest.mark.parametrize("radius", ["ri_rj", "r_star", "r_tilde"])
@pytest.mark.parametrize("r2, rel", [(R, 1e-2), (0.8 * R, 3e-3), (1.2 * R, 1e-4)])
def test_the_time_step_reference_is_the_stiffest_measured_mode(radius, r2, rel):
    """Simulation.omega2 (the automatic step's reference) against the modes of the two-sphere contact built
    from stiffnesses measured on the law's forces: normal k_n·Σ1/m, tangential k_s·(Σ1/m + Σl²/I) with the
    lever arms l = R − δ/2, rolling k_r·Σ1/I.  A wrong stiffness in the law, or a wrong mode, moves it."""
    mat = Material(rolling=RollingResistance(radius=radius), friction=0.5)
    delta = rel * R
    sim = two_spheres(delta, r2=r2, material=mat)
    m = mat.density * (4.0 / 3.0) * math.pi * np.array([R, r2]) ** 3
    inv_m, inv_i = np.sum(1 / m), 1 / (0.4 * m * np.array([R, r2]) ** 2)
    levers = np.array([R, r2]) - delta / 2
    kn, ks, kr = (_stiffness(k, delta, r2, mat) for k in ("normal", "tangential", "rolling"))
    modes = (kn * inv_m, ks * (inv_m + np.sum(levers ** 2 * inv_i)), kr * np.sum(inv_i))
    assert sim.omega2(R, r2, delta) == pytest.approx(max(modes), rel=1e-5)
    assert kn == pytest.approx(2.0 * mat.effective_modulus * math.sqrt(R * r2 / (R + r2) * delta), rel=1e-5)


def test_sliding_and_rolling_flags_come_from_the_stored_state():
    """measure's status bits (and so sliding_fraction, rolling_yield_fraction): at the limit when
    |F_s| ≥ (1 − ε)μF_n, |M_r| ≥ (1 − ε)L_rF_n in the stored state, not "the cap was hit this step"."""
    from liqdem.measure import AT_LIMIT_TOLERANCE as EPS
    from liqdem.measure import contact_arrays
    assert 0.0 < EPS <= 1e-3
    delta = 4e-3 * R
    mat = Material(rolling=RollingResistance(coefficient=12.0), friction=0.5)
    for frac, expected in ((1.0 - 0.5 * EPS, 1), (1.0 - 2.0 * EPS, 0)):
        sim = two_spheres(delta, material=mat)
        fn = sim.pair_table().normal_force[0]
        a = math.sqrt(R / 2 * delta)
        sim.pairs.hist[0, 1] = frac * mat.friction * fn           # F_s along y, normal along x
        sim.pairs.hist[0, 5] = frac * 12.0 * a * fn                # M_r about z, L_r = μ_r·a
        c = contact_arrays(sim)
        assert c["status"][0] == 3 * expected, frac
        t = sim.pair_table()                                       # the kernel did not hit a cap
        assert not t.sliding[0] and not t.rolling_at_limit[0]
    sim, _, _ = _one_step_shear(100.0)                              # cap hit: both agree
    assert contact_arrays(sim)["status"][0] & 1 == 1 and sim.pair_table().sliding[0]


def test_the_rolling_limit_scale_leaves_the_stiffness_and_at_one_the_configuration_as_it_was():
    """s scales the limit only: below the cap the moment is k_r·ω·Δt whatever s; s = 1 is left out of the
    recorded configuration, so every file and sample key written before the knob existed is unchanged."""
    from liqdem import presets
    moments = []
    for s in (1.0, 0.3):
        sim = two_spheres(4e-3 * R, material=Material(rolling=RollingResistance(limit_scale=s)),
                          integration=Integration(local_damping=0.0, dt=1e-8))
        sim.w[0] = (0.0, 0.0, 1e-3)       # far below the cap
        sim.run(1)
        moments.append(sim.pair_table().rolling_moment[0].copy())
    assert np.array_equal(moments[0], moments[1])
    c = presets.case("UC3", "ci", 1)
    assert "limit_scale" not in c.to_dict()["material"]["rolling"]
    assert presets.case("UC3", "ci", 1, rolling_limit_scale=0.4, mu_prep=0.2).to_dict()["material"]["rolling"][
        "limit_scale"] == 0.4
    with pytest.raises(Exception, match="no calibrated mu_prep for rolling_limit_scale=0.4"):
        presets.case("UC3", "ci", 1, rolling_limit_scale=0.4)
