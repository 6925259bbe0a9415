"""The noise-aware criteria of liqdem.claims on synthetic series (no simulation needed)."""

import numpy as np
import pytest

from liqdem import claims

pytestmark = pytest.mark.claims


def test_trend_detects_rise_and_fall_above_noise():
    rng = np.random.default_rng(0)
    x = np.linspace(0, 1, 60)
    assert claims.trend(x, x + 0.01 * rng.standard_normal(60)).direction == 1
    assert claims.trend(x, -x + 0.01 * rng.standard_normal(60)).direction == -1


def test_trend_calls_noise_flat():
    rng = np.random.default_rng(1)
    x = np.linspace(0, 1, 60)
    y = 0.001 * x + rng.standard_normal(60)
    assert claims.trend(x, y).direction == 0


def test_trend_short_window_is_undecided_without_sigma():
    assert claims.trend([0, 1, 2], [3, 2, 1]).direction is None
    assert claims.trend([0, 1, 2], [3, 2, 1], sigma=0.1).direction == -1
    assert claims.trend([0, 1, 2], [3, 2.9, 2.95], sigma=0.1).direction == 0


def test_noise_ignores_a_linear_trend():
    x = np.linspace(0, 10, 100)
    assert claims.noise(3 * x + 1) == pytest.approx(0, abs=1e-12)


def test_outcome_labels():
    assert claims._outcome([True, True]) == "reproduced"
    assert claims._outcome([True, False]) == "partly"
    assert claims._outcome([False, None]) == "not reproduced"
    with pytest.raises(ValueError):
        claims.ClaimResult("x", "s", "r", "maybe")
