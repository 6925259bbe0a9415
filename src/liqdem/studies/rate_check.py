"""Does N_L of UC1-cyclic depend on the cyclic test's rate cap?

The cyclic test runs its deviator servo at an inertial number I ≤ ``cyclic_inertial_number``
(1e-3; a rate floor applies only after initial liquefaction, see :mod:`liqdem.protocols`).  Two
campaigns rerun UC1-cyclic on the same samples with the cap halved to 5e-4:

* ``book/campaigns/cyclic_rate.yaml``: the model-form study's contact_radius rows (periodic and
  walls, the paper's μ_prep), against ``model_form_contact_radius.nc``;
* ``book/campaigns/cyclic_rate_default.yaml``: the book's default configuration (walls, calibrated
  μ_prep), against the robustness campaign (``robustness.nc``, seeds 1–3).

If N_L is a property of the sample and not of the loading rate, halving the cap leaves it unchanged
(within a cycle: the cycle in which the criterion is met can move by one when the path is slightly
different).  Inputs are the combined files in ``book/data/beyond/``; a missing file gives dashes.

The monotonic rate at the paper's size (:func:`monotonic_pairs`): UC3 of the default's paper-size
ensemble (``paper_size_default.nc``, I = 1e-3) against the same samples sheared at I = 5e-4
(``paper_size_default_rate.nc``, both compact ensemble files), judged as the time-step check is: the
fraction of seeds that flow may move by at most one standard error of a difference of two fractions
(:func:`liqdem.studies.dt_check.count_shift`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from . import outcomes, study
from .dt_check import count_shift
from .tables import say
from ..campaign import done_values

SEEDS = (1, 2, 3)


def _campaign_n_l(ds, seeds=SEEDS, **sel) -> np.ndarray:
    """(len(seeds),) N_L of UC1-cyclic in a campaign file at the coordinates ``sel`` (NaN: not done)."""
    if ds is None:
        return np.full(len(seeds), np.nan)
    d = ds.sel(**{k: v for k, v in sel.items() if k in ds.dims})
    d = d.sel(scale="quick") if "scale" in d.dims else d
    d = d.reindex(seed=list(seeds))
    d = d.assign(status=d["status"].fillna(2))
    return done_values(d, "UC1-cyclic", "initial_liquefaction_cycle")


def _robustness_n_l(ds, seeds=SEEDS) -> np.ndarray:
    if ds is None:
        return np.full(len(seeds), np.nan)
    return ds["cyc_initial_liquefaction_cycle"].reindex(seed=list(seeds)).values.astype(float)


def _load(path: Path):
    return xr.load_dataset(path) if path.exists() else None


def pairs(beyond) -> list[dict]:
    """One dict per configuration: ``label``, ``full`` and ``half`` (N_L per seed of :data:`SEEDS` at
    the cap 1e-3 and 5e-4; NaN not run, −1 no initial liquefaction within the cycles run)."""
    beyond = Path(beyond)
    mf, half = _load(beyond / "model_form_contact_radius.nc"), _load(beyond / "cyclic_rate.nc")
    rob, half_d = _load(beyond / "robustness.nc"), _load(beyond / "cyclic_rate_default.nc")
    out = [{"label": f"{b} / contact_radius, the paper's μ_prep (study row)",
            "full": _campaign_n_l(mf, boundary=b, lever_arm="contact_radius"),
            "half": _campaign_n_l(half, boundary=b, lever_arm="contact_radius")} for b in ("periodic", "walls")]
    out.append({"label": "walls / contact_radius, calibrated μ_prep (the default)",
                "full": _robustness_n_l(rob), "half": _campaign_n_l(half_d)})
    return out


def reading(p: dict) -> tuple[str, dict]:
    """What halving the cap did to one configuration of :func:`pairs`, over the seeds run at both caps:
    (case, values).  The case is ``"not-run"`` (no seed at both caps), ``"no-liquefaction"`` (the same,
    and no seed liquefies at either cap: the pair says nothing about the rate), ``"same"`` (the same N_L
    in every seed), ``"within-one"`` (every seed liquefies at both caps and moves by at most one cycle) or
    ``"differs"``; the values are ``n`` (seeds at both caps), ``same`` (seeds with the same N_L) and
    ``shifts``, the change of N_L per seed, signed ("+1 +0 -4"; "→ none" where only the full cap
    liquefies, "none →" where only the half, "0" where neither does)."""
    both = np.isfinite(p["full"]) & np.isfinite(p["half"])
    if not both.any():
        return "not-run", {}
    f, h = p["full"][both], p["half"][both]
    values = {"n": int(both.sum()), "same": int(np.sum(f == h)),
              "shifts": " ".join(f"{int(b - a):+d}" if a > 0 and b > 0 else
                                 ("→ none" if b <= 0 < a else "none →" if a <= 0 < b else "0") for a, b in zip(f, h))}
    if np.array_equal(f, h):
        return ("no-liquefaction" if np.all(f <= 0) else "same"), values
    liq = (f > 0) & (h > 0)
    return ("within-one" if liq.all() and np.all(np.abs(h - f) <= 1) else "differs"), values


def table(beyond, words: dict) -> tuple[list[list[str]], list[str]]:
    """(rows, header) of the book's table: per configuration and seed, N_L at both caps, and the
    configuration's :func:`reading` in the chapter's ``words`` ({case: text with ``{n}``, ``{same}``,
    ``{shifts}`` fields}, :func:`liqdem.studies.tables.say`)."""
    rows = []
    for p in pairs(beyond):
        case, values = reading(p)
        v = say(words, case, **values).text
        for k, s in enumerate(SEEDS):
            rows.append([p["label"] if k == 0 else "", s, study.fmt_cycle(p["full"][k]),
                         study.fmt_cycle(p["half"][k]), v if k == 0 else ""])
    return rows, ["configuration", "seed", "N_L at I ≤ 1e-3", "N_L at I ≤ 5e-4", "halving the cap"]


INERTIAL = {"full": 1e-3, "half": 5e-4}
"""The monotonic inertial numbers of the paper-size rate check: the protocol's and half of it."""


