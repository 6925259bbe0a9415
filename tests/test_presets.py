"""Presets: Table 1 is the one source of the paper's values; the calibrated μ_prep come from their records."""

import json

import numpy as np
import pytest

from liqdem import presets
from liqdem.studies import seed_calibration
from liqdem.params import LEVER_ARMS, ParameterError

DEFAULT_ROW = (presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)


def test_the_default_row_has_a_calibration_record_in_package_data():
    assert DEFAULT_ROW in presets.CALIBRATIONS
    f = presets.calibration_file(*DEFAULT_ROW)
    assert f.parent.name == "data" and f.parent.parent.name == "liqdem" and f.is_file()
    # a case given no μ_prep takes the record's calibrated value, not the paper's
    cal = presets.calibrated_mu_prep(presets.CALIBRATIONS[DEFAULT_ROW])
    for s in ("UC1", "UC2", "UC3"):
        got = presets.case(s, "quick", 1).preparation.mu_prep
        assert got == cal[s] and got != presets.MU_PREP[s]


@pytest.mark.parametrize("row", sorted(presets.CALIBRATIONS))
def test_each_record_was_made_for_a_study_row_on_a_seed_ensemble(row):
    """Quick scale, ≥ 3 seeds, the study's cloud and protocol; targets are the paper's e plus the
    recorded offsets; the paper's μ_prep were evaluated first."""
    rec = presets.CALIBRATIONS[row]
    assert (rec["row"]["boundary"], rec["row"]["lever_arm"]) == row
    assert rec["row"]["scale"] == "quick" and len(rec["row"]["seeds"]) >= 3
    assert rec["row"]["initial_solid_fraction"] == presets.STUDY_CLOUD
    assert rec["paper_e"] == presets.TARGET_VOID_RATIO and rec["paper_mu_prep"] == presets.MU_PREP
    for s in presets.SAMPLES:
        assert rec["targets"][s] == pytest.approx(presets.TARGET_VOID_RATIO[s] + rec["target_offsets"][s], abs=1e-12)
    evaluated = {e["mu_prep"] for e in rec["evaluations"]}
    assert set(presets.MU_PREP.values()) <= evaluated
    if row[0] == "periodic":
        assert all(v == 0.0 for v in rec["target_offsets"].values())


@pytest.mark.parametrize("row", sorted(presets.CALIBRATIONS))
def test_calibrated_mu_prep_is_an_evaluation_whose_seed_mean_meets_the_target(row):
    rec = presets.CALIBRATIONS[row]
    for s, mu in presets.calibrated_mu_prep(rec).items():
        hits = [e for e in rec["evaluations"] if e["mu_prep"] == mu]
        assert len(hits) == 1 and hits[0]["converged"]
        assert hits[0]["seeds"] == rec["row"]["seeds"]
        assert np.mean(hits[0]["e_seeds"]) == pytest.approx(hits[0]["e"], abs=1e-12)
        assert abs(hits[0]["e"] - rec["targets"][s]) <= rec["tol"]


def test_case_uses_the_calibrated_preparation_at_every_scale():
    rec = presets.CALIBRATIONS[DEFAULT_ROW]
    table = presets.calibrated_mu_prep(rec)
    for scale in presets.SCALES:
        for t in presets.TESTS:
            c = presets.case(t, scale)
            assert c.preparation.boundary == presets.DEFAULT_BOUNDARY
            assert c.material.rolling.lever_arm == presets.ROLLING_LEVER_ARM
            assert c.preparation.mu_prep == table[presets.sample_of(t)]
            assert c.preparation.initial_solid_fraction == rec["row"]["initial_solid_fraction"]


def test_a_row_without_calibration_needs_the_paper_preparation():
    missing = [(b, a) for b in ("periodic", "walls") for a in LEVER_ARMS if (b, a) not in presets.CALIBRATIONS]
    assert missing
    b, a = missing[0]
    with pytest.raises(ParameterError, match=f"boundary='{b}', lever_arm='{a}'"):
        presets.case("UC1", "ci", lever_arm=a, boundary=b)
    c = presets.case("UC1", "ci", lever_arm=a, boundary=b, mu_prep_source="paper")
    assert c.preparation.mu_prep == 0.12 and c.preparation.initial_solid_fraction == presets.STUDY_CLOUD
    assert presets.case("UC1", "ci", lever_arm=a, boundary=b, mu_prep=0.15).preparation.mu_prep == 0.15


def test_only_samples_within_tolerance_are_taken():
    rec = {"samples": {"UC1": {"mu_prep": 0.1, "within_tol": True}, "UC2": {"mu_prep": 0.3, "within_tol": False}}}
    assert presets.calibrated_mu_prep(rec) == {"UC1": 0.1}


def test_the_seed_calibration_writes_where_presets_reads(tmp_path, monkeypatch):
    """Its default output is a record presets loads (evaluations faked: nothing simulated)."""
    def fake(row, jobs, samples_dir, workers=2):
        return [{"mu_prep": float(mu), "e": 0.6 + 0.7 * mu, "e_std": 0.0, "e_seeds": [0.6 + 0.7 * mu] * 3,
                 "e_interior": None, "seeds": list(row.seeds), "converged": True, "wall_s": 0.0, "files": []}
                for mu in jobs]
    monkeypatch.setattr(presets, "DATA_DIR", tmp_path)
    monkeypatch.setattr(seed_calibration, "evaluate", fake)
    assert seed_calibration.main(["--boundary", "periodic", "--lever-arm", "overlap", "--seeds", "1,2,3"]) == 0
    loaded = presets.load_calibrations(tmp_path)
    assert list(loaded) == [("periodic", "overlap")] and not list(tmp_path.glob("*.tmp"))
    table = presets.calibrated_mu_prep(loaded[("periodic", "overlap")])
    for s, mu in table.items():
        assert abs(0.6 + 0.7 * mu - presets.TARGET_VOID_RATIO[s]) <= 0.005
    assert json.loads(presets.calibration_file("periodic", "overlap").read_text())["target_offsets"] == \
        {"UC1": 0.0, "UC2": 0.0, "UC3": 0.0}


def test_table1_renders_every_field_with_its_unit():
    from liqdem.studies import figures
    rows = figures.table1_rows()
    assert [r[0] for r in rows] == [f for f in presets.Table1.__dataclass_fields__]
    assert ("d50", presets.TABLE1.d50, "m", "Mean (here: mass-median) diameter.") in rows
    assert ("p0", 100e3, "Pa", "Confining pressure before shear.") in rows


def test_paper_scale_is_the_papers_particle_number():
    """The paper's specimens hold 13 528 spheres (its §2); the paper scale prepares that many."""
    assert presets.case("UC1", "paper").preparation.n_particles == 13528
    assert presets.case("UC1-cyclic", "paper", 2).preparation.n_particles == 13528
