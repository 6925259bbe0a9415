"""The scorecard of the chapter 'Status': the claims of the paper at three sizes (this build, the
robustness campaign at quick scale, the default's paper-size ensemble), the counts of this build's
outcomes, and the constants and declarations of the criteria that decide them.

The ensemble files are compact files in the layout of ``robustness.nc``
(:func:`liqdem.studies.ensemble.robustness`); a claim holds in an ensemble when it is reproduced in
more than half of the seeds in which it is decided (:func:`outcomes.column`).
"""

from __future__ import annotations

import json
from pathlib import Path

import xarray as xr

from .. import claims
from . import outcomes
from .ensemble import seeds_per_test
from .figures import Plain, seed_span

ENSEMBLES = {"quick": "robustness.nc", "paper": "paper_size_default.nc"}
"""The ensemble files of the scorecard's two seed columns, in ``book/data/beyond/``."""


def load_ensembles(beyond) -> dict[str, xr.Dataset | None]:
    """{"quick": robustness.nc, "paper": paper_size_default.nc} of ``beyond``, None for a file not there."""
    return {k: xr.load_dataset(Path(beyond) / f) if (Path(beyond) / f).exists() else None for k, f in ENSEMBLES.items()}


def paper_claims() -> list:
    """The claims of the paper: the registry without the verification of the physics."""
    return [c for c in claims.REGISTRY if c.topic != "verification"]


def holds(column: dict, claim_id: str) -> bool:
    """Whether a claim holds in an ensemble: decided in some seed and reproduced in more than half of them."""
    c = column.get(claim_id, {})
    return bool(c.get("decided")) and 2 * c["reproduced"] > c["decided"]


def at_paper_size(paper: xr.Dataset | None) -> dict:
    """The verdict of the paper-size ensemble: ``n_claims`` (the paper's claims), ``held`` (the claims that
    hold, :func:`holds`) and ``missed`` (the claims it decides that do not); empty lists without a file."""
    col = outcomes.column(paper)
    ids = [c.claim_id for c in paper_claims()]
    held = [c for c in ids if holds(col, c)]
    return {"n_claims": len(ids), "held": held, "missed": [c for c in ids if c in col and c not in held]}


def runs(ds: xr.Dataset) -> dict:
    """What an ensemble file holds: ``seeds`` (their span, '1–3'), ``boundary`` and ``lever_arm`` (the
    values its runs used, from the ``config_*`` attributes; [] where not recorded) and ``lacking``, a list of
    (test, its seeds) for the tests with fewer seeds than the file (a campaign combined part way)."""
    per_test = seeds_per_test(ds)
    n = ds.sizes["seed"]
    return {"seeds": seed_span(ds["seed"].values),
            "boundary": json.loads(ds.attrs.get("config_boundary", "[]")),
            "lever_arm": json.loads(ds.attrs.get("config_lever_arm", "[]")),
            "lacking": [(t, v) for t, v in per_test.items() if len(v) < n]}


def build_counts(results) -> dict:
    """This build's outcomes of the paper's claims (``results``: :func:`liqdem.claims.evaluate_all`):
    ``n_claims``, ``n_reproduced``, ``n_partly`` and ``n_not``."""
    got = [r.outcome for r in results if claims.get(r.claim_id).topic != "verification"]
    return {"n_claims": len(got), "n_reproduced": got.count("reproduced"), "n_partly": got.count("partly"),
            "n_not": got.count("not reproduced")}


def criteria() -> dict:
    """The constants of :mod:`liqdem.claims.criteria` as the chapter writes them: counts and factors plain
    (%g), fractions in percent ('5 %'), relative tolerances in e-notation ('1e-08')."""
    out = {k: Plain(f"{getattr(claims, k):g}") for k in ("NOISE_FACTOR", "MIN_POINTS", "SMOOTH", "DA_RATIO",
                                                        "CORRELATION_MIN")}
    out.update({k: Plain(f"{100 * getattr(claims, k):g} %") for k in ("LIQUEFIED_P", "LIQUEFIED_Q", "NOT_LIQUEFIED_P",
                                                                      "FIRST_LOADING_RTOL")})
    out.update({k: Plain(f"{getattr(claims, k):.0e}") for k in ("IDENTITY_RTOL", "NORMAL_PART_RTOL")})
    return out


def registry_rows() -> list[list[str]]:
    """Rows (claim, the histories it reads, its criterion) of every claim of the registry."""
    return [[c.claim_id, ", ".join(c.tests) + (" (+ samples)" if c.samples else ""), c.criterion]
            for c in claims.REGISTRY]


def details(results) -> list[str]:
    """Lines '✔ claim: outcome', then '    key: value' for each scalar detail, of every result."""
    lines = []
    for r in results:
        lines.append(f"{r.symbol} {r.claim_id}: {r.outcome}")
        lines += [f"    {k}: {v}" for k, v in r.details.items() if not isinstance(v, (list, dict))]
    return lines
