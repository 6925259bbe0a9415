"""Stress measures and Thornton's FCC check (the book's model chapter, *Periodic cell and its control*).

* Love–Weber trace identity Σ_c f_n ℓ = 3 p' V and the ⟨f_n⟩ bookkeeping of §6;
* the stress the servo acts on (the stepper's block sums) is the Love–Weber stress of measure();
* a face-centred cubic array of equal frictional spheres without rolling resistance, compressed
  axially at constant lateral stress, peaks at σ1/σ3 = 2(1+μ)/(1−μ) (Thornton 1979; geoLAMMPS
  example ``Thornton_FCC``), and after its in-plane contacts open follows the exact finite-strain
  value 2t(t+μ)/(1−μt), t = L_z/L_x the slope of the sliding contacts.
"""

import math

import numpy as np
import pytest

from liqdem.control import AxisControl, CellControl
from liqdem.measure import contact_arrays
from liqdem.params import Integration, Material
from liqdem.simulation import Simulation

from ..helpers import R, assert_load_state_is_measure, hertz_force


# ---------------------------------------------------------------------------------------- Love–Weber
def test_love_weber_trace_identity(sample):
    c = contact_arrays(sample)
    m = sample.measure()
    ell = np.linalg.norm(c["branch"], axis=1)
    lhs = float(np.sum(c["fn"] * ell))
    rhs = 3.0 * m.p * sample.volume
    # tr σ V = Σ −f·d = Σ f_n ℓ − Σ f_t·d and the shear force is tangential: exact to round-off
    assert lhs == pytest.approx(rhs, rel=1e-10)
    assert m.p == pytest.approx(100e3, rel=0.01)
    assert m.n_contacts == c["fn"].size > 0


def test_mean_normal_force_bookkeeping(sample):
    """⟨f_n⟩ vs 3p'V/(N_c⟨ℓ⟩): equal if f_n and ℓ were uncorrelated (the book's model chapter, *Expected magnitudes*)."""
    c = contact_arrays(sample)
    m = sample.measure()
    ell = np.linalg.norm(c["branch"], axis=1)
    assert np.mean(c["fn"] * ell) == pytest.approx(3.0 * m.p * sample.volume / m.n_contacts, rel=1e-10)
    predicted = 3.0 * m.p * sample.volume / (m.n_contacts * ell.mean())
    assert m.fn_mean == pytest.approx(float(c["fn"].mean()), rel=1e-12)
    assert m.fn_mean == pytest.approx(predicted, rel=0.10)


def test_servo_stress_equals_measured_stress(sample):
    """The stepper's p', q (block sums, before the particle update) equal measure()'s at rest."""
    assert sample.control.z.mode == "stress"          # still on the preparation servo
    sample.run(400)
    m = sample.measure()
    assert m.unbalanced_force_ratio < 1e-3
    assert sample.last_p == pytest.approx(m.p, rel=0.01)
    assert sample.last_q == pytest.approx(m.q, abs=0.01 * m.p)
    # at rest the two agree far better than the 1 % asked for
    assert sample.last_p == pytest.approx(m.p, rel=1e-6)
    assert sample.last_q == pytest.approx(m.q, abs=1e-6 * m.p)


def test_load_state_equals_measure_periodic(sample):
    sample.reset_strain_origin()
    sample.control = CellControl.undrained(AxisControl.strain_rate(20.0))
    assert_load_state_is_measure(sample)


# ---------------------------------------------------------------------------------------- Thornton FCC
def _fcc(mu, sigma3, cells=3):
    """FCC array of 4·cells³ spheres of radius R, isotropically compressed to ``sigma3`` (analytic).

    Each sphere has 12 contacts at distance ℓ = a/√2 (a the cubic cell edge), so
    p' = (1/V)·Σ f_n ℓ / 3 = 8 f_n ℓ / a³; the overlap δ that gives p' = σ3 is found by bisection.
    """
    mat = Material(friction=mu, rolling=None)

    def p_of(delta):
        ell = 2 * R - delta
        return 8.0 * hertz_force(delta, material=mat) * ell / (math.sqrt(2.0) * ell) ** 3

    lo, hi = 0.0, 0.05 * R
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if p_of(mid) < sigma3 else (lo, mid)
    a = math.sqrt(2.0) * (2 * R - lo)
    basis = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(cells) for j in range(cells) for k in range(cells)], float)
    s = ((grid[:, None, :] + basis[None, :, :]).reshape(-1, 3) + 0.25) / cells
    return s, np.eye(3) * cells * a, mat


