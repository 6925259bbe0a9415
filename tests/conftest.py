import os

os.environ.setdefault("MPLBACKEND", "Agg")

import numba  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def one_thread():
    """Tests run single-threaded (small systems); the thread-count test sets 2 itself."""
    numba.set_num_threads(1)


@pytest.fixture(scope="session")
def dense_sample():
    """A small packing prepared by the paper's protocol (μ_prep = 0.12, 20 → 100 kPa), N = 400.

    Built once per test session (a few seconds); tests copy it before changing it.
    """
    from liqdem.params import Integration, Material
    from liqdem.protocols.preparation import PreparationConfig, prepare

    numba.set_num_threads(1)
    cfg = PreparationConfig(n_particles=400, mu_prep=0.12, servo_gain=50.0, ufr_tol=1e-4)
    out = prepare(cfg, Material(), Integration(), seed=7)
    assert out.converged
    return out.sim


@pytest.fixture
def sample(dense_sample):
    from liqdem.checkpoint import from_dataset, to_dataset
    return from_dataset(to_dataset(dense_sample))
