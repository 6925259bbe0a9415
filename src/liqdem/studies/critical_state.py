"""The critical state line of the rolling-limit map and the state parameter ψ (the plan
``book/campaigns/rolling_scale.md`` asks for them).

From the end of every undrained monotonic test of a map (UC3 at quick scale, one history file per case):

- :func:`end_state`: the mean p′, q and e over the last :data:`WINDOW` of axial strain, and whether that end
  state can place a point on the critical state line (:data:`P_FLOOR`, :data:`ETA_TOL`);
- :func:`fit_csl`: the line e_cs = Γ − λ·ln p′ (p′ in kPa) by least squares, in closed form;
- :func:`read_cases` / :func:`write_end_states`: the end states of every case of some campaign ``cases/``
  folders as one small derived file (the CLI, ``python -m liqdem.studies.critical_state``);
- :func:`analyse`: per s, the line in the global e and in the exact-volume interior e, ψ = e − e_cs(p′0) of
  every sample and the flow boundary in ψ (:func:`liqdem.studies.flow_boundary.fit`); also over all s pooled.

The book's table and figure of them are :mod:`.critical_state_book`.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .flow_boundary import FLOWS, Boundary, fit

WINDOW = 0.02
"""Width (1) of the end window: the last 2 % of axial strain of a test."""

P_FLOOR = 10e3
"""Pa.  The smallest p′ anywhere in the end window of a usable end state: ten times the liquefaction
criterion of the monotonic test (p′ < 1 kPa stops it), a tenth of p′0.  A sample that flows reaches
p′ → 0 within its last 2 % and cannot place a point on e–ln p′; every sample of the map that did not
flow ends far above it (its smallest p′ in the window is above 70 kPa)."""

ETA_TOL = 0.03
"""The largest relative change of the stress ratio η = q/p′ across the end window (mean over its second
half against its first, over their mean) of a usable end state: the end states must lie on a steady
stress ratio, as at critical state.  The non-flowing samples of the map change by under 2 %; a flowing one
by about 10 % as it collapses."""

P_REF = 100.0
"""kPa.  The consolidation pressure p′0 of every sample of the map, where ψ is read when a case does not
record its own p′0."""

MODULE = "liqdem.studies.critical_state"


@dataclass(frozen=True)
class EndState:
    """The end of one test.  ``p``, ``q``, ``p_interior``, ``q_interior``: Pa, means over the window
    (trapezoidal in axial strain); ``e``: the global void ratio (1), its mean (constant in an undrained
    test); ``eta``: q/p′ (1), its mean; ``eta_change``: the relative change of η across the window (second
    half's mean minus the first's, over their mean); ``p_change``: (p′ at the window's end − p′ at its
    start) / mean p′; ``p_min``: the smallest p′ in the window (Pa); ``strain``: the last axial strain (1);
    ``usable`` and ``why`` ("" when usable, else the first criterion it fails)."""

    p: float
    q: float
    e: float
    p_interior: float
    q_interior: float
    eta: float
    eta_change: float
    p_change: float
    p_min: float
    strain: float
    usable: bool
    why: str


def _mean(x, y) -> float:
    """Trapezoidal mean of ``y`` over ``x`` (both (n,), x increasing), exactly rounded sums."""
    dx = np.diff(x)
    span = math.fsum(dx)
    if span <= 0:
        return float(np.mean(y))
    return math.fsum(0.5 * dx * (y[1:] + y[:-1])) / span


def end_state(history, window: float = WINDOW, p_floor: float = P_FLOOR, eta_tol: float = ETA_TOL) -> EndState:
    """The end state of one monotonic test ``history`` (a history Dataset, or any mapping with the record
    columns ``axial_strain`` (1), ``p``, ``q`` (Pa), ``void_ratio`` (1), and optionally ``p_interior``,
    ``q_interior`` (Pa), each (record,)): means over the records with axial strain ≥ the last − ``window``.

    Usable (a point on the critical state line) when the test spans the whole window with at least three
    records in it, p′ stays at or above ``p_floor`` (Pa) throughout it (a flowing sample goes to p′ → 0:
    its e–ln p′ point does not exist), and the stress ratio q/p′ is steady across it (relative change at
    most ``eta_tol``).  The test does not ask p′ itself to be steady: the map's non-flowing samples still
    gain 10–25 % of p′ over their last 2 % (:attr:`EndState.p_change` records it), so their points lie on
    the critical stress ratio but below the critical p′ of their e; the book says so."""
    def col(name):
        return np.asarray(history[name], float) if name in history else None

    ea, p, q, e = (col(k) for k in ("axial_strain", "p", "q", "void_ratio"))
    keep = np.isfinite(ea) & np.isfinite(p) & np.isfinite(q)
    last = float(ea[keep][-1]) if keep.any() else math.nan
    w = keep & (ea >= last - window)
    x = ea[w]
    n = int(w.sum())
    eta_all = q[w] / np.where(p[w] != 0, p[w], np.nan)
    half = x <= 0.5 * (x[0] + x[-1]) if n else np.zeros(0, bool)
    eta1 = _mean(x[half], eta_all[half]) if half.sum() >= 2 else math.nan
    eta2 = _mean(x[~half], eta_all[~half]) if (~half).sum() >= 2 else math.nan
    pm = _mean(x, p[w]) if n >= 2 else math.nan

    def mean_of(name):
        c = col(name)
        return _mean(x, c[w]) if c is not None and n >= 2 else math.nan

    st = dict(p=pm, q=mean_of("q"), e=mean_of("void_ratio"), p_interior=mean_of("p_interior"),
              q_interior=mean_of("q_interior"), eta=_mean(x, eta_all) if n >= 2 else math.nan,
              eta_change=(eta2 - eta1) / (0.5 * (eta1 + eta2)), p_change=(p[w][-1] - p[w][0]) / pm if n >= 2 else math.nan,
              p_min=float(p[w].min()) if n else math.nan, strain=last)
    why = ("the test ends before the window" if not (last >= window and float(ea[keep][0]) <= last - window)
           else "fewer than three records in the window" if n < 3
           else f"p' falls below {p_floor / 1e3:g} kPa (flow)" if not st["p_min"] >= p_floor
           else f"q/p' changes by more than {eta_tol:.0%}" if not abs(st["eta_change"]) <= eta_tol
           else "")
    return EndState(**{k: float(v) for k, v in st.items()}, usable=why == "", why=why)


@dataclass(frozen=True)
class CSL:
    """A critical state line e_cs = ``gamma`` − ``lam``·ln(p′ / 1 kPa), fitted to ``n`` points with the
    root-mean-square residual ``rms`` (1); NaN where fewer than two points with distinct p′."""

    gamma: float
    lam: float
    n: int
    rms: float

    def e_cs(self, p_kpa):
        """The critical void ratio (1) at p′ = ``p_kpa`` (kPa; scalar or array)."""
        return self.gamma - self.lam * np.log(p_kpa)


def fit_csl(e, p_kpa) -> CSL:
    """Least-squares Γ, λ of e = Γ − λ·ln p′ through the points (``p_kpa`` (n,) kPa, ``e`` (n,) 1); points
    with a non-finite value or p′ ≤ 0 are left out.  Closed form with every sum exactly rounded
    (``math.fsum``), so the bits do not depend on numpy's kernels or BLAS."""
    e = np.asarray(e, float)
    p = np.asarray(p_kpa, float)
    keep = np.isfinite(e) & np.isfinite(p) & (p > 0)
    e, x = e[keep], np.log(p[keep])
    n = int(e.size)
    if n < 2:
        return CSL(math.nan, math.nan, n, math.nan)
    xm, em = math.fsum(x) / n, math.fsum(e) / n
    sxx = math.fsum((x - xm) ** 2)
    if sxx == 0:
        return CSL(math.nan, math.nan, n, math.nan)
    lam = -math.fsum((x - xm) * (e - em)) / sxx
    gamma = em + lam * xm
    rms = math.sqrt(math.fsum((e - (gamma - lam * x)) ** 2) / n)
    return CSL(gamma, lam, n, rms)


