"""Across tests: the paper's density ordering, and the link of ⟨f_n⟩ to p'/Z (a verification of the physics,
apart from the paper's claims: topic ``verification``)."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import xarray as xr

from .criteria import (CORRELATION_MIN, IDENTITY_RTOL, LIQUEFIED_P, LIQUEFIED_Q, NORMAL_PART_RTOL, NOT_LIQUEFIED_P,
                       outcome_of)
from .responses import liquefied
from .spec import TESTS, ClaimResult, FunctionClaim

# --------------------------------------------------------------------------- density ordering


def _density_ordering(hist, samples=None) -> dict:
    e = {k: float(hist[k].attrs["void_ratio_before_shear"]) for k in ("UC1", "UC2", "UC3")}
    return {"void_ratio": e, "uc3": liquefied(hist["UC3"]), "uc1": liquefied(hist["UC1"]),
            "ordered": e["UC1"] < e["UC2"] < e["UC3"]}


def _density_ordering_text(f: dict) -> str:
    e, l3, l1 = f["void_ratio"], f["uc3"], f["uc1"]
    return (f"void ratios UC1 {e['UC1']:.3f}, UC2 {e['UC2']:.3f}, UC3 {e['UC3']:.3f} (paper 0.745, 0.783, 0.792); "
            f"UC3 p'_min/p'0 = {l3['p_min_ratio']:.3g} (liquefied: {l3['liquefied']}); "
            f"UC1 p'_min/p'0 = {l1['p_min_after_start_ratio']:.3g}")


DENSITY_ORDERING = FunctionClaim(
    claim_id="loose-liquefies-dense-does-not", tests=("UC1", "UC2", "UC3"), topic="cross-check",
    statement="The loosest sample (UC3) liquefies under monotonic loading, the densest (UC1) does not.",
    criterion=f"void ratios ordered UC1 < UC2 < UC3; UC3 liquefied (at its smallest p', p' ≤ {LIQUEFIED_P:g} p'0 "
              f"and q ≤ {LIQUEFIED_Q:g} q_peak); UC1 not (p' > {NOT_LIQUEFIED_P:g} p'0 after the first record).",
    detect=_density_ordering, text=_density_ordering_text,
    verdict=lambda f: outcome_of([f["ordered"], f["uc3"]["liquefied"],
                                  f["uc1"]["p_min_after_start_ratio"] > NOT_LIQUEFIED_P]))

# --------------------------------------------------------------------------- <f_n> tracks p'/Z


def _correlations(histories: Mapping[str, xr.Dataset]) -> tuple[dict, int]:
    """Pearson r of fn_mean against p'/Z over the records with Z > 0, per test; and the number of records."""
    rs, n_rec = {}, 0
    for k, ds in histories.items():
        z = ds["coordination_number"].values
        ok = z > 0
        x = ds["p"].values[ok] / z[ok]
        y = ds["fn_mean"].values[ok]
        rs[k] = float(np.corrcoef(x, y)[0, 1]) if x.size > 2 else float("nan")
        n_rec += int(ok.sum())
    return rs, n_rec


def _trace_errors(histories: Mapping[str, xr.Dataset], samples: Mapping[str, xr.Dataset]) -> tuple[list, list]:
    """Relative errors of Σ(f_n ℓ − F_s·d) = 3p'V and of Σ f_n ℓ = 3p'V at every snapshot with p' > 0.

    V = (1 + e)·V_s from the record's void ratio and the sample's radii (UC1-cyclic uses UC1's sample).
    Periodic cells only: in a walled box the ball–wall contacts carry part of the virial, and the
    snapshots hold the ball–ball contacts alone (the identity with the wall contacts is a physics test,
    ``tests/physics/test_walls.py``).
    """
    exact, normal = [], []
    for k, ds in histories.items():
        s = samples.get("UC1" if k == "UC1-cyclic" else k)
        if s is None or "snapshot_record" not in ds or ds.attrs.get("boundary", "periodic") == "walls":
            continue
        vs = float(np.sum(4.0 / 3.0 * np.pi * s["radius"].values ** 3))
        off = np.append(ds["snapshot_offset"].values, ds.sizes["snapshot_contact"])
        fn = ds["contact_normal_force"].values
        d = ds["contact_branch"].values
        ell = np.linalg.norm(d, axis=1)
        ftd = np.sum(ds["contact_tangential_force"].values * d, axis=1)
        p0 = float(ds.attrs.get("p0", 1e5))
        for n, r in enumerate(ds["snapshot_record"].values):
            a, b = off[n], off[n + 1]
            vol = (1.0 + float(ds["void_ratio"].values[r])) * vs
            rhs = 3.0 * float(ds["p"].values[r]) * vol
            if rhs <= 1e-9 * 3.0 * p0 * vol:
                continue
            fl = float(np.sum(fn[a:b] * ell[a:b]))
            exact.append(abs(fl - float(np.sum(ftd[a:b])) - rhs) / rhs)
            normal.append(abs(fl - rhs) / rhs)
    return exact, normal


