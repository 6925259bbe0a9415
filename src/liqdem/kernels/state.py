"""The state of a simulation as a few named containers of arrays, passed to the kernels as such.

Each container is a ``NamedTuple`` (numba compiles attribute access to a field load, so a
kernel that takes a container costs what one that takes its arrays costs).  The arrays are
mutable in place; a container is replaced (``._replace``) when one of its arrays is
reallocated (new radii, a rebuilt neighbour list).  Units SI, float64 unless stated.

Persistent state (what a checkpoint stores, see :mod:`liqdem.state_file`):

* :class:`Particles` – per particle;
* :class:`Cell` – the periodic cell and its motion;
* :class:`PairList` – the half neighbour list with the contact history and the state at its build;
* :class:`Clock` – time, time step, step number and the controller's last readings.

Derived or scratch arrays, rebuilt from the persistent state:

* :class:`Scratch` – per-pair outputs of the last force evaluation and per-block reductions.

Parameters (scalars, fixed during a run call):

* :class:`ContactParams` – the contact law (see :mod:`liqdem.kernels.contact_law`);
* :class:`StepParams` – damping, time-step rule, neighbour-list and blow-up limits;
* :class:`ControlParams` – the packed cell controller and the stop condition
  (see :mod:`liqdem.kernels.control_law`).
"""

from typing import NamedTuple

import numpy as np

# slots of Clock.values
T_TIME, T_DT, T_Q, T_P, T_OM2 = 0, 1, 2, 3, 4
N_CLOCK = 5
# slots of Scratch.info (diagnostics of a blow-up)
I_STEP, I_WHERE, I_OTHER, I_RATIO = 0, 1, 2, 3


class Particles(NamedTuple):
    """Per-particle state, N particles."""

    s: np.ndarray
    """(N, 3) fractional positions; Cartesian x = h·s."""
    v: np.ndarray
    """(N, 3) velocities relative to the affine field of the cell (m s-1)."""
    w: np.ndarray
    """(N, 3) angular velocities (rad s-1)."""
    radius: np.ndarray
    """(N,) radii (m)."""
    mass: np.ndarray
    """(N,) masses (kg), density scale included."""
    inertia: np.ndarray
    """(N,) moments of inertia (kg m²), density scale included."""
    minv: np.ndarray
    """(N,) inverse masses (kg-1), density scale included."""
    iinv: np.ndarray
    """(N,) inverse moments of inertia (kg-1 m-2)."""


class Cell(NamedTuple):
    """The periodic cell (columns of h are the cell vectors)."""

    h: np.ndarray
    """(3, 3) cell matrix (m)."""
    hinv: np.ndarray
    """(3, 3) its inverse (m-1)."""
    vgrad: np.ndarray
    """(3, 3) velocity gradient L = ḣ·h⁻¹ of the last step (s-1)."""
    vgrad_off: np.ndarray
    """(3, 3) imposed off-diagonal part of L (s-1); the diagonal comes from the controller."""
    h_ref: np.ndarray
    """(3, 3) the cell at the strain origin (m)."""


class PairList(NamedTuple):
    """Half neighbour list (j > i) in CSR form with the contact history, M pairs."""

    rowptr: np.ndarray
    """(N+1,) int64: pairs of particle i are rowptr[i]:rowptr[i+1]."""
    col: np.ndarray
    """(M,) int32: the second particle j of each pair, ascending within a row."""
    tptr: np.ndarray
    """(N+1,) int64: transposed index, pairs where j is second are tidx[tptr[j]:tptr[j+1]]."""
    tidx: np.ndarray
    """(M,) int64: pair indices of the transposed index."""
    hist: np.ndarray
    """(M, 6): shear force F_s on i (N), columns 0–2; rolling moment M_r on i (N m), columns 3–5."""
    s_build: np.ndarray
    """(N, 3) fractional positions at the list build."""
    h_build: np.ndarray
    """(3, 3) cell at the list build (m)."""


class Scratch(NamedTuple):
    """Per-pair outputs of the last force evaluation and per-block reductions (derived state)."""

    pk: np.ndarray
    """(N, PK) packed particle rows for the pair kernel's gather: copies of s, R, v, 1/m, ω, 1/I
    (see :data:`liqdem.kernels.contact.PK`), refilled at every run call and by the particle kernel."""

    pf: np.ndarray
    """(M, 9): total force on i (N), torque on i, torque on j (N m); force on j is −pf[:, 0:3]."""
    pfn: np.ndarray
    """(M,) normal force F_n (N), 0 for an open pair."""
    pst: np.ndarray
    """(M,) int8: bit 0 sliding, bit 1 rolling at its limit."""
    bsum: np.ndarray
    """(ceil(M/BLOCK), NB) per pair block: Σ −F_k d_k (k = x, y, z), max ω², worst overlap ratio, its pair."""
    bmax: np.ndarray
    """(ceil(N/PBLOCK), 2) per particle block: largest squared displacement since the build (m²), non-finite flag."""
    info: np.ndarray
    """(4,) diagnostics of a blow-up: step, pair or first particle of the block, other, overlap ratio."""


class Clock(NamedTuple):
    """Time and the controller's last readings."""

    values: np.ndarray
    """(N_CLOCK,) float64: time (s), dt (s), last q (Pa), last p' (Pa), last ω² of the stiffest mode (s-2)."""
    step: np.ndarray
    """(1,) int64: the step number."""


