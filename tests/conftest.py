import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("LIQDEM_ALLOW_DIRTY", "1")   # the tests' campaigns run on working trees (one test unsets it)

import liqdem  # noqa: E402,F401  (sets numba's cache folder and threading layer before numba is configured)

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
    from liqdem.state_file import from_dataset, to_dataset
    return from_dataset(to_dataset(dense_sample))


@pytest.fixture(scope="session")
def ci_sample(tmp_path_factory):
    """``ci_sample(test, directory)`` puts the ci-scale sample (seed 1, this configuration) of ``test``
    into ``directory`` as ``<sample>.sample.nc`` and returns its path.

    Each sample is made once per session: copied from ``data/ci`` (the claims tests' data) or, if set, from
    ``$LIQDEM_CI_SAMPLES`` when a file there was made with this configuration, else prepared under pytest's
    temporary folder (20-40 s on one core).
    """
    import shutil
    from pathlib import Path

    from liqdem import api, presets

    root = Path(__file__).resolve().parents[1]
    store = tmp_path_factory.mktemp("ci_samples")
    made = {}

    def get(test, directory):
        sid = presets.sample_of(test)
        if sid not in made:
            c = presets.case(sid, "ci", 1)
            path = store / f"{sid}.sample.nc"
            sources = [root / "data" / "ci"] + ([Path(os.environ["LIQDEM_CI_SAMPLES"])]
                                                 if os.environ.get("LIQDEM_CI_SAMPLES") else [])
            for src in sources:
                if (src / path.name).is_file():
                    shutil.copyfile(src / path.name, path)
                    try:
                        api.prepare_case(c, path, progress=_refuse)  # reuses a matching file, else raises
                        break
                    except _Prepares:
                        path.unlink(missing_ok=True)
            if not path.is_file():
                api.prepare_case(c, path)
            made[sid] = path
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        return Path(shutil.copyfile(made[sid], directory / made[sid].name))

    return get


class _Prepares(Exception):
    """A copied sample did not match: prepare_case began a preparation."""


def _refuse(*_):
    raise _Prepares


SLOW_FIXTURES = ("claims_dir", "claims_data", "claims_results", "ci_dir")
"""Fixtures that run a whole data set (``liqdem run all``: minutes at ci scale, ten at quick): a test that uses
one is a long simulation, marked ``slow`` here so that ``-m "not slow"`` leaves it out."""


QUICK_FIXTURES = ("claims_dir", "claims_data", "claims_results")
"""Fixtures on the quick data set.  Under pytest-xdist (``make test`` runs two workers, ``--dist loadgroup``)
the tests that use one share the group ``quick_data``, so that one worker makes the data set while the other
runs the rest; every other test runs with the tests of its module (its group is the module's path), so that a
module's fixtures are built once and its tests keep their order."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        used = set(getattr(item, "fixturenames", ()))
        if used & set(SLOW_FIXTURES):
            item.add_marker(pytest.mark.slow)
        item.add_marker(pytest.mark.xdist_group("quick_data" if used & set(QUICK_FIXTURES)
                                                else item.nodeid.split("::")[0]))
