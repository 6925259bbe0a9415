"""Tests of the NetCDF schema (data_schema/schema.json), validator and atomic writer."""

from __future__ import annotations

import importlib.util
import json
import os
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from liqdem import ncio, schema
from liqdem.ncio import provenance, read_dataset, write_dataset
from liqdem.schema import (SCHEMA_VERSION, SchemaError, annotate, kind_spec, load_schema,
                           validate_dataset, validate_file)

REPO = Path(__file__).resolve().parents[1]
N_PARTICLES = 8
N_RECORD = 6


# --------------------------------------------------------------------------
# Minimal valid datasets
# --------------------------------------------------------------------------

def make_sample(n: int = N_PARTICLES) -> xr.Dataset:
    """A small valid ``sample`` dataset (not annotated: no units yet)."""
    rng = np.random.default_rng(1)
    s = rng.random((n, 3))
    h = np.diag([1e-3, 1.1e-3, 0.9e-3])
    pairs = np.array([(0, 1), (0, 5), (2, 3), (2, 7), (4, 6)], dtype=np.int32)
    npair = len(pairs)
    r = np.full(n, 1e-4)
    m = 2650.0 * 4.0 / 3.0 * np.pi * r**3
    mat = ("xyz", "xyz_col")
    return xr.Dataset(
        {
            "fractional_position": (("particle", "xyz"), s),
            "position": (("particle", "xyz"), s @ h.T),
            "velocity": (("particle", "xyz"), rng.normal(size=(n, 3)) * 1e-3),
            "angular_velocity": (("particle", "xyz"), rng.normal(size=(n, 3))),
            "radius": (("particle",), r),
            "mass": (("particle",), m),
            "moment_of_inertia": (("particle",), 0.4 * m * r**2),
            "cell": (mat, h),
            "cell_velocity_gradient": (mat, np.diag([-1e-2, 5e-3, 5e-3])),
            "reference_cell": (mat, h.copy()),
            "pair_i": (("pair",), pairs[:, 0]),
            "pair_j": (("pair",), pairs[:, 1]),
            "pair_shear_force": (("pair", "xyz"), rng.normal(size=(npair, 3)) * 1e-3),
            "pair_rolling_moment": (("pair", "xyz"), rng.normal(size=(npair, 3)) * 1e-8),
            "build_fractional_position": (("particle", "xyz"), s.copy()),
            "build_cell": (mat, h.copy()),
            "step": ((), np.int64(1234)),
            "time": ((), 0.05),
            "dt": ((), 1e-7),
        },
        attrs={
            "kind": "sample",
            "n_particles": n,
            "seed": 42,
            "config": json.dumps({"material": {"E": 7e10}, "integration": {"dt": 1e-7}}),
            "controller_state": json.dumps({"target_p": 1e5}),
            "stage": "isotropic_100kPa",
            "void_ratio": 0.62,
            "p": 1.0e5,
        },
    )


HISTORY_FLOATS = [
    "time", "axial_strain", "radial_strain", "volumetric_strain", "shear_strain", "p", "q",
    "sigma_axial", "sigma_radial", "void_ratio", "pore_pressure_ratio", "coordination_number",
    "mechanical_coordination_number", "fn_mean", "fn_cov", "sliding_fraction",
    "rolling_yield_fraction", "inertial_number", "unbalanced_force_ratio", "kinetic_energy",
    "axial_strain_rate", "dt",
]


