"""Dynamic checks: Hertz impact, energy conservation, determinism, restart (the book's model chapter, *Verification*)."""

import math

import numba
import numpy as np
import pytest

from liqdem.state_file import from_dataset, load_sample, save_sample, to_dataset
from liqdem.control import AxisControl, CellControl
from liqdem.measure import elastic_energy, kinetic_energy
from liqdem.packing import random_cloud
from liqdem.params import Integration, Material

from ..helpers import BOX, FREE, R, two_spheres
from liqdem.simulation import Simulation


def _collide(v_rel, dt, r2=R, rolling=None, friction=0.0):
    mat = Material(rolling=rolling, friction=friction)
    sim = two_spheres(-0.002 * R, r2=r2, material=mat, integration=Integration(local_damping=0.0, dt=dt))
    m1, m2 = sim.mass
    sim.v[0] = (v_rel * m2 / (m1 + m2), 0.0, 0.0)
    sim.v[1] = (-v_rel * m1 / (m1 + m2), 0.0, 0.0)
    in_contact = 0
    started = False
    for _ in range(200000):
        sim.run(1)
        if sim.pair_table().touching[0]:
            started = True
            in_contact += 1
        elif started:
            break
    return sim, in_contact * dt


@pytest.mark.parametrize("r2", [R, 0.75 * R])
def test_head_on_collision_duration_and_restitution(r2):
    v_rel = 0.1
    dt = 1e-9
    sim, tc = _collide(v_rel, dt, r2=r2)
    mat = sim.material
    m1, m2 = sim.mass
    mstar = m1 * m2 / (m1 + m2)
    rstar = R * r2 / (R + r2)
    # t_c = 2.9432·δ_max/v with δ_max = (15 m* v² / (16 E* √R*))^{2/5}  (Hertz impact)
    dmax = (15 * mstar * v_rel ** 2 / (16 * mat.effective_modulus * math.sqrt(rstar))) ** 0.4
    t_hertz = 2.9432 * dmax / v_rel
    assert tc == pytest.approx(t_hertz, rel=2e-3)          # ~3000 steps: ±1 step
    v_after = sim.v[1, 0] - sim.v[0, 0]
    assert v_after / v_rel == pytest.approx(1.0, abs=1e-6)  # restitution 1 without damping
    assert sim.v[:, 1:].max() == 0.0                          # head-on stays head-on


def _gas(dt, steps, seed=3):
    """A frictionless, undamped granular gas: 150 spheres at solid fraction 0.3, speeds ~1 m/s."""
    rng = np.random.default_rng(seed)
    radii = R * (0.8 + 0.4 * rng.random(150))
    pos, cell = random_cloud(radii, 0.30, seed, shrink=1.0)
    sim = Simulation.from_packing(pos, radii, cell, Material(rolling=None, friction=0.0),
                                  Integration(local_damping=0.0, dt=dt), FREE)
    sim.v[:] = rng.normal(0.0, 1.0, (150, 3))
    sim.v -= sim.v.mean(axis=0)
    def energy():
        # leapfrog: x_n with v_n = (v_{n-1/2} + v_{n+1/2})/2, so the total is evaluated at one instant
        u = elastic_energy(sim)
        vb, wb = sim.v.copy(), sim.w.copy()
        sim.run(1)
        v = 0.5 * (vb + sim.v)
        w = 0.5 * (wb + sim.w)
        return u + 0.5 * np.sum(sim.mass * np.sum(v * v, 1)) + 0.5 * np.sum(sim.inertia * np.sum(w * w, 1))

    e0 = energy()
    errs, contacts = [], 0
    for _ in range(100):
        sim.run(steps // 100 - 1)
        contacts = max(contacts, sim.measure().n_contacts)
        errs.append(energy() - e0)
    return np.max(np.abs(errs)) / e0, contacts


def test_energy_conserved_without_damping_or_friction():
    err1, contacts = _gas(1e-8, 20000)
    err2, _ = _gas(5e-9, 40000)
    assert contacts > 0            # collisions happened
    assert err1 < 1e-4
    assert err2 < 0.35 * err1      # second order: halving the step divides the error by ~4


def test_affine_cell_motion_without_contacts_gives_zero_stress():
    rng = np.random.default_rng(0)
    radii = np.full(50, R)
    pos, cell = random_cloud(radii, 0.05, 1, shrink=1.0)
    sim = Simulation.from_packing(pos, radii, cell, Material(), Integration(dt=1e-8),
                                  CellControl(AxisControl.strain_rate(-40.0), AxisControl.strain_rate(-40.0),
                                              AxisControl.strain_rate(80.0)))
    s0 = sim.s.copy()
    sim.run(2000)
    m = sim.measure()
    assert m.n_contacts == 0
    assert not m.stress.any() and not m.kinetic_stress.any()
    assert not sim.v.any()                     # particles only ride the affine field
    assert np.array_equal(sim.s, s0)           # fractional positions untouched
    assert sim.strain[2] == pytest.approx(80.0 * sim.time, rel=1e-9)


def test_isochoric_control_keeps_volume(sample):
    v0 = sample.volume
    sample.control = CellControl.undrained(AxisControl.strain_rate(2.0))
    sample.run(3000)
    assert sample.strain[2] > 3000 * sample.dt * 2.0 * 0.99
    assert abs(sample.volume / v0 - 1.0) < 1e-12
    assert sample.strain[0] == pytest.approx(-0.5 * sample.strain[2], rel=1e-12)


def _state(sim):
    return [*sim.particles, *sim.cell, *sim.pairs, *sim.clock]


def _shear(sim, steps):
    sim.control = CellControl.undrained(AxisControl.strain_rate(5.0))
    sim.run(steps)
    return sim


def test_same_inputs_same_bits(dense_sample):
    a = _shear(from_dataset(to_dataset(dense_sample)), 1500)
    b = _shear(from_dataset(to_dataset(dense_sample)), 1500)
    for x, y in zip(_state(a), _state(b)):
        assert np.array_equal(x, y)


def test_thread_count_does_not_change_bits(dense_sample):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 numba threads")
    numba.set_num_threads(2)
    try:
        a = _shear(from_dataset(to_dataset(dense_sample)), 1000)
    finally:
        numba.set_num_threads(1)
    b = _shear(from_dataset(to_dataset(dense_sample)), 1000)
    for x, y in zip(_state(a), _state(b)):
        assert np.array_equal(x, y)


def test_restart_from_checkpoint_equals_uninterrupted(dense_sample, tmp_path):
    a = _shear(from_dataset(to_dataset(dense_sample)), 2400)
    b = _shear(from_dataset(to_dataset(dense_sample)), 1100)
    save_sample(b, tmp_path / "ck.nc", seed=7, stage="test")
    c, attrs = load_sample(tmp_path / "ck.nc")
    assert attrs["kind"] == "sample"
    c.run(1300)
    assert c.step == a.step
    assert a.n_rebuilds > 1
    for x, y in zip(_state(a), _state(c)):
        assert np.array_equal(x, y)
    ma, mc = a.measure(), c.measure()
    assert ma.p == mc.p and ma.q == mc.q
