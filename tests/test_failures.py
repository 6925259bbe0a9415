"""Clear failures: one line instead of a traceback, checks before any computation,
meaningless runs refused or reported as such."""

import contextlib
import json
import subprocess
import sys
import time
import uuid
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

from liqdem import api, ncio, presets
from liqdem.cli import main
from liqdem.schema import validate_file


def _one_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


@contextlib.contextmanager
def _tmpfs(where: Path, size: str, read_only=False):
    """A small tmpfs mounted at ``where`` (root only; the test is skipped elsewhere)."""
    where.mkdir(parents=True, exist_ok=True)
    opts = f"size={size}" + (",ro" if read_only else "")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, f"liqdem-{uuid.uuid4().hex[:8]}", str(where)],
                       capture_output=True, text=True)
    if r.returncode:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


# ------------------------------------------------------------------ case 3: the output location


def test_out_naming_a_file_or_an_unwritable_place_is_one_line(tmp_path, capsys):
    f = tmp_path / "results.nc"
    f.write_text("mine")
    assert main(["run", "UC3", "--scale", "ci", "--out", str(f)]) == 2
    assert "is a file" in _one_line(capsys) and f.read_text() == "mine"
    assert main(["run", "UC3", "--scale", "ci", "--out", str(f / "sub")]) == 2
    assert "not a directory" in _one_line(capsys)
    assert main(["prepare", "UC3", "--scale", "ci", "--out", str(tmp_path)]) == 2
    assert "is a directory" in _one_line(capsys)
    with _tmpfs(tmp_path / "ro", "1m", read_only=True) as ro:
        t0 = time.monotonic()
        assert main(["run", "UC3", "--scale", "ci", "--out", str(ro / "D")]) == 2
        assert "cannot write" in _one_line(capsys) and time.monotonic() - t0 < 5  # before the preparation


def test_a_full_disk_is_reported_before_the_work_and_while_writing(tmp_path, capsys):
    with _tmpfs(tmp_path / "full", "600k") as full:
        (full / "filler").write_bytes(b"\0" * 500_000)
        assert main(["run", "UC3", "--scale", "ci", "--out", str(full / "D")]) == 2
        assert "full" in _one_line(capsys)
    with _tmpfs(tmp_path / "small", "2m") as small:
        old = small / "x.nc"
        ncio.write_atomic(xr.Dataset({"a": ("n", np.arange(10.0))}), old)
        before = old.read_bytes()
        big = xr.Dataset({"a": ("n", np.random.default_rng(1).random(600_000))})  # 4.8 MB, incompressible
        with pytest.raises(ncio.DiskFullError, match="no space left.*previous x.nc is intact"):
            ncio.write_atomic(big, old)
        assert old.read_bytes() == before and [p.name for p in small.iterdir()] == ["x.nc"]


def test_a_failing_periodic_checkpoint_warns_and_the_test_goes_on(tmp_path, monkeypatch):
    c = presets.case("UC1", scale="ci", seed=3, n_particles=300, axial_strain_max=0.01)
    to_netcdf = xr.Dataset.to_netcdf

    def failing(self, path=None, *a, **k):
        if ".ckpt.nc" in str(path):
            raise RuntimeError("NetCDF: HDF error")
        return to_netcdf(self, path, *a, **k)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", failing)
    with pytest.warns(UserWarning, match="checkpoint"):
        ds = api.run_case(c, tmp_path, checkpoint_every_s=0.0)
    assert validate_file(tmp_path / "UC1.nc") == [] and ds["axial_strain"].values[-1] >= 0.01


# ------------------------------------------------------------------ case 4: one line, not a traceback


def _flip_in_attribute(src: Path, dst: Path, text=b'"material"'):
    data = bytearray(src.read_bytes())
    i = data.find(text)
    assert i > 0
    data[i + 3] ^= 0x01
    dst.write_bytes(bytes(data))


def test_a_flipped_bit_in_an_attribute_is_one_line(tmp_path, ci_sample, capsys):
    d = tmp_path / "D"
    sample = ci_sample("UC3", d)
    _flip_in_attribute(sample, sample)
    for cmd in (["validate", str(sample)], ["info", str(sample)],
                ["run", "UC3", "--scale", "ci", "--out", str(d), "--quiet"]):
        assert main(cmd) in (1, 2)
        line = _one_line(capsys)
        assert str(sample) in line and "corrupt" in line, line


