"""The same bits on any x86-64 machine with AVX2 and FMA, whichever BLAS kernels numpy loads and whatever
the import order.

Two things made one seed give other bits on an AVX-512 CPU: numpy's AVX-512 loops of ``power``, ``log``,
``arccos``, ``arcsin``, ``cos`` and ``sin``, which round some last bits differently from the C library (our
paths call the C library per element: :func:`liqdem.packing.elementwise`), and OpenBLAS's per-CPU kernels in
the matrix products of the measurements (our paths sum them in compiled loops of a fixed order:
:mod:`liqdem.kernels.sums`).  The probe below computes what the package stores -- a regression run's state
and stress, a walled specimen's wall, Love–Weber, interior and kinetic stresses, a new packing's fractional
coordinates in a sheared cell -- under each OpenBLAS kernel set this CPU can run, with numpy imported before
liqdem and after it, and requires one digest.  Beside it the probe digests a plain numpy ``a.T @ b``: those
bits do follow the kernel set, which shows that the kernels were really switched (the test cannot pass
because every run happened to load the same kernels).
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from liqdem import api, ncio, presets
from liqdem.packing import cubes, elementwise, logs


def test_cubes_and_logs_are_the_c_librarys_element_by_element():
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.uniform(0.5e-4, 1.2e-4, 1000), rng.uniform(0.1, 10.0, 997), [1.0, 2.0, 0.75]])
    x = x.reshape(2, -1)
    c, lg = cubes(x), logs(x)
    assert c.shape == lg.shape == x.shape and c.dtype == lg.dtype == np.float64
    for v, cv, lv in zip(x.ravel(), c.ravel(), lg.ravel()):
        assert cv == math.pow(v, 3.0) and lv == math.log(v)
    assert elementwise(math.acos, np.array(0.5)).shape == ()
    assert elementwise(math.asin, np.zeros((0, 3))).shape == (0, 3)


def test_the_fixed_order_sums_are_the_matrix_products():
    from liqdem.kernels.sums import cell_inverse, outer_sum, rows_times_transpose, weighted_outer_sum
    rng = np.random.default_rng(3)
    a, b, w = rng.normal(size=(4000, 3)), rng.normal(size=(4000, 3)), rng.uniform(0.0, 1.0, 4000)
    np.testing.assert_allclose(outer_sum(a, b), a.T @ b, rtol=1e-12, atol=1e-12 * np.abs(a.T @ b).max())
    want = (a * w[:, None]).T @ b
    np.testing.assert_allclose(weighted_outer_sum(a, b, w), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    m = rng.normal(size=(3, 3))
    np.testing.assert_allclose(rows_times_transpose(a, m), a @ m.T, rtol=1e-13, atol=1e-14)
    diag = np.diag([1.7e-3, 2.3e-3, 3.1e-3])
    assert np.array_equal(cell_inverse(diag), np.linalg.inv(diag))       # LAPACK's bits on a diagonal cell
    np.testing.assert_allclose(cell_inverse(m) @ m, np.eye(3), atol=1e-12)


_PROBE = r"""
import hashlib, json, sys
if sys.argv[2] == "numpy-first":
    import numpy as np
import liqdem
import numpy as np
sys.path.insert(0, sys.argv[1])
import make_regression_reference as ref
from liqdem import packing, porosity, presets
from liqdem.measure import measure
from liqdem.ncio import blas_core
from liqdem.protocols.preparation import _cloud
from liqdem.simulation import Simulation
h = hashlib.sha256()
rng = np.random.default_rng(11)
d = packing.gradation_diameters(3000, rng)
h.update(d.tobytes())
h.update(np.float64(packing.mass_median_diameter(d)).tobytes())
c = rng.uniform(0.0, 1e-3, (2000, 3))
h.update(porosity.sphere_in_box(c, 0.5 * d[:2000], np.full(3, 1e-4), np.full(3, 9e-4)).tobytes())
ds = ref.state_after_steps(ref.start_simulation(), 120)
for name in sorted(ds.data_vars):
    h.update(np.ascontiguousarray(ds[name].values).tobytes())
