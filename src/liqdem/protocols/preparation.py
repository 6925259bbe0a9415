"""Sample preparation as in §2 of the paper.

Stages (each a :class:`~liqdem.protocols.servo.StageResult`):

1. ``cloud`` – N radii from the PSD (:mod:`liqdem.packing`), placed without overlap at
   ``shrink``·R in a cubic periodic cell sized for ``initial_solid_fraction`` at full size;
2. ``expansion`` – radii multiplied up to their assigned values in ``expansion_stages`` equal
   factors, friction μ = 0, fixed cell (radius expansion method);
3. ``rearrangement`` – friction-free rearrangement at fixed cell until the kinetic energy has
   decayed (``rearrange_steps``);
4. ``compression_low`` – μ = μ_prep (0.12 / 0.18 / 0.20 for UC1 / UC2 / UC3), isotropic servo to
   ``p_low`` (20 kPa) until every normal stress is within ``stress_tol`` and the unbalanced-force
   ratio below ``ufr_tol``;
5. ``compression_high`` – μ = ``mu_final`` (0.32), isotropic servo to ``p_high`` (100 kPa), same criteria.

The strain origin is reset at the end, so a test starts from ε = 0.  The same config and
seed give the same sample bit for bit.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from ..control import AxisControl, CellControl
from ..packing import gradation_diameters, random_cloud, spatial_order
from ..params import Integration, Material, ParameterError, check_range
from ..simulation import Simulation
from .servo import StageResult, isotropic, run_until, stress_converged


@dataclass(frozen=True)
class PreparationConfig:
    """Parameters of the preparation protocol (SI units)."""

    n_particles: int = 13528
    """Number of spheres (paper: 13 528)."""
    mu_prep: float = 0.12
    """Friction during the compression to ``p_low`` (1): controls the density."""
    mu_final: float = 0.32
    """Friction during the compression to ``p_high`` and in the tests (1)."""
    p_low: float = 20e3
    """First isotropic stress (Pa)."""
    p_high: float = 100e3
    """Final isotropic stress, p'0 of the tests (Pa)."""
    d_min: float = 0.150e-3
    """Smallest diameter (m)."""
    d50: float = 0.172e-3
    """Mass-median diameter (m)."""
    d_max: float = 0.212e-3
    """Largest diameter (m)."""
    initial_solid_fraction: float = 0.55
    """Solid fraction of the cloud at full radii (1), in (0, 0.62]."""
    shrink: float = 0.6
    """Radii of the cloud as a fraction of the assigned radii (1), in (0, 1]."""
    expansion_stages: int = 20
    """Number of equal radius factors from ``shrink`` to 1."""
    expansion_steps: int = 200
    """Steps run after each radius factor."""
    rearrange_steps: int = 4000
    """Steps of friction-free rearrangement after the expansion."""
    servo_gain: float = 5.0
    """Normalised servo gain (s-1): ε̇ = gain·(σ_target − σ)/σ_target."""
    servo_max_rate: float = 30.0
    """Largest servo strain rate (s-1)."""
    stress_tol: float = 0.005
    """Relative tolerance on each normal stress (1)."""
    ufr_tol: float = 1e-4
    """Largest unbalanced-force ratio at convergence (1)."""
    max_stage_steps: int = 400_000
    """Give up a compression stage after this many steps (the sample is still written, flagged)."""
    check_every: int = 200
    """Steps between convergence checks."""

    def __post_init__(self):
        o = "PreparationConfig"
        if int(self.n_particles) != self.n_particles or self.n_particles < 50:
            raise ParameterError(f"{o}.n_particles = {self.n_particles!r} must be an integer ≥ 50")
        check_range(o, "mu_prep", self.mu_prep, 0.0)
        check_range(o, "mu_final", self.mu_final, 0.0)
        check_range(o, "p_low", self.p_low, 0.0, lo_open=True)
        check_range(o, "p_high", self.p_high, 0.0, lo_open=True)
        check_range(o, "initial_solid_fraction", self.initial_solid_fraction, 0.0, 0.62, lo_open=True)
        check_range(o, "shrink", self.shrink, 0.0, 1.0, lo_open=True)
        check_range(o, "servo_gain", self.servo_gain, 0.0, lo_open=True)
        check_range(o, "servo_max_rate", self.servo_max_rate, 0.0, lo_open=True)
        check_range(o, "stress_tol", self.stress_tol, 0.0, 1.0, lo_open=True)
        check_range(o, "ufr_tol", self.ufr_tol, 0.0, lo_open=True)
        for name in ("expansion_stages", "expansion_steps", "rearrange_steps", "max_stage_steps", "check_every"):
            val = getattr(self, name)
            if int(val) != val or val < 1:
                raise ParameterError(f"{o}.{name} = {val!r} must be an integer ≥ 1")

    def replace(self, **changes) -> "PreparationConfig":
        return dataclasses.replace(self, **changes)


