"""The versioned schema of liqdem's NetCDF files, and a validator for it.

The canonical, machine-readable schema is ``data_schema/schema.json`` in the
source tree (``data_schema/README.md`` is its rendered, human-readable page).
Six kinds of file exist:

``history``
    the time history of one element test (dimension ``record``);
``sample``
    a packing plus everything needed to restart it bit-for-bit;
``checkpoint``
    a test in progress: a ``sample`` plus the records so far and the run's identity (one file);
``campaign``
    the combined summaries of a campaign on its grid;
``ensemble``
    a compact file of the book's *Beyond the paper* chapter;
``derived``
    a small file a studies module derives from campaigns' case histories (the critical-state end states).

A kind may ``extend`` another (it has all of that kind's dimensions, variables and attributes,
its own entries of the same name replacing them); a variable whose ``dims`` are ``null`` may use
any of the kind's dimensions; ``numeric_variables_need_units`` asks for a ``units`` attribute on
every numeric variable, listed or not; ``missing_as_nan`` lets float variables hold NaN (a missing
value) where other kinds require finite values.

All quantities are SI (units are CF/udunits strings on each variable), stresses
and strains are compression positive.

Public API: :func:`load_schema`, :data:`SCHEMA_VERSION`,
:func:`validate_dataset`, :func:`validate_file`, :func:`annotate`,
:class:`SchemaError`.  Every validation function returns a list of
human-readable sentences, one per violation; an empty list means valid.
"""

from __future__ import annotations

import functools
import hashlib
import json
import re
from importlib import resources
from pathlib import Path

import numpy as np

from .schema_checks import (check_dims, check_format, check_pairs, check_snapshot_particles, check_snapshots,
                            check_variable, is_required, major_version, type_name, type_ok, why_required)

__all__ = [
    "SCHEMA_VERSION",
    "SchemaError",
    "annotate",
    "kind_spec",
    "kinds",
    "load_schema",
    "schema_path",
    "validate_dataset",
    "validate_file",
]


class SchemaError(ValueError):
    """A dataset or file does not follow the liqdem schema.

    ``violations`` holds the individual messages (also joined in ``str(err)``).
    """

    def __init__(self, violations: list[str] | str, path: str | None = None):
        if isinstance(violations, str):
            violations = [violations]
        self.violations = list(violations)
        self.path = path
        where = f" in {path}" if path else ""
        head = f"{len(self.violations)} schema violation(s){where}:"
        super().__init__("\n  - ".join([head, *self.violations]))


# --------------------------------------------------------------------------
# Loading the schema
# --------------------------------------------------------------------------

def schema_path() -> Path:
    """Path of the schema JSON in use.

    Package data ``liqdem/_schema/schema.json`` wins if a build shipped it;
    otherwise the source tree's ``data_schema/schema.json`` (editable install).
    """
    try:
        packaged = resources.files("liqdem") / "_schema" / "schema.json"
        if packaged.is_file():
            return Path(str(packaged))
    except (ModuleNotFoundError, TypeError):  # pragma: no cover - odd installs
        pass
    repo_copy = Path(__file__).resolve().parents[2] / "data_schema" / "schema.json"
    if not repo_copy.is_file():
        raise FileNotFoundError(
            f"liqdem schema not found: looked for package data liqdem/_schema/schema.json "
            f"and for {repo_copy} (liqdem must be installed editable from its source tree)"
        )
    return repo_copy


@functools.lru_cache(maxsize=1)
def _cached_schema() -> str:
    return schema_path().read_text(encoding="utf-8")


def load_schema() -> dict:
    """Return the parsed schema (a fresh dict each call; safe to modify)."""
    return json.loads(_cached_schema())


SCHEMA_VERSION: str = load_schema()["schema_version"]


def kinds() -> list[str]:
    """Names of the file kinds the schema defines."""
    return sorted(load_schema()["kinds"])


def _merge(base: list[dict], own: list[dict]) -> list[dict]:
    names = {e["name"] for e in own}
    return [e for e in base if e["name"] not in names] + own


