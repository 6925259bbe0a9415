"""The protocols run end to end on small samples and write schema-valid files (issue: protocols)."""

import json

import numba
import numpy as np
import pytest
import xarray as xr

from liqdem import api, presets
from liqdem.schema import validate_file

N = 300  # particles: small enough for seconds per test


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    numba.set_num_threads(1)
    return tmp_path_factory.mktemp("protocols")


def _case(test, **kw):
    c = presets.case(test, scale="ci", seed=3, n_particles=N, **kw)
    if c.monotonic is not None:
        c = type(c)(**{**c.__dict__, "monotonic": c.monotonic.replace(axial_strain_max=0.03)})
    return c


def _history_equal(a: xr.Dataset, b: xr.Dataset):
    assert set(a.data_vars) == set(b.data_vars)
    for k in a.data_vars:
        np.testing.assert_array_equal(a[k].values, b[k].values, err_msg=k)


def test_preparation_reaches_stress_target_and_reports_void_ratio(workdir):
    c = _case("UC1")
    sim, attrs = api.prepare_case(c, workdir / "UC1.sample.nc")
    assert validate_file(workdir / "UC1.sample.nc") == []
    m = sim.measure()
    assert np.all(np.abs(np.diag(m.stress) - 100e3) <= 0.005 * 100e3 + 1e-9)
    assert m.unbalanced_force_ratio <= c.preparation.ufr_tol
    assert 0.5 < attrs["void_ratio"] < 1.0
    stages = json.loads(attrs["preparation_stages"])
    assert [s["name"] for s in stages] == ["expansion", "rearrangement", "compression_low", "compression_high"]
    assert all(s["converged"] for s in stages)


def test_same_seed_same_sample_bits(workdir):
    c = _case("UC1")
    api.prepare_case(c, workdir / "UC1.sample.nc")     # the module's sample (reused where a test made it)
    api.prepare_case(c, workdir / "again.sample.nc", reuse=False)
    a = xr.open_dataset(workdir / "UC1.sample.nc")
    b = xr.open_dataset(workdir / "again.sample.nc")
    for k in ("fractional_position", "velocity", "angular_velocity", "radius", "pair_shear_force", "cell"):
        np.testing.assert_array_equal(a[k].values, b[k].values)


@pytest.mark.parametrize("test", ["UC1", "UC1-cyclic"])
def test_protocol_writes_schema_valid_history(workdir, test):
    c = _case(test, **({"max_cycles": 2} if test == "UC1-cyclic" else {}))
    ds = api.run_case(c, workdir, checkpoint_every_s=None)
    path = workdir / f"{test}.nc"
    assert validate_file(path) == []
    assert ds.attrs["test_id"] == test and ds.attrs["n_particles"] == N
    assert ds.sizes["record"] > 5 and ds.sizes["snapshot"] >= 2
    # constant volume throughout, strains consistent
    assert np.max(np.abs(ds["volumetric_strain"].values)) < 1e-10
    np.testing.assert_allclose(ds["shear_strain"], ds["axial_strain"] - ds["radial_strain"], rtol=0, atol=1e-15)
    if test == "UC1":
        assert ds["axial_strain"].values[-1] >= 0.03
        assert ds["p"].values[0] == pytest.approx(100e3, rel=0.01)
    else:
        assert list(ds["cycle_number"].values) == [1, 2]
        assert np.max(ds["q"].values) >= 60e3 and np.min(ds["q"].values) <= -60e3
        assert np.all(ds["double_amplitude_strain"].values > 0)


@pytest.mark.slow
def test_resume_after_kill_equals_uninterrupted(workdir, tmp_path):
    c = _case("UC1")
    full = api.run_case(c, workdir / "full", checkpoint_every_s=None)
    calls = {"n": 0}

    def killer(frac, m):
        calls["n"] += 1
        if calls["n"] == 40:
            raise KeyboardInterrupt
    out = workdir / "killed"
    with pytest.raises(KeyboardInterrupt):
        api.run_case(c, out, checkpoint_every_s=0.0, progress_test=killer)
    assert (out / "UC1.nc.ckpt.nc").exists() and not (out / "UC1.nc").exists()
    resumed = api.run_case(c, out, resume=True, checkpoint_every_s=0.0)
    assert not (out / "UC1.nc.ckpt.nc").exists()
    _history_equal(full, resumed)


