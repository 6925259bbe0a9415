"""Nothing silently wrong, nothing silently lost: state digests, outputs that are not ours,
one writer per output, Ctrl-C during a write, files that are not what a command reads."""

import os
import random
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import netCDF4
import pytest
import xarray as xr

from liqdem import api, presets
from liqdem.cli import main
from liqdem.schema import validate_file

LIQDEM = [sys.executable, "-m", "liqdem"]


@pytest.fixture(scope="module")
def small_sample(tmp_path_factory):
    d = tmp_path_factory.mktemp("rel")
    c = presets.case("UC1", "ci", 1, n_particles=120)
    api.prepare_case(c, d / "UC1.sample.nc")
    return c, d / "UC1.sample.nc"


def _bump(path, var, how):
    with netCDF4.Dataset(path, "a") as nc:
        nc.variables[var][...] = how(nc.variables[var][...])


def _assert_refused(bad, tmp_path, message):
    """``bad`` (a copied, then changed sample) is reported by validate with ``message`` and refused by a run."""
    problems = validate_file(bad)
    assert len(problems) == 1 and message in problems[0]
    with pytest.raises(api.RunRefused, match="cannot be used"):
        api.run_case(presets.case("UC1", "ci", 1, n_particles=120, axial_strain_max=0.002), tmp_path,
                     sample_file=bad)


@pytest.mark.parametrize("var, how", [("step", lambda x: x + 1), ("time", lambda x: x * (1 + 1e-15)),
                                      ("dt", lambda x: x * 0.5)])
def test_one_changed_value_of_a_sample_is_refused_on_read_and_by_validate(small_sample, tmp_path, var, how):
    c, src = small_sample
    bad = tmp_path / "UC1.sample.nc"
    shutil.copyfile(src, bad)
    assert validate_file(bad) == []
    _bump(bad, var, how)
    _assert_refused(bad, tmp_path, "differ from what was written")


def test_a_sample_whose_digest_was_removed_is_refused(small_sample, tmp_path):
    """Deleting the digest must not switch the damage check off: a sample that says it was written by a
    schema that always writes one, but has none, is refused on read and by validate."""
    c, src = small_sample
    bad = tmp_path / "UC1.sample.nc"
    shutil.copyfile(src, bad)
    with netCDF4.Dataset(bad, "a") as nc:
        nc.delncattr("content_digest")
    _assert_refused(bad, tmp_path, "'content_digest' is missing")


@pytest.mark.parametrize("attr, value", [("void_ratio", 0.123), ("preparation_converged", 0),
                                         ("preparation_key", "{}"), ("test_id", "UC3")])
def test_a_changed_attribute_that_a_later_step_reads_is_refused(small_sample, tmp_path, attr, value):
    """An attribute outside the digest was trusted: a sample whose void_ratio was
    set to 0.123 validated, and a run wrote e0 = 0.123 under the same sample digest.  The digest covers
    every attribute a later step reads."""
    c, src = small_sample
    bad = tmp_path / "UC1.sample.nc"
    shutil.copyfile(src, bad)
    with netCDF4.Dataset(bad, "a") as nc:
        nc.setncattr(attr, value)
    _assert_refused(bad, tmp_path, "differ from what was written")


def test_a_sample_of_schema_1_3_keeps_its_digest_over_the_attributes_it_covered(small_sample, tmp_path):
    """Files written before 1.4.0 stay valid: their digest is checked over the attributes it covered then."""
    import xarray as xr
    from liqdem.schema import DIGEST_ATTRS, content_digest
    c, src = small_sample
    old = tmp_path / "UC1.sample.nc"
    shutil.copyfile(src, old)
    ds = xr.load_dataset(old)
    with netCDF4.Dataset(old, "a") as nc:
        nc.setncattr("schema_version", "1.3.0")
        nc.setncattr("content_digest", content_digest(ds, DIGEST_ATTRS))
    assert validate_file(old) == []


def test_a_changed_checkpoint_is_refused_for_resume(small_sample, tmp_path):
    from liqdem.protocols.history import CheckpointError, checkpoint_paths, read_checkpoint
    c, src = small_sample
    shutil.copyfile(src, tmp_path / "UC1.sample.nc")
    case = presets.case("UC1", "ci", 1, n_particles=120, axial_strain_max=0.003)
    api.run_case(case, tmp_path, checkpoint_every_s=0)
    out = tmp_path / "UC1.nc"
    from liqdem.protocols.history import checkpoint_dataset  # noqa: F401 (the writer of the file below)
    # a checkpoint as a killed run leaves it: rewrite one from the finished state, then damage it
    ck = checkpoint_paths(out)[0]
    from liqdem.state_file import from_dataset
    from liqdem.ncio import read_dataset
    from liqdem.protocols.history import Recorder, save_partial
    sim = from_dataset(read_dataset(tmp_path / "UC1.sample.nc"))
    save_partial(out, sim, Recorder(), {"p0": 1e5}, seed=1)
    assert read_checkpoint(out) is not None
    _bump(ck, "step", lambda x: x + 1)
    with pytest.raises(CheckpointError, match="differ from what was written"):
        read_checkpoint(out)


