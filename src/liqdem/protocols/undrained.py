"""Undrained (constant-volume) triaxial tests: monotonic compression and stress-controlled cyclic loading.

Both keep the cell volume constant with equal lateral strains (isochoric x, y) and drive
the axial axis z:

* monotonic – a compressive strain rate with a constant inertial number
  I = ε̇·d50·√(ρ/p') (so it slows down as p' falls, clamped to [min_rate, max_rate]),
  up to ``axial_strain_max`` or until p' < ``p_liquefied``;
* cyclic – a deviator servo whose target switches between +q_amp and −q_amp each time
  the current one is reached (square-wave control with an ``overshoot`` so the switch
  happens at a finite rate), the rate capped by the inertial number I·√(p'/ρ)/d50 (d50 the
  mass median) up to initial liquefaction, and not below ``min_rate`` after it.  Cycle 1 starts with
  the first compression; a cycle is a compression and an extension half.  Initial
  liquefaction is the first cycle in which r_u ≥ ``ru_liquefied`` or DA ≥ ``da_liquefied``.

Decisions (records, snapshots, control switches, checkpoints) are taken at absolute step
multiples of ``check_every`` or at a stop condition met inside the stepper, so a resumed
run equals an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from ..control import AxisControl, CellControl, SquareWaveDeviator, WallControl
from ..ncio import raise_if_interrupted
from ..paper import TABLE1
from ..paramspec import Declared, param
from ..params import check_range
from .history import Recorder, load_partial, remove_partial, save_partial


@dataclass(frozen=True)
class MonotonicConfig(Declared):
    """Strain-controlled undrained compression (SI units)."""

    axial_strain_max: float = param(0.20, "1", gt=0.0, le=0.6,
                                    doc="Stop at this compressive (logarithmic) axial strain; γ = 1.5·ε_a at "
                                        "constant volume.")
    inertial_number: float = param(1e-3, "1", gt=0.0, le=0.1, doc="Target inertial number of the axial strain rate.")
    min_rate: float = param(1.0, "s-1", gt=0.0, doc="Lowest axial strain rate, reached when p' is small.")
    max_rate: float = param(50.0, "s-1", gt=0.0, doc="Highest axial strain rate, ≥ min_rate.")
    p_liquefied: float = param(1e3, "Pa", ge=0.0, doc="The test stops as liquefied when p' falls below this.")
    record_strain: float = param(1e-3, "1", gt=0.0,
                                 doc="Record when the axial strain has advanced this much since the last record.")
    snapshot_shear_strains: tuple = param((0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3), "1", ge=0.0, sequence=True,
                                          doc="Shear strains γ at which every contact force is stored.")
    check_every: int = param(100, "steps", ge=1, integer=True, doc="Steps between decisions.")

    def __post_init__(self):
        super().__post_init__()
        check_range("MonotonicConfig", "max_rate", self.max_rate, self.min_rate)


@dataclass(frozen=True)
class CyclicConfig(Declared):
    """Stress-controlled undrained cyclic loading (SI units)."""

    q_amplitude: float = param(TABLE1.q_amplitude, "Pa", gt=0.0,
                               doc="Deviator amplitude: q between +q_amplitude and −q_amplitude "
                                   "(CSR = q_amp/(2p'0)).")
    overshoot: float = param(0.25, "1", gt=0.0, le=2.0,
                             doc="The servo aims at (1 + overshoot)·q_amp and switches when q_amp is reached.")
    gain: float = param(50.0, "s-1", gt=0.0, doc="Deviator servo gain, normalised by p'0.")
    inertial_number: float = param(1e-3, "1", ge=0.0, le=0.1, doc="Cap on the axial strain rate through I.")
    min_rate: float = param(20.0, "s-1", ge=0.0,
                            doc="Rate floor after initial liquefaction only: once a criterion is met (p' → 0) the "
                                "sample flows at no less than this rate until it regains strength, which keeps the "
                                "post-liquefaction cycles affordable (the inertial number is then large by "
                                "definition). Up to initial liquefaction the cap I·√(p'/ρ)/d50 alone holds.")
    max_rate: float = param(50.0, "s-1", gt=0.0, doc="Highest axial strain rate.")
    max_cycles: int = param(30, "cycles", ge=1, integer=True, doc="Stop after this many cycles.")
    extra_cycles: int = param(2, "cycles", ge=0, integer=True, doc="Cycles run after the one of initial liquefaction.")
    ru_liquefied: float = param(0.95, "1", gt=0.0, le=1.0,
                                doc="Initial liquefaction when r_u = Δu/p'0 reaches this ...")
    da_liquefied: float = param(0.05, "1", gt=0.0,
                                doc="... or the double-amplitude axial strain of a cycle reaches this.")
    axial_strain_limit: float = param(0.10, "1", gt=0.0, doc="Stop when |ε_a| exceeds this.")
    record_strain: float = param(2e-4, "1", ge=0.0,
                                 doc="Record at a check when ε_a moved this much, or q or p' moved record_stress ...")
    record_stress: float = param(2e3, "Pa", ge=0.0, doc="... this much since the last record; reversals are "
                                                         "always recorded.")
    check_every: int = param(100, "steps", ge=1, integer=True, doc="Steps between decisions (and records).")
    snapshot_every_reversal: bool = param(True, kind=bool,
                                          doc="Store every contact force at each load reversal (q = ±q_amp).")

    @property
    def criterion(self) -> str:
        return (f"first cycle with r_u >= {self.ru_liquefied:g} (p' <= {1 - self.ru_liquefied:g} p'0) "
                f"or double-amplitude axial strain DA >= {self.da_liquefied:g}")


@dataclass
class MonotonicState:
    """Where a monotonic test stands (saved with its checkpoints)."""

    p0: float
    """p' at the start of the test (Pa)."""
    last_ea: float = 0.0
    """Axial strain of the last record (1)."""
    next_snap: int = 0
    """Index of the next shear strain in ``MonotonicConfig.snapshot_shear_strains``."""
    end: str = ""
    """Why the test ended: "axial_strain_max" or "liquefied"; "" while running."""

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass
class CyclicState:
    """Where a cyclic test stands (saved with its checkpoints), with its per-cycle table."""

    p0: float
    """p' at the start of the test (Pa)."""
    sign: int = 1
    """+1 in the compression half of a cycle, −1 in the extension half."""
    cycle: int = 1
    """The current cycle (from 1, counted from the first compression)."""
    ea_max: float = 0.0
    """Largest axial strain of the current cycle (1)."""
    ea_min: float = 0.0
    """Smallest axial strain of the current cycle (1)."""
    p_min: float = 0.0
    """Smallest p' of the current cycle (Pa)."""
    cycle_number: list = field(default_factory=list)
    axial_strain_max: list = field(default_factory=list)
    axial_strain_min: list = field(default_factory=list)
    double_amplitude_strain: list = field(default_factory=list)
    min_p: list = field(default_factory=list)
    """The per-cycle table: cycle, its largest and smallest axial strain, DA (1), smallest p' (Pa)."""
    initial_liquefaction_cycle: int = -1
    """First cycle with r_u ≥ ru_liquefied or DA ≥ da_liquefied (−1: none yet)."""
    liquefaction_cycle_ru: int = -1
    liquefaction_cycle_da: int = -1
    """The first cycle meeting each criterion alone (−1: none yet)."""
    rate_floor: bool = False
    """True from the check at which a liquefaction criterion is first met within a cycle: from then on
    the rate cap has the floor ``CyclicConfig.min_rate``."""
    end: str = ""
    """Why the test ended: "liquefied", "max_cycles" or "axial_strain_limit"; "" while running."""

    TABLE = ("cycle_number", "axial_strain_max", "axial_strain_min", "double_amplitude_strain")
    """The columns written to the history file's cycle table."""

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def table(self) -> dict:
        return {k: getattr(self, k) for k in self.TABLE}

    def liquefied_now(self, cfg: "CyclicConfig") -> bool:
        """Whether the current cycle already meets a liquefaction criterion (what :meth:`close_cycle`
        will record for it)."""
        return (self.p_min <= (1.0 - cfg.ru_liquefied) * self.p0
                or self.ea_max - self.ea_min >= cfg.da_liquefied)

    def close_cycle(self, cfg: "CyclicConfig"):
        """Append the current cycle to the table and apply the liquefaction criteria."""
        c = self.cycle
        da = self.ea_max - self.ea_min
        self.cycle_number.append(c)
        self.axial_strain_max.append(self.ea_max)
        self.axial_strain_min.append(self.ea_min)
        self.double_amplitude_strain.append(da)
        self.min_p.append(self.p_min)
        # r_u ≥ ru  ⇔  p' ≤ (1 − ru)·p'0 at q = 0 crossings; with the cell pressure constant, Δu = Δq/3 − Δp'
        if self.liquefaction_cycle_ru < 0 and self.p_min <= (1.0 - cfg.ru_liquefied) * self.p0:
            self.liquefaction_cycle_ru = c
        if self.liquefaction_cycle_da < 0 and da >= cfg.da_liquefied:
            self.liquefaction_cycle_da = c
        if self.initial_liquefaction_cycle < 0 and (self.liquefaction_cycle_ru > 0 or self.liquefaction_cycle_da > 0):
            self.initial_liquefaction_cycle = c


