"""Snapshots with particle positions (schema 1.1) and the ParaView/OVITO export (liqdem export).

The files written are read back with the libraries of their formats: the .vtu files with meshio
(which wrote them), the .pvd series with the standard library's XML parser, the extended XYZ files
with both parsers of the extxyz package (its C reader and its pure-Python grammar).
"""

import json
import xml.etree.ElementTree as ET

import extxyz
import meshio
import numpy as np
import pytest

from liqdem import export
from liqdem.state_file import save_sample
from liqdem.cli import main
from liqdem.measure import contact_arrays
from liqdem.ncio import read_dataset, write_dataset
from liqdem.protocols.history import Recorder


def _history_attrs(sim):
    return {"test_id": "UC1", "protocol": "monotonic", "scale": "ci", "n_particles": sim.n_particles, "seed": 7,
            "void_ratio_before_shear": 0.7, "rolling_lever_arm": "contact_radius",
            "liquefaction_criterion": "none", "p0": 1e5, "config": json.dumps({"test": "export"})}


@pytest.fixture(scope="module")
def files(dense_sample, tmp_path_factory):
    """A sample file and a history file with three snapshots of the sample sheared a little."""
    from liqdem.state_file import from_dataset, to_dataset
    from liqdem.control import AxisControl, CellControl
    d = tmp_path_factory.mktemp("export")
    sim = from_dataset(to_dataset(dense_sample))
    save_sample(sim, d / "S.sample.nc", seed=7, stage="isotropic_p0")
    sim.control = CellControl.undrained(AxisControl.strain_rate(2.0))
    rec, truth = Recorder(), []
    for _ in range(3):
        rec.record(sim.measure())
        rec.snapshot(sim)
        truth.append({"x": sim.positions, "h": sim.h.copy(), "c": contact_arrays(sim), "t": sim.time})
        sim.run(400)
    write_dataset(rec.dataset(1e5, _history_attrs(sim)), d / "H.nc", "history")
    return d, truth


def test_snapshots_store_positions_cell_radius_and_status(files):
    d, truth = files
    ds = read_dataset(d / "H.nc", "history")
    assert ds.attrs["schema_version"] == "1.6.0"
    assert ds.sizes["snapshot"] == 3 and ds.sizes["particle"] == ds.attrs["n_particles"]
    for k, tr in enumerate(truth):
        np.testing.assert_array_equal(ds["snapshot_position"].values[k], tr["x"])
        np.testing.assert_array_equal(ds["snapshot_cell"].values[k], tr["h"])
    status = np.concatenate([tr["c"]["status"] for tr in truth])
    np.testing.assert_array_equal(ds["contact_status"].values, status)
    assert ds["contact_status"].attrs["flag_meanings"] == "sliding rolling_at_limit"
    assert not np.array_equal(truth[0]["x"], truth[2]["x"])  # the specimen deformed between snapshots


def test_checkpoint_round_trip_keeps_positions_and_old_checkpoints_still_load(files):
    import json

    import xarray as xr

    from liqdem.state_file import load_sample
    d, _ = files
    sim, _ = load_sample(d / "S.sample.nc")
    rec = Recorder()  # through the checkpoint format and back
    rec.record(sim.measure())
    rec.snapshot(sim)

    def checkpoint_part(r):
        ds = xr.Dataset(r.checkpoint_vars(), attrs={"recorder_columns": json.dumps({"extra": list(r.extra)})})
        ds["radius"] = (("particle",), sim.radius)    # the sample part of a checkpoint holds the radii
        return ds

    back = Recorder.from_checkpoint(checkpoint_part(rec))
    for key in ("x", "cell", "status", "fn"):
        np.testing.assert_array_equal(back.snaps[0][key], rec.snaps[0][key])
    np.testing.assert_array_equal(back.radius, sim.radius)
    # a checkpoint written before schema 1.1 (no positions) resumes into a valid file without the group
    old = checkpoint_part(rec).drop_vars(["snapshot_position", "snapshot_cell", "contact_status"])
    out = Recorder.from_checkpoint(old).dataset(1e5, _history_attrs(sim))
    assert "snapshot_position" not in out and "contact_normal_force" in out


