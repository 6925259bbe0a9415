"""Schema-checked, atomic NetCDF input/output for liqdem files.

:func:`write_dataset` fills in units/long names from the schema and the
provenance attributes, validates, and only then writes — to a temporary file
in the target directory that is fsync'ed and atomically renamed over the
target, so a reader never sees a half-written file and a failed write leaves
an existing file untouched.  :func:`read_dataset` loads a file into memory and
validates it.  :func:`provenance` gives the provenance attributes for reuse.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import functools
import hashlib
import os
import platform
import re
import shutil
import signal
import subprocess
import threading
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .schema import DIGEST_KINDS, SCHEMA_VERSION, SchemaError, annotate, content_digest, open_checked, validate_dataset

__all__ = ["DiskFullError", "git_commit", "provenance", "read_dataset", "remove_stale_temps", "write_dataset"]

#: Compression applied to every non-empty numeric array variable.
COMPRESSION = {"zlib": True, "complevel": 4, "shuffle": True}


def git_commit(where: str | os.PathLike | None = None) -> str:
    """Commit hash of the git checkout containing ``where`` (default: liqdem's source).

    Asked once per process and directory (for liqdem's own checkout when this module is imported), so a
    long run records the code it started with even if the checkout changes while it runs.  ``-dirty`` is appended when the checkout has uncommitted changes (tracked
    or untracked, honouring ``.gitignore``); ``"unknown"`` if it is not a git
    checkout, has no commit yet, or git is unavailable.
    """
    return _git_commit(str(Path(where).resolve() if where is not None else Path(__file__).resolve().parent))


@functools.lru_cache(maxsize=None)
def _git_commit(where: str) -> str:
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(where), *args], check=True, timeout=20,
                              capture_output=True, text=True).stdout.strip()

    try:
        head = git("rev-parse", "--verify", "HEAD")
        dirty = bool(git("status", "--porcelain"))
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{head}-dirty" if dirty else head


git_commit()  # at import, i.e. when the process starts: the code that runs is the code of this commit


@functools.lru_cache(maxsize=None)
def source_diff() -> str:
    """The uncommitted changes of liqdem's checkout, as ``git diff HEAD`` followed by the untracked files'
    names (``git status --porcelain``), "" for a clean or unknown checkout.  Read once per process, with
    :func:`git_commit`."""
    if not git_commit().endswith("-dirty"):
        return ""
    where = str(Path(__file__).resolve().parent)
    try:
        run = (lambda *a: subprocess.run(["git", "-C", where, *a], check=True, timeout=60, capture_output=True,
                                         text=True).stdout)
        return run("diff", "HEAD") + "\n# git status --porcelain\n" + run("status", "--porcelain")
    except (OSError, subprocess.SubprocessError):
        return ""


def source_diff_sha256() -> str:
    """SHA-256 of :func:`source_diff` (first 16 hex digits), "" for a clean checkout."""
    d = source_diff()
    return hashlib.sha256(d.encode()).hexdigest()[:16] if d else ""


def portable_path(path: str | os.PathLike) -> str:
    """A path as a record of how a file was made can keep it on any machine: relative to the liqdem
    checkout it lies in (``bench/packings``, ``src/liqdem/studies/sliding_check.py``; found by the
    ``src/liqdem`` or ``bench`` folder in it, whichever clone it was), relative to the working folder
    if under it, else its last component behind ``…/``. Text that is not an absolute path is returned as it is."""
    text = os.fspath(path)
    if not os.path.isabs(text):
        return text
    parts = Path(text).parts
    for anchor in (("src", "liqdem"), ("bench",), ("book",), ("data",), ("tests",)):
        for i in range(len(parts) - len(anchor), 0, -1):
            if tuple(parts[i:i + len(anchor)]) == anchor:
                return Path(*parts[i:]).as_posix()
    try:
        return Path(text).relative_to(Path.cwd()).as_posix()
    except ValueError:
        return f"…/{Path(text).name}"


def portable_command(argv) -> str:
    """A command line (``sys.argv``-like) with every absolute path made :func:`portable_path`, for the
    provenance of a result file."""
    return " ".join(portable_path(a) for a in argv)


def provenance() -> dict[str, str]:
    """Provenance attributes of a file written now by this liqdem.

    Keys: ``schema_version``, ``liqdem_version``, ``git_commit`` (see
    :func:`git_commit`), ``created`` (UTC, ISO 8601, whole seconds) and ``compute_target``
    (:func:`compute_target`).
    """
    out = {
        "schema_version": SCHEMA_VERSION,
        "liqdem_version": __version__,
        "git_commit": git_commit(),
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "compute_target": compute_target(),
    }
    if source_diff_sha256():         # a dirty checkout: which changes (the campaign keeps the diff itself)
        out["git_diff_sha256"] = source_diff_sha256()
    return out


def blas_core() -> str:
    """The kernel set numpy's bundled OpenBLAS runs with (e.g. ``Haswell``), ``unknown`` if not found."""
    libs = Path(np.__file__).resolve().parent.parent / "numpy.libs"
    for lib in sorted(libs.glob("lib*openblas*.so*")):
        try:
            handle = ctypes.CDLL(str(lib))
        except OSError:
            continue
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename", "openblas_get_corename64_",
                     "openblas_get_corename"):
            fn = getattr(handle, name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return fn().decode()
    return "unknown"


@functools.cache
def compute_target() -> str:
    """What the bits of a file written here depend on beyond its inputs, as one line: the machine
    architecture, the CPU numba compiled the kernels for, OpenBLAS's kernel set and the C library
    (whose ``pow``/``log`` the masses and strains use), e.g.
    ``x86_64; numba znver3; OpenBLAS Haswell; glibc 2.36``.  Files whose targets agree in all but
    the numba CPU and the OpenBLAS kernel set carry the same bits (the kernels are compiled without
    fast-math, so the CPU's vector width and FMA units do not change a result: checked between znver3 and
    znver5; no stored result goes through BLAS: ``tests/test_machine_bits.py``)."""
    from numba.core.codegen import CPUCodegen  # noqa: F401 (initialises LLVM's native target)
    import llvmlite.binding as ll
    libc = " ".join(platform.libc_ver()).strip() or "libc unknown"
    return f"{platform.machine()}; numba {ll.get_host_cpu_name()}; OpenBLAS {blas_core()}; {libc}"


def _encoding(ds: xr.Dataset) -> dict[str, dict]:
    enc: dict[str, dict] = {}
    for name, var in ds.variables.items():
        if var.dtype.kind not in "fiu":
            continue
        e: dict = {"_FillValue": None}  # store values verbatim, no masking on read
        if var.ndim > 0 and all(n > 0 for n in var.shape):
            e.update(COMPRESSION)
        enc[name] = e
    return enc


def _prepare(ds: xr.Dataset, kind: str) -> xr.Dataset:
    out = annotate(ds, kind)
    for var in out.variables.values():
        var.encoding = {}  # stale chunking/source info from a previous read must not leak
    out.attrs.setdefault("kind", kind)
    for key, value in provenance().items():
        out.attrs.setdefault(key, value)
    return out


def _fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory fds
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


class DiskFullError(OSError):
    """The device holding an output file ran out of space; the previous file is intact."""


FULL_BELOW = 1 << 20
"""Free bytes (1 MiB) below which a failed write is reported as a full disk: the netCDF/HDF5
libraries report ENOSPC only as a generic "HDF error"."""

_TMP = re.compile(r"\.tmp-?(\d+)$")


def _disk_full(exc: BaseException, directory: Path) -> bool:
    if isinstance(exc, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return True
    if not isinstance(exc, (OSError, RuntimeError)):
        return False
    try:
        return shutil.disk_usage(directory).free < FULL_BELOW
    except OSError:
        return False


_DEFERRING: list[list] = []
"""The Ctrl-Cs noted by the active :func:`interrupts_deferred` blocks (main thread only), innermost last."""


@contextlib.contextmanager
def interrupts_deferred():
    """Hold Ctrl-C (SIGINT) for a whole command: the first is noted and raised as KeyboardInterrupt at
    the next poll (:func:`raise_if_interrupted`: each decision of a test, each check of a preparation
    stage, the end of each write) or when the block ends; a second one raises at once.

    A KeyboardInterrupt raised at an arbitrary moment can land in a finaliser of xarray's file cache
    while it holds the HDF5 lock: the finaliser swallows it and the lock stays held, so the next write
    waits for ever (seen as a Ctrl-C that hangs in a checkpoint write).  Raised only at the polls, it
    never lands inside netCDF code.  Outside the main thread the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list = []

    def note(signum, frame):
        caught.append(signum)
        if len(caught) > 1:
            raise KeyboardInterrupt
        os.write(2, b"liqdem: interrupt noted, stopping at the next decision (Ctrl-C again to stop at once)\n")
    previous = signal.signal(signal.SIGINT, note)
    _DEFERRING.append(caught)
    try:
        yield
    finally:
        _DEFERRING.pop()
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C was noted by the innermost :func:`interrupts_deferred` block."""
    if _DEFERRING and _DEFERRING[-1]:
        raise KeyboardInterrupt


@contextlib.contextmanager
def interrupt_after_write():
    """Hold a Ctrl-C (SIGINT) that arrives inside the block until the block is done, then raise it.

    A KeyboardInterrupt raised inside the HDF5 library's locked region can leave its lock held and
    the process hanging in the clean-up; deferred to the end of the write, the file is either complete
    and renamed or removed, and the interrupt ends the run at once.  Outside the main thread (a worker)
    the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if _DEFERRING:                    # a command holds Ctrl-C already: go on to its next poll
        yield
        raise_if_interrupted()
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


def write_atomic(ds: xr.Dataset, path: str | os.PathLike, encoding: dict | None = None) -> Path:
    """Write ``ds`` to ``path`` without validation, atomically: ``<path>.tmp-<pid>`` in the same
    directory, fsync, ``os.replace``.  On any error the temporary file is removed and an existing
    ``path`` is left untouched; a full disk raises :class:`DiskFullError` saying so.  A Ctrl-C during
    the write takes effect when it is done (:func:`interrupt_after_write`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with interrupt_after_write():
        return _write_atomic(ds, path, encoding)


def _write_atomic(ds: xr.Dataset, path: Path, encoding: dict | None) -> Path:
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        full = _disk_full(exc, path.parent)  # before the partial temporary file frees its space
        try:
            tmp.unlink()
        except FileNotFoundError:
            pass
        if full:
            kept = f"; the previous {path.name} is intact" if path.exists() else ""
            raise DiskFullError(errno.ENOSPC, f"no space left on the device of {path.parent} while writing "
                                              f"{path.name}{kept}") from exc
        raise
    _fsync_dir(path.parent)
    return path


def remove_stale_temps(directory: str | os.PathLike) -> list[Path]:
    """Delete the temporary files (``*.tmp-<pid>``) that processes no longer running left in ``directory``.

    Such files are what a killed write leaves behind; a file of a process that is still running (a
    write in progress) is kept.  Returns the files removed.
    """
    removed = []
    try:
        entries = list(Path(directory).iterdir())
    except OSError:
        return removed
    for f in entries:
        m = _TMP.search(f.name)
        if not m or not f.is_file() or _alive(int(m.group(1))):
            continue
        try:
            f.unlink()
            removed.append(f)
        except OSError:
            pass
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True  # someone else's process, or not a pid we can ask about: leave its file
    return True


def write_dataset(ds: xr.Dataset, path: str | os.PathLike, kind: str) -> xr.Dataset:
    """Validate ``ds`` as a ``kind`` file and write it atomically to ``path``.

    Steps: fill ``units``/``long_name`` from the schema (existing ``units``
    are kept and checked), set ``kind`` and the provenance attributes where
    missing, validate (raise :class:`SchemaError` listing every violation;
    nothing is written), write with the netCDF4 engine (zlib level 4 +
    shuffle for numeric arrays, no fill values) to
    ``<path>.tmp-<pid>`` in the same directory, fsync, and ``os.replace``
    it onto ``path``.  On any error the temporary file is removed and an
    existing ``path`` is left untouched.

    Returns the dataset exactly as written (with the added attributes).
    """
    path = Path(path)
    out = _prepare(ds, kind)
    if kind in DIGEST_KINDS:
        out.attrs["content_digest"] = content_digest(out)
    violations = validate_dataset(out, kind)
    if violations:
        raise SchemaError(violations, str(path))
    write_atomic(out, path, encoding=_encoding(out))
    return out


def read_dataset(path: str | os.PathLike, kind: str | None = None) -> xr.Dataset:
    """Load a liqdem NetCDF file fully into memory (file closed) and validate it.

    ``kind`` defaults to the file's ``kind`` attribute.  Raises
    :class:`FileNotFoundError` if ``path`` does not exist and
    :class:`SchemaError` (with ``.violations``) if it is unreadable or invalid.
    Values are returned exactly as stored (no CF time decoding, no masking).
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist")
    ds, violations = open_checked(path, kind)
    if violations:
        raise SchemaError(violations, str(path))
    return ds

