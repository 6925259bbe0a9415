"""Loud, named errors: bad parameters are refused, blow-ups stop the run with a diagnosis."""

import re

import numpy as np
import pytest

from liqdem.control import AxisControl, CellControl
from liqdem.params import Integration, Material, ParameterError, RollingResistance
from liqdem.simulation import NumericalInstability, Simulation

from ..helpers import BOX, FREE, R, two_spheres


# ---------------------------------------------------------------------------------------- parameters
@pytest.mark.parametrize("kwargs, field, rng", [
    (dict(shear_modulus=-1e9), "Material.shear_modulus", "(0.0, inf)"),
    (dict(shear_modulus=0.0), "Material.shear_modulus", "(0.0, inf)"),
    (dict(friction=-0.1), "Material.friction", "[0.0, inf)"),
    (dict(poisson_ratio=0.5), "Material.poisson_ratio", "(-1.0, 0.5)"),
    (dict(poisson_ratio=-1.0), "Material.poisson_ratio", "(-1.0, 0.5)"),
    (dict(density=0.0), "Material.density", "(0.0, inf)"),
    (dict(density=float("nan")), "Material.density", "(0.0, inf)"),
])
def test_material_refuses_out_of_range(kwargs, field, rng):
    with pytest.raises(ParameterError, match=re.escape(field)) as err:
        Material(**kwargs)
    assert rng in str(err.value)
    assert repr(next(iter(kwargs.values()))) in str(err.value)      # the offending value is shown


@pytest.mark.parametrize("damping", [1.0, -0.1, 1.5])
def test_local_damping_must_be_in_0_1(damping):
    with pytest.raises(ParameterError, match=re.escape("Integration.local_damping")) as err:
        Integration(local_damping=damping)
    assert "[0.0, 1.0)" in str(err.value)


def test_damping_bounds_are_accepted():
    assert Integration(local_damping=0.0).local_damping == 0.0
    assert Integration(local_damping=0.999).local_damping == 0.999


def test_rolling_length_lever_requires_a_length():
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.length")) as err:
        RollingResistance(lever_arm="length")
    assert "lever_arm='length'" in str(err.value)
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.length")) as err:
        RollingResistance(lever_arm="length", length=-1e-6)
    assert "(0.0, inf)" in str(err.value)


@pytest.mark.parametrize("lever", ["contact_radius", "radius"])
def test_rolling_length_refused_when_inactive(lever):
    """A parameter of an inactive model is an error, not silently ignored."""
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.length")) as err:
        RollingResistance(lever_arm=lever, length=1e-5)
    assert repr(lever) in str(err.value)


def test_unknown_lever_arm_and_radius_convention():
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.lever_arm")) as err:
        RollingResistance(lever_arm="diameter")
    for choice in ("contact_radius", "radius", "length"):
        assert repr(choice) in str(err.value)
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.radius")):
        RollingResistance(radius="r_mean")
    with pytest.raises(ParameterError, match=re.escape("RollingResistance.coefficient")):
        RollingResistance(coefficient=-12.0)


@pytest.mark.parametrize("n", [0, 1])
def test_packing_needs_two_particles(n):
    with pytest.raises(ParameterError, match=r"packing: at least 2 particles.*got " + str(n)):
        Simulation(np.full((n, 3), 0.5), np.full(n, R), np.eye(3) * BOX, Material(), Integration())
    with pytest.raises(ParameterError, match=r"packing: at least 2 particles"):
        Simulation.from_packing(np.full((n, 3), BOX / 2), np.full(n, R), np.eye(3) * BOX)


@pytest.mark.parametrize("cell", [np.diag([BOX, BOX, -BOX]),                       # inverted
                                  np.array([[BOX, 0, 0], [0, 0, BOX], [0, BOX, 0]]),  # left-handed
                                  np.diag([BOX, BOX, 0.0]),                        # flat
                                  np.diag([BOX, np.nan, BOX])])
def test_cell_must_have_positive_determinant(cell):
    s = np.array([[0.3, 0.5, 0.5], [0.7, 0.5, 0.5]])
    with pytest.raises(ParameterError, match=r"cell:.*det\(h\) > 0"):
        Simulation(s, np.full(2, R), cell, Material(), Integration())
    with pytest.raises(ParameterError, match=r"cell:.*det\(h\) > 0"):
        Simulation.from_packing(s * BOX, np.full(2, R), cell)


