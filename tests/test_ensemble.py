"""Compact ensemble files of the 'Beyond the paper' chapter, built from tiny campaigns."""

import json

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import ensemble
from liqdem.campaign import run_campaign
from liqdem.ncio import read_dataset
from liqdem.schema import validate_file

COMMON = "samples: samples\noverrides:\n  n_particles: 200\n  axial_strain_max: 0.004\n  max_cycles: 2\n"


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory):
    d = tmp_path_factory.mktemp("beyond")
    (d / "robustness.yaml").write_text("name: robustness\nout: rob\ngrid:\n  test: [UC1, UC2, UC3, UC1-cyclic]\n"
                                       "  seed: [1, 2]\n  scale: [ci]\n" + COMMON)
    (d / "csr.yaml").write_text("name: csr\nout: csr\ngrid:\n  test: [UC1-cyclic]\n  seed: [1, 2]\n  scale: [ci]\n"
                                "  q_amp_kpa: [40]\n" + COMMON)
    (d / "size_ci.yaml").write_text("name: size_ci\nout: size\ngrid:\n  test: [UC1, UC3]\n  seed: [1]\n  scale: [ci]\n"
                                    "  mu_prep: [0.15]\n" + COMMON)
    (d / "dt_convergence_size.yaml").write_text("name: dt_convergence_size\nout: dts\ngrid:\n  test: [UC1]\n"
                                                "  seed: [1]\n  scale: [ci]\n  dt_fraction: [0.25]\n" + COMMON)
    (d / "paper_size_default.yaml").write_text("name: paper_size_default\nout: psd\ngrid:\n"
                                               "  test: [UC1, UC2, UC3, UC1-cyclic]\n  seed: [1]\n  scale: [ci]\n" + COMMON)
    (d / "paper_size_default_rate.yaml").write_text("name: paper_size_default_rate\nout: psdr\ngrid:\n  test: [UC3]\n"
                                                    "  seed: [1]\n  scale: [ci]\n  monotonic_inertial_number: [0.0005]\n"
                                                    + COMMON)
    for name in ("robustness", "csr", "size_ci", "dt_convergence_size", "paper_size_default", "paper_size_default_rate"):
        r = run_campaign(d / f"{name}.yaml", workers=2, quiet=True)
        assert r["failed"] == 0, r["failures"]
    return d


@pytest.mark.slow
def test_robustness_file(campaigns, tmp_path):
    ds = ensemble.robustness(campaigns / "robustness.yaml")
    assert list(ds["seed"].values) == [1, 2] and list(ds["test"].values) == ["UC1", "UC2", "UC3"]
    assert ds["rob_q"].dims == ("test", "seed", "gamma") and ds["rob_q"].attrs["units"] == "Pa"
    # the curve on the grid is the recorded curve: first grid point = first record, NaN past the end
    h = read_dataset(campaigns / "rob" / "cases" / "test=UC2__seed=2__scale=ci" / "UC2.nc", "history")
    q = ds["rob_q"].sel(test="UC2", seed=2).values
    g = ds["gamma"].values
    assert np.isclose(q[0], np.interp(0.0, h["shear_strain"].values, h["q"].values))
    assert np.all(np.isnan(q[g > h["shear_strain"].values.max() + 1e-12]))
    k = np.searchsorted(g, 0.002)
    assert np.isclose(q[k], np.interp(g[k], h["shear_strain"].values, h["q"].values), rtol=1e-12)
    # every claim evaluated for both seeds; codes are the documented flags
    o = ds["claim_outcome"].values
    assert o.shape == (2, len(ensemble.CLAIM_IDS)) and set(np.unique(o)) <= {0, 1, 2}
    assert ds["cyc_q"].dims == ("seed", "record") and np.isfinite(ds["cyc_q"].values[:, 0]).all()
    rows = ensemble.claim_table(ds)
    assert all(int(r[1]) + int(r[2]) + int(r[3]) == 2 for r in rows)
    # the file records the configuration of its runs: here today's default (boundary, reading, μ_prep)
    from liqdem import presets
    assert json.loads(ds.attrs["config_boundary"]) == [presets.DEFAULT_BOUNDARY]
    assert ensemble.default_mismatch(ds) is None
    old = ds.copy()
    old.attrs = {k: v for k, v in ds.attrs.items() if not k.startswith("config_")}
    assert ensemble.default_mismatch(old) == [(ensemble.UNRECORDED, None, None, None)]
    # the samples' void ratios before shear, global and interior, as the runs' histories give them
    e = ensemble.sample_void_ratios(ds)
    assert list(e) == ["UC1", "UC2", "UC3"] and list(e["UC2"][0]) == [1, 2]
    assert e["UC2"][1][1] == float(h.attrs["void_ratio_before_shear"])
    assert e["UC2"][2][1] == float(h["void_ratio_interior"].values[0])
    assert np.isfinite(e["UC1"][2]).all() and np.isfinite(e["UC3"][2]).all()


