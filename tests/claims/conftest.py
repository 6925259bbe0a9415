"""Session fixtures: the data sets the claims are decided on, each produced once.

The paper's claims are asserted on the ``quick`` data set (4000 particles, seed 1), where they are
meant to hold: ``data/quick`` under the repository root is used when its files are valid and were
made by the current configuration (``liqdem run`` skips up-to-date files and reruns the others, so
after ``make book`` at the same commit nothing runs; else about ten minutes on two cores).  The
``ci`` data set (``data/ci``, 1000 particles, a minute) serves the tests that need a data set but
not the paper's numbers.  ``LIQDEM_CLAIMS_DATA`` points the claims elsewhere; ``LIQDEM_CLAIMS_REUSE=1``
uses the files there as they are (valid, but possibly made by an older configuration) and runs
nothing, for working on the criteria.
"""

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _data(scale: str, default: Path, env: str | None = None) -> Path:
    d = Path(os.environ.get(env, default)) if env else default
    if env and os.environ.get("LIQDEM_CLAIMS_REUSE") == "1":
        from liqdem.claims import TESTS
        from liqdem.schema import validate_file
        for t in TESTS:
            problems = validate_file(d / f"{t}.nc")
            assert not problems, f"{d / f'{t}.nc'}: {problems[0]}"
        return d
    import fcntl

    from liqdem.cli import main
    d.parent.mkdir(parents=True, exist_ok=True)
    # one process at a time (pytest-xdist workers): the first makes the data set, the next finds it up to date
    with open(d.parent / f".{d.name}.pytest-lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        rc = main(["run", "all", "--scale", scale, "--out", str(d), "--quiet"])
    assert rc == 0, f"liqdem run all --scale {scale} --out {d} failed with status {rc}"
    return d


@pytest.fixture(scope="session")
def claims_dir():
    """The data set the paper's claims are decided on: the quick scale."""
    return _data("quick", ROOT / "data" / "quick", "LIQDEM_CLAIMS_DATA")


@pytest.fixture(scope="session")
def ci_dir():
    """The ci-scale data set, for tests that need files of every kind but not the paper's numbers."""
    return _data("ci", ROOT / "data" / "ci")


@pytest.fixture(scope="session")
def claims_data(claims_dir):
    from liqdem import claims
    return claims.load(claims_dir)


@pytest.fixture(scope="session")
def claims_results(claims_data):
    from liqdem import claims
    hist, samples = claims_data
    return {r.claim_id: r for r in claims.evaluate(hist, samples)}
