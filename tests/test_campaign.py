"""Campaigns on dask.distributed: a grid of cases, one failing, resumable, combined into one Dataset."""

import json
import multiprocessing

import numpy as np
import pytest
import xarray as xr

from liqdem.campaign import load_spec, parse_spec, run_campaign
from liqdem.cli import main
from liqdem.params import ParameterError
from liqdem.schema import validate_file

SPEC = """\
name: tiny
out: out
grid:
  test: [UC1]
  seed: [1, 2]
  scale: [ci]
  boundary: [walls, periodic]
overrides:
  n_particles: 200
  axial_strain_max: 0.01
  wall_friction: 0.1
  mu_prep_source: paper
"""


def test_campaign_runs_fails_one_resumes_and_combines(tmp_path, capsys):
    spec = tmp_path / "c.yaml"
    spec.write_text(SPEC)
    r = run_campaign(spec, workers=2, quiet=True)
    assert (r["total"], r["run"], r["skipped"], r["failed"]) == (4, 2, 0, 2)
    assert all("ParameterError" in f["error"] and "wall_friction" in f["error"] for f in r["failures"])
    assert {f["boundary"] for f in r["failures"]} == {"periodic"}
    assert len(json.loads((tmp_path / "out" / "failures.json").read_text())) == 2
    for s in (1, 2):
        assert validate_file(tmp_path / "out" / "cases" / f"test=UC1__seed={s}__scale=ci__boundary=walls" / "UC1.nc") == []
    ds = xr.load_dataset(r["dataset"])
    assert dict(ds.sizes) == {"test": 1, "seed": 2, "scale": 1, "boundary": 2, "shell": 8}
    ok = ds.sel(test="UC1", scale="ci", boundary="walls")
    assert np.all(ok["status"].values == 0) and np.all(ok["q_peak"].values > 0)
    from liqdem.claims.responses import RESPONSES, classify
    for s in (1, 2):     # the response type is the classifier's on the case's own history
        h = xr.load_dataset(tmp_path / "out" / "cases" / f"test=UC1__seed={s}__scale=ci__boundary=walls" / "UC1.nc")
        want = classify(h)
        assert RESPONSES[int(ok["response"].sel(seed=s))] == want
    assert np.all(np.isnan(ds.sel(boundary="periodic")["response"].values))   # the _FillValue (-1) reads as NaN
    # the default boundary is walls: the interior region is recorded (in a box of 200 particles it is
    # under 2 d50 wide, so its value means nothing here; see measure.INTERIOR_MARGIN_D50)
    assert np.all(np.isfinite(ok["void_ratio_interior_before_shear"].values))
    assert np.all(ok["n_particles"].values == 200)
    bad = ds.sel(boundary="periodic")
    assert np.all(bad["status"].values == 1) and np.all(np.isnan(bad["q_peak"].values))
    # a failed case keeps why it failed; a done one its smallest p' and where it occurred
    assert all(str(x).startswith("failed: ParameterError") and "wall_friction" in str(x)
               for x in bad["end_reason"].values.ravel())
    for s in (1, 2):
        h = xr.load_dataset(tmp_path / "out" / "cases" / f"test=UC1__seed={s}__scale=ci__boundary=walls" / "UC1.nc")
        i = int(np.argmin(h["p"].values))
        assert float(ok["p_min"].sel(seed=s)) == float(h["p"].values[i])
        assert float(ok["axial_strain_at_p_min"].sel(seed=s)) == float(h["axial_strain"].values[i])
    assert ds["q_peak"].attrs["units"] == "Pa" and ds["void_ratio_before_shear"].attrs["units"] == "1"
    assert validate_file(r["dataset"]) == [] and ds.attrs["kind"] == "campaign"
    # the commits of the cases it combines: those their histories record (the failed ones wrote none)
    made_by = {xr.load_dataset(tmp_path / "out" / "cases" / f"test=UC1__seed={s}__scale=ci__boundary=walls" /
                               "UC1.nc").attrs["git_commit"] for s in (1, 2)}
    assert ds.attrs["source_commits"] == ", ".join(sorted(made_by))
    # re-run: the finished cases are skipped, the failed ones fail again, nothing else runs
    r2 = run_campaign(spec, workers=2, quiet=True)
    assert (r2["run"], r2["skipped"], r2["failed"]) == (0, 2, 2)
    assert not multiprocessing.active_children()
    # combine only: a grown spec runs nothing; its new cases are missing, the finished ones kept as they are
    spec.write_text(SPEC.replace("seed: [1, 2]", "seed: [1, 2, 3]"))
    assert main(["campaign", str(spec), "--combine-only", "--quiet"]) == 0
    part = xr.load_dataset(r["dataset"])
    assert dict(part.sizes)["seed"] == 3 and not (tmp_path / "out" / "cases" / "test=UC1__seed=3__scale=ci__boundary=walls").exists()
    assert list(part["status"].sel(test="UC1", scale="ci", boundary="walls").values) == [0, 0, 2]
    assert np.all(part["status"].sel(boundary="periodic", seed=[1, 2]).values == 1)     # failed before, kept failed
    assert "2 failed before, 2 not run yet" in capsys.readouterr().out
    assert np.array_equal(part["q_peak"].sel(seed=[1, 2]).values, ds["q_peak"].values, equal_nan=True)


