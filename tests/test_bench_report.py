"""The benchmark's summary (bench/report.py) on hand-made runs: medians over clean runs only, the ratios
ours / peer from one set of runs, and a table that says when no run was clean."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import report  # noqa: E402


def _run(code, wall, clean=True, n=1000, t=1, ok=True):
    return dict(code=code, n_particles=n, threads=t, ok=ok, clean=clean, wall_s=wall, dt=1e-7,
                peak_rss_mb=100.0, steps=100)


def test_median_over_clean_runs_and_ratios():
    runs = [_run("liqdem", 1.0), _run("liqdem", 3.0), _run("liqdem", 0.1, clean=False),
            _run("liggghts", 4.0), _run("yade", 8.0), _run("yade", 10.0), _run("yade", 12.0),
            _run("liqdem-walls", 2.5)]
    confs = [("liqdem", 1000, 1), ("liggghts", 1000, 1), ("yade", 1000, 1), ("liqdem-walls", 1000, 1)]
    records, ratios = report.summarise(runs, confs, steps=100)
    ours = next(r for r in records if r["code"] == "liqdem")
    assert ours["wall_s"] == 2.0 and ours["clean_runs"] == 2 and ours["all_runs"] == 3   # the fast dirty run left out
    assert ours["particle_steps_per_s"] == pytest.approx(1000 * 100 / 2.0)
    (row,) = ratios
    assert row["liqdem_over_liggghts"] == pytest.approx(2.0)
    assert row["liqdem_over_yade"] == pytest.approx(5.0)
    assert row["walls_cost"] == pytest.approx(0.25)


def test_no_clean_run_is_marked_and_a_failed_code_has_no_ratio():
    runs = [_run("liqdem", 1.0, clean=False), _run("yade", None, ok=False)]
    runs[1]["error"] = "yade not installed"
    records, ratios = report.summarise(runs, [("liqdem", 1000, 1), ("yade", 1000, 1)], steps=100)
    assert records[0]["statistics_over"] == "all runs (none clean)"
    assert records[1]["wall_s"] is None and records[1]["error"] == "yade not installed"
    assert ratios == []
    machine = dict(date_utc="2026-12-25T00:00:00Z", nproc=2, platform="Linux")
    settings = dict(strain_rate=1.0, warmup=10, steps=100, repeats=1, clean_threshold=0.25)
    md = report.markdown(records, ratios, machine, settings, ["yade skipped: yade not installed"])
    assert "| liqdem | 1000 | 1 |" in md and "0/1 * |" in md and "* yade skipped" in md
