"""Ensembles of runs: the seed spread of the claims, the liquefaction-resistance curve, a size check.

The campaigns in ``book/campaigns/`` (run by ``make beyond``) write one history file per case under
``data/beyond/``.  :func:`build` reads those files and writes three compact CF-style NetCDF files
that the book's "Beyond the paper" chapter plots, so the chapter does not need the full histories:

``robustness.nc``
    the monotonic curves of UC1–UC3 for every seed on one shear-strain grid (``rob_q``, ``rob_p``,
    ``rob_fn_mean``, ``rob_fn_cov``, dims ``(test, seed, gamma)``), the UC1-cyclic series thinned to at
    most :data:`CYCLIC_RECORDS` records (dims ``(seed, record)``) and the outcome of every claim of
    :mod:`liqdem.claims` for every seed (``claim_outcome``, dims ``(seed, claim)``).
``csr.nc``
    cycles to initial liquefaction ``n_liq`` against the cyclic amplitude (dims ``(q_amp, seed)``;
    NaN where the test did not liquefy within ``cycles_run``).
``size.nc``
    UC1, UC2 and UC3 curves for every scale and seed (dims ``(size_test, scale, seed, gamma)``), their
    void ratios (global and interior), response types, wall times and the claims about each test
    (dims ``(size_test, scale, seed)`` / ``(scale, seed, claim)``), and UC1-cyclic's cycle of initial
    liquefaction per scale and seed.

The parts: :mod:`.ensemble_cases` (the case files and the grid), :mod:`.ensemble_robustness`,
:mod:`.ensemble_csr` and :mod:`.ensemble_size` (one compact file each), :mod:`.ensemble_config` (the
configuration a file records); this module builds the files and is their command line, and every name
of the parts can be imported from it.
"""

from __future__ import annotations

from pathlib import Path

from ..ncio import write_dataset
from .ensemble_cases import (CLAIM_IDS, CURVE_VARS, MONOTONIC, OUTCOME_CODE, OUTCOME_SYMBOL,  # noqa: F401
                             case_files, gamma_grid, on_grid)
from .ensemble_config import (CONFIG_ATTRS, CONFIG_BEFORE, UNRECORDED, default_config,  # noqa: F401
                              default_mismatch, recorded_config)
from .ensemble_csr import csr_curve
from .ensemble_robustness import CYCLIC_RECORDS, claim_table, robustness, sample_void_ratios, seeds_per_test  # noqa: F401
from .ensemble_size import SIZE_CLAIMS, SIZE_TESTS, size_check  # noqa: F401

COUNT_COORDS = {"seed": "seed of the random cloud", "cycle_number": "loading cycle number"}
ENSEMBLE_FILES = ("robustness", "csr", "size", "dt_convergence_size", "paper_size_default", "paper_size_default_rate")
DT_SIZE_VARS = ("void_ratio_before_shear", "void_ratio_interior_before_shear", "response", "claim_outcome",
                "n_particles")
"""What dt_convergence_size.nc keeps of the size check's variables: the monotonic tests at ci and quick
scale at the larger time step its spec grids (0.3), whose counterpart at the default step is size.nc."""


def check_only(only) -> None:
    """Refuse names in ``only`` that are not one of :data:`ENSEMBLE_FILES` (ValueError naming them)."""
    unknown = set(only) - set(ENSEMBLE_FILES)
    if unknown:
        raise ValueError(f"only: {', '.join(sorted(unknown))} not one of {', '.join(ENSEMBLE_FILES)}")


def build(campaigns_dir, paper_dir, out_dir, only=ENSEMBLE_FILES) -> dict[str, Path]:
    """Write robustness.nc, csr.nc, size.nc, dt_convergence_size.nc, paper_size_default.nc (the default
    configuration's paper-size ensemble, the layout of robustness.nc) and paper_size_default_rate.nc (its
    UC3 at half the inertial number, the same layout) — those named in ``only`` — into ``out_dir`` from
    the campaign outputs."""
    c = Path(campaigns_dir)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    check_only(only)
    makers = {"robustness": lambda: robustness(c / "robustness.yaml"),
              "csr": lambda: csr_curve(c / "csr.yaml", c / "robustness.yaml"),
              "size": lambda: size_check(c / "size_ci.yaml", c / "robustness.yaml", paper_dir),
              "dt_convergence_size": lambda: size_check(c / "dt_convergence_size.yaml", c / "dt_convergence_size.yaml",
                                                        None)[list(DT_SIZE_VARS)],
              "paper_size_default": lambda: robustness(c / "paper_size_default.yaml"),
              "paper_size_default_rate": lambda: robustness(c / "paper_size_default_rate.yaml")}
    made = {name: makers[name]() for name in ENSEMBLE_FILES if name in only}
    paths = {}
    for name, ds in made.items():
        for coord, long_name in COUNT_COORDS.items():  # every numeric variable has units (kind ensemble)
            if coord in ds.coords:
                ds[coord].attrs = {"units": "1", "long_name": long_name, **ds[coord].attrs}
        paths[name] = out_dir / f"{name}.nc"
        write_dataset(ds, paths[name], "ensemble")
    return paths



def main(argv=None) -> int:  # pragma: no cover - used by `make beyond`
    import argparse
    ap = argparse.ArgumentParser(prog="python -m liqdem.studies.ensemble",
                                 description="Build the compact ensemble files of the book's 'Beyond the paper' chapter.")
    ap.add_argument("--campaigns", default="book/campaigns", help="folder of the campaign specs (default: book/campaigns)")
    ap.add_argument("--paper", default="data/paper", help="paper-scale data folder for the size check (default: data/paper)")
    ap.add_argument("--out", default="book/data/beyond", help="output folder (default: book/data/beyond)")
    ap.add_argument("--only", default=",".join(ENSEMBLE_FILES),
                    help=f"comma-separated files to build, of {', '.join(ENSEMBLE_FILES)} (default: all)")
    a = ap.parse_args(argv)
    only = tuple(x.strip() for x in a.only.split(",") if x.strip())
    try:
        check_only(only)
    except ValueError as exc:
        ap.error(f"--{exc}")
    for name, p in build(a.campaigns, a.paper, a.out, only).items():
        print(f"{name}: {p} ({p.stat().st_size / 1e3:.0f} kB)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
