"""Running a campaign: preparation and case tasks on ``dask.distributed``, resumable, failures kept.

Samples are prepared once per distinct preparation as tasks of their own; each case then runs
``api.run_case`` on its sample in ``OUT/cases/<key>/``, or, in a prepare-only campaign, the case is its
sample.  A finished case is skipped on a rerun, a case killed part way continues from its checkpoint,
and failures are listed in ``OUT/failures.json``; the summaries are combined at the end
(:mod:`liqdem.campaign.combine`), with the cases carried over from an earlier combined file where asked
(:mod:`liqdem.campaign.carry`).
"""

from __future__ import annotations

import json
import logging
import os
import time
from contextlib import contextmanager
from pathlib import Path

from ..params import ParameterError
from .carry import carried_cells, carry_into, load_carry
from .combine import combine, same_config, write_nc
from .spec import CampaignSpec, as_case, load_spec, parse_selection, sample_file_of, selected


def sample_done(sample_file: Path, kw) -> bool:
    """True if ``sample_file`` validates and holds the preparation of the case ``kw`` (a case, or the arguments
    of :func:`liqdem.presets.case`; prepare-only campaigns)."""
    from ..api import sample_key
    from ..schema import open_checked
    if not Path(sample_file).is_file():
        return False
    ds, problems = open_checked(sample_file, "sample")
    if ds is None or problems:
        return False
    try:
        return ds.attrs.get("preparation_key") == sample_key(as_case(kw))
    except ParameterError:
        return False


def is_done(case_dir: Path, kw) -> bool:
    """True if ``case_dir/<test>.nc`` validates and was made with this configuration (a case, or the arguments
    of :func:`liqdem.presets.case`)."""
    from ..schema import open_checked
    test_id = kw.test_id if hasattr(kw, "test_id") else kw["test_id"]
    f = Path(case_dir) / f"{test_id}.nc"
    if not f.is_file():
        return False
    ds, problems = open_checked(f, "history")
    if ds is None or problems:
        return False
    return same_config(ds, kw)


def prepare_one(kw, sample_file: str, threads: int = 1):
    """Worker task: prepare (or reuse) the sample of one case (a case, or the arguments of
    :func:`liqdem.presets.case`) on ``threads`` numba threads; returns None or the error message."""
    try:
        import numba
        from .. import api
        numba.set_num_threads(threads)
        api.THREADS = threads
        api.prepare_case(as_case(kw), sample_file)
        return None
    except Exception as exc:  # noqa: BLE001 - reported with every case that needs the sample
        return f"preparation of {Path(sample_file).name} failed: {type(exc).__name__}: {exc}"


def run_one(key: str, kw, case_dir: str, sample_file: str | None = None, sample_error: str | None = None,
            threads: int = 1):
    """Worker task: run one case on ``threads`` numba threads (the bits do not depend on their number);
    returns (key, "done", seconds) or (key, "failed", message).

    ``kw`` is the case (or the arguments of :func:`liqdem.presets.case`); ``sample_error`` is the result of
    the :func:`prepare_one` task this case waits for.
    """
    if sample_error:
        return key, "failed", sample_error
    t0 = time.perf_counter()
    try:
        import numba
        from .. import api
        numba.set_num_threads(threads)
        api.THREADS = threads
        # a case killed part way (worker lost, campaign interrupted) continues from its checkpoint; one
        # left by another configuration of the spec is discarded
        api.run_case(as_case(kw), case_dir, sample_file=sample_file, resume=True, restart_on_mismatch=True)
        return key, "done", time.perf_counter() - t0
    except Exception as exc:  # noqa: BLE001 - reported, the campaign goes on
        return key, "failed", f"{type(exc).__name__}: {exc}"


def _prepared(key: str, sample_error: str | None):
    """Worker task of a prepare-only case: the outcome of its preparation task, as :func:`run_one` gives it."""
    return (key, "failed", sample_error) if sample_error else (key, "done", 0.0)