WALL_RECORDS = ("p_love_weber", "p_interior", "q_interior", "void_ratio_interior")
"""Extra record columns of a wall-bounded specimen (see :class:`liqdem.measure.Measurements`)."""


def _records(sim, extra=()) -> Recorder:
    return Recorder(extra=tuple(extra) + (WALL_RECORDS if sim.walls.active else ()))


def _d50(sim) -> float:
    """Mass-median diameter of the sample (m), the d50 of Table 1, used in the inertial number."""
    return sim.d50


def _rho(sim) -> float:
    return sim.material.density * sim.integration.density_scale


def _advance_to_check(sim, check_every, stop=None) -> bool:
    return sim.run(check_every - sim.step % check_every, stop=stop)


MAX_CHECKPOINT_SHARE = 0.05
"""The largest share of a run's wall-clock time spent writing checkpoints when ``every_s`` > 0."""
MAX_CHECKPOINT_GAP_S = 600.0
"""The longest wall-clock gap that :data:`MAX_CHECKPOINT_SHARE` may stretch the interval to (s), so that one
write slowed by a busy disk or CPU cannot put the next checkpoint, and the work a kill loses, far off."""


class Checkpointer:
    """When to write a checkpoint: ``every_s`` wall-clock seconds after the last one (0: at every
    decision; None: never), and never sooner than a gap that keeps the writes at
    :data:`MAX_CHECKPOINT_SHARE` of the wall time (a checkpoint holds the whole history so far, so a long
    cyclic test at the paper's size writes tens of MB each time), that gap at most
    :data:`MAX_CHECKPOINT_GAP_S` (or ``every_s`` if longer).  When checkpoints are written never changes
    what the run computes: decisions fall on absolute step multiples."""

    def __init__(self, out, every_s, seed, clock=time.monotonic):
        self.out, self.every_s, self.seed, self.clock = out, every_s, seed, clock
        self.last = clock()
        self.gap = every_s

    def due(self, force=False) -> bool:
        """True when a checkpoint should be written now."""
        if self.out is None or self.every_s is None:
            return False
        return force or self.clock() - self.last >= self.gap

    def wrote(self, started: float):
        """Account for a write that began at ``started`` (the clock's reading) and ended now."""
        self.last = self.clock()
        write_s = self.last - started
        if self.every_s > 0:
            share = write_s * (1.0 - MAX_CHECKPOINT_SHARE) / MAX_CHECKPOINT_SHARE
            self.gap = max(self.every_s, min(share, MAX_CHECKPOINT_GAP_S))

    def maybe(self, sim, rec, state, force=False):
        raise_if_interrupted()        # a Ctrl-C held by the command ends the run here, between writes
        if self.due(force):
            started = self.clock()
            save_partial(self.out, sim, rec, state.to_dict(), self.seed)
            self.wrote(started)


