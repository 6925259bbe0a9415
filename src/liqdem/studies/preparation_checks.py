"""Checks of the preparation protocol that the book's preparation and model chapters show.

Two sets of preparations (samples only, no shearing), each a list of :class:`Job`:

* **rate** – the same sample prepared at the protocol's inertial number I and at I/2 (the
  compression rate halved), periodic and walled, at ``quick`` scale: a quasi-static preparation
  gives the same void ratio at both (the issue's bound: |Δe| < 0.005);
* **paper_walls** – the walled samples at the paper's size (13 528 particles), where their global
  void ratio can be set beside the paper's (the wall zone's share of the volume depends on the size);
* **paper_default** – the samples of the default configuration (``presets.case`` with no options:
  the calibrated μ_prep of the default row) at the paper's size, the check of that calibration.

The jobs run on the campaign runner (:func:`liqdem.campaign.prepare_samples`, Dask): every sample file
goes to ``--work``, named by its preparation as in a campaign (a valid one is reused, so an interrupted
run resumes), and the table of all jobs is written to ``--out`` as a compact
``ensemble`` file (one row per job, dimension ``run``).  Run::

    python -m liqdem.studies.preparation_checks --out book/data/beyond/preparation_checks.nc --workers 2
"""

from __future__ import annotations

import argparse
import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

RATE_FACTORS = (1.0, 0.5)
"""Inertial numbers of the rate check, as factors of the protocol's."""


@dataclass(frozen=True)
class Job:
    """One preparation: which sample, boundary, seed, scale, rolling reading and rate factor."""

    group: str
    sample: str
    boundary: str
    seed: int
    scale: str
    lever_arm: str
    rate_factor: float

    @property
    def name(self) -> str:
        return (f"{self.group}-{self.sample}-{self.boundary}-{self.lever_arm}-{self.scale}-s{self.seed}"
                f"-I{self.rate_factor:g}")


def default_jobs(lever_arm: str = "contact_radius", rate_seeds=(1,), paper_seeds=(1, 2, 3),
                 rate_samples=("UC1", "UC3"), wall_rate_factors=(), default_seeds=(),
                 paper_lever_arms=None) -> list[Job]:
    """The rate check (``rate_samples`` × periodic/walls × ``rate_seeds`` × :data:`RATE_FACTORS`, quick;
    walls also at ``wall_rate_factors``), the paper-scale walled samples (UC1–UC3 × ``paper_seeds`` for
    each reading of ``paper_lever_arms``, default: ``lever_arm`` alone) and the default configuration's
    samples at the paper's size (UC1–UC3 × ``default_seeds``)."""
    from ..presets import DEFAULT_BOUNDARY, ROLLING_LEVER_ARM
    jobs = [Job("rate", s, b, seed, "quick", lever_arm, f)
            for s in rate_samples for b in ("periodic", "walls") for seed in rate_seeds
            for f in RATE_FACTORS + (tuple(wall_rate_factors) if b == "walls" else ())]
    jobs += [Job("paper_walls", s, "walls", seed, "paper", arm, 1.0)   # seed-major: a partial run
             for arm in (paper_lever_arms or (lever_arm,))                # covers every sample
             for seed in paper_seeds for s in ("UC1", "UC2", "UC3")]
    jobs += [Job("paper_default", s, DEFAULT_BOUNDARY, seed, "paper", ROLLING_LEVER_ARM, 1.0)  # seed-major:
             for seed in default_seeds for s in ("UC1", "UC2", "UC3")]   # a partial run covers every sample
    return jobs


def case_kwargs(job: Job) -> dict:
    """The arguments of :func:`liqdem.presets.case` of a job: the paper's μ_prep and the study's cloud, or for
    the ``paper_default`` group the calibrated preparation of the boundary and lever arm; the inertial number
    of the compressions ``rate_factor`` × the protocol's."""
    from .. import presets
    from ..protocols.preparation import PreparationConfig
    kw = {"test_id": job.sample, "scale": job.scale, "seed": job.seed, "boundary": job.boundary,
          "lever_arm": job.lever_arm, "dt_fraction": presets.STUDY_DT_FRACTION}
    if job.group == "paper_default":
        kw["mu_prep_source"] = "calibrated"
    else:
        kw |= {"mu_prep_source": "paper", "initial_solid_fraction": presets.STUDY_CLOUD}
    if job.rate_factor != 1.0:
        kw["preparation_inertial_number"] = PreparationConfig().inertial_number * job.rate_factor
    return kw


