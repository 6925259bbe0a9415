"""The wall-bounded specimen (the book's model chapter, *Walls*): the ball–wall rule against its
Hertz solution, energy in a closed box, the wall stress against the Love–Weber sum, constant
volume under undrained control, and restart of a walled sample."""

import math

import numpy as np
import pytest

from liqdem.state_file import from_dataset, to_dataset
from liqdem.control import AxisControl, CellControl, WallControl
from liqdem.measure import kinetic_energy, love_weber, wall_stresses
from liqdem.params import Integration, Material, ParameterError
from liqdem.simulation import Simulation

from ..helpers import assert_load_state_is_measure

R = 0.086e-3
L = 12 * R
FIXED = WallControl.fixed()


def _ball_on_wall(delta, wall=4, material=None, friction=0.0, dt=1e-9):
    """Sphere 0 overlapping wall ``wall`` (0..5: x_lo, x_hi, ...) by ``delta``, centred otherwise; sphere 1
    at a corner of the box, touching nothing."""
    x = np.full(3, L / 2)
    k, side = divmod(wall, 2)
    x[k] = R - delta if side == 0 else L - R + delta
    other = np.full(3, 2.5 * R) if (k, side) != (0, 0) else np.array([L - 2.5 * R, 2.5 * R, 2.5 * R])
    if np.linalg.norm(other - x) < 2.2 * R:
        other = np.full(3, L - 2.5 * R)
    return Simulation.in_box(np.array([x, other]), np.array([R, R]), [L, L, L], material or Material(rolling=None),
                             Integration(local_damping=0.0, dt=dt), FIXED, wall_friction=friction)


@pytest.mark.parametrize("wall", range(6))
@pytest.mark.parametrize("rel", [1e-4, 2e-3, 1e-2])
def test_ball_wall_force_is_hertz_sphere_on_rigid_plane(rel, wall):
    """PFC 4.0's mirror-ball rule (overlap 2δ, R̃ = R) equals Hertz for a sphere on a rigid plane:
    F_n = (4/3)·(2G/(1−ν))·√R·δ^{3/2}."""
    m = Material(rolling=None)
    delta = rel * R
    sim = _ball_on_wall(delta, wall, m)
    sim.refresh_forces()
    expected = 4.0 / 3.0 * (2.0 * m.shear_modulus / (1.0 - m.poisson_ratio)) * math.sqrt(R) * delta ** 1.5
    k, side = divmod(wall, 2)
    f = sim.walls.force[0, :3]
    assert f[k] == pytest.approx(expected if side == 0 else -expected, rel=1e-9)
    assert np.count_nonzero(f) == 1 and not sim.walls.force[0, 3:].any()
    assert sim.walls.sums[wall] == pytest.approx(expected, rel=1e-9)
    # its wall stress is the force over the wall's area
    assert wall_stresses(sim)[k, side] == pytest.approx(expected / (L * L), rel=1e-9)


def test_frictionless_walls_carry_no_shear_and_friction_caps_it():
    sim = _ball_on_wall(2e-3 * R, 4)
    sim.v[0] = (1.0, 0.0, 0.0)          # sliding along the bottom wall
    sim.run(1)
    assert not sim.walls.hist.any()
    rough = _ball_on_wall(2e-3 * R, 4, friction=0.3)
    rough.v[0] = (100.0, 0.0, 0.0)      # one increment far past the Coulomb limit
    rough.run(1)
    fs = np.linalg.norm(rough.walls.hist[0, 4])
    assert fs == pytest.approx(0.3 * rough.walls.sums[4], rel=1e-9)
    a = math.sqrt(R * 2e-3 * R)
    small = _ball_on_wall(2e-3 * R, 4, friction=0.3, dt=1e-9)
    small.v[0] = (1e-6, 0.0, 0.0)
    small.run(1)                         # elastic: F_s = k_s·v·Δt with k_s = 8Ga/(2−ν)
    m = Material()
    assert small.walls.hist[0, 4, 0] == pytest.approx(-8 * m.shear_modulus * a / (2 - m.poisson_ratio) * 1e-6 * 1e-9,
                                                      rel=1e-6)