def _restore(checkpoint_to, resume, state_class):
    restored = load_partial(checkpoint_to) if (resume and checkpoint_to) else None
    if restored is None:
        return None
    sim, rec, state = restored
    return sim, rec, state_class(**state)


def run_monotonic(sim, cfg: MonotonicConfig, *, checkpoint_to=None, checkpoint_every_s=None, resume=False,
                  seed=-1, progress=None):
    """Run the monotonic test on a prepared ``sim``; returns (sim, recorder, :class:`MonotonicState`).

    ``checkpoint_to`` is the final output path (checkpoints sit beside it); with ``resume``
    an existing checkpoint pair is continued.  ``progress(fraction, load_state)`` is optional; it gets the
    :class:`liqdem.measure.LoadState` (p', q, strains) of each check.
    """
    restored = _restore(checkpoint_to, resume, MonotonicState)
    if restored:
        sim, rec, state = restored
    else:
        sim.reset_strain_origin()
        control = WallControl if sim.walls.active else CellControl
        sim.control = control.undrained(AxisControl.inertial(
            cfg.inertial_number, _d50(sim), _rho(sim), cfg.min_rate, cfg.max_rate))
        rec = _records(sim)
        m = sim.measure()
        rec.record(m)
        state = MonotonicState(p0=m.p)
        state.next_snap = _snap(sim, rec, m, cfg.snapshot_shear_strains, 0)
    ck = Checkpointer(checkpoint_to, checkpoint_every_s, seed)
    while not state.end:
        stopped = _advance_to_check(sim, cfg.check_every, ("axial_strain_above", cfg.axial_strain_max))
        s = sim.load_state()          # decisions on p', q, strains; the full measurement only to record
        liquefied = s.p < cfg.p_liquefied
        if stopped or liquefied or s.axial_strain - state.last_ea >= cfg.record_strain:
            m = sim.measure()
            rec.record(m)
            state.last_ea = m.axial_strain
            state.next_snap = _snap(sim, rec, m, cfg.snapshot_shear_strains, state.next_snap)
        if stopped:
            state.end = "axial_strain_max"
        elif liquefied:
            state.end = "liquefied"
            if rec.snap_records[-1:] != [len(rec) - 1]:
                rec.snapshot(sim)
        if progress is not None:
            progress(min(1.0, s.axial_strain / cfg.axial_strain_max), s)
        ck.maybe(sim, rec, state)
    return sim, rec, state


