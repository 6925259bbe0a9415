"""The command line's parser: every subcommand of ``liqdem`` with its options and help.

:func:`build_parser` builds it; the knobs' options (their ranges, units and help) come from the knob
table, :mod:`liqdem.knobs`, and each default named in the help from the declaration that sets it, so
the help cannot drift from the code. The commands themselves are in :mod:`liqdem.cli`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from . import knobs, paper
from .paper import ROLLING_LENGTH, ROLLING_LEVER_ARM, ROLLING_RADIUS, TABLE1, Table1
from .params import LEVER_ARM_READINGS, ROLLING_RADIUS_READINGS, Integration, Material, RollingResistance
from .paramspec import default
from .presets import (CALIBRATIONS, DEFAULT_BOUNDARY, DEFAULT_MU_PREP_SOURCE, DEFAULT_SCALE, DEFAULT_SEED, MU_PREP,
                      SAMPLES, TESTS, CyclicConfig, MonotonicConfig, PreparationConfig, calibrated_mu_prep)

def _out_path(text: str) -> Path:
    """An --out argument: any path but the empty one (which would name the current folder unseen)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a path, not an empty string")
    return Path(text)


EPILOG = """examples:
  liqdem prepare UC3 --scale ci --seed 1 --out data/ci/UC3.sample.nc
  liqdem run UC3 --scale ci --out data/ci          # writes data/ci/UC3.nc
  liqdem run all --scale quick --out data/quick    # UC1, UC2, UC3 and UC1-cyclic
  liqdem run UC1-cyclic --q-amp 50 --max-cycles 20 --out data/mine
  liqdem info data/ci/UC3.nc
  liqdem validate data/ci/UC3.nc
  liqdem export data/ci/UC3.nc --format vtk --out vis   # ParaView: open vis/UC3_particles.pvd
"""


def _campaign_epilog() -> str:
    """The example of ``liqdem campaign --help``, its lists of names from the knob table (:mod:`liqdem.knobs`)."""
    grid, overrides = knobs.campaign_names_text(70)
    indent = (lambda text: text.replace("\n", "\n    "))
    return f"""example SPEC (campaign.yaml):
  name: uc1_cyclic_csr
  out: runs/uc1_cyclic_csr        # relative to the SPEC file's directory
  samples: runs/samples           # optional: shared sample folder (default OUT/samples)
  grid:
    test: [UC1-cyclic]
    seed: [1, 2, 3]
    scale: [ci]
    q_amp_kpa: [40, 50, 60]       # CSR = q_amp / (2 p0)
  overrides:                      # optional, fixed for every case
    max_cycles: 20

grid names (lists of values; the others take their default):
    {indent(grid)}
override names (one value each):
    {indent(overrides)}

the same in TOML (campaign.toml):
  name = "uc1_cyclic_csr"
  out = "runs/uc1_cyclic_csr"
  samples = "runs/samples"
  [grid]
  test = ["UC1-cyclic"]
  seed = [1, 2, 3]
  scale = ["ci"]
  q_amp_kpa = [40, 50, 60]
  [overrides]
  max_cycles = 20

  liqdem campaign campaign.yaml --workers 2
  liqdem campaign campaign.yaml --scheduler tcp://SCHEDULER-HOST:8786
"""


CAMPAIGN_EPILOG = _campaign_epilog()
"""The example of ``liqdem campaign --help``."""


PREPARATION_KNOBS = ("scale", "seed", "n_particles", "mu_prep", "mu_prep_source", "initial_solid_fraction",
                     "boundary", "wall_friction", "rearrangement", "rest_speed_ratio", "p0", "lever_arm",
                     "rolling_radius", "dt_fraction", "preparation_inertial_number", "stage_timing",
                     "rolling_limit_scale")
"""The knobs (liqdem.knobs) of ``liqdem prepare`` and ``liqdem run``."""
TEST_KNOBS = ("q_amp", "csr", "max_cycles", "cyclic_inertial_number", "axial_strain_max", "monotonic_inertial_number")
"""The knobs of the test itself, ``liqdem run`` only."""


