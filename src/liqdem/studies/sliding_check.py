"""Is the sliding fraction of the micromechanics chapter the contact law's or a bug's?

The chapter reports 67–76 % of the contacts at the Coulomb cap over shear strains of 2–10 %.  A contact
counts as sliding in :func:`liqdem.measure.limit_status` when |F_s| ≥ (1 − ε)·μF_n from the stored
state, ε = :data:`liqdem.measure.AT_LIMIT_TOLERANCE` (1e-3); the kernel's own flag (status bit 0) is the
trial force of the step above the cap, |F_s^trial| > μF_n, the criterion YADE's
``Law2_ScGeom_MindlinPhys_Mindlin`` uses too.  This module measures the fraction

* with the criterion's tolerance varied (:data:`TOLERANCES`), from a contact table
  (:mod:`liqdem.studies.sliding_tables`: :func:`cap_ratio`, :func:`cap_fractions`, :func:`ratio_histogram`);
* in the snapshots of the chapter's own histories (:func:`history_snapshots`), and on its samples sheared
  with and without their rolling spring (:func:`sample_case`);
* on one shared case run by liqdem and by YADE 2023.02a (:func:`liqdem_case`, :func:`yade_case`; YADE's
  side is ``bench/sliding_yade.py``, run by :mod:`liqdem.studies.sliding_peer`): the 2000-sphere periodic
  Hertz–Mindlin packing of ``bench/packings/pack_2000.txt.gz`` (made by YADE at 100 kPa with μ = 0.32),
  no rolling resistance, the same fixed step and local damping, a fixed-cell relaxation and then
  constant-volume (or drained) triaxial compression, recorded at the same step counts in both codes.

``python -m liqdem.studies.sliding_check [--out FILE] [--histories DIR] [--samples DIR]`` runs it all
(one core: about 20 minutes with YADE installed, most of it YADE) and writes
``book/data/beyond/sliding_check.json``.  Units: forces N, stresses Pa, strains 1 (γ = ε_a − ε_r from the log strains of the cell edges), steps s, rates s-1.
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import os
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import sliding_peer
from .sliding_tables import (HIST_EDGES, TOLERANCES, cap_fractions, cap_ratio, ratio_histogram,  # noqa: F401
                             shear_strain, strong_weak, summary, yade_records)

SHEAR_STRAINS = (0.0025, 0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.10)
"""Shear strains γ (1) at which the shared case is recorded (besides γ = 0)."""

REPO, PACK, YADE_SCRIPT = sliding_peer.REPO, sliding_peer.PACK, sliding_peer.YADE_SCRIPT
OUT = REPO / "book" / "data" / "beyond" / "sliding_check.json"


# ----------------------------------------------------------------------------- the chapter's histories

def history_snapshots(path, mu: float | None = None) -> list[dict]:
    """Per contact snapshot of a history file (``<test>.nc``): γ, p' (Pa), the record's stored
    ``sliding_fraction`` (ε = 1e-3), the snapshot's stored status bits (measure.limit_status, ε = 1e-3: bit 0
    sliding, bit 1 rolling at its limit) as fractions,
    and :func:`summary` of |F_s|/(μF_n) with μ the test's friction (``mu`` or the file's config)."""
    import xarray as xr
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    if mu is None:
        mu = float(json.loads(ds.attrs["config"])["material"]["friction"])
    off = list(ds["snapshot_offset"].values) + [ds.sizes["snapshot_contact"]]
    fn = ds["contact_normal_force"].values
    ft = ds["contact_tangential_force"].values
    st = ds["contact_status"].values.astype(np.int64)
    out = []
    for k, rec in enumerate(ds["snapshot_record"].values):
        s = slice(int(off[k]), int(off[k + 1]))
        f = fn[s][fn[s] > 0.0]
        out.append(summary(cap_ratio(fn[s], ft[s], mu), fn=f, shear_strain=float(ds["shear_strain"].values[rec]),
                           p=float(ds["p"].values[rec]), q=float(ds["q"].values[rec]),
                           stored_sliding_fraction=float(ds["sliding_fraction"].values[rec]),
                           status_sliding_fraction=float(np.mean(st[s] & 1 != 0)) if st[s].size else math.nan,
                           rolling_limit_fraction=float(np.mean(st[s] & 2 != 0)) if st[s].size else math.nan))
    return out


def history_band(path, lo: float = 0.02, hi: float = 0.10) -> dict:
    """Means over the records with lo ≤ γ ≤ hi of a history file: the stored sliding and rolling-limit
    fractions (the chapter's figure) and the number of records."""
    import xarray as xr
    with xr.open_dataset(path) as ds:
        g = ds["shear_strain"].values
        k = (g >= lo) & (g <= hi)
        return dict(sliding_fraction=float(np.nanmean(ds["sliding_fraction"].values[k])),
                    rolling_yield_fraction=float(np.nanmean(ds["rolling_yield_fraction"].values[k])),
                    records=int(k.sum()), boundary=str(ds.attrs.get("boundary")), scale=str(ds.attrs.get("scale")),
                    n_particles=int(ds.attrs.get("n_particles", 0)), git_commit=str(ds.attrs.get("git_commit")))


# ----------------------------------------------------------------------------- the shared case

@dataclass(frozen=True)
class Case:
    """The shared case (SI): friction ``mu``, local damping ``damping``, fixed step ``dt`` (s), compressive
    axial strain rate ``erate`` (s-1), ``relax_steps`` at a fixed cell, records at ``shear_strains`` (γ),
    ``rolling`` None (free rolling, YADE's Mindlin law) or a key of :data:`ROLLING` (liqdem only);
    ``drained``: the lateral axes servo-controlled to ``lateral_stress`` (Pa) by liqdem's stress law
    (gain ``servo_gain`` and cap ``servo_max_rate``, s-1) instead of constant volume; ``rolling_every``: steps
    between YADE's updates of the rolling springs from the overlaps (liqdem updates them every step)."""

    mu: float = 0.32
    damping: float = 0.7
    dt: float = 1.0e-7
    erate: float = 35.0
    relax_steps: int = 5000
    shear_strains: tuple = SHEAR_STRAINS
    rolling: str | None = None
    drained: bool = False
    lateral_stress: float = 95e3
    servo_gain: float = 1000.0
    servo_max_rate: float = 100.0
    rolling_every: int = 10

    def record_steps(self) -> list[int]:
        """Cumulative shear steps of the records: ε_a = γ/1.5 (γ's value at constant volume), ε_a = erate·dt·steps."""
        return [int(round(g / 1.5 / (self.erate * self.dt))) for g in self.shear_strains]


def read_pack(path=PACK):
    """(positions (N, 3) m, radii (N,) m, cell edges (3,) m) of a bench packing text file."""
    cell, pts = None, []
    with (gzip.open if str(path).endswith(".gz") else open)(path, "rt") as f:
        for line in f:
            s = line.strip()
            if s.startswith("# cell"):
                cell = [float(v) for v in s.split()[2:5]]
            elif s and not s.startswith("#"):
                pts.append([float(v) for v in s.split()])
    a = np.array(pts)
    return a[:, :3], a[:, 3], np.array(cell)


def rolling_limit_check(sim, c) -> dict:
    """The rolling-limit fraction two more ways for the contacts ``c`` (measure.contact_arrays) of ``sim`` (1):
    the kernel's flag (status bit 1: the trial moment of the last step above its cap), and |M_r| ≥ (1 − 1e-3)·L_r·F_n
    with the lever's overlap δ taken from F_n by Hertz (δ of the last force evaluation, as the kernel's cap).  The
    latter is measure.limit_status's bit 1 since its overlap was fixed, so it equals the measured
    ``rolling_limit_fraction``; in a file made before the fix, the measured fraction took δ from the current branch
    (the positions after the last update) and the two differ."""
    from ..measure import limit_status
    if sim.contact_params.jn <= 0.0 or c["fn"].size == 0:
        return dict(rolling_kernel_flag_fraction=0.0, rolling_limit_fraction_fn_overlap=0.0)
    return dict(rolling_kernel_flag_fraction=float(np.mean((sim.scratch.pst[c["pair"]] & 2) != 0)),
                rolling_limit_fraction_fn_overlap=float(np.mean((limit_status(sim, c) & 2) != 0)))


def liqdem_case(case: Case = Case(), pack=PACK) -> list[dict]:
    """Run the shared case in liqdem; one :func:`summary` per record (γ = 0 first) with p', q (Pa), the
    kernel's flag fraction (trial force above the cap this step) and the measured ``sliding_fraction``."""
    from ..control import AxisControl, CellControl
    from ..measure import contact_arrays
    from ..params import Integration, Material
    from ..simulation import Simulation

    pos, rad, edges = read_pack(pack)
    mat = Material(friction=case.mu, rolling=None if case.rolling is None else ROLLING[case.rolling]())
    sim = Simulation.from_packing(pos, rad, np.diag(edges), mat, Integration(local_damping=case.damping, dt=case.dt),
                                  CellControl.fixed())
    sim.run(case.relax_steps)
    axial = AxisControl.strain_rate(case.erate)
    if case.drained:
        lat = AxisControl.stress(case.lateral_stress, case.servo_gain, case.servo_max_rate)
        sim.control = CellControl(lat, lat, axial)
    else:
        sim.control = CellControl.undrained(axial)
    l0 = np.diag(sim.cell.h).copy()
    out, done = [], 0
    for k in [0] + case.record_steps():
        sim.run(k - done)
        done = k
        m = sim.measure()
        c = contact_arrays(sim, status=False)
        flags = (sim.scratch.pst[c["pair"]] & 1) != 0
        out.append(summary(cap_ratio(c["fn"], c["ft"], case.mu), fn=c["fn"], shear_steps=k,
                           shear_strain=shear_strain(np.diag(sim.cell.h), l0), p=m.p, q=m.q,
                           kernel_flag_fraction=float(np.mean(flags)) if flags.size else math.nan,
                           measured_sliding_fraction=m.sliding_fraction,
                           rolling_limit_fraction=m.rolling_yield_fraction,
                           coordination_number=m.coordination_number, **rolling_limit_check(sim, c)))
    return out


def sample_case(path, rolling: bool = True, shear_strains=(0.01, 0.02, 0.05, 0.08), p_liquefied: float = 1e3) -> dict:
    """The chapter's own case with and without its rolling spring: a prepared sample file (``<test>.sample.nc``)
    sheared undrained as the monotonic test is (constant volume, axial rate at I = 1e-3, MonotonicConfig's
    defaults), with Table 1's rolling resistance (``rolling``) or none.  Returns the sample's provenance and
    ``records``: one :func:`summary` at γ = 0 and at the first step past each of ``shear_strains`` (checked
    every 1000 steps; the run ends early, recorded, when p' < ``p_liquefied``, Pa), with p', q (Pa) and the
    measured ``sliding_fraction`` and rolling-limit fraction (ε = 1e-3)."""
    from ..control import AxisControl, CellControl, WallControl
    from ..measure import contact_arrays
    from ..protocols.undrained import MonotonicConfig
    from ..state_file import load_sample

    sim, attrs = load_sample(path)
    if not rolling:
        sim.material = sim.material.replace(rolling=None)
    cfg = MonotonicConfig()
    sim.reset_strain_origin()
    control = WallControl if sim.walls.active else CellControl
    rho = sim.material.density * sim.integration.density_scale
    sim.control = control.undrained(AxisControl.inertial(cfg.inertial_number, sim.d50, rho, cfg.min_rate, cfg.max_rate))
    records = []
    for g in (0.0,) + tuple(shear_strains):
        liquefied = False
        while g > 0.0 and not sim.run(1000, ("axial_strain_above", g / 1.5)):
            if sim.load_state().p < p_liquefied:
                liquefied = True
                break
        m = sim.measure()
        c = contact_arrays(sim, status=False)
        records.append(summary(cap_ratio(c["fn"], c["ft"], sim.material.friction), fn=c["fn"],
                               shear_strain=m.shear_strain, p=m.p, q=m.q, measured_sliding_fraction=m.sliding_fraction,
                               rolling_limit_fraction=m.rolling_yield_fraction, liquefied=liquefied,
                               **rolling_limit_check(sim, c)))
        if liquefied:
            break
    return dict(sample=str(Path(path).name), rolling=bool(rolling), boundary="walls" if sim.walls.active else "periodic",
                n_particles=int(sim.n_particles), sample_git_commit=str(attrs.get("git_commit")),
                sample_digest=str(attrs.get("sample_digest", "")), records=records)


def yade_command(case: Case, out, pack=PACK) -> list[str]:
    """The command line that runs ``case`` in YADE (one thread) and writes ``out`` (.npz).  A rolling spring
    is set on YADE's Mindlin moment law (``includeMoment``) from the overlaps every ``case.rolling_every`` steps:
    only the readings L_r = μ_r·a and μ_r·R* with k_r = J_n·k_s·R_iR_j are available there (ValueError else)."""
    drained = (case.lateral_stress, case.servo_gain, case.servo_max_rate) if case.drained else None
    rolling = None
    if case.rolling is not None:
        rr = ROLLING[case.rolling]()
        if rr.lever_arm not in ("contact_radius", "radius") or rr.radius != "ri_rj" or rr.limit_scale != 1.0:
            raise ValueError(f"rolling {case.rolling!r}: YADE's side has L_r = mu_r*a or mu_r*R* and R_r^2 = R_i*R_j only")
        rolling = (rr.stiffness_coefficient, rr.coefficient, rr.lever_arm, case.rolling_every)
    return sliding_peer.yade_command(out, case.mu, case.damping, case.dt, case.erate, case.relax_steps,
                                     case.record_steps(), drained, rolling, pack)


def yade_case(case: Case = Case(), pack=PACK) -> list[dict] | None:
    """Run ``case`` in YADE (None when ``yade`` is not on PATH); records as :func:`yade_records`."""
    d = sliding_peer.run(yade_command(case, "out.npz", pack))
    return None if d is None else yade_records(d)


def _rolling(**kw):
    from .. import presets
    rr = presets.material().rolling
    return rr.replace(**kw) if kw else rr


ROLLING = {
    "paper": _rolling,
    "radius": lambda: _rolling(lever_arm="radius"),
    "mu_r_0.12": lambda: _rolling(coefficient=0.12),
}
"""Rolling springs of the liqdem-only variants: ``paper`` Table 1's (J_n = 2, μ_r = 12, L_r = μ_r·a, the book's
reading), ``radius`` the usual reading L_r = μ_r·R* (the limit almost never binds), ``mu_r_0.12`` μ_r read as
0.12 (the spring yields after a tiny rotation)."""

VARIANTS = {
    "base": Case(),
    "damping_0.2": Case(damping=0.2),
    "slow_rate": Case(erate=3.5, shear_strains=(0.0025, 0.005, 0.01, 0.02, 0.03, 0.04)),
    "mu_0.5": Case(mu=0.5),
    "drained": Case(drained=True),
    "drained_mu_0.5": Case(drained=True, mu=0.5),
    "rolling_paper": Case(rolling="paper"),
    "rolling_radius": Case(rolling="radius"),
    "rolling_mu_r_0.12": Case(rolling="mu_r_0.12"),
    "drained_rolling_paper": Case(drained=True, rolling="paper"),
}
"""The shared case and its variants: ``base`` at the paper's damping and inertial number (≈ 1e-3 at
100 kPa: ε̇ = 35 s-1); ``damping_0.2`` (YADE's usual damping); ``slow_rate`` ten times slower (I ≈ 1e-4);
``mu_0.5`` a friction common in DEM studies of sphere packings; ``drained`` (and at μ = 0.5) with the lateral
stresses held at 95 kPa (about p' after the relaxation); ``rolling_*`` with the rolling springs of
:data:`ROLLING` (in YADE set on its Mindlin moment law from the overlaps every 10 steps)."""


def run_all(variants=None, yade: bool = True, progress=print) -> dict:
    """{variant: {"case": Case as dict, "liqdem": records, "yade": records or None}} for ``variants``
    (names of :data:`VARIANTS`, default all; ``yade``: run YADE's side too)."""
    out = {}
    for name in variants or VARIANTS:
        case = VARIANTS[name]
        t0 = time.time()
        row = {"case": asdict(case), "liqdem": liqdem_case(case)}
        progress(f"{name}: liqdem {time.time() - t0:.0f} s")
        if yade:
            t0 = time.time()
            row["yade"] = yade_case(case)
            progress(f"{name}: yade {time.time() - t0:.0f} s")
        else:
            row["yade"] = None
        out[name] = row
    return out


def provenance(argv) -> dict:
    from ..ncio import git_commit, portable_command
    return dict(git_commit=git_commit(), yade_version=sliding_peer.yade_version(), command=portable_command(argv),
                created=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), pack=str(PACK.relative_to(REPO)),
                yade_script=str(YADE_SCRIPT.relative_to(REPO)), threads=os.environ.get("NUMBA_NUM_THREADS"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--no-yade", action="store_true")
    ap.add_argument("--histories", default=None,
                    help="directory of the chapter's history files (UC1.nc ...); their snapshots are analysed")
    ap.add_argument("--samples", default=None,
                    help="directory of the chapter's sample files (UC1.sample.nc ...); each is sheared with and "
                         "without its rolling spring (sample_case)")
    a = ap.parse_args(argv)
    res = {"provenance": provenance([sys.argv[0]] + list(argv if argv is not None else sys.argv[1:])),
           "tolerances": list(TOLERANCES), "histogram_edges": [e if math.isfinite(e) else "inf" for e in HIST_EDGES]}
    if a.histories:
        hd = Path(a.histories)
        res["histories"] = {t: {"band_2_10": history_band(hd / f"{t}.nc"), "snapshots": history_snapshots(hd / f"{t}.nc")}
                            for t in ("UC1", "UC2", "UC3") if (hd / f"{t}.nc").exists()}
    if a.samples:
        sd = Path(a.samples)
        res["samples"] = {f"{t}_{'rolling' if r else 'free'}": sample_case(sd / f"{t}.sample.nc", rolling=r)
                          for t in ("UC1", "UC2", "UC3") if (sd / f"{t}.sample.nc").exists() for r in (True, False)}
        print("samples done", flush=True)
    res["shared_case"] = run_all(a.variants.split(","), yade=not a.no_yade)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=1, allow_nan=True) + "\n")
    print("wrote", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
