#!/usr/bin/env python3
"""liqdem benchmark: ours against YADE 2023.02a and LIGGGHTS 3.8.0 on the same workload.

Every code starts from the identical dense periodic Hertz-Mindlin packing at ~100 kPa
(bench/packings/pack_N.txt.gz, copies of ../shared/bench/packings), uses the same material (G = 1 GPa, nu = 0.2,
mu = 0.32, rho = 2650 kg/m3) and the same fixed time step (10 % of the Rayleigh time of
the smallest particle), and is compressed slowly along z (1/s, x and y fixed) while
STEPS timed steps run after WARMUP untimed ones.  Only the stepping loop is timed, each
code timing itself (YADE: perf_counter around O.run; LIGGGHTS: 'Loop time' of the timed
run; ours: perf_counter around sim.run).  Each run is a separate process under
/usr/bin/time -v (peak RSS); CPU use of *other* processes during the run is measured
from /proc/stat and the run is marked clean (< --clean-threshold cores) or contaminated.

Outputs: a markdown table on stdout and in bench/results.md, bench/results.json
(records per code x N x threads, ratios ours/peer, machine info), raw logs and input
files under bench/results/<timestamp>/.  With --quick the two summary files are
bench/results_quick.{md,json} so that a smoke test does not replace a full run.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'src'))
import peers  # noqa: E402
from host import (Log, check_ours, dpkg_version, ensure_peers, have, machine_info,  # noqa: E402
                  run_monitored, wait_for_quiet, write_atomic)
from report import markdown, summarise  # noqa: E402
from liqdem.ncio import portable_path  # noqa: E402

CODES = ('liqdem', 'liqdem-walls', 'yade', 'liggghts')
OURS = ('liqdem', 'liqdem-walls')
APT_PACKAGES = ('yade', 'liggghts', 'openmpi-bin', 'time')


def int_list(s: str):
    return [int(x) for x in s.replace(' ', '').split(',') if x]


# ---------------------------------------------------------------------------
# one run of one code
# ---------------------------------------------------------------------------
def command_for(code, n, t, inp, a, python):
    """(argv, extra env, parser) for one run."""
    if code == 'yade':
        return (['yade', '-n', '-x', '-j%d' % t, os.path.join(HERE, 'yade_stage.py'), inp['yade']], {},
                peers.parse_yade_output)
    if code == 'liggghts':
        lmp = ['liggghts', '-in', inp['deck'], '-echo', 'none', '-log', 'LOGFILE']
        if t == 1:
            return lmp, {}, peers.parse_liggghts_output
        mpi = ['mpirun', '--allow-run-as-root', '-np', str(t)]
        if t > (os.cpu_count() or 1):
            mpi.append('--oversubscribe')
        return mpi + lmp, {}, peers.parse_liggghts_output
    if code in OURS:
        walls = code == 'liqdem-walls'
        cmd = [python, os.path.join(HERE, 'run_liqdem.py'), inp['walls_pack'] if walls else inp['pack'],
               str(a.steps), str(a.warmup), '--dt', '%.17g' % inp['dt']] + (['--walls'] if walls else [])
        return cmd, {'NUMBA_NUM_THREADS': str(t)}, peers.parse_json_line
    raise ValueError(code)


def one_run(code, n, t, rep, inp, a, python, dirs, log):
    tag = '%s_N%d_t%d_r%d' % (code, n, t, rep)
    logfile = os.path.join(dirs['logs'], tag + '.log')
    cmd, extra, parser = command_for(code, n, t, inp, a, python)
    cmd = [c.replace('LOGFILE', os.path.join(dirs['logs'], tag + '.lammps')) for c in cmd]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', **extra)
    if code not in OURS:
        env.pop('NUMBA_NUM_THREADS', None)
    load_before, waited = wait_for_quiet(a.quiet_wait, a.quiet_threshold)
    with open(logfile + '.cmd', 'w') as f:
        f.write(' '.join(cmd) + '\n')
    m = run_monitored(cmd, logfile, dirs['run'], env, a.timeout)
    rec = dict(code=code, n_particles=n, threads=t, repeat=rep, log=os.path.relpath(logfile, HERE),
               other_cores_before=round(load_before, 3), waited_s=round(waited, 1),
               other_cores=round(m['other_cores'], 3), proc_wall_s=round(m['proc_wall_s'], 3),
               own_cpu_s=round(m['own_cpu_s'], 3), peak_rss_mb=m['peak_rss_mb'], rc=m['rc'])
    res = parser(m['text']) if not m['timed_out'] else None
    if m['timed_out']:
        rec.update(ok=False, error='timeout after %g s' % a.timeout)
    elif not res or res.get('wall_s') is None:
        tail = [l for l in m['text'].strip().splitlines() if l.strip()][-3:]
        rec.update(ok=False, error='no result (rc %s): %s' % (m['rc'], ' | '.join(tail)[-400:]))
    else:
        res.pop('code', None)
        rec.update(res)
        rec['ok'] = True
        rec['steps'] = res.get('steps', a.steps)
        rec['dt'] = res.get('dt', inp['dt'])
        rec['particle_steps_per_s'] = n * rec['steps'] / rec['wall_s']
        rec['clean'] = m['other_cores'] < a.clean_threshold
    if rec['ok']:
        log('  %-24s wall %8.3f s  %.3e s/step  %.3e p-steps/s  Z %.3f  p_end %6.1f kPa  rebuilds %s  '
            'RSS %4.0f MB  other %.2f cores%s' % (
                tag, rec['wall_s'], rec['wall_s'] / rec['steps'], rec['particle_steps_per_s'],
                rec.get('contacts_per_particle') or float('nan'), (rec.get('p_end_pa') or float('nan')) / 1e3,
                rec.get('neighbour_rebuilds'), rec['peak_rss_mb'] or float('nan'), rec['other_cores'],
                '' if rec['clean'] else '  CONTAMINATED'))
    else:
        log('  %-24s FAILED: %s (log %s)' % (tag, rec['error'], rec['log']))
    return rec


# ---------------------------------------------------------------------------
def build_parser():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--codes', default='liqdem,liqdem-walls,yade,liggghts',
                    help='comma-separated codes to run, from liqdem, liqdem-walls (ours, walled workload), yade, liggghts (default: %(default)s)')
    ap.add_argument('--sizes', default=None,
                    help='comma-separated particle numbers: 2000, 13528 (shipped packings) and 54112 (the 13528 '
                         'cell tiled 2x2x1, exact for a periodic packing; 50000 is accepted as an alias; ours only '
                         'unless --peers-large) (default: 2000,13528,54112)')
    ap.add_argument('--threads', default=None,
                    help='comma-separated thread counts: YADE -jT, LIGGGHTS mpirun -np T (serial binary for T=1), '
                         'ours NUMBA_NUM_THREADS=T (default: 1,2)')
    ap.add_argument('--steps', type=int, default=None, help='timed steps per run (default: 2000)')
    ap.add_argument('--warmup', type=int, default=100,
                    help='untimed steps before the timed ones; include YADE interaction creation and our JIT '
                         'compile/cache load (default: %(default)s)')
    ap.add_argument('--repeats', type=int, default=None,
                    help='runs per code x N x threads; the reported wall time is the median over clean ones '
                         '(default: 3, with --quick 1)')
    ap.add_argument('--retries', type=int, default=None,
                    help='extra runs, at the end, per configuration whose run was contaminated or failed '
                         '(default: 1, with --quick 0)')
    ap.add_argument('--quick', action='store_true',
                    help='smoke test: N=2000, 1 thread, 500 steps, 1 repeat, no retries (explicit --sizes/--threads/'
                         '--steps/--repeats still win); summary goes to bench/results_quick.{md,json}')
    ap.add_argument('--no-install', action='store_true', help='do not apt-get install missing peers (they are skipped)')
    ap.add_argument('--packings', default=os.path.join(HERE, 'packings'),
                    help='folder with pack_N.txt or pack_N.txt.gz (default: bench/packings, the shipped copies of '
                         '../shared/bench/packings)')
    ap.add_argument('--dt', type=float, default=None,
                    help='time step [s] for all codes (default: 10%% of the Rayleigh time of the smallest particle)')
    ap.add_argument('--python', default=sys.executable,
                    help='interpreter that runs ours (bench/run_liqdem.py) (default: this one, %(default)s)')
    ap.add_argument('--quiet-wait', type=float, default=10.0,
                    help='before each run, wait at most this many seconds for other processes to calm down '
                         '(default: %(default)s)')
    ap.add_argument('--quiet-threshold', type=float, default=0.15,
                    help='"quiet" = other processes use fewer cores than this (default: %(default)s)')
    ap.add_argument('--clean-threshold', type=float, default=0.25,
                    help='a run is clean when other processes used fewer cores than this on average during it '
                         '(default: %(default)s)')
    ap.add_argument('--timeout', type=float, default=1800.0, help='seconds before one run is killed (default: %(default)s)')
    ap.add_argument('--peers-large', action='store_true', help='also run YADE/LIGGGHTS for the tiled N=54112')
    ap.add_argument('--output', default=None,
                    help='path prefix of the summary files PREFIX.md and PREFIX.json '
                         '(default: bench/results, with --quick bench/results_quick)')
    ap.add_argument('--logdir', default=None,
                    help='folder for raw logs and inputs (default: bench/results/<UTC timestamp>)')
    return ap


def main(argv=None):
    a = build_parser().parse_args(argv)
    if a.quick:
        a.sizes = a.sizes or '2000'
        a.threads = a.threads or '1'
        a.steps = a.steps or 500
        a.repeats = a.repeats or 1
        a.retries = 0 if a.retries is None else a.retries
    a.sizes = a.sizes or '2000,13528,54112'
    a.threads = a.threads or '1,2'
    a.steps = a.steps or 2000
    a.repeats = a.repeats or 3
    a.retries = 1 if a.retries is None else a.retries
    output = a.output or os.path.join(HERE, 'results_quick' if a.quick else 'results')
    codes = [c.strip() for c in a.codes.split(',') if c.strip()]
    bad = [c for c in codes if c not in CODES]
    if bad:
        sys.exit('unknown code(s): %s (choose from %s)' % (', '.join(bad), ', '.join(CODES)))
    sizes = [peers.SIZE_ALIASES.get(n, n) for n in int_list(a.sizes)]
    threads = int_list(a.threads)

    stamp = time.strftime('%Y%m%d-%H%M%S', time.gmtime())
    run_dir = a.logdir or os.path.join(HERE, 'results', stamp)
    dirs = dict(run=run_dir, logs=os.path.join(run_dir, 'logs'), inputs=os.path.join(run_dir, 'inputs'))
    for d in dirs.values():
        os.makedirs(d, exist_ok=True)
    log = Log(os.path.join(run_dir, 'summary.log'))
    machine = machine_info()
    log('# liqdem benchmark %s | %s | %s cores | codes %s | N %s | threads %s | steps %d warm-up %d repeats %d' % (
        machine['date_utc'], machine.get('cpu_model'), machine['nproc'], ','.join(codes),
        ','.join(map(str, sizes)), ','.join(map(str, threads)), a.steps, a.warmup, a.repeats))
    log('# raw logs in', os.path.relpath(run_dir, ROOT))
    notes = []

    unusable = ensure_peers(codes, threads, a.no_install, log)
    if any(c in OURS for c in codes):
        why = check_ours(a.python, log)
        if why:
            for c in OURS:
                unusable[c] = 'engine not importable: ' + why
    machine['packages'] = {p: dpkg_version(p) for p in ('yade', 'liggghts', 'openmpi-bin')}
    for code, why in unusable.items():
        log('# %s skipped: %s' % (code, why))
        notes.append('%s skipped: %s' % (code, why))
    live = [c for c in codes if c not in unusable]

    # inputs: identical configuration for every code
    inputs = {}
    for n in sizes:
        try:
            pk = peers.packing_for_size(n, a.packings)
        except (OSError, ValueError) as e:
            log('# N=%d: no packing (%s): skipped' % (n, e))
            notes.append('N=%d skipped: no packing (%s)' % (n, e))
            continue
        if pk.n != n:
            log('# N=%d: packing has %d spheres: skipped' % (n, pk.n))
            continue
        dt = a.dt if a.dt is not None else peers.common_dt(pk)
        inp = dict(dt=dt, r_min=pk.r_min, porosity=pk.porosity, cell=pk.cell)
        inp['pack'] = os.path.join(dirs['inputs'], 'pack_%d.txt' % n)
        peers.write_packing(pk, inp['pack'])
        walled = os.path.join(a.packings, 'walls_%d.txt.gz' % n)
        if os.path.exists(walled):
            inp['walls_pack'] = walled
        if 'yade' in live:
            inp['yade'] = os.path.join(dirs['inputs'], 'yade_%d.txt' % n)
            peers.write_yade_input(pk, inp['yade'], dt, a.steps, a.warmup)
        if 'liggghts' in live:
            inp['data'] = os.path.join(dirs['inputs'], 'liggghts_%d.data' % n)
            peers.write_liggghts_data(pk, inp['data'])
            inp['deck'] = os.path.join(dirs['inputs'], 'in_%d.liggghts' % n)
            write_atomic(inp['deck'], peers.liggghts_deck(inp['data'], dt, a.steps, a.warmup, skin=pk.r_min,
                                                          solid_volume=pk.solid_volume))
        inputs[n] = inp
        log('# N=%d: cell %s mm, porosity %.4f, r_min %.4e m, dt %.4e s (%.2f of the Rayleigh time)%s' % (
            n, ' x '.join('%.4f' % (c * 1e3) for c in pk.cell), pk.porosity, pk.r_min, dt,
            dt / peers.rayleigh_time(pk.r_min), ' [tiled %s]' % ' '.join(pk.header['tiled_from'])
            if 'tiled_from' in pk.header else ''))

    confs = []
    for code in live:
        for n in sizes:
            if n not in inputs:
                continue
            if code == 'liqdem-walls' and 'walls_pack' not in inputs[n]:
                log('# liqdem-walls N=%d skipped: no walled packing walls_%d.txt.gz in %s' % (n, n, a.packings))
                continue
            if code not in OURS and n in peers.TILED and not a.peers_large:
                log('# %s N=%d skipped (tiled size: ours only unless --peers-large)' % (code, n))
                continue
            for t in threads:
                if code == 'liggghts' and t > 1 and not have('mpirun'):
                    log('# liggghts %d ranks skipped: no mpirun' % t)
                    notes.append('liggghts with %d ranks skipped: no mpirun' % t)
                    continue
                confs.append((code, n, t))

    runs = []
    todo = [(rep, c) for rep in range(a.repeats) for c in confs]      # repeats outermost: drifts spread out
    retries = {c: a.retries for c in confs}
    while todo:
        rep, (code, n, t) = todo.pop(0)
        rec = one_run(code, n, t, rep, inputs[n], a, a.python, dirs, log)
        runs.append(rec)
        if (not rec['ok'] or not rec['clean']) and retries[(code, n, t)] > 0:
            retries[(code, n, t)] -= 1
            todo.append((rep + a.repeats, (code, n, t)))
        # checkpoint of every run so far
        write_atomic(os.path.join(run_dir, 'runs.json'), json.dumps(runs, indent=1, default=str))

    records, ratios = summarise(runs, confs, a.steps)
    settings = dict(steps=a.steps, warmup=a.warmup, repeats=a.repeats, retries=a.retries, codes=codes, sizes=sizes,
                    threads=threads, strain_rate=peers.AXIAL_STRAIN_RATE, clean_threshold=a.clean_threshold,
                    dt_rule='%.2f x Rayleigh time of the smallest particle' % peers.RAYLEIGH_FRACTION
                    if a.dt is None else 'fixed by --dt', quick=a.quick,
                    dt={str(n): inp['dt'] for n, inp in inputs.items()}, packings=portable_path(os.path.abspath(a.packings)),
                    local_damping=peers.LOCAL_DAMPING, liggghts_restitution=peers.RESTITUTION,
                    ours_rolling=dict(stiffness_coefficient=2.0, coefficient=12.0, lever_arm='contact_radius'))
    for r in runs:
        if r['code'] in OURS and r.get('ok'):
            machine.setdefault('numba', r.get('numba'))
            machine.setdefault('numba_threading_layer', r.get('threading_layer'))
    for rec in records:
        rec['runs'] = [{k: v for k, v in r.items() if k not in ('code', 'n_particles', 'threads')}
                       for r in runs if (r['code'], r['n_particles'], r['threads']) ==
                       (rec['code'], rec['n_particles'], rec['threads'])]
    md = markdown(records, ratios, machine, settings, notes)
    doc = dict(machine=machine, settings=settings, records=records, ratios=ratios, notes=notes,
               raw_logs=os.path.relpath(run_dir, ROOT))
    write_atomic(output + '.json', json.dumps(doc, indent=1, default=str) + '\n')
    write_atomic(output + '.md', md)
    write_atomic(os.path.join(run_dir, 'results.md'), md)
    log('')
    log(md)
    log('# wrote %s.md, %s.json' % (os.path.relpath(output, ROOT), os.path.relpath(output, ROOT)))
    return 0 if any(r.get('wall_s') for r in records) else 1


if __name__ == '__main__':
    sys.exit(main())
