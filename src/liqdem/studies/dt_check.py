"""Time-step convergence: does a larger step than the default change what the tests show?

Input: the combined file of ``book/campaigns/dt_convergence.yaml`` (kind ``campaign``; dimensions
test × seed × scale × dt_fraction), UC3 and UC1-cyclic at quick scale in the default configuration
with the automatic step at a fraction f of the stable step of the stiffest mode (f = 0.2, the default,
and larger; :class:`liqdem.params.Integration`).  The step enters the preparation too, so each f has its own
samples: a comparison between factors is one between seed ensembles, not between identical packings.

Observables per factor and seed: the void ratio of the UC3 sample and of the UC1 sample (the cyclic
test's) before shear, the response type of UC3 (:data:`liqdem.claims.responses.RESPONSES`), N_L of
UC1-cyclic (−1: none within the cycle limit).  A factor is called safe when, against the reference
factor, (1) each mean shifts by no more than the seed standard deviation of the reference (the seed
scatter: a shift smaller than that cannot be told from another draw of the packing) and (2) the
number of seeds with each UC3 response differs by at most one; a factor at which a case fails (its
failures.json says why, e.g. a preparation that does not reach equilibrium) is not safe.  The
number of steps scales as 1/f by construction (the automatic step), so a safe f is time to solution
for free.
"""

from __future__ import annotations

import numpy as np

from ..campaign import done_values, liquefied_n_l
from ..claims.responses import LETTER, RESPONSES, response_names
from ..presets import STUDY_DT_FRACTION
from .tables import say

REFERENCE = STUDY_DT_FRACTION
"""The reference factor: the default (0.2), at which the committed campaign files were made."""
OBSERVABLES = ("e_UC3", "e_UC1", "n_l")


def _letters(names) -> str:
    """Response names as the book's letters (:data:`liqdem.claims.responses.LETTER`), "–" for a case not done."""
    return "".join(LETTER.get(x, "·") if x else "–" for x in names)


def _file_step(ds) -> float:
    """The time-step factor a compact file's runs used (its ``config_dt_fraction``; files built before
    it was recorded were made at :data:`REFERENCE`)."""
    import json
    return json.loads(ds.attrs["config_dt_fraction"])[0] if "config_dt_fraction" in ds.attrs else REFERENCE


def rows(ds, *more) -> list[dict]:
    """One dict per ``dt_fraction`` of the campaign Dataset ``ds`` (and of ``more`` files, e.g. one file
    per test with different seeds: ``dt_timed_uc3.nc`` holds UC3 at seeds 1-10, ``dt_timed_cyclic.nc``
    UC1-cyclic at seeds 1-3): ``dt_fraction``, ``seeds`` (every seed of any file), ``seeds_of`` (per
    observable, the seeds of the file that holds its test), and per seed of that file (arrays, NaN / None
    where a case is not done) ``e_UC3``, ``e_UC1``, ``n_l`` and ``response_UC3``.  A test held by two
    files is refused; an observable whose test no file holds has no seeds (the row is then not complete)."""
    files = [d.sel(scale=d["scale"].values[0]) if "scale" in d.dims else d for d in (ds, *more)]
    holder = {}
    for d in files:
        for t in d["test"].values:
            if str(t) in holder:
                raise ValueError(f"test {t} is in two of the files: give each test once")
            holder[str(t)] = d
    of_test = {"e_UC3": "UC3", "response_UC3": "UC3", "e_UC1": "UC1-cyclic", "n_l": "UC1-cyclic"}
    var = {"e_UC3": "void_ratio_before_shear", "response_UC3": "response", "e_UC1": "void_ratio_before_shear",
           "n_l": "initial_liquefaction_cycle"}
    factors = sorted({float(f) for d in files for f in d["dt_fraction"].values})
    out = []
    for f in factors:
        row = {"dt_fraction": f, "seeds": sorted({int(s) for d in files for s in d["seed"].values}),
               "seeds_of": {}, "failed": 0}
        for d in files:
            if np.isclose(d["dt_fraction"].values, f).any():
                row["failed"] += int(np.sum(d.sel(dt_fraction=f)["status"].values == 1))  # ran and failed
        for k, t in of_test.items():
            d = holder.get(t)
            on = d is not None and np.isclose(d["dt_fraction"].values, f).any()
            row["seeds_of"][k] = [int(s) for s in d["seed"].values] if on else []
            v = done_values(d.sel(dt_fraction=f), t, var[k]) if on else np.array([])
            row[k] = response_names(v) if k == "response_UC3" else v
        out.append(row)
    return out


def _values(row: dict, name: str) -> np.ndarray:
    v = liquefied_n_l(row[name]) if name == "n_l" else np.asarray(row[name], float)
    return v[np.isfinite(v)]


def _complete(row: dict) -> bool:
    """Every seed of every observable done (an observable without seeds is not)."""
    return all(len(row[k]) and np.isfinite(np.asarray(row[k], float)).all() for k in OBSERVABLES)


