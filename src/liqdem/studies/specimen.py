"""Pictures of the specimen: a slab of the sample and its strong-force network at chosen snapshots.

Drawn from the snapshots of the history files (schema 1.1 and later store the particle positions
with every snapshot).  A picture is a slab through the middle of the periodic cell, normal to y and
``SLAB_DIAMETERS`` mean grain diameters thick, seen along y: the axial (compression) direction z is
vertical.  The particles whose centres lie in the slab are drawn as discs of their radius; the
*strong* contacts (f_n above the mean f_n of all contacts of the snapshot, Radjai et al. 1998) whose
contact point lies in the slab are drawn as segments between the two centres, with a line width
proportional to f_n (``WIDTH_AT_MEAN`` points at f_n = ⟨f_n⟩ of that snapshot, so the widths
compare within a picture; ⟨f_n⟩ itself is in each picture's title).  A contact across the periodic
boundary is drawn at both ends, clipped to the cell.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

SLAB_DIAMETERS = 3.0
WIDTH_AT_MEAN = 1.0   # points


def has_positions(ds: xr.Dataset) -> bool:
    return "snapshot_position" in ds


def _require_positions(ds: xr.Dataset, name: str):
    if not has_positions(ds):
        raise ValueError(f"{name}: the snapshots of this history file hold no particle positions (schema "
                         f"{ds.attrs.get('schema_version')}; stored since 1.1.0): rerun the test with "
                         f"`liqdem run {name} --force` to draw the specimen")


def snapshot_strains(ds: xr.Dataset) -> np.ndarray:
    """Shear strain γ = ε_a − ε_r (–) at each snapshot."""
    return ds["shear_strain"].values[ds["snapshot_record"].values]


def pick_uc3_states(ds: xr.Dataset) -> list[tuple[str, int]]:
    """(label, snapshot index) of a statically liquefying test: before shear, nearest the peak of q
    (the peak itself need not be a snapshot), and the last snapshot (liquefaction, or the end)."""
    from ..claims import states
    g = snapshot_strains(ds)
    st = states(ds)
    picks = [("before shear", 0)]
    if st.peak >= 0:
        gpk = float(ds["shear_strain"].values[st.peak])
        picks.append((f"near the peak (γ_peak = {100 * gpk:.2f} %)", int(np.argmin(np.abs(g - gpk)))))
    end = "at liquefaction" if ds.attrs.get("end_reason") == "liquefied" else "at the end"
    picks.append((end, g.size - 1))
    return picks


def nearest_snapshots(ds: xr.Dataset, gammas) -> list[int]:
    """Snapshot indices with shear strain nearest each of ``gammas``."""
    g = snapshot_strains(ds)
    return [int(np.argmin(np.abs(g - x))) for x in gammas]


def slab(ds: xr.Dataset, k: int, thickness: float | None = None) -> dict:
    """Particles and strong contacts of snapshot ``k`` in the mid-y slab (positions wrapped into the cell).

    Returns x, z (m) and radius (m) of the particles in the slab; the segments (S, 2, 2) (x, z end
    points, m) and their normal forces fn (N); fn_mean (N, over all contacts of the snapshot); the
    cell extents (m) and the slab thickness (m).
    """
    from ..export import wrap_into_cell
    from ..protocols.history import snapshot
    r = ds["radius"].values
    h = ds["snapshot_cell"].values[k]
    x = wrap_into_cell(ds["snapshot_position"].values[k], h)
    c = snapshot(ds, k)
    i, j, fn, d = c["i"], c["j"], c["fn"], c["branch"]
    t = SLAB_DIAMETERS * 2.0 * float(r.mean()) if thickness is None else thickness
    y0 = 0.5 * float(h[1, 1])
    inside = np.abs(x[:, 1] - y0) <= 0.5 * t
    fn_mean = float(fn.mean()) if fn.size else 0.0
    strong = fn > fn_mean
    yc = x[i, 1] + d[:, 1] * (r[i] / (r[i] + r[j]))          # y of the contact point (image of i)
    yc = yc - h[1, 1] * np.floor(yc / h[1, 1])
    sel = strong & (np.abs(yc - y0) <= 0.5 * t)
    xi, xj = x[i[sel]], x[j[sel]]
    dd = d[sel]
    seg = np.concatenate([np.stack([xi, xi + dd], axis=1), np.stack([xj - dd, xj], axis=1)])[:, :, [0, 2]]
    fseg = np.concatenate([fn[sel], fn[sel]])
    crossing = np.any(np.abs((xi + dd) - xj) > 1e-12 * float(np.abs(h).max()), axis=1)
    keep = np.concatenate([np.ones(sel.sum(), bool), crossing])  # an interior contact is drawn once
    return {"x": x[inside, 0], "z": x[inside, 2], "radius": r[inside], "segments": seg[keep], "fn": fseg[keep],
            "n_strong": int(sel.sum()), "fn_mean": fn_mean, "extent": (float(h[0, 0]), float(h[2, 2])),
            "thickness": t}


def draw_slab(ax, s: dict, color: str):
    """Draw one slab (from :func:`slab`) on ``ax`` in mm; returns the LineCollection of the contacts."""
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle
    discs = [Circle((1e3 * x, 1e3 * z), 1e3 * r) for x, z, r in zip(s["x"], s["z"], s["radius"])]
    ax.add_collection(PatchCollection(discs, facecolor="0.88", edgecolor="0.6", linewidth=0.4))
    widths = WIDTH_AT_MEAN * s["fn"] / s["fn_mean"] if s["fn_mean"] > 0 else np.zeros(0)
    lc = LineCollection(1e3 * s["segments"], linewidths=widths, colors=color, capstyle="round")
    ax.add_collection(lc)
    lx, lz = 1e3 * s["extent"][0], 1e3 * s["extent"][1]
    ax.plot([0, lx, lx, 0, 0], [0, 0, lz, lz, 0], color="k", lw=0.8)
    ax.set_xlim(0, lx)
    ax.set_ylim(0, lz)
    ax.set_aspect("equal")
    ax.grid(False)
    return lc


def force_network(hist: dict, tests=("UC3", "UC1")):
    """The specimen and its strong-force network: UC3 before shear, near its peak and at liquefaction
    (first row), and each further test of ``tests`` at the snapshots nearest the same shear strains."""
    import matplotlib.pyplot as plt
    from .figures import COLORS, LABELS
    for t in tests:
        _require_positions(hist[t], t)
    lead = hist[tests[0]]
    picks = pick_uc3_states(lead)
    gammas = [float(snapshot_strains(lead)[k]) for _, k in picks]
    fig, axs = plt.subplots(len(tests), len(picks), figsize=(3.3 * len(picks), 3.6 * len(tests)), squeeze=False)
    for row, t in enumerate(tests):
        ds = hist[t]
        ks = [k for _, k in picks] if row == 0 else nearest_snapshots(ds, gammas)
        for col, k in enumerate(ks):
            ax = axs[row, col]
            s = slab(ds, k)
            draw_slab(ax, s, COLORS.get(t, "k"))
            rec = int(ds["snapshot_record"].values[k])
            g = 100 * float(ds["shear_strain"].values[rec])
            what = picks[col][0] if row == 0 else f"as UC3 {picks[col][0].split(' (')[0]}"
            ax.set_title(f"{LABELS.get(t, t)}, γ = {g:.1f} %\n{what}\n"
                         f"p' = {ds['p'].values[rec] / 1e3:.1f} kPa, ⟨f_n⟩ = {1e3 * s['fn_mean']:.3g} mN",
                         fontsize=9)
            ax.set_xlabel("x (mm)", fontsize=9)
            ax.set_ylabel("z, axial (mm)" if col == 0 else "z (mm)", fontsize=9)
            ax.tick_params(labelsize=8)
    return fig


def strong_network(ds: xr.Dataset, k: int) -> tuple[int, float]:
    """(number of strong contacts, f_n > ⟨f_n⟩, in the whole sample at snapshot ``k``; the share of them
    in % whose branch vector lies within 45° of the axial direction z, 29.3 % for an isotropic network)."""
    from ..protocols.history import snapshot
    s = snapshot(ds, k)
    d = s["branch"][s["fn"] > s["fn"].mean()]
    return d.shape[0], 100 * float(np.mean(np.abs(d[:, 2]) > np.cos(np.pi / 4) * np.linalg.norm(d, axis=1)))


def strong_values(hist: dict) -> dict:
    """The numbers of the text on the strong network, by glue name: ``strong_<t>_<state>`` (strong
    contacts) and ``vertical_<t>_<state>`` (% near the vertical) for UC3 before shear, near its peak and
    at its end and UC1 at the snapshots nearest the same strains; ``fn_drop_UC3``, UC3's mean normal
    force before shear over that at its end."""
    k3 = [k for _, k in pick_uc3_states(hist["UC3"])]
    k1 = nearest_snapshots(hist["UC1"], snapshot_strains(hist["UC3"])[k3])
    out = {}
    for t, ks in (("UC3", k3), ("UC1", k1)):
        for name, k in zip(("before", "peak", "end"), ks):
            out[f"strong_{t}_{name}"], out[f"vertical_{t}_{name}"] = strong_network(hist[t], k)
    fn = hist["UC3"]["fn_mean"].values
    rec = hist["UC3"]["snapshot_record"].values
    out["fn_drop_UC3"] = float(fn[rec[k3[0]]]) / float(fn[rec[k3[-1]]])
    return out
