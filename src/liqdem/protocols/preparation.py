"""Sample preparation as in §2 of the paper.

Stages (each a :class:`~liqdem.protocols.servo.StageResult`):

1. ``cloud`` – N radii from the PSD (:mod:`liqdem.packing`), placed without overlap at
   ``shrink``·R in a cubic periodic cell sized for ``initial_solid_fraction`` at full size;
2. ``expansion`` – radii multiplied up to their assigned values in ``expansion_stages`` equal
   factors, friction μ = 0, fixed cell (radius expansion method);
3. ``rearrangement`` – friction-free rearrangement at fixed cell: either a fixed number of steps
   (``rearrangement="steps"``, ``rearrange_steps``) or, as the paper states it ("when the sample reached
   equilibrium"), until the grains are at rest (``rearrangement="rest"``): the rms speed of the
   particles (:func:`rms_speed`) at most ``rest_speed_ratio`` times the top boundary speed of the
   compression that follows (:func:`rest_speed`), checked every ``check_every`` steps, at most
   ``rearrange_max_steps``;
   Every step count of the stages is read by ``stage_timing`` (:func:`stage_steps`): by default as the
   count at the reference step fraction 0.2, so that a smaller step runs the same physical time;
4. ``compression_low`` – μ = μ_prep (0.12 / 0.18 / 0.20 for UC1 / UC2 / UC3), isotropic servo to
   ``p_low`` (20 kPa), its rate limited by ``inertial_number`` (:func:`compression_rate`), until every normal stress is within ``stress_tol`` and the unbalanced-force
   ratio below ``ufr_tol``;
5. ``compression_high`` – μ = ``mu_final`` (0.32), isotropic servo to ``p_high`` (100 kPa), same criteria.

With ``boundary="walls"`` the same stages run in a box of six rigid walls (PFC's sample container):
the periodic cloud is placed inside a box one largest radius wider on each side (so the interior
starts at the same solid fraction) and the compressions use PFC's wall servo.

The strain origin is reset at the end, so a test starts from ε = 0.  The same config and
seed give the same sample bit for bit.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..control import CellControl, WallControl
from ..packing import gradation_diameters, random_cloud, spatial_order
from ..paper import TABLE1
from ..paramspec import Declared, param
from ..params import Integration, Material
from ..simulation import Simulation
from .servo import StageResult, isotropic, run_until, stress_converged


BOUNDARIES = ("periodic", "walls")
"""Boundary kinds of a specimen."""

STAGE_TIMINGS = ("time", "steps")
"""How the step counts of a preparation (``expansion_steps``, ``rearrange_steps``, ``check_every`` and the
stage limits) are read: ``"time"`` – as counts at the reference step fraction
:data:`REFERENCE_DT_FRACTION`, so that at another fraction f each stage runs round(n·f_ref/f) steps, the same
physical time (the same number of critical steps 2/ω_max); ``"steps"`` – literally, whatever the step (the
protocol up to version 2, whose preparations were not converged in the step: book, chapter *Beyond the paper*).
At the reference fraction the two are the same steps, bit for bit."""

REFERENCE_DT_FRACTION = 0.2
"""The step fraction (``Integration.dt_fraction``) at which the preparation's step counts are stated, the
default step's; see :data:`STAGE_TIMINGS`."""

REARRANGEMENTS = ("steps", "rest")
"""How the friction-free rearrangement ends: after ``rearrange_steps`` steps, or when the grains are at
rest (the rms speed criterion of :func:`rest_speed`)."""

PROTOCOL_VERSION = 3
"""Version of the preparation code, part of every sample's key (:func:`liqdem.api.prepare_case`), so a
sample made by an earlier protocol is never reused: 3 – the stages' step counts read in physical time
(``stage_timing``, :data:`STAGE_TIMINGS`; the same steps as 2 at the reference fraction); 2 – compressions at a
stated inertial number, the walled cloud at the interior solid fraction (1 – servo_max_rate, the cloud mapped
into the box)."""


