"""The benchmark records as the performance chapter's tables and numbers.

Inputs: ``bench/results.json`` (throughput of ours, LIGGGHTS and YADE: records of code, N, threads,
time step (s), steps, wall time (s), particle-steps per second, peak RSS (MB)), ``bench/profile.json``
(the step's parts in seconds per call), ``bench/time_to_solution.json`` (the stages of ``make data
SCALE=paper``: steps and wall seconds) and ``bench/time_to_solution_f0.3.json`` (the same at the time-step
factor 0.3).  Rates in the rows are in millions of particle-steps per second, times in ms, s or min as
each header says.
"""

from __future__ import annotations

from ..paper import TABLE1
from .sources import bench_dir, load_json
from .tables import Plain

N_PAPER = TABLE1.n_particles
"""The paper's number of particles (its Table 1), the size the targets are judged at."""
NAMES = {"liqdem": "liqdem (ours)", "liqdem-walls": "liqdem, six walls (ours)", "yade": "YADE", "liggghts": "LIGGGHTS"}
RECORD_HEADER = ["code", "N", "threads", "dt (s)", "steps", "wall (s)", "M particle-steps/s", "peak RSS (MB)",
                 "clean/all runs"]
RATIO_HEADER = ["N", "threads", "ours / LIGGGHTS", "ours / YADE",
                "walls cost (ours, walled over periodic time per particle-step − 1)"]
TARGET_HEADER = ["target", "measured", ""]
PROFILE_HEADER = ["N", "threads", "list pairs", "contacts", "step (ms)", "pair kernel (ms)", "particle kernel (ms)",
                  "rest (ms)", "both kernels in turn (ms)", "one rebuild (ms)", "one measure() (ms)",
                  "M particle-steps/s"]
STAGE_HEADER = ["stage", "N", "steps", "wall (s)", "M particle-steps/s", "median I", "phases (s)"]
TRIED_HEADER = ["stage", "steps, f = 0.2", "steps, f = 0.3", "ratio", "wall (s), f = 0.2", "wall (s), f = 0.3", "ratio"]


def load(d=None) -> dict:
    """The four records of ``bench/`` (or ``d``) by name: ``results``, ``profile``, ``tts`` and ``tried``
    (None where a file is missing)."""
    d = bench_dir() if d is None else d
    return {"results": load_json(d / "results.json"), "profile": load_json(d / "profile.json"),
            "tts": load_json(d / "time_to_solution.json"), "tried": load_json(d / "time_to_solution_f0.3.json")}


def rate(recs: list[dict], code: str, n: int, threads: int) -> float | None:
    """Particle-steps per second of ``code`` at ``n`` particles and ``threads``; None if not benchmarked."""
    r = [x for x in recs if x["code"] == code and x["n_particles"] == n and x["threads"] == threads]
    return r[0]["particle_steps_per_s"] if r else None


def tts_minutes(tts: dict) -> float:
    """Minutes of ``make data SCALE=paper`` as run (its wall time, else the sum of its stages)."""
    return (tts.get("make_data_wall_s") or tts["sum_of_stages_s"]) / 60


def headline(b: dict) -> dict:
    """The summary box's numbers: ours over LIGGGHTS (1 decimal) and over YADE (integer) at N = 13 528
    and one thread ("–" where the peer is missing), and the minutes of the whole paper."""
    recs = b["results"]["records"]
    one = {c: rate(recs, c, N_PAPER, 1) for c in ("liqdem", "liggghts", "yade")}
    return {"perf_vs_liggghts": Plain(f"{one['liqdem'] / one['liggghts']:.1f}" if one["liggghts"] else "–"),
            "perf_vs_yade": Plain(f"{one['liqdem'] / one['yade']:.0f}" if one["yade"] else "–"),
            "perf_tts": Plain(f"{tts_minutes(b['tts']):.0f}")}


def record_rows(recs: list[dict]) -> list[list]:
    """One row per benchmark record (:data:`RECORD_HEADER`)."""
    return [[NAMES.get(r["code"], r["code"]), r["n_particles"], r["threads"], f"{r['dt']:.3g}", r["steps"],
             f"{r['wall_s']:.2f}", f"{r['particle_steps_per_s'] / 1e6:.2f}",
             f"{r['peak_rss_mb']:.0f}" if r.get("peak_rss_mb") else "–", f"{r['clean_runs']}/{r['all_runs']}"]
            for r in recs]