def prepare_samples(kws: list[dict], samples_dir, *, workers: int = 2, scheduler: str | None = None,
                    quiet: bool = False, desc: str = "samples", on_done=None) -> list[tuple[Path, str | None]]:
    """Prepare (or reuse) the sample of each case ``kws[i]`` (arguments of :func:`liqdem.presets.case`)
    in ``samples_dir``, on the campaign's Dask runner (one task per distinct sample, as in a prepare-only
    campaign: named by its preparation, a valid one on disk reused, so a batch stopped part way resumes).

    For the batches that are not a grid (the preparation checks' groups, the μ_prep calibration's
    iterations).  ``on_done(sample_file, error)`` is called as each preparation ends (error None when it
    succeeded).  Returns, per case, (its sample file, None or the error of its preparation)."""
    from ..api import shared_sample_path
    if workers < 1:
        raise ParameterError(f"workers = {workers} must be >= 1")
    cases = [as_case(kw) for kw in kws]                  # each resolved (and checked) once
    files = [shared_sample_path(c, samples_dir) for c in cases]
    todo = {}
    for f, kw in zip(files, cases):
        if f not in todo and not sample_done(f, kw):
            todo[f] = kw
    errors: dict = {}
    bar = None
    if not quiet:
        import sys
        from tqdm import tqdm
        bar = tqdm(total=len(set(files)), initial=len(set(files)) - len(todo), desc=desc, unit="sample",
                   dynamic_ncols=True, file=sys.stderr)
    if todo:
        Path(samples_dir).mkdir(parents=True, exist_ok=True)
        with _dask(scheduler, workers) as client:
            from dask.distributed import as_completed
            futs = {client.submit(prepare_one, kw, str(f), key=f"liqdem-sample-{f.name}", pure=False): f
                    for f, kw in todo.items()}
            for fut in as_completed(futs):
                try:
                    errors[futs[fut]] = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. a worker died
                    errors[futs[fut]] = f"preparation of {futs[fut].name} failed: {type(exc).__name__}: {exc}"
                if on_done is not None:
                    on_done(futs[fut], errors[futs[fut]])
                if bar is not None:
                    bar.update(1)
    if bar is not None:
        bar.close()
    return [(f, errors.get(f)) for f in files]


@contextmanager
def _dask(scheduler, workers):
    """A Dask client of the cluster at ``scheduler``, or of a local cluster of ``workers`` one-thread
    processes (closed on exit)."""
    from dask.distributed import Client, LocalCluster
    from ..preflight import SCHEDULER_TIMEOUT_S
    cluster = None
    if scheduler:  # probed by run_campaign already; the timeout covers a scheduler that accepts but hangs
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"cannot reach the dask scheduler at {scheduler} ({' '.join(str(exc).split())})") from None
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.WARNING)
        client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


ALLOW_DIRTY_ENV = "LIQDEM_ALLOW_DIRTY"
"""Set to 1, the environment's ``allow_dirty`` (the test suite sets it: tests run on working trees)."""


def source_check(out: Path, allow_dirty: bool) -> str | None:
    """Refuse (:class:`~liqdem.api.RunRefused`) to run a campaign from a checkout with uncommitted changes unless
    ``allow_dirty``; then keep them as ``OUT/source-<sha>.diff`` (what every file's ``git_diff_sha256`` names)
    and return that file's name.  None for a clean checkout (or one git cannot read)."""
    from ..api import RunRefused
    from ..ncio import git_commit, source_diff, source_diff_sha256
    if not git_commit().endswith("-dirty"):
        return None
    if not (allow_dirty or os.environ.get(ALLOW_DIRTY_ENV) == "1"):
        raise RunRefused(f"liqdem's checkout has uncommitted changes ({git_commit()}): a campaign's files must say "
                         "which code made them, so commit first, or pass --allow-dirty, which keeps the diff in "
                         "OUT/source-<sha>.diff")
    name = f"source-{source_diff_sha256()}.diff"
    if not (out / name).is_file():
        _write_text(out / name, source_diff())
    return name