@dataclass
class PreparedSample:
    """A prepared simulation and the record of how it was made."""

    sim: Simulation
    stages: list[StageResult] = field(default_factory=list)

    @property
    def converged(self) -> bool:
        return all(s.converged for s in self.stages if s.name.startswith("compression"))


def make_cloud(cfg: PreparationConfig, material: Material, integration: Integration, seed: int) -> Simulation:
    """Stage 1: the loose random cloud (radii ``shrink``·R), particles in spatial order."""
    rng = np.random.default_rng(seed)
    radii = 0.5 * gradation_diameters(cfg.n_particles, rng, cfg.d_min, cfg.d50, cfg.d_max)
    pos, cell = random_cloud(radii, cfg.initial_solid_fraction, seed, cfg.shrink)
    order = spatial_order(pos, cell)
    fixed = AxisControl.strain_rate(0.0)
    return Simulation.from_packing(pos[order], radii[order] * cfg.shrink, cell,
                                   material.replace(friction=0.0), integration,
                                   CellControl(fixed, fixed, fixed))


def prepare(cfg: PreparationConfig, material: Material, integration: Integration, seed: int,
            progress=None) -> PreparedSample:
    """Run all preparation stages; ``progress(stage_name, steps, measurements)`` is optional."""
    out = PreparedSample(make_cloud(cfg, material, integration, seed))
    sim = out.sim

    def prog(name):
        return None if progress is None else (lambda k, m: progress(name, k, m))

    # radius expansion, friction free: R_k = R·shrink^(1 − k/K), the last stage lands exactly on R
    target = sim.radius / cfg.shrink
    t0 = time.perf_counter()
    for k in range(1, cfg.expansion_stages + 1):
        sim.set_radii(target if k == cfg.expansion_stages
                      else target * cfg.shrink ** (1.0 - k / cfg.expansion_stages))
        sim.run(cfg.expansion_steps)
    steps = cfg.expansion_stages * cfg.expansion_steps
    m = sim.measure()
    out.stages.append(StageResult("expansion", steps, time.perf_counter() - t0, True, m.p, m.void_ratio,
                                  m.unbalanced_force_ratio))
    out.stages.append(run_until(sim, "rearrangement", lambda m: False, cfg.rearrange_steps,
                                cfg.check_every, prog("rearrangement")))
    out.stages[-1].converged = True
    for name, mu, target in (("compression_low", cfg.mu_prep, cfg.p_low),
                             ("compression_high", cfg.mu_final, cfg.p_high)):
        sim.material = sim.material.replace(friction=mu)
        sim.control = isotropic(target, cfg.servo_gain, cfg.servo_max_rate)
        out.stages.append(run_until(
            sim, name, lambda m, t=target: stress_converged(m, t, cfg.stress_tol, cfg.ufr_tol),
            cfg.max_stage_steps, cfg.check_every, prog(name)))
    sim.reset_strain_origin()
    return out
