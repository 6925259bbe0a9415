"""The benchmark's summary: per code x N x threads the median over clean runs, the ratios ours / peer,
and the markdown table of ``bench/results.md``."""
from __future__ import annotations

import statistics

import peers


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
