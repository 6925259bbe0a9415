"""Command-line interface: ``liqdem prepare | run | info | validate | campaign | export | params``.

The commands and the entry point :func:`main`; the parser (every option and its help) is
:mod:`liqdem.cli_parser`.

Run ``liqdem COMMAND --help`` for the options of each command.  Errors in the input (an
option outside its supported range, an unusable output location, a checkpoint of another run)
give one line on stderr and exit status 2, before any computation; a numerical blow-up exits
with 3, a failed write (a full disk, an I/O error) with 4.  Warnings are one line each.
"""

from __future__ import annotations

import argparse
import re
import sys
import warnings
from pathlib import Path

import numba

from . import api, knobs, ncio
from .api import PreparationWarning, RunRefused
from .campaign import run_campaign
from .cli_parser import PREPARATION_KNOBS, TEST_KNOBS, _parameter_classes, build_parser
from .export import export
from .info import caveats, describe
from .ncio import DiskFullError
from .params import ParameterError
from .paramspec import text_table
from .preflight import check_options, check_output_dir, check_output_file
from .presets import TESTS, resolve
from .protocols.history import CheckpointError, CheckpointWarning, checkpoint_paths, remove_partial
from .schema import SCHEMA_VERSION, SchemaError, open_checked, validate_file
from .simulation import NumericalInstability

def _bar(quiet, total, desc, unit):
    if quiet:
        return None
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, leave=True, dynamic_ncols=True, file=sys.stderr)


def _given(args) -> dict:
    """The knob options of ``args``, each checked once against its range, in the option's unit
    (:func:`liqdem.knobs.given_of_args`)."""
    return knobs.given_of_args(args, PREPARATION_KNOBS + (TEST_KNOBS if hasattr(args, "q_amp") else ()))


def _case(args, test, given: dict | None = None):
    """The case of ``test`` with the knob options of ``args`` (``given``: those of :func:`_given`, read once
    for every test of a command), resolved (:func:`liqdem.presets.resolve`)."""
    given = _given(args) if given is None else given
    return resolve({"test_id": knobs.Given(test, "test"), **given})


def _prep_progress(quiet, label):
    bar = _bar(quiet, None, f"{label} preparation", "step")
    if bar is None:
        return None, None
    state = {"stage": None}

    def cb(stage, steps, m):
        if stage != state["stage"]:
            state["stage"] = stage
            bar.set_description(f"{label} {stage}")
        bar.n = steps
        bar.set_postfix_str(f"p'={m.p / 1e3:.1f} kPa e={m.void_ratio:.3f}", refresh=False)
        bar.refresh()
    return cb, bar


def _preflight(args):
    """Check the options that are no knob before any work (the knobs: by the case they build); applies
    --threads."""
    check_options(args, numba.config.NUMBA_NUM_THREADS)
    if getattr(args, "threads", None) is not None:
        api.THREADS = args.threads


def _notes(args, cases=None):
    """What the accepted options mean where it is not obvious (printed once every check has passed)."""
    for t, c in (cases or {}).items():
        if c.cyclic is not None:
            a, p0 = c.cyclic.q_amplitude, c.preparation.p_high
            how = ("--q-amp" if getattr(args, "q_amp", None) is not None else
                   "--csr" if getattr(args, "csr", None) is not None else "the paper's CSR, the default")
            print(f"note: {t}: q_amp = {a / 1e3:g} kPa, CSR = {a / (2 * p0):.3g} at p'0 = {p0 / 1e3:g} kPa ({how})",
                  file=sys.stderr)
    if getattr(args, "mu_prep", None) == 0:
        print("note: --mu-prep 0 makes the compression to 20 kPa frictionless: the densest sample of this "
              "preparation", file=sys.stderr)