def kind_spec(kind: str, schema: dict | None = None) -> dict:
    """The specification of ``kind`` with what it ``extends`` merged in (own entries win by name)."""
    schema = load_schema() if schema is None else schema
    spec = dict(schema["kinds"][kind])
    parent = spec.pop("extends", None)
    if parent is None:
        return spec
    base = kind_spec(parent, schema)
    for key in ("dims", "variables", "attributes"):
        spec[key] = _merge(base.get(key, []), spec.get(key, []))
    spec["groups"] = {**base.get("groups", {}), **spec.get("groups", {})}
    return spec


# --------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------

def _check_attributes(spec: dict, attrs: dict) -> list[str]:
    out = []
    for a in spec["attributes"]:
        name = a["name"]
        if name not in attrs:
            if is_required(a, attrs):
                out.append(f"Global attribute '{name}' ({a['type']}) is missing; it is "
                           f"{why_required(a)}.")
            continue
        value = attrs[name]
        if not type_ok(value, a["type"]):
            out.append(f"Global attribute '{name}' must be of type {a['type']} but is "
                       f"{type_name(value)}.")
            continue
        if "allowed" in a and value not in a["allowed"]:
            out.append(f"Global attribute '{name}' is {value!r}; allowed values are "
                       f"{', '.join(repr(v) for v in a['allowed'])}.")
        out.extend(check_format(name, value, a.get("format")))
    version = attrs.get("schema_version")
    if isinstance(version, str) and major_version(version) is not None:
        if major_version(version) != major_version(SCHEMA_VERSION):
            out.append(f"Global attribute 'schema_version' is {version!r}, whose major version "
                       f"is incompatible with this liqdem's schema {SCHEMA_VERSION!r}.")
    return out


DIGEST_ATTRS = ("config", "controller_state", "protocol_state", "recorder_columns", "run_config", "sample_key")
"""Attributes a state's digest covers beside every data variable: what a resume or a reuse acts on."""
READ_LATER_ATTRS = ("test_id", "void_ratio", "preparation_converged", "preparation_key", "preparation_stages")
"""The attributes of a sample that a later step reads (a run's e0 and refusal of an unconverged sample, the
reuse of a sample by its key, the stages a history copies): covered by the digest too, from schema
:data:`READ_LATER_SINCE` on, so a changed one is found as damage instead of being trusted."""
READ_LATER_SINCE = (1, 4)


def _version(attrs) -> tuple[int, int] | None:
    parts = str(attrs.get("schema_version", "")).split(".")
    if len(parts) != 3 or not all(p.isdigit() for p in parts):
        return None
    return int(parts[0]), int(parts[1])


def digest_attrs(ds) -> tuple[str, ...]:
    """The attributes the ``content_digest`` of ``ds`` covers: :data:`DIGEST_ATTRS`, and
    :data:`READ_LATER_ATTRS` for a file of schema 1.4.0 or later (or a Dataset not yet written)."""
    v = _version(ds.attrs)
    return DIGEST_ATTRS + READ_LATER_ATTRS if v is None or v >= READ_LATER_SINCE else DIGEST_ATTRS
DIGEST_KINDS = ("sample", "checkpoint")
"""File kinds that carry ``content_digest`` (the states a run continues from)."""


