"""The preparation's stages in physical time (``stage_timing="time"``, the default): a smaller step runs
each stage for the same simulated time, and at the reference step the timed protocol is the step-counted
one, bit for bit (so no committed sample at the default step changes)."""

import numpy as np
import pytest

from liqdem import presets
from liqdem.params import ParameterError
from liqdem.protocols.preparation import REFERENCE_DT_FRACTION, prepare, stage_steps


def _case(**kw):
    c = presets.case("UC3", "ci", 2, n_particles=150, mu_prep_source="paper", **kw)
    # a short protocol: the point is how its counts are read, not the sample
    return c, c.preparation.replace(expansion_stages=20, expansion_steps=50, rearrange_steps=300, check_every=100)


def test_the_counts_are_those_of_the_reference_step_scaled_to_the_same_time():
    c, prep = _case()
    assert prep.stage_timing == "time"
    at = (lambda f: stage_steps(prep, c.integration.replace(dt_fraction=f), 200))
    assert at(REFERENCE_DT_FRACTION) == 200 and at(0.1) == 400 and at(0.05) == 800 and at(0.4) == 100
    assert stage_steps(prep.replace(stage_timing="steps"), c.integration.replace(dt_fraction=0.05), 200) == 200
    assert stage_steps(prep, c.integration.replace(dt=1e-7), 200) == 200      # a fixed step: literal counts


def test_at_the_reference_step_the_timed_preparation_is_the_step_counted_one_bit_for_bit():
    c, prep = _case()
    timed = prepare(prep, c.material, c.integration, c.seed).sim
    counted = prepare(prep.replace(stage_timing="steps"), c.material, c.integration, c.seed).sim
    assert timed.step == counted.step
    for name in ("s", "v", "w", "radius"):
        assert np.array_equal(getattr(timed, name), getattr(counted, name)), name


def test_half_the_step_runs_the_expansion_and_rearrangement_for_the_same_simulated_time():
    c, prep = _case()
    prep = prep.replace(max_stage_steps=1)          # stop the compressions at once: expansion + rearrangement
    times = {}
    for timing in ("time", "steps"):
        for f in (0.2, 0.1):
            out = prepare(prep.replace(stage_timing=timing), c.material, c.integration.replace(dt_fraction=f), c.seed)
            st = {s.name: s.steps for s in out.stages}
            times[timing, f] = (out.sim.time, st["expansion"] + st["rearrangement"])
    # timed: twice the steps, the same simulated time (to the variation of the automatic step)
    assert times["time", 0.1][1] == 2 * times["time", 0.2][1]
    assert times["time", 0.1][0] == pytest.approx(times["time", 0.2][0], rel=0.05)
    # step-counted: the same steps, half the time -- the protocol that was not converged in the step
    assert times["steps", 0.1][1] == times["steps", 0.2][1]
    # (the one check interval each compression runs here is literal too, hence the wider tolerance)
    assert times["steps", 0.1][0] == pytest.approx(0.5 * times["steps", 0.2][0], rel=0.1)


def test_an_unknown_timing_is_refused_with_the_allowed_values():
    with pytest.raises(ParameterError, match="stage_timing.*time.*steps"):
        presets.case("UC3", "ci", 1, stage_timing="seconds")
