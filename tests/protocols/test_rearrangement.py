"""The friction-free rearrangement to rest (the paper's 'when the sample reached equilibrium') and the
prepare-only campaigns that map a preparation knob to the void ratios."""

import numpy as np
import pytest
import xarray as xr

from liqdem import presets
from liqdem.protocols.preparation import compression_rate, prepare, rest_speed, rms_speed


def _case(**kw):
    return presets.case("UC3", "ci", 4, n_particles=150, mu_prep_source="paper", **kw)


def test_the_rearrangement_runs_until_the_grains_are_at_rest_and_says_so():
    c = _case(rearrangement="rest", rest_speed_ratio=1.0)
    out = prepare(c.preparation, c.material, c.integration, c.seed)
    st = {s.name: s for s in out.stages}
    assert st["rearrangement"].converged and out.converged
    # the rest speed is the compression's top boundary speed, and the criterion held when it stopped
    sim = out.sim
    assert rest_speed(c.preparation, sim) > 0
    v_wall = compression_rate(c.preparation, c.preparation.p_low, sim) * float(np.mean(sim.box_lengths)) / 2
    assert rest_speed(c.preparation, sim) == pytest.approx(v_wall)
    # a stricter threshold takes longer
    strict = _case(rearrangement="rest", rest_speed_ratio=0.25)
    out2 = prepare(strict.preparation, strict.material, strict.integration, strict.seed)
    assert {s.name: s for s in out2.stages}["rearrangement"].steps > st["rearrangement"].steps


def test_a_rest_that_is_not_reached_flags_the_sample():
    c = _case(rearrangement="rest", rest_speed_ratio=0.01)
    prep = c.preparation.replace(rearrange_max_steps=200)
    out = prepare(prep, c.material, c.integration, c.seed)
    assert not {s.name: s for s in out.stages}["rearrangement"].converged and not out.converged


def test_the_fixed_step_rearrangement_is_the_default_and_ignores_speed():
    c = _case()
    assert c.preparation.rearrangement == "steps"
    with pytest.raises(Exception, match="rest_speed_ratio applies to rearrangement='rest' only"):
        _case(rest_speed_ratio=2.0)


@pytest.mark.slow
def test_a_prepare_only_campaign_records_the_void_ratios_and_resumes(tmp_path):
    from liqdem.campaign import run_campaign
    from liqdem.schema import validate_file
    spec = tmp_path / "p.yaml"
    spec.write_text("name: p\nout: out\ngrid:\n  test: [UC1, UC3]\n  seed: [1]\n  scale: [ci]\n"
                    "  initial_solid_fraction: [0.4]\noverrides:\n  n_particles: 400\n  mu_prep_source: paper\n"
                    "  rearrangement: rest\n  prepare_only: true\n")
    r = run_campaign(spec, workers=1, quiet=True)
    assert (r["run"], r["failed"]) == (2, 0)
    ds = xr.load_dataset(r["dataset"])
    assert validate_file(r["dataset"]) == [] and np.all(ds["status"].values == 0)
    for v in ("void_ratio_before_shear", "void_ratio_interior_2d50", "rearrangement_steps", "preparation_converged"):
        assert np.all(np.isfinite(ds[v].values)), v
    assert ds["void_ratio_shell"].dims[-1] == "shell" and np.isfinite(ds["void_ratio_shell"].values[..., 0]).all()
    assert np.all(np.isnan(ds["q_peak"].values))                  # nothing was sheared
    assert not (tmp_path / "out" / "cases").exists() or not any((tmp_path / "out" / "cases").iterdir())
    assert run_campaign(spec, workers=1, quiet=True)["skipped"] == 2
