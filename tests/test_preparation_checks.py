"""liqdem.preparation_checks: its jobs prepare real samples and its table is a valid ensemble file."""

import numpy as np
import xarray as xr

from liqdem import preparation_checks as pc
from liqdem.schema import validate_file


def test_default_jobs_cover_the_rate_check_and_the_paper_scale_walls():
    jobs = pc.default_jobs(rate_seeds=(1, 2))
    rate = [j for j in jobs if j.group == "rate"]
    assert {j.rate_factor for j in rate} == set(pc.RATE_FACTORS) and {j.boundary for j in rate} == {"periodic", "walls"}
    paper = [j for j in jobs if j.group == "paper_walls"]
    assert {(j.sample, j.seed) for j in paper} == {(s, k) for s in ("UC1", "UC2", "UC3") for k in (1, 2, 3)}
    assert all(j.scale == "paper" and j.boundary == "walls" for j in paper)
    assert len({j.name for j in jobs}) == len(jobs)


def test_a_job_prepares_its_sample_at_the_halved_rate_and_the_table_validates(tmp_path):
    job = pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 0.5)
    c = pc.case_of(job)
    assert c.preparation.inertial_number == 0.5 * pc.case_of(
        pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 1.0)).preparation.inertial_number
    assert c.preparation.mu_prep == 0.12 and c.preparation.initial_solid_fraction == 0.45
    row = pc.run_job(job, str(tmp_path))
    assert row["converged"] == 1 and row["n_particles"] == 1000
    assert 0.5 < row["void_ratio_interior"] < row["void_ratio"] < 1.2
    again = pc.run_job(job, str(tmp_path))           # reused from its sample file: same numbers
    assert again["void_ratio"] == row["void_ratio"]
    out = tmp_path / "checks.nc"
    from liqdem.ncio import write_dataset
    write_dataset(pc.table([row, {**row, "rate_factor": 1.0}]), out, "ensemble")
    assert validate_file(out) == []
    with xr.open_dataset(out) as ds:
        assert ds.sizes["run"] == 2 and np.all(ds["void_ratio"].values == row["void_ratio"])