@dataclass(frozen=True)
class PreparationConfig(Declared):
    """Parameters of the preparation protocol (SI units); the paper's values from Table 1."""

    n_particles: int = param(TABLE1.n_particles, "1", ge=50, integer=True, doc="Number of spheres.")
    mu_prep: float = param(TABLE1.mu_prep_uc1, "1", ge=0.0,
                           doc="Friction during the compression to p_low, which sets the density.")
    mu_final: float = param(TABLE1.friction, "1", ge=0.0,
                            doc="Friction during the compression to p_high and in the tests.")
    p_low: float = param(TABLE1.p_low, "Pa", gt=0.0, doc="First isotropic stress.")
    p_high: float = param(TABLE1.p0, "Pa", gt=0.0, doc="Final isotropic stress, p'0 of the tests.")
    d_min: float = param(TABLE1.d_min, "m", gt=0.0, doc="Smallest diameter.")
    d50: float = param(TABLE1.d50, "m", gt=0.0, doc="Mass-median diameter.")
    d_max: float = param(TABLE1.d_max, "m", gt=0.0, doc="Largest diameter.")
    initial_solid_fraction: float = param(0.45, "1", gt=0.0, le=0.62,
                                          doc="Solid fraction of the cloud at full radii (in a wall box: of "
                                              "its interior, the box being one largest radius wider on "
                                              "each side); not in the paper, the model-form study's value.")
    shrink: float = param(0.6, "1", gt=0.0, le=1.0, doc="Radii of the cloud as a fraction of the assigned radii.")
    expansion_stages: int = param(20, "1", ge=1, integer=True, doc="Number of equal radius factors from shrink to 1.")
    expansion_steps: int = param(200, "steps", ge=1, integer=True, doc="Steps run after each radius factor.")
    rearrange_steps: int = param(4000, "steps", ge=1, integer=True,
                                 doc="Steps of friction-free rearrangement after the expansion "
                                     "(rearrangement='steps').")
    rearrangement: str = param("steps", choices=REARRANGEMENTS,
                               doc="How the friction-free rearrangement ends: 'steps' after rearrange_steps, "
                                   "'rest' when the rms particle speed is at most rest_speed_ratio times the "
                                   "top boundary speed of the first compression (the paper's 'equilibrium').")
    rest_speed_ratio: float = param(1.0, "1", gt=0.0, le=100.0,
                                    doc="Rest criterion of rearrangement='rest': rms particle speed over the "
                                        "boundary speed ε̇_max·L/2 of the compression to p_low.")
    rearrange_max_steps: int = param(400_000, "steps", ge=1, integer=True,
                                     doc="Give up the rest criterion after this many steps (the sample is "
                                         "still written, flagged).")
    stage_timing: str = param("time", choices=STAGE_TIMINGS,
                              doc="How the step counts of the stages are read: 'time' as counts at the reference "
                                  "step fraction 0.2, scaled to the same physical time at another step; "
                                  "'steps' literally (the protocol before version 3).")
    servo_gain: float = param(5.0, "s-1", gt=0.0,
                              doc="Normalised servo gain: ε̇ = gain·(σ_target − σ)/σ_target.")
    inertial_number: float = param(1e-3, "1", gt=0.0, le=0.1,
                                   doc="Inertial number of each compression at its target stress: the servo's "
                                       "largest strain rate is I·√(σ_target/ρ)/d50 (d50 the mass median), "
                                       "≈ 16 s-1 to 20 kPa and 36 s-1 to 100 kPa at I = 1e-3.")
    stress_tol: float = param(0.005, "1", gt=0.0, le=1.0, doc="Relative tolerance on each normal stress.")
    ufr_tol: float = param(1e-4, "1", gt=0.0, doc="Largest unbalanced-force ratio at convergence.")
    max_stage_steps: int = param(400_000, "steps", ge=1, integer=True,
                                 doc="Give up a compression stage after this many steps (the sample is still "
                                     "written, flagged).")
    check_every: int = param(200, "steps", ge=1, integer=True, doc="Steps between convergence checks.")
    boundary: str = param("periodic", choices=BOUNDARIES,
                          doc="Specimen boundary: a periodic cell, or six rigid walls as PFC's sample container.")
    wall_friction: float = param(0.0, "1", ge=0.0, doc="Friction of the walls (walls only; 0: frictionless).")
    wall_servo_gain: float = param(0.5, "1", gt=0.0, le=1.0,
                                   doc="PFC servo relaxation α of the walls: the fraction of a wall's force error "
                                       "closed per step at the present contact stiffness (walls only).")


@dataclass
class PreparedSample:
    """A prepared simulation and the record of how it was made."""

    sim: Simulation
    stages: list[StageResult] = field(default_factory=list)

    @property
    def converged(self) -> bool:
        return all(s.converged for s in self.stages if s.name.startswith("compression")
                   or s.name == "rearrangement")


def _cloud(cfg, material, integration, seed):
    """(Simulation, the cloud's radius factor).

    In a wall box the cloud is the periodic cloud itself, unwrapped and placed in a box wider by the
    largest full radius R_max on each side (x' = x + R_max, side L + 2R_max): no sphere touches a wall
    even at full size, and the interior starts at the same solid fraction as the periodic cloud,
    ``initial_solid_fraction``: both boundaries start from the same material away from the walls
    (the box's global solid fraction is lower, φ·(L/(L + 2R_max))³).  Mapping the cloud into the box instead would compress it by a
    size-dependent factor (by 20 % in volume at 1000 particles)."""
    rng = np.random.default_rng(seed)
    radii = 0.5 * gradation_diameters(cfg.n_particles, rng, cfg.d_min, cfg.d50, cfg.d_max)
    pos, cell = random_cloud(radii, cfg.initial_solid_fraction, seed, cfg.shrink)
    order = spatial_order(pos, cell)
    pos, radii = pos[order], radii[order]
    frictionless = material.replace(friction=0.0)
    if cfg.boundary == "periodic":
        return Simulation.from_packing(pos, radii * cfg.shrink, cell, frictionless, integration,
                                       CellControl.fixed()), cfg.shrink
    gap = float(radii.max())
    box = float(cell[0, 0]) + 2.0 * gap
    sim = Simulation.in_box(pos + gap, radii * cfg.shrink, [box] * 3, frictionless, integration,
                            WallControl.fixed(), wall_friction=cfg.wall_friction)
    return sim, cfg.shrink