# --- the derived file -----------------------------------------------------------------------------------

END_VARS = {"p_end": ("p", "Pa", "mean p' over the last 2 % of axial strain"),
            "q_end": ("q", "Pa", "mean q over the last 2 % of axial strain"),
            "void_ratio_end": ("e", "1", "mean global void ratio over the last 2 % of axial strain"),
            "p_interior_end": ("p_interior", "Pa", "mean p' of the interior region over the last 2 %"),
            "q_interior_end": ("q_interior", "Pa", "mean q of the interior region over the last 2 %"),
            "stress_ratio_end": ("eta", "1", "mean q/p' over the last 2 % of axial strain"),
            "stress_ratio_change": ("eta_change", "1", "relative change of q/p' across the window"),
            "p_change": ("p_change", "1", "change of p' across the window over its mean"),
            "p_min_window": ("p_min", "Pa", "smallest p' in the window"),
            "axial_strain_final": ("strain", "1", "last axial strain of the test")}
"""Derived-file variable → (:class:`EndState` field, units, long name)."""


def _coords(ds) -> dict:
    """Grid coordinates of one history: s, μ_prep and seed from its recorded configuration (s: the
    default of :class:`liqdem.params.RollingResistance` where the configuration leaves it out)."""
    from dataclasses import fields

    from ..params import RollingResistance
    cfg = json.loads(ds.attrs["config"])
    s_default = next(f.default for f in fields(RollingResistance) if f.name == "limit_scale")
    return {"rolling_limit_scale": float(cfg["material"]["rolling"].get("limit_scale", s_default)),
            "mu_prep": float(cfg["preparation"]["mu_prep"]), "seed": int(cfg["seed"]), "test": str(ds.attrs["test_id"])}