def _check_sample_out(out: Path, force: bool) -> None:
    """Refuse an --out of ``prepare`` that is something other than a liqdem sample file, unless ``force``
    (and never a device, a FIFO or a folder)."""
    if not (out.exists() or out.is_symlink()):
        return
    if not out.is_file():
        raise ParameterError(f"--out {out} exists and is not a regular file (a device, a FIFO, a folder or a "
                             "broken link): name the sample file to write")
    ds, problems = open_checked(out)
    what = None if ds is not None and not problems and ds.attrs.get("kind") == "sample" else (
        f"a liqdem {ds.attrs.get('kind')} file" if ds is not None and ds.attrs.get("kind") else "not a liqdem sample file")
    if what and not force:
        raise ParameterError(f"--out {out} exists and is {what}; --force replaces it, or name another file")


def _cmd_prepare(args):
    _preflight(args)
    c = _case(args, args.test)
    check_output_file(args.out)
    _check_sample_out(args.out, args.force)
    _notes(args)
    if not args.force and args.out.is_file():
        ds, _ = open_checked(args.out)
        if ds.attrs.get("preparation_key") == api.sample_key(c):
            print(f"{args.test}: up to date ({args.out}); --force prepares it again")
            return 0
    cb, bar = _prep_progress(args.quiet, args.test)
    # a sample of another preparation at OUT is kept beside it under its own name (reuse=True moves it)
    sim, attrs = api.prepare_case(c, args.out, progress=cb, reuse=not args.force)
    if bar is not None:
        bar.close()
    state = "" if int(attrs.get("preparation_converged", 1)) else " (preparation NOT converged)"
    print(f"{args.test}: {sim.n_particles} particles, void ratio {attrs['void_ratio']:.4f}, "
          f"p' = {attrs['p'] / 1e3:.2f} kPa{state} -> {args.out}")
    return 0


def _up_to_date(out: Path, c) -> bool:
    if not out.is_file():
        return False
    ds, problems = open_checked(out, "history")
    if ds is None or problems:
        return False
    # a file of another schema layout (major.minor) is rerun: it lacks what this version writes
    same_layout = str(ds.attrs.get("schema_version")).rsplit(".", 1)[0] == SCHEMA_VERSION.rsplit(".", 1)[0]
    return same_layout and ds.attrs.get("config") == c.config


def _cases(args, tests):
    """Every case asked for, built (and so checked, once) before any of them runs."""
    cases, given = {}, _given(args)
    for t in tests:
        try:
            cases[t] = _case(args, t, given)
        except ParameterError as exc:
            raise ParameterError(f"{t}: {exc}" + (" (run all includes it; run the tests one by one)"
                                                  if args.test == "all" else "")) from None
    return cases


def _test_progress(quiet, t, c):
    if c.cyclic is not None:
        bar = _bar(quiet, c.cyclic.max_cycles, f"{t} cycles", "cycle")

        def prog(cycle, m):
            if bar is not None:
                bar.n = cycle - 1
                bar.set_postfix_str(f"p'={m.p / 1e3:.1f} kPa q={m.q / 1e3:.1f} kPa ea={m.axial_strain:.4f}",
                                    refresh=False)
                bar.refresh()
    else:
        bar = _bar(quiet, 100, f"{t} shear", "%")

        def prog(frac, m):
            if bar is not None:
                bar.n = int(100 * frac)
                bar.set_postfix_str(f"p'={m.p / 1e3:.1f} kPa q={m.q / 1e3:.1f} kPa", refresh=False)
                bar.refresh()
    return prog, bar


