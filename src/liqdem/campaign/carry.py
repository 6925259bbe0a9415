"""Carrying a campaign's finished cases over from a combined file, for a machine without the case folders.

A campaign resumes from its case folders (``OUT/cases/<key>/``); a fresh clone has none, only the committed
combined file (e.g. ``book/data/beyond/<name>.nc``).  ``liqdem campaign SPEC --carry-from FILE`` reads that
file: each grid point done there (status 0) and with no finished case folder here counts as done, is not run
again, and its cells (every variable of the combined file along the grid) are copied into the new combined
file as they are, bit for bit.  A cell is carried only while it is still the spec's configuration: where the
file stores the case's ``config_digest`` (files combined since schema 1.6.0) and today's configuration of that
grid point has another (a default changed since), the cell is not carried and the case runs anew.  The new
file names what it carried in its ``carried_from`` attribute (the file's commit, creation time and the keys,
the keys it could not check for want of a stored digest, and that file's own ``carried_from`` where it had
one) and the carried cases' commits in ``source_commits``.

Public: :func:`load_carry`, :func:`carried_cells`, :func:`carry_into`, :class:`Carry`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from ..params import ParameterError
from .combine import CombineWarning, case_digest
from .spec import GRID_DEFAULTS, CampaignSpec


@dataclass(frozen=True)
class Carry:
    """A combined file to carry finished cases from: ``ds`` (loaded), its ``path`` and ``done``, the keys of
    the spec's grid points done in it, each with its index tuple into ``ds`` over the spec's grid names;
    ``unchecked``: those of them whose configuration the file does not record (no ``config_digest``);
    ``stale``: the points done there with another configuration than today's (not carried)."""
    path: Path
    ds: xr.Dataset
    done: dict = field(default_factory=dict)
    unchecked: frozenset = frozenset()
    stale: tuple = ()


def load_carry(path, spec: CampaignSpec) -> Carry:
    """Read the combined file ``path`` for ``spec``; refused (:class:`~liqdem.params.ParameterError`, naming
    ``--carry-from``) unless it is a valid campaign file of the same name, overrides and grid names (its grid
    values may be fewer or more: only the points of the spec's grid are carried)."""
    from ..schema import open_checked
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"--carry-from {path}: no such file")
    ds, problems = open_checked(path, "campaign")
    if ds is None or problems:
        raise ParameterError(f"--carry-from {path}: not a valid campaign file ({'; '.join(problems)[:300]})")
    ds = ds.load()
    try:
        made = json.loads(ds.attrs.get("campaign_spec", ""))
    except ValueError:
        made = {}
    names = list(spec.grid) or ["test"]
    if made.get("name") != spec.name:
        raise ParameterError(f"--carry-from {path}: combined from campaign {made.get('name')!r}, not {spec.name!r}")
    if _canonical(made.get("overrides", {})) != _canonical(spec.overrides):
        raise ParameterError(f"--carry-from {path}: its overrides {made.get('overrides', {})} differ from the "
                             f"spec's {spec.overrides}, so its cases are another configuration")
    if sorted(made.get("grid", {}) or ["test"]) != sorted(names):
        raise ParameterError(f"--carry-from {path}: its grid names {sorted(made.get('grid', {}))} differ from "
                             f"the spec's {sorted(names)}")
    done, unchecked, stale = {}, set(), []
    status = ds["status"].transpose(*names).values
    digests = ds["config_digest"].transpose(*names).values if "config_digest" in ds else None
    for pt in spec.cases():
        idx = _index(ds, names, pt)
        if idx is None or int(status[idx]) != 0:
            continue
        key = spec.key(pt)
        stored = str(digests[idx]) if digests is not None else ""
        if stored and stored != case_digest(spec, pt):
            stale.append(key)
            continue
        done[key] = idx
        if not stored:
            unchecked.add(key)
    if stale:
        import warnings
        warnings.warn(f"--carry-from {path}: {len(stale)} finished case(s) there hold another configuration than "
                      f"the spec's today (a default changed since) and are not carried; they run anew: "
                      f"{', '.join(sorted(stale)[:5])}{' ...' if len(stale) > 5 else ''}", CombineWarning,
                      stacklevel=2)
    return Carry(path=path, ds=ds, done=done, unchecked=frozenset(unchecked), stale=tuple(sorted(stale)))


def carried_cells(carry: Carry | None, keys) -> dict:
    """{key: index into the carried file} of those ``keys`` the file has done (all of them: None → {})."""
    if carry is None:
        return {}
    return {k: carry.done[k] for k in keys if k in carry.done}


def carry_into(out: xr.Dataset, spec: CampaignSpec, carry: Carry, keys) -> xr.Dataset:
    """``out`` (a combined Dataset of ``spec``) with the cells of the grid points ``keys`` copied from the
    carried file: every variable both have along the grid names (the carried file's values, dtype kept),
    then the ``carried_from`` and ``source_commits`` attributes.  A variable the carried file lacks (an
    older schema) stays as ``out`` has it (NaN)."""
    names = list(spec.grid) or ["test"]
    coords = {n: list(spec.grid.get(n, (GRID_DEFAULTS[n],))) for n in names}
    points = {spec.key(pt): pt for pt in spec.cases()}
    keys = [k for k in keys if k in carry.done]
    if not keys:
        return out
    src = carry.ds
    for v in out.data_vars:
        if v not in src.data_vars or not set(names) <= set(out[v].dims):
            continue
        extra = [d for d in out[v].dims if d not in names]
        a = out[v].transpose(*names, *extra).values.copy()
        b = src[v].transpose(*names, *extra).values
        if a.dtype == object:                    # text: Python str, as combine writes it
            b = b.astype(str).astype(object)
        if a.shape[len(names):] != b.shape[len(names):]:
            raise ParameterError(f"--carry-from {carry.path}: variable {v} has shape {b.shape[len(names):]} "
                                 f"beyond the grid, here {a.shape[len(names):]}")
        for k in keys:
            a[tuple(coords[n].index(points[k][n]) for n in names)] = b[carry.done[k]]
        out[v] = (tuple(names) + tuple(extra), a, out[v].attrs)
    commits = {c.strip() for c in out.attrs.get("source_commits", "").split(",") if c.strip()}
    commits |= {c.strip() for c in src.attrs.get("source_commits", "").split(",") if c.strip()}
    if commits:
        out.attrs["source_commits"] = ", ".join(sorted(commits))
    record = {"file": carry.path.name, "git_commit": src.attrs.get("git_commit"),
              "created": src.attrs.get("created"), "keys": sorted(keys),
              "unchecked_keys": sorted(k for k in keys if k in carry.unchecked)}
    if src.attrs.get("carried_from"):            # that file carried cases too: keep its record inside
        record["its_carried_from"] = json.loads(src.attrs["carried_from"])
    out.attrs["carried_from"] = json.dumps(record)
    return out


def _index(ds: xr.Dataset, names, pt) -> tuple | None:
    """The index tuple of grid point ``pt`` in ``ds`` over ``names``; None if a value is not on its axis."""
    idx = []
    for n in names:
        vals = list(ds[n].values)
        want = pt[n]
        hit = [i for i, x in enumerate(vals) if _same(x, want)]
        if not hit:
            return None
        idx.append(hit[0])
    return tuple(idx)


def _same(a, b) -> bool:
    if isinstance(b, (int, float, np.integer, np.floating)) and not isinstance(b, bool):
        try:
            return float(a) == float(b)
        except (TypeError, ValueError):
            return False
    return str(a) == str(b)


def _canonical(d) -> str:
    return json.dumps(d, sort_keys=True, default=str)