def case_of(job: Job):
    """The :class:`~liqdem.presets.Case` of a job (:func:`case_kwargs`)."""
    from .. import presets
    return presets.case(**case_kwargs(job))


def row_of(job: Job, sample_file) -> dict:
    """The job's row of the table, measured on its sample file."""
    from ..state_file import from_dataset
    from ..schema import open_checked
    ds, problems = open_checked(sample_file, "sample")
    if ds is None or problems:
        raise ValueError(f"{sample_file}: {problems[0] if problems else 'not a sample file'}")
    c = case_of(job)
    m = from_dataset(ds).measure()
    steps = {s["name"]: s["steps"] for s in json.loads(ds.attrs["preparation_stages"])}
    return {**asdict(job), "inertial_number": c.preparation.inertial_number, "mu_prep": c.preparation.mu_prep,
            "n_particles": int(ds.sizes["particle"]),
            "void_ratio": float(m.void_ratio),
            "void_ratio_interior": float(getattr(m, "void_ratio_interior", float("nan"))),
            "steps_compression_low": steps.get("compression_low", -1),
            "steps_compression_high": steps.get("compression_high", -1),
            "converged": int(ds.attrs["preparation_converged"]),
            "preparation_wall_s": float(ds.attrs["preparation_wall_s"]),
            "git_commit": str(ds.attrs.get("git_commit", "unknown"))}


VARIABLES = {  # name: (units, long_name)
    "inertial_number": ("1", "inertial number of the compressions at their target stress"),
    "rate_factor": ("1", "inertial number as a factor of the protocol's"),
    "mu_prep": ("1", "friction of the compression to 20 kPa"),
    "seed": ("1", "seed of the random cloud"),
    "n_particles": ("1", "number of particles"),
    "void_ratio": ("1", "void ratio at 100 kPa (between the walls, or of the periodic cell)"),
    "void_ratio_interior": ("1", "void ratio of the interior region at 100 kPa (walls only)"),
    "steps_compression_low": ("1", "steps of the compression to 20 kPa"),
    "steps_compression_high": ("1", "steps of the compression to 100 kPa"),
    "converged": ("1", "1 if every compression stage converged"),
    "preparation_wall_s": ("s", "wall time of the preparation (one thread)"),
}


def table(rows: list[dict]):
    """The rows as an ``ensemble`` Dataset on the dimension ``run``."""
    import numpy as np
    import xarray as xr
    rows = sorted(rows, key=lambda r: Job(**{k: r[k] for k in Job.__dataclass_fields__}).name)
    ds = xr.Dataset()
    for k in ("group", "sample", "boundary", "scale", "lever_arm"):
        ds[k] = ("run", np.array([r[k] for r in rows], dtype=object), {"long_name": k.replace("_", " ")})
    for k, (u, ln) in VARIABLES.items():
        ds[k] = ("run", np.array([r[k] for r in rows], dtype=float), {"units": u, "long_name": ln})
    ds.attrs.update({"title": "liqdem preparation checks (rate halving, paper-scale walled samples)",
                     "Conventions": "CF-1.8", "runs": len(rows),
                     "source_commits": ", ".join(sorted({r["git_commit"] for r in rows})),
                     "compute_s": float(sum(r["preparation_wall_s"] for r in rows)),
                     "note": "compact file for the book, built by liqdem.studies.preparation_checks"})
    return ds


RATE_BOUND = 0.005
"""The rate check's bound on |Δe| when the compression rate halves."""


