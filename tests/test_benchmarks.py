"""The performance chapter's tables (liqdem.studies.benchmarks, step_checks) on hand-made benchmark
records and on the committed campaign files."""

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import benchmarks as bm
from liqdem.studies import dt_check, step_checks
from liqdem.studies.sources import bench_dir


def _rec(code, n, th, rate):
    return {"code": code, "n_particles": n, "threads": th, "particle_steps_per_s": rate, "dt": 4.2e-8, "steps": 100,
            "wall_s": n * 100 / rate, "peak_rss_mb": 300.0, "clean_runs": 3, "all_runs": 3}


RECS = [_rec("liqdem", 13528, 1, 6e6), _rec("liqdem", 13528, 2, 11e6), _rec("liggghts", 13528, 1, 2.5e6),
        _rec("yade", 13528, 1, 0.5e6), _rec("liqdem-walls", 13528, 1, 5e6), _rec("liqdem", 2000, 1, 7e6),
        _rec("liqdem", 2000, 2, 6.9e6), _rec("liggghts", 13528, 2, 6e6)]
TTS = {"stages": [{"stage": "prepare UC1", "n_particles": 13528, "steps": 1000, "wall_s": 60.0},
                  {"stage": "test UC1", "n_particles": 13528, "steps": 3000, "wall_s": 240.0, "phases": {"shear": 230.2}}],
       "sum_of_stages_s": 300.0, "make_data_wall_s": 900.0, "steps_total": 4000, "particle_steps_total": 5.5e9}


def test_rate_and_headline():
    assert bm.rate(RECS, "liqdem", 13528, 2) == 11e6 and bm.rate(RECS, "yade", 2000, 1) is None
    h = bm.headline({"results": {"records": RECS}, "tts": TTS})
    assert repr(h["perf_vs_liggghts"]) == "2.4" and repr(h["perf_vs_yade"]) == "12" and repr(h["perf_tts"]) == "15"
    assert bm.tts_minutes({"sum_of_stages_s": 120.0, "make_data_wall_s": None}) == 2.0


def test_targets_are_judged_on_their_bounds():
    rows, values = bm.target_rows(RECS, TTS)
    got = {r[0]: (r[1], r[2]) for r in rows}
    assert got["ours ≥ 2 × LIGGGHTS, 1 thread(s), N = 13528"] == ("2.40 ×", "met")
    assert got["ours ≥ 2 × LIGGGHTS, 2 thread(s), N = 13528"] == ("1.83 ×", "not met")
    assert got["ours ≥ 10 × YADE, 1 thread(s), N = 13528"] == ("12.0 ×", "met")
    assert got["walls cost < 10 %, 1 thread(s), N = 13528"] == ("+20 %", "not met")
    assert got["2-thread speed-up ≥ 1.8, N = 13528"] == ("1.83", "met")
    assert got["2 threads no slower than 1, N = 2000"] == ("0.99", "not met")
    assert got["make data SCALE=paper ≤ 12 min (as run)"] == ("15.0 min", "not met")
    assert got["make data SCALE=paper ≤ 12 min (its particle-steps at the benchmark's 2-thread rate)"] == ("8.3 min", "met")
    assert got["cost linear in N within 15 % (1 thread(s), N = 2000, 13528)"][1] == "max/min 1.17: not met"
    assert values["speedup"] == pytest.approx(11 / 6)


def test_record_ratio_and_throughput_rows():
    row = bm.record_rows(RECS[:1])[0]
    assert row[0] == "liqdem (ours)" and row[6] == "6.00" and row[8] == "3/3"
    assert bm.ratio_rows([{"n_particles": 2000, "threads": 1, "liqdem_over_liggghts": 2.104, "walls_cost": 0.061}]) == \
        [[2000, 1, "2.10", "–", "+6 %"]]
    curves = bm.throughput(RECS)
    assert curves[("liqdem", 1)] == ([2000, 13528], [7.0, 6.0]) and ("yade", 2) not in curves