def ratio_rows(ratios: list[dict]) -> list[list]:
    """One row per (N, threads) of the same invocation's ratios (:data:`RATIO_HEADER`)."""
    def two(r, k):
        return f"{r[k]:.2f}" if r.get(k) else "–"
    return [[r["n_particles"], r["threads"], two(r, "liqdem_over_liggghts"), two(r, "liqdem_over_yade"),
             f"{100 * r['walls_cost']:+.0f} %" if r.get("walls_cost") is not None else "–"] for r in ratios]


def throughput(recs: list[dict]) -> dict:
    """{(code, threads): (N values, M particle-steps/s)} sorted by N, for every benchmarked pair."""
    out = {}
    for code in NAMES:
        for th in (1, 2):
            pts = sorted((r["n_particles"], r["particle_steps_per_s"] / 1e6) for r in recs
                         if r["code"] == code and r["threads"] == th)
            if pts:
                out[(code, th)] = tuple(map(list, zip(*pts)))
    return out


def _met(ok: bool) -> str:
    return "met" if ok else "not met"


def target_rows(recs: list[dict], tts: dict | None) -> tuple[list[list[str]], dict]:
    """The performance targets, one row each (target, measured, met / not met), and ``{"speedup": the
    2-thread over 1-thread rate of ours at N = 13 528}`` where both were benchmarked."""
    n, rows, values = N_PAPER, [], {}
    for th in (1, 2):
        o, li, y = rate(recs, "liqdem", n, th), rate(recs, "liggghts", n, th), rate(recs, "yade", n, th)
        if o and li:
            rows.append([f"ours ≥ 2 × LIGGGHTS, {th} thread(s), N = {n}", f"{o / li:.2f} ×", _met(o / li >= 2)])
        if o and y:
            rows.append([f"ours ≥ 10 × YADE, {th} thread(s), N = {n}", f"{o / y:.1f} ×", _met(o / y >= 10)])
    for th in (1, 2):
        o, w = rate(recs, "liqdem", n, th), rate(recs, "liqdem-walls", n, th)
        if o and w:
            rows.append([f"walls cost < 10 %, {th} thread(s), N = {n}", f"{100 * (o / w - 1):+.0f} %",
                         _met(o / w - 1 < 0.10)])
    o1, o2 = rate(recs, "liqdem", n, 1), rate(recs, "liqdem", n, 2)
    if o1 and o2:
        rows.append([f"2-thread speed-up ≥ 1.8, N = {n}", f"{o2 / o1:.2f}", _met(o2 / o1 >= 1.8)])
        values["speedup"] = o2 / o1
    s1, s2 = rate(recs, "liqdem", 2000, 1), rate(recs, "liqdem", 2000, 2)
    if s1 and s2:
        rows.append(["2 threads no slower than 1, N = 2000", f"{s2 / s1:.2f}", _met(s2 >= s1)])
    for th in (1, 2):
        ns = sorted({r["n_particles"] for r in recs if r["code"] == "liqdem" and r["threads"] == th})
        if len(ns) > 1:
            per = [rate(recs, "liqdem", k, th) for k in ns]
            rows.append([f"cost linear in N within 15 % ({th} thread(s), N = {', '.join(map(str, ns))})",
                         " / ".join(f"{p / 1e6:.2f} M" for p in per),
                         f"max/min {max(per) / min(per):.2f}: " + _met(max(per) / min(per) <= 1.15)])
    if tts is not None:
        wall = tts_minutes(tts) * 60
        rows.append(["make data SCALE=paper ≤ 12 min (as run)", f"{wall / 60:.1f} min", _met(wall <= 720)])
        if tts.get("particle_steps_total") and rate(recs, "liqdem", n, 2):
            est = tts["particle_steps_total"] / rate(recs, "liqdem", n, 2)
            rows.append(["make data SCALE=paper ≤ 12 min (its particle-steps at the benchmark's 2-thread rate)",
                         f"{est / 60:.1f} min", _met(est <= 720)])
    return rows, values


