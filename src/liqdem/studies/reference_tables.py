"""The book's reference tables: the knobs of a case, the files of a build and of the campaigns, the
runs behind a build, the claims expected not to hold, what the scales cost, the kinds and variables of
the data schema, and the values of the introduction's first sentence.

The table functions return (rows, header) for :func:`.tables.html_table`; sizes in MB, times in minutes.
"""

from __future__ import annotations

import ast
import html
import re
from pathlib import Path

import numpy as np
import xarray as xr

from .sources import repo_root
from .tables import Plain, short_commit

APPLIES = {"all": "every test", "monotonic": "UC1–UC3", "cyclic": "UC1-cyclic"}
GRID_DIMS = ("seed", "test", "scale", "lever_arm", "boundary", "initial_solid_fraction", "run")
"""The dimensions of a campaign file that say what it varies."""


def _code(x: str) -> str:
    return f"<code>{html.escape(x)}</code>"


def knob_rows() -> tuple[list[list[str]], list[str]]:
    """Every knob of :mod:`liqdem.knobs` (HTML cells): its three spellings (Python keyword, command-line
    flag, campaign key), its allowed range with the user's unit, the tests it applies to and its meaning."""
    from .. import knobs
    rows = []
    for k in knobs.KNOBS:
        rng = k.user_spec.allowed() + (f" {k.user_unit}" if k.numeric and k.user_unit not in ("", "1") else "")
        camp = _code(k.campaign) + (" (grid or override)" if k.grid else " (override)") if k.campaign else "–"
        names = "<br>".join([_code(k.name), _code(k.flag) if k.flag else "–", camp])
        rows.append([names, html.escape(rng), APPLIES[k.tests], html.escape(k.declared.doc)])
    return rows, ["knob: Python (presets.case) / command line / campaign", "range", "applies to", "meaning"]


def cost_minutes(size: xr.Dataset, tts: dict) -> dict[str, tuple[float, float, float]]:
    """{scale: (three preparations, three monotonic tests, UC1-cyclic)} in minutes: the seed medians of
    ``size.nc`` at ci and quick scale (one thread; NaN for a test not run) and the stages of the
    paper-scale ``make data`` record ``tts`` (two threads)."""
    out = {}
    for sc in ("ci", "quick"):
        d = size.sel(scale=sc)
        cyc = d["cyclic_test_wall_s"].values / 60
        out[sc] = (float(np.median(d["preparation_wall_s"].sum("size_test").values / 60)),
                   float(np.median(d["test_wall_s"].sum("size_test").values / 60)),
                   float(np.nanmedian(cyc)) if np.isfinite(cyc).any() else float("nan"))
    st = tts["stages"]
    out["paper"] = (sum(x["wall_s"] for x in st if x["stage"].startswith("prepare")) / 60,
                    sum(x["wall_s"] for x in st if x["stage"].startswith("test UC") and "cyclic" not in x["stage"]) / 60,
                    sum(x["wall_s"] for x in st if "cyclic" in x["stage"]) / 60)
    return out


def cost_rows(size: xr.Dataset, tts: dict) -> tuple[list[list[str]], list[str]]:
    """Minutes per scale of the three preparations, the three monotonic tests and UC1-cyclic
    (:func:`cost_minutes`)."""
    from ..presets import SCALES
    rows = [[sc, f"{SCALES[sc]}", "2" if sc == "paper" else "1", *(f"{m:.0f}" if np.isfinite(m) else "–" for m in mins)]
            for sc, mins in cost_minutes(size, tts).items()]
    return rows, ["scale", "particles", "threads", "three preparations (min)", "three monotonic tests (min)",
                  "UC1-cyclic (min)"]


def cyclic_share(size: xr.Dataset, tts: dict) -> Plain:
    """UC1-cyclic's share of the total minutes of :func:`cost_minutes`, over the scales that ran it, as
    the chapter writes it: '46–49 %' (one value: '49 %'); '–' where no scale ran it."""
    shares = [100 * c / (p + m + c) for p, m, c in cost_minutes(size, tts).values() if np.isfinite(c)]
    if not shares:
        return Plain("–")
    lo, hi = round(min(shares)), round(max(shares))
    return Plain(f"{lo} %" if lo == hi else f"{lo}–{hi} %")


