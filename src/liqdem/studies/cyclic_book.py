"""The cyclic chapter's values for its words (``book/words/cyclic.yml``): numbers, names and case codes.

The studies decide (:mod:`.cyclic`: the cycle of initial liquefaction over the seeds, the jump of the
double amplitude, the verdicts by the scorecard's rule; :mod:`.rate_check`: what halving the rate cap
did); these functions collect their outcomes into the values the chapter glues as they are and the flat
values and case codes of its words file.
"""

from __future__ import annotations

from pathlib import Path

from . import cyclic, paper_values, rate_check, status_tables
from .sources import beyond_dir, load_beyond
from .tables import Plain, say

ENSEMBLES = {"quick": "robustness.nc", "paper": "paper_size_default.nc"}
"""The seed ensembles the chapter reads (scope: compact file of ``book/data/beyond``)."""


def ensembles(beyond: Path | None = None) -> dict:
    """{scope: the ensemble's compact file (:data:`ENSEMBLES`) of ``beyond`` (``book/data/beyond`` by default),
    None where missing}."""
    return {k: load_beyond(f, beyond) for k, f in ENSEMBLES.items()}


def ensemble_values(h: dict, da: dict) -> dict:
    """The seed ensembles' cases and values of :func:`cyclic.headline` (``h``) and :func:`cyclic.da_jump`
    (``da``) flat, for the words: per ensemble ``name`` the case of its N_L (``<name>_nl``: "run" /
    "not-run") with its values ``<name>_n_l`` (N_L per seed), ``<name>_median``, ``<name>_n`` (seeds), and
    the case of its DA jump (``<name>_da``) with ``<name>_da_ratios`` (per seed), ``<name>_da_met``,
    ``<name>_da_liq`` (seeds that meet the threshold, that reach initial liquefaction) of
    ``<name>_da_n``; and ``build_met``, whether this build's DA ratio meets the threshold."""
    out = {"build_met": da["build_met"]}
    for name, (case, v) in h["ensembles"].items():
        out.update({f"{name}_nl": case, **{f"{name}_{k}": x for k, x in v.items()}})
    for name, (case, v) in da["ensembles"].items():
        out.update({f"{name}_da": case, **{f"{name}_da_{k}": x for k, x in v.items()}})
    return out


def opening(hist: dict, said: dict, ens: dict | None = None) -> dict:
    """The chapter's opening values from the build's histories ``hist`` and the seed ensembles ``ens``
    (:func:`ensembles` by default): ``results`` (this build's claim results on the cyclic test), ``values``
    to glue as they are (the summary box, :func:`cyclic.headline`; the paper's values; ``c_verdict``, the
    mark of the paper's cycle by the scorecard's rule in the chapter's words ``said``, :func:`cyclic.verdict`;
    the DA jump's threshold, ratio and verdicts, :func:`cyclic.da_jump`; the loading, :func:`cyclic.loading`;
    ``narrow_da``, :data:`cyclic.NARROW_DA`) and the ensembles' words values (:func:`ensemble_values`)."""
    from .. import claims
    cyc = hist["UC1-cyclic"]
    ens = ensembles() if ens is None else ens
    results = claims.evaluate(hist, topic="cyclic")
    got = status_tables.claim_verdicts(results, ens)  # the scorecard's rule, as on every page
    h = cyclic.headline(cyc, ens)
    da = cyclic.da_jump(next(r for r in results if r.claim_id == cyclic.DA_CLAIM), ens, got)
    values = {**h["values"], **paper_values.values(), "c_verdict": cyclic.verdict(h, got, said), **da["values"],
              **cyclic.loading(cyc), "narrow_da": Plain(f"{cyclic.NARROW_DA:g}")}
    return {"results": results, "values": values, **ensemble_values(h, da)}


def rate(said: dict, beyond: Path | None = None) -> dict:
    """Does N_L depend on the rate cap? The check of :mod:`.rate_check` on the files of ``beyond``
    (``book/data/beyond`` by default): ``rows`` and ``header`` of its table and ``values`` to glue, the caps
    and seeds (:func:`rate_check.book_values`) and each configuration's reading (``rate_periodic``,
    ``rate_walls``, ``rate_default``) in the chapter's words ``said`` ({case: text}, as the table's column)."""
    beyond = Path(beyond or beyond_dir())
    rows, header = rate_check.table(beyond, said)
    bv = rate_check.book_values(beyond)
    return {"rows": rows, "header": header,
            "values": {**bv["values"], **{k: say(said, case, **v) for k, (case, v) in bv["readings"].items()}}}