def test_profile_and_stage_rows():
    prof = {"records": [{"n_particles": 13528, "threads": t, "pairs": 43000, "contacts": 31000, "particle_steps_per_s": 6e6,
                         "s": {"step": s, "pair": 0.7 * s, "particle": 0.25 * s, "rest": 1e-5, "rebuild": 0.02,
                               "measure": 0.03}} for t, s in ((1, 2e-3), (2, 1.25e-3))]}
    rows, v = bm.profile_rows(prof)
    assert rows[0][4:8] == ["2.000", "1.400", "0.500", "0.010"] and rows[0][8] == "–"
    assert v["pf_pair_share"] == pytest.approx(70) and v["pf_sum_share"] == pytest.approx(95)
    assert v["pf_pair_speedup"] == pytest.approx(1.6) and np.isnan(v["pf_alt1"])
    assert bm.profile_rows(None) == (None, {})
    st = bm.stage_rows(TTS)
    assert st[0][2] == "1,000" and st[0][4] == "–" and st[1][6] == "shear 230"
    rows, v = bm.tried_rows(TTS, {**TTS, "steps_total": 3000, "sum_of_stages_s": 240.0, "make_data_wall_s": None})
    assert rows[-1] == ["all stages", "4,000", "3,000", "0.75", "300", "240", "0.80"]
    assert v == {"tts_tried_min": 4.0, "tts_ref_min": 15.0}


def test_the_clean_run_is_described_by_its_record():
    tts = {"date_utc": "2026-12-18T11:49:17Z", "nproc": 2,
           "stages": [{"stage": "prepare UC1: expansion", "wall_s": 60.4}, {"stage": "prepare UC1: rearrangement", "wall_s": 7.0},
                      {"stage": "prepare UC2: expansion", "wall_s": 7.6}, {"stage": "prepare UC3: expansion", "wall_s": 5.4},
                      {"stage": "test UC1", "wall_s": 138.0, "threads": 2}]}
    v = bm.clean_run(tts)
    assert {k: repr(x) for k, x in v.items() if k != "tts_first_s"} == {
        "tts_date": "2026-12-18", "tts_nproc": "2", "tts_threads": "2", "tts_first": "prepare UC1: expansion",
        "tts_first_others": "5–8"}
    assert v["tts_first_s"] == 60.4
    assert repr(bm.clean_run(None)["tts_threads"]) == "–" and np.isnan(bm.clean_run(None)["tts_first_s"])
    committed = bm.clean_run(bm.load(bench_dir())["tts"])
    assert repr(committed["tts_first"]).startswith("prepare UC1") and repr(committed["tts_threads"]) != "–"


def test_the_committed_benchmark_records_load():
    b = bm.load(bench_dir())
    assert set(b) == {"results", "profile", "tts", "tried"} and b["results"]["records"]
    assert len(bm.record_rows(b["results"]["records"])) == len(b["results"]["records"])
    said = bm.summary(b)
    assert said["profiled"] == b["profile"]["date_utc"] and said["wall_min"] == b["tts"]["make_data_wall_s"] / 60
    assert bm.summary({"profile": None, "tts": None}) == {}


def test_tried_outcomes_set_the_run_at_0_3_beside_seed_1_of_the_size_check():
    size = xr.Dataset({"void_ratio_before_shear": (("size_test", "scale", "seed"), [[[0.7442]], [[0.79]], [[0.8]]]),
                       "cyclic_initial_liquefaction_cycle": (("scale", "seed"), [[17.0]])},
                      coords={"size_test": ["UC1", "UC2", "UC3"], "scale": ["paper"], "seed": [1]})
    tried = {"stages": [{"stage": "test UC1", "void_ratio_before_shear": 0.74514},
                        {"stage": "test UC1-cyclic", "void_ratio_before_shear": 0.7, "initial_liquefaction_cycle": 18},
                        {"stage": "prepare UC1"}], "note": "n"}
    assert bm.tried_outcomes(tried, size) == {"e": "UC1 0.7442 -> 0.7451", "n_l": "; N_L 17 -> 18", "tried_note": "n"}
    assert bm.tried_outcomes(None, size) == {}