def test_nan_position_or_bad_radius_refused():
    s = np.array([[0.3, 0.5, 0.5], [0.7, np.nan, 0.5]])
    with pytest.raises(ParameterError, match=r"packing: positions"):
        Simulation(s, np.full(2, R), np.eye(3) * BOX, Material(), Integration())
    s[1, 1] = 0.5
    with pytest.raises(ParameterError, match=r"packing: radius"):
        Simulation(s, np.array([R, -R]), np.eye(3) * BOX, Material(), Integration())
    with pytest.raises(ParameterError, match=r"packing: positions must have shape \(2, 3\)"):
        Simulation(s[:, :2], np.full(2, R), np.eye(3) * BOX, Material(), Integration())


def test_axis_control_refuses_bad_targets():
    with pytest.raises(ParameterError, match=re.escape("AxisControl.stress.target")) as err:
        AxisControl.stress(-1)
    assert "(0.0, inf)" in str(err.value)
    with pytest.raises(ParameterError, match=re.escape("AxisControl.stress.gain")):
        AxisControl.stress(100e3, gain=0.0)
    with pytest.raises(ParameterError, match=re.escape("AxisControl.strain_rate.rate")):
        AxisControl.strain_rate(float("inf"))


def test_cell_control_refuses_three_isochoric_axes():
    iso = AxisControl.isochoric()
    with pytest.raises(ParameterError, match=r"CellControl: 'isochoric'"):
        CellControl(iso, iso, iso)
    dev = AxisControl.deviator(60e3, 1.0, 1.0, 100e3)
    with pytest.raises(ParameterError, match=r"CellControl: at most one axis.*'deviator'"):
        CellControl(iso, dev, dev)
    with pytest.raises(ParameterError, match=r"CellControl\.y must be an AxisControl"):
        CellControl(iso, "stress", dev)


def test_run_refuses_negative_steps_and_unknown_stop():
    sim = two_spheres(1e-3 * R)
    with pytest.raises(ParameterError, match=r"run: nsteps = -1 must be ≥ 0"):
        sim.run(-1)
    with pytest.raises(ParameterError, match=r"run: stop kind 'q_abov' is not one of") as err:
        sim.run(10, stop=("q_abov", 1e3))
    assert "q_above" in str(err.value) and "p_below" in str(err.value)
    assert sim.step == 0                     # nothing ran
    assert sim.run(0) is False and sim.step == 0


# ---------------------------------------------------------------------------------------- blow-ups
def test_nan_velocity_stops_with_step_and_particle(sample):
    sample.run(7)
    step0 = sample.step
    bad = 123
    sample.v[bad, 1] = np.nan
    with pytest.raises(NumericalInstability) as err:
        sample.run(100)
    msg = str(err.value)
    assert f"step {step0}:" in msg
    ids = [int(x) for x in re.search(r"particles \[([0-9, ]+)\]", msg).group(1).split(",")]
    assert bad in ids
    assert "non-finite" in msg
    assert sample.step == step0              # the failing step is not counted


def test_nan_in_an_isolated_particle_names_only_that_particle():
    sim = two_spheres(-0.5 * R)              # apart: the NaN cannot spread through a contact
    sim.w[1, 2] = np.nan
    with pytest.raises(NumericalInstability, match=r"step 0: non-finite .* particles \[1\]"):
        sim.run(10)


def test_runaway_overlap_names_both_particles_and_the_ratio():
    # 50 m/s head on with dt = 1 µs: 5e-5 m (0.58 R) per step, the spheres leap into each other
    # (the Hertz impact would stop at δ/R ≈ 0.19, contact time ≈ 1 µs: dt must be ≲ 0.05 µs)
    sim = two_spheres(-0.02 * R, integration=Integration(local_damping=0.0, dt=1e-6))
    sim.v[0] = (25.0, 0.0, 0.0)
    sim.v[1] = (-25.0, 0.0, 0.0)
    with pytest.raises(NumericalInstability) as err:
        sim.run(1000)
    msg = str(err.value)
    assert "runaway overlap between particles 0 and 1" in msg
    ratio = float(re.search(r"δ/min\(R_i,R_j\) = ([0-9.eE+-]+)", msg).group(1))
    assert ratio > sim.integration.overlap_limit
    # the ratio is the overlap of the state where the run stopped (3 significant digits)
    x = sim.positions
    overlap = 2 * R - np.linalg.norm(x[1] - x[0])
    assert ratio == pytest.approx(overlap / R, rel=2e-3)
    assert f"step {sim.step}:" in msg
    assert "overlap_limit 0.25" in msg
