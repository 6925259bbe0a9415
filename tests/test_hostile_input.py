"""Specs and options a fault probe found mishandled: each is refused in one line
naming what is wrong, before anything is expanded or run, and a small walled run keeps its result."""

import os
import time

import numpy as np
import pytest
import xarray as xr

from liqdem.campaign import load_spec
from liqdem.cli import main
from liqdem.params import ParameterError
from liqdem.schema import validate_file


def _spec(tmp_path, text, name="s.yaml"):
    f = tmp_path / name
    f.write_text(text)
    return f


def _one_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


BOMB = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefg", "bcdefgh"))


@pytest.mark.parametrize("where", ["grid:\n  seed: *h\n", "grid:\n  test: *h\n", "grid:\n  seed: [1]\noverrides:\n"
                                   "  n_particles: *h\n"])
def test_a_yaml_alias_bomb_is_refused_before_it_expands(tmp_path, capsys, where):
    f = _spec(tmp_path, BOMB + "name: x\nout: o\n" + where)       # 9^8 = 43 million values if expanded
    t0 = time.monotonic()
    assert main(["campaign", str(f), "--quiet"]) == 2
    line = _one_line(capsys)
    assert "anchor &a is not allowed" in line and len(line) < 300
    assert time.monotonic() - t0 < 10


def test_an_alias_alone_is_refused_too(tmp_path):
    with pytest.raises(ParameterError, match=r"alias \*s is not allowed|anchor &s is not allowed"):
        load_spec(_spec(tmp_path, "name: x\nout: o\ngrid:\n  seed: &s [1, 2]\n  mu_prep: *s\n"))


def test_a_key_given_twice_is_refused_instead_of_the_last_one_winning(tmp_path):
    with pytest.raises(ParameterError, match="line 5: the key 'test' is given twice"):
        load_spec(_spec(tmp_path, "name: x\nout: o\ngrid:\n  test: [UC1]\n  test: [UC3]\n"))


def test_a_grid_beyond_the_limit_is_refused_with_its_count_before_expanding(tmp_path):
    seeds = ", ".join(str(i) for i in range(1, 1001))
    f = _spec(tmp_path, f"name: x\nout: o\ngrid:\n  test: [UC1-cyclic]\n  seed: [{seeds}]\n"
                        f"  q_amp_kpa: [{', '.join(str(i) for i in range(10, 1010))}]\n")
    t0 = time.monotonic()
    with pytest.raises(ParameterError, match=r"grid: makes 1000000 cases .* at most 10000"):
        load_spec(f)
    assert time.monotonic() - t0 < 5


def test_a_campaign_says_how_many_cases_it_makes(tmp_path, capsys):
    from liqdem.campaign import run_campaign
    f = _spec(tmp_path, "name: x\nout: o\ngrid:\n  test: [UC1]\n  seed: [1, 2]\n  scale: [ci]\n"
                        "overrides:\n  n_particles: 100\n  axial_strain_max: 0.001\n")
    run_campaign(f, workers=1, quiet=False, combine_only=True)
    assert "campaign x: 2 cases (1 test x 2 seed x 1 scale)" in capsys.readouterr().err


def test_a_quoted_number_is_called_quoted_not_an_exponent(tmp_path):
    with pytest.raises(ParameterError, match="'1' is text \\(quoted\\), not an integer: write it without quotes"):
        load_spec(_spec(tmp_path, 'name: x\nout: o\ngrid:\n  seed: ["1"]\n'))
    with pytest.raises(ParameterError, match="YAML reads an exponent"):
        load_spec(_spec(tmp_path, "name: x\nout: o\ngrid:\n  seed: [1]\noverrides:\n  p0_kpa: 1e2\n"))


def test_minus_zero_names_the_same_case_as_zero(tmp_path):
    a = load_spec(_spec(tmp_path, "name: x\nout: o\ngrid:\n  mu_prep: [-0.0]\n", "a.yaml"))
    b = load_spec(_spec(tmp_path, "name: x\nout: o\ngrid:\n  mu_prep: [0.0]\n", "b.yaml"))
    assert [a.key(p) for p in a.cases()] == [b.key(p) for p in b.cases()]


def test_an_out_with_a_nul_character_is_refused_in_one_line(tmp_path, capsys):
    f = _spec(tmp_path, 'name: x\nout: "a\\0b"\ngrid:\n  seed: [1]\n')
    assert main(["campaign", str(f), "--quiet"]) == 2
    assert "contains a NUL character" in _one_line(capsys)


@pytest.mark.parametrize("cmd", [["run", "UC1", "--scale", "ci", "--n-particles", "100", "--quiet", "--out"],
                                 ["prepare", "UC1", "--scale", "ci", "--n-particles", "100", "--quiet", "--out"]])
def test_a_dangling_symlink_as_out_is_refused_before_anything_runs(tmp_path, capsys, cmd):
    link = tmp_path / "gone"
    os.symlink(tmp_path / "nowhere", link)
    target = link if cmd[0] == "run" else link / "UC1.sample.nc"
    assert main(cmd + [str(target)]) == 2
    line = _one_line(capsys)
    assert "is a symbolic link to" in line and "does not exist" in line


def test_export_to_a_dangling_symlink_is_refused(tmp_path, capsys):
    link = tmp_path / "gone"
    os.symlink(tmp_path / "nowhere", link)
    sample = tmp_path / "x.nc"
    sample.write_bytes(b"")
    assert main(["export", str(sample), "--format", "vtk", "--out", str(link)]) == 2
    assert "is a symbolic link to" in _one_line(capsys)


def test_a_walled_run_too_small_for_an_interior_keeps_its_result(tmp_path):
    """100 particles: the interior region (2 d50 inside every wall) is empty; the run used to compute to the
    end and then fail to write.  Its history is written, valid, the interior stored as missing (NaN)."""
    assert main(["run", "UC1", "--scale", "ci", "--n-particles", "100", "--axial-strain-max", "0.003",
                 "--out", str(tmp_path), "--quiet"]) == 0
    f = tmp_path / "UC1.nc"
    assert validate_file(f) == []
    ds = xr.load_dataset(f)
    assert np.all(np.isnan(ds["void_ratio_interior"].values)) and np.all(np.isfinite(ds["p"].values))