def book_values(beyond) -> dict:
    """What the cyclic chapter says of the rate check: ``values`` by glue name, ``rate_caps`` ("1e-3 → 5e-4":
    the cyclic test's cap by default, :class:`~liqdem.protocols.undrained.CyclicConfig`, and the one of the
    default's campaign spec ``book/campaigns/cyclic_rate_default.yaml``, beside ``beyond``'s folder ``data``)
    and ``rate_seeds`` ("1–3", :data:`SEEDS`); and ``readings``, the :func:`reading` (case, values) of each
    configuration of :func:`pairs` by glue name: ``rate_periodic`` and ``rate_walls`` (the study's rows),
    ``rate_default`` (the default), for the chapter to word."""
    from ..campaign.spec import load_spec
    from ..protocols.undrained import CyclicConfig
    from .tables import Plain, seed_span
    half = load_spec(Path(beyond).parents[1] / "campaigns" / "cyclic_rate_default.yaml").overrides["cyclic_inertial_number"]
    p, e = pairs(beyond), (lambda x: f"{x:.0e}".replace("e-0", "e-"))
    return {"values": {"rate_caps": Plain(f"{e(CyclicConfig().inertial_number)} → {e(half)}"),
                       "rate_seeds": Plain(seed_span(SEEDS))},
            "readings": {k: reading(x) for k, x in zip(("rate_periodic", "rate_walls", "rate_default"), p)}}


def monotonic_pairs(full: xr.Dataset | None, half: xr.Dataset | None, test: str = "UC3") -> list[dict]:
    """Per seed in both compact files: ``seed``, ``e`` (before shear, 1), ``same_sample`` (both files'
    e equal: the same packing sheared at both rates), and for ``full`` and ``half``
    the response (today's classifier on the stored curve), the smallest p' and the last q (Pa); [] when a
    file is missing."""
    if full is None or half is None:
        return []
    resp = {k: dict(zip((int(s) for s in ds["seed"].values), outcomes.responses(ds)[test]))
            for k, ds in (("full", full), ("half", half))}
    out = []
    for s in sorted(set(resp["full"]) & set(resp["half"])):
        if resp["full"][s] is None or resp["half"][s] is None:
            continue
        e = [float(ds["void_ratio_before_shear"].sel(test_all=test, seed=s)) for ds in (full, half)]
        row = {"seed": s, "e": e[0], "same_sample": e[0] == e[1]}
        for k, ds in (("full", full), ("half", half)):
            p, q = (ds[v].sel(test=test, seed=s).values for v in ("rob_p", "rob_q"))
            ok = np.isfinite(p) & np.isfinite(q)
            row[k] = {"response": resp[k][s], "p_min": float(p[ok].min()), "q_end": float(q[ok][-1])}
        out.append(row)
    return out


def monotonic_shift(rows: list[dict], response: str = "flows") -> dict | None:
    """The count shift of ``response`` from I = 1e-3 to 5e-4 over the seeds of :func:`monotonic_pairs`
    (:func:`~liqdem.studies.dt_check.count_shift`'s dict for the half rate, keyed ``inertial_number``;
    ``within``: the shift is within its tolerance), and ``same``, the number of seeds whose response did not change; None
    without rows."""
    if not rows:
        return None
    by_rate = {INERTIAL[k]: {r["seed"]: r[k]["response"] for r in rows} for k in ("full", "half")}
    shift = next(c for c in count_shift(by_rate, response, reference=INERTIAL["full"], key="inertial_number")
                 if c["inertial_number"] == INERTIAL["half"])
    return {**shift, "same": sum(r["full"]["response"] == r["half"]["response"] for r in rows)}