case = presets.case("UC1", "ci", 3, n_particles=300)
sim, _ = _cloud(case.preparation, case.material, case.integration, case.seed)
sim.run(300)
m = measure(sim)
for name in ("stress", "kinetic_stress", "p_love_weber", "p_interior", "q_interior", "void_ratio_interior"):
    h.update(np.asarray(getattr(m, name), dtype=np.float64).tobytes())
sheared = np.array([[1.0e-3, 2.0e-4, 0.0], [0.0, 1.1e-3, 1.0e-4], [3.0e-5, 0.0, 0.9e-3]])
x = rng.uniform(0.0, 1e-3, (500, 3))
p = Simulation.from_packing(x, np.full(500, 2e-5), sheared)
h.update(p.s.tobytes())
h.update(packing.spatial_order(x, sheared).tobytes())
f, b = rng.normal(size=(30000, 3)), rng.normal(size=(30000, 3))
control = hashlib.sha256((f.T @ b).tobytes()).hexdigest()
print(json.dumps({"digest": h.hexdigest(), "blas": blas_core(), "numpy_blas_product": control}))
"""


def _probe(order: str, coretype: str | None):
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_CORETYPE"}
    if coretype is not None:
        env["OPENBLAS_CORETYPE"] = coretype
    data = os.path.join(os.path.dirname(__file__), "data")
    out = subprocess.run([sys.executable, "-c", _PROBE, data, order], env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def _cpu_flags() -> set[str]:
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    return set()


def kernel_sets() -> list[str]:
    """The OpenBLAS kernel sets this CPU can run, widest last: Sandybridge (AVX), Haswell (AVX2 + FMA),
    SkylakeX (AVX-512) where the CPU has the instructions."""
    flags = _cpu_flags()
    sets = ["Sandybridge"] if "avx" in flags else []
    if {"avx2", "fma"} <= flags:
        sets.append("Haswell")
    if {"avx512f", "avx512bw", "avx512dq", "avx512vl"} <= flags:
        sets.append("SkylakeX")
    return sets


@pytest.mark.skipif(not os.path.exists("/proc/cpuinfo") or os.uname().machine != "x86_64"
                    or len(kernel_sets()) < 2, reason="needs an x86-64 CPU that runs two OpenBLAS kernel sets")
def test_no_stored_bit_follows_the_blas_kernels_or_the_import_order():
    runs = {(order, k): _probe(order, k) for k in kernel_sets() for order in ("numpy-first", "liqdem-first")}
    runs["numpy-first", "its own choice"] = _probe("numpy-first", None)
    for (order, k), r in runs.items():
        if k in kernel_sets():
            assert r["blas"] == k, f"OPENBLAS_CORETYPE={k} ({order}) ran {r['blas']}"
    controls = {r["numpy_blas_product"] for r in runs.values()}
    assert len(controls) >= 2, "every kernel set gave numpy's product the same bits: the probe cannot discriminate"
    digests = {key: r["digest"][:12] for key, r in runs.items()}
    assert len(set(digests.values())) == 1, f"the bits follow the BLAS kernels or the import order: {digests}"


def test_numpys_avx512_paths_change_no_bit():
    """With numpy's AVX-512 loops switched off the probe gives the digest it gives with them on (on a CPU
    without AVX-512 there is nothing to switch off)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    features = [f for f in __cpu_dispatch__ if __cpu_features__.get(f) and (f.startswith("AVX512") or f == "X86_V4")]
    if not features:
        pytest.skip("this CPU gives numpy no AVX-512 loops to switch off")
    on = _probe("liqdem-first", None)["digest"]
    os.environ["NPY_DISABLE_CPU_FEATURES"] = " ".join(features)
    try:
        off = _probe("liqdem-first", None)["digest"]
    finally:
        del os.environ["NPY_DISABLE_CPU_FEATURES"]
    assert on == off


def test_every_file_records_its_compute_target(tmp_path):
    api.prepare_case(presets.case("UC1", "ci", 1, n_particles=120), tmp_path / "UC1.sample.nc")
    target = ncio.compute_target()
    parts = target.split("; ")
    assert len(parts) == 4 and parts[0] == os.uname().machine and parts[1].startswith("numba ")
    assert parts[2] == f"OpenBLAS {ncio.blas_core()}"
    assert xr.load_dataset(tmp_path / "UC1.sample.nc").attrs["compute_target"] == target