def content_digest(ds, attrs=None) -> str:
    """SHA-256 (first 20 hex digits) of a Dataset's state: every data variable (name, dtype, shape, bytes)
    and the attributes ``attrs`` (default :func:`digest_attrs`; as text, "" where absent).  Provenance attributes are left out, so the
    same state written twice has the same digest; one changed value anywhere in the data changes it."""
    attrs = digest_attrs(ds) if attrs is None else attrs
    h = hashlib.sha256()
    for name in sorted(ds.data_vars):
        a = np.ascontiguousarray(ds[name].values)
        h.update(f"{name}:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes())
    for k in attrs:
        h.update(str(ds.attrs.get(k, "")).encode())
    return h.hexdigest()[:20]



def validate_dataset(ds, kind: str | None = None) -> list[str]:
    """Check an :class:`xarray.Dataset` against the schema of ``kind``.

    ``kind`` defaults to ``ds.attrs['kind']``.  Returns one sentence per
    violation (missing/wrongly shaped/typed variables, units, attributes,
    disallowed values, non-JSON ``config``, non-finite values in required
    float variables, schema major version mismatch, dimension lengths,
    neighbour-list and snapshot layout); an empty list means the dataset is
    valid.  Variables, dims and attributes not in the schema are allowed.
    """
    schema = load_schema()
    attrs = dict(ds.attrs)
    if kind is None:
        kind = attrs.get("kind")
        if kind is None:
            return [_kindless(attrs, sorted(schema["kinds"]))]
    if not isinstance(kind, str) or kind not in schema["kinds"]:
        return [f"Unknown file kind {kind!r}; the schema defines "
                f"{', '.join(sorted(schema['kinds']))}."]
    spec = kind_spec(kind, schema)
    kind_dims = {d["name"] for d in spec["dims"]}
    out: list[str] = []
    if "kind" in attrs and attrs["kind"] != kind:
        out.append(f"Global attribute 'kind' is {attrs['kind']!r} but the dataset is being "
                   f"validated as {kind!r}.")
    out.extend(_check_attributes(spec, attrs))
    out.extend(check_dims(spec, ds))
    if kind in DIGEST_KINDS and "content_digest" in attrs and attrs["content_digest"] != content_digest(ds):
        out.append("Its data differ from what was written (the content_digest attribute does not match the "
                   "stored state): the file was changed or damaged after it was written.")

    groups_present = {v["group"] for v in spec["variables"]
                      if v.get("group") and v["name"] in ds.variables}
    for v in spec["variables"]:
        name = v["name"]
        required = is_required(v, attrs)
        if name not in ds.variables:
            if required:
                out.append(f"Variable '{name}' {tuple(v['dims'])} is missing; it is "
                           f"{why_required(v)}.")
            elif v.get("group") in groups_present:
                out.append(f"Variable '{name}' is missing; it belongs to the optional group "
                           f"'{v['group']}', which is all-or-nothing.")
            continue
        finite = required and not spec.get("missing_as_nan")
        out.extend(check_variable(v, ds.variables[name], finite, kind_dims))
    if spec.get("numeric_variables_need_units"):
        for name, var in ds.variables.items():
            if var.dtype.kind in "fiu" and "units" not in var.attrs:
                out.append(f"Variable '{name}' has no 'units' attribute; every numeric variable of a "
                           f"{kind} file needs one.")

    if kind in ("sample", "checkpoint"):
        out.extend(check_pairs(ds))
    if kind in ("history", "checkpoint"):
        out.extend(check_snapshots(ds))
        out.extend(check_snapshot_particles(ds))
    return out


LEGACY = {  # files liqdem wrote before their kind existed: (attribute, start of its value, what it is)
    "campaign": ("note", "combined campaign file", "a combined campaign file"),
    "ensemble": ("note", "compact file for the book", "a compact ensemble file"),
    "partial": ("snap_records", "", "the records half of an older liqdem's two-file checkpoint (.partial.nc)"),
}


def _kindless(attrs: dict, known: list[str]) -> str:
    """The message for a file without ``kind``: what it looks like, if an older liqdem wrote it."""
    for kind, (attr, start, what) in LEGACY.items():
        value = attrs.get(attr)
        if isinstance(value, str) and value.startswith(start):
            redo = ("liqdem resumes only one-file checkpoints (<out>.ckpt.nc): rerun the test"
                    if kind == "partial" else f"write it again with this liqdem to get kind {kind!r}")
            return f"Global attribute 'kind' is missing: this is {what} written before schema 1.1.0; {redo}."
    return ("Global attribute 'kind' is missing, so the file kind is unknown "
            f"(expected one of {', '.join(known)}).")


def _open_message(path: Path, exc: Exception) -> str:
    why = " ".join(f"{type(exc).__name__}: {exc}".split())  # one line, whatever the library said
    tmp = re.search(r"\.tmp-(\d+)$", path.name)
    if tmp:
        return (f"{path} could not be read as NetCDF: it is the temporary file of a write that did not "
                f"finish (process {tmp.group(1)}), not a result ({why}).")
    return (f"{path} could not be read as NetCDF: it is not a NetCDF file, or it is "
            f"truncated or corrupt ({why}).")


def open_checked(path, kind: str | None = None):
    """Open ``path`` into memory and validate it: returns ``(dataset or None, violations)``.

    Used by :func:`validate_file` and :func:`liqdem.ncio.read_dataset`; an
    unreadable file gives ``(None, [one message])``.
    """
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        return None, [f"{path} does not exist or is not a regular file."]
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_times=False,
                             decode_timedelta=False, mask_and_scale=False) as raw:
            ds = raw.load()
    except Exception as exc:  # noqa: BLE001 - netCDF4/HDF5 raise many types (AttributeError for a bad checksum)
        return None, [_open_message(path, exc)]
    return ds, validate_dataset(ds, kind) + _digest_missing(ds, kind)