def _common(p):
    rec = CALIBRATIONS.get((DEFAULT_BOUNDARY, ROLLING_LEVER_ARM))
    cal = calibrated_mu_prep(rec) if rec else {}
    readings = "; ".join(f"{k}: {v}" + (f", here {ROLLING_LENGTH * 1e6:g} µm" if k == "length" else "")
                         for k, v in LEVER_ARM_READINGS.items())
    texts = {
        "scale": (DEFAULT_SCALE, ""), "seed": (str(DEFAULT_SEED), ""), "mu_prep_source": (DEFAULT_MU_PREP_SOURCE, ""),
        "mu_prep": ("the sample's value calibrated for the boundary and lever arm, for "
                    f"{DEFAULT_BOUNDARY}/{ROLLING_LEVER_ARM}: " + ", ".join(f"{k} {v:.4g}" for k, v in cal.items())
                    + "; the paper's are " + ", ".join(f"{k} {v:g}" for k, v in MU_PREP.items()),
                    f"p_low = {paper.TABLE1.p_low / 1e3:g} kPa"),
        "p0": (f"{paper.TABLE1.p0 / 1e3:g}", ""),
        "lever_arm": (ROLLING_LEVER_ARM, readings),
        "rolling_radius": (ROLLING_RADIUS, "; ".join(f"{k}: {v}" for k, v in ROLLING_RADIUS_READINGS.items())),
        "boundary": (f"{DEFAULT_BOUNDARY}, the model-form study's closest row", ""),
        "initial_solid_fraction": ("that of the mu_prep source", ""),
        "n_particles": ("that of --scale", ""),
        "wall_friction": (f"{default(PreparationConfig, 'wall_friction'):g}", ""),
        "rearrangement": (default(PreparationConfig, "rearrangement"), ""),
        "rest_speed_ratio": (f"{default(PreparationConfig, 'rest_speed_ratio'):g}", ""),
        "preparation_inertial_number": (f"{default(PreparationConfig, 'inertial_number'):g}", ""),
        "rolling_limit_scale": ("1, the reading as it is; another value needs --mu-prep or --mu-prep-source paper",
                                ""),
        "stage_timing": (f"{default(PreparationConfig, 'stage_timing')}: a smaller --dt-fraction runs each stage "
                         "for the same physical time", ""),
        "dt_fraction": (f"{default(Integration, 'dt_fraction'):g}, the step of the committed campaign files of "
                        "book/data/beyond", ""),
    }
    knobs.add_options(p, PREPARATION_KNOBS, texts=texts)
    p.add_argument("--threads", type=int, default=None,
                   help="numba threads (default: NUMBA_NUM_THREADS, but 1 below 3000 particles)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")


def _run_options(p):
    texts = {"q_amp": (f"2 CSR p'0: {paper.TABLE1.q_amplitude / 1e3:g} at the paper's p'0", "UC1-cyclic"),
             "csr": (f"the paper's {paper.TABLE1.q_amplitude / (2 * paper.TABLE1.p0):g}, whatever --p0",
                     "UC1-cyclic"),
             "max_cycles": (f"{default(CyclicConfig, 'max_cycles')}", "UC1-cyclic"),
             "cyclic_inertial_number": (f"{default(CyclicConfig, 'inertial_number'):g}", "UC1-cyclic"),
             "axial_strain_max": (f"{default(MonotonicConfig, 'axial_strain_max'):g}", "monotonic tests"),
             "monotonic_inertial_number": (f"{default(MonotonicConfig, 'inertial_number'):g}", "monotonic tests")}
    knobs.add_options(p, TEST_KNOBS, texts=texts)