def run_campaign(spec: CampaignSpec | str | os.PathLike, *, scheduler: str | None = None, workers: int = 2,
                 quiet: bool = False, combine_only: bool = False, only=None, allow_dirty: bool = False,
                 carry_from=None, threads: int = 1) -> dict:
    """Run (or resume) a campaign and write the combined Dataset.

    ``combine_only``: run nothing, only combine the cases finished so far (those listed in failures.json
    get status "failed", the others "missing"), e.g. to use part of a long campaign while the rest
    waits for another session.
    ``allow_dirty``: run from a checkout with uncommitted changes (:func:`source_check`; refused otherwise,
    combining included).
    ``only``: run only the grid points in this selection (``["test=UC3", "seed=1,2"]`` or
    {name: values}, see :func:`parse_selection`); the others are kept as they are (finished ones in the
    combined file, failures of an earlier run in failures.json) or count as missing.
    ``carry_from``: a combined file of this campaign (e.g. the committed ``book/data/beyond/<name>.nc``):
    each grid point done there and not in a case folder here counts as done and is copied into the new
    combined file as it is (:mod:`liqdem.campaign.carry`), so a campaign resumes on a machine that has none of
    its case folders.
    ``threads``: numba threads of each case (default 1; the bits do not depend on it): a few long cases on
    a many-core machine run sooner with ``workers`` x ``threads`` = the cores than one thread each.
    Returns ``{"total", "run", "skipped", "failed", "missing", "failures": [{key, error, ...}], "dataset": path,
    "carried"}`` (``skipped`` counts the carried cases too).
    """
    from ..preflight import check_output_dir, check_scheduler
    spec = spec if isinstance(spec, CampaignSpec) else load_spec(spec)
    if not quiet:
        import sys
        print(f"campaign {spec.name}: {spec.n_cases} case{'s' if spec.n_cases != 1 else ''} "
              f"({' x '.join(f'{len(v)} {n}' for n, v in spec.grid.items())}) -> {spec.out}", file=sys.stderr)
    if workers < 1:
        raise ParameterError(f"workers = {workers} must be >= 1")
    import numba
    if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
        raise ParameterError(f"threads = {threads!r} must be an integer in [1, {numba.config.NUMBA_NUM_THREADS}] "
                             "(the numba threads of each case; at most NUMBA_NUM_THREADS)")
    check_output_dir(spec.out, "campaign spec: out")
    check_output_dir(spec.samples_dir, "campaign spec: samples")
    if scheduler:
        check_scheduler(scheduler)
    carry = load_carry(carry_from, spec) if carry_from is not None else None
    out = Path(spec.out)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    from ..api import output_lock
    with output_lock(out / CAMPAIGN_LOCK):      # a second campaign on this folder is refused at once
        source_check(out, allow_dirty)
        return _run_locked(spec, out, scheduler=scheduler, workers=workers, quiet=quiet,
                           combine_only=combine_only, only=only, carry=carry, threads=threads)


CAMPAIGN_LOCK = "campaign"
"""The name whose lock (``OUT/.campaign.lock``, :func:`liqdem.api.output_lock`) a campaign holds on its
output folder while it runs or combines: two campaigns on one folder, of one spec or of two, would mix
their cases and overwrite each other's failure lists."""