def _wrapped(x, h):
    s = x @ np.linalg.inv(h).T
    return (s - np.floor(s)) @ h.T


def test_vtk_series_of_a_history_reads_back(files, tmp_path):
    d, truth = files
    written = export.export(d / "H.nc", "vtk", tmp_path)
    assert len(written) == 3 * 3 + 3
    ds = read_dataset(d / "H.nc", "history")
    radius = ds["radius"].values
    for part in ("particles", "contacts", "cell"):
        root = ET.parse(tmp_path / f"H_{part}.pvd").getroot()
        assert root.get("type") == "Collection"
        sets = root.find("Collection").findall("DataSet")
        assert [float(s.get("timestep")) for s in sets] == [tr["t"] for tr in truth]
        assert all((tmp_path / s.get("file")).is_file() for s in sets)
    for k, tr in enumerate(truth):
        label = f"_r{int(ds['snapshot_record'].values[k]):06d}"
        p = meshio.read(tmp_path / f"H_particles{label}.vtu")
        n = tr["x"].shape[0]
        assert p.points.shape == (n, 3) and p.cells_dict["vertex"].shape == (n, 1)
        np.testing.assert_allclose(p.points, _wrapped(tr["x"], tr["h"]), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(p.point_data["radius"], radius)
        c = tr["c"]
        np.testing.assert_array_equal(p.point_data["coordination"], np.bincount(np.r_[c["i"], c["j"]], minlength=n))
        box = meshio.read(tmp_path / f"H_cell{label}.vtu")
        assert box.cells_dict["hexahedron"].shape == (1, 8)
        np.testing.assert_allclose(box.points.max(axis=0) - box.points.min(axis=0), np.diag(tr["h"]), rtol=1e-15)
        m = meshio.read(tmp_path / f"H_contacts{label}.vtu")
        lines = m.cells_dict["line"]
        assert lines.shape == (c["fn"].size, 2)
        np.testing.assert_array_equal(m.cell_data_dict["normal_force"]["line"], c["fn"])
        np.testing.assert_allclose(m.cell_data_dict["shear_force"]["line"], np.linalg.norm(c["ft"], axis=1),
                                   rtol=1e-15)
        np.testing.assert_array_equal(m.cell_data_dict["sliding"]["line"], c["status"] & 1)
        np.testing.assert_array_equal(m.cell_data_dict["rolling_at_limit"]["line"], (c["status"] >> 1) & 1)
        # each segment starts at the centre of i and ends on a periodic image of the centre of j,
        # closer than the sum of the radii (the spheres overlap)
        a, b = m.points[lines[:, 0]], m.points[lines[:, 1]]
        i, j = m.cell_data_dict["particle_i"]["line"], m.cell_data_dict["particle_j"]["line"]
        np.testing.assert_allclose(a, p.points[i], rtol=0, atol=1e-15)
        image = (b - p.points[j]) @ np.linalg.inv(tr["h"]).T
        np.testing.assert_allclose(image, np.rint(image), rtol=0, atol=1e-9)
        assert np.all(np.linalg.norm(b - a, axis=1) < radius[i] + radius[j])


def test_one_record_and_the_sample_in_vtk(files, tmp_path):
    d, truth = files
    ds = read_dataset(d / "H.nc", "history")
    r = int(ds["snapshot_record"].values[1])
    written = export.export(d / "H.nc", "vtk", tmp_path, record=r)
    assert sorted(f.name for f in written) == [f"H_cell_r{r:06d}.vtu", f"H_contacts_r{r:06d}.vtu",
                                               f"H_particles_r{r:06d}.vtu"]
    written = export.export(d / "S.sample.nc", "vtk", tmp_path)
    assert sorted(f.name for f in written) == ["S.sample_cell.vtu", "S.sample_contacts.vtu", "S.sample_particles.vtu"]
    s = read_dataset(d / "S.sample.nc", "sample")
    p = meshio.read(tmp_path / "S.sample_particles.vtu")
    np.testing.assert_array_equal(p.point_data["fluctuating_velocity"], s["velocity"].values)
    np.testing.assert_array_equal(p.point_data["angular_velocity"], s["angular_velocity"].values)
    affine = p.points @ s["cell_velocity_gradient"].values.T
    np.testing.assert_allclose(p.point_data["velocity"] - s["velocity"].values, affine, rtol=1e-12, atol=1e-18)
    m = meshio.read(tmp_path / "S.sample_contacts.vtu")
    nc = m.cells_dict["line"].shape[0]
    from liqdem.state_file import load_sample
    z = load_sample(d / "S.sample.nc")[0].measure().coordination_number
    assert nc == pytest.approx(z * s.sizes["particle"] / 2)
    assert p.point_data["coordination"].sum() == 2 * nc
    assert not list(tmp_path.glob(".*tmp-*"))


@pytest.mark.parametrize("c_reader", [True, False])
def test_xyz_frames_read_back(files, tmp_path, c_reader):
    d, truth = files
    export.export(d / "H.nc", "xyz", tmp_path)
    ds = read_dataset(d / "H.nc", "history")
    parts = extxyz.read_dicts(tmp_path / "H_particles.xyz", use_cextxyz=c_reader)
    cons = extxyz.read_dicts(tmp_path / "H_contacts.xyz", use_cextxyz=c_reader)
    assert len(parts) == len(cons) == 3
    for k, (fp, fc, tr) in enumerate(zip(parts, cons, truth)):
        n = tr["x"].shape[0]
        assert fp.natoms == n and fc.natoms == tr["c"]["fn"].size
        np.testing.assert_array_equal(fp.cell, tr["h"])  # the comment line keeps every digit
        assert fp.info["Time"] == tr["t"] and fp.info["record"] == int(ds["snapshot_record"].values[k])
        np.testing.assert_array_equal(fp.arrays["pos"], _wrapped(tr["x"], tr["h"]))
        np.testing.assert_array_equal(fp.arrays["radius"], ds["radius"].values)
        np.testing.assert_array_equal(fc.arrays["normal_force"], tr["c"]["fn"])
        np.testing.assert_array_equal(fc.arrays["branch"], tr["c"]["branch"])
        np.testing.assert_array_equal(fc.arrays["particle_i"], tr["c"]["i"])
        assert fp.arrays["coordination"].sum() == 2 * fc.natoms


def test_sample_xyz_has_velocities(files, tmp_path):
    d, _ = files
    export.export(d / "S.sample.nc", "xyz", tmp_path)
    f = extxyz.read_dicts(tmp_path / "S.sample_particles.xyz")
    s = read_dataset(d / "S.sample.nc", "sample")
    np.testing.assert_array_equal(f.arrays["fluctuating_velocity"], s["velocity"].values)
    assert f.arrays["velo"].shape == (s.sizes["particle"], 3)
    assert f.info["stage"] == "isotropic_p0"


def test_cli_export_and_its_one_line_refusals(files, tmp_path, capsys):
    d, _ = files
    assert main(["export", str(d / "H.nc"), "--format", "vtk", "--out", str(tmp_path / "v")]) == 0
    out = capsys.readouterr().out
    assert "12 files" in out and "H_particles.pvd" in out
    (tmp_path / "afile").write_text("x")
    ds = read_dataset(d / "H.nc", "history")
    old = ds.drop_vars(["snapshot_position", "snapshot_cell", "radius", "contact_status"])
    old.attrs["schema_version"] = "1.0.0"
    write_dataset(old, tmp_path / "old.nc", "history")
    cases = [(["--out", str(tmp_path / "afile")], "is a file; it must name a directory"),
             (["--record", "5"], "one of"),
             (["--format", "xyz", "--record", "-1"], "one of")]
    for extra, needle in cases:
        argv = ["export", str(d / "H.nc"), "--format", "vtk", "--out", str(tmp_path / "w"), *extra]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and needle in err[0], (extra, err)
    assert main(["export", str(tmp_path / "old.nc"), "--format", "vtk", "--out", str(tmp_path / "w")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no particle positions" in err[0] and "1.0.0" in err[0]
    assert not (tmp_path / "w").exists()  # nothing written on a refusal
