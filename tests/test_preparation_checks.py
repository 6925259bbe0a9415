"""liqdem.studies.preparation_checks: its jobs prepare real samples and its table is a valid ensemble file."""

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import preparation_checks as pc
from liqdem import presets
from liqdem.schema import validate_file


def test_default_jobs_cover_the_rate_check_and_the_paper_scale_walls():
    jobs = pc.default_jobs(rate_seeds=(1, 2))
    rate = [j for j in jobs if j.group == "rate"]
    assert {j.rate_factor for j in rate} == set(pc.RATE_FACTORS) and {j.boundary for j in rate} == {"periodic", "walls"}
    paper = [j for j in jobs if j.group == "paper_walls"]
    assert {(j.sample, j.seed) for j in paper} == {(s, k) for s in ("UC1", "UC2", "UC3") for k in (1, 2, 3)}
    assert all(j.scale == "paper" and j.boundary == "walls" for j in paper)
    assert len({j.name for j in jobs}) == len(jobs)
    default = [j for j in pc.default_jobs(default_seeds=(1, 2)) if j.group == "paper_default"]
    assert {(j.sample, j.seed) for j in default} == {(s, k) for s in ("UC1", "UC2", "UC3") for k in (1, 2)}
    assert all(pc.case_of(j).preparation == presets.case(j.sample, "paper", j.seed).preparation for j in default)


def test_paper_scale_walls_for_several_readings():
    jobs = [j for j in pc.default_jobs(paper_lever_arms=("contact_radius", "length")) if j.group == "paper_walls"]
    assert len(jobs) == 18 and {j.lever_arm for j in jobs} == {"contact_radius", "length"}
    assert [j.seed for j in jobs[:3]] == [1, 1, 1]          # seed-major: a partial run covers every sample
    assert all(pc.case_of(j).material.rolling.lever_arm == j.lever_arm for j in jobs)


def test_the_rate_factor_is_the_preparation_inertial_number_knob_and_slow_stages_get_more_steps():
    base = presets.case("UC1", "ci", 1).preparation
    half = pc.case_of(pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 0.5)).preparation
    quarter = pc.case_of(pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 0.25)).preparation
    assert half.inertial_number == 0.5 * base.inertial_number and half.max_stage_steps == base.max_stage_steps
    assert quarter.inertial_number == 0.25 * base.inertial_number
    assert quarter.max_stage_steps == 2 * base.max_stage_steps        # the limit grows as 1/I below I/2
    from liqdem.campaign import parse_spec
    spec = parse_spec({"name": "r", "out": "x", "grid": {"preparation_inertial_number": [1e-3, 5e-4]},
                       "overrides": {"prepare_only": True}})
    assert spec.grid["preparation_inertial_number"] == (1e-3, 5e-4)
    import pytest
    from liqdem.params import ParameterError
    with pytest.raises(ParameterError, match="preparation_inertial_number"):
        presets.case("UC1", "ci", 1, preparation_inertial_number=0.05)


@pytest.mark.slow
def test_jobs_run_on_the_campaign_runner_resume_and_their_table_validates(tmp_path):
    a = pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 0.5)
    b = pc.Job("rate", "UC1", "walls", 1, "ci", "contact_radius", 1.0)
    c = pc.case_of(a)
    assert c.preparation.mu_prep == 0.12 and c.preparation.initial_solid_fraction == 0.45
    work, out = tmp_path / "work", tmp_path / "checks.nc"
    pc.run([a], work, out, workers=1, quiet=True)                 # a run stopped after its first job
    assert validate_file(out) == []
    with xr.open_dataset(out) as ds:
        assert ds.sizes["run"] == 1 and ds["rate_factor"].item() == 0.5
        first = ds["void_ratio"].item()
    (sample,) = work.glob("*.sample.nc")
    stamp = sample.stat().st_mtime_ns
    pc.run([a, b], work, out, workers=2, quiet=True)               # rerun: the first sample reused
    assert sample.stat().st_mtime_ns == stamp and len(list(work.glob("*.sample.nc"))) == 2
    assert validate_file(out) == []
    with xr.open_dataset(out) as ds:
        assert ds.sizes["run"] == 2 and sorted(ds["rate_factor"].values) == [0.5, 1.0]
        row = ds.isel(run=int(np.nonzero(ds["rate_factor"].values == 0.5)[0][0]))
        assert row["void_ratio"].item() == first and row["converged"].item() == 1
        assert row["n_particles"].item() == 1000 and 0.5 < row["void_ratio_interior"].item() < first < 1.2


def _row(job, e, e_int, steps):
    return {**job.__dict__, "inertial_number": 1e-3 * job.rate_factor, "mu_prep": 0.12, "n_particles": 4000,
            "void_ratio": e, "void_ratio_interior": e_int, "steps_compression_low": steps,
            "steps_compression_high": 10, "converged": 1, "preparation_wall_s": 1.0, "git_commit": "x"}