def _thornton_run(mu, sigma3, rate=5.0, gain=500.0, steps=10000, chunk=100):
    s, h, mat = _fcc(mu, sigma3)
    lateral = AxisControl.stress(sigma3, gain=gain, max_rate=10.0)
    ctrl = CellControl(lateral, lateral, AxisControl.strain_rate(rate))
    sim = Simulation(s, np.full(s.shape[0], R), h, mat, Integration(local_damping=0.7), ctrl)
    m0 = sim.measure()
    rec = []
    for _ in range(steps // chunk):
        sim.run(chunk)
        m = sim.measure()
        s_r = 0.5 * (m.stress[0, 0] + m.stress[1, 1])
        t = sim.h[2, 2] / sim.h[0, 0]
        rec.append(dict(ratio=m.stress[2, 2] / s_r, s_r=s_r, sxx=m.stress[0, 0], syy=m.stress[1, 1],
                        z=m.coordination_number, slide=m.sliding_fraction, ea=m.axial_strain,
                        geo=2 * t * (t + mu) / (1 - mu * t)))
    return m0, rec, sim


def test_thornton_fcc_peak_stress_ratio():
    mu, sigma3 = 0.3, 100e3
    m0, rec, sim = _thornton_run(mu, sigma3)
    # the analytic start: isotropic, 12 contacts per sphere, p' = σ3
    assert m0.coordination_number == 12.0
    np.testing.assert_allclose(np.diag(m0.stress), sigma3, rtol=1e-9)
    thornton = 2 * (1 + mu) / (1 - mu)
    ratio = np.array([r["ratio"] for r in rec])
    k = int(np.argmax(ratio))
    assert 0 < k < len(rec) - 1                      # a real peak inside the run
    assert ratio[k] == pytest.approx(thornton, rel=0.03)
    # the lateral servo holds σ3 (proportional control lags by rate/gain) and x, y stay equal
    for r in rec:
        assert r["s_r"] == pytest.approx(sigma3, rel=0.02)
        assert r["sxx"] == pytest.approx(r["syy"], rel=1e-9)
    # at the peak the in-plane contacts have opened (Z 12 → 8) and every remaining contact slides
    peak = rec[k]
    assert peak["z"] == 8.0 and peak["slide"] == 1.0
    # afterwards the ratio is the exact finite-strain value for the tilted sliding contacts
    after = [r for r in rec if r["z"] == 8.0]
    assert len(after) > 10
    for r in after:
        assert r["ratio"] == pytest.approx(r["geo"], rel=1e-4)
    # no non-affine motion develops in the perfect lattice
    assert np.abs(sim.v).max() < 1e-9 and np.abs(sim.w).max() < 1e-6


def test_thornton_fcc_peak_converges_as_overlaps_vanish():
    """The peak falls short of 2(1+μ)/(1−μ) only through the strain needed to open the in-plane
    contacts (it tilts the sliding contacts off 45°); at 10 kPa the overlaps are 5× smaller."""
    mu = 0.3
    thornton = 2 * (1 + mu) / (1 - mu)
    gaps = []
    for sigma3 in (100e3, 10e3):
        _, rec, _ = _thornton_run(mu, sigma3, steps=4000 if sigma3 < 50e3 else 10000)
        gaps.append(thornton - max(r["ratio"] for r in rec))
    assert 0 < gaps[1] < 0.4 * gaps[0]
    assert gaps[1] < 0.005 * thornton
