"""The benchmark's host: its description, the peers' installation, and runs monitored for contention.

Used by ``run_bench.py``: a run is a separate process under ``/usr/bin/time -v`` (peak RSS), and the CPU
that *other* processes used meanwhile is measured from ``/proc/stat`` (the machine's non-idle CPU-seconds
minus the run's own), so that a run on a busy machine is marked contaminated instead of reported.
"""
from __future__ import annotations

import datetime as _dt
import os
import platform
import re
import shutil
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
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