def _run_locked(spec: CampaignSpec, out: Path, *, scheduler, workers, quiet, combine_only, only, carry,
                threads) -> dict:
    selection = only if isinstance(only, dict) else parse_selection(spec, only)
    points = {spec.key(pt): pt for pt in spec.cases()}
    prep_only = bool(spec.overrides.get("prepare_only"))
    todo, skipped, left_out, carried = {}, 0, set(), set()
    cases, bad = {}, {}
    for key, pt in points.items():
        try:
            cases[key] = spec.case(pt)             # each point resolved once; its values were checked with the spec
        except ParameterError as exc:
            bad[key] = f"ParameterError: {exc}"
        c = cases.get(key)
        done = c is not None and (sample_done(sample_file_of(spec, c), c) if prep_only
                                  else is_done(out / "cases" / key, c))
        if done:
            skipped += 1
        elif carried_cells(carry, [key]):
            skipped += 1
            carried.add(key)
        elif selected(pt, selection):
            todo[key] = c
        else:
            left_out.add(key)
    kept = _earlier_failures(out, left_out)     # failures of points this selection leaves out
    failures, ran = [], 0
    if combine_only:     # the cases that failed in an earlier run stay failed, the others not done are missing
        ds_path = out / f"{spec.name}.nc"
        before = {f["key"]: f.get("error", "") for f in _earlier_failures(out, set(todo) | left_out)}
        _combined(spec, carry, carried, failed=before,
                  missing=(set(todo) | left_out | carried) - set(before)).pipe(write_nc, ds_path)
        return {"total": len(points), "run": 0, "skipped": skipped, "failed": 0, "failed_before": len(before),
                "missing": len(todo) + len(left_out) - len(before), "failures": [], "dataset": ds_path,
                "carried": len(carried)}
    # one preparation task per distinct sample; a case that cannot even be configured fails here
    from ..api import shared_sample_path
    sample_of_key = {key: str(shared_sample_path(c, spec.samples_dir)) for key, c in todo.items() if c is not None}
    for key in [k for k, c in todo.items() if c is None]:
        del todo[key]
        failures.append({"key": key, "error": bad[key], **points[key]})
    bar = None
    if not quiet:
        import sys
        from tqdm import tqdm
        bar = tqdm(total=len(points) - len(left_out), initial=skipped + len(failures), desc=f"campaign {spec.name}",
                   unit="case", dynamic_ncols=True, file=sys.stderr)
    if todo:
        with _dask(scheduler, workers) as client:
            from dask.distributed import as_completed
            slots = max(1, sum(client.nthreads().values()))
            Path(spec.samples_dir).mkdir(parents=True, exist_ok=True)
            preps = {}
            for k, kw in todo.items():
                sf = sample_of_key[k]
                if sf not in preps:
                    preps[sf] = client.submit(prepare_one, kw, sf, threads, key=f"liqdem-sample-{Path(sf).name}",
                                              pure=False)
            if prep_only:   # the case is its sample: one task per case, its result that of the preparation
                futs = [client.submit(_prepared, k, preps[sample_of_key[k]], key=f"liqdem-case-{k}", pure=False)
                        for k in todo]
            else:
                futs = [client.submit(run_one, k, kw, str(out / "cases" / k), sample_of_key[k],
                                      preps[sample_of_key[k]], threads, key=f"liqdem-case-{k}", pure=False)
                        for k, kw in todo.items()]
            left = len(futs)

            def post():
                if bar is not None:
                    bar.set_postfix(done=skipped + ran, running=min(left, slots), failed=len(failures))
            post()
            for fut in as_completed(futs):
                left -= 1
                try:
                    key, status, info = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. a worker died
                    key, status, info = fut.key.removeprefix("liqdem-case-"), "failed", f"{type(exc).__name__}: {exc}"
                if status == "done":
                    ran += 1
                else:
                    failures.append({"key": key, "error": info, **points[key]})
                if bar is not None:
                    bar.update(1)
                    post()
    if bar is not None:
        bar.close()
    failures.sort(key=lambda f: f["key"])
    _write_json(out / "failures.json", sorted(failures + kept, key=lambda f: f["key"]))
    ds_path = out / f"{spec.name}.nc"
    failed = {f["key"]: f.get("error", "") for f in failures + kept}
    _combined(spec, carry, carried, failed=failed, missing=(left_out | carried) - set(failed)).pipe(write_nc, ds_path)
    return {"total": len(points), "run": ran, "skipped": skipped, "failed": len(failures),
            "missing": len(left_out - set(failed)), "failures": failures, "dataset": ds_path,
            "carried": len(carried)}


def _combined(spec, carry, carried, *, failed, missing):
    """The combined Dataset, with the ``carried`` grid points' cells copied from ``carry``."""
    ds = combine(spec, failed=failed, missing=missing)
    return carry_into(ds, spec, carry, carried) if carry is not None else ds


def _earlier_failures(out: Path, keys: set) -> list[dict]:
    """The entries of an earlier failures.json for ``keys`` (points a selection leaves out)."""
    f = out / "failures.json"
    if not keys or not f.is_file():
        return []
    try:
        return [x for x in json.loads(f.read_text()) if x.get("key") in keys]
    except (ValueError, AttributeError):
        return []


def _write_text(path: Path, text: str):
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def _write_json(path: Path, obj):
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(obj, indent=2, default=str))
    os.replace(tmp, path)