def test_only_runs_a_selection_and_keeps_the_rest(tmp_path, capsys):
    """--only runs part of the grid; the other points keep what they have (an earlier failure stays in
    failures.json) or are missing; a selection outside the grid is refused with the allowed values."""
    from liqdem.campaign import parse_selection
    spec_file = tmp_path / "c.yaml"
    spec_file.write_text(SPEC)
    spec = load_spec(spec_file)
    assert parse_selection(spec, ["seed=2", "boundary=walls,periodic"]) == {"seed": (2,), "boundary": ("walls", "periodic")}
    for bad, words in ((["seed=3"], ["--only seed=3", "1, 2"]), (["lever_arm=radius"], ["not a grid name", "test, seed"]),
                       (["seed"], ["NAME=VALUE"])):
        with pytest.raises(ParameterError) as e:
            parse_selection(spec, bad)
        assert all(w in str(e.value) for w in words), str(e.value)
    assert main(["campaign", str(spec_file), "--only", "boundary=box", "--quiet"]) == 2
    assert "walls, periodic" in capsys.readouterr().err
    r = run_campaign(spec_file, workers=1, quiet=True, only=["boundary=periodic"])     # fails at configuration
    assert (r["run"], r["failed"], r["missing"]) == (0, 2, 2)
    r = run_campaign(spec_file, workers=1, quiet=True, only=["seed=2", "boundary=walls"])
    assert (r["run"], r["skipped"], r["failed"], r["missing"]) == (1, 0, 0, 1)
    assert len(json.loads((tmp_path / "out" / "failures.json").read_text())) == 2   # kept from the first run
    st = xr.load_dataset(r["dataset"])["status"].sel(test="UC1", scale="ci")
    assert st.sel(boundary="walls").values.tolist() == [2, 0] and st.sel(boundary="periodic").values.tolist() == [1, 1]


def test_spec_errors_name_the_field(tmp_path):
    base = {"name": "x", "out": "o", "grid": {"seed": [1]}}
    for bad, field in [({"grid": {"seeds": [1]}}, "grid.seeds"), ({"grid": {"test": ["UC9"]}}, "grid.test"),
                       ({"grid": {"seed": [1, 1]}}, "grid.seed"), ({"name": "a b"}, "name"),
                       ({"overrides": {"n_particles": 0}}, "overrides.n_particles"),
                       ({"grid": {"test": ["UC1"], "q_amp_kpa": [50]}}, "grid.q_amp_kpa"),
                       ({"out": None}, "out")]:
        with pytest.raises(ParameterError, match=field.replace(".", r"\.")):
            parse_spec({**base, **bad})
    yaml_text = tmp_path / "e.yaml"              # YAML 1.1 reads 1e9 (no decimal point) as text
    yaml_text.write_text("name: e\nout: o\ngrid:\n  test: [UC1-cyclic]\n  seed: [1]\noverrides:\n  max_cycles: 1e9\n")
    with pytest.raises(ParameterError, match=r"overrides\.max_cycles: '1e9' is text, not an integer.*1\.0e9"):
        load_spec(yaml_text)
    yaml_text.write_text("name: e\nout: o\ngrid:\n  test: [UC1]\n  seed: [1]\noverrides:\n  wall_friction: 1e308\n")
    with pytest.raises(ParameterError, match=r"overrides\.wall_friction: '1e308' is text, not a number"):
        load_spec(yaml_text)
    toml = tmp_path / "c.toml"
    toml.write_text('name = "t"\nout = "o"\n[grid]\nseed = [1, 2]\nq_amp_kpa = [50, 60]\ntest = ["UC1-cyclic"]\n')
    s = load_spec(toml)
    assert s.out == tmp_path / "o" and len(s.cases()) == 4 and list(s.grid) == ["test", "seed", "q_amp_kpa"]


