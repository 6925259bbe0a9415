"""Command-line interface: help, bad input gives one clear line and a non-zero exit."""

import subprocess
import sys

import pytest

import liqdem.api
from liqdem import cli
from liqdem.cli import main
from liqdem.params import ParameterError


def test_help_explains_every_option(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for opt in ("--scale", "--seed", "--out", "--p0", "--q-amp", "--max-cycles", "--axial-strain-max",
                "--mu-prep", "--resume", "--quiet", "--lever-arm", "--threads", "--boundary", "--wall-friction",
                "--mu-prep-source", "--initial-solid-fraction", "--dt-fraction", "--rolling-radius",
                "--rearrangement", "--rest-speed-ratio", "--n-particles", "--inertial-number",
                "--cyclic-inertial-number"):
        assert opt in out


def test_help_takes_defaults_and_choices_from_the_declarations(capsys, monkeypatch):
    import liqdem.paper
    from liqdem.params import LEVER_ARMS
    monkeypatch.setattr(liqdem.paper, "TABLE1", liqdem.paper.TABLE1.replace(p0=250e3, q_amplitude=45e3))
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "kPa (default: 250)" in out
    assert "(UC1-cyclic), in [0.1, 10000.0] kPa (default: 2 CSR p'0: 45 at the paper's p'0)" in out
    assert "(default: the paper's 0.09, whatever --p0)" in out          # 45 kPa / (2 x 250 kPa)
    assert "{" + ",".join(LEVER_ARMS) + "}" in out and "(default: contact_radius)" in out
    assert "(UC1-cyclic), an integer in [1, 100000] cycles (default: 30)" in out


def test_params_lists_every_declared_parameter(capsys):
    from liqdem.paramspec import specs
    from liqdem.params import Material
    from liqdem.protocols.undrained import CyclicConfig
    assert main(["params"]) == 0
    out = capsys.readouterr().out
    for cls in (Material, CyclicConfig):
        assert f"{cls.__name__}: " in out
        for name in specs(cls):
            assert f"\n  {name} = " in out
    assert main(["params", "Material"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("Material: ") and "CyclicConfig" not in out
    assert "  friction = 0.32  [1]  [0.0, inf)" in out


def test_python_dash_m_entry_point():
    r = subprocess.run([sys.executable, "-m", "liqdem", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "prepare" in r.stdout and "validate" in r.stdout


def test_unknown_test_is_refused(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "UC9", "--out", "x"])
    assert e.value.code == 2
    assert "invalid choice: 'UC9'" in capsys.readouterr().err


def test_negative_pressure_is_refused(capsys, tmp_path):
    assert main(["run", "UC1", "--p0", "-5", "--scale", "ci", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--p0" in err[0] and "[1.0, 1000.0] kPa" in err[0]
    assert not any(tmp_path.iterdir())


def test_bad_mu_prep_names_the_field(capsys, tmp_path):
    assert main(["prepare", "UC1", "--mu-prep", "-1", "--scale", "ci", "--out", str(tmp_path / "s.nc")]) == 2
    err = capsys.readouterr().err
    assert "--mu-prep" in err and "[0.0, 0.32]" in err


@pytest.mark.parametrize("value", ["-inf", "-1e5", "-nan", "-Infinity"])
def test_a_signed_value_that_argparse_takes_for_an_option_gets_the_range_message(capsys, tmp_path, value):
    """``--mu-prep -inf`` used to end in argparse's "expected one argument"; it reaches the range check."""
    assert main(["prepare", "UC1", "--mu-prep", value, "--scale", "ci", "--out", str(tmp_path / "s.nc")]) == 2
    err = capsys.readouterr().err
    assert "--mu-prep" in err and "[0.0, 0.32]" in err and "expected one argument" not in err
    assert not (tmp_path / "s.nc").exists()


def test_validate_explains_a_non_schema_file(capsys, tmp_path):
    import xarray as xr
    p = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", [1.0, 2.0])}).to_netcdf(p)
    assert main(["validate", str(p)]) == 1
    assert "kind" in capsys.readouterr().err


def test_truncated_and_text_files_give_one_line(capsys, tmp_path):
    t = tmp_path / "notes.nc"
    t.write_text("not a netcdf file\n")
    assert main(["info", str(t)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "notes.nc" in err[0]
    assert main(["validate", str(tmp_path / "missing.nc")]) == 1
    assert "missing.nc" in capsys.readouterr().err


def test_a_study_row_can_be_run_from_the_command_line(capsys, tmp_path):
    """--boundary, --lever-arm, --mu-prep-source and --initial-solid-fraction reach the case; a solid
    fraction outside its range is refused with one line naming the field, before any work."""
    import argparse

    from liqdem import cli
    ns = argparse.Namespace(mu_prep=None, p0=None, lever_arm="overlap", boundary="walls", wall_friction=None,
                            mu_prep_source="paper", initial_solid_fraction=0.45, scale="ci", seed=2)
    c = cli._case(ns, "UC2")
    assert (c.preparation.boundary, c.preparation.mu_prep, c.preparation.initial_solid_fraction) == ("walls", 0.18, 0.45)
    assert c.material.rolling.lever_arm == "overlap"
    assert main(["run", "UC1", "--scale", "ci", "--initial-solid-fraction", "0.9", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--initial-solid-fraction" in err[0] and "[0.2, 0.62]" in err[0]
    assert not any(tmp_path.iterdir())


def test_the_time_step_factor_reaches_the_case_and_is_refused_outside_its_range(capsys, tmp_path):
    """--dt-fraction sets Integration.dt_fraction (default: the declared one); a factor outside its knob's
    range (liqdem.knobs) is refused with one line naming the option and the range, before any work."""
    import argparse

    from liqdem import cli
    from liqdem.paramspec import default
    from liqdem.params import Integration
    ns = argparse.Namespace(mu_prep=None, p0=None, lever_arm=None, boundary="walls", wall_friction=None,
                            mu_prep_source="calibrated", initial_solid_fraction=None, scale="ci", seed=1,
                            dt_fraction=0.2)
    assert cli._case(ns, "UC3").integration.dt_fraction == 0.2
    ns.dt_fraction = None
    assert cli._case(ns, "UC3").integration.dt_fraction == default(Integration, "dt_fraction")
    assert main(["run", "UC3", "--scale", "ci", "--dt-fraction", "1.5", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dt-fraction" in err[0] and "[0.001, 0.5]" in err[0]
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("command, argv, says", [
    ("prepare", ["prepare", "UC1", "--scale", "ci", "--out", "{d}/UC1.sample.nc", "--quiet"], "rerun to prepare again"),
    ("run", ["run", "UC1", "--scale", "ci", "--out", "{d}", "--quiet"], "rerun with --resume"),
])
def test_ctrl_c_says_how_each_command_goes_on(command, argv, says, tmp_path, monkeypatch, capsys):
    """A Ctrl-C ends a command with status 130 and one line saying how that command continues: prepare has
    no checkpoint and no --resume, run has both."""
    def interrupted(*a, **k):
        raise KeyboardInterrupt
    monkeypatch.setattr(liqdem.api, "prepare_case" if command == "prepare" else "run_case", interrupted)
    assert cli.main([a.format(d=tmp_path) for a in argv]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == f"liqdem: {cli.INTERRUPTED[command]}" and says in err[-1]


def test_a_cyclic_test_at_another_p0_keeps_the_papers_csr_and_says_so(tmp_path, capsys):
    """`run UC1-cyclic --p0 200` used to keep q_amp = 60 kPa, halving the CSR silently: the amplitude now follows
    p'0 at the paper's CSR unless --q-amp or --csr says otherwise, and the run prints which one it uses."""
    from liqdem import presets
    assert presets.case("UC1-cyclic", "ci", 1, p0=200e3).cyclic.q_amplitude == 120e3
    assert presets.case("UC1-cyclic", "ci", 1).cyclic.q_amplitude == presets.TABLE1.q_amplitude
    assert presets.case("UC1-cyclic", "ci", 1, p0=200e3, csr=0.25).cyclic.q_amplitude == 100e3
    assert presets.case("UC1-cyclic", "ci", 1, p0=200e3, q_amp=60e3).cyclic.q_amplitude == 60e3
    with pytest.raises(ParameterError, match="give one of them"):
        presets.case("UC1-cyclic", "ci", 1, q_amp=60e3, csr=0.3)
    with pytest.raises(ParameterError, match="--csr"):
        from liqdem.knobs import check_user, get
        check_user(get("csr"), 6.0, "--csr")
    # the run names the amplitude and the CSR before it starts (a refused strain option stops it there)
    assert main(["run", "UC1-cyclic", "--scale", "ci", "--p0", "200", "--csr", "0.25", "--max-cycles", "1",
                 "--n-particles", "100", "--out", str(tmp_path), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "q_amp = 100 kPa, CSR = 0.25 at p'0 = 200 kPa (--csr)" in err