def _parameter_classes() -> dict:
    """The declared parameter classes, by name, as ``liqdem params`` lists them."""
    return {c.__name__: c for c in (Table1, Material, RollingResistance, Integration, PreparationConfig,
                                    MonotonicConfig, CyclicConfig)}


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="liqdem", description="Static and dynamic liquefaction in 3-D DEM: "
                                 "prepare samples, run the paper's undrained tests, inspect the NetCDF outputs.",
                                 epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("prepare", help=f"prepare a sample (radius expansion, {TABLE1.p_low / 1e3:g} kPa, "
                                       f"{TABLE1.p0 / 1e3:g} kPa)",
                       description="Prepare the sample of UC1, UC2 or UC3 as in §2 of the paper and write it "
                                   "as a sample NetCDF file (complete state, restartable).")
    p.add_argument("test", choices=SAMPLES, help="which sample (sets mu_prep)")
    p.add_argument("--out", required=True, type=_out_path,
                   help="output sample file (.nc); a sample of another preparation found there is kept beside it "
                        "under its own name, any other file is refused (--force replaces it)")
    p.add_argument("--force", action="store_true",
                   help="prepare again and replace OUT even if it holds this very sample or another file")
    _common(p)
    p = sub.add_parser("run", help="run a test (prepares or reuses its sample)",
                       description="Run UC1, UC2, UC3 (undrained monotonic compression), UC1-cyclic "
                                   "(stress-controlled cyclic) or all of them; writes DIR/<test>.nc.")
    p.add_argument("test", choices=TESTS + ("all",), help="which test")
    p.add_argument("--out", required=True, type=_out_path, help="output directory")
    _run_options(p)
    p.add_argument("--resume", action="store_true",
                   help="continue from DIR/<test>.nc.ckpt.nc if a killed run left one")
    p.add_argument("--force", action="store_true", help="rerun even if DIR/<test>.nc exists and is valid")
    p.add_argument("--restart", action="store_true",
                   help="discard the checkpoint a killed run left and start the test afresh")
    p.add_argument("--allow-unconverged", action="store_true",
                   help="run the test even on a sample whose preparation did not converge")
    p.add_argument("--checkpoint-every", type=float, default=120.0, metavar="SECONDS",
                   help="wall-clock seconds between checkpoints (default: %(default)g; 0: at every decision); "
                        "a longer gap, up to 10 min, is kept when needed so that writing them takes at most 5 %% of the run")
    _common(p)
    p = sub.add_parser("info", help="summarise a liqdem NetCDF file")
    p.add_argument("file", type=Path)
    p = sub.add_parser("validate", help="check a file against the schema in data_schema/")
    p.add_argument("file", type=Path)
    p = sub.add_parser("campaign", help="run a grid of cases on dask.distributed (resumable)",
                       description="Run every case of the grid in SPEC (YAML or TOML) as an independent task on "
                                   "dask.distributed; each case writes OUT/cases/<key>/<test>.nc, finished cases "
                                   "are skipped on re-run, failures are listed in OUT/failures.json (exit 1), "
                                   "and the summaries are combined into OUT/<name>.nc (grid names as dimensions).",
                       epilog=CAMPAIGN_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("spec", type=Path, help="campaign spec file (.yaml, .yml or .toml)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a running dask scheduler, e.g. tcp://host:8786 (default: a LocalCluster here)")
    p.add_argument("--workers", type=int, default=2, metavar="N",
                   help="worker processes of the LocalCluster, each running one case at a time (default: 2)")
    p.add_argument("--threads", type=int, default=1, metavar="N",
                   help="numba threads of each case (default: 1; the results do not depend on it): with few long "
                        "cases, e.g. one paper-size cyclic test, --workers 1 --threads 2 uses both cores of a "
                        "2-core machine; keep workers x threads at most the cores")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--allow-dirty", action="store_true",
                   help="run although liqdem's checkout has uncommitted changes (refused otherwise: the files "
                        "must say which code made them); the diff is kept as OUT/source-<sha>.diff and every "
                        "file names it in its git_diff_sha256 attribute")
    p.add_argument("--combine-only", action="store_true",
                   help="run nothing: write OUT/<name>.nc from the cases finished so far (the others marked "
                        "missing), e.g. to use part of a campaign that another session will finish")
    p.add_argument("--carry-from", type=Path, default=None, metavar="FILE",
                   help="a combined file of this campaign (e.g. the committed book/data/beyond/NAME.nc): the "
                        "cases done there and not in OUT/cases count as done, are not run again and go into "
                        "OUT/<name>.nc as they are there (its carried_from attribute names the file, its commit "
                        "and the keys), so a campaign resumes on a machine without its case folders; a case "
                        "whose stored configuration digest is not today's (a default changed since) is run "
                        "again instead; refused if the file is of another campaign name, overrides or grid names")
    p.add_argument("--only", action="append", default=[], metavar="NAME=VALUE[,VALUE...]",
                   help="run only the grid points with these values of the grid name NAME (repeatable: "
                        "--only test=UC1,UC3 --only seed=1); the others stay as they are (finished ones are "
                        "combined, the rest marked missing), e.g. the monotonic tests of a study first")
    p = sub.add_parser("params", help="list the parameters: default, unit, allowed values, meaning",
                       description="The declared parameters (liqdem.paramspec) of the paper's Table 1, the "
                                   "material, the time integration and the protocols: default (the value a "
                                   "test uses unless liqdem.presets sets another), unit, allowed values, meaning.")
    p.add_argument("name", nargs="?", choices=tuple(_parameter_classes()), help="one class (default: all)")
    _add_export(sub)
    return ap


# ---- export (ParaView / OVITO) -------------------------------------------------

def _add_export(sub):
    p = sub.add_parser("export", help="write particles and contacts for ParaView (VTK) or OVITO (XYZ)",
                       description="Write the particles (position, radius, coordination; velocity and spin "
                                   "from a sample file) and the contacts (segments with f_n, |F_s|, sliding and "
                                   "rolling-limit flags) of a sample file, or of the snapshots of a history file "
                                   "(every snapshot, with a .pvd series for ParaView, or the one at --record), into "
                                   "the directory OUT as <file>_particles*.vtu / <file>_contacts*.vtu (vtk) or "
                                   "<file>_particles.xyz / <file>_contacts.xyz (extended XYZ, one frame per state).")
    p.add_argument("file", type=Path, help="a liqdem sample or history file (.nc)")
    p.add_argument("--format", required=True, choices=("vtk", "xyz"), help="vtk (ParaView) or xyz (OVITO)")
    p.add_argument("--out", required=True, type=_out_path, help="output directory (created if missing)")
    p.add_argument("--record", type=int, default=None, metavar="N",
                   help="history files: only the snapshot at record N (default: every snapshot)")
