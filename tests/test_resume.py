"""Resuming killed runs: a checkpoint is continued only by
the run it belongs to, any kill leaves a resumable state, samples of other runs are never overwritten."""

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time

import netCDF4
import numpy as np
import pytest
import xarray as xr

from liqdem import api, presets
from liqdem.cli import main
from liqdem.schema import content_digest, validate_file

N = 300  # particles of the api-level tests: seconds each


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _one_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def _small(test, seed=3, **kw):
    c = presets.case(test, scale="ci", seed=seed, n_particles=N, **kw)
    if c.monotonic is not None:
        c = type(c)(**{**c.__dict__, "monotonic": c.monotonic.replace(axial_strain_max=0.02)})
    return c


def _killer(at):
    calls = {"n": 0}

    def progress(frac, m):
        calls["n"] += 1
        if calls["n"] == at:
            raise KeyboardInterrupt
    return progress


@pytest.fixture(scope="module")
def killed_ci(tmp_path_factory, ci_sample):
    """A directory where ``liqdem run UC3 --scale ci --axial-strain-max 0.02`` was interrupted after four
    checkpoints (with its sample)."""
    d = tmp_path_factory.mktemp("killed")
    ci_sample("UC3", d)
    c = presets.case("UC3", "ci", 1, axial_strain_max=0.02)
    with pytest.raises(KeyboardInterrupt):
        api.run_case(c, d, checkpoint_every_s=0.0, progress_test=_killer(5))
    assert (d / "UC3.nc.ckpt.nc").is_file() and not (d / "UC3.nc").exists()
    return d