def stage_steps(cfg: PreparationConfig, integration: Integration, steps: int) -> int:
    """The steps a stage stated as ``steps`` runs with ``integration``'s time step: ``steps`` itself with
    ``stage_timing="steps"`` or a fixed step (``Integration.dt``), else round(steps·f_ref/f) with f the step's
    fraction of the critical one and f_ref :data:`REFERENCE_DT_FRACTION`, at least 1: the same physical time."""
    if cfg.stage_timing == "steps" or integration.dt is not None:
        return int(steps)
    return max(1, int(round(steps * REFERENCE_DT_FRACTION / integration.dt_fraction)))


def compression_rate(cfg: PreparationConfig, target: float, sim: Simulation) -> float:
    """Largest strain rate (s-1) of a compression to ``target`` (Pa): ε̇ = I·√(σ_target/ρ)/d50, the
    inertial number ``cfg.inertial_number`` stated at the target stress, ρ the (scaled) particle
    density and d50 the sample's mass-median diameter."""
    rho = sim.material.density * sim.integration.density_scale
    return cfg.inertial_number * float(np.sqrt(target / rho)) / sim.d50


def rms_speed(sim) -> float:
    """Root-mean-square translational speed (m s-1) of the particles (fluctuating velocities)."""
    return float(np.sqrt(np.mean(np.sum(sim.v ** 2, axis=1))))


def rest_speed(cfg: PreparationConfig, sim: Simulation) -> float:
    """Speed (m s-1) below which ``rearrangement="rest"`` counts the grains at rest:
    ``rest_speed_ratio``·ε̇_max·L/2, with ε̇_max the top strain rate of the compression to p_low
    (:func:`compression_rate`) and L the mean edge of the box or cell: the speed of its boundaries."""
    return cfg.rest_speed_ratio * compression_rate(cfg, cfg.p_low, sim) * float(np.mean(sim.box_lengths)) / 2.0


def prepare(cfg: PreparationConfig, material: Material, integration: Integration, seed: int,
            progress=None) -> PreparedSample:
    """Run all preparation stages; ``progress(stage_name, steps, measurements)`` is optional.  Step counts
    are read by ``cfg.stage_timing`` (:func:`stage_steps`)."""
    sim, shrink = _cloud(cfg, material, integration, seed)
    out = PreparedSample(sim)
    n = (lambda steps: stage_steps(cfg, integration, steps))
    check_every = n(cfg.check_every)

    def prog(name):
        return None if progress is None else (lambda k, m: progress(name, k, m))

    # radius expansion, friction free: R_k = R·shrink^(1 − k/K), the last stage lands exactly on R
    target = sim.radius / shrink
    t0 = time.perf_counter()
    for k in range(1, cfg.expansion_stages + 1):
        sim.set_radii(target if k == cfg.expansion_stages
                      else target * shrink ** (1.0 - k / cfg.expansion_stages))
        sim.run(n(cfg.expansion_steps))
    steps = cfg.expansion_stages * n(cfg.expansion_steps)
    m = sim.measure()
    out.stages.append(StageResult("expansion", steps, time.perf_counter() - t0, True, m.p, m.void_ratio,
                                  m.unbalanced_force_ratio))
    if cfg.rearrangement == "steps":
        out.stages.append(run_until(sim, "rearrangement", lambda m: False, n(cfg.rearrange_steps),
                                    check_every, prog("rearrangement")))
        out.stages[-1].converged = True
    else:
        v_rest = rest_speed(cfg, sim)
        out.stages.append(run_until(sim, "rearrangement", lambda m: rms_speed(sim) <= v_rest,
                                    n(cfg.rearrange_max_steps), check_every, prog("rearrangement")))
    for name, mu, target in (("compression_low", cfg.mu_prep, cfg.p_low),
                             ("compression_high", cfg.mu_final, cfg.p_high)):
        sim.material = sim.material.replace(friction=mu)
        rate = compression_rate(cfg, target, sim)
        if sim.walls.active:  # PFC's wall servo
            sim.control = WallControl.isotropic_servo(target, cfg.wall_servo_gain, rate)
        else:
            sim.control = isotropic(target, cfg.servo_gain, rate)
        out.stages.append(run_until(
            sim, name, lambda m, t=target: stress_converged(m, t, cfg.stress_tol, cfg.ufr_tol),
            n(cfg.max_stage_steps), check_every, prog(name)))
    sim.reset_strain_origin()
    return out