def test_info_on_a_half_written_file_or_one_missing_variables(tmp_path, capsys):
    half = tmp_path / "UC3.nc.tmp-4242"  # made by a writer that is killed before closing it
    code = (
        "import os, netCDF4, numpy as np\n"
        f"nc = netCDF4.Dataset({str(half)!r}, 'w', format='NETCDF4')\n"
        "nc.setncatts({'kind': 'history', 'test_id': 'UC3'})\n"
        "nc.createDimension('record', 50)\n"
        "for name in ('time', 'step', 'p', 'q'):\n"
        "    nc.createVariable(name, 'f8', ('record',))[:] = np.arange(50.0)\n"
        "    nc.sync()\n"
        "os._exit(0)\n")  # dies without closing the file
    subprocess.run([sys.executable, "-c", code], check=True)
    assert main(["info", str(half)]) in (1, 2)
    line = _one_line(capsys)
    assert "temporary file" in line and "4242" in line
    full = _history_file(tmp_path)
    missing = tmp_path / "missing.nc"
    xr.load_dataset(full).drop_vars(["q", "p"]).to_netcdf(missing)
    assert main(["info", str(missing)]) == 1
    assert "Variable 'p'" in _one_line(capsys)


def _history_file(tmp_path) -> Path:
    """A small valid history file (N = 300, a few records)."""
    c = presets.case("UC1", scale="ci", seed=3, n_particles=300, axial_strain_max=0.003)
    api.run_case(c, tmp_path / "h", checkpoint_every_s=None)
    return tmp_path / "h" / "UC1.nc"


def test_a_seed_beyond_int64_is_refused_up_front(tmp_path, capsys):
    t0 = time.monotonic()
    assert main(["run", "UC3", "--scale", "ci", "--seed", str(2**64), "--out", str(tmp_path / "D")]) == 2
    assert "--seed" in _one_line(capsys) and time.monotonic() - t0 < 5
    assert not (tmp_path / "D").exists()


def test_an_unreachable_scheduler_is_one_line_and_quick(tmp_path, capsys):
    spec = tmp_path / "c.yaml"
    spec.write_text("name: x\nout: out\ngrid:\n  seed: [1]\n  scale: [ci]\n")
    t0 = time.monotonic()
    assert main(["campaign", str(spec), "--scheduler", "tcp://127.0.0.1:1", "--quiet"]) == 2
    assert "cannot reach the dask scheduler at tcp://127.0.0.1:1" in _one_line(capsys)
    assert time.monotonic() - t0 < 5 and not (tmp_path / "out").exists()


# ------------------------------------------------------------------ case 5: meaningless runs


class _Reached(Exception):
    """The computation would start here."""


def _stop(*a, **k):
    raise _Reached


def test_pressures_and_frictions_outside_the_model_are_refused(tmp_path, capsys, monkeypatch):
    base = ["run", "UC1", "--scale", "ci", "--out", str(tmp_path / "D")]
    for opt, val, expect in (("--p0", "1e-3", "[1.0, 1000.0] kPa"), ("--p0", "1e5", "[1.0, 1000.0] kPa"),
                             ("--mu-prep", "5", "[0.0, 0.32]"), ("--threads", "0", "--threads"),
                             ("--q-amp", "nan", "--q-amp")):
        cmd = base + [opt, val] if opt != "--q-amp" else ["run", "UC1-cyclic", "--scale", "ci", "--out",
                                                          str(tmp_path / "D"), opt, val]
        assert main(cmd) == 2, (opt, val)
        assert expect in _one_line(capsys), (opt, val)
    assert not (tmp_path / "D").exists()
    # mu_prep = 0 is inside the range: accepted, with its meaning stated
    monkeypatch.setattr(api, "run_case", _stop)
    with pytest.raises(_Reached):
        main(base + ["--mu-prep", "0"])
    assert "frictionless" in capsys.readouterr().err


def test_the_liquefaction_threshold_is_relative_to_p0():
    assert presets.case("UC3", "ci").monotonic.p_liquefied == 1e3  # unchanged at 100 kPa
    assert presets.case("UC3", "ci", p0=20e3).monotonic.p_liquefied == pytest.approx(200.0)


