"""Rigid-body and periodic invariance of the contact forces (the book's model chapter; verification list in its *Summary*).

* translating a packing through the periodic cell changes no force;
* rotating the cell, the positions and every vector of the state (velocities, angular velocities,
  contact history, cell velocity gradient) rotates the forces and the stress, σ' = Q σ Qᵀ;
* a contact that reaches across a face, an edge or a corner of the cell is the same contact as
  in the middle of the cell (minimum image), bit for bit.
"""

import math

import numpy as np
import pytest

from liqdem.state_file import from_dataset, to_dataset
from liqdem.control import AxisControl, CellControl
from liqdem.measure import contact_arrays, stress_tensor
from liqdem.params import Integration, Material, RollingResistance
from liqdem.simulation import Simulation

from ..helpers import BOX, FREE, R


def _rotation(axis, angle):
    """Rotation matrix of ``angle`` (rad) about ``axis`` (Rodrigues)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * kx @ kx


Q = _rotation((1.0, 2.0, 3.0), 0.7)


def _by_pair(c):
    """Contact arrays keyed by (i, j)."""
    return {(int(i), int(j)): k for k, (i, j) in enumerate(zip(c["i"], c["j"]))}


def _assert_same_contacts(ca, cb, fn_rtol):
    ka, kb = _by_pair(ca), _by_pair(cb)
    assert ka.keys() == kb.keys()
    assert len(ka) > 100
    keys = sorted(ka)
    fa = ca["fn"][[ka[k] for k in keys]]
    fb = cb["fn"][[kb[k] for k in keys]]
    np.testing.assert_allclose(fb, fa, rtol=fn_rtol, atol=0.0)
    np.testing.assert_allclose(np.sort(cb["fn"]), np.sort(ca["fn"]), rtol=fn_rtol, atol=0.0)
    return keys, ka, kb


# ---------------------------------------------------------------------------------------- translation
def test_translation_changes_no_force(sample):
    ca = contact_arrays(sample)
    sig_a = stress_tensor(sample, ca)
    assert np.abs(ca["ft"]).max() > 0.0           # the prepared sample carries shear history
    shift = np.array([0.37, 0.11, 0.73])
    builds = sample.n_rebuilds
    sample.s += shift                              # the list is rebuilt (history carried by (i, j))
    sample.refresh_forces()
    assert sample.n_rebuilds == builds + 1
    cb = contact_arrays(sample)
    keys, ka, kb = _assert_same_contacts(ca, cb, 1e-9)
    ia = [ka[k] for k in keys]
    ib = [kb[k] for k in keys]
    scale = np.abs(ca["force_i"]).max()
    np.testing.assert_allclose(cb["force_i"][ib], ca["force_i"][ia], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(cb["branch"][ib], ca["branch"][ia], rtol=0, atol=1e-12 * R)
    sig_b = stress_tensor(sample, cb)
    np.testing.assert_allclose(sig_b, sig_a, rtol=0, atol=1e-9 * np.linalg.norm(sig_a))


# ---------------------------------------------------------------------------------------- rotation
def _rotated_dataset(ds, q):
    """The sample Dataset of the same packing seen in a frame rotated by ``q``: h → q h, x → q x,
    every vector of the state → q·vector, the velocity gradient → q L qᵀ; fractional positions unchanged."""
    out = ds.copy(deep=True)
    for name in ("position", "velocity", "angular_velocity", "pair_shear_force", "pair_rolling_moment"):
        out[name].values[...] = ds[name].values @ q.T
    for name in ("cell", "reference_cell", "build_cell"):
        out[name].values[...] = q @ ds[name].values
    out["cell_velocity_gradient"].values[...] = q @ ds["cell_velocity_gradient"].values @ q.T
    return out


def test_rotation_rotates_forces_and_stress(sample):
    ds = to_dataset(sample)
    a = from_dataset(ds)
    b = from_dataset(_rotated_dataset(ds, Q))
    a.control = FREE
    b.control = FREE
    ca, cb = contact_arrays(a), contact_arrays(b)
    keys, ka, kb = _assert_same_contacts(ca, cb, 1e-9)
    ia = [ka[k] for k in keys]
    ib = [kb[k] for k in keys]
    scale = np.abs(ca["force_i"]).max()
    np.testing.assert_allclose(cb["force_i"][ib], ca["force_i"][ia] @ Q.T, rtol=0, atol=1e-9 * scale)
    sig_a = stress_tensor(a, ca)
    sig_b = stress_tensor(b, cb)
    np.testing.assert_allclose(sig_b, Q @ sig_a @ Q.T, rtol=0, atol=1e-9 * np.linalg.norm(sig_a))
    # the invariants agree as well (eigenvalues of the symmetric part: Love–Weber stress is only
    # symmetric to the unbalanced torques of the packing)
    assert np.trace(sig_b) == pytest.approx(np.trace(sig_a), rel=1e-9)
    np.testing.assert_allclose(np.linalg.eigvalsh(sig_b + sig_b.T), np.linalg.eigvalsh(sig_a + sig_a.T),
                               rtol=0, atol=1e-9 * np.linalg.norm(sig_a))


def test_rotation_with_tangential_history_and_motion(sample):
    """Shear first (non-zero history, velocities, spins, cell velocity gradient), rotate the whole
    state, take one step in both frames: the pair outputs and the new velocities rotate with Q.

    Local damping is switched off for the step: PFC damping acts per Cartesian component
    (F_k − α|F_k|sign v_k) and is frame-dependent by construction; the pair forces are not.
    """
    sample.control = CellControl.undrained(AxisControl.strain_rate(5.0))
    sample.run(300)
    assert np.abs(sample.vgrad).max() > 0.0
    ds = to_dataset(sample)
    a = from_dataset(ds)
    b = from_dataset(_rotated_dataset(ds, Q))
    for sim in (a, b):
        sim.control = FREE
        sim.integration = sim.integration.replace(local_damping=0.0)
    assert a.dt == b.dt
    assert np.abs(a.pair_table().shear_force).max() > 0.0 and np.abs(a.w).max() > 0.0
    a.run(1)
    b.run(1)
    ta, tb = a.pair_table(), b.pair_table()
    assert np.array_equal(ta.i, tb.i) and np.array_equal(ta.j, tb.j)
    assert a.n_rebuilds == b.n_rebuilds
    assert ta.touching.sum() > 100 and np.array_equal(ta.touching, tb.touching)
    np.testing.assert_allclose(tb.normal_force, ta.normal_force, rtol=1e-8, atol=0.0)

    def rotated_close(xb, xa, what):
        scale = np.abs(xa).max()
        assert scale > 0.0, what
        np.testing.assert_allclose(xb, xa @ Q.T, rtol=0, atol=1e-8 * scale, err_msg=what)

    rotated_close(tb.force_on_i, ta.force_on_i, "force on i")
    rotated_close(tb.torque_on_i, ta.torque_on_i, "torque on i")
    rotated_close(tb.torque_on_j, ta.torque_on_j, "torque on j")
    rotated_close(tb.shear_force, ta.shear_force, "shear force history")
    rotated_close(tb.rolling_moment, ta.rolling_moment, "rolling moment history")
    rotated_close(b.v, a.v, "velocity after the step")
    rotated_close(b.w, a.w, "angular velocity after the step")
    np.testing.assert_array_equal(ta.sliding, tb.sliding)
    np.testing.assert_array_equal(ta.rolling_at_limit, tb.rolling_at_limit)
    sig_a, sig_b = a.measure().stress, b.measure().stress
    np.testing.assert_allclose(sig_b, Q @ sig_a @ Q.T, rtol=0, atol=1e-8 * np.linalg.norm(sig_a))


# ---------------------------------------------------------------------------------------- periodic images
# branch of the pair in fractional units: an oblique direction, 2R − δ long, rounded to a multiple of
# 2^-24 so that 1 − u/2, 0.5 ± u/2 and their differences are exact: the minimum-image branch is then
# the same bits wherever the pair sits in the cell.
_DIR = np.array([0.8, 0.5, 0.33]) / np.linalg.norm([0.8, 0.5, 0.33])
_U = np.round(_DIR * (2 * R - 4e-3 * R) / BOX * 2 ** 24) / 2 ** 24


def _pair_sim(straddle):
    """Two spheres with branch ``_U``; the axes in ``straddle`` cross the cell boundary."""
    sa = 0.5 - _U / 2
    sb = 0.5 + _U / 2
    for k in straddle:
        sa[k] = 1.0 - _U[k] / 2
        sb[k] = _U[k] / 2
    mat = Material(friction=0.4, rolling=RollingResistance(coefficient=0.5, lever_arm="radius"))
    sim = Simulation(np.array([sa, sb]), np.array([R, R]), np.eye(3) * BOX, mat,
                     Integration(local_damping=0.0, dt=2e-9), FREE)
    t = np.cross(_DIR, (0.0, 0.0, 1.0))
    sim.v[0] = 0.02 * t / np.linalg.norm(t)             # tangential sliding velocity (m/s)
    sim.v[1] = -0.01 * _DIR                              # a little normal approach as well
    sim.w[0] = (30.0, -20.0, 10.0)                       # spin: rolling and twisting
    return sim


def _assert_same_pair_outputs(a, b):
    for name in ("force_on_i", "torque_on_i", "torque_on_j"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize("straddle, where", [((0,), "face"), ((0, 2), "edge"), ((0, 1, 2), "corner")])
def test_contact_across_the_boundary_equals_interior_contact(straddle, where):
    inner = _pair_sim(())
    outer = _pair_sim(straddle)
    ti, to = inner.pair_table(), outer.pair_table()
    assert len(ti) == 1 and len(to) == 1, where
    assert ti.normal_force[0] > 0.0
    assert to.normal_force[0] == ti.normal_force[0]
    _assert_same_pair_outputs(to, ti)
    # one step with tangential velocity: the shear force and the rolling moment are identical bits
    inner.run(1)
    outer.run(1)
    ti, to = inner.pair_table(), outer.pair_table()
    assert np.abs(ti.shear_force).max() > 0.0 and np.abs(ti.rolling_moment).max() > 0.0
    np.testing.assert_array_equal(to.shear_force, ti.shear_force)
    np.testing.assert_array_equal(to.rolling_moment, ti.rolling_moment)
    _assert_same_pair_outputs(to, ti)
    np.testing.assert_array_equal(outer.v, inner.v)
    np.testing.assert_array_equal(outer.w, inner.w)
    # later steps start from positions that round differently near 0, 0.5 and 1: equal to round-off
    inner.run(50)
    outer.run(50)
    ti, to = inner.pair_table(), outer.pair_table()
    assert ti.normal_force[0] > 0.0
    assert to.normal_force[0] == pytest.approx(ti.normal_force[0], rel=1e-10)
    for name in ("shear_force", "rolling_moment"):               # N, N m
        want = getattr(ti, name)
        np.testing.assert_allclose(getattr(to, name), want, rtol=0, atol=1e-10 * np.abs(want).max())
    np.testing.assert_allclose(outer.v, inner.v, rtol=0, atol=1e-10 * np.abs(inner.v).max())