def test_rate_pairs_pair_each_sample_across_rate_factors_and_find_the_worst_change():
    nan = float("nan")
    rows = [_row(pc.Job("rate", "UC1", "periodic", 1, "quick", "contact_radius", 1.0), 0.70, nan, 100),
            _row(pc.Job("rate", "UC1", "periodic", 1, "quick", "contact_radius", 0.5), 0.698, nan, 210),
            _row(pc.Job("rate", "UC1", "walls", 1, "quick", "contact_radius", 1.0), 0.76, 0.66, 120),
            _row(pc.Job("rate", "UC1", "walls", 1, "quick", "contact_radius", 0.5), 0.766, 0.68, 250),
            _row(pc.Job("rate", "UC1", "walls", 1, "quick", "contact_radius", 0.25), 0.767, 0.69, 520),
            _row(pc.Job("rate", "UC3", "walls", 2, "quick", "contact_radius", 1.0), 0.81, 0.72, 90),  # no I/2: unpaired
            _row(pc.Job("paper_walls", "UC1", "walls", 1, "paper", "contact_radius", 1.0), 0.72, 0.66, 300)]
    pairs = pc.rate_pairs(pc.table(rows))
    assert [(p["sample"], p["boundary"], p["seed"]) for p in pairs] == [("UC1", "periodic", 1), ("UC1", "walls", 1)]
    per, walls = pairs
    assert np.isclose(per["de"], -0.002) and np.isnan(per["de_interior"]) and per["steps_low"] == {1.0: 100, 0.5: 210}
    assert np.isclose(walls["de"], 0.006) and np.isclose(walls["de_interior"], 0.02)
    assert list(walls["e"]) == [1.0, 0.5, 0.25] and walls["inertial_number"] == 1e-3
    assert np.isclose(pc.worst_rate_change(pairs, "periodic"), 0.002)
    assert np.isclose(pc.worst_rate_change(pairs, "walls", interior=True), 0.02)
    assert np.isnan(pc.worst_rate_change(pairs, "periodic", interior=True))
    assert np.isnan(pc.worst_rate_change(pairs, "nonexistent"))
    assert np.isclose(walls["e"][0.25] - walls["e"][0.5], 0.001) and 0.25 not in per["e"]   # periodic: no I/4
    # the committed table: UC1 and UC3, periodic and walls, each at I and I/2
    from liqdem.studies import figures
    f = figures.repo_root() / "book" / "data" / "beyond" / "preparation_checks.nc"
    with xr.open_dataset(f) as ds:
        committed = pc.rate_pairs(ds.load())
    assert len(committed) == 12 and {p["boundary"] for p in committed} == {"periodic", "walls"}
    assert {p["seed"] for p in committed} == {1, 2, 3}
    assert all(0.25 in p["e"] for p in committed if p["boundary"] == "walls")


def test_seed_mean_changes_judge_the_rate_on_the_ensemble():
    nan = float("nan")
    rows = []
    # walls UC1: e(I/2) - e(I) = +0.006, -0.004, +0.001 over seeds 1-3 (mean +0.001); seed 1 also at I/4
    for seed, e1, e2, i1, i2 in ((1, 0.760, 0.766, 0.66, 0.68), (2, 0.765, 0.761, 0.67, 0.66),
                                 (3, 0.762, 0.763, 0.65, 0.66)):
        rows += [_row(pc.Job("rate", "UC1", "walls", seed, "quick", "contact_radius", 1.0), e1, i1, 100),
                 _row(pc.Job("rate", "UC1", "walls", seed, "quick", "contact_radius", 0.5), e2, i2, 200)]
    rows.append(_row(pc.Job("rate", "UC1", "walls", 1, "quick", "contact_radius", 0.25), 0.770, 0.70, 400))
    rows += [_row(pc.Job("rate", "UC3", "periodic", 1, "quick", "contact_radius", f), e, nan, 100)
             for f, e in ((1.0, 0.745), (0.5, 0.744))]
    pairs = pc.rate_pairs(pc.table(rows))
    groups = pc.seed_mean_changes(pairs)
    assert [(g["sample"], g["boundary"], g["seeds"]) for g in groups] == [("UC1", "walls", [1, 2, 3]),
                                                                          ("UC3", "periodic", [1])]
    walls, per = groups
    assert list(walls["shift"]) == [0.5]                     # I/4 only in seed 1: not a seed mean
    assert np.isclose(walls["shift"][0.5], 0.001)
    assert np.isclose(walls["sem"][0.5], np.std([0.006, -0.004, 0.001], ddof=1) / np.sqrt(3))
    assert np.isclose(walls["scatter"], np.std([0.760, 0.765, 0.762], ddof=1))
    assert np.isclose(per["shift"][0.5], -0.001) and np.isnan(per["sem"][0.5]) and np.isnan(per["scatter"])
    assert np.isclose(pc.worst_mean_shift(groups, "walls"), 0.001)
    assert np.isclose(pc.worst_mean_shift(groups, "periodic"), 0.001)
    assert np.isnan(pc.worst_mean_shift(groups, "nonexistent"))
    inner = pc.seed_mean_changes(pairs, interior=True)       # periodic samples have no interior
    assert [g["boundary"] for g in inner] == ["walls"] and np.isclose(inner[0]["shift"][0.5], 0.02 / 3)


def test_a_rate_effect_keeps_its_sign_and_grows_as_the_rate_falls():
    g = {"shift": {0.5: 0.002, 0.25: 0.005}}
    assert pc.grows_as_rate_falls(g) is True
    assert pc.grows_as_rate_falls({"shift": {0.5: 0.0097, 0.25: 0.0026}}) is False     # shrinks
    assert pc.grows_as_rate_falls({"shift": {0.5: 0.0054, 0.25: -0.0068}}) is False    # changes sign
    assert pc.grows_as_rate_falls({"shift": {0.5: 0.002}}) is None
