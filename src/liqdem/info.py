"""What ``liqdem info`` and ``liqdem run`` say about a valid liqdem file, by kind (lines of text)."""

from __future__ import annotations

import json


def caveats(ds) -> list[str]:
    """What a reader of a history must know before trusting its numbers (printed by run and info)."""
    out = []
    if int(ds.attrs.get("preparation_converged", 1)) == 0:
        out.append("WARNING: the preparation of this sample did not converge (run with --allow-unconverged)")
    if int(ds.attrs.get("q_amplitude_reached", 1)) == 0:
        first = ds["cycle"].values == 1
        q1 = ds["q"].values[first]
        # api.amplitude_reached keeps cycle 1 as the liquefaction cycle only when p' fell by the r_u rule in it
        fate = ("no liquefaction cycle" if int(ds.attrs.get("initial_liquefaction_cycle", -1)) <= 0 else
                f"p' fell to {ds['p'].values[first].min() / 1e3:.2f} kPa in it, so the pore-"
                "pressure rule puts initial liquefaction in cycle 1")
        out.append(f"WARNING: the deviator amplitude {float(ds.attrs['q_amplitude']) / 1e3:g} kPa was not reached "
                   f"(q between {q1.min() / 1e3:.1f} and {q1.max() / 1e3:.1f} kPa in cycle 1 before the axial "
                   f"strain limit): the sample cannot carry it; no cyclic loading, {fate}")
    return out


def _history(ds):
    from .api import summary
    s, a = summary(ds), ds.attrs
    out = [f"test {s['test_id']} ({a.get('protocol')}, scale {a.get('scale')}), {s['records']} records, "
           f"void ratio before shear {s['void_ratio_before_shear']:.4f}",
           f"peak q {s['q_peak'] / 1e3:.2f} kPa, min q after peak {s['q_min_after_peak'] / 1e3:.2f} kPa, "
           f"final p' {s['p_final'] / 1e3:.2f} kPa, final axial strain {s['axial_strain_final']:.4f}"]
    if a.get("protocol") == "cyclic" and "q_amplitude" in a:
        p0 = float(a.get("p0", 1e5))
        out.append(f"cyclic amplitude q_amp {float(a['q_amplitude']) / 1e3:g} kPa: CSR = q_amp/(2 p'0) = "
                   f"{float(a['q_amplitude']) / (2 * p0):.3g} at p'0 = {p0 / 1e3:g} kPa")
    if "initial_liquefaction_cycle" in s and int(a.get("q_amplitude_reached", 1)):
        n = s["initial_liquefaction_cycle"]
        out.append(f"cycles {s['cycles']}, " + (f"initial liquefaction in cycle {n}" if n > 0 else "no liquefaction")
                   + f" ({a.get('liquefaction_criterion')})")
    out.append(f"ended by: {s['end_reason']}; wall time {a.get('test_wall_s', float('nan')):.0f} s"
               + (f"; resumed at step {a['resumed_at_step']}" if int(a.get("resumed_at_step", -1)) >= 0 else ""))
    return out + caveats(ds)


def _sample(ds):
    from .api import unconverged_stages
    a = ds.attrs
    out = [f"stage {a.get('stage')}, void ratio {a.get('void_ratio'):.4f}, p' {a.get('p') / 1e3:.2f} kPa, "
           f"{ds.sizes.get('pair', 0)} neighbour pairs"]
    if int(a.get("preparation_converged", 1)) == 0:
        out.append("WARNING: the preparation did NOT converge: " + "; ".join(unconverged_stages(a))
                   + " (liqdem run refuses it unless --allow-unconverged)")
    return out


def _checkpoint(ds):
    a = ds.attrs
    cfg = json.loads(a["run_config"]) if a.get("run_config") else {}
    return [f"checkpoint of test {a.get('test_id')} ({a.get('protocol')}, scale {cfg.get('scale')}, seed "
            f"{cfg.get('seed')}) at step {int(ds['step'].values)}, {ds.sizes.get('record', 0)} records, "
            f"sample {a.get('sample_file')}",
            "resume: liqdem run ... --resume with the same options (a different configuration is refused)"]


def _campaign(ds):
    st = ds["status"].values.ravel()
    grid = ", ".join(f"{d} {ds.sizes[d]}" for d in ds["status"].dims)
    return [f"{ds.attrs.get('title')}: grid {grid}; {int((st == 0).sum())} done, {int((st == 1).sum())} failed, "
            f"{int((st == 2).sum())} missing"]


def _ensemble(ds):
    return [f"{ds.attrs.get('note')}; {ds.attrs.get('runs')} runs, variables: {', '.join(sorted(ds.data_vars))[:200]}"]


_BY_KIND = {"history": _history, "sample": _sample, "checkpoint": _checkpoint, "campaign": _campaign,
            "ensemble": _ensemble}


def describe(ds) -> list[str]:
    """The lines ``liqdem info`` prints under a valid file's header, by its kind."""
    return _BY_KIND.get(ds.attrs.get("kind"), lambda ds: [])(ds)