def make_history(protocol: str = "monotonic", extras: bool = False) -> xr.Dataset:
    """A small valid ``history`` dataset; ``extras`` adds cycle table and snapshots."""
    rng = np.random.default_rng(2)
    data = {name: (("record",), rng.random(N_RECORD)) for name in HISTORY_FLOATS}
    data["step"] = (("record",), np.arange(N_RECORD, dtype=np.int64) * 100)
    attrs = {
        "kind": "history", "test_id": "M1", "protocol": protocol, "scale": "smoke",
        "n_particles": N_PARTICLES, "seed": 42, "void_ratio_before_shear": 0.62,
        "rolling_lever_arm": "effective_radius", "liquefaction_criterion": "r_u >= 0.95",
        "p0": 1.0e5, "config": json.dumps({"test": {"id": "M1"}}),
    }
    if protocol == "cyclic":
        data["cycle"] = (("record",), np.array([1, 1, 1, 2, 2, 2], dtype=np.int32))
        data["q_target"] = (("record",), rng.random(N_RECORD))
        attrs["initial_liquefaction_cycle"] = -1
    if extras:
        data.update({
            "cycle_number": (("cycle_index",), np.array([1, 2], dtype=np.int32)),
            "axial_strain_max": (("cycle_index",), np.array([1e-3, 2e-3])),
            "axial_strain_min": (("cycle_index",), np.array([-1e-3, -2e-3])),
            "double_amplitude_strain": (("cycle_index",), np.array([2e-3, 4e-3])),
            "snapshot_record": (("snapshot",), np.array([0, 4], dtype=np.int64)),
            "snapshot_offset": (("snapshot",), np.array([0, 2], dtype=np.int64)),
            "contact_snapshot": (("snapshot_contact",), np.array([0, 0, 1], dtype=np.int32)),
            "contact_i": (("snapshot_contact",), np.array([0, 1, 2], dtype=np.int32)),
            "contact_j": (("snapshot_contact",), np.array([3, 4, 7], dtype=np.int32)),
            "contact_normal_force": (("snapshot_contact",), np.array([1.0, 2.0, 3.0])),
            "contact_tangential_force": (("snapshot_contact", "xyz"), rng.random((3, 3))),
            "contact_branch": (("snapshot_contact", "xyz"), rng.random((3, 3)) * 1e-4),
            "contact_status": (("snapshot_contact",), np.array([0, 1, 3], dtype=np.int8)),
            "snapshot_position": (("snapshot", "particle", "xyz"), rng.random((2, N_PARTICLES, 3)) * 1e-3),
            "snapshot_cell": (("snapshot", "xyz", "xyz_col"), np.stack([np.eye(3) * 1e-3] * 2)),
            "radius": (("particle",), np.full(N_PARTICLES, 1e-4)),
        })
    return xr.Dataset(data, attrs=attrs)


def ready(ds: xr.Dataset, kind: str) -> xr.Dataset:
    """Annotated, with provenance: what write_dataset validates."""
    out = annotate(ds, kind)
    out.attrs.update({k: v for k, v in provenance().items() if k not in out.attrs})
    return out


# --------------------------------------------------------------------------
# Schema file
# --------------------------------------------------------------------------

def test_schema_loads_and_is_consistent():
    sch = load_schema()
    assert SCHEMA_VERSION == sch["schema_version"] == "1.6.0"
    assert set(sch["kinds"]) == {"history", "sample", "checkpoint", "campaign", "ensemble", "derived"}
    allowed_units = {"m", "s", "Pa", "N", "N m", "kg", "kg m2", "m s-1", "rad s-1", "s-1", "1",
                     "J"}
    for kind in sch["kinds"]:
        spec = kind_spec(kind)
        dims = {d["name"] for d in spec["dims"]}
        names = [v["name"] for v in spec["variables"]]
        assert len(names) == len(set(names)), kind
        for v in spec["variables"]:
            assert v["dims"] is None or set(v["dims"]) <= dims, (kind, v["name"])
            assert v["dtype"] in {"float64", "int64", "int32", "int8", "str"}
            # a text variable has no units, every numeric one has units
            assert (v["units"] is None) if v["dtype"] == "str" else (v["units"] in allowed_units), (kind, v["name"])
            assert v["long_name"] and v["meaning"]
            assert v.get("group") is None or v["group"] in spec["groups"]
        for a in spec["attributes"]:
            assert a["type"] in {"str", "int", "float"}
            assert isinstance(a["required"], bool)