def rate_pairs(ds) -> list[dict]:
    """The rate check of a table from :func:`table`, one dict per sample, boundary, seed and lever arm
    prepared at both I and I/2 (sorted by that key): ``e`` and ``e_interior`` (1) and ``steps_low``
    (steps of the compression to 20 kPa) per rate factor, ``inertial_number`` at factor 1,
    ``de`` = e(I/2) − e(I) and ``de_interior`` likewise (NaN for periodic samples)."""
    import numpy as np
    keyed: dict = {}
    for k in np.nonzero(ds["group"].values == "rate")[0]:
        key = (str(ds["sample"].values[k]), str(ds["boundary"].values[k]), int(ds["seed"].values[k]),
               str(ds["lever_arm"].values[k]))
        keyed.setdefault(key, {})[float(ds["rate_factor"].values[k])] = int(k)
    out = []
    for key, by in sorted(keyed.items()):
        if not {1.0, 0.5} <= set(by):
            continue
        val = lambda v: {f: float(ds[v].values[k]) for f, k in sorted(by.items(), reverse=True)}  # noqa: E731
        e, ei = val("void_ratio"), val("void_ratio_interior")
        out.append({"sample": key[0], "boundary": key[1], "seed": key[2], "lever_arm": key[3],
                    "inertial_number": float(ds["inertial_number"].values[by[1.0]]),
                    "e": e, "e_interior": ei, "steps_low": {f: int(x) for f, x in val("steps_compression_low").items()},
                    "de": e[0.5] - e[1.0], "de_interior": ei[0.5] - ei[1.0]})
    return out


def worst_rate_change(pairs: list[dict], boundary: str, interior: bool = False) -> float:
    """Largest |Δe| (or interior |Δe|) of the ``boundary``'s pairs from :func:`rate_pairs`; NaN if none."""
    v = [abs(p["de_interior" if interior else "de"]) for p in pairs if p["boundary"] == boundary]
    return max(v) if v else float("nan")


def seed_mean_changes(pairs: list[dict], interior: bool = False) -> list[dict]:
    """The rate check judged on the seed ensemble: the pairs from :func:`rate_pairs` grouped by sample,
    boundary and lever arm, one dict per group with ``seeds``, and per rate factor ``f`` < 1 that every
    seed of the group was prepared at: ``shift[f]``, the seed mean of e(f·I) − e(I) (or of the interior
    e), ``sem[f]``, its standard error (sample standard deviation / √n; NaN for one seed), and
    ``scatter``, the sample standard deviation of e(I) over the seeds.  One packing is one draw of a
    chaotic system, so a rate effect is what moves the seed mean, and ``sem`` says how well three or so
    seeds know it.  Groups without the interior value are left out when ``interior``."""
    import numpy as np
    key = "e_interior" if interior else "e"
    groups: dict = {}
    for p in pairs:
        if interior and np.isnan(p[key][1.0]):
            continue
        groups.setdefault((p["sample"], p["boundary"], p["lever_arm"]), []).append(p)
    out = []
    for (sample, boundary, arm), ps in sorted(groups.items()):
        factors = sorted(set.intersection(*(set(p[key]) for p in ps)) - {1.0}, reverse=True)
        shift, sem = {}, {}
        e_full = np.array([p[key][1.0] for p in ps])
        for f in factors:
            d = np.array([p[key][f] - p[key][1.0] for p in ps])
            shift[f] = float(d.mean())
            sem[f] = float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else float("nan")
        out.append({"sample": sample, "boundary": boundary, "lever_arm": arm,
                    "seeds": [p["seed"] for p in ps], "shift": shift, "sem": sem,
                    "scatter": float(e_full.std(ddof=1)) if e_full.size > 1 else float("nan")})
    return out


def grows_as_rate_falls(group: dict) -> bool | None:
    """Whether a group's seed-mean shift (from :func:`seed_mean_changes`) keeps one sign and grows in
    size at every slower rate, as a rate effect would; None with fewer than two slower rates."""
    fs = sorted(group["shift"], reverse=True)
    if len(fs) < 2:
        return None
    d = [group["shift"][f] for f in fs]
    return bool(all(x * d[0] > 0 for x in d) and all(abs(b) >= abs(a) for a, b in zip(d, d[1:])))


def worst_mean_shift(groups: list[dict], boundary: str) -> float:
    """Largest |seed-mean shift| of the ``boundary``'s groups from :func:`seed_mean_changes`, over every
    slower rate; NaN if none."""
    v = [abs(x) for g in groups if g["boundary"] == boundary for x in g["shift"].values()]
    return max(v) if v else float("nan")