DIGEST_SINCE = (1, 3)
"""Schema version from which every sample and checkpoint is written with ``content_digest``."""


def _digest_missing(ds, kind: str | None) -> list[str]:
    """A file that says it was written by schema 1.3.0 or later, of a kind that carries a digest, but has
    none: its digest was removed, so the damage check it carries cannot run.  (Checked on files only: a
    state built in memory gets its digest when it is written.)"""
    kind = kind or ds.attrs.get("kind")
    version = str(ds.attrs.get("schema_version", ""))
    parts = version.split(".")
    if kind not in DIGEST_KINDS or "content_digest" in ds.attrs or len(parts) != 3 \
            or not all(p.isdigit() for p in parts) or tuple(int(p) for p in parts[:2]) < DIGEST_SINCE:
        return []
    return [f"Global attribute 'content_digest' is missing although the file says schema {version}, which "
            f"writes it on every {kind}: it was removed after the file was written, so the file cannot be "
            "checked for damage."]


def validate_file(path, kind: str | None = None) -> list[str]:
    """Validate a NetCDF file on disk; see :func:`validate_dataset`.

    A missing file, a file that is not NetCDF or is truncated, and an unknown
    kind each give a single message instead of an exception.
    """
    return open_checked(path, kind)[1]


# --------------------------------------------------------------------------
# Annotation
# --------------------------------------------------------------------------

def annotate(ds, kind: str):
    """Return a shallow copy of ``ds`` with ``units``/``long_name`` (and, where the schema gives them,
    ``standard_name`` and the CF ``flag_masks``/``flag_meanings``) set from the schema.

    Only missing attributes are filled in: a ``units`` attribute that is
    already present is never overwritten (relabelling data would hide a unit
    error; the validator reports it instead).  Data are not copied.
    """
    schema = load_schema()
    if kind not in schema["kinds"]:
        raise SchemaError(f"Unknown file kind {kind!r}; the schema defines "
                          f"{', '.join(sorted(schema['kinds']))}.")
    out = ds.copy(deep=False)
    for v in kind_spec(kind, schema)["variables"]:
        if v["name"] in out.variables:
            attrs = out.variables[v["name"]].attrs
            if v["units"] is not None:                  # None: text, no units
                attrs.setdefault("units", v["units"])
            attrs.setdefault("long_name", v["long_name"])
            if "standard_name" in v:
                attrs.setdefault("standard_name", v["standard_name"])
            if "flag_masks" in v:
                attrs.setdefault("flag_masks", np.array(v["flag_masks"], dtype=v["dtype"]))
                attrs.setdefault("flag_meanings", v["flag_meanings"])
    return out
