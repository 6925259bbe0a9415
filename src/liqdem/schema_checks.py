"""The schema validator's checks, one per rule of ``data_schema/schema.json``: a value's type, an
attribute's format, a dimension, a variable (dims, dtype, units, finiteness), the contact pairs, the
particle and snapshot ids. Each check returns a list of sentences, one per violation (empty: valid);
:func:`liqdem.schema.validate_dataset` runs them for a file's kind.
"""

from __future__ import annotations

import json
from datetime import datetime
from typing import Any

import numpy as np

def major_version(version: str) -> int | None:
    parts = str(version).split(".")
    if len(parts) != 3 or not all(p.isdigit() for p in parts):
        return None
    return int(parts[0])


def type_name(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of {value.dtype} with shape {value.shape}"
    if isinstance(value, (list, tuple)):
        return f"a {type(value).__name__} of {len(value)} values"
    if isinstance(value, (bool, np.bool_)):
        return "a boolean"
    if isinstance(value, (int, np.integer)):
        return f"an integer ({value!r})"
    if isinstance(value, (float, np.floating)):
        return f"a float ({value!r})"
    if isinstance(value, str):
        return f"a string ({value[:40]!r})"
    return f"a {type(value).__name__}"


def type_ok(value: Any, expected: str) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if expected == "str":
        return isinstance(value, str)
    if expected == "int":
        return isinstance(value, (int, np.integer))
    if expected == "float":  # an integer is an acceptable real number
        return isinstance(value, (int, float, np.integer, np.floating))
    raise ValueError(f"schema error: unknown attribute type {expected!r}")


def condition_holds(cond: dict | None, attrs: dict) -> bool:
    return cond is not None and attrs.get(cond["attr"]) == cond["equals"]


def is_required(entry: dict, attrs: dict) -> bool:
    return bool(entry.get("required")) or condition_holds(entry.get("required_when"), attrs)


def why_required(entry: dict) -> str:
    cond = entry.get("required_when")
    if entry.get("required") or cond is None:
        return "required"
    return f"required when {cond['attr']} == {cond['equals']!r}"


def check_format(name: str, value: str, fmt: str | None) -> list[str]:
    if fmt == "json":
        try:
            parsed = json.loads(value)
        except (TypeError, ValueError) as exc:
            return [f"Global attribute '{name}' must be a JSON object but does not parse "
                    f"as JSON ({exc})."]
        if not isinstance(parsed, dict):
            return [f"Global attribute '{name}' must be a JSON object but parses as a JSON "
                    f"{type(parsed).__name__}."]
    elif fmt == "iso8601":
        try:
            datetime.fromisoformat(value)
        except ValueError:
            return [f"Global attribute '{name}' must be an ISO 8601 date-time but is {value!r}."]
    elif fmt == "semver":
        if major_version(value) is None:
            return [f"Global attribute '{name}' must be a version MAJOR.MINOR.PATCH but "
                    f"is {value!r}."]
    return []


# --------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------

def check_dims(spec: dict, ds) -> list[str]:
    out = []
    for d in spec["dims"]:
        name = d["name"]
        if name not in ds.sizes:
            continue
        size = ds.sizes[name]
        if d.get("length") is not None and size != d["length"]:
            out.append(f"Dimension '{name}' must have length {d['length']} but has length {size}.")
        ref = d.get("length_attr")
        if ref and ref in ds.attrs and type_ok(ds.attrs[ref], "int") and size != ds.attrs[ref]:
            out.append(f"Dimension '{name}' has length {size} but attribute '{ref}' is "
                       f"{ds.attrs[ref]}; they must be equal.")
    return out


def check_variable(v: dict, var, required: bool, kind_dims: set) -> list[str]:
    name = v["name"]
    out = []
    if v["dims"] is None:  # any of the kind's dimensions (e.g. a campaign's grid)
        if not set(var.dims) <= kind_dims:
            out.append(f"Variable '{name}' has dims {tuple(var.dims)}; allowed are any of "
                       f"{', '.join(sorted(kind_dims))}.")
    elif tuple(var.dims) != tuple(v["dims"]):
        out.append(f"Variable '{name}' must have dims {tuple(v['dims'])} but has {tuple(var.dims)}.")
    if v["dtype"] == "str":                               # text: fixed-width or variable-length strings
        if var.dtype.kind not in "OUS":
            out.append(f"Variable '{name}' must hold text but has dtype {var.dtype}.")
    elif np.dtype(var.dtype) != np.dtype(v["dtype"]):
        out.append(f"Variable '{name}' must have dtype {v['dtype']} but has {var.dtype}.")
    if "standard_name" in v and var.attrs.get("standard_name", v["standard_name"]) != v["standard_name"]:
        out.append(f"Variable '{name}' has standard_name {var.attrs['standard_name']!r}; expected "
                   f"{v['standard_name']!r}.")
    units = var.attrs.get("units")
    if v["units"] is None:                                # a text variable: no units
        pass
    elif units is None:
        out.append(f"Variable '{name}' has no 'units' attribute; expected {v['units']!r}.")
    elif units != v["units"]:
        out.append(f"Variable '{name}' has units {units!r}; expected {v['units']!r}.")
    if required and var.dtype.kind == "f" and var.ndim > 0 and not v.get("nonfinite"):   # "nonfinite": when
        data = np.asarray(var.values)
        bad = ~np.isfinite(data)
        if bad.any():
            first = np.unravel_index(int(np.argmax(bad)), data.shape)
            dim0 = var.dims[0]
            label = f"record {first[0]}" if dim0 == "record" else f"{dim0} index {first[0]}"
            out.append(f"Variable '{name}' contains {int(bad.sum())} non-finite value(s); the "
                       f"first is {data[first]} at {label}.")
    return out


def check_pairs(ds) -> list[str]:
    if not all(n in ds.variables for n in ("pair_i", "pair_j")):
        return []
    i = np.asarray(ds["pair_i"].values, dtype=np.int64)
    j = np.asarray(ds["pair_j"].values, dtype=np.int64)
    if i.shape != j.shape or i.ndim != 1:
        return []
    out = []
    n = ds.attrs.get("n_particles")
    if (i >= j).any():
        k = int(np.argmax(i >= j))
        out.append(f"Variables 'pair_i'/'pair_j' must satisfy i < j but pair {k} is "
                   f"({i[k]}, {j[k]}).")
    if i.size > 1:
        key_bad = (i[1:] < i[:-1]) | ((i[1:] == i[:-1]) & (j[1:] < j[:-1]))
        if key_bad.any():
            k = int(np.argmax(key_bad)) + 1
            out.append(f"Variables 'pair_i'/'pair_j' must be sorted by i then j but pair {k} "
                       f"({i[k]}, {j[k]}) follows ({i[k - 1]}, {j[k - 1]}).")
    out.extend(check_ids(("pair_i", i), ("pair_j", j), n=n))
    return out


def check_ids(*named, n) -> list[str]:
    if n is None or not type_ok(n, "int"):
        return []
    out = []
    for name, ids in named:
        bad = (ids < 0) | (ids >= n)
        if bad.any():
            k = int(np.argmax(bad))
            out.append(f"Variable '{name}' holds particle id {ids[k]} at index {k}, outside "
                       f"[0, n_particles={n}).")
    return out


def check_snapshots(ds) -> list[str]:
    names = ("snapshot_offset", "snapshot_record", "contact_snapshot", "contact_i", "contact_j")
    if not all(n in ds.variables for n in names):
        return []
    off = np.asarray(ds["snapshot_offset"].values, dtype=np.int64)
    rec = np.asarray(ds["snapshot_record"].values, dtype=np.int64)
    which = np.asarray(ds["contact_snapshot"].values, dtype=np.int64)
    n_contact = which.size
    out = []
    if off.ndim != 1 or which.ndim != 1:
        return out
    if off.size and (off[0] != 0 or (np.diff(off) < 0).any() or off[-1] > n_contact):
        out.append(f"Variable 'snapshot_offset' must start at 0, be non-decreasing and not "
                   f"exceed len(snapshot_contact)={n_contact}; found {off.tolist()[:8]}.")
    elif off.size:
        expected = np.repeat(np.arange(off.size), np.diff(np.append(off, n_contact)))
        if not np.array_equal(expected, which):
            out.append("Variable 'contact_snapshot' disagrees with 'snapshot_offset' (CSR layout).")
    if off.size == 0 and n_contact:
        out.append(f"Dimension 'snapshot_contact' has {n_contact} rows but there is no snapshot.")
    n_rec = ds.sizes.get("record")
    if n_rec is not None and ((rec < 0) | (rec >= n_rec)).any():
        out.append(f"Variable 'snapshot_record' must index 'record' (0..{n_rec - 1}); found "
                   f"{rec.tolist()[:8]}.")
    i = np.asarray(ds["contact_i"].values, dtype=np.int64)
    j = np.asarray(ds["contact_j"].values, dtype=np.int64)
    out.extend(check_ids(("contact_i", i), ("contact_j", j), n=ds.attrs.get("n_particles")))
    return out


def check_snapshot_particles(ds) -> list[str]:
    if "snapshot_position" not in ds.variables:
        return []
    if "snapshot_offset" not in ds.variables:
        return ["Variable 'snapshot_position' is present but the snapshots it belongs to are not "
                "(group 'snapshots' is missing)."]
    return []