def read_cases(cases_dirs) -> tuple[list[dict], list[str]]:
    """Every monotonic history ``<case>/<test>.nc`` under the campaign ``cases/`` folders ``cases_dirs``:
    (rows, skipped).  A row holds the case's coordinates (:func:`_coords`), its :class:`EndState`, p′0 (Pa),
    the void ratio before shear, its end reason and the git commit its file records; ``skipped`` names the
    files that are not monotonic histories (a case still running has no file yet)."""
    import xarray as xr
    rows, skipped = [], []
    cols = ["axial_strain", "p", "q", "void_ratio", "p_interior", "q_interior"]
    for d in cases_dirs:
        for f in sorted(Path(d).glob("*/*.nc")):
            with xr.open_dataset(f) as ds:
                if ds.attrs.get("kind") != "history" or ds.attrs.get("protocol") != "monotonic":
                    skipped.append(str(f))
                    continue
                h = {k: ds[k].values for k in cols if k in ds}
                rows.append({**_coords(ds), "end": end_state(h), "p0": float(ds.attrs.get("p0", math.nan)),
                             "void_ratio_before_shear": float(ds.attrs.get("void_ratio_before_shear", math.nan)),
                             "end_reason": str(ds.attrs.get("end_reason", "")),
                             "git_commit": str(ds.attrs.get("git_commit", "unknown"))})
    rows.sort(key=lambda r: (r["test"], r["rolling_limit_scale"], r["mu_prep"], r["seed"]))
    return rows, skipped


def end_states_dataset(rows: list[dict], sources=()):
    """The derived Dataset of ``rows`` (:func:`read_cases`): one ``case`` dimension; coordinates
    ``rolling_limit_scale``, ``mu_prep``, ``seed``, ``test``; the variables of :data:`END_VARS`, ``p0`` (Pa),
    ``void_ratio_before_shear``, ``usable`` (int8, 1 = a point on the critical state line), ``why`` and
    ``end_reason``; attributes: the criteria, this module's name, ``sources`` and the commits the case
    files record (``cases_git_commit``, sorted, comma-separated when several)."""
    import xarray as xr
    n = len(rows)
    names = {"rolling_limit_scale": "factor s on the rolling limit", "mu_prep": "friction coefficient of the preparation",
             "seed": "packing seed", "test": "test"}
    coords = {k: ("case", np.array([r[k] for r in rows], dtype=t),
                  {"long_name": names[k], **({"units": "1"} if t is not str else {})})
              for k, t in (("rolling_limit_scale", float), ("mu_prep", float), ("seed", np.int64), ("test", str))}
    data = {name: ("case", np.array([getattr(r["end"], f) for r in rows], float), {"units": u, "long_name": ln})
            for name, (f, u, ln) in END_VARS.items()}
    data["p0"] = ("case", np.array([r["p0"] for r in rows], float), {"units": "Pa", "long_name": "p' before shear"})
    data["void_ratio_before_shear"] = ("case", np.array([r["void_ratio_before_shear"] for r in rows], float),
                                       {"units": "1", "long_name": "global void ratio before shear"})
    data["usable"] = ("case", np.array([r["end"].usable for r in rows], np.int8),
                      {"units": "1", "long_name": "end state usable as a critical state (1) or not (0)"})
    data["why"] = ("case", np.array([r["end"].why for r in rows], dtype=str), {"long_name": "why not usable"})
    data["end_reason"] = ("case", np.array([r["end_reason"] for r in rows], dtype=str))
    ds = xr.Dataset(data, coords={**coords, "case": ("case", np.arange(n), {"units": "1", "long_name": "case number"})})
    from ..ncio import provenance
    ds.attrs = {"kind": "derived", "title": "end states of monotonic tests (critical state line)",
                "source": MODULE, "sources": " ".join(str(s) for s in sources),
                "cases_git_commit": ", ".join(sorted({r["git_commit"] for r in rows})),
                "window_axial_strain": WINDOW, "p_floor_pa": P_FLOOR, "stress_ratio_tol": ETA_TOL, **provenance()}
    return ds


