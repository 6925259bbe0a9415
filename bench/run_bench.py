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
import datetime as _dt
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'src'))
import peers  # noqa: E402
from liqdem.ncio import portable_path  # noqa: E402

CODES = ('liqdem', 'liqdem-walls', 'yade', 'liggghts')
OURS = ('liqdem', 'liqdem-walls')
APT_PACKAGES = ('yade', 'liggghts', 'openmpi-bin', 'time')
HZ = os.sysconf('SC_CLK_TCK')


# ---------------------------------------------------------------------------
# small utilities
# ---------------------------------------------------------------------------
def write_atomic(path: str, text: str) -> None:
    tmp = '%s.tmp.%d' % (path, os.getpid())
    with open(tmp, 'w') as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class Log:
    def __init__(self, path=None):
        self.f = open(path, 'a') if path else None

    def __call__(self, *args):
        s = ' '.join(str(a) for a in args)
        print(s, flush=True)
        if self.f:
            self.f.write(s + '\n')
            self.f.flush()


def int_list(s: str):
    return [int(x) for x in s.replace(' ', '').split(',') if x]


def dpkg_version(pkg: str):
    try:
        out = subprocess.run(['dpkg-query', '-W', '-f=${Status}|${Version}', pkg], capture_output=True, text=True)
    except OSError:
        return None
    if out.returncode != 0 or 'install ok installed' not in out.stdout:
        return None
    return out.stdout.split('|', 1)[1]


def machine_info():
    info = dict(nproc=os.cpu_count(), date_utc=_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ'),
                platform=platform.platform(), python=platform.python_version())
    try:
        info['affinity_cpus'] = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        pass
    try:
        with open('/proc/cpuinfo') as f:
            txt = f.read()
        m = re.search(r'^model name\s*:\s*(.*)$', txt, re.M)
        info['cpu_model'] = m.group(1).strip() if m else platform.processor()
        m = re.search(r'^cpu MHz\s*:\s*(.*)$', txt, re.M)
        if m:
            info['cpu_mhz'] = float(m.group(1))
    except OSError:
        info['cpu_model'] = platform.processor()
    try:
        with open('/proc/meminfo') as f:
            m = re.search(r'MemTotal:\s*(\d+)', f.read())
        info['mem_total_gb'] = round(int(m.group(1)) / 1024 ** 2, 1)
    except (OSError, AttributeError):
        pass
    info['packages'] = {p: dpkg_version(p) for p in ('yade', 'liggghts', 'openmpi-bin')}
    return info


# ---------------------------------------------------------------------------
# peers: installation
# ---------------------------------------------------------------------------
def have(tool: str) -> bool:
    return shutil.which(tool) is not None or (tool.startswith('/') and os.access(tool, os.X_OK))


def ensure_peers(codes, threads, no_install: bool, log) -> dict:
    """Install missing peer packages with apt-get (update once).  Returns {code: reason} for
    peers that remain unusable; never raises."""
    wanted = {}
    if 'yade' in codes:
        wanted['yade'] = 'yade'
    if 'liggghts' in codes:
        wanted['liggghts'] = 'liggghts'
        if any(t > 1 for t in threads):
            wanted['openmpi-bin'] = 'mpirun'
    wanted['time'] = '/usr/bin/time'
    missing = [pkg for pkg, tool in wanted.items() if not have(tool)]
    if missing and no_install:
        log('# --no-install: not installing', ' '.join(missing))
    elif missing:
        log('# installing with apt-get:', ' '.join(missing))
        env = dict(os.environ, DEBIAN_FRONTEND='noninteractive')
        try:
            r = subprocess.run(['apt-get', 'update', '-q'], capture_output=True, text=True, env=env, timeout=900)
            if r.returncode != 0:
                log('# apt-get update failed (rc %d): %s' % (r.returncode, r.stderr.strip()[-300:]))
            for pkg in missing:      # one at a time: one failure must not block the others
                r = subprocess.run(['apt-get', 'install', '-y', '-q', pkg], capture_output=True, text=True,
                                   env=env, timeout=1800)
                if r.returncode != 0:
                    log('# WARNING: apt-get install %s failed (rc %d): %s' % (pkg, r.returncode,
                                                                             r.stderr.strip()[-300:]))
        except (OSError, subprocess.TimeoutExpired) as e:
            log('# WARNING: apt-get not usable: %s' % e)
    unusable = {}
    if 'yade' in codes and not have('yade'):
        unusable['yade'] = 'yade not installed'
    if 'liggghts' in codes and not have('liggghts'):
        unusable['liggghts'] = 'liggghts not installed'
    if not have('/usr/bin/time'):
        log('# WARNING: /usr/bin/time missing: peak RSS is taken from wait4() instead')
    return unusable


