"""A campaign resumed on a machine without its case folders, from its committed combined file (--carry-from)."""

import json
import shutil

import numpy as np
import pytest
import xarray as xr

from liqdem.campaign import run_campaign
from liqdem.cli import main
from liqdem.params import ParameterError
from liqdem.schema import validate_file

SPEC = ("name: a\nout: out\ngrid:\n  test: [UC1]\n  seed: [1, 2]\n  scale: [ci]\n"
        "overrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n")


def _same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind == "f":
        return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))
    return a.shape == b.shape and bool(np.all(a == b))


def test_carried_cases_are_not_rerun_and_keep_their_bits(tmp_path, capsys):
    """A fresh clone has the committed combined file but no case folders: with --carry-from its finished
    cases count as done, only the new grid points run, and the carried cells are the committed ones bit
    for bit; the new file says what it carried."""
    spec = tmp_path / "c.yaml"
    spec.write_text(SPEC)
    first = run_campaign(spec, workers=1, quiet=True)
    assert first["run"] == 2
    committed = tmp_path / "committed.nc"
    shutil.copy(first["dataset"], committed)
    shutil.rmtree(tmp_path / "out")                      # the new machine: no case folders, no samples
    spec.write_text(SPEC.replace("seed: [1, 2]", "seed: [1, 2, 3]"))
    assert main(["campaign", str(spec), "--quiet", "--workers", "1", "--carry-from", str(committed)]) == 0
    assert "3 cases, 1 run, 2 skipped (done before; 2 of them carried from" in capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "out" / "cases").iterdir()) == ["test=UC1__seed=3__scale=ci"]
    new = xr.load_dataset(tmp_path / "out" / "a.nc")
    old = xr.load_dataset(committed)
    assert validate_file(tmp_path / "out" / "a.nc") == []
    assert list(new["status"].values.ravel()) == [0, 0, 0]
    for v in old.data_vars:
        assert _same(new[v].sel(seed=[1, 2]).values, old[v].values), v
    assert np.isfinite(new["q_peak"].sel(seed=3).values).all()
    carried = json.loads(new.attrs["carried_from"])
    assert carried["file"] == "committed.nc" and carried["git_commit"] == old.attrs["git_commit"]
    assert carried["keys"] == ["test=UC1__seed=1__scale=ci", "test=UC1__seed=2__scale=ci"]
    assert set(old.attrs["source_commits"].split(", ")) <= set(new.attrs["source_commits"].split(", "))
    # combining again (seed 3 from its folder now, 1 and 2 carried) gives the same file
    again = run_campaign(spec, workers=1, quiet=True, combine_only=True, carry_from=committed)
    assert (again["run"], again["carried"]) == (0, 2)
    twice = xr.load_dataset(again["dataset"])
    for v in new.data_vars:
        assert _same(twice[v].values, new[v].values), v
    # carried from a file that carried: the record keeps the earlier one inside
    shutil.copy(again["dataset"], tmp_path / "second.nc")
    shutil.rmtree(tmp_path / "out")
    third = run_campaign(spec, workers=1, quiet=True, combine_only=True, carry_from=tmp_path / "second.nc")
    assert (third["run"], third["carried"]) == (0, 3)
    rec = json.loads(xr.load_dataset(third["dataset"]).attrs["carried_from"])
    assert rec["file"] == "second.nc" and len(rec["keys"]) == 3
    assert rec["its_carried_from"]["file"] == "committed.nc" and len(rec["its_carried_from"]["keys"]) == 2


def test_a_carry_file_of_another_campaign_is_refused(tmp_path):
    """The carried cells must be this campaign's: another name or other overrides is refused, naming
    --carry-from, before anything runs."""
    spec = tmp_path / "c.yaml"
    spec.write_text(SPEC.replace("seed: [1, 2]", "seed: [1]"))
    done = run_campaign(spec, workers=1, quiet=True)["dataset"]
    for text, why in ((SPEC.replace("name: a", "name: b"), "combined from campaign 'a', not 'b'"),
                      (SPEC.replace("0.004", "0.003"), "overrides .* differ"),
                      (SPEC.replace("  scale: [ci]\n", ""), "grid names .* differ")):
        other = tmp_path / "d.yaml"
        other.write_text(text.replace("out: out", "out: out2"))
        with pytest.raises(ParameterError, match=f"--carry-from .*{why}"):
            run_campaign(other, workers=1, quiet=True, carry_from=done)
        assert not (tmp_path / "out2" / "cases").exists() or not list((tmp_path / "out2" / "cases").iterdir())
    with pytest.raises(ParameterError, match="--carry-from .*no such file"):
        run_campaign(spec, workers=1, quiet=True, carry_from=tmp_path / "nope.nc")
    assert main(["campaign", str(spec), "--quiet", "--carry-from", str(spec)]) == 2


def test_a_cell_of_another_configuration_is_not_carried(tmp_path):
    """Each done cell stores the digest of its case's configuration; a cell whose digest is not today's (a
    default changed between the sessions) is not carried but runs anew, with a warning naming it; a file
    combined before the digests existed is carried, its keys recorded as unchecked."""
    from liqdem.campaign.combine import CombineWarning, case_digest, config_digest
    from liqdem.campaign.spec import load_spec
    spec = tmp_path / "c.yaml"
    spec.write_text(SPEC)
    first = run_campaign(spec, workers=1, quiet=True)
    ds = xr.load_dataset(first["dataset"])
    s = load_spec(spec)
    for pt in s.cases():
        h = xr.load_dataset(tmp_path / "out" / "cases" / s.key(pt) / "UC1.nc")
        stored = str(ds["config_digest"].sel(test="UC1", seed=pt["seed"], scale="ci").values)
        assert stored == config_digest(h.attrs["config"]) == case_digest(s, pt) and len(stored) == 16
    stale = ds.copy()
    cells = stale["config_digest"].values.copy()
    cells[0, 1, 0] = "0" * 16                      # seed 2 made with another configuration
    stale["config_digest"] = (stale["config_digest"].dims, cells, stale["config_digest"].attrs)
    stale.to_netcdf(tmp_path / "stale.nc")
    old = ds.drop_vars("config_digest")           # a file of schema 1.5.0
    old.to_netcdf(tmp_path / "old.nc")
    shutil.rmtree(tmp_path / "out")
    with pytest.warns(CombineWarning, match=r"1 finished case\(s\) there hold another configuration.*seed=2"):
        r = run_campaign(spec, workers=1, quiet=True, combine_only=True, carry_from=tmp_path / "stale.nc")
    new = xr.load_dataset(r["dataset"])
    assert r["carried"] == 1 and list(new["status"].values.ravel()) == [0, 2]
    assert json.loads(new.attrs["carried_from"])["unchecked_keys"] == []
    r = run_campaign(spec, workers=1, quiet=True, combine_only=True, carry_from=tmp_path / "old.nc")
    new = xr.load_dataset(r["dataset"])
    assert r["carried"] == 2 and list(new["status"].values.ravel()) == [0, 0]
    rec = json.loads(new.attrs["carried_from"])
    assert rec["unchecked_keys"] == rec["keys"] and len(rec["keys"]) == 2
    assert list(new["config_digest"].values.ravel()) == ["", ""]   # not known, so not certified
    assert validate_file(r["dataset"]) == []