def test_readme_generated_section_matches_schema():
    spec = importlib.util.spec_from_file_location("render", REPO / "data_schema" / "render.py")
    render = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(render)
    text = (REPO / "data_schema" / "README.md").read_text(encoding="utf-8")
    expected = render.render(json.loads((REPO / "data_schema" / "schema.json").read_text()))
    assert render.generated_section(text) == expected, \
        "data_schema/README.md is stale: run python data_schema/render.py"


# --------------------------------------------------------------------------
# Valid data, round trips
# --------------------------------------------------------------------------

@pytest.mark.parametrize("make,kind", [
    (make_sample, "sample"),
    (lambda: make_history("monotonic"), "history"),
    (lambda: make_history("cyclic", extras=True), "history"),
])
def test_valid_datasets_pass(make, kind):
    ds = ready(make(), kind)
    assert validate_dataset(ds) == []
    assert validate_dataset(ds, kind) == []


@pytest.mark.parametrize("make,kind", [
    (make_sample, "sample"),
    (lambda: make_history("cyclic", extras=True), "history"),
])
def test_round_trip(tmp_path, make, kind):
    path = tmp_path / f"{kind}.nc"
    written = write_dataset(make(), path, kind)
    assert set(provenance()) <= set(written.attrs)
    back = read_dataset(path)
    xr.testing.assert_identical(back, written)
    for name in written.variables:
        assert back[name].dtype == written[name].dtype, name
        np.testing.assert_array_equal(back[name].values, written[name].values)  # bit-exact
    if kind == "sample":
        assert back["position"].attrs == {"units": "m", "long_name": "particle position"}
    assert validate_file(path) == []
    with xr.open_dataset(path) as plain:  # plain xarray, default decoding
        assert plain["time"].dtype == np.float64
        assert plain["time"].attrs["units"] == "s"
    assert not list(tmp_path.glob("*.tmp-*"))


def test_round_trip_empty_pair_list(tmp_path):
    ds = make_sample().isel(pair=slice(0, 0))
    path = tmp_path / "empty.nc"
    written = write_dataset(ds, path, "sample")
    xr.testing.assert_identical(read_dataset(path, "sample"), written)


def test_provenance_and_git_commit(tmp_path):
    prov = provenance()
    assert prov["schema_version"] == SCHEMA_VERSION
    import liqdem
    assert prov["liqdem_version"] == liqdem.__version__
    assert prov["created"].endswith("+00:00")
    assert ncio.git_commit(tmp_path) == "unknown"
    assert isinstance(prov["git_commit"], str) and prov["git_commit"]


def test_annotate_fills_but_never_overwrites_units():
    ds = make_history()
    ds["p"].attrs["units"] = "kPa"
    out = annotate(ds, "history")
    assert out["q"].attrs == {"units": "Pa", "long_name": "deviator stress"}
    assert out["p"].attrs["units"] == "kPa"
    assert "units" not in ds["q"].attrs  # input not mutated
    assert any("'p'" in m and "'kPa'" in m for m in validate_dataset(ready(ds, "history")))


# --------------------------------------------------------------------------
# Each violation is detected and named
# --------------------------------------------------------------------------

def _drop_attr(name):
    def f(ds):
        del ds.attrs[name]
        return ds
    return f


def _set_attr(name, value):
    def f(ds):
        ds.attrs[name] = value
        return ds
    return f


def _nan_p(ds):
    ds["p"].values[3] = np.nan
    return ds


def _units(name, value):
    def f(ds):
        if value is None:
            del ds[name].attrs["units"]
        else:
            ds[name].attrs["units"] = value
        return ds
    return f


