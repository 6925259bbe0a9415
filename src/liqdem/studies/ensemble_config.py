"""The configuration a compact ensemble file records of its runs, and how it compares with today's default."""

from __future__ import annotations

import json

import xarray as xr

from ..ncio import provenance
from .ensemble_cases import MONOTONIC

CONFIG_ATTRS = ("boundary", "lever_arm", "rolling_radius", "rearrangement", "initial_solid_fraction", "dt_fraction")
"""The settings a compact file records (``config_<name>`` attributes, JSON lists of the values its runs
used, and ``config_mu_prep`` per sample), so the book can tell a file made with another configuration
than today's default (the time-step factor: files built before 2026-12-18 do not record it; they were
made at 0.2)."""


def file_provenance(files: dict) -> dict:
    """Which runs a compact file was made from: code versions, compute time, and the configuration
    (boundary, lever arm, μ_prep per sample, cloud, time-step factor) the runs used."""
    commits, walls, used = set(), 0.0, {k: set() for k in CONFIG_ATTRS}
    mu = {}
    for f in files.values():
        with xr.open_dataset(f) as h:
            commits.add(str(h.attrs.get("git_commit", "unknown")))
            walls += float(h.attrs.get("test_wall_s", 0.0)) + float(h.attrs.get("preparation_wall_s", 0.0))
            cfg = json.loads(h.attrs["config"])
            prep = cfg["preparation"]
            used["boundary"].add(prep.get("boundary", "periodic"))
            used["lever_arm"].add(cfg["material"]["rolling"]["lever_arm"])
            used["rolling_radius"].add(cfg["material"]["rolling"].get("radius", "ri_rj"))
            used["rearrangement"].add(prep.get("rearrangement", "steps"))
            used["initial_solid_fraction"].add(prep["initial_solid_fraction"])
            used["dt_fraction"].add(cfg["integration"]["dt_fraction"])
            sample = "UC1" if cfg["test_id"] == "UC1-cyclic" else cfg["test_id"]
            mu.setdefault(sample, set()).add(prep["mu_prep"])
    conf = {f"config_{k}": json.dumps(sorted(v)) for k, v in used.items()}
    conf["config_mu_prep"] = json.dumps({s: sorted(v) for s, v in sorted(mu.items())})
    return {"kind": "ensemble", "Conventions": "CF-1.8", "runs": len(files), "source_commits": ", ".join(sorted(commits)),
            "compute_s": walls, "note": "compact file for the book, built by liqdem.studies.ensemble.build", **conf,
            **provenance()}


CONFIG_BEFORE = {"rolling_radius": ["ri_rj"], "rearrangement": ["steps"]}
"""What a file made before it recorded a setting used: the only value the code then had."""


def default_config() -> tuple[dict, dict]:
    """({setting: [value]}, {sample: [μ_prep]}) of today's default cases (:func:`liqdem.presets.case`)."""
    from .. import presets
    cases = {s: presets.case(s, "quick") for s in MONOTONIC}
    c = cases["UC1"]
    settings = {"boundary": [c.preparation.boundary], "lever_arm": [c.material.rolling.lever_arm],
                "rolling_radius": [c.material.rolling.radius], "rearrangement": [c.preparation.rearrangement],
                "initial_solid_fraction": [c.preparation.initial_solid_fraction]}
    return settings, {s: [cases[s].preparation.mu_prep] for s in MONOTONIC}


def recorded_config(ds: xr.Dataset, key: str) -> list | None:
    """The values of setting ``key`` a compact file's runs used (its ``config_<key>`` attribute), the
    :data:`CONFIG_BEFORE` value for a file made before it recorded that setting, else None."""
    name = f"config_{key}"
    return json.loads(ds.attrs[name]) if name in ds.attrs else CONFIG_BEFORE.get(key)


UNRECORDED = "unrecorded"
"""The one difference :func:`default_mismatch` gives of a file made before the files recorded their
configuration (an earlier default)."""


def default_mismatch(ds: xr.Dataset) -> list[tuple] | None:
    """How the runs of a compact file differ from today's default configuration (boundary, rolling law,
    rearrangement, cloud and μ_prep of :func:`default_config`), or None if they do not: one
    ``(setting, sample, got, default)`` per difference, ``got`` and ``default`` lists of values; ``sample``
    is None but for ``"mu_prep"`` (one per sample that differs).  A file that does not record its
    configuration gives ``[(UNRECORDED, None, None, None)]``.  The time step is not compared: the committed
    files keep theirs on purpose (:data:`liqdem.presets.STUDY_DT_FRACTION`)."""
    if "config_boundary" not in ds.attrs:
        return [(UNRECORDED, None, None, None)]
    settings, mu = default_config()
    why = []
    for k, want in settings.items():
        got = recorded_config(ds, k)
        if got is not None and got != want:
            why.append((k, None, got, want))
    got_mu = json.loads(ds.attrs["config_mu_prep"])
    why += [("mu_prep", s, v, mu.get(s)) for s, v in got_mu.items() if s in mu and v != mu[s]]
    return why or None