def _snap(sim, rec, m, gammas, nxt):
    while nxt < len(gammas) and m.shear_strain >= gammas[nxt] - 1e-12:
        if rec.snap_records[-1:] != [len(rec) - 1]:
            rec.snapshot(sim)
        nxt += 1
    return nxt


def _square_wave(sim, cfg: CyclicConfig, p0: float) -> SquareWaveDeviator:
    return SquareWaveDeviator(cfg.q_amplitude, cfg.overshoot, cfg.gain, cfg.max_rate, p0, cfg.inertial_number,
                              _d50(sim), _rho(sim), cfg.min_rate, walls=sim.walls.active)


def run_cyclic(sim, cfg: CyclicConfig, *, checkpoint_to=None, checkpoint_every_s=None, resume=False,
               seed=-1, progress=None):
    """Run the stress-controlled cyclic test; returns (sim, recorder, :class:`CyclicState`).

    The state holds the per-cycle table and ``initial_liquefaction_cycle`` (−1 if none).
    ``progress(cycle, load_state)`` is optional; it gets the :class:`liqdem.measure.LoadState` of each check.
    """
    restored = _restore(checkpoint_to, resume, CyclicState)
    if restored:
        sim, rec, state = restored
        wave = _square_wave(sim, cfg, state.p0)
    else:
        sim.reset_strain_origin()
        rec = _records(sim, ("cycle", "q_target"))
        m = sim.measure()
        state = CyclicState(p0=m.p, p_min=m.p)
        rec.record(m, cycle=1, q_target=cfg.q_amplitude)
        rec.snapshot(sim)
        wave = _square_wave(sim, cfg, state.p0)
        sim.control = wave.control(1)
    ck = Checkpointer(checkpoint_to, checkpoint_every_s, seed)
    while not state.end:
        sign = state.sign
        reached = _advance_to_check(sim, cfg.check_every, wave.stop(sign))
        s = sim.load_state()          # decisions on p', q, strains; the full measurement only to record
        last = {k: rec.rows[k][-1] for k in ("axial_strain", "q", "p")}
        if (reached or abs(s.axial_strain - last["axial_strain"]) >= cfg.record_strain
                or abs(s.q - last["q"]) >= cfg.record_stress or abs(s.p - last["p"]) >= cfg.record_stress
                or abs(s.axial_strain) > cfg.axial_strain_limit):
            rec.record(sim.measure(), cycle=state.cycle, q_target=sign * cfg.q_amplitude)
        state.ea_max = max(state.ea_max, s.axial_strain)
        state.ea_min = min(state.ea_min, s.axial_strain)
        state.p_min = min(state.p_min, s.p)
        if reached and cfg.snapshot_every_reversal:
            rec.snapshot(sim)
        if not state.rate_floor and state.liquefied_now(cfg):
            state.rate_floor = True  # initial liquefaction: from here on the rate floor holds
            sim.control = wave.control(state.sign, floor=True)
        if abs(s.axial_strain) > cfg.axial_strain_limit:
            state.close_cycle(cfg)
            state.end = "axial_strain_limit"
        elif reached and sign > 0:
            state.sign = -1
            sim.control = wave.control(-1, floor=state.rate_floor)
        elif reached:
            state.close_cycle(cfg)
            liq = state.initial_liquefaction_cycle
            if liq > 0 and state.cycle >= liq + cfg.extra_cycles:
                state.end = "liquefied"
            elif state.cycle >= cfg.max_cycles:
                state.end = "max_cycles"
            else:
                state.cycle += 1
                state.sign = 1
                state.ea_max = state.ea_min = s.axial_strain
                state.p_min = s.p
                sim.control = wave.control(1, floor=state.rate_floor)
        if progress is not None:
            progress(state.cycle, s)
        ck.maybe(sim, rec, state)
    return sim, rec, state