def test_campaign_help_has_an_example(capsys):
    with pytest.raises(SystemExit) as e:
        main(["campaign", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for s in ("--scheduler", "--workers", "--quiet", "grid:", "q_amp_kpa", "[grid]"):
        assert s in out


def test_bad_spec_exits_2(tmp_path, capsys):
    spec = tmp_path / "c.yaml"
    spec.write_text("name: x\nout: o\ngrid: {scale: [huge]}\n")
    assert main(["campaign", str(spec), "--quiet"]) == 2
    assert "grid.scale" in capsys.readouterr().err


def test_cases_that_need_the_same_sample_share_one_preparation(tmp_path):
    """Two seeds x (UC1, UC1-cyclic): four cases, two dense samples, each prepared once."""
    spec = tmp_path / "s.yaml"
    spec.write_text("name: share\nout: out\nsamples: shared\ngrid:\n  test: [UC1, UC1-cyclic]\n  seed: [1, 2]\n"
                    "  scale: [ci]\noverrides:\n  n_particles: 200\n  axial_strain_max: 0.005\n  max_cycles: 1\n")
    r = run_campaign(spec, workers=2, quiet=True)
    assert (r["run"], r["failed"]) == (4, 0), r["failures"]
    samples = sorted(p.name for p in (tmp_path / "shared").glob("*.sample.nc"))
    assert len(samples) == 2 and all(n.startswith("UC1-seed") for n in samples), samples
    for s in samples:
        assert validate_file(tmp_path / "shared" / s) == []
    # both tests of a seed started from the same sample: equal void ratio before shear
    ds = xr.load_dataset(r["dataset"])
    e = ds["void_ratio_before_shear"].sel(scale="ci")
    assert np.array_equal(e.sel(test="UC1").values, e.sel(test="UC1-cyclic").values)
    assert not list((tmp_path / "out" / "cases").rglob("*.sample.nc"))


def test_campaign_on_an_existing_scheduler(tmp_path):
    """--scheduler ADDRESS: the same campaign on a cluster started elsewhere (here a separate LocalCluster)."""
    from dask.distributed import LocalCluster
    spec = tmp_path / "e.yaml"
    spec.write_text("name: ext\nout: out\ngrid:\n  test: [UC3]\n  seed: [1, 2]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert main(["campaign", str(spec), "--scheduler", cluster.scheduler_address, "--quiet"]) == 0
        assert len(cluster.workers) == 2  # the campaign left the cluster it did not start running
    ds = xr.load_dataset(tmp_path / "out" / "ext.nc")
    assert np.all(ds["status"].values == 0) and dict(ds.sizes) == {"test": 1, "seed": 2, "scale": 1, "shell": 8}


def test_a_case_killed_part_way_resumes_from_its_checkpoint(tmp_path):
    """Seed 1 was killed part way by this spec's configuration: it continues from its checkpoint.  Seed 2
    left a checkpoint of another configuration (an older version of the spec): it starts afresh."""
    from liqdem import api
    from liqdem.campaign import case_kwargs
    from liqdem.presets import case
    spec = tmp_path / "k.yaml"
    spec.write_text("name: k\nout: out\nsamples: samples\ngrid:\n  test: [UC1]\n  seed: [1, 2]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 200\n  axial_strain_max: 0.01\n")
    s = load_spec(spec)
    for pt in s.cases():
        kw = case_kwargs(pt, s.overrides)
        if pt["seed"] == 2:
            kw["axial_strain_max"] = 0.02
        c = case(**kw)
        calls = {"n": 0}

        def killer(frac, m, calls=calls):
            calls["n"] += 1
            if calls["n"] == 4:
                raise KeyboardInterrupt
        with pytest.raises(KeyboardInterrupt):
            api.run_case(c, s.out / "cases" / s.key(pt), sample_file=api.shared_sample_path(c, s.samples_dir),
                         checkpoint_every_s=0.0, progress_test=killer)
    r = run_campaign(spec, workers=2, quiet=True)
    assert (r["run"], r["failed"]) == (2, 0), r["failures"]
    resumed = {pt["seed"]: xr.load_dataset(s.out / "cases" / s.key(pt) / "UC1.nc").attrs["resumed_at_step"]
               for pt in s.cases()}
    assert resumed[1] > 0 and resumed[2] == -1
    assert not list((s.out / "cases").rglob("*.ckpt.nc"))
    assert main(["info", str(r["dataset"])]) == 0 and main(["validate", str(r["dataset"])]) == 0


def test_a_spec_can_grid_the_boundary_and_the_rolling_reading():
    """The model-form study's grid: boundary × lever arm × seed, with the paper's μ_prep."""
    from liqdem import presets
    from liqdem.campaign import case_kwargs, parse_spec
    from liqdem.params import ParameterError
    spec = parse_spec({"name": "study", "out": "runs", "grid": {"test": ["UC2"], "seed": [1, 2],
                       "boundary": ["periodic", "walls"], "lever_arm": ["contact_radius", "length"]},
                       "overrides": {"mu_prep_source": "paper", "initial_solid_fraction": 0.45}})
    cases = spec.cases()
    assert len(cases) == 8 and len({spec.key(pt) for pt in cases}) == 8
    for pt in cases:
        c = presets.case(**case_kwargs(pt, spec.overrides))
        assert c.preparation.boundary == pt["boundary"] and c.material.rolling.lever_arm == pt["lever_arm"]
        assert c.preparation.mu_prep == presets.MU_PREP["UC2"] and c.preparation.initial_solid_fraction == 0.45
    for bad in ({"grid": {"boundary": ["box"]}}, {"grid": {"seed": [1]}, "overrides": {"boundary": "box"}},
                {"grid": {"boundary": ["walls"]}, "overrides": {"boundary": "walls"}}):
        with pytest.raises(ParameterError):
            parse_spec({"name": "x", "out": "o", **bad})


def test_the_cyclic_cap_can_be_overridden_for_the_rate_check():
    from liqdem import presets
    from liqdem.campaign import case_kwargs
    from pathlib import Path
    spec = load_spec(Path(__file__).resolve().parents[1] / "book" / "campaigns" / "cyclic_rate.yaml")
    for pt in spec.cases():
        c = presets.case(**case_kwargs(pt, spec.overrides))
        assert c.cyclic.inertial_number == 5e-4 and c.preparation.mu_prep == presets.MU_PREP["UC1"]
    mono = case_kwargs({**spec.cases()[0], "test": "UC1"}, spec.overrides)
    assert "cyclic_inertial_number" not in mono                     # monotonic cases ignore it
    with pytest.raises(ParameterError, match="cyclic_inertial_number"):
        parse_spec({"name": "x", "out": "o", "grid": {"seed": [1]}, "overrides": {"cyclic_inertial_number": 2}})


def test_the_time_step_fraction_can_be_gridded():
    from pathlib import Path

    from liqdem import presets
    from liqdem.campaign import case_kwargs
    spec = load_spec(Path(__file__).resolve().parents[1] / "book" / "campaigns" / "dt_convergence.yaml")
    got = {(pt["test"], presets.case(**case_kwargs(pt, spec.overrides)).integration.dt_fraction) for pt in spec.cases()}
    assert got == {(t, f) for t in ("UC3", "UC1-cyclic") for f in (0.2, 0.3, 0.4)}
    with pytest.raises(ParameterError, match="grid.dt_fraction"):
        parse_spec({"name": "x", "out": "o", "grid": {"dt_fraction": [1.5]}})


def test_the_committed_campaigns_run_at_the_time_step_of_their_files():
    """Every spec of book/campaigns/ grids dt_fraction or runs at the default step (a spec that pins it names
    the default), and every committed file of book/data/beyond/ that records its step records the default,
    so that a change of the default fails here instead of silently changing what a rerun reproduces; make
    beyond names no step of its own."""
    import json
    from pathlib import Path

    import xarray as xr

    from liqdem import presets
    from liqdem.params import Integration
    from liqdem.paramspec import default
    step = default(Integration, "dt_fraction")
    assert presets.STUDY_DT_FRACTION == step
    root = Path(__file__).resolve().parents[1]
    specs_ = sorted((root / "book" / "campaigns").glob("*.yaml"))
    assert specs_
    for f in specs_:
        spec = load_spec(f)
        if "dt_fraction" in spec.grid:   # the time-step checks: each case names its step
            continue
        assert spec.overrides.get("dt_fraction", step) == step, f.name
        for pt in spec.cases()[:2]:
            assert spec.case(pt).integration.dt_fraction == step
        nc = root / "book" / "data" / "beyond" / f"{spec.name}.nc"
        if nc.is_file():
            with xr.open_dataset(nc) as ds:
                rec = json.loads(ds.attrs.get("campaign_spec", "{}")).get("overrides", {})
                assert rec.get("dt_fraction", step) == step, nc.name
                assert json.loads(ds.attrs.get("config_dt_fraction", f"[{step}]")) == [step], nc.name
    make = (root / "Makefile").read_text()
    assert "--dt-fraction" not in make and "STUDY_DT_FRACTION :=" not in make
    with pytest.raises(ParameterError, match="overrides.dt_fraction"):
        parse_spec({"name": "x", "out": "o", "grid": {"seed": [1]}, "overrides": {"dt_fraction": 0}})
    with pytest.raises(ParameterError, match="overrides.dt_fraction"):
        parse_spec({"name": "x", "out": "o", "grid": {"dt_fraction": [0.2]}, "overrides": {"dt_fraction": 0.3}})


def test_done_values_mask_unfinished_cases_and_response_names_read_fill_values():
    import numpy as np
    import xarray as xr
    from liqdem.campaign import done_values
    from liqdem.claims.responses import response_names
    r = xr.Dataset({"status": (("test", "seed"), np.array([[0, 1, 2], [0, 0, 0]], np.int8)),
                    "void_ratio_before_shear": (("test", "seed"), np.array([[0.7, 0.8, 0.9], [1.0, 1.1, 1.2]])),
                    "response": (("test", "seed"), np.array([[3, 0, 0], [-1, 1, 2]], np.int8))},
                   coords={"test": ["UC3", "UC1"], "seed": [1, 2, 3]})
    e = done_values(r, "UC3", "void_ratio_before_shear")
    assert e[0] == 0.7 and np.isnan(e[1:]).all()                    # failed (1) and missing (2) are masked
    assert list(done_values(r, "UC1", "void_ratio_before_shear")) == [1.0, 1.1, 1.2]
    assert response_names(done_values(r, "UC3", "response")) == ["flows", None, None]
    assert response_names([-1, np.nan, 1.0]) == [None, None, "qss_then_dilation"]


def test_the_default_rate_check_reuses_the_robustness_samples():
    """cyclic_rate_default.yaml is robustness.yaml's UC1-cyclic cases (seeds 1-3) with only the cap halved:
    same sample names, so it compares N_L on the same packings."""
    import dataclasses
    from pathlib import Path

    from liqdem import api, presets
    from liqdem.campaign import case_kwargs
    root = Path(__file__).resolve().parents[1] / "book" / "campaigns"
    half, rob = load_spec(root / "cyclic_rate_default.yaml"), load_spec(root / "robustness.yaml")
    assert half.samples == rob.samples
    full = {pt["seed"]: presets.case(**case_kwargs(pt, rob.overrides)) for pt in rob.cases() if pt["test"] == "UC1-cyclic"}
    for pt in half.cases():
        c = presets.case(**case_kwargs(pt, half.overrides))
        ref = full[pt["seed"]]
        assert c.cyclic.inertial_number == 5e-4 and ref.cyclic.inertial_number == 1e-3
        assert api.shared_sample_path(c, "s") == api.shared_sample_path(ref, "s")
        assert dataclasses.replace(c.cyclic, inertial_number=ref.cyclic.inertial_number) == ref.cyclic


def test_a_second_campaign_on_the_same_folder_is_refused_at_once(tmp_path):
    """Two campaigns on one output folder mixed their cases: the folder is locked
    for the whole run, so the second is refused before it runs or combines anything."""
    from liqdem.api import RunRefused, output_lock
    from liqdem.campaign.run import CAMPAIGN_LOCK
    spec = tmp_path / "c.yaml"
    spec.write_text("name: a\nout: out\ngrid:\n  test: [UC1]\n  seed: [1]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")
    other = tmp_path / "d.yaml"
    other.write_text(spec.read_text().replace("name: a", "name: b").replace("0.004", "0.003"))
    (tmp_path / "out").mkdir()
    with output_lock(tmp_path / "out" / CAMPAIGN_LOCK):          # the first campaign, still running
        for s in (spec, other):
            with pytest.raises(RunRefused, match="being written by another liqdem process"):
                run_campaign(s, workers=1, quiet=True)
            with pytest.raises(RunRefused):
                run_campaign(s, workers=1, quiet=True, combine_only=True)
    assert not list((tmp_path / "out" / "cases").iterdir())     # nothing ran


def test_combine_leaves_out_loudly_a_case_of_another_configuration(tmp_path):
    """A case file made by another spec's configuration (same key, another strain limit) is not combined
    as this spec's result: it is marked missing, named in a warning and in the file's attributes."""
    from liqdem.campaign.combine import CombineWarning
    spec = tmp_path / "c.yaml"
    spec.write_text("name: a\nout: out\ngrid:\n  test: [UC1]\n  seed: [1, 2]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")
    assert run_campaign(spec, workers=1, quiet=True)["run"] == 2
    other = tmp_path / "d.yaml"
    other.write_text(spec.read_text().replace("name: a", "name: b").replace("0.004", "0.003"))
    with pytest.warns(CombineWarning, match="2 case file.*another configuration"):
        r = run_campaign(other, workers=1, quiet=True, combine_only=True)
    ds = xr.load_dataset(r["dataset"])
    assert np.all(ds["status"].values == 2) and np.all(np.isnan(ds["q_peak"].values))
    assert len(json.loads(ds.attrs["cases_of_another_configuration"])) == 2
    assert validate_file(r["dataset"]) == []
    ok = xr.load_dataset(run_campaign(spec, workers=1, quiet=True, combine_only=True)["dataset"])
    assert np.all(ok["status"].values == 0) and "cases_of_another_configuration" not in ok.attrs


def test_a_campaign_from_a_checkout_with_uncommitted_changes_is_refused_unless_allowed(tmp_path, monkeypatch):
    """Files must say which code made them: a dirty checkout is refused, or with --allow-dirty its diff is kept
    beside the results and named (by its SHA-256) in them."""
    from liqdem import ncio
    from liqdem.api import RunRefused
    monkeypatch.delenv("LIQDEM_ALLOW_DIRTY", raising=False)
    monkeypatch.setattr(ncio, "git_commit", lambda where=None: "0123abcd-dirty")
    monkeypatch.setattr(ncio, "source_diff", lambda: "diff --git a/x b/x\n+changed\n")
    spec = tmp_path / "c.yaml"
    spec.write_text("name: a\nout: out\ngrid:\n  test: [UC1]\n  seed: [1]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 100\n  axial_strain_max: 0.001\n")
    with pytest.raises(RunRefused, match="uncommitted changes .*--allow-dirty"):
        run_campaign(spec, workers=1, quiet=True)
    assert main(["campaign", str(spec), "--quiet", "--combine-only"]) == 2
    r = run_campaign(spec, workers=1, quiet=True, combine_only=True, allow_dirty=True)
    sha = ncio.source_diff_sha256()
    kept = tmp_path / "out" / f"source-{sha}.diff"
    assert kept.read_text() == "diff --git a/x b/x\n+changed\n"
    assert xr.load_dataset(r["dataset"]).attrs["git_diff_sha256"] == sha


def test_combine_says_which_finished_cases_have_no_sample(tmp_path):
    """A finished case whose sample file is gone is combined with its test's results, its sample measures
    NaN, and a warning names it (the interior void ratios are read from the samples)."""
    from liqdem.campaign.combine import CombineWarning
    spec = tmp_path / "c.yaml"
    spec.write_text("name: a\nout: out\ngrid:\n  test: [UC1]\n  seed: [1, 2]\n  scale: [ci]\n"
                    "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")
    assert run_campaign(spec, workers=1, quiet=True)["run"] == 2
    (gone,) = [p for p in (tmp_path / "out" / "samples").glob("*seed1*.sample.nc")]
    gone.unlink()
    with pytest.warns(CombineWarning, match=r"1 finished case\(s\) have no readable sample file.*seed=1"):
        r = run_campaign(spec, workers=1, quiet=True, combine_only=True)
    ds = xr.load_dataset(r["dataset"]).squeeze()
    assert list(ds["status"].values) == [0, 0] and np.isfinite(ds["q_peak"].values).all()
    e = ds["void_ratio_interior_2d50"].values
    assert np.isnan(e[0]) and np.isfinite(e[1])
