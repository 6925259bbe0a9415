"""The ⟨f_n⟩ ~ p'/Z cross-check on small runs of both boundaries: the virial identity is checked on a
periodic file (and holds to its tolerance) and not on a walled one, whose snapshots hold no ball–wall
contacts (the identity with them is tests/physics/test_walls.py)."""

import pytest
import xarray as xr

from liqdem import api, presets
from liqdem.claims.crosscheck import FN_TRACKS
from liqdem.claims.criteria import IDENTITY_RTOL


@pytest.mark.parametrize("boundary", ["periodic", "walls"])
def test_the_identity_is_checked_on_periodic_files_only(boundary, tmp_path):
    c = presets.case("UC3", "ci", 2, n_particles=300, mu_prep_source="paper", boundary=boundary)
    c = type(c)(**{**c.__dict__, "monotonic": c.monotonic.replace(axial_strain_max=0.01)})
    api.run_case(c, tmp_path)
    hist = {"UC3": xr.load_dataset(tmp_path / "UC3.nc")}
    samples = {"UC3": xr.load_dataset(tmp_path / "UC3.sample.nc")}
    f = FN_TRACKS.detect(hist, samples)      # (decide() needs all four tests; this is one)
    text = FN_TRACKS.text(f)
    if boundary == "periodic":
        assert f["_identity"] is True and f["identity_snapshots"] >= 2
        assert f["identity_max_rel_err"] <= IDENTITY_RTOL
        assert "not checked" not in text
    else:
        assert f["_identity"] is None and f["walled_tests"] == ["UC3"]
        assert "not checked on the walled files (UC3)" in text