def test_the_step_checks_on_the_committed_files():
    f = step_checks.load_all()
    words = {c: c for c in ("reference", "one-failed", "failed", "same", "differs", "incomplete")}
    conv = step_checks.convergence(f["dt"], words)
    assert dt_check.REFERENCE not in conv["verdicts"] and len(conv["rows"]) == len(dt_check.rows(f["dt"]))
    assert step_checks.convergence(None, words) == {"rows": None, "header": [], "verdicts": {}}
    assert step_checks.size_tables(None, f["size_new"]) == []
    tables_ = step_checks.size_tables(f["size_ref"], f["size_new"])
    assert len(tables_) == len(set(f["size_new"]["scale"].values) & set(f["size_ref"]["scale"].values))
    rows, values = step_checks.pooled_uc3(f["size_ref"], f["size_new"], f["uc3"], f["dt"], {True: "=", False: "≠"})
    pooled = dt_check.pooled_responses("UC3", [f["size_ref"], f["size_new"], f["uc3"], f["dt"]])
    for fr, got in pooled.items():
        flows = sum(v == "flows" for v in got.values())
        assert repr(values[f"uc3_flows_{fr:.1f}"]) == f"{flows} of {len(got)}"
    assert [r[-1] for r in rows if r[0] == f"{dt_check.REFERENCE:.1f}"] == [""]
    within = {f"{r['dt_fraction']:.1f}": r["within"] for r in dt_check.count_shift(pooled, "flows")}
    assert all(r[-1] == {True: "=", False: "≠"}[within[r[0]]] for r in rows if r[0] != f"{dt_check.REFERENCE:.1f}")
    assert [r[-1] for r in conv["rows"]] == [dt_check.reading(c) for c in dt_check.compare(dt_check.rows(f["dt"]))]
    assert step_checks.pooled_uc3(None, None, None, None, {}) == (None, {})
    assert isinstance(step_checks.failures(), list)


def test_the_time_to_solution_records_give_their_dates_and_cores():
    v = bm.record_dates({"tts": {"date_utc": "2026-12-18T11:49:17Z", "nproc": 2, "stages": [{"stage": "a", "wall_s": 1.0}]},
                         "tried": None})
    assert {k: repr(x) for k, x in v.items()} == {"tts_date": "2026-12-18", "tts_nproc": "2", "tried_date": "–",
                                                   "tried_nproc": "–"}
    committed = bm.load(bench_dir())
    v = bm.record_dates(committed)
    assert repr(v["tts_date"]) == committed["tts"]["date_utc"][:10]
    assert repr(v["tried_date"]) == committed["tried"]["date_utc"][:10]
    assert repr(v["tts_nproc"]) == str(committed["tts"]["nproc"])


def test_the_workload_is_read_from_the_records(tmp_path):
    import gzip

    from liqdem.studies import benchmarks as bm
    p = tmp_path / "walls_3.txt.gz"
    with gzip.open(p, "wt") as f:          # box 1 × 1 × 1 m: one sphere inside, one over x = 0, one over z = 1
        f.write("# box 1 1 1\n# N 3\n0.5 0.5 0.5 0.1\n0.05 0.5 0.5 0.1\n0.5 0.5 0.95 0.1\n")
    assert bm.wall_contacts(p) == (2, 3)
    b = bm.load()
    v = bm.workload_values(b)
    peers = {r["n_particles"] for r in b["results"]["records"] if r["code"] in ("yade", "liggghts")}
    assert v["wl_peer_sizes"].text.replace(" ", "").replace("and", ",").split(",") == [str(n) for n in sorted(peers)]
    assert v["wl_damping"].text == f"{b['results']['settings']['local_damping']:g}"
