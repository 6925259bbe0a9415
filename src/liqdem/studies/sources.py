"""Where the book's data lie and how its chapters read them.

The quick data of one build (``$LIQDEM_DATA``, default ``<repo>/data/quick``): the history file of
each test and the sample file of each monotonic sample; the committed compact files of the campaigns
(``book/data/beyond``) and the benchmark records (``bench/*.json``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import xarray as xr

from .. import claims

TESTS = claims.TESTS
MONOTONIC = ("UC1", "UC2", "UC3")


def repo_root() -> Path:
    """The repository root (two levels above this package's ``src`` folder)."""
    return Path(__file__).resolve().parents[3]


def beyond_dir() -> Path:
    """``<repo>/book/data/beyond``: the committed compact files of the campaigns."""
    return repo_root() / "book" / "data" / "beyond"


def bench_dir() -> Path:
    """``<repo>/bench``: the benchmark records."""
    return repo_root() / "bench"


def data_dir() -> Path:
    """``$LIQDEM_DATA`` or ``<repo>/data/quick``."""
    return Path(os.environ.get("LIQDEM_DATA", str(repo_root() / "data" / "quick"))).resolve()


def require_data(d=None, tests=TESTS, samples=("UC1", "UC2", "UC3")) -> Path:
    """The data directory, or a FileNotFoundError listing every missing file (a book build must fail)."""
    d = data_dir() if d is None else Path(d)
    need = [d / f"{t}.nc" for t in tests] + [d / f"{s}.sample.nc" for s in samples]
    missing = [p.name for p in need if not p.exists()]
    if missing:
        raise FileNotFoundError(f"data directory {d} lacks {', '.join(missing)}: run "
                                f"`liqdem run all --scale <scale> --out {d}` (or `make data`) first")
    return d


def load_histories(d, tests=TESTS) -> dict[str, xr.Dataset]:
    """The history files of ``tests`` (validated against the schema)."""
    from ..ncio import read_dataset
    return {t: read_dataset(Path(d) / f"{t}.nc", "history") for t in tests}


def load_samples(d) -> dict[str, xr.Dataset]:
    """The sample files of UC1, UC2 and UC3, loaded into memory."""
    out = {}
    for s in MONOTONIC:
        with xr.open_dataset(Path(d) / f"{s}.sample.nc") as ds:
            out[s] = ds.load()
    return out


def load_beyond(name: str, d=None) -> xr.Dataset | None:
    """The compact file ``name`` (e.g. ``"robustness.nc"``) of ``book/data/beyond`` (or ``d``), loaded;
    None when it is not there (a campaign not run yet)."""
    f = Path(beyond_dir() if d is None else d) / name
    return xr.load_dataset(f) if f.exists() else None


def load_json(path) -> dict | None:
    """A JSON record (a benchmark's), or None when the file is not there."""
    p = Path(path)
    return json.loads(p.read_text()) if p.exists() else None


def preparation_stages(sample: xr.Dataset) -> list[dict]:
    """The stages a sample went through, as its file records them: each a dict with ``name``,
    ``steps``, ``p`` (Pa), ``void_ratio``, ``unbalanced_force_ratio`` and ``converged``."""
    return json.loads(sample.attrs.get("preparation_stages", "[]"))