def data_file_rows(d) -> tuple[list[list], list[str]]:
    """The finished NetCDF files of a data directory (checkpoints and partial files of a run in progress
    left out): kind, particles, schema version, size (MB) and whether it passes the schema check."""
    from ..schema import validate_file
    rows = []
    for f in sorted(Path(d).glob("*.nc")):
        if f.name.endswith((".ckpt.nc", ".partial.nc")) or ".tmp-" in f.name:
            continue
        problems = validate_file(f)
        with xr.open_dataset(f) as ds:
            rows.append([f.name, ds.attrs.get("kind"), ds.attrs.get("n_particles"), ds.attrs.get("schema_version"),
                         f"{f.stat().st_size / 1e6:.2f}", "valid" if not problems else f"{len(problems)} problems"])
    return rows, ["file", "kind", "particles", "schema", "size (MB)", "schema check"]


def run_rows(hist: dict) -> tuple[list[list], list[str]]:
    """The runs of a build: per test its scale, particles, e before shear, how it ended, commit and date."""
    rows = [[t, ds.attrs["scale"], ds.attrs["n_particles"], f"{float(ds.attrs['void_ratio_before_shear']):.4f}",
             ds.attrs["end_reason"], short_commit(ds.attrs["git_commit"]), ds.attrs["created"]]
            for t, ds in hist.items()]
    return rows, ["test", "scale", "particles", "e before shear", "ended by", "git commit", "created"]


def beyond_file_rows(d) -> tuple[list[list], list[str]]:
    """The committed campaign files of ``d``: the commit that built it, the commits of the runs it was made
    from (:func:`source_commits`; "–" where the file does not record them), its kind, the dimensions it
    varies (:data:`GRID_DIMS`) and when it was made (UTC, to the minute)."""
    rows = []
    for f in sorted(Path(d).glob("*.nc")):
        with xr.open_dataset(f) as ds:
            a = dict(ds.attrs)
            dims = ", ".join(f"{k} {v}" for k, v in ds.sizes.items() if k in GRID_DIMS)
        rows.append([f.name, short_commit(a.get("git_commit", "?")),
                     ", ".join(map(short_commit, source_commits(a))) or "–", a.get("kind", "?"), dims,
                     str(a.get("created", "?"))[:16]])
    return rows, ["file", "git commit", "runs made by", "kind", "grid", "created (UTC)"]


def source_commits(attrs: dict) -> list[str]:
    """The commits of the runs a committed file was made from, sorted: its ``source_commits`` (ensemble and
    campaign files) or ``cases_git_commit`` (derived files), comma separated in the file; [] without."""
    text = attrs.get("source_commits") or attrs.get("cases_git_commit") or ""
    return sorted({c.strip() for c in str(text).split(",") if c.strip()})


def dirty_files(d) -> list[str]:
    """The committed files of ``d`` made from a checkout with uncommitted changes, or from runs that were
    (a ``-dirty`` commit in ``git_commit`` or among :func:`source_commits`)."""
    out = []
    for f in sorted(Path(d).glob("*.nc")):
        with xr.open_dataset(f) as ds:
            a = dict(ds.attrs)
        if any(str(c).endswith("-dirty") for c in [a.get("git_commit", "")] + source_commits(a)):
            out.append(f.name)
    return out


def xfail_rows(test_file=None) -> tuple[list[list], list[str]]:
    """The claims the test of the claims expects not to hold, read from its ``XFAIL_<SCALE>`` literals
    ({claim: (expected outcome, reason)}): scale, claim, expected outcome and reason, for claims that
    exist."""
    from .. import claims
    f = Path(test_file) if test_file else repo_root() / "tests" / "claims" / "test_claims.py"
    xfail = {}
    for node in ast.parse(f.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "").startswith("XFAIL"):
            xfail[node.targets[0].id] = ast.literal_eval(node.value)
    rows = [[name.removeprefix("XFAIL_").lower(), cid, outcome, why] for name, table in xfail.items()
            for cid, (outcome, why) in table.items() if cid in claims.ids()]
    return rows, ["scale", "claim (expected not to hold)", "expected outcome (strict: another fails the run)",
                  "reason recorded in the test"]