HISTORY_CASES = {
    "missing variable": (lambda ds: ds.drop_vars("q"), ["'q'", "missing"]),
    "wrong dims": (lambda ds: ds.assign(fn_mean=("other", ds.fn_mean.values)),
                   ["'fn_mean'", "dims"]),
    "wrong dtype": (lambda ds: ds.assign(step=ds.step.astype(np.float64)),
                    ["'step'", "int64", "float64"]),
    "int32 is not int64": (lambda ds: ds.assign(step=ds.step.astype(np.int32)),
                           ["'step'", "int64", "int32"]),
    "wrong units": (_units("sigma_axial", "kPa"), ["'sigma_axial'", "'kPa'", "'Pa'"]),
    "missing units": (_units("dt", None), ["'dt'", "no 'units'"]),
    "missing attr": (_drop_attr("seed"), ["'seed'", "missing"]),
    "wrong attr type": (_set_attr("n_particles", "8"), ["'n_particles'", "int"]),
    "bool is not int": (_set_attr("seed", True), ["'seed'", "boolean"]),
    "disallowed value": (_set_attr("protocol", "wobbly"), ["'protocol'", "'wobbly'", "cyclic"]),
    "config not JSON": (_set_attr("config", "{not json"), ["'config'", "JSON"]),
    "config not object": (_set_attr("config", "[1, 2]"), ["'config'", "JSON object"]),
    "created not ISO": (_set_attr("created", "yesterday"), ["'created'", "ISO 8601"]),
    "NaN in record": (_nan_p, ["'p'", "record 3", "nan"]),
    "major mismatch": (_set_attr("schema_version", "2.0.0"), ["'schema_version'", "2.0.0",
                                                             "major"]),
    "bad semver": (_set_attr("schema_version", "v1"), ["'schema_version'", "MAJOR"]),
    "cyclic needs cycle": (_set_attr("protocol", "cyclic"), ["'cycle'", "cyclic"]),
    "cyclic needs liq cycle": (_set_attr("protocol", "cyclic"),
                               ["'initial_liquefaction_cycle'", "cyclic"]),
    "wrong kind attr": (_set_attr("kind", "sample"), ["'kind'", "'sample'"]),
}


@pytest.mark.parametrize("case", sorted(HISTORY_CASES))
def test_history_violation_detected(case):
    mutate, needles = HISTORY_CASES[case]
    ds = ready(make_history(), "history")
    msgs = validate_dataset(mutate(ds.copy(deep=True)), "history")
    assert any(all(n in m for n in needles) for m in msgs), (case, msgs)
    assert validate_dataset(ds) == []


EXTRAS_CASES = {
    "group all-or-nothing": (lambda ds: ds.drop_vars("contact_branch"),
                             ["'contact_branch'", "snapshots"]),
    "cycle group": (lambda ds: ds.drop_vars("axial_strain_min"),
                    ["'axial_strain_min'", "cycle_table"]),
    "xyz length": (lambda ds: ds.drop_vars(["contact_branch", "contact_tangential_force", "snapshot_position",
                                            "snapshot_cell"]).assign(
        contact_branch=(("snapshot_contact", "xyz"), np.zeros((3, 2))),
        contact_tangential_force=(("snapshot_contact", "xyz"), np.zeros((3, 2)))),
        ["'xyz'", "length 3"]),
    "CSR offsets": (lambda ds: ds.assign(snapshot_offset=("snapshot",
                                                          np.array([1, 0], dtype=np.int64))),
                    ["'snapshot_offset'"]),
    "contact id range": (lambda ds: ds.assign(contact_j=("snapshot_contact",
                                                         np.array([3, 4, 99], dtype=np.int32))),
                         ["'contact_j'", "99"]),
    "particles group all-or-nothing": (lambda ds: ds.drop_vars("snapshot_cell"),
                                       ["'snapshot_cell'", "snapshot_particles"]),
    "positions without snapshots": (lambda ds: ds.drop_vars(
        ["snapshot_record", "snapshot_offset", "contact_snapshot", "contact_i", "contact_j", "contact_normal_force",
         "contact_tangential_force", "contact_branch"]), ["'snapshot_position'", "snapshots"]),
    "particle length vs n_particles": (lambda ds: ds.isel(particle=slice(0, 5)), ["'particle'", "'n_particles'"]),
    "status dtype": (lambda ds: ds.assign(contact_status=ds.contact_status.astype(np.int32)),
                     ["'contact_status'", "int8"]),
}