@pytest.mark.parametrize("test", ["UC3", "UC1-cyclic"])
def test_walled_specimen_runs_end_to_end_and_writes_valid_files(workdir, test):
    """boundary='walls': PFC-style preparation in six servo-controlled walls, then the undrained test at
    constant box volume; the files carry the boundary and the wall variables and are schema-valid."""
    c = _case(test, boundary="walls", mu_prep_source="paper")
    if c.cyclic is not None:
        c = type(c)(**{**c.__dict__, "cyclic": c.cyclic.replace(max_cycles=1)})
    out = workdir / f"walls-{test}"
    ds = api.run_case(c, out)
    assert validate_file(out / f"{test}.nc") == []
    assert validate_file(out / "UC3.sample.nc" if test == "UC3" else out / "UC1.sample.nc") == []
    assert ds.attrs["boundary"] == "walls"
    assert ds["volumetric_strain"].values.max() - ds["volumetric_strain"].values.min() < 1e-10
    # the wall stress (p) and the Love–Weber sum with wall contacts agree at the start (static)
    assert ds["p_love_weber"].values[0] == pytest.approx(ds["p"].values[0], rel=1e-2)
    # the interior is denser than the box as a whole (the loose wall zone)
    assert ds["void_ratio_interior"].values[0] < ds["void_ratio"].values[0]


def test_cyclic_rate_is_capped_by_the_inertial_number_until_initial_liquefaction(workdir):
    """Up to initial liquefaction the cyclic loading runs at I ≤ the cap (the floor min_rate is off);
    the floor switches on at the check where a criterion is first met."""
    c = _case("UC1-cyclic", q_amp=80e3, max_cycles=6)
    cfg = c.cyclic
    ds = api.run_case(c, workdir / "cyclic-floor", checkpoint_every_s=None)
    assert ds.attrs["initial_liquefaction_cycle"] > 0, "this loose, strongly loaded sample should liquefy"
    p0 = ds["p"].values[0]
    ea, p, cyc, inum = (ds[k].values for k in ("axial_strain", "p", "cycle", "inertial_number"))
    met = np.zeros(ea.size, bool)          # a criterion holds within the record's cycle, up to it
    for k in np.unique(cyc):
        idx = np.nonzero(cyc == k)[0]
        da = np.maximum.accumulate(ea[idx]) - np.minimum.accumulate(ea[idx])
        met[idx] = (np.minimum.accumulate(p[idx]) <= (1 - cfg.ru_liquefied) * p0) | (da >= cfg.da_liquefied)
    first = int(np.argmax(met))
    assert met[first] and first > 5
    before = inum[1:first]                  # record 0 is at rest
    # the control law uses the stress of the previous step, so the measured I may exceed the cap slightly
    assert before.max() <= 1.05 * cfg.inertial_number, before.max()
    # after it, the floor holds: the sample flows at ≥ min_rate where the cap alone would be slower
    after = slice(first + 1, None)
    rate_after = np.abs(np.gradient(ea, ds["time"].values))[after]
    assert np.any(inum[after] > 2 * cfg.inertial_number) or rate_after.max() >= 0.9 * cfg.min_rate


def test_square_wave_floor_and_liquefaction_check():
    """SquareWaveDeviator's floor is off unless asked for; CyclicState.liquefied_now is close_cycle's test."""
    from liqdem.control import SquareWaveDeviator
    from liqdem.protocols.undrained import CyclicConfig, CyclicState
    w = SquareWaveDeviator(60e3, 0.25, 50.0, 50.0, 1e5, 1e-3, 1.7e-4, 2650.0, 20.0)
    assert w.control(1).z.min_rate == 0.0 and w.control(-1, floor=True).z.min_rate == 20.0
    cfg = CyclicConfig()
    st = CyclicState(p0=1e5, p_min=6e3, ea_max=0.02, ea_min=-0.02)
    assert not st.liquefied_now(cfg)
    st.p_min = 4.9e3
    assert st.liquefied_now(cfg)
    st.close_cycle(cfg)
    assert st.initial_liquefaction_cycle == 1 and st.liquefaction_cycle_ru == 1 and st.liquefaction_cycle_da < 0
    st2 = CyclicState(p0=1e5, p_min=50e3, ea_max=0.03, ea_min=-0.021)
    assert st2.liquefied_now(cfg)
    st2.close_cycle(cfg)
    assert st2.liquefaction_cycle_da == 1