class ContactParams(NamedTuple):
    """Parameters of the contact law (see :mod:`liqdem.kernels.contact_law`)."""

    estar: float
    """E* = G/(1−ν) (Pa)."""
    shear_modulus: float
    """G (Pa)."""
    poisson: float
    """ν (1)."""
    mu: float
    """Friction coefficient μ (1)."""
    jn: float
    """Rolling stiffness coefficient J_n (1); 0 = no rolling resistance."""
    mu_r: float
    """Rolling resistance coefficient μ_r (1)."""
    lever_mode: int
    """Reading of the rolling lever arm, a code of :data:`liqdem.kernels.contact_law.LEVER_ARMS`."""
    lever_len: float
    """L_r (m) for the ``length`` reading."""
    radius_mode: int
    """Radius convention of k_r, a code of :data:`liqdem.kernels.contact_law.ROLLING_RADII`."""


class StepParams(NamedTuple):
    """Settings of the time loop."""

    alpha: float
    """Local damping coefficient α (1)."""
    dt_auto: bool
    """Update dt from the stiffest contact mode every ``dt_interval`` steps."""
    dt_frac: float
    """dt = dt_frac·2/ω_max (1)."""
    om2_ref: float
    """ω² (s-2) of the reference contact: dt never exceeds the one it gives."""
    dt_interval: int
    """Steps between time-step updates."""
    skin: float
    """Verlet skin (m)."""
    cutoff_max: float
    """Largest pair cutoff 2R_max + skin (m)."""
    overlap_limit: float
    """δ/min(R_i, R_j) above which the run stops as a blow-up (1)."""


class ControlParams(NamedTuple):
    """The packed cell controller and the stop condition of a run call."""

    modes: np.ndarray
    """(3,) int64 mode code per axis (see :mod:`liqdem.kernels.control_law`)."""
    par: np.ndarray
    """(3, N_PAR) parameters per axis, laid out per mode (see :mod:`liqdem.kernels.control_law`)."""
    stop_kind: int
    """A stop code of :data:`liqdem.kernels.stepper.STOP_KINDS`."""
    stop_value: float
    """Threshold of the stop condition (Pa or 1)."""


class Walls(NamedTuple):
    """The six rigid walls of a wall-bounded specimen (see :mod:`liqdem.kernels.walls`); for a periodic
    specimen the same container with ``active`` False and empty per-particle arrays."""

    active: bool
    """True for a wall-bounded specimen."""
    friction: float
    """Wall friction μ_w (1)."""
    h: np.ndarray
    """(3, 3) the fixed container cell of the neighbour search (m)."""
    pos: np.ndarray
    """(6,) wall positions (m): x_lo, x_hi, y_lo, y_hi, z_lo, z_hi."""
    vel: np.ndarray
    """(6,) wall velocities along their inward normals (m s-1) of the last step."""
    pos_ref: np.ndarray
    """(6,) wall positions at the strain origin (m)."""
    hist: np.ndarray
    """(N, 6, 3) shear force of each particle–wall contact (N)."""
    force: np.ndarray
    """(N, 6) force (N) and torque (N m) of the walls on each particle (last evaluation)."""
    touch: np.ndarray
    """(N,) int8: 0 where the particle touched no wall at the last evaluation, so its rows of ``hist``
    and ``force`` are zero and the wall kernel may skip it while it touches none; 1 otherwise.
    :class:`~liqdem.simulation.Simulation` sets it to 1 wherever a state is installed."""
    bsum: np.ndarray
    """(ceil(N/PBLOCK), NWB) per particle block: wall sums (see :mod:`liqdem.kernels.walls`)."""
    sums: np.ndarray
    """(NWB,) the block sums reduced in block order (last evaluation)."""


def no_walls() -> Walls:
    """The Walls container of a periodic specimen."""
    return Walls(False, 0.0, np.eye(3), np.zeros(6), np.zeros(6), np.zeros(6), np.zeros((0, 6, 3)),
                 np.zeros((0, 6)), np.zeros(0, dtype=np.int8), np.zeros((1, 23)), np.zeros(23))


def new_clock(dt: float) -> Clock:
    values = np.zeros(N_CLOCK)
    values[T_DT] = dt
    return Clock(values, np.zeros(1, dtype=np.int64))


def contact_params(material) -> ContactParams:
    """The contact law's parameters of a :class:`~liqdem.params.Material` (named modes as codes)."""
    from .contact_law import LEVER_ARMS, ROLLING_RADII
    rr = material.rolling
    if rr is None:
        jn, mu_r, lever, length, radius_mode = 0.0, 0.0, 0, 0.0, 0
    else:
        jn, mu_r = rr.stiffness_coefficient, rr.coefficient * rr.limit_scale    # s·L_r (×1.0 is exact)
        lever = LEVER_ARMS.index(rr.lever_arm)
        length = (rr.length or 0.0) * rr.limit_scale
        radius_mode = ROLLING_RADII.index(rr.radius)
    return ContactParams(float(material.effective_modulus), float(material.shear_modulus),
                         float(material.poisson_ratio), float(material.friction), float(jn), float(mu_r),
                         int(lever), float(length), int(radius_mode))


def empty_pairs(s, h) -> PairList:
    """A neighbour list without pairs for particles at ``s`` in cell ``h`` (built on the first run)."""
    n = s.shape[0]
    return PairList(np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int32),
                    np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((0, 6)),
                    s.copy(), h.copy())