def test_an_amplitude_the_sample_cannot_reach_is_reported_as_such(tmp_path, ci_sample, capsys):
    """1000 kPa (the largest amplitude allowed): about twice the ci UC1 sample's q at the 10 % axial
    strain limit in compression (170-540 kPa over seeds 1-5), so the test ends in the first loading.  (At 500 kPa the sample of one
    draw reaches +q_amp, then liquefies in extension before -q_amp: the r_u rule in cycle 1.)"""
    d = tmp_path / "D"
    ci_sample("UC1-cyclic", d)
    assert main(["run", "UC1-cyclic", "--scale", "ci", "--out", str(d), "--q-amp", "1000", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "1000 kPa was not reached" in out and "no liquefaction cycle" in out
    ds = xr.load_dataset(d / "UC1-cyclic.nc")
    assert ds.attrs["q_amplitude_reached"] == 0 and ds.attrs["initial_liquefaction_cycle"] == -1
    assert ds.attrs["end_reason"] == "amplitude_not_reached" and ds["q"].values.max() < 1000e3
    assert main(["info", str(d / "UC1-cyclic.nc")]) == 0
    info = capsys.readouterr().out
    assert "was not reached" in info and "liquefaction in cycle" not in info


def test_the_amplitude_warning_names_a_cycle_1_liquefaction_by_the_pore_pressure_rule():
    """When p' fell by the r_u rule in the cycle that did not reach the amplitude, the file keeps
    cycle 1 as the liquefaction cycle (api.amplitude_reached); the warning must say so, not 'no
    liquefaction cycle'."""
    from liqdem.info import caveats
    ds = xr.Dataset({"q": ("record", np.array([0.0, 500e3, -470e3])), "p": ("record", np.array([100e3, 430e3, 160.0])),
                     "cycle": ("record", np.array([1, 1, 1]))},
                    attrs={"q_amplitude_reached": 0, "q_amplitude": 500e3, "initial_liquefaction_cycle": 1})
    (w,) = caveats(ds)
    assert "500 kPa was not reached" in w and "p' fell to 0.16 kPa" in w and "cycle 1" in w
    assert "no liquefaction cycle" not in w
    ds.attrs["initial_liquefaction_cycle"] = -1
    assert "no liquefaction cycle" in caveats(ds)[0]


def test_a_sample_whose_preparation_did_not_converge_is_refused_unless_allowed(tmp_path, ci_sample, capsys):
    d = tmp_path / "D"
    sample = ci_sample("UC3", d)
    with netCDF4.Dataset(sample, "a") as nc:  # mark it as a preparation stopped at its step limit
        stages = json.loads(nc.getncattr("preparation_stages"))
        stages[-1]["converged"] = False
        nc.setncattr("preparation_stages", json.dumps(stages))
        nc.setncattr("preparation_converged", np.int64(0))
    from liqdem.schema import content_digest        # a genuine sample of such a preparation: its digest
    with netCDF4.Dataset(sample, "a") as nc:         # covers these attributes (schema 1.4.0)
        nc.setncattr("content_digest", content_digest(xr.load_dataset(sample)))
    assert main(["info", str(sample)]) == 0
    assert "did NOT converge" in capsys.readouterr().out
    args = ["run", "UC3", "--scale", "ci", "--out", str(d), "--axial-strain-max", "0.003", "--quiet"]
    assert main(args) == 2
    line = _one_line(capsys)
    assert "did not converge" in line and "compression_high" in line and "--allow-unconverged" in line
    assert not (d / "UC3.nc").exists()
    assert main(args + ["--allow-unconverged"]) == 0
    assert "did not converge" in capsys.readouterr().out
    assert xr.load_dataset(d / "UC3.nc").attrs["preparation_converged"] == 0


# ------------------------------------------------------------------ case 6


def test_run_all_validates_every_case_before_running_any(tmp_path, capsys):
    t0 = time.monotonic()
    assert main(["run", "all", "--scale", "ci", "--out", str(tmp_path / "D"), "--axial-strain-max", "0.1"]) == 2
    line = _one_line(capsys)
    assert line.startswith("liqdem: UC1-cyclic:") and "axial_strain_max" in line
    assert time.monotonic() - t0 < 5 and not (tmp_path / "D").exists()


def test_validate_knows_checkpoints_and_older_files(tmp_path, capsys):
    c = presets.case("UC1", scale="ci", seed=3, n_particles=300, axial_strain_max=0.01)
    calls = {"n": 0}

    def killer(frac, m):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        api.run_case(c, tmp_path, checkpoint_every_s=0.0, progress_test=killer)
    ck = tmp_path / "UC1.nc.ckpt.nc"
    assert main(["validate", str(ck)]) == 0 and "valid" in capsys.readouterr().out
    assert main(["info", str(ck)]) == 0 and "checkpoint of test UC1" in capsys.readouterr().out
    legacy = tmp_path / "old.nc.partial.nc"  # the records half of an older liqdem's checkpoint pair
    xr.Dataset({"step": ("record", np.arange(3))},
               attrs={"extra": "[]", "snap_records": "[0]", "state": "{}", "step": 3}).to_netcdf(legacy)
    assert main(["validate", str(legacy)]) == 1
    assert "two-file checkpoint" in _one_line(capsys)