@pytest.mark.parametrize("case", sorted(EXTRAS_CASES))
def test_history_extras_violation_detected(case):
    mutate, needles = EXTRAS_CASES[case]
    ds = ready(make_history("cyclic", extras=True), "history")
    msgs = validate_dataset(mutate(ds.copy(deep=True)))
    assert any(all(n in m for n in needles) for m in msgs), (case, msgs)


def _swap_pairs(ds):
    i = ds.pair_i.values.copy()
    ds["pair_i"].values[:] = ds.pair_j.values
    ds["pair_j"].values[:] = i
    return ds


def _nan_radius(ds):
    ds["radius"].values[2] = np.nan
    return ds


def _unsorted_pairs(ds):
    return ds.isel(pair=[1, 0, 2, 3, 4])


SAMPLE_CASES = {
    "particle length vs n_particles": (_set_attr("n_particles", 9),
                                       ["'particle'", "'n_particles'", "9"]),
    "wrong dims (transposed)": (lambda ds: ds.assign(position=ds.position.T),
                                ["'position'", "dims"]),
    "scalar step dtype": (lambda ds: ds.assign(step=ds.step.astype(np.int32)),
                          ["'step'", "int64"]),
    "pair ids int64": (lambda ds: ds.assign(pair_i=ds.pair_i.astype(np.int64)),
                       ["'pair_i'", "int32"]),
    "pairs i<j": (_swap_pairs, ["pair_i", "i < j"]),
    "pairs sorted": (_unsorted_pairs, ["pair_i", "sorted"]),
    "controller_state JSON": (_set_attr("controller_state", "nope"), ["'controller_state'",
                                                                      "JSON"]),
    "missing stage": (_drop_attr("stage"), ["'stage'", "missing"]),
    "void_ratio type": (_set_attr("void_ratio", "0.6"), ["'void_ratio'", "float"]),
    "NaN in sample": (_nan_radius, ["'radius'", "particle index 2"]),
}


@pytest.mark.parametrize("case", sorted(SAMPLE_CASES))
def test_sample_violation_detected(case):
    mutate, needles = SAMPLE_CASES[case]
    ds = ready(make_sample(), "sample")
    msgs = validate_dataset(mutate(ds.copy(deep=True)))
    assert any(all(n in m for n in needles) for m in msgs), (case, msgs)


def test_optional_attr_checked_when_present():
    ds = ready(make_sample(), "sample")
    assert validate_dataset(ds) == []
    ds.attrs["test_id"] = 7
    assert any("'test_id'" in m and "str" in m for m in validate_dataset(ds))


def test_unknown_and_missing_kind():
    ds = make_sample()
    (msg,) = validate_dataset(ds, "packing")
    assert "'packing'" in msg and "history" in msg and "sample" in msg
    del ds.attrs["kind"]
    (msg,) = validate_dataset(ds)
    assert "'kind'" in msg
    with pytest.raises(SchemaError):
        annotate(ds, "packing")


# --------------------------------------------------------------------------
# Atomic, validating writer
# --------------------------------------------------------------------------

def test_invalid_dataset_is_not_written(tmp_path):
    path = tmp_path / "bad.nc"
    with pytest.raises(SchemaError) as err:
        write_dataset(make_sample().drop_vars("mass"), path, "sample")
    assert any("'mass'" in v for v in err.value.violations)
    assert "'mass'" in str(err.value)
    assert isinstance(err.value, ValueError)
    assert list(tmp_path.iterdir()) == []