def check_ours(python: str, log):
    """Is the engine importable by the interpreter that will run it?  Returns None or a reason."""
    code = ('import sys; sys.path.insert(0, %r); '
            'import numba; from liqdem.simulation import Simulation; '
            'from liqdem.control import CellControl, AxisControl' % os.path.join(ROOT, 'src'))
    try:
        r = subprocess.run([python, '-c', code], capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as e:
        return str(e)
    if r.returncode != 0:
        lines = [l for l in r.stderr.strip().splitlines() if l.strip()]
        return lines[-1] if lines else 'import failed (rc %d)' % r.returncode
    return None


# ---------------------------------------------------------------------------
# contention monitor
# ---------------------------------------------------------------------------
def busy_seconds() -> float:
    """CPU-seconds spent non-idle by the whole machine since boot (user..steal, /proc/stat)."""
    with open('/proc/stat') as f:
        v = [int(x) for x in f.readline().split()[1:9]]
    v += [0] * (8 - len(v))
    return (sum(v) - v[3] - v[4]) / HZ       # minus idle and iowait


def other_load(sample_s: float) -> float:
    """Cores used by other processes over sample_s seconds (we run nothing meanwhile)."""
    b0 = busy_seconds()
    time.sleep(sample_s)
    return (busy_seconds() - b0) / sample_s


def wait_for_quiet(max_wait: float, threshold: float):
    """Wait up to max_wait seconds for other processes to use < threshold cores.  Returns
    (load seen last, seconds waited)."""
    t0 = time.time()
    load = other_load(1.0)
    while load > threshold and time.time() - t0 < max_wait:
        load = other_load(2.0)
    return load, time.time() - t0


def parse_time_v(text: str) -> dict:
    def grab(pat, conv=float):
        m = re.search(pat, text)
        return conv(m.group(1)) if m else None
    rss_kb = grab(r'Maximum resident set size \(kbytes\):\s*(\d+)', int)
    return dict(user_s=grab(r'User time \(seconds\):\s*([\d.]+)'), sys_s=grab(r'System time \(seconds\):\s*([\d.]+)'),
                peak_rss_mb=rss_kb / 1024.0 if rss_kb is not None else None)


def run_monitored(cmd, logfile, cwd, env, timeout):
    """Run cmd (stdout+stderr to logfile) under /usr/bin/time -v; measure foreign CPU use.

    Returns dict(rc, text, proc_wall_s, own_cpu_s, other_cores, peak_rss_mb, timed_out)."""
    tv_file = logfile + '.timev'
    full = (['/usr/bin/time', '-v', '-o', tv_file] + cmd) if have('/usr/bin/time') else list(cmd)
    b0 = busy_seconds()
    t0 = time.time()
    timed_out = False
    with open(logfile, 'w') as lf:
        p = subprocess.Popen(full, cwd=cwd, env=env, stdout=lf, stderr=subprocess.STDOUT, start_new_session=True)
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                break
            if time.time() - t0 > timeout:
                timed_out = True
                try:
                    os.killpg(p.pid, 9)      # the group we created for this run only
                except ProcessLookupError:
                    pass
                pid, status, ru = os.wait4(p.pid, 0)
                break
            time.sleep(0.02)
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.time() - t0
    busy = busy_seconds() - b0
    own = ru.ru_utime + ru.ru_stime                  # the process tree we started (children waited for)
    rss = ru.ru_maxrss / 1024.0
    if os.path.exists(tv_file):
        with open(tv_file, errors='replace') as f:
            tv = parse_time_v(f.read())
        if tv['peak_rss_mb'] is not None:
            rss = tv['peak_rss_mb']
    with open(logfile, errors='replace') as f:
        text = f.read()
    other = max(0.0, (busy - own) / wall) if wall > 0 else float('nan')
    return dict(rc=p.returncode, text=text, proc_wall_s=wall, own_cpu_s=own, other_cores=other,
                peak_rss_mb=rss, timed_out=timed_out)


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
# summary
# ---------------------------------------------------------------------------
def summarise(runs, confs, steps):
    records = []
    for code, n, t in confs:
        rs = [r for r in runs if (r['code'], r['n_particles'], r['threads']) == (code, n, t)]
        ok = [r for r in rs if r.get('ok')]
        clean = [r for r in ok if r['clean']]
        use = clean or ok
        rec = dict(code=code, n_particles=n, threads=t, steps=steps, clean_runs=len(clean), all_runs=len(ok),
                   failed_runs=len(rs) - len(ok), statistics_over='clean runs' if clean else
                   ('all runs (none clean)' if ok else 'none'))
        if use:
            walls = [r['wall_s'] for r in use]
            med = statistics.median(walls)
            rec.update(dt=use[0]['dt'], wall_s=med, wall_s_min=min(walls), s_per_step=med / steps,
                       particle_steps_per_s=n * steps / med, particle_steps_per_s_best=n * steps / min(walls),
                       peak_rss_mb=max(r['peak_rss_mb'] or 0 for r in ok) or None)
            for key in ('contacts_per_particle', 'p_end_pa', 'neighbour_rebuilds', 'porosity_end'):
                vals = [r[key] for r in ok if r.get(key) is not None]
                if vals:
                    rec[key] = statistics.median(vals)
        else:
            rec.update(dt=None, wall_s=None, particle_steps_per_s=None, peak_rss_mb=None)
            errs = [r.get('error') for r in rs if r.get('error')]
            if errs:
                rec['error'] = errs[-1]
        records.append(rec)
    ratios = []
    by = {(r['code'], r['n_particles'], r['threads']): r for r in records}
    for (code, n, t), r in by.items():
        if code != 'liqdem' or not r.get('particle_steps_per_s'):
            continue
        row = dict(n_particles=n, threads=t)
        for peer in ('liggghts', 'yade'):
            p = by.get((peer, n, t))
            if p and p.get('particle_steps_per_s'):
                row['liqdem_over_%s' % peer] = r['particle_steps_per_s'] / p['particle_steps_per_s']
                # same dt by construction; kept explicit for time-to-solution comparisons
                row['liqdem_over_%s_time_to_solution' % peer] = (r['particle_steps_per_s'] * r['dt']) / (
                    p['particle_steps_per_s'] * p['dt'])
        w = by.get(('liqdem-walls', n, t))
        if w and w.get('particle_steps_per_s'):
            row['walls_cost'] = r['particle_steps_per_s'] / w['particle_steps_per_s'] - 1.0
        if len(row) > 2:
            ratios.append(row)
    return records, ratios


def fmt(v, spec):
    return '-' if v is None else spec % v


def markdown(records, ratios, machine, settings, notes):
    L = ['# liqdem benchmark results', '',
         '%s, %s (%s cores, %s GiB), %s' % (machine['date_utc'], machine.get('cpu_model', '?'), machine['nproc'],
                                            machine.get('mem_total_gb', '?'), machine['platform']),
         '', 'Workload: dense periodic Hertz-Mindlin packing at ~100 kPa, G = 1 GPa, nu = 0.2, mu = 0.32, '
         'rho = 2650 kg/m3, axial compression along z at %g/s (x, y fixed), %d untimed warm-up steps then %d timed '
         'steps, %d repeat(s); only the stepping is timed. Ours: rolling resistance on, local damping %.1f. '
         'YADE: local damping %.1f. LIGGGHTS: viscous damping (restitution %.1f).' % (
             settings['strain_rate'], settings['warmup'], settings['steps'], settings['repeats'],
             peers.LOCAL_DAMPING, peers.LOCAL_DAMPING, peers.RESTITUTION), '',
         '| code | N | threads | dt [s] | wall [s] (median) | s/step | particle-steps/s (median) | '
         'particle-steps/s (best) | Z | p_end [kPa] | rebuilds | peak RSS [MB] | clean/all runs |',
         '|---|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in records:
        mark = '' if r['clean_runs'] or not r['all_runs'] else ' *'
        L.append('| %s | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %d/%d%s |' % (
            r['code'], r['n_particles'], r['threads'], fmt(r.get('dt'), '%.3e'), fmt(r.get('wall_s'), '%.3f'),
            fmt(r.get('s_per_step'), '%.3e'), fmt(r.get('particle_steps_per_s'), '%.3e'),
            fmt(r.get('particle_steps_per_s_best'), '%.3e'), fmt(r.get('contacts_per_particle'), '%.3f'),
            fmt(r['p_end_pa'] / 1e3 if r.get('p_end_pa') is not None else None, '%.1f'),
            fmt(r.get('neighbour_rebuilds'), '%g'), fmt(r.get('peak_rss_mb'), '%.0f'),
            r['clean_runs'], r['all_runs'], mark))
    if ratios:
        L += ['', 'Ratios of particle-steps/s, ours / peer (> 1: ours faster; same dt, so also time to solution):', '',
              '| N | threads | liqdem / LIGGGHTS | liqdem / YADE | walls cost (ours) |', '|---|---|---|---|---|']
        for q in ratios:
            L.append('| %d | %d | %s | %s | %s |' % (
                q['n_particles'], q['threads'], fmt(q.get('liqdem_over_liggghts'), '%.2f'),
                fmt(q.get('liqdem_over_yade'), '%.2f'),
                fmt(100 * q['walls_cost'] if q.get('walls_cost') is not None else None, '%+.0f %%')))
        L += ['', 'walls cost = time per particle-step of the walled workload (liqdem-walls: the same spheres '
              'between six rigid walls, the box one largest radius wider on each side) over the periodic one, '
              'minus 1.']
    L += ['', 'clean = other processes used < %.2f cores on average during the run (from /proc/stat minus the run\'s '
          'own CPU time); statistics over clean runs, "*" = none clean, statistics over all runs. Z = contacts per '
          'particle 2Nc/N (rattlers included) at the end; rebuilds = neighbour-list rebuilds (YADE: collider runs) '
          'during the timed steps; peak RSS from /usr/bin/time -v (mpirun: one rank).' % settings['clean_threshold']]
    if notes:
        L += [''] + ['* ' + s for s in notes]
    return '\n'.join(L) + '\n'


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
