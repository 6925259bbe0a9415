"""liqdem: an open Numba DEM reproduction of a static/dynamic liquefaction study.

Threading: the kernels give bit-identical results for any thread count and any numba
threading layer (no reduction depends on the scheduling, see ``kernels/contact.py``).
For speed we pin the layer to OpenMP when numba has it: numba's TBB layer pays
milliseconds per parallel region on small machines.  Set ``NUMBA_THREADING_LAYER``
yourself to override.  OpenMP threads wait passively (``OMP_WAIT_POLICY=PASSIVE`` unless
set): on a quiet 2-core machine this costs ~1 %, but when another process holds a core,
spinning threads made a 2-thread run 2× slower than passive ones (measured at N = 13 528).

Bits: no result depends on the BLAS that numpy loads.  OpenBLAS picks its kernels by CPU and sums a
matrix product in an order of its own, so the measurements' products (the stress sums, the fractional
coordinates of a new packing) are compiled loops with a fixed order (:mod:`liqdem.kernels.sums`), and the
transcendental functions of our paths are the C library's, element by element (:mod:`liqdem.packing`):
the same bits on every x86-64 CPU with AVX2 and FMA, AVX-512 ones included, whichever OpenBLAS kernels
are loaded and whether numpy or liqdem is imported first (``tests/test_machine_bits.py``).  What a file
was computed with is in its ``compute_target`` attribute (:func:`liqdem.ncio.compute_target`).
"""

import hashlib as _hashlib
import os as _os
import sys as _sys
from pathlib import Path as _Path

__version__ = "0.1.0"


def _set_numba_cache():
    """Key numba's on-disk cache by the kernels' source.

    numba invalidates a cached function only when *its own* file changes, so a kernel that calls
    a kernel from another file (the stepper calls the pair kernel and the control law) would keep running stale code after an edit.  A cache directory per hash of
    all jitted sources avoids that.  An explicit
    ``NUMBA_CACHE_DIR`` is respected; ``LIQDEM_CACHE`` (default ``~/.cache/liqdem``) is the base.
    """
    if _os.environ.get("NUMBA_CACHE_DIR"):
        return
    here = _Path(__file__).resolve().parent
    h = _hashlib.sha1()
    for f in sorted((here / "kernels").glob("*.py")) + [here / "packing.py"]:
        h.update(f.read_bytes())
    base = _Path(_os.environ.get("LIQDEM_CACHE") or _Path.home() / ".cache" / "liqdem")
    _os.environ["NUMBA_CACHE_DIR"] = str(base / f"numba-{h.hexdigest()[:12]}")
    if "numba" in _sys.modules:  # numba read its configuration before us (e.g. a test's conftest)
        _sys.modules["numba"].config.CACHE_DIR = _os.environ["NUMBA_CACHE_DIR"]


_set_numba_cache()


def _pin_threading_layer():
    _os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    import numba

    if _os.environ.get("NUMBA_THREADING_LAYER"):
        return
    try:
        import numba.np.ufunc.omppool  # noqa: F401
        numba.config.THREADING_LAYER = "omp"
    except ImportError:
        numba.config.THREADING_LAYER = "workqueue"


_pin_threading_layer()