def compare(dt_rows: list[dict], reference: float = REFERENCE) -> list[dict]:
    """Each factor against ``reference``: per observable the mean, the shift of the mean from the
    reference's and the reference's seed standard deviation; the UC3 response counts; ``complete``
    (every seed done for every observable) and ``safe`` (see the module docstring; None while it or the
    reference is not complete or when the reference has fewer than two seeds)."""
    ref = next((r for r in dt_rows if np.isclose(r["dt_fraction"], reference)), None)
    if ref is None:
        raise ValueError(f"dt_fraction: the reference {reference} is not in the campaign "
                         f"({', '.join(str(r['dt_fraction']) for r in dt_rows)})")
    ref_complete = _complete(ref)
    out = []
    for r in dt_rows:
        c = {"dt_fraction": r["dt_fraction"], "counts": {x: r["response_UC3"].count(x) for x in RESPONSES}}
        c["complete"] = _complete(r)
        within = []                       # per observable: |shift| <= the reference's seed sd (None: unknown)
        for k in OBSERVABLES:
            a, b = _values(r, k), _values(ref, k)
            mean = float(a.mean()) if a.size else np.nan
            sd = float(b.std(ddof=1)) if b.size > 1 else np.nan
            shift = mean - float(b.mean()) if a.size and b.size else np.nan
            c[k] = {"mean": mean, "shift": shift, "ref_sd": sd}
            if k == "n_l" and not a.size and not b.size:
                within.append(True)      # neither liquefies: the counts below compare them
            else:
                within.append(bool(abs(shift) <= sd) if np.isfinite(shift) and np.isfinite(sd) else None)
        # a liquefying seed against one that does not: compare the counts too
        c["liquefied"] = int(liquefied_n_l(r["n_l"]).size)
        counts_ok = (all(abs(c["counts"][x] - ref["response_UC3"].count(x)) <= 1 for x in RESPONSES)
                     and abs(c["liquefied"] - liquefied_n_l(ref["n_l"]).size) <= 1)
        c["failed"] = r.get("failed", 0)
        if c["failed"]:
            c["safe"] = False           # a case that fails at this factor (e.g. a preparation that does not converge)
        else:
            c["safe"] = (None if not (c["complete"] and ref_complete) or None in within
                         else bool(all(within) and counts_ok))
        out.append(c)
    return out


def reading(c: dict, reference: float = REFERENCE) -> str:
    """What :func:`compare` found for one factor: ``"reference"``, ``"one-failed"`` / ``"failed"`` (one /
    several of its cases failed: ``c["failed"]``), ``"same"`` (safe), ``"differs"`` or ``"incomplete"``."""
    if np.isclose(c["dt_fraction"], reference):
        return "reference"
    if c["failed"]:
        return "one-failed" if c["failed"] == 1 else "failed"
    return {True: "same", False: "differs", None: "incomplete"}[c["safe"]]


def table(dt_rows: list[dict], words: dict, reference: float = REFERENCE) -> tuple[list[list[str]], list[str]]:
    """(rows, header) of the book's table: per factor the per-seed values and its :func:`reading` in the
    chapter's ``words`` ({case: text, with a ``{failed}`` field for the count of failed cases})."""
    comp = {c["dt_fraction"]: c for c in compare(dt_rows, reference)}

    def seeds(v, fmt):
        return " ".join("–" if not np.isfinite(x) else ("none" if fmt == "n" and x <= 0 else
                                                       (f"{int(x)}" if fmt == "n" else f"{x:.3f}"))
                        for x in np.asarray(v, float))

    def shift(c, k, fmt):
        s = c[k]["shift"]
        return "–" if not np.isfinite(s) else (f"{s:+.1f}" if fmt == "n" else f"{s:+.3f}") + (
            f" (sd {c[k]['ref_sd']:.1f})" if fmt == "n" else f" (sd {c[k]['ref_sd']:.3f})")

    out = []
    for r in dt_rows:
        c = comp[r["dt_fraction"]]
        verdict = say(words, reading(c, reference), failed=c["failed"]).text
        out.append([f"{r['dt_fraction']:g}", seeds(r["e_UC3"], "e"), shift(c, "e_UC3", "e"),
                    _letters(r["response_UC3"]),
                    seeds(r["e_UC1"], "e"), shift(c, "e_UC1", "e"), seeds(r["n_l"], "n"), shift(c, "n_l", "n"),
                    f"{reference / r['dt_fraction']:.2f}", verdict])
    header = ["dt fraction", "e UC3 per seed", "shift of the mean", "UC3 response per seed",
              "e UC1 per seed", "shift of the mean", "N_L per seed", "shift of the mean",
              "steps relative to the reference", "verdict"]
    return out, header