@pytest.mark.slow
def test_prepare_never_replaces_what_is_not_its_sample(small_sample, tmp_path, capsys):
    c, src = small_sample
    base = ["prepare", "UC1", "--scale", "ci", "--n-particles", "120", "--quiet", "--out"]
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes")
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for target in (notes, fifo, tmp_path):
        assert main(base + [str(target)]) == 2
        assert "--out" in capsys.readouterr().err
    assert notes.read_text() == "my notes" and stat.S_ISFIFO(os.stat(fifo).st_mode)
    kept = tmp_path / "s.nc"
    shutil.copyfile(src, kept)                               # seed 1's sample, made with these options
    assert main(base + [str(kept)]) == 0 and "up to date" in capsys.readouterr().out
    assert main(base + [str(kept), "--seed", "2"]) == 0       # another sample there: kept beside, not replaced
    beside = [p for p in tmp_path.glob("s-seed1-*.sample.nc")]
    assert len(beside) == 1 and api.sample_digest(netCDF4_free(beside[0])) == api.sample_digest(netCDF4_free(src))
    assert main(base + [str(notes), "--force"]) == 0 and validate_file(notes) == []


def netCDF4_free(path):
    import xarray as xr
    with xr.open_dataset(path) as ds:
        return ds.load()


def test_a_second_writer_of_an_output_is_refused_at_once(tmp_path):
    target = tmp_path / "UC1-cyclic.nc"
    with api.output_lock(target):
        with pytest.raises(api.RunRefused, match=f"pid {os.getpid()}"):
            with api.output_lock(target):
                pass
    with api.output_lock(target):      # released with its holder
        pass


