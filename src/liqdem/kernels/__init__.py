"""Numba kernels: pure @njit functions on arrays."""