def write_end_states(cases_dirs, out) -> Path:
    """Read the case histories of ``cases_dirs`` and write their end states to ``out`` atomically
    (temporary file + ``os.replace``, :func:`liqdem.ncio.write_atomic`)."""
    from ..ncio import write_atomic
    rows, _ = read_cases(cases_dirs)
    if not rows:
        raise ValueError(f"no monotonic history under {', '.join(map(str, cases_dirs))}")
    return write_atomic(end_states_dataset(rows, sources=[source_name(d) for d in cases_dirs]), out)


def source_name(cases_dir) -> str:
    """A campaign's ``cases/`` folder as the derived file names it: ``<campaign>/cases`` (the campaign's
    output folder and its cases, the same on every machine), not the path it had on the one that ran it."""
    d = Path(cases_dir).resolve()
    return f"{d.parent.name}/{d.name}"


# --- the analysis per s ---------------------------------------------------------------------------------

def _map_case(maps, s: float, mu: float, seed: int) -> dict | None:
    """The map summary of one case (response, status, exact-volume interior e) from whichever of the map
    files ``maps`` (combined campaign Datasets) holds it; None if none does."""
    from ..claims.responses import RESPONSES
    for m in maps:
        d = m.sel(test="UC3") if "test" in m.dims else m
        d = d.isel(scale=0) if "scale" in d.dims else d
        if s in d["rolling_limit_scale"].values and mu in d["mu_prep"].values and seed in d["seed"].values:
            r = d.sel(rolling_limit_scale=s, mu_prep=mu, seed=seed)
            done = int(r["status"].values) == 0
            return {"done": done, "flowed": done and int(r["response"].values) == RESPONSES.index(FLOWS),
                    "e_interior": float(r["void_ratio_interior_2d50"].values) if done else math.nan}
    return None


@dataclass(frozen=True)
class ScaleResult:
    """The critical state of one s.  ``csl``: the line in the global e
    against the global p′; ``csl_interior``: in the exact-volume interior e (inset 2 d50, before shear:
    assumed unchanged by the undrained test, whose global e is) against the interior p′; ``e_cs``,
    ``e_cs_interior``: the lines at p′0 = :data:`P_REF`; ``psi``, ``psi_interior``, ``flowed``, ``p0_kpa``,
    ``e``, ``e_interior``, ``usable`` (a point of the line): per case (n,); ``boundary``, ``boundary_interior``: the flow boundary in ψ
    (:func:`liqdem.studies.flow_boundary.fit`: ``e_b`` there is ψ_b); ``n_usable`` of ``n``; ``eta`` and
    ``p_change``: the usable end states' mean stress ratio and their p′ change over the window (min, max)."""

    s: float
    n: int
    n_usable: int
    csl: CSL
    csl_interior: CSL
    e_cs: float
    e_cs_interior: float
    psi: np.ndarray
    psi_interior: np.ndarray
    flowed: np.ndarray
    usable: np.ndarray
    e: np.ndarray
    e_interior: np.ndarray
    boundary: Boundary
    boundary_interior: Boundary
    eta: float
    p_change: tuple