def _cmd_run(args):
    if args.resume and args.restart:
        raise ParameterError("--resume continues a checkpoint and --restart discards it: give one of them")
    _preflight(args)
    cases = _cases(args, TESTS if args.test == "all" else (args.test,))
    check_output_dir(args.out)
    for t, c in cases.items():
        if args.resume and not _up_to_date(args.out / f"{t}.nc", c):
            api.check_resume(c, args.out)  # every checkpoint belongs to the run asked for, before any runs
    _notes(args, cases)
    for t, c in cases.items():
        out = args.out / f"{t}.nc"
        ckpt = checkpoint_paths(out)[0]
        if not args.force and _up_to_date(out, c):
            if args.resume and ckpt.exists():
                remove_partial(out)  # left by a kill after the result was written
            print(f"{t}: up to date ({out}){'; nothing to resume' if args.resume else ''}; --force reruns it")
            continue
        if ckpt.exists() and not (args.resume or args.restart):
            print(f"note: {t}: starting afresh; the checkpoint {ckpt} of an earlier run is replaced at the first "
                  "checkpoint of this one (--resume continues it)", file=sys.stderr)
        elif args.resume and not ckpt.exists():
            print(f"note: {t}: no checkpoint in {args.out}; starting afresh", file=sys.stderr)
        cb, pbar = _prep_progress(args.quiet, t)
        prog, bar = _test_progress(args.quiet, t, c)
        try:
            ds = api.run_case(c, args.out, resume=args.resume, restart=args.restart,
                          allow_unconverged=args.allow_unconverged, checkpoint_every_s=args.checkpoint_every,
                          progress_prepare=cb, progress_test=prog)
        finally:
            for b in (pbar, bar):
                if b is not None:
                    b.close()
        s = api.summary(ds)
        _print_block(f"{t}: e0 = {s['void_ratio_before_shear']:.4f}, q_peak = {s['q_peak'] / 1e3:.1f} kPa, "
                     f"final p' = {s['p_final'] / 1e3:.1f} kPa ({s['end_reason']}) -> {out}", caveats(ds))
    return 0


def _print_block(head: str, lines):
    """``head`` and, indented under it, each of ``lines``."""
    print("\n".join([head, *(f"  {x}" for x in lines)]))


def _cmd_info(args):
    ds, problems = open_checked(args.file)
    if ds is None:
        print(f"{args.file}: {problems[0] if problems else 'cannot be read'}", file=sys.stderr)
        return 2
    kind = ds.attrs.get("kind", "?")
    if problems:
        tmp = re.search(r"\.tmp-?(\d+)$", args.file.name)
        what = (f"the temporary file of a write that did not finish (process {tmp.group(1)}), not a result"
                if tmp else f"not a valid liqdem {kind} file")
        print(f"{args.file}: {what}: {problems[0]} ({len(problems)} problem(s); "
              f"'liqdem validate {args.file}' lists them)", file=sys.stderr)
        return 1
    a = ds.attrs
    what = (f"{a.get('n_particles')} particles, seed {a.get('seed')}, " if "n_particles" in a else "")
    _print_block(f"{args.file}: liqdem {kind} file, schema {a.get('schema_version')}, {what}"
                 f"created {a.get('created')}, commit {a.get('git_commit')}", describe(ds))
    return 0


def _cmd_validate(args):
    problems = validate_file(args.file)
    if problems:
        for p in problems:
            print(f"{args.file}: {p}", file=sys.stderr)
        return 1
    print(f"{args.file}: valid")
    return 0


def _cmd_params(args):
    classes = _parameter_classes()
    print("\n\n".join(text_table(c) for n, c in classes.items() if args.name in (None, n)))
    return 0


def _cmd_campaign(args):
    if isinstance(args.workers, bool) or not 1 <= args.workers <= 1024:
        raise ParameterError(f"--workers = {args.workers} must be an integer in [1, 1024]")
    r = run_campaign(args.spec, scheduler=args.scheduler, workers=args.workers, quiet=args.quiet,
                     combine_only=args.combine_only, only=args.only, allow_dirty=args.allow_dirty,
                     carry_from=args.carry_from, threads=args.threads)
    print(f"campaign: {r['total']} cases, {r['run']} run, {r['skipped']} skipped (done before"
          + (f"; {r['carried']} of them carried from {args.carry_from}" if r.get("carried") else "") + "), "
          f"{r['failed']} failed" + (f", {r['failed_before']} failed before" if r.get("failed_before") else "")
          + (f", {r['missing']} not run yet" if r["missing"] else "") + f" -> {r['dataset']}")
    for f in r["failures"]:
        print(f"  failed {f['key']}: {f['error']}", file=sys.stderr)
    return 1 if r["failed"] else 0


