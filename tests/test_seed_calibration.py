"""liqdem.studies.seed_calibration: the seed-mean secant, the size offsets of the walled row, the record."""

import json

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import figures, seed_calibration as sc, study

BEYOND = figures.repo_root() / "book" / "data" / "beyond"


def _fake_evaluate(calls):
    """e(μ, seed) = 0.60 + 0.6 μ − 0.4 μ² + a seed's offset: smooth in μ, scattered across seeds."""
    def evaluate(row, jobs, samples_dir, workers=2):
        calls.append(dict(jobs))
        out = []
        for mu in jobs:
            e = np.array([0.60 + 0.6 * mu - 0.4 * mu ** 2 + 0.003 * (k - 2) for k in row.seeds])
            out.append({"mu_prep": float(mu), "e": float(e.mean()), "e_std": float(e.std(ddof=1)),
                        "e_seeds": list(e), "e_interior": None, "seeds": list(row.seeds), "converged": True,
                        "wall_s": 1.0, "files": []})
        return out
    return evaluate


def test_the_secant_meets_each_target_on_the_seed_mean_in_lock_step(monkeypatch):
    calls = []
    monkeypatch.setattr(sc, "evaluate", _fake_evaluate(calls))
    row = sc.Row("walls", "contact_radius", "quick", (1, 2, 3))
    targets = {"UC1": 0.70, "UC2": 0.72, "UC3": 0.90}                # UC3 out of reach for μ ≤ 0.32
    rec = sc.calibrate(row, targets, "unused", tol=0.002, log=lambda *_: None)
    s = rec["samples"]
    for k in ("UC1", "UC2"):
        mu = s[k]["mu_prep"]
        assert s[k]["within_tol"] and abs(0.60 + 0.6 * mu - 0.4 * mu ** 2 - targets[k]) <= 0.002
        assert len(s[k]["e_seeds"]) == 3 and np.isclose(np.mean(s[k]["e_seeds"]), s[k]["e"])
    assert not s["UC3"]["within_tol"] and s["UC3"]["mu_prep"] == pytest.approx(0.32)
    assert calls[0] == {0.12: "UC1", 0.18: "UC2", 0.20: "UC3"}    # the paper's μ_prep first
    mus = [p["mu_prep"] for p in rec["evaluations"]]
    assert len(mus) == len(set(mus)) == sum(len(c) for c in calls)  # every μ_prep prepared once
    assert all(len(c) <= 3 for c in calls) and rec["iterations"] <= 6


def test_size_offsets_are_quick_minus_paper_scale_walled_e_per_seed():
    """Checked by what the offset must do, not by computing it again: lowering every paper-scale walled e of
    one sample by c raises that sample's offset by exactly c and leaves the others; a paper-scale seed
    without a quick counterpart is not used; the smaller box is looser."""
    ds = study.load(BEYOND)
    checks = xr.load_dataset(BEYOND / "preparation_checks.nc")
    off = sc.size_offsets(ds, checks, "contact_radius")
    assert set(off) == {"UC1", "UC2", "UC3"} and all(v > 0 for v in off.values())
    rows = (checks["group"].values == "paper_walls") & (checks["sample"].values == "UC2") \
        & (checks["lever_arm"].values == "contact_radius")
    shifted = checks.copy(deep=True)
    shifted["void_ratio"].values[rows] -= 0.0125
    off2 = sc.size_offsets(ds, shifted, "contact_radius")
    assert off2["UC2"] == pytest.approx(off["UC2"] + 0.0125, abs=1e-12)
    assert off2["UC1"] == off["UC1"] and off2["UC3"] == off["UC3"]
    quick_seeds = set(ds.sel(boundary="walls", lever_arm="contact_radius", test="UC2")["seed"].values.tolist())
    extra = shifted.copy(deep=True)
    unmatched = [i for i in np.nonzero(rows)[0] if int(extra["seed"].values[i]) in quick_seeds][:1]
    if unmatched:                 # a seed the quick row lacks: its paper-scale value must not count
        extra["seed"].values[unmatched[0]] = 10 ** 6
        extra["void_ratio"].values[unmatched[0]] += 1.0
        off3 = sc.size_offsets(ds, extra, "contact_radius")
        assert abs(off3["UC2"] - off2["UC2"]) < 0.1
        assert 10 ** 6 not in sc.size_offset_seeds(ds, extra, "contact_radius")
    got = sc.size_offset_seeds(ds, checks, "contact_radius")
    assert got == sorted(set(got)) and set(got) <= quick_seeds
    assert set(got) <= set(int(k) for k in checks["seed"].values[checks["group"].values == "paper_walls"])
    without = checks.isel(run=np.nonzero(checks["lever_arm"].values != "overlap")[0])
    with pytest.raises(ValueError, match="overlap"):     # a reading in the study without paper-scale samples
        sc.size_offsets(ds, without, "overlap")


def test_the_command_line_writes_its_record_atomically(monkeypatch, tmp_path):
    monkeypatch.setattr(sc, "evaluate", _fake_evaluate([]))
    out = tmp_path / "rec.json"
    assert sc.main(["--boundary", "walls", "--seeds", "1,2,3", "--target-offsets", "UC1=-0.04,UC3=-0.1",
                    "--tol", "0.003", "--out", str(out)]) == 0
    rec = json.loads(out.read_text())
    assert rec["row"] == {"boundary": "walls", "lever_arm": "contact_radius", "scale": "quick",
                          "seeds": [1, 2, 3], "initial_solid_fraction": sc.STUDY_CLOUD}
    assert rec["targets"]["UC1"] == pytest.approx(0.745 - 0.04) and rec["targets"]["UC2"] == 0.783
    assert rec["samples"]["UC1"]["within_tol"] and not list(tmp_path.glob("*.tmp"))
    with pytest.raises(SystemExit, match="UC4"):
        sc.main(["--target-offsets", "UC4=0.1", "--out", str(out)])


def test_one_real_evaluation_prepares_each_seed_and_reuses_its_files(tmp_path):
    row = sc.Row("walls", "contact_radius", "ci", (1,))
    first = sc.evaluate(row, {0.12: "UC1"}, tmp_path, workers=1)
    assert len(first) == 1 and first[0]["converged"] and first[0]["seeds"] == [1]
    assert 0.5 < first[0]["e_interior"] < first[0]["e"] < 1.2
    assert len(list(tmp_path.glob("UC1-seed1-*.sample.nc"))) == 1
    again = sc.evaluate(row, {0.12: "UC1"}, tmp_path, workers=1)     # reused: the same numbers
    assert again[0]["e"] == first[0]["e"]


def test_the_book_table_marks_where_each_sample_landed(monkeypatch):
    monkeypatch.setattr(sc, "evaluate", _fake_evaluate([]))
    rec = sc.calibrate(sc.Row(), {"UC1": 0.70, "UC2": 0.90, "UC3": 0.72}, "unused", tol=0.002, log=lambda *_: None)
    rows = sc.table_rows(rec)
    assert len(rows) == len(rec["evaluations"]) and all(len(r) == len(sc.TABLE_HEADER) for r in rows)
    marks = " ".join(r[-1] for r in rows)
    assert "UC1 (0.700)" in marks and "UC2 (0.900, missed)" in marks and "UC3 (0.720)" in marks
