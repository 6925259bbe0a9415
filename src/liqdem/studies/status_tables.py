"""The scorecard of the chapter 'Status': the claims of the paper at three sizes (this build, the
robustness campaign at quick scale, the default's paper-size ensemble), the counts of this build's
outcomes, and the constants and declarations of the criteria that decide them.

The ensemble files are compact files in the layout of ``robustness.nc``
(:func:`liqdem.studies.ensemble.robustness`); a claim holds in an ensemble when it is reproduced in
more than half of the seeds in which it is decided (:func:`outcomes.column`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import xarray as xr

from .. import claims
from . import outcomes, verdicts
from .ensemble import seeds_per_test
from .tables import Plain, seed_span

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
    """The verdict of the paper-size ensemble on the paper's claims (:func:`verdicts.ensemble`: a claim holds
    when most of its decided seeds reproduce it, is partly reproduced when most at least partly do):
    ``n_claims``, ``verdict`` ({claim: outcome} of the claims the file decides), ``held``, ``partly`` and
    ``not`` (their claims, in registry order; ``held`` also :func:`holds`); empty without a file."""
    col = outcomes.column(paper)
    ids = [c.claim_id for c in paper_claims()]
    got = {c: v for c in ids if (v := verdicts.ensemble(col.get(c))) is not None}
    return {"n_claims": len(ids), "verdict": got, "held": [c for c in ids if got.get(c) == "reproduced"],
            "partly": [c for c in ids if got.get(c) == "partly"], "not": [c for c in ids if got.get(c) == "not reproduced"]}


def verdict_marks(verdict: dict, key: str, scope: str = "paper") -> verdicts.Marks:
    """The claims of one group of :func:`at_paper_size` (``key``: held, partly, not) as verdict marks."""
    return verdicts.Marks([verdicts.Mark(c, scope, verdict["verdict"][c]) for c in verdict[key]])


def claim_verdicts(results, ens: dict) -> dict[str, dict[str, str]]:
    """{scope: {claim: outcome}} by the scorecard's rule (:func:`scorecard`): ``"build"`` the outcomes of
    ``results`` (this build's claim results, any subset), and per ensemble of ``ens`` ({"quick": Dataset or
    None, "paper": …}) :func:`verdicts.ensemble` of its :func:`outcomes.column` (the claims it decides)."""
    out = {"build": {r.claim_id: r.outcome for r in results}}
    for scope, ds in ens.items():
        col = outcomes.column(ds)
        out[scope] = {c: v for c, e in col.items() if (v := verdicts.ensemble(e)) is not None}
    return out


def claim_marks(got: dict, claim_ids, scope: str, words: dict) -> verdicts.Marks:
    """The claims ``claim_ids`` that :func:`claim_verdicts` (``got``) decides at ``scope``, as verdict marks
    worded by the chapter's ``words``: ``"mark"``, a text with the fields ``claim`` and ``verdict``
    (:data:`verdicts.WORDS`: "{claim} {verdict}" gives 'UC3-static-liquefaction not reproduced'), and
    ``"none"``, the text where it decides none."""
    have = got.get(scope, {})
    return verdicts.Marks([verdicts.Mark(c, scope, have[c], words["mark"].format(claim=c, verdict=verdicts.WORDS[have[c]]))
                           for c in claim_ids if c in have], empty=words["none"])


def scorecard(results, quick: xr.Dataset | None, paper: xr.Dataset | None) -> list[list[str]]:
    """The rows of :func:`outcomes.headline` (HTML, for ``html_table(..., escape=False)``), each outcome a
    verdict mark: this build's (scope ``build``) and each ensemble's by :func:`verdicts.ensemble` (scopes
    ``quick``, ``paper``).  A claim whose criterion was met only in part of what it checks says so in its
    name cell (:func:`verification`)."""
    import html
    cols = {"quick": outcomes.column(quick), "paper": outcomes.column(paper)}
    rows = []
    for r, (cid, build, q, p) in zip(results, outcomes.headline(results, quick, paper)):
        name = html.escape(cid)
        if (v := verification(r)) is not None and not v["identity_checked"]:
            name += " (correlation only, see below)"
        cells = [name, verdicts.span(cid, "build", r.outcome, build)]
        for scope, text in (("quick", q), ("paper", p)):
            got = verdicts.ensemble(cols[scope].get(cid))
            cells.append(html.escape(text) if got is None else verdicts.span(cid, scope, got, text))
        rows.append(cells)
    return rows


def verification(result) -> dict | None:
    """What the verification of the physics (``fn-tracks-p-over-Z``) checked on this build's files, None for
    another claim: ``r_min`` (the smallest Pearson r over the tests), ``identity_checked`` (whether the
    Love–Weber identity was checked at some snapshot; not on walled files) and ``walled`` (those tests)."""
    if claims.get(result.claim_id).topic != "verification":
        return None
    d = result.details
    return {"r_min": min(d["pearson_r"].values()), "identity_checked": "identity_snapshots" in d,
            "walled": list(d.get("walled_tests", [])), "snapshots": d.get("identity_snapshots", 0)}


def verification_of(results) -> dict:
    """What the status page says the verification row's outcome rests on: :func:`verification` of the
    verification claim among ``results``, with its ``symbol``, ``r_floor`` (the smallest r rounded down to
    four decimals) and ``criterion`` (the smallest r the claim asks for)."""
    r = next(r for r in results if claims.get(r.claim_id).topic == "verification")
    v = verification(r)
    return {**v, "symbol": r.symbol, "r_floor": math.floor(v["r_min"] * 1e4) / 1e4, "criterion": claims.CORRELATION_MIN}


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


def particles(n: int) -> str:
    """A count of particles as the book writes it: '4000', '13 528' (a space between thousands from five
    digits on)."""
    return f"{n:,}".replace(",", " ") if n >= 10000 else str(n)


def scale_sizes() -> dict:
    """``n_particles_<scale>`` of every scale (:data:`liqdem.presets.SCALES`) as the book writes them
    (:func:`particles`)."""
    from ..presets import SCALES
    return {f"n_particles_{k}": Plain(particles(n)) for k, n in SCALES.items()}


def default_calibration() -> dict:
    """What the μ_prep calibration record of the default row (:data:`liqdem.presets.CALIBRATIONS` at
    ``DEFAULT_BOUNDARY`` / ``ROLLING_LEVER_ARM``) ran on, by glue name: ``dc_seeds`` ('three seeds'),
    ``dc_scale`` ('quick') and ``dc_n_particles`` (that scale's particles, '4000'); "–" without a record."""
    from .. import presets
    from .tables import number
    rec = presets.CALIBRATIONS.get((presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM))
    if not rec:
        return {"dc_seeds": Plain("–"), "dc_scale": Plain("–"), "dc_n_particles": Plain("–")}
    scale, n = rec["row"]["scale"], len(rec["row"]["seeds"])
    return {"dc_seeds": Plain(f"{number(n)} seed{'s' if n != 1 else ''}"), "dc_scale": Plain(scale),
            "dc_n_particles": Plain(particles(presets.SCALES[scale]))}


def build_counts(results) -> dict:
    """This build's outcomes of the paper's claims (``results``: :func:`liqdem.claims.evaluate_all`):
    ``n_claims``, ``n_reproduced``, ``n_partly`` and ``n_not``."""
    got = [r.outcome for r in results if claims.get(r.claim_id).topic != "verification"]
    return {"n_claims": len(got), "n_reproduced": got.count("reproduced"), "n_partly": got.count("partly"),
            "n_not": got.count("not reproduced")}


def criteria() -> dict:
    """The constants of :mod:`liqdem.claims.criteria` (and the smallest drop of a state, ``QSS_DROP`` of
    :mod:`liqdem.claims.responses`) as the chapter writes them: counts and factors plain
    (%g), fractions in percent ('5 %'), relative tolerances in e-notation ('1e-08')."""
    out = {k: Plain(f"{getattr(claims, k):g}") for k in ("NOISE_FACTOR", "MIN_POINTS", "SMOOTH", "DA_RATIO",
                                                        "CORRELATION_MIN")}
    out.update({k: Plain(f"{100 * getattr(claims, k):g} %") for k in ("LIQUEFIED_P", "LIQUEFIED_Q", "NOT_LIQUEFIED_P",
                                                                      "FIRST_LOADING_RTOL")})
    out.update({k: Plain(f"{getattr(claims, k):.0e}") for k in ("IDENTITY_RTOL", "NORMAL_PART_RTOL")})
    from ..claims.responses import QSS_DROP
    out["QSS_DROP"] = Plain(f"{100 * QSS_DROP:g} %")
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
