"""Checks made before any computation: the options of a command that are no knob, its output location,
the scheduler.

The knobs' options are checked once, by the case they build (:func:`liqdem.knobs.given_of_args`,
:class:`liqdem.presets.Case`).  Every check raises :class:`~liqdem.params.ParameterError` with one line
that names the option and its supported range (or why the output cannot be written); none of them writes
anything.

The ranges of the knobs are stated in :mod:`liqdem.knobs` (one place for the command line, the
campaign specs and :func:`liqdem.presets.case`); the evidence for the narrowest ones comes from the
model and from trial preparations at the ``ci`` scale (N = 1000, UC1, seed 1; ``book/model.md``
describes the model):

* ``--p0`` in [1 kPa, 1 MPa]: at 1, 5 and 10 kPa the preparation converges (e ≈ 0.746–0.748); at
  100 Pa and 10 Pa its compression stage stops unconverged after 400 000 steps (the issue's 1 Pa
  ran 84 s for nothing).  At 1 MPa the mean contact overlap is 2.3 % of the smaller radius
  (max 4.2 %, e = 0.683); at 10 MPa it is 8.8 % (max 16 %, e = 0.497, from overlap alone): far
  outside the small-overlap contact law, in a model without grain crushing.
* ``--mu-prep`` in [0, μ = 0.32]: the paper's method lowers the friction during the compression to
  20 kPa and then *raises* it to 0.32 (§2), so μ_prep above 0.32 is not that method; 0 is a
  frictionless compression (the densest sample the method makes).  The calibration searches the
  same interval.
* ``--q-amp`` in (0, 10 p'0] (CSR ≤ 5): beyond, no sample carries the load; an amplitude the sample
  cannot reach is reported as such in the file (``q_amplitude_reached`` = 0).
"""

from __future__ import annotations

import math
import os
import shutil
import socket
import tempfile
from pathlib import Path
from urllib.parse import urlsplit

from .knobs import Q_AMP_MAX_OVER_P0  # noqa: F401 (stated with the knobs; the name is kept here)
from .params import ParameterError

CHECKPOINT_EVERY_MAX_S = 1e9
FULL_BELOW = 1 << 20
"""Free bytes below which an output device counts as full (1 MiB)."""


def check_options(args, max_threads: int) -> None:
    """Validate the options of a ``prepare`` or ``run`` namespace that are no knob (absent ones skipped): the
    threads and the checkpoint interval.  The knobs are checked by the case they build."""
    get = lambda name: getattr(args, name, None)  # noqa: E731
    if get("threads") is not None:
        _integer("--threads", args.threads, 1, max_threads, why="numba threads of this process (NUMBA_NUM_THREADS)")
    if get("checkpoint_every") is not None:
        x = float(args.checkpoint_every)
        if not (math.isfinite(x) and 0.0 <= x <= CHECKPOINT_EVERY_MAX_S):
            raise ParameterError(f"--checkpoint-every = {args.checkpoint_every!r} is outside the supported range "
                                 f"[0, {CHECKPOINT_EVERY_MAX_S:g}] s: wall-clock seconds between checkpoints (0: at "
                                 "every decision of the protocol)")


def _integer(option: str, value, lo: int, hi: int, why: str = "") -> int:
    if isinstance(value, bool) or int(value) != value or not lo <= value <= hi:
        raise ParameterError(f"{option} = {value!r} must be an integer in [{lo}, {hi}]{': ' + why if why else ''}")
    return int(value)


def _existing_ancestor(path: Path) -> Path:
    p = path.absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def _probe(directory: Path, what: str) -> None:
    """Raise unless a file can be created (and is removed again) in ``directory``."""
    if not directory.is_dir():
        raise ParameterError(f"{what}: {directory} is not a directory")
    try:
        fd, name = tempfile.mkstemp(prefix=".liqdem-probe-", dir=directory)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise ParameterError(f"{what}: cannot write in {directory} ({exc.strerror or exc})") from None
    try:
        free = shutil.disk_usage(directory).free
    except OSError:
        return
    if free < FULL_BELOW:
        raise ParameterError(f"{what}: the device of {directory} is full ({free // 1024} KiB free)")


def _usable_path(path, option: str) -> Path:
    """``path`` as a Path, refused (one line) if it holds a NUL character or if it or a folder above it is a
    dangling symbolic link (creating it would fail later with 'File exists')."""
    if "\x00" in str(path):
        raise ParameterError(f"{option} {str(path)!r} contains a NUL character, which no file name may hold")
    path = Path(path)
    p = path.absolute()
    while p != p.parent:
        if p.is_symlink() and not p.exists():
            raise ParameterError(f"{option} {path}: {p} is a symbolic link to {os.readlink(p)}, which does not "
                                 "exist; remove the link or name another path")
        p = p.parent
    return path


def check_output_dir(path, option: str = "--out") -> None:
    """``path`` is, or can be created as, a directory liqdem can write in (nothing is created)."""
    path = _usable_path(path, option)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{option} {path} is a file; it must name a directory (the outputs go into it)")
    _probe(_existing_ancestor(path), f"{option} {path}")


def check_output_file(path, option: str = "--out") -> None:
    """``path`` can be written as a file (its directory exists or can be created; it is no directory)."""
    path = _usable_path(path, option)
    if path.is_dir():
        raise ParameterError(f"{option} {path} is a directory; it must name the file to write")
    _probe(_existing_ancestor(path.parent), f"{option} {path}")


SCHEDULER_TIMEOUT_S = 10.0
"""Seconds to wait for a scheduler named by ``--scheduler`` before giving up."""


def check_scheduler(address: str, timeout_s: float = SCHEDULER_TIMEOUT_S) -> None:
    """Raise :class:`ParameterError` (one line) unless a TCP connection to ``address`` opens.

    Only ``tcp://``/``tls://`` and bare ``host:port`` addresses are probed; others are left to dask.
    """
    scheme, _, rest = address.rpartition("://")
    if scheme not in ("", "tcp", "tls"):
        return
    try:
        u = urlsplit(f"tcp://{rest}")
        host, port = u.hostname, u.port
    except ValueError as exc:
        raise ParameterError(f"--scheduler {address!r} is not an address like tcp://HOST:PORT ({exc})") from None
    if not host or port is None:
        raise ParameterError(f"--scheduler {address!r} is not an address like tcp://HOST:PORT")
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as exc:
        why = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc))
        raise ParameterError(f"cannot reach the dask scheduler at {address} ({why}); is it running, and is "
                             "the address right?") from None
