"""liqdem.studies.rate_check: N_L at two rate caps side by side, on hand-made campaign files."""

import numpy as np
import xarray as xr

from liqdem.studies import rate_check

CASES = ("not-run", "no-liquefaction", "same", "within-one", "differs")


def _campaign(n_l, status, boundaries=None):
    """UC1-cyclic over seeds 1-3 (quick); with ``boundaries`` also boundary x lever_arm dimensions."""
    dims, coords = ("test", "seed", "scale"), {"test": ["UC1-cyclic"], "seed": [1, 2, 3], "scale": ["quick"]}
    nl = np.array(n_l, float)[None, :, None]
    st = np.array(status, np.int8)[None, :, None]
    if boundaries:
        nl = np.stack([nl] * len(boundaries), -1)[..., None]
        st = np.stack([st] * len(boundaries), -1)[..., None]
        dims = dims + ("boundary", "lever_arm")
        coords.update(boundary=boundaries, lever_arm=["contact_radius"])
    return xr.Dataset({"initial_liquefaction_cycle": (dims, nl), "status": (dims, st)}, coords=coords)


def test_pairs_and_what_halving_the_cap_did(tmp_path):
    b = ["periodic", "walls"]
    _campaign([30, 28, 21], [0, 0, 0], b).to_netcdf(tmp_path / "model_form_contact_radius.nc")
    _campaign([30, 29, -1], [0, 0, 1], b).to_netcdf(tmp_path / "cyclic_rate.nc")       # seed 3 failed
    xr.Dataset({"cyc_initial_liquefaction_cycle": ("seed", [15.0, 12.0, 13.0, 12.0, 15.0])},
               coords={"seed": [1, 2, 3, 4, 5]}).to_netcdf(tmp_path / "robustness.nc")
    p = rate_check.pairs(tmp_path)
    assert len(p) == 3 and list(p[2]["full"]) == [15, 12, 13]
    assert np.isnan(p[2]["half"]).all() and rate_check.reading(p[2]) == ("not-run", {})   # no default file
    assert np.isnan(p[0]["half"][2])                                                       # a failed case is not done
    assert rate_check.reading(p[0]) == ("within-one", {"n": 2, "same": 1, "shifts": "+0 +1"})
    _campaign([15, 12, 13], [0, 0, 0]).to_netcdf(tmp_path / "cyclic_rate_default.nc")
    assert rate_check.reading(rate_check.pairs(tmp_path)[2]) == ("same", {"n": 3, "same": 3, "shifts": "+0 +0 +0"})
    _campaign([-1, 12, 9], [0, 0, 0]).to_netcdf(tmp_path / "cyclic_rate_default.nc")
    assert rate_check.reading(rate_check.pairs(tmp_path)[2]) == ("differs", {"n": 3, "same": 1, "shifts": "→ none +0 -4"})
    none = {"full": np.array([-1.0, -1.0]), "half": np.array([-1.0, -1.0])}
    assert rate_check.reading(none) == ("no-liquefaction", {"n": 2, "same": 2, "shifts": "0 0"})
    late = {"full": np.array([-1.0, 9.0]), "half": np.array([12.0, 9.0])}
    assert rate_check.reading(late) == ("differs", {"n": 2, "same": 1, "shifts": "none → +0"})
    rows, header = rate_check.table(tmp_path, {c: c + " {n}" if c != "not-run" else c for c in CASES})
    assert len(rows) == 9 and all(len(r) == len(header) for r in rows)
    assert rows[6][2:4] == ["15", "none"] and rows[2][3] == "–"
    assert [r[-1] for r in rows] == ["within-one 2", "", "", "within-one 2", "", "", "differs 3", "", ""]


def test_the_monotonic_rate_check_pairs_seeds_and_counts_the_shift_of_flow():
    """UC3 at two rates from compact ensemble files (here the committed quick ensemble against itself, then
    with seed 2's curve replaced by seed 1's flow): responses per seed, the same samples recognised, and
    the count shift judged against one standard error of a difference of two fractions."""
    from liqdem.studies import figures
    ds = xr.load_dataset(figures.repo_root() / "book" / "data" / "beyond" / "robustness.nc")
    same = rate_check.monotonic_pairs(ds, ds)
    assert [r["seed"] for r in same] == [1, 2, 3, 4, 5] and all(r["same_sample"] for r in same)
    assert [r["full"]["response"] for r in same] == ["flows", "qss_then_dilation", "flows", "flows", "flows"]
    v = rate_check.monotonic_shift(same)
    assert v["same"] == 5 and v["shift"] == 0.0 and v["within"] and v["inertial_number"] == 5e-4
    half = ds.copy(deep=True)
    for var in ("rob_q", "rob_p", "rob_fn_mean", "rob_fn_cov"):
        half[var].loc[dict(test="UC3", seed=2)] = ds[var].sel(test="UC3", seed=1).values
    rows = rate_check.monotonic_pairs(ds, half)
    assert rows[1]["half"]["response"] == "flows" and rows[1]["half"]["p_min"] == rows[0]["full"]["p_min"]
    v = rate_check.monotonic_shift(rows)
    tol = np.sqrt(0.9 * 0.1 * (1 / 5 + 1 / 5))      # pooled fraction 9 of 10
    assert v["same"] == 4 and np.isclose(v["shift"], 0.2) and np.isclose(v["tolerance"], tol) and not v["within"]
    assert rate_check.monotonic_pairs(ds, None) == [] and rate_check.monotonic_shift([]) is None


def test_the_chapter_s_values_on_the_rate_check_come_from_the_committed_files_and_the_spec():
    from pathlib import Path
    beyond = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"
    v = rate_check.book_values(beyond)
    assert repr(v["values"]["rate_caps"]) == "1e-3 → 5e-4" and repr(v["values"]["rate_seeds"]) == "1–3"
    p = rate_check.pairs(beyond)
    assert list(v["readings"]) == ["rate_periodic", "rate_walls", "rate_default"]
    assert list(v["readings"].values()) == [rate_check.reading(x) for x in p]
    assert v["readings"]["rate_walls"][0] == "no-liquefaction"               # the walled study row