def test_resume_refuses_the_checkpoint_of_another_run(tmp_path, ci_sample, capsys):
    """The issue's scenario: kill -9 a run, then --resume with another seed or another strain limit."""
    d = tmp_path / "D"
    sample = ci_sample("UC3", d)
    before = _sha(sample)
    cmd = [sys.executable, "-m", "liqdem", "run", "UC3", "--scale", "ci", "--out", str(d),
           "--axial-strain-max", "0.05", "--checkpoint-every", "0", "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.monotonic()
        while not (d / "UC3.nc.ckpt.nc").exists():
            assert proc.poll() is None and time.monotonic() - t0 < 120, "no checkpoint appeared"
            time.sleep(0.05)
        time.sleep(0.3)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert not (d / "UC3.nc").exists()
    base = ["run", "UC3", "--scale", "ci", "--out", str(d), "--resume", "--quiet"]
    t0 = time.monotonic()
    assert main(base + ["--seed", "2", "--axial-strain-max", "0.05"]) == 2
    line = _one_line(capsys)
    assert "seed: 1 in the checkpoint, 2 asked" in line and "--restart" in line
    assert time.monotonic() - t0 < 10  # refused before any preparation
    assert main(base + ["--axial-strain-max", "0.005"]) == 2
    assert "axial_strain_max: 0.05 in the checkpoint, 0.005 asked" in _one_line(capsys)
    # nothing was prepared or overwritten: the sample is the seed-1 sample, alone
    assert _sha(sample) == before and sorted(p.name for p in d.glob("*.sample.nc")) == ["UC3.sample.nc"]
    # the run the checkpoint belongs to continues it; records and attributes agree
    assert main(base + ["--axial-strain-max", "0.05"]) == 0
    ds = xr.load_dataset(d / "UC3.nc")
    assert validate_file(d / "UC3.nc") == [] and ds.attrs["resumed_at_step"] > 0
    with xr.open_dataset(sample) as s:
        assert ds["void_ratio"].values[0] == ds.attrs["void_ratio_before_shear"] == s.attrs["void_ratio"]
    assert not list(d.glob("UC3.nc.*"))


def test_restart_discards_the_checkpoint(killed_ci, tmp_path, capsys):
    d = tmp_path / "D"
    shutil.copytree(killed_ci, d)
    args = ["run", "UC3", "--scale", "ci", "--out", str(d), "--axial-strain-max", "0.01", "--quiet"]
    assert main(args + ["--resume"]) == 2
    assert "axial_strain_max: 0.02 in the checkpoint, 0.01 asked" in _one_line(capsys)
    assert main(args + ["--restart", "--checkpoint-every", "1e6"]) == 0
    ds = xr.load_dataset(d / "UC3.nc")
    assert ds.attrs["resumed_at_step"] == -1 and ds["axial_strain"].values[-1] == pytest.approx(0.01, abs=2e-3)
    assert not (d / "UC3.nc.ckpt.nc").exists()


@pytest.mark.slow
@pytest.mark.parametrize("kill_at_replace", [3, 4])
def test_a_kill_inside_the_checkpoint_writes_leaves_a_resumable_state(tmp_path, monkeypatch, kill_at_replace):
    """A kill at the 3rd or 4th file replacement of the checkpoints (in the old two-file layout: before
    the second sample file, or between it and its records file) must leave a checkpoint that resumes
    to the uninterrupted result."""
    c = _small("UC1")
    full = api.run_case(c, tmp_path / "full", checkpoint_every_s=None)
    out = tmp_path / "killed"
    out.mkdir()
    shutil.copyfile(tmp_path / "full" / "UC1.sample.nc", out / "UC1.sample.nc")  # reused: no write
    calls = {"n": 0}
    replace = os.replace

    def dying_replace(src, dst):
        calls["n"] += 1
        if calls["n"] == kill_at_replace:
            raise KeyboardInterrupt  # the process dies here
        return replace(src, dst)
    monkeypatch.setattr(os, "replace", dying_replace)
    with pytest.raises(KeyboardInterrupt):
        api.run_case(c, out, checkpoint_every_s=0.0)
    monkeypatch.setattr(os, "replace", replace)
    assert (out / "UC1.nc.ckpt.nc").exists()
    resumed = api.run_case(c, out, resume=True, checkpoint_every_s=0.0)
    for k in full.data_vars:
        np.testing.assert_array_equal(full[k].values, resumed[k].values, err_msg=k)
    assert not list(out.glob("UC1.nc.*"))


@pytest.mark.slow
def test_stale_temporary_files_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f"UC1.nc.ckpt.nc.tmp-{dead.pid}"
    mine = tmp_path / f"UC1.nc.tmp-{os.getppid()}"  # a write of a live process
    for f in (stale, mine):
        f.write_bytes(b"half a file")
    api.run_case(_small("UC1"), tmp_path, checkpoint_every_s=None)
    assert not stale.exists() and mine.exists()


def test_truncated_checkpoint_gives_one_line(killed_ci, tmp_path, capsys):
    d = tmp_path / "D"
    shutil.copytree(killed_ci, d)
    for f in d.glob("UC3.nc.*.nc"):  # the checkpoint (and, in the old layout, its records file)
        f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    assert main(["run", "UC3", "--scale", "ci", "--out", str(d), "--axial-strain-max", "0.02",
                 "--resume", "--quiet"]) == 2
    line = _one_line(capsys)
    assert "UC3.nc.ckpt.nc" in line and "--restart" in line


def test_resume_of_an_up_to_date_result_says_it_is_done(tmp_path, ci_sample, capsys):
    d = tmp_path / "D"
    ci_sample("UC3", d)
    args = ["run", "UC3", "--scale", "ci", "--out", str(d), "--axial-strain-max", "0.005", "--quiet"]
    assert main(args) == 0
    stamp = (d / "UC3.nc").stat().st_mtime_ns
    capsys.readouterr()
    assert main(args + ["--resume"]) == 0
    out = capsys.readouterr().out
    assert "up to date" in out and "nothing to resume" in out
    assert (d / "UC3.nc").stat().st_mtime_ns == stamp


@pytest.mark.slow
def test_a_sample_of_another_preparation_is_kept_not_overwritten(tmp_path, monkeypatch):
    path = tmp_path / "UC1.sample.nc"
    api.prepare_case(_small("UC1", seed=3), path)
    seed3 = xr.load_dataset(path)
    with pytest.warns(api.PreparationWarning, match="seed 3.*kept as UC1-seed3-"):
        api.prepare_case(_small("UC1", seed=4), path)
    assert xr.load_dataset(path).attrs["seed"] == 4
    kept = [p for p in tmp_path.glob("UC1-seed3-*.sample.nc")]
    assert len(kept) == 1 and validate_file(kept[0]) == []

    def no_preparation(*a, **k):
        raise AssertionError("the kept sample should have been reused")
    monkeypatch.setattr(api, "prepare", no_preparation)
    with pytest.warns(api.PreparationWarning, match="kept as UC1-seed4-"):
        api.prepare_case(_small("UC1", seed=3), path)  # back to seed 3, without preparing
    back = xr.load_dataset(path)
    for k in ("fractional_position", "velocity", "pair_shear_force"):
        np.testing.assert_array_equal(back[k].values, seed3[k].values)


def test_resume_refuses_a_checkpoint_whose_sample_changed(killed_ci, tmp_path, capsys):
    """Same configuration, but the sample file beside the checkpoint now holds another, intact state (its
    integrity digest restamped, as a sample written by another run would carry): the checkpoint is refused
    because it started from another sample, not because the file is damaged."""
    d = tmp_path / "D"
    shutil.copytree(killed_ci, d)
    with netCDF4.Dataset(d / "UC3.sample.nc", "a") as nc:
        v = nc["velocity"]
        v[0, 0] = v[0, 0] + 1e-9
    restamped = xr.load_dataset(d / "UC3.sample.nc")
    with netCDF4.Dataset(d / "UC3.sample.nc", "a") as nc:
        nc.setncattr("content_digest", content_digest(restamped))
    assert validate_file(d / "UC3.sample.nc") == []
    assert main(["run", "UC3", "--scale", "ci", "--out", str(d), "--axial-strain-max", "0.02",
                 "--resume", "--quiet"]) == 2
    line = _one_line(capsys)
    assert "started from another sample" in line and "--restart" in line
