"""A campaign's cases on several numba threads each (--threads): the same results, bit for bit."""

import numba
import numpy as np
import pytest
import xarray as xr

from liqdem.campaign import run_campaign
from liqdem.cli import main
from liqdem.params import ParameterError

SPEC = ("name: a\nout: {out}\ngrid:\n  test: [UC1]\n  seed: [1]\n  scale: [ci]\n"
        "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")


def test_threads_per_case_change_no_bit(tmp_path):
    """One case prepared and sheared on two threads gives the file of one thread (the kernels' sums do not
    depend on the thread count, tests/physics/test_dynamics.py), so a long case may use every core."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 numba threads")
    files = {}
    for t in (1, 2):
        spec = tmp_path / f"c{t}.yaml"
        spec.write_text(SPEC.format(out=f"out{t}"))
        r = run_campaign(spec, workers=1, quiet=True, threads=t)
        assert r["run"] == 1
        files[t] = xr.load_dataset(r["dataset"])
        h = xr.load_dataset(tmp_path / f"out{t}" / "cases" / "test=UC1__seed=1__scale=ci" / "UC1.nc")
        assert int(h.attrs["threads"]) == t                 # the test ran on that many threads
    for v in files[1].data_vars:
        if v == "sample_wall_s" or v.endswith("_wall_s"):
            continue                                    # wall-clock seconds
        assert np.array_equal(files[1][v].values, files[2][v].values, equal_nan=files[1][v].dtype.kind == "f"), v


def test_threads_out_of_range_are_refused(tmp_path):
    spec = tmp_path / "c.yaml"
    spec.write_text(SPEC.format(out="out"))
    for bad in (0, numba.config.NUMBA_NUM_THREADS + 1, True):
        with pytest.raises(ParameterError, match=r"threads = .* must be an integer in \[1, "):
            run_campaign(spec, workers=1, quiet=True, threads=bad)
    assert main(["campaign", str(spec), "--quiet", "--threads", "0"]) == 2
    assert not (tmp_path / "out").exists()
