"""Combining a campaign: its cases' summaries on the grid, as one CF-style Dataset (schema kind ``campaign``).

:func:`combine` reads every case file (``OUT/cases/<key>/<test>.nc``) and every case's sample (the
measures of :data:`SAMPLE_VARS` and the shell profile, :func:`sample_measures`); the readers of a
combined file use :func:`done_values` and :func:`liquefied_n_l` to leave unfinished cases out.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import xarray as xr

from ..claims.responses import response_attrs, response_code
from ..params import ParameterError
from .spec import GRID_DEFAULTS, CampaignSpec, as_case, sample_file_of

SUMMARY_VARS = {  # name: (units, long_name)
    "void_ratio_before_shear": ("1", "void ratio before shear (e0)"),
    "void_ratio_interior_before_shear": ("1", "void ratio of the interior region before shear (walls only)"),
    "q_peak": ("Pa", "peak deviator stress"),
    "q_min_after_peak": ("Pa", "minimum deviator stress after the peak"),
    "q_final": ("Pa", "final deviator stress"),
    "p_final": ("Pa", "final mean effective stress"),
    "p_min": ("Pa", "smallest mean effective stress of the test"),
    "axial_strain_at_p_min": ("1", "axial strain at the smallest mean effective stress"),
    "axial_strain_final": ("1", "final axial strain"),
    "records": ("1", "number of recorded steps"),
    "n_particles": ("1", "number of particles"),
    "initial_liquefaction_cycle": ("1", "cycle of initial liquefaction (-1: none or monotonic)"),
    "cycles": ("1", "number of load cycles"),
}
SAMPLE_VARS = {  # name: (units, long_name), measured on each case's sample (before shear)
    "void_ratio_interior_2d50": ("1", "void ratio of the region inset 2 d50 from the walls (exact sphere volumes)"),
    "void_ratio_interior_3d50": ("1", "void ratio of the region inset 3 d50 from the walls (exact sphere volumes)"),
    "void_ratio_interior_4d50": ("1", "void ratio of the region inset 4 d50 from the walls (exact sphere volumes)"),
    "rearrangement_steps": ("1", "steps of the friction-free rearrangement"),
    "preparation_converged": ("1", "1 if every preparation stage met its criterion"),
    "preparation_wall_s": ("s", "wall-clock time of the preparation"),
}
"""Variables of a combined campaign measured on the sample of each case, from the sample file
(:func:`sample_measures`), beside the shell profile ``void_ratio_shell`` (dimension ``shell``)."""
PROFILE_SHELLS = 8
"""Shells of 1 d50 from the walls inward in ``void_ratio_shell`` (NaN where the box has fewer)."""

COORD_ATTRS = {"test": ("", "test id"), "seed": ("1", "seed of the random cloud"),
               "scale": ("", "sample scale"), "q_amp_kpa": ("kPa", "cyclic deviator amplitude (CSR x 2 p0)"),
               "mu_prep": ("1", "friction during the compression to 20 kPa"),
               "boundary": ("", "specimen boundary (periodic or walls)"),
               "lever_arm": ("", "reading of the rolling lever arm"),
               "dt_fraction": ("1", "time step as a fraction of the stable step of the stiffest mode"),
               "rolling_radius": ("", "radius convention of the rolling stiffness k_r = J_n k_s R_r^2"),
               "initial_solid_fraction": ("1", "solid fraction of the initial cloud at full radii"),
               "rest_speed_ratio": ("1", "rest criterion of the rearrangement: rms speed over the boundary speed"),
               "monotonic_inertial_number": ("1", "inertial number of the monotonic tests' strain rate"),
               "preparation_inertial_number": ("1", "inertial number of the preparation's compressions"),
               "stage_timing": ("", "how the preparation's step counts are read (time: at the reference step)"),
               "rolling_limit_scale": ("1", "factor s on the rolling limit of the reading (M_max = s L_r F_n)")}


def config_digest(text: str) -> str:
    """The first 16 hex digits of the SHA-256 of a case's configuration text (a history's ``config``
    attribute, or a sample's ``preparation_key`` for a prepare-only campaign): the ``config_digest`` a
    combined file stores per case, so that a later run can tell whether a cell is still its configuration."""
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def case_digest(spec: CampaignSpec, pt: dict) -> str:
    """:func:`config_digest` of what the grid point ``pt`` of ``spec`` runs today (its history's configuration,
    or its sample's key where the campaign is prepare-only); "" where the point cannot be configured."""
    try:
        c = spec.case(pt)
    except ParameterError:
        return ""
    if spec.overrides.get("prepare_only"):
        from ..api import sample_key
        return config_digest(sample_key(c))
    return config_digest(c.config)


def done_values(r, test: str, var: str):
    """(n_seed,) float values of ``var`` for ``test`` in a combined campaign slice ``r`` over
    (test, seed), NaN where that case is not done (status ≠ 0); the one place where the readers of
    campaign files (:mod:`liqdem.studies.study`, :mod:`liqdem.studies.dt_check`) mask unfinished cases."""
    i = list(r["test"].values).index(test)
    return np.where(r["status"].values[i] == 0, r[var].values[i].astype(float), np.nan)


def liquefied_n_l(n_l):
    """N_L of the seeds that liquefied, from per-seed values (−1: none within the cycle limit, NaN:
    not run), as a float array: a seed without liquefaction is not a number of cycles."""
    nl = np.asarray(n_l, float)
    return nl[np.isfinite(nl) & (nl > 0)]


def sample_measures(sample_file) -> dict | None:
    """The :data:`SAMPLE_VARS` and the shell profile (``void_ratio_shell``, :data:`PROFILE_SHELLS` values)
    of a sample file, and its global void ratio; None if the file is missing or invalid."""
    from .. import porosity
    from ..state_file import from_dataset
    from ..measure import void_ratio
    from ..schema import open_checked
    if sample_file is None or not Path(sample_file).is_file():
        return None
    ds, problems = open_checked(sample_file, "sample")
    if ds is None or problems:
        return None
    sim = from_dataset(ds)
    stages = {st.get("name"): st for st in json.loads(ds.attrs.get("preparation_stages", "[]"))}
    out = {f"void_ratio_interior_{k}d50": porosity.region_void_ratio(sim, k) for k in (2, 3, 4)}
    out["rearrangement_steps"] = float(stages.get("rearrangement", {}).get("steps", np.nan))
    out["preparation_converged"] = float(int(ds.attrs.get("preparation_converged", 1)))
    out["preparation_wall_s"] = float(ds.attrs.get("preparation_wall_s", np.nan))
    out["void_ratio_shell"] = porosity.void_ratio_profile(sim, 1.0, PROFILE_SHELLS)
    out["void_ratio"] = void_ratio(sim)
    out["n_particles"] = float(sim.n_particles)
    out["git_commit"] = str(ds.attrs.get("git_commit", "unknown"))
    out["preparation_key"] = str(ds.attrs.get("preparation_key", ""))
    return out


def combine(spec: CampaignSpec, failed=frozenset(), missing=frozenset()):
    """The combined Dataset of a campaign from its case files (NaN where missing or failed); the keys in
    ``missing`` count as missing whatever their folder holds (e.g. a file of another configuration).
    ``failed`` is a set of keys or a mapping {key: why}, whose text a failed case keeps as its ``end_reason``
    ("failed: ...")."""
    from ..api import summary
    from ..schema import open_checked
    dims = list(spec.grid) or ["test"]
    coords = {n: list(spec.grid.get(n, (GRID_DEFAULTS[n],))) for n in dims}
    shape = tuple(len(coords[n]) for n in dims)
    data = {v: np.full(shape, np.nan) for v in (*SUMMARY_VARS, *SAMPLE_VARS)}
    shells = np.full(shape + (PROFILE_SHELLS,), np.nan)
    status = np.full(shape, 2, dtype=np.int8)
    prep_only = bool(spec.overrides.get("prepare_only"))
    end = np.full(shape, "", dtype=object)
    digest = np.full(shape, "", dtype=object)      # config_digest of each done case
    response = np.full(shape, -1, dtype=np.int8)
    foreign, no_sample = [], []         # case files of another configuration; finished cases without a sample
    commits = set()                     # of the case files combined
    for pt in spec.cases():
        key = spec.key(pt)
        idx = tuple(coords[n].index(pt[n]) for n in dims)
        try:
            kw = spec.case(pt)
            sample_file = sample_file_of(spec, kw)
        except ParameterError:
            kw = sample_file = None
        sm = None
        if key not in failed and key not in missing:
            sm = sample_measures(sample_file)
            if sm is not None:
                for v in SAMPLE_VARS:
                    data[v][idx] = sm[v]
                shells[idx] = sm["void_ratio_shell"]
        if prep_only:
            if key in failed or key in missing or sm is None:
                status[idx] = 1 if key in failed else 2
                if key in failed:
                    end[idx] = failure_reason(failed, key)
                continue
            data["void_ratio_before_shear"][idx] = sm["void_ratio"]
            data["n_particles"][idx] = sm["n_particles"]
            status[idx] = 0
            digest[idx] = config_digest(sm["preparation_key"])
            commits.add(sm["git_commit"])
            continue
        f = Path(spec.out) / "cases" / key / f"{pt['test']}.nc"
        ds, problems = open_checked(f, "history") if f.is_file() else (None, ["missing"])
        if ds is not None and not problems and (kw is None or not same_config(ds, kw)):
            foreign.append(key)         # e.g. written by another spec on this folder: never this spec's result
            ds = None
        if key in failed or key in missing or ds is None or problems:
            status[idx] = 1 if key in failed else 2
            if key in failed:
                end[idx] = failure_reason(failed, key)
            continue
        if sm is None:
            no_sample.append(key)
        s = summary(ds)
        s.setdefault("initial_liquefaction_cycle", int(ds.attrs.get("initial_liquefaction_cycle", -1)))
        for v in SUMMARY_VARS:
            if s.get(v) is not None:
                data[v][idx] = float(s[v])
        end[idx] = str(s.get("end_reason", ""))
        response[idx] = response_code(ds)
        status[idx] = 0
        digest[idx] = config_digest(str(ds.attrs.get("config", "")))
        commits.add(str(ds.attrs.get("git_commit", "unknown")))
    out = xr.Dataset(coords={n: (n, np.array(coords[n], dtype=object if n in ("test", "scale") else None))
                             for n in dims})
    for n in dims:
        out[n].attrs.update({"long_name": COORD_ATTRS[n][1], **({"units": COORD_ATTRS[n][0]} if COORD_ATTRS[n][0] else {})})
    for v, (u, ln) in SUMMARY_VARS.items():
        out[v] = (dims, data[v], {"units": u, "long_name": ln})
    for v, (u, ln) in SAMPLE_VARS.items():
        out[v] = (dims, data[v], {"units": u, "long_name": ln})
    out["void_ratio_shell"] = (dims + ["shell"], shells,
                               {"units": "1", "long_name": "void ratio of the shells of 1 d50 from the walls inward"})
    out = out.assign_coords(shell=("shell", np.arange(1, PROFILE_SHELLS + 1),
                                   {"units": "1", "long_name": "shell number from the walls inward (1 d50 each)"}))
    out["status"] = (dims, status, {"units": "1", "long_name": "case status", "flag_values": np.array([0, 1, 2], np.int8),
                                     "flag_meanings": "done failed missing"})
    out["end_reason"] = (dims, end, {"long_name": "why the test ended (a failed case: why it failed)"})
    out["response"] = (dims, response, response_attrs())
    out["config_digest"] = (dims, digest, {"long_name": "SHA-256 (16 hex digits) of the configuration of each done "
                                                        "case (liqdem.campaign.combine.config_digest); empty where "
                                                        "not done or not known"})
    from ..ncio import provenance
    out.attrs.update({"kind": "campaign", "title": f"liqdem campaign {spec.name}", "Conventions": "CF-1.8",
                      "campaign_spec": json.dumps({"name": spec.name, "grid": {k: list(v) for k, v in spec.grid.items()},
                                                   "overrides": spec.overrides}),
                      "note": "combined campaign file (schema kind campaign)", **provenance()})
    if commits:
        out.attrs["source_commits"] = ", ".join(sorted(commits))
    import warnings
    if no_sample:
        warnings.warn(f"campaign {spec.name}: {len(no_sample)} finished case(s) have no readable sample file in "
                      f"{spec.samples_dir}, so their sample measures (the interior void ratios, the shell profile, the "
                      f"preparation's steps and cost) are NaN: keep the samples folder with the cases (a rerun does "
                      f"not prepare the sample of a finished case again; delete the case's folder under cases/ to "
                      f"run it anew): {', '.join(sorted(no_sample)[:5])}"
                      f"{' ...' if len(no_sample) > 5 else ''}", CombineWarning, stacklevel=2)
    if foreign:
        out.attrs["cases_of_another_configuration"] = json.dumps(sorted(foreign))
        warnings.warn(f"campaign {spec.name}: {len(foreign)} case file(s) were made with another configuration than "
                      f"the spec's and are left out (marked missing; rerun the campaign to redo them): "
                      f"{', '.join(sorted(foreign)[:5])}{' ...' if len(foreign) > 5 else ''}", CombineWarning,
                      stacklevel=2)
    return out


def failure_reason(failed, key: str) -> str:
    """The end reason of the failed case ``key``: "failed: " and why (one line, at most 300 characters), or
    "failed" where ``failed`` is a plain set of keys or holds no text for it."""
    why = failed.get(key) if isinstance(failed, dict) else None
    why = " ".join(str(why).split()) if why else "(no reason recorded)"
    return f"failed: {why[:300]}"


class CombineWarning(UserWarning):
    """A campaign's case left out of the combined file (its file holds another configuration than the
    spec's), or combined without the measures of its sample (no readable sample file)."""


def same_config(ds: xr.Dataset, kw) -> bool:
    """True if the history ``ds`` was made with the case ``kw`` (a resolved case, or the arguments of
    :func:`liqdem.presets.case`): its ``config`` attribute is the case's configuration."""
    try:
        return ds.attrs.get("config") == as_case(kw).config
    except ParameterError:
        return False


def write_nc(ds, path: Path):
    """Write a combined Dataset atomically, checked against the schema."""
    from ..ncio import write_dataset
    return write_dataset(ds, path, "campaign")