def profile_rows(prof: dict | None) -> tuple[list[list] | None, dict]:
    """The step profile: a row per (N, threads) (:data:`PROFILE_HEADER`, times in ms) and the numbers of
    the text by glue name: at one thread the pair and particle kernels' shares of a step and their sum
    (%), the rest, the two kernels in turn and the compiled step (ms); with two threads too, each
    kernel's speed-up and the rest (ms).  None and no values without the file."""
    if prof is None:
        return None, {}
    rows = []
    for r in prof["records"]:
        s = {k: 1e3 * v for k, v in r["s"].items()}
        rows.append([r["n_particles"], r["threads"], r["pairs"], r["contacts"], f"{s['step']:.3f}", f"{s['pair']:.3f}",
                     f"{s['particle']:.3f}", f"{s['rest']:.3f}", f"{s['alternating']:.3f}" if "alternating" in s else "–",
                     f"{s['rebuild']:.1f}", f"{s['measure']:.1f}", f"{r['particle_steps_per_s'] / 1e6:.2f}"])
    by = {r["threads"]: {k: 1e3 * v for k, v in r["s"].items()} for r in prof["records"]}
    one, two = by.get(1), by.get(2)
    values = {}
    if one:
        values.update(pf_pair_share=100 * one["pair"] / one["step"], pf_part_share=100 * one["particle"] / one["step"],
                      pf_rest1=one["rest"], pf_alt1=one.get("alternating", float("nan")), pf_step1=one["step"],
                      pf_sum_share=100 * (one["pair"] + one["particle"]) / one["step"])
    if one and two:
        values.update(pf_pair_speedup=one["pair"] / two["pair"], pf_part_speedup=one["particle"] / two["particle"],
                      pf_rest2=two["rest"])
    return rows, values


def stage_rows(tts: dict | None) -> list[list] | None:
    """The stages of ``make data SCALE=paper`` (:data:`STAGE_HEADER`); the phases of a stage that took at
    least half a second, in s.  None without the record."""
    if tts is None:
        return None
    rows = []
    for r in tts["stages"]:
        ph = r.get("phases") or {}
        rows.append([r["stage"], r["n_particles"], f"{r['steps']:,}", f"{r['wall_s']:.0f}",
                     f"{r['particle_steps_per_s'] / 1e6:.2f}" if r.get("particle_steps_per_s") else "–",
                     f"{r['inertial_number_median']:.1e}" if "inertial_number_median" in r else "",
                     ", ".join(f"{k} {v:.0f}" for k, v in ph.items() if v >= 0.5)])
    return rows


def tried_rows(tts: dict | None, tried: dict | None) -> tuple[list[list[str]] | None, dict]:
    """Steps and wall time of each stage at the time-step factors 0.2 (``tts``) and 0.3 (``tried``) with
    their ratios, and the whole; values ``tts_tried_min`` and ``tts_ref_min`` (minutes of make data at
    0.3 and 0.2).  None and no values without a record."""
    if tts is None or tried is None:
        return None, {}
    by_ref = {r["stage"]: r for r in tts["stages"]}
    rows = []
    for r in tried["stages"]:
        o = by_ref.get(r["stage"])
        if o:
            rows.append([r["stage"], f"{o['steps']:,}", f"{r['steps']:,}", f"{r['steps'] / o['steps']:.2f}",
                         f"{o['wall_s']:.0f}", f"{r['wall_s']:.0f}", f"{r['wall_s'] / o['wall_s']:.2f}"])
    rows.append(["all stages", f"{tts['steps_total']:,}", f"{tried['steps_total']:,}",
                 f"{tried['steps_total'] / tts['steps_total']:.2f}", f"{tts['sum_of_stages_s']:.0f}",
                 f"{tried['sum_of_stages_s']:.0f}", f"{tried['sum_of_stages_s'] / tts['sum_of_stages_s']:.2f}"])
    return rows, {"tts_tried_min": tts_minutes(tried), "tts_ref_min": tts_minutes(tts)}


def tried_outcomes(tried: dict | None, size) -> dict:
    """What the run at 0.3 gave against seed 1 of ``size.nc``'s paper scale (the run at 0.2, equal bit for
    bit to it): ``e`` ("UC1 e at 0.2 -> e at 0.3, …", 4 decimals, before shear), ``n_l`` ("; N_L a -> b", ""
    without the cyclic test) and the record's note (``tried_note``); empty without the records."""
    if tried is None or size is None:
        return {}
    ref = size.sel(scale="paper", seed=1)
    got = {r["stage"][5:]: r for r in tried["stages"] if r["stage"].startswith("test ") and "void_ratio_before_shear" in r}
    e = ", ".join(f"{t} {float(ref['void_ratio_before_shear'].sel(size_test=t)):.4f} -> "
                  f"{got[t]['void_ratio_before_shear']:.4f}" for t in ("UC1", "UC2", "UC3") if t in got)
    n_l = (f"; N_L {float(ref['cyclic_initial_liquefaction_cycle']):.0f} -> {got['UC1-cyclic']['initial_liquefaction_cycle']}"
           if "UC1-cyclic" in got else "")
    return {"e": e, "n_l": n_l, "tried_note": tried.get("note", "")}