def test_energy_conserved_in_a_closed_box():
    """No damping, no friction: a gas of spheres bouncing between six fixed walls keeps its energy."""
    from liqdem.measure import elastic_energy
    from liqdem.packing import random_cloud
    rng = np.random.default_rng(3)
    radii = R * (0.8 + 0.4 * rng.random(60))
    pos, cell = random_cloud(radii, 0.25, 3, shrink=1.0)
    box = float(cell[0, 0])
    f = (box - 2 * radii.max()) / box
    sim = Simulation.in_box(radii.max() + f * pos, radii * f, [box] * 3, Material(rolling=None, friction=0.0),
                            Integration(local_damping=0.0, dt=2e-9), FIXED)
    sim.v[:] = rng.normal(0.0, 1.0, sim.v.shape)

    def energy():
        sim.refresh_forces()
        x = sim.positions
        e_wall = 0.0
        m = sim.material
        for wi in range(6):
            k, side = divmod(wi, 2)
            d = (x[:, k] - sim.walls.pos[wi]) * (1 if side == 0 else -1)
            delta = np.clip(sim.radius - d, 0.0, None)
            e_wall += np.sum((16.0 / 15.0) * m.effective_modulus * np.sqrt(sim.radius) * delta ** 2.5)
        return kinetic_energy(sim) + elastic_energy(sim) + e_wall

    e0 = energy()
    hits = 0
    for _ in range(40):
        sim.run(500)
        hits += int(sim.walls.sums[12:18].sum() > 0)
        assert energy() == pytest.approx(e0, rel=2e-3)
    assert hits > 0, "no sphere touched a wall: the test checks nothing about walls"


@pytest.fixture(scope="module")
def walled_sample():
    """A 300-particle walled sample compressed by PFC's servo to 100 kPa (μ = 0.12)."""
    import numba

    from liqdem.protocols.preparation import PreparationConfig, prepare
    numba.set_num_threads(1)
    cfg = PreparationConfig(n_particles=300, mu_prep=0.12, boundary="walls", ufr_tol=1e-4)
    out = prepare(cfg, Material(), Integration(), seed=5)
    assert out.converged
    return out.sim


def test_wall_stress_equals_love_weber_sum_with_wall_contacts(walled_sample):
    sim = from_dataset(to_dataset(walled_sample))
    m = sim.measure()
    assert m.unbalanced_force_ratio <= 1e-4
    sig_walls = np.diag(wall_stresses(sim).mean(axis=1))
    sig_lw = love_weber(sim)
    # static equilibrium: the two agree to the unbalanced force; off-diagonal terms small
    np.testing.assert_allclose(np.diag(sig_lw), np.diag(sig_walls), rtol=5e-3)
    assert m.p == pytest.approx(100e3, rel=6e-3)
    assert m.p_love_weber == pytest.approx(m.p, rel=5e-3)


def test_load_state_equals_measure_walls(walled_sample):
    sim = from_dataset(to_dataset(walled_sample))
    sim.reset_strain_origin()
    sim.control = WallControl.undrained(AxisControl.strain_rate(20.0))
    assert_load_state_is_measure(sim)


def test_undrained_walls_keep_the_volume(walled_sample):
    sim = from_dataset(to_dataset(walled_sample))
    v0 = sim.volume
    sim.reset_strain_origin()
    sim.control = WallControl.undrained(AxisControl.strain_rate(5.0))
    sim.run(3000)
    eps = sim.strain
    assert eps[2] > 0.5 * 3000 * sim.dt * 5.0
    assert abs(sim.volume / v0 - 1.0) < 1e-12
    assert eps[0] == pytest.approx(-0.5 * eps[2], rel=1e-9)


def test_walled_restart_is_bit_identical(walled_sample, tmp_path):
    from liqdem.state_file import load_sample, save_sample
    a = from_dataset(to_dataset(walled_sample))
    a.control = WallControl.undrained(AxisControl.strain_rate(5.0))
    a.run(700)
    save_sample(a, tmp_path / "w.nc", seed=5, stage="test")
    b, attrs = load_sample(tmp_path / "w.nc")
    assert attrs["boundary"] == "walls" and b.boundary == "walls"
    a.run(900)
    b.run(900)
    for x, y in zip([*a.particles, *a.walls[2:6]], [*b.particles, *b.walls[2:6]]):
        assert np.array_equal(x, y)
    assert np.array_equal(a.walls.hist, b.walls.hist)


