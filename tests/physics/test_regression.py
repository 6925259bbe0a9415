"""Frozen regression reference: a change that alters results shows up as a diff here.

The reference (``tests/data/regression_reference.nc``, made by
``tests/data/make_regression_reference.py``) holds the contact forces, contact history, stress and
particle state of a 300-particle packing after 400 steps of mixed control (x stress servo,
y isochoric, z strain rate) with friction and rolling resistance at a fixed time step.

It is compared **exactly** on every x86-64 host.  The kernels are compiled without fast-math, so the
CPU's vector width and FMA units change no result, and nothing compared goes through numpy's AVX-512
loops or through BLAS (the stress sum is a fixed-order loop, :mod:`liqdem.kernels.sums`; the reference was
regenerated for it, which moved its stress by 1.6e-15 relative and nothing else): whichever OpenBLAS kernels
are loaded (``tests/test_machine_bits.py``).  Checked: the reference, made on a znver5 host, is matched
bit for bit there under the Sandybridge, Haswell and SkylakeX kernel sets.  On another architecture the last
bits may move and 400 steps amplify them, so there:

* contact set, and the sliding / rolling-at-limit flags: exact;
* forces, moments and stress: within 1e-6 of the largest value of the variable;
* positions within 1e-10 of the mean radius, velocities and spins within 1e-5 of the largest one.

A change of the physics moves these by 1e-3 or more.  Regenerate the reference only when a change of results is intended, and say so in the commit.
"""

import platform
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr


DATA = Path(__file__).resolve().parents[1] / "data"
sys.path.insert(0, str(DATA))
import make_regression_reference as ref  # noqa: E402

FORCE_VARIABLES = ("normal_force", "force_on_i", "shear_force", "rolling_moment", "stress")


@pytest.fixture(scope="module")
def reference():
    with xr.open_dataset(ref.REFERENCE) as ds:
        return ds.load()


@pytest.fixture(scope="module")
def same_cpu():
    """True where everything must match exactly: an x86-64 host, whichever BLAS it runs."""
    return platform.machine() == "x86_64"


def _tol(same_cpu, cross):
    return 0.0 if same_cpu else cross


@pytest.fixture(scope="module")
def now(reference):
    return ref.state_after_steps(ref.start_simulation(), int(reference.attrs["steps"]))


def test_reference_exercises_every_branch(reference):
    status = reference["contact_status"].values
    assert reference.sizes["contact"] > 500
    assert (status & 1).sum() > 0, "no sliding contact: the Coulomb cap is not exercised"
    assert (status & 2).sum() > 0, "no rolling contact at its limit: the rolling cap is not exercised"
    assert np.abs(reference["rolling_moment"].values).max() > 0.0


def test_same_contacts_and_flags(reference, now):
    for name in ("contact_i", "contact_j", "contact_status"):
        assert np.array_equal(now[name].values, reference[name].values), name


@pytest.mark.parametrize("name", FORCE_VARIABLES)
def test_forces_match_reference(reference, now, name, same_cpu):
    want = reference[name].values
    np.testing.assert_allclose(now[name].values, want, rtol=0.0, atol=_tol(same_cpu, 1e-6) * np.abs(want).max())


def test_particle_state_matches_reference(reference, now, same_cpu):
    r_mean = float(np.mean(xr.open_dataset(ref.START)["radius"].values))
    np.testing.assert_allclose(now["position"].values, reference["position"].values, rtol=0.0,
                               atol=_tol(same_cpu, 1e-10) * r_mean)
    np.testing.assert_allclose(now["cell"].values, reference["cell"].values, rtol=_tol(same_cpu, 1e-13), atol=0.0)
    for name in ("velocity", "angular_velocity"):
        want = reference[name].values
        np.testing.assert_allclose(now[name].values, want, rtol=0.0, atol=_tol(same_cpu, 1e-5) * np.abs(want).max())
