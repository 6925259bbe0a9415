#!/usr/bin/env python3
"""Cost of entering and leaving one numba parallel region (a prange over two items, nothing done
in it) against a plain compiled call, at 1 and 2 threads, with the threads waiting passively between
regions as liqdem sets it (OMP_WAIT_POLICY=PASSIVE).  A step of ours opens two regions (pair and
particle kernels; three with walls), so this bounds what fusing them into one region could save.

usage: NUMBA_NUM_THREADS=2 python bench/region_cost.py   (best of 5 rounds of 20 000 calls)
"""
import os
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba  # noqa: E402
import numpy as np  # noqa: E402
from numba import njit, prange  # noqa: E402


@njit(parallel=True)
def region(x):
    for t in prange(x.size):
        x[t] += 1.0


@njit
def serial(x):
    for t in range(x.size):
        x[t] += 1.0


def per_call(f, x, n=20000, rounds=5):
    f(x)
    best = float("inf")
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(n):
            f(x)
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def main():
    x = np.zeros(2)
    for th in range(1, numba.config.NUMBA_NUM_THREADS + 1):
        numba.set_num_threads(th)
        print(f"threads {th}: one parallel region {1e6 * per_call(region, x):.1f} us per call, "
              f"a serial compiled call {1e6 * per_call(serial, x):.2f} us")


if __name__ == "__main__":
    main()