def test_invalid_write_leaves_existing_file_byte_identical(tmp_path):
    path = tmp_path / "s.nc"
    write_dataset(make_sample(), path, "sample")
    before = path.read_bytes()
    bad = make_sample()
    bad.attrs["config"] = "not json"
    with pytest.raises(SchemaError):
        write_dataset(bad, path, "sample")
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.nc"]


def test_failure_mid_write_leaves_no_temp_and_old_file_intact(tmp_path, monkeypatch):
    path = tmp_path / "h.nc"
    write_dataset(make_history(), path, "history")
    before = path.read_bytes()
    seen = []

    def broken_to_netcdf(self, target, *args, **kwargs):
        Path(target).write_bytes(b"\x89HDF\r\n partial")
        seen.append(Path(target))
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken_to_netcdf)
    with pytest.raises(OSError, match="simulated"):
        write_dataset(make_history(), path, "history")
    assert seen and seen[0].parent == tmp_path and seen[0].name == f"h.nc.tmp-{os.getpid()}"
    assert not seen[0].exists()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["h.nc"]


def test_written_file_is_compressed(tmp_path):
    import netCDF4
    path = tmp_path / "s.nc"
    write_dataset(make_sample(), path, "sample")
    with netCDF4.Dataset(path) as nc:
        filters = nc["fractional_position"].filters()
        assert filters["zlib"] and filters["shuffle"] and filters["complevel"] == 4
        assert "_FillValue" not in nc["radius"].ncattrs()


# --------------------------------------------------------------------------
# validate_file / read_dataset on bad files
# --------------------------------------------------------------------------

def test_truncated_file_gives_one_clear_message(tmp_path):
    path = tmp_path / "t.nc"
    write_dataset(make_history(), path, "history")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    msgs = validate_file(path)
    assert len(msgs) == 1 and "truncated" in msgs[0] and str(path) in msgs[0]
    with pytest.raises(SchemaError):
        read_dataset(path)


def test_text_file_gives_one_clear_message(tmp_path):
    path = tmp_path / "notes.nc"
    path.write_text("this is not a NetCDF file\n")
    msgs = validate_file(path)
    assert len(msgs) == 1 and "NetCDF" in msgs[0]


def test_missing_file(tmp_path):
    msgs = validate_file(tmp_path / "nope.nc")
    assert len(msgs) == 1 and "does not exist" in msgs[0]
    with pytest.raises(FileNotFoundError):
        read_dataset(tmp_path / "nope.nc")


def test_file_with_unknown_kind_and_invalid_content(tmp_path):
    path = tmp_path / "x.nc"
    xr.Dataset({"a": ("n", np.arange(3.0))}, attrs={"kind": "weird"}).to_netcdf(path)
    (msg,) = validate_file(path)
    assert "'weird'" in msg
    ds = ready(make_sample(), "sample").drop_vars("radius")
    ds.to_netcdf(path)
    with pytest.raises(SchemaError) as err:
        read_dataset(path)
    assert any("'radius'" in v for v in err.value.violations)
    assert err.value.path == str(path)


def test_schema_path_points_at_repo_copy():
    assert schema.schema_path() == REPO / "data_schema" / "schema.json"


def test_a_text_variable_must_hold_text():
    """The campaign kind's config_digest is declared as text: a number there is refused, naming it."""
    from liqdem.schema_checks import check_variable
    entry = next(v for v in kind_spec("campaign")["variables"] if v["name"] == "config_digest")
    ok = xr.DataArray(np.array(["ab", ""], dtype=object), dims=("seed",))
    assert check_variable(entry, ok, False, {"seed"}) == []
    assert check_variable(entry, ok.astype(str), False, {"seed"}) == []
    bad = check_variable(entry, xr.DataArray(np.zeros(2), dims=("seed",)), False, {"seed"})
    assert bad == ["Variable 'config_digest' must hold text but has dtype float64."]