def size_claims(reference_ds, other_ds, scale: str = "ci") -> tuple[list[list[str]], list[str]]:
    """(rows, header) of the comparison at one ``scale``: per monotonic claim of the size check, the
    outcome per seed (✔ reproduced, ≈ partly, ✘ not, – not run) and the number of seeds that reproduce
    it, in ``reference_ds`` (``size.nc``: the committed files' step) and in ``other_ds``
    (``dt_convergence_size.nc``: a larger step); then per test the response per seed (letters of
    :data:`liqdem.claims.responses.LETTER`) and the void ratio's seed mean ± sd.  The factor of each file is its
    ``config_dt_fraction`` attribute (:data:`REFERENCE` where a file predates it)."""
    from .ensemble import OUTCOME_SYMBOL
    a, b = reference_ds.sel(scale=scale), other_ds.sel(scale=scale)
    rows = []
    for cid in a["claim"].values:
        cells = [str(cid)]
        for d in (a, b):
            o = d["claim_outcome"].sel(claim=cid).values
            cells += [" ".join(OUTCOME_SYMBOL[int(x)] for x in o), f"{int((o == 2).sum())} of {int((o >= 0).sum())}"]
        rows.append(cells)
    for t in a["size_test"].values:
        cells = [f"response, {t}"]
        for d in (a, b):
            cells += [_letters(response_names(d["response"].sel(size_test=t).values)), ""]
        rows.append(cells)
    for t in a["size_test"].values:
        cells = [f"void ratio before shear, {t}"]
        for d in (a, b):
            e = d["void_ratio_before_shear"].sel(size_test=t).values
            e = e[np.isfinite(e)]
            cells += [" ".join(f"{x:.3f}" for x in e), f"{e.mean():.3f} ± {e.std(ddof=1):.3f}" if e.size > 1 else "–"]
        rows.append(cells)
    fa, fb = _file_step(reference_ds), _file_step(other_ds)
    n = int(a["n_particles"].values) if "n_particles" in a else None
    header = [f"{scale} scale" + (f", N = {n}" if n else ""), f"per seed, f = {fa:g}", f"reproduced, f = {fa:g}",
              f"per seed, f = {fb:g}", f"reproduced, f = {fb:g}"]
    return rows, header


def pooled_responses(test: str, files: list) -> dict:
    """Per factor, the responses of ``test`` over every seed of several files: each is a size-check
    file (dimensions size_test × scale × seed; its quick row, at the factor :func:`_file_step` reads)
    or a campaign file with a ``dt_fraction`` dimension (every factor in it).  Returns {factor: {seed:
    response name}}; a seed given twice for one factor must give the same response (ValueError
    otherwise)."""
    out: dict = {}

    def add(f, seeds, codes):
        got = out.setdefault(float(f), {})
        for seed, name in zip((int(x) for x in seeds), response_names(codes)):
            if name is None:
                continue
            if got.get(seed, name) != name:
                raise ValueError(f"{test} seed {seed} at f = {f}: {got[seed]} in one file, {name} in another")
            got[seed] = name

    for ds in files:
        if "size_test" in ds.dims:
            r = ds["response"].sel(size_test=test, scale="quick")
            add(_file_step(ds), r["seed"].values, r.values)
        else:
            d = ds.sel(test=test, scale="quick")
            for f in d["dt_fraction"].values:
                r = d["response"].sel(dt_fraction=f)
                add(f, r["seed"].values, r.values)
    return out


def count_shift(responses: dict, response: str, reference: float = REFERENCE, key: str = "dt_fraction") -> list[dict]:
    """For each setting (``key``: the time-step factor of :func:`pooled_responses`' result, or another
    setting such as the inertial number) against ``reference``: seeds, the number and
    fraction of seeds with ``response``, the fraction's shift, and its tolerance — one standard error of
    a difference of two fractions under no effect, √(p̄(1 − p̄)(1/n₁ + 1/n₂)) with p̄ the pooled fraction.
    For three seeds a side and p̄ = ½ that is 1.2 seeds, the 'at most one' of :func:`compare`; with
    more seeds it grows as a count and shrinks as a fraction.  ``within``: |shift| ≤ tolerance."""
    ref = responses[float(reference)]
    out = []
    for f, got in sorted(responses.items()):
        n1, n2 = len(ref), len(got)
        k1, k2 = sum(v == response for v in ref.values()), sum(v == response for v in got.values())
        p = (k1 + k2) / (n1 + n2) if n1 + n2 else np.nan
        tol = float(np.sqrt(p * (1 - p) * (1 / n1 + 1 / n2))) if n1 and n2 else np.nan
        shift = k2 / n2 - k1 / n1 if n1 and n2 else np.nan
        out.append({key: f, "seeds": sorted(got), "count": k2, "n": n2, "fraction": k2 / n2 if n2 else np.nan,
                    "shift": shift, "tolerance": tol, "within": bool(abs(shift) <= tol) if np.isfinite(tol) else None})
    return out