def test_csr_and_size_files(campaigns, tmp_path):
    one = ensemble.build(campaigns, tmp_path / "no-paper-data", tmp_path / "one", only=("robustness",))
    assert list(one) == ["robustness"] and [p.name for p in (tmp_path / "one").iterdir()] == ["robustness.nc"]
    with pytest.raises(ValueError, match="sizes"):
        ensemble.build(campaigns, tmp_path / "no-paper-data", tmp_path / "one", only=("sizes",))
    paths = ensemble.build(campaigns, tmp_path / "no-paper-data", tmp_path / "out")
    csr = xr.load_dataset(paths["csr"])
    # 40 kPa from the csr campaign, 60 kPa (the preset) from the robustness campaign
    assert np.allclose(csr["q_amp"].values, [40e3, 60e3]) and list(csr["seed"].values) == [1, 2]
    assert np.allclose(csr["csr"].values, csr["q_amp"].values / (2 * csr["p0"].mean("seed").values))
    assert np.all(csr["cycles_run"].values >= 1)
    # both amplitudes of a seed started from the same sample (shared preparation)
    e = csr["void_ratio_before_shear"].values
    assert np.array_equal(e[0], e[1])
    size = xr.load_dataset(paths["size"])
    assert list(size["scale"].values) == ["ci"] and list(size["size_test"].values) == ["UC1", "UC2", "UC3"]
    assert size["size_q"].dims == ("size_test", "scale", "seed", "gamma")
    # every run has a response type and, in the default walled box, an interior void ratio (its value
    # means nothing in a box of 200 particles, see measure.INTERIOR_MARGIN_D50)
    from liqdem.claims.responses import RESPONSES
    ran = np.isfinite(size["void_ratio_before_shear"].values)
    assert ran.all() and set(np.unique(size["response"].values)) <= set(range(len(RESPONSES)))
    assert np.isfinite(size["void_ratio_interior_before_shear"].values).all()
    assert (size["test_wall_s"].values > 0).all()
    # UC1-cyclic of the robustness campaign beside them: 2 cycles asked for, both seeds ran
    assert size["cyclic_cycles_run"].dims == ("scale", "seed") and (size["cyclic_cycles_run"].values >= 1).all()
    assert (size["cyclic_test_wall_s"].values > 0).all()
    assert set(size["claim"].values) == {"UC1-no-liquefaction", "UC1-force-trends", "UC2-quasi-steady-state",
                                         "UC2-force-trends", "UC3-static-liquefaction", "UC3-force-trends"}
    assert ensemble.default_mismatch(size) is None     # (here the robustness runs replace size_ci's at ci)
    other = size.copy()
    other.attrs["config_mu_prep"] = json.dumps({"UC1": [0.15], "UC3": json.loads(size.attrs["config_mu_prep"])["UC3"]})
    (mu,) = ensemble.default_mismatch(other)
    assert mu[:3] == ("mu_prep", "UC1", [0.15]) and mu[3] == ensemble.default_config()[1]["UC1"]
    other.attrs["config_boundary"] = json.dumps(["periodic"])
    assert ("boundary", None, ["periodic"], ["walls"]) in ensemble.default_mismatch(other)
    dt_ci = xr.load_dataset(paths["dt_convergence_size"])    # the size check's summary at another step
    assert set(dt_ci.data_vars) == set(ensemble.DT_SIZE_VARS) and dt_ci["claim_outcome"].dims == ("scale", "seed", "claim")
    assert np.isfinite(dt_ci["void_ratio_before_shear"].sel(size_test="UC1")).all()   # the one test it ran
    assert (dt_ci["claim_outcome"].sel(claim="UC1-no-liquefaction").values >= 0).all()
    from liqdem.params import Integration
    assert json.loads(dt_ci.attrs["config_dt_fraction"]) == [0.25]
    assert json.loads(size.attrs["config_dt_fraction"]) == [Integration().dt_fraction]
    # UC3 at half the inertial number on the paper-size ensemble's own sample (the shared samples folder)
    from liqdem.studies import rate_check
    pairs = rate_check.monotonic_pairs(xr.load_dataset(paths["paper_size_default"]),
                                       xr.load_dataset(paths["paper_size_default_rate"]))
    assert [r["seed"] for r in pairs] == [1] and pairs[0]["same_sample"]
    assert rate_check.monotonic_shift(pairs)["n"] == 1
    for p in paths.values():
        assert p.stat().st_size < 2e6
        with xr.open_dataset(p) as d:
            assert all("units" in d[v].attrs for v in d.data_vars if d[v].dtype.kind == "f")


def test_stale_cases_are_ignored(campaigns, tmp_path):
    """A case file made with another configuration of the spec is not part of the ensemble."""
    import shutil
    d = tmp_path / "c"
    shutil.copytree(campaigns, d, symlinks=True)
    spec = d / "csr.yaml"
    assert len(ensemble.case_files(spec)) == 2
    spec.write_text(spec.read_text().replace("max_cycles: 2", "max_cycles: 3"))
    assert ensemble.case_files(spec) == {}


def test_the_command_refuses_an_unknown_file_name(capsys):
    with pytest.raises(SystemExit) as e:
        ensemble.main(["--only", "robustness,bogus"])
    assert e.value.code == 2 and "--only: bogus not one of robustness, csr, size" in capsys.readouterr().err


def test_sample_void_ratios_and_runs_of_a_file_combined_part_way():
    """A paper-size file combined part way: UC2 not run for seed 2, UC1 only as UC1-cyclic for seed 2 (the
    same sample); the samples' e and the seeds per test say so."""
    nan = np.nan
    e = np.array([[0.78, nan], [0.83, nan], [0.84, 0.85], [0.78, 0.79]])
    ds = xr.Dataset({"void_ratio_before_shear": (("test_all", "seed"), e),
                     "void_ratio_interior_before_shear": (("test_all", "seed"), e - 0.05)},
                    coords={"test_all": ["UC1", "UC2", "UC3", "UC1-cyclic"], "seed": [1, 2]})
    assert ensemble.seeds_per_test(ds) == {"UC1": [1], "UC2": [1], "UC3": [1, 2], "UC1-cyclic": [1, 2]}
    got = ensemble.sample_void_ratios(ds)
    assert list(got["UC1"][0]) == [1, 2] and np.array_equal(got["UC1"][1], [0.78, 0.79])
    assert np.allclose(got["UC1"][2], [0.73, 0.74])
    assert list(got["UC2"][0]) == [1] and list(got["UC3"][0]) == [1, 2]