def summary(b: dict) -> dict:
    """The lines under the tables: ``profiled`` (the profile's date), and of the paper-scale record
    ``sum_min`` and ``wall_min`` (minutes, the sum of its stages and make data as a whole), ``nproc``,
    ``date`` and ``tts_note``; a key is missing where its record is."""
    out = {}
    if b["profile"]:
        out["profiled"] = b["profile"]["date_utc"]
    t = b["tts"]
    if t:
        out.update(sum_min=t["sum_of_stages_s"] / 60, wall_min=t["make_data_wall_s"] / 60, nproc=t["nproc"],
                   date=t["date_utc"], tts_note=t.get("note", ""))
    return out


def clean_run(tts: dict | None) -> dict:
    """What the paper-scale record says of the run it timed, by glue name: ``tts_date`` (the day, UTC),
    ``tts_nproc`` (cores), ``tts_threads`` (the threads its stages record, '2'), ``tts_first`` (the first
    stage's name), ``tts_first_s`` (its wall seconds, a float) and ``tts_first_others`` (the wall seconds of
    the same stage of the other samples, 'a–b'); "–" (NaN for the seconds) without the record."""
    if not tts:
        return {"tts_date": Plain("–"), "tts_nproc": Plain("–"), "tts_threads": Plain("–"), "tts_first": Plain("–"),
                "tts_first_s": float("nan"), "tts_first_others": Plain("–")}
    stages = tts["stages"]
    first = stages[0]["stage"]
    kind = first.split(":", 1)[-1]
    others = [r["wall_s"] for r in stages[1:] if r["stage"].split(":", 1)[-1] == kind]
    threads = sorted({r["threads"] for r in stages if "threads" in r})
    return {"tts_date": Plain(tts["date_utc"][:10]), "tts_nproc": Plain(str(tts["nproc"])),
            "tts_threads": Plain(" / ".join(map(str, threads)) or "–"), "tts_first": Plain(first),
            "tts_first_s": float(stages[0]["wall_s"]),
            "tts_first_others": Plain(f"{min(others):.0f}–{max(others):.0f}" if others else "–")}


def record_dates(b: dict) -> dict:
    """The day (UTC) and the cores of the two time-to-solution records of ``b`` (:func:`load`), by glue
    name: ``tts_date`` and ``tts_nproc`` of the default's run, ``tried_date`` and ``tried_nproc`` of the
    trial at the larger step; "–" where a record is missing."""
    tts, tried = clean_run(b.get("tts")), clean_run(b.get("tried"))
    return {"tts_date": tts["tts_date"], "tts_nproc": tts["tts_nproc"],
            "tried_date": tried["tts_date"], "tried_nproc": tried["tts_nproc"]}


def wall_contacts(packing) -> tuple[int, int]:
    """(spheres that overlap a wall, spheres) of a walled packing file (``bench/packings/walls_N.txt.gz``:
    a ``# box Lx Ly Lz`` line (m), then x y z r per sphere (m), the walls at 0 and L on each axis)."""
    import gzip

    import numpy as np
    with gzip.open(packing, "rt") as f:
        box = np.array([float(v) for v in f.readline().split()[2:5]])
    a = np.loadtxt(packing)
    x, r = a[:, :3], a[:, 3:4]
    return int((((x - r) < 0) | ((x + r) > box)).any(axis=1).sum()), len(a)


def workload_values(b: dict) -> dict:
    """The benchmark's workload as the chapter states it, from its records (:func:`load`): ``wl_peer_sizes``
    (the particle counts the peers ran, "2000 and 13 528"), ``wl_own_sizes`` (those only ours ran, "54 112";
    "" for none), ``wl_damping`` (the local damping of ours and YADE), ``prof_n`` (the profiled packing's
    particles), ``wl_paper_n`` (the paper's, :data:`N_PAPER`) and ``wall_touch`` / ``wall_n`` (spheres overlapping a wall in the walled packing, of all)."""
    from .status_tables import particles
    from .tables import and_list
    recs = b["results"]["records"]
    peers = sorted({r["n_particles"] for r in recs if r["code"] in ("yade", "liggghts")})
    own = sorted({r["n_particles"] for r in recs} - set(peers))
    out = {"wl_peer_sizes": Plain(and_list([particles(n) for n in peers])),
           "wl_own_sizes": Plain(and_list([particles(n) for n in own])),
           "wl_damping": Plain(f"{b['results']['settings']['local_damping']:g}"), "wl_paper_n": Plain(particles(N_PAPER))}
    if b.get("profile"):
        out["prof_n"] = Plain(particles(b["profile"]["records"][0]["n_particles"]))
    walled = bench_dir() / "packings" / f"walls_{max(peers)}.txt.gz"
    if walled.exists():
        touch, n = wall_contacts(walled)
        out.update({"wall_touch": Plain(particles(touch)), "wall_n": Plain(particles(n))})
    return out
