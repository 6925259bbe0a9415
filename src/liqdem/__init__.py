"""liqdem: an open Numba DEM reproduction of a static/dynamic liquefaction study."""

__version__ = "0.1.0"