def run(jobs: list[Job], work: Path, out: Path, workers: int = 2, quiet: bool = False,
        scheduler: str | None = None) -> Path:
    """Prepare the samples of ``jobs`` in ``work`` on the campaign runner
    (:func:`liqdem.campaign.prepare_samples`: Dask, ``workers`` processes of one numba thread, or the
    cluster at ``scheduler``) and write the table to ``out``.

    The table is rewritten (atomically) whenever a sample is finished, in job order, so a run stopped part
    way leaves the jobs done so far in ``out``; a rerun reuses their sample files and goes on.  Raises
    RuntimeError naming the preparations that failed (the others are in the table)."""
    from ..api import shared_sample_path
    from ..campaign import prepare_samples
    from ..ncio import write_dataset
    work.mkdir(parents=True, exist_ok=True)
    kws = [case_kwargs(j) for j in jobs]
    files = [shared_sample_path(case_of(j), work) for j in jobs]
    rows: dict[int, dict] = {}

    def done(sample_file, error):
        if error is None:
            rows.update({k: row_of(jobs[k], f) for k, f in enumerate(files) if f == sample_file})
            write_dataset(table([rows[k] for k in sorted(rows)]), out, "ensemble")

    for k, f in enumerate(files):      # the jobs whose sample is on disk already
        if f.is_file():
            try:
                rows[k] = row_of(jobs[k], f)
            except ValueError:
                pass
    if rows:
        write_dataset(table([rows[k] for k in sorted(rows)]), out, "ensemble")
    result = prepare_samples(kws, work, workers=workers, scheduler=scheduler, quiet=quiet,
                             desc="preparation checks", on_done=done)
    failed = sorted({e for _, e in result if e})
    if failed:
        raise RuntimeError(f"{len(failed)} preparation(s) failed: " + "; ".join(failed))
    rows.update({k: row_of(jobs[k], f) for k, (f, _) in enumerate(result) if k not in rows})
    write_dataset(table([rows[k] for k in sorted(rows)]), out, "ensemble")
    return out


def main(argv=None) -> int:  # pragma: no cover - used by `make beyond`
    ap = argparse.ArgumentParser(prog="python -m liqdem.studies.preparation_checks", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="book/data/beyond/preparation_checks.nc",
                    help="the table (default: book/data/beyond/preparation_checks.nc)")
    ap.add_argument("--work", default="data/beyond/preparation_checks",
                    help="folder of the sample files, reused on a rerun (default: data/beyond/preparation_checks)")
    ap.add_argument("--workers", type=int, default=int(os.environ.get("WORKERS", 2)),
                    help="processes, one numba thread each (default: $WORKERS or 2)")
    ap.add_argument("--lever-arm", default="contact_radius", help="rolling reading (default: contact_radius)")
    ap.add_argument("--rate-seeds", default="1", help="seeds of the rate check, comma separated (default: 1)")
    ap.add_argument("--paper-seeds", default="1,2,3",
                    help="seeds of the paper-scale walled samples, comma separated (default: 1,2,3)")
    ap.add_argument("--paper-lever-arms", default="",
                    help="rolling readings of the paper-scale walled samples, comma separated, e.g. "
                         "contact_radius,overlap,length (default: --lever-arm's)")
    ap.add_argument("--default-seeds", default="",
                    help="seeds of the default configuration's samples at the paper's size, comma separated "
                         "(default: none)")
    ap.add_argument("--wall-rate-factors", default="",
                    help="further rate factors of the walled rate check, comma separated, e.g. 0.25 (default: none)")
    ap.add_argument("--scheduler", default=None,
                    help="address of a running Dask scheduler (default: a local cluster of --workers processes)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    a = ap.parse_args(argv)
    seeds = lambda s: tuple(int(x) for x in s.split(",") if x)  # noqa: E731
    from ..kernels.contact_law import LEVER_ARMS
    paper_arms = tuple(x for x in a.paper_lever_arms.split(",") if x)
    for arm in (a.lever_arm,) + paper_arms:
        if arm not in LEVER_ARMS:
            ap.error(f"rolling reading {arm!r}: not one of {', '.join(LEVER_ARMS)}")
    jobs = default_jobs(a.lever_arm, seeds(a.rate_seeds), seeds(a.paper_seeds),
                        wall_rate_factors=tuple(float(x) for x in a.wall_rate_factors.split(",") if x),
                        default_seeds=seeds(a.default_seeds),
                        paper_lever_arms=paper_arms or None)
    print(run(jobs, Path(a.work), Path(a.out), a.workers, a.quiet, a.scheduler))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