def _fn_tracks(hist, samples=None) -> dict:
    rs, n_rec = _correlations(hist)
    f = {"pearson_r": rs, "records": n_rec, "_identity": None,
         "_correlated": all(np.isfinite(r) and r >= CORRELATION_MIN for r in rs.values())}
    exact, normal = _trace_errors(hist, samples) if samples else ([], [])
    f["walled_tests"] = sorted(k for k, ds in hist.items() if ds.attrs.get("boundary", "periodic") == "walls")
    if exact:
        f.update({"_identity": max(exact) <= IDENTITY_RTOL and max(normal) <= NORMAL_PART_RTOL,
                  "identity_snapshots": len(exact), "identity_max_rel_err": float(max(exact)),
                  "normal_part_max_rel_err": float(max(normal))})
    return f


def _fn_tracks_text(f: dict) -> str:
    res = "Pearson r(fn_mean, p'/Z): " + ", ".join(f"{k} {v:.4f}" for k, v in f["pearson_r"].items())
    if f["_identity"] is not None:
        res += (f"; at {f['identity_snapshots']} snapshots Σ(f_n ℓ − F_s·d) = 3p'V holds to "
                f"{f['identity_max_rel_err']:.1e} (tolerance {IDENTITY_RTOL:g}) and Σ f_n ℓ = 3p'V to "
                f"{f['normal_part_max_rel_err']:.1e} (tolerance {NORMAL_PART_RTOL:g})")
    if f.get("walled_tests"):
        res += ("; the Σ f_n ℓ = 3p'V identity is not checked on the walled files (" + ", ".join(f["walled_tests"])
                + "): their snapshots hold no ball–wall contacts")
    return res


FN_TRACKS = FunctionClaim(
    claim_id="fn-tracks-p-over-Z", tests=TESTS, topic="verification", samples=True,
    statement="Verification (physics, not a claim of the paper): the mean normal force follows p'/Z, since "
              "⟨f_n ℓ⟩ = 3p'V/N_c.",
    criterion=f"Pearson r ≥ {CORRELATION_MIN:g} between fn_mean and p'/Z in every test; with the sample files, at "
              f"every snapshot Σ(f_n ℓ − F_s·d) = 3p'V to {IDENTITY_RTOL:g} and Σ f_n ℓ = 3p'V to {NORMAL_PART_RTOL:g} "
              "(relative; periodic files only, a walled file's snapshots hold no ball–wall contacts).",
    detect=_fn_tracks, text=_fn_tracks_text,
    verdict=lambda f: outcome_of([f["_correlated"]] + ([f["_identity"]] if f["_identity"] is not None else [])))


def fn_tracks_p_over_z(histories: Mapping[str, xr.Dataset],
                       samples: Mapping[str, xr.Dataset] | None = None) -> ClaimResult:
    """⟨f_n⟩ tracks p'/Z, over every history given (the claim :data:`FN_TRACKS` on these Datasets)."""
    return FN_TRACKS.decide(histories, samples)


CLAIMS = (DENSITY_ORDERING, FN_TRACKS)
"""The cross-checks, in the order of the status table."""