def _scale_result(s, d, maps) -> ScaleResult:
    """:class:`ScaleResult` of the cases ``d`` (the derived Dataset's cases of one s)."""
    looked = [_map_case(maps, float(a), float(b), int(c))
              for a, b, c in zip(d["rolling_limit_scale"].values, d["mu_prep"].values, d["seed"].values)]
    done = np.array([x is not None and x["done"] for x in looked])
    flowed = np.array([x is not None and x["flowed"] for x in looked])
    e_int = np.array([x["e_interior"] if x is not None else math.nan for x in looked])
    use = (d["usable"].values == 1) & done
    p, p_int = d["p_end"].values / 1e3, d["p_interior_end"].values / 1e3
    e = d["void_ratio_end"].values
    csl, csl_i = fit_csl(e[use], p[use]), fit_csl(e_int[use], p_int[use])
    p0 = np.where(np.isfinite(d["p0"].values), d["p0"].values / 1e3, P_REF)
    e0 = np.where(done, d["void_ratio_before_shear"].values, np.nan)
    e_int = np.where(done, e_int, np.nan)
    psi, psi_i = e0 - csl.e_cs(p0), e_int - csl_i.e_cs(p0)
    pc = d["p_change"].values[use]
    return ScaleResult(float(s), int(done.sum()), int(use.sum()), csl, csl_i, float(csl.e_cs(P_REF)),
                       float(csl_i.e_cs(P_REF)), psi, psi_i, flowed, use, e0, e_int, fit(psi[done], flowed[done]),
                       fit(psi_i[done], flowed[done]),
                       math.fsum(d["stress_ratio_end"].values[use]) / pc.size if pc.size else math.nan,
                       (float(pc.min()), float(pc.max())) if pc.size else (math.nan, math.nan))


def analyse(end_ds, maps) -> dict:
    """Per s of the derived Dataset ``end_ds`` (:func:`end_states_dataset`), with the responses and interior
    e of the map files ``maps`` (combined campaign Datasets; one, or several each with its own values of s):
    ``{"rows": [ScaleResult per s, ascending], "pooled": Boundary, "pooled_interior": Boundary}``; the
    pooled boundaries are fitted to the ψ of every case of every s, each ψ from its own s's line: whether
    one ψ separates flow from no flow whatever s.  A case the maps do not hold, or hold as not done, is
    left out of n and of the boundaries."""
    maps = [maps] if hasattr(maps, "data_vars") else list(maps)
    d = end_ds.sel(case=end_ds["test"].values == "UC3")
    rows = [_scale_result(s, d.sel(case=d["rolling_limit_scale"].values == s), maps)
            for s in np.unique(d["rolling_limit_scale"].values)]

    def pooled(attr):
        psi = np.concatenate([getattr(r, attr) for r in rows]) if rows else np.zeros(0)
        return fit(psi, np.concatenate([r.flowed for r in rows]) if rows else np.zeros(0, bool))
    return {"rows": rows, "pooled": pooled("psi"), "pooled_interior": pooled("psi_interior")}


def main(argv=None) -> int:
    """``python -m liqdem.studies.critical_state CASES_DIR [CASES_DIR ...] --out FILE.nc``: write the end
    states of every monotonic case history under the campaign ``cases/`` folders, and print them."""
    import argparse
    ap = argparse.ArgumentParser(prog=f"python -m {MODULE}",
                                 description="end states (last 2 % of axial strain) of a map's monotonic tests")
    ap.add_argument("cases", nargs="+", help="campaign cases/ folder(s), one sub-folder per case")
    ap.add_argument("--out", required=True, help="derived NetCDF file to write")
    a = ap.parse_args(argv)
    path = write_end_states(a.cases, a.out)
    import xarray as xr
    ds = xr.load_dataset(path)
    for i in range(ds.sizes["case"]):
        r = ds.isel(case=i)
        print(f"s = {float(r.rolling_limit_scale):g} mu_prep {float(r.mu_prep):g} seed {int(r.seed)}: "
              f"p' {float(r.p_end) / 1e3:7.1f} kPa  q/p' {float(r.stress_ratio_end):.3f} "
              f"(change {float(r.stress_ratio_change):+.3f})  e {float(r.void_ratio_end):.4f}  "
              f"{'usable' if int(r.usable) else str(r.why.values)}")
    print(f"wrote {path}: {ds.sizes['case']} cases, {int(ds.usable.sum())} usable (cases' commit {ds.attrs['cases_git_commit']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