def _cmd_export(args):
    check_output_dir(args.out)
    files = export(args.file, args.format, args.out, record=args.record)
    print(f"{args.file}: {len(files)} files -> {args.out}")
    for f in files:
        if f.suffix == ".pvd":
            print(f"  ParaView series: {f}")
    return 0


def _one_line(exc) -> str:
    if isinstance(exc, SchemaError):
        v = exc.violations
        more = f" (and {len(v) - 1} more; liqdem validate {exc.path} lists them)" if len(v) > 1 else ""
        return f"{exc.path + ': ' if exc.path else ''}{v[0] if v else exc}{more}"
    return " ".join(str(exc).split())


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"liqdem: warning: {' '.join(str(message).split())}", file=sys.stderr)


EXIT_CODES = (
    ((ParameterError, SchemaError, RunRefused, CheckpointError), 2, lambda e: _one_line(e)),
    (FileNotFoundError, 2, lambda e: f"file not found: {e.filename or e}"),
    (NumericalInstability, 3, lambda e: f"numerical instability, nothing written: {_one_line(e)}"),
    (DiskFullError, 4, lambda e: e.strerror),
    (OSError, 4, lambda e: f"cannot write or read {e.filename or ''}: {_one_line(e.strerror or e)}"),
    (KeyboardInterrupt, 130, None),
)
"""(exception types, exit status, the one line printed) of the errors a command ends with, first match
wins: 2 bad input, 3 a numerical blow-up, 4 the file system, 130 Ctrl-C (its line is the command's entry
of :data:`INTERRUPTED`); anything else is a bug and keeps its traceback."""

INTERRUPTED = {
    "run": "interrupted; rerun with --resume to continue from the last checkpoint (from the start if the "
           "run had written none yet)",
    "campaign": "interrupted; rerun the same command to continue (finished cases are kept, the others "
                "resume from their checkpoints)",
    "prepare": "interrupted; rerun to prepare again (a preparation keeps no checkpoint; a sample written "
               "before the interrupt is reused)",
}
"""What a Ctrl-C leaves and how to go on, per command (the others write nothing or write atomically)."""


def signed_values_attached(argv: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """``argv`` with ``--option -inf`` (or -1e5, -nan) written ``--option=-inf``: argparse takes such a
    value for an option and answers "expected one argument", so the range check, which names the allowed
    range, never saw it.  Only options that take one value are joined."""
    takes_value = set()
    parsers = [parser]
    while parsers:
        for action in parsers.pop()._actions:
            if isinstance(action, argparse._SubParsersAction):
                parsers.extend(action.choices.values())
            elif action.option_strings and action.nargs is None:
                takes_value.update(action.option_strings)
    out, i = [], 0
    while i < len(argv):
        value = argv[i + 1] if i + 1 < len(argv) else ""
        if argv[i] in takes_value and value.startswith("-") and knobs.reads_as_number(value):
            out.append(f"{argv[i]}={value}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(signed_values_attached(sys.argv[1:] if argv is None else list(argv), parser))
    handlers = {"prepare": _cmd_prepare, "run": _cmd_run, "info": _cmd_info,
                "validate": _cmd_validate, "campaign": _cmd_campaign, "params": _cmd_params,
                "export": _cmd_export}
    with warnings.catch_warnings():
        for category in (PreparationWarning, CheckpointWarning):
            warnings.simplefilter("always", category)
        warnings.showwarning = _show_warning
        try:
            if args.command in ("run", "prepare"):       # Ctrl-C taken at the next decision, never mid-write
                with ncio.interrupts_deferred():
                    return handlers[args.command](args)
            return handlers[args.command](args)
        except (Exception, KeyboardInterrupt) as exc:  # noqa: BLE001 - the known ones become one line
            for types, code, text in EXIT_CODES:
                if isinstance(exc, types):
                    line = text(exc) if text else INTERRUPTED.get(args.command, "interrupted")
                    print(f"liqdem: {line}", file=sys.stderr)
                    return code
            raise


if __name__ == "__main__":
    sys.exit(main())