def _interrupt_after_first_checkpoint(cmd, d, rng, env, k):
    """Start ``cmd``, send SIGINT at a random moment 0-1.5 s after its first checkpoint of ``d/UC1.nc``;
    returns (seconds from the signal to the exit, exit status, stderr), or None if it ended first."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.time() + 120
    while not (d / "UC1.nc.ckpt.nc").exists() and time.time() < deadline and p.poll() is None:
        time.sleep(0.05)
    time.sleep(rng.uniform(0.0, 1.5))
    if p.poll() is not None:
        p.communicate()
        return None                                      # finished before the signal: nothing to interrupt
    p.send_signal(signal.SIGINT)
    t0 = time.time()
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:           # a hang: have the child print where every thread is
        p.send_signal(signal.SIGABRT)
        _, err = p.communicate(timeout=60)
        pytest.fail(f"try {k}: no exit 30 s after SIGINT; the child's threads when aborted:\n{err[-8000:]}")
    return time.time() - t0, p.returncode, err


@pytest.mark.slow
def test_ctrl_c_at_random_moments_of_checkpointing_ends_the_run_within_seconds(small_sample, tmp_path):
    """SIGINT while a run checkpoints at every decision: the process ends by itself within a few seconds,
    says how to resume, and leaves no temporary file; the checkpoint it kept resumes."""
    c, src = small_sample
    rng = random.Random(26)
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "PYTHONFAULTHANDLER": "1"}
    for k in range(3):
        d = tmp_path / f"r{k}"
        d.mkdir()
        shutil.copyfile(src, d / "UC1.sample.nc")
        cmd = LIQDEM + ["run", "UC1", "--scale", "ci", "--n-particles", "120", "--out", str(d), "--quiet",
                        "--checkpoint-every", "0"]
        got = _interrupt_after_first_checkpoint(cmd, d, rng, env, k)
        if got is None:
            continue
        seconds, rc, err = got
        assert seconds < 10 and rc == 130, err
        assert "rerun with --resume" in err
        assert not [f for f in os.listdir(d) if ".tmp" in f]
        r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
        assert r.returncode == 0 and validate_file(d / "UC1.nc") == [], r.stderr


@pytest.mark.slow
def test_ctrl_c_in_the_python_api_stops_at_a_decision_and_the_checkpoint_resumes(small_sample, tmp_path):
    """The same through ``api.run_case``, as a notebook's interrupt sends it: KeyboardInterrupt within
    seconds, no temporary file, and ``resume=True`` finishes from the checkpoint kept."""
    c, src = small_sample
    rng = random.Random(2026)
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "PYTHONFAULTHANDLER": "1"}
    code = ("import sys; from liqdem import api, presets; "
            "c = presets.case('UC1', 'ci', 1, n_particles=120); "
            "api.run_case(c, sys.argv[1], checkpoint_every_s=0, resume=len(sys.argv) > 2)")
    for k in range(2):
        d = tmp_path / f"a{k}"
        d.mkdir()
        shutil.copyfile(src, d / "UC1.sample.nc")
        got = _interrupt_after_first_checkpoint([sys.executable, "-c", code, str(d)], d, rng, env, k)
        if got is None:
            continue
        seconds, rc, err = got
        assert seconds < 10 and rc != 0 and "KeyboardInterrupt" in err, err
        assert "interrupt noted" in err
        assert not [f for f in os.listdir(d) if ".tmp" in f]
        r = subprocess.run([sys.executable, "-c", code, str(d), "resume"], capture_output=True, text=True,
                           env=env, timeout=600)
        assert r.returncode == 0 and validate_file(d / "UC1.nc") == [], r.stderr


def test_export_reads_a_checkpoint_and_refuses_a_campaign_file_in_one_line(small_sample, tmp_path, capsys):
    from liqdem.state_file import from_dataset
    from liqdem.ncio import read_dataset
    from liqdem.protocols.history import Recorder, checkpoint_paths, save_partial
    c, src = small_sample
    out = tmp_path / "UC1.nc"
    save_partial(out, from_dataset(read_dataset(src)), Recorder(), {"p0": 1e5}, seed=1)
    ck = checkpoint_paths(out)[0]
    assert main(["export", str(ck), "--format", "vtk", "--out", str(tmp_path / "vis")]) == 0
    assert (tmp_path / "vis" / "UC1.nc.ckpt_particles.vtu").is_file()
    assert main(["export", str(ck), "--format", "vtk", "--record", "3", "--out", str(tmp_path / "vis")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_a_spec_that_is_not_utf8_and_an_empty_out_are_one_line(tmp_path, capsys):
    spec = tmp_path / "bad.yaml"
    spec.write_bytes(b"name: x\nout: o\ngrid: {seed: [1]}\n# \xff\xfe\n")
    assert main(["campaign", str(spec), "--quiet"]) == 2
    assert "not UTF-8" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["run", "UC1", "--out", ""])
    assert e.value.code == 2 and "empty" in capsys.readouterr().err


@pytest.fixture(scope="module")
def sample_vars(small_sample):
    import xarray as xr
    with xr.open_dataset(small_sample[1]) as ds:
        return {v: ds[v].shape for v in ds.data_vars if ds[v].dtype.kind in "fiu" and ds[v].size}


def test_any_changed_value_of_a_state_is_refused(small_sample, sample_vars, tmp_path_factory):
    """Property (hypothesis, bounded): one element of any data variable of a sample changed by one bit of
    its stored value is refused by validate, whichever variable and element."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st
    names = sorted(sample_vars)

    @settings(max_examples=40, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(name=st.sampled_from(names), where=st.floats(0.0, 1.0, exclude_max=True), bit=st.integers(0, 51))
    def check(name, where, bit):
        import numpy as np
        f = tmp_path_factory.mktemp("flip") / "s.sample.nc"
        shutil.copyfile(small_sample[1], f)
        with netCDF4.Dataset(f, "a") as nc:
            var = nc.variables[name]
            a = np.array(var[...])
            flat = a.reshape(-1)
            k = int(where * flat.size)
            raw = flat.view(np.uint64 if flat.dtype.itemsize == 8 else np.uint32 if flat.dtype.itemsize == 4 else np.uint8)
            raw[k] ^= np.array(1, raw.dtype) << np.array(bit % (8 * flat.dtype.itemsize), raw.dtype)
            var[...] = a
        problems = validate_file(f)
        assert problems and any("differ from what was written" in p or "non-finite" in p.lower() or "must" in p
                                for p in problems), (name, k, bit, problems)
    check()


def test_records_keep_paths_that_hold_on_any_machine():
    from liqdem.ncio import portable_command, portable_path
    assert portable_path("/tmp/clone7/x/src/liqdem/studies/sliding_check.py") == "src/liqdem/studies/sliding_check.py"
    assert portable_path("/scratch/run/bench/packings") == "bench/packings"
    assert portable_path("/scratch/run/data/paper") == "data/paper"
    assert portable_path("/scratch/elsewhere/out.json") == "…/out.json"
    assert portable_path("data/quick") == "data/quick"
    assert portable_command(["/a/b/bench/run_bench.py", "--out", "/x/y.json", "-n", "2"]) == \
        "bench/run_bench.py --out …/y.json -n 2"


def test_no_committed_result_names_a_path_of_the_machine_that_made_it():
    """The committed result files (book/data, bench/*.json, tests/data) carry no absolute path of the machine
    that wrote them: provenance must read the same on every machine."""
    import re
    root = Path(__file__).resolve().parents[1]
    files = [*root.glob("book/data/**/*.json"), *root.glob("bench/*.json")]
    bad = [f"{f.relative_to(root)}: {m}" for f in files
           for m in re.findall(r'"(/(?:tmp|root|work|home)/[^"]*)"', f.read_text(encoding="utf-8"))]
    for f in [*root.glob("book/data/**/*.nc"), *root.glob("tests/data/*.nc")]:
        with xr.open_dataset(f) as ds:
            text = " ".join(str(v) for v in ds.attrs.values())
        bad += [f"{f.relative_to(root)}: {m}" for m in re.findall(r"(?<![\w.])/(?:tmp|root|work|home)/\S+", text)]
    assert bad == []
