"""The YADE side of the sliding-fraction check (:mod:`liqdem.studies.sliding_check`): the command line of
``bench/sliding_yade.py``, running it on one thread, and reading its output file (raw arrays: forces N,
stresses Pa, cell edges m; the records are made from them by ``sliding_check.yade_records``)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[3]
PACK = REPO / "bench" / "packings" / "pack_2000.txt.gz"
YADE_SCRIPT = REPO / "bench" / "sliding_yade.py"


def yade_version() -> str | None:
    """The installed YADE package version (dpkg), or None."""
    try:
        v = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "yade"], capture_output=True, text=True, timeout=30)
        return v.stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        return None


def yade_command(out, mu: float, damping: float, dt: float, erate: float, relax_steps: int, record_steps,
                 drained=None, rolling=None, pack=PACK) -> list[str]:
    """The command line of ``bench/sliding_yade.py`` (one thread) writing ``out`` (.npz): friction ``mu``,
    local damping ``damping``, step ``dt`` (s), axial rate ``erate`` (s-1), ``relax_steps`` at a fixed cell,
    records at the cumulative shear steps ``record_steps``; ``drained`` None (constant volume) or
    (lateral stress Pa, servo gain s-1, rate cap s-1); ``rolling`` None (no moment) or (J_n, μ_r, lever
    reading "contact_radius" or "radius", steps between the updates of the springs)."""
    cmd = ["yade", "-n", "-x", "-j1", str(YADE_SCRIPT), str(pack), str(out), repr(float(mu)), repr(float(damping)),
           repr(float(dt)), repr(float(erate)), str(int(relax_steps)), ",".join(str(int(k)) for k in record_steps)]
    if drained is not None:
        cmd.append("drained:" + ":".join(repr(float(v)) for v in drained))
    if rolling is not None:
        jn, mur, lever, every = rolling
        cmd.append(f"rolling:{float(jn)!r}:{float(mur)!r}:{lever}:{int(every)}")
    return cmd


def read_npz(path) -> dict[str, np.ndarray]:
    """The arrays of a ``bench/sliding_yade.py`` output (see its header)."""
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def run(cmd, timeout: float = 3600.0) -> dict[str, np.ndarray] | None:
    """Run a :func:`yade_command` (its output path replaced by a temporary file); its arrays, or None when
    ``yade`` is not on PATH.  Raises RuntimeError when YADE fails."""
    if shutil.which("yade") is None:
        return None
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "yade.npz"
        cmd = list(cmd[:6]) + [str(out)] + list(cmd[7:])
        env = dict(os.environ, OMP_NUM_THREADS="1")
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=d)
        if r.returncode != 0 or not out.exists():
            raise RuntimeError(f"yade failed (rc {r.returncode}): {r.stdout[-2000:]} {r.stderr[-2000:]}")
        return read_npz(out)