def intro_verdict(results, hist_uc1: xr.Dataset, paper: xr.Dataset | None) -> dict:
    """The values of the introduction's first sentence: what this build reproduces at its size and what
    the paper-size ensemble does not, by glue name: ``i_scale``, ``i_particles`` (this build's, written as
    :func:`.status_tables.scale_sizes` writes them), ``i_n_claims``, ``i_reproduced``, ``i_partly``,
    ``i_not`` (:func:`.status_tables.build_counts`) and ``i_paper_particles``, ``i_paper_seeds``,
    ``i_paper_held`` (a count), ``i_paper_partly`` and ``i_paper_not`` (verdict marks of
    :func:`.status_tables.at_paper_size`, so that the book checks them against the status chapter's;
    ``i_paper_seeds`` the seeds run, "1–3"); without the file none of the ``i_paper_*`` but the particles,
    for the chapter to word."""
    from . import status_tables
    from .tables import Plain
    c = status_tables.build_counts(results)
    sizes = status_tables.scale_sizes()
    scale = str(hist_uc1.attrs["scale"])
    out = {"i_scale": Plain(scale),
           "i_particles": sizes.get(f"n_particles_{scale}", Plain(hist_uc1.attrs["n_particles"])),
           "i_n_claims": c["n_claims"], "i_reproduced": c["n_reproduced"], "i_partly": c["n_partly"],
           "i_not": c["n_not"], "i_paper_particles": sizes["n_particles_paper"]}
    if paper is None:
        return out
    v = status_tables.at_paper_size(paper)
    out.update(i_paper_seeds=Plain(status_tables.runs(paper)["seeds"]), i_paper_held=Plain(len(v["held"])),
               i_paper_partly=status_tables.verdict_marks(v, "partly"), i_paper_not=status_tables.verdict_marks(v, "not"))
    return out


SCHEMA_GROUPS = {None: "always", "cycle_table": "cyclic tests", "snapshots": "with snapshots",
                 "snapshot_particles": "with snapshots (since 1.1.0)"}
"""When a history variable is there, by its schema group."""


def _schema(path=None) -> dict:
    import json
    return json.loads(Path(path or repo_root() / "data_schema" / "schema.json").read_text())


def schema_kind_rows(path=None) -> tuple[list[list], list[str]]:
    """Rows (kind, what it holds, number of variables, of attributes) of every kind of ``schema.json``; a
    kind that extends another counts its own variables and names the one it extends."""
    rows = []
    for name, k in _schema(path)["kinds"].items():
        n_var = (f"{len(k['variables'])}" + (f" + those of {k['extends']}" if k.get("extends") else "")
                 if k["variables"] else "its own per file")
        rows.append([name, k["description"].replace("`", "").replace("*", ""), n_var, len(k["attributes"])])
    return rows, ["kind", "what it holds", "variables", "attributes"]


def _breakable(text: str) -> str:
    """``text`` as HTML that a narrow column may wrap after an underscore, a bracket, a colon or a comma
    (long names such as ``snapshot_contact[snapshot_offset[k]:…]`` otherwise widen the table)."""
    return re.sub(r"([_\[:,])", r"\1<wbr>", html.escape(text))


def schema_variable_rows(kind: str = "history", path=None) -> tuple[list[list], list[str]]:
    """Rows (variable, dimensions, units, when it is there, meaning) of one kind of ``schema.json``, in the
    schema's order, as HTML cells (:func:`_breakable`); units as the file writes them ("1": dimensionless
    or a count)."""
    rows = []
    for v in _schema(path)["kinds"][kind]["variables"]:
        when = SCHEMA_GROUPS.get(v.get("group"), v.get("group"))
        when = when if v.get("required", True) or v.get("group") else "optional"
        cells = [v["name"], ", ".join(v.get("dims") or []) or "(grid)", v.get("units", "–"), when,
                 v["meaning"].replace("`", "")]
        rows.append([_breakable(c) for c in cells])
    return rows, ["variable", "dimensions", "units", "present", "meaning"]


def schema_version(path=None) -> str:
    """The version of ``schema.json``."""
    return str(_schema(path)["schema_version"])
