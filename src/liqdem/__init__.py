"""liqdem: an open Numba DEM reproduction of a static/dynamic liquefaction study.

Threading: the kernels give bit-identical results for any thread count and any numba
threading layer (no reduction depends on the scheduling, see ``kernels/contact.py``).
For speed we pin the layer to OpenMP when numba has it: numba's TBB layer pays
milliseconds per parallel region on small machines.  Set ``NUMBA_THREADING_LAYER``
yourself to override.  OpenMP threads wait passively (``OMP_WAIT_POLICY=PASSIVE`` unless
set): on a quiet 2-core machine this costs ~1 %, but when another process holds a core,
spinning threads made a 2-thread run 2× slower than passive ones (measured at N = 13 528).
"""

import os as _os

__version__ = "0.1.0"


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
