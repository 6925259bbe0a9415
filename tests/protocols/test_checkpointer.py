"""When checkpoints are written: every ``every_s`` seconds, further apart when the writes are slow."""

import pytest

from liqdem.protocols import undrained
from liqdem.protocols.undrained import MAX_CHECKPOINT_GAP_S, MAX_CHECKPOINT_SHARE, Checkpointer


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def _run(every_s, write_s, wall_s, step_s=1.0):
    """Drive a Checkpointer with a fake clock: a decision every ``step_s``, each write ``write_s`` long.
    Returns the times at which writes began and the time spent writing."""
    clock = Clock()
    ck = Checkpointer("out.nc", every_s, seed=1, clock=clock)
    starts, writing = [], 0.0
    while clock.t < wall_s:
        clock.t += step_s
        if ck.due():
            started = clock.t
            starts.append(started)
            clock.t += write_s
            writing += write_s
            ck.wrote(started)
    return starts, writing, clock.t


def test_fast_writes_keep_the_asked_interval():
    starts, _, _ = _run(every_s=120.0, write_s=0.5, wall_s=1200.0)
    gaps = [b - a for a, b in zip(starts, starts[1:])]
    assert len(starts) == 9 and all(120.0 <= g <= 122.0 for g in gaps), gaps


def test_slow_writes_are_spaced_to_the_largest_share():
    # a 30 s write every 120 s would be 20 % of the run; the gap grows to 30 * 0.95 / 0.05 = 570 s
    starts, writing, wall = _run(every_s=120.0, write_s=30.0, wall_s=6000.0)
    gaps = [b - a for a, b in zip(starts, starts[1:])]
    assert all(g >= 30.0 / MAX_CHECKPOINT_SHARE - 2.0 for g in gaps), gaps
    assert writing / wall <= MAX_CHECKPOINT_SHARE + 30.0 / wall      # at most one write beyond the share
    assert writing / wall > MAX_CHECKPOINT_SHARE / 2                  # and not far fewer than it allows


def test_one_very_slow_write_stretches_the_gap_no_further_than_the_ceiling():
    # a 100 s write would ask for 1 900 s after it; the gap stops at the ceiling (start to start: write + gap)
    starts, _, _ = _run(every_s=120.0, write_s=100.0, wall_s=4000.0)
    gaps = [b - a for a, b in zip(starts, starts[1:])]
    assert gaps and all(MAX_CHECKPOINT_GAP_S + 100.0 <= g <= MAX_CHECKPOINT_GAP_S + 102.0 for g in gaps), gaps
    starts, _, _ = _run(every_s=2 * MAX_CHECKPOINT_GAP_S, write_s=100.0, wall_s=8000.0)
    assert all(b - a >= 2 * MAX_CHECKPOINT_GAP_S for a, b in zip(starts, starts[1:]))   # a longer asked gap stays


def test_zero_interval_writes_at_every_decision_however_slow():
    starts, _, _ = _run(every_s=0.0, write_s=30.0, wall_s=300.0)
    assert [b - a for a, b in zip(starts, starts[1:])] == [31.0] * (len(starts) - 1) and len(starts) > 5


def test_none_never_writes_and_force_always_does(monkeypatch):
    calls = []
    monkeypatch.setattr(undrained, "save_partial", lambda *a: calls.append(a))

    class State:
        def to_dict(self):
            return {}

    never = Checkpointer("out.nc", None, seed=1)
    never.maybe(None, None, State(), force=True)
    assert calls == [] and not never.due(force=True)
    clock = Clock()
    ck = Checkpointer("out.nc", 1e9, seed=1, clock=clock)
    ck.maybe(None, None, State())
    assert calls == []
    ck.maybe(None, None, State(), force=True)
    assert len(calls) == 1


def test_the_help_states_the_share():
    from liqdem.cli_parser import build_parser
    run = build_parser()._subparsers._group_actions[0].choices["run"].format_help()
    text = " ".join(run.split())
    assert f"{MAX_CHECKPOINT_SHARE * 100:g} % of the run" in text and f"up to {MAX_CHECKPOINT_GAP_S / 60:g} min" in text