def test_skipping_particles_away_from_the_walls_changes_nothing(walled_sample):
    """The wall kernel skips a particle that touches no wall and touched none at the last evaluation
    (``Walls.touch``): rows it skips are zero, and a run that forgets the mask every 50 steps (a full
    pass each time, as after a restore) is bit-identical to one that keeps it."""
    from liqdem.kernels.walls import wall_forces
    a = from_dataset(to_dataset(walled_sample))
    a.control = WallControl.undrained(AxisControl.strain_rate(5.0))
    b = from_dataset(to_dataset(a))
    a.run(600)
    for _ in range(12):
        b.walls.touch[:] = 1
        b.run(50)
    for x, y in zip([*a.particles, *a.walls[2:7]], [*b.particles, *b.walls[2:7]]):
        assert np.array_equal(x, y)
    wl = a.walls
    off = wl.touch == 0
    assert 0 < off.sum() < off.size                         # some particles touch walls, most do not
    assert not wl.hist[off].any() and not wl.force[off].any()
    # one more evaluation with and without the mask: the same forces, history and wall sums
    full = wl._replace(hist=wl.hist.copy(), force=wl.force.copy(), touch=np.ones_like(wl.touch), bsum=wl.bsum.copy())
    kept = wl._replace(hist=wl.hist.copy(), force=wl.force.copy(), touch=wl.touch.copy(), bsum=wl.bsum.copy())
    for w in (full, kept):
        wall_forces(a.particles, w, a.contact_params, wl.friction, a.dt)
    for k in ("hist", "force", "touch", "bsum"):
        assert np.array_equal(getattr(full, k), getattr(kept, k)), k


def test_an_installed_wall_state_is_evaluated_in_full_whatever_mask_it_carries(walled_sample):
    """The skip mask is the simulation's business: a Walls state handed in with a mask of zeros (as a
    hand-built or restored state might carry) is set to 1 on installation, so no particle whose rows
    of wall force or history are not zero can be skipped."""
    from liqdem.simulation import Simulation
    a = from_dataset(to_dataset(walled_sample))
    a.control = WallControl.undrained(AxisControl.strain_rate(5.0))
    a.run(600)
    assert a.walls.force.any() and not a.walls.touch.all()
    zeroed = a.walls._replace(touch=np.zeros_like(a.walls.touch))
    p = a.particles
    b = Simulation(p.s.copy(), p.radius.copy(), a.cell.h.copy(), a.material, a.integration, a.control,
                   v=p.v.copy(), w=p.w.copy(), walls=zeroed)
    assert b.walls.touch.all() and not zeroed.touch.any()


def test_controls_refuse_the_wrong_boundary(walled_sample):
    with pytest.raises(ParameterError, match="WallControl"):
        walled_sample.control = CellControl.fixed()
    with pytest.raises(ParameterError, match="servo"):
        CellControl.isotropic_servo(1e5)
    with pytest.raises(ParameterError, match="gain"):
        AxisControl.servo(1e5, gain=1.5)


@pytest.mark.slow
def test_walled_interior_against_a_periodic_sample_of_the_same_preparation():
    """The same preparation (UC1's μ_prep, cloud 0.45, 1000 particles, one seed) in walls and in a
    periodic cell: the walled box's global void ratio is raised by the loose wall zone; its interior
    region is close to the periodic sample and carries the applied stress.  "Close" is 0.05 in e: the
    interior of a walled sample comes out denser than the periodic one by 0.015 (this case) to 0.03
    (quick scale, seeds 1–2), which the model chapter's study table shows; a walled cloud mapped into
    the box (the bug this test was written for) made it 0.076 denser here."""
    import numba

    from liqdem import presets
    from liqdem.protocols.preparation import prepare
    numba.set_num_threads(1)
    e = {}
    for boundary in ("periodic", "walls"):
        c = presets.case("UC1", "ci", 2, mu_prep_source="paper", initial_solid_fraction=0.45, boundary=boundary)
        out = prepare(c.preparation, c.material, c.integration, c.seed)
        assert out.converged
        e[boundary] = out.sim.measure()
    w, per = e["walls"], e["periodic"]
    assert w.void_ratio_interior < w.void_ratio and per.void_ratio < w.void_ratio
    assert abs(w.void_ratio_interior - per.void_ratio) < 0.05, (w.void_ratio_interior, per.void_ratio)
    assert w.p_interior == pytest.approx(100e3, rel=0.15)
