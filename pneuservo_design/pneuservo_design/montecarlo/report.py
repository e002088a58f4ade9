"""``DIR/report.md`` of a Monte Carlo run and its PNGs: histograms with the spec lines, rise time
against load mass and P_i, and the worst responses (replayed offline) over the T_L/T_U envelope."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.montecarlo.chunk import substeps_for
from pneuservo_sim.montecarlo.cluster import McResult
from pneuservo_sim.montecarlo.job import METRICS, Job

from pneuservo_sim import numfmt

from .summary import McSummary, SpecRow

__all__ = ['write_report', 'yield_table', 'fmt_value', 'HIST_METRICS']

HIST_METRICS = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'envelope_violation_m', 'load_peak_m',
                'load_recovery_s', 'iae_m_s', 'saturation_fraction')
WORST_ROWS = 3          # replayed responses per row in worst.png


#: Below this a length (a metric in m, or m s) is under what the simulation resolves: the
#: potentiometer's quantisation and noise are 1e-6 m and more, RK4's error per period ~1e-12 m.
LENGTH_FLOOR_M = 1e-9


def fmt_value(v: Any, metric: str = '', step_m: float = 0.01) -> str:
    """A Monte Carlo figure, 4 significant digits (:func:`pneuservo_sim.numfmt.sig`); a length
    ``metric`` (``*_m``, ``*_m_s``) below :data:`LENGTH_FLOOR_M` prints as that bound, and so does
    an overshoot below it as a share of the step ``step_m`` (10 mm: 1e-5 %). NaN (JSON null) and
    infinities (JSON ``"inf"``) print numfmt's spellings."""
    if isinstance(v, str):
        v = float(v) if v in ('inf', '-inf') else v
        if isinstance(v, str):
            return v
    floor = LENGTH_FLOOR_M if metric.endswith(('_m', '_m_s')) else None
    if metric == 'overshoot_pct':
        floor = 100.0 * LENGTH_FLOOR_M / abs(step_m)
    return numfmt.sig(v, 4, floor=floor)


def yield_table(summary: McSummary) -> list[str]:
    """Markdown: one line per spec row (limit, yield, failed, the worst sample's value)."""
    out = ['| row | limit | yield | failed | worst sample (value) |', '|---|---|---|---|---|']
    for r in summary['rows']:
        w = summary['worst'][r['row']][0] if summary['worst'].get(r['row']) else None
        op = '≥' if r['at_least'] else '≤'
        cell = f'#{w["index"]} ({fmt_value(w[r["metric"]], r["metric"])})' if w else ''
        out.append(f'| {r["row"]} | {op} {fmt_value(r["limit"])} | {100 * r["yield"]:.2f} % | {r["failed"]} | {cell} |')
    return out


def _hist(res: McResult, rows: list[SpecRow], path: Path) -> None:
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 4, figsize=(14, 6))
    for ax, m in zip(axes.flat, HIST_METRICS):
        v = res.metric(m)
        fin = v[np.isfinite(v)]
        if fin.size:
            ax.hist(fin, bins=60, color='tab:blue', alpha=0.8)
        for r in rows:
            if r.metric == m:
                ax.axvline(r.limit, color='tab:red' if r.source.startswith('Table 3') else 'tab:orange', lw=1.2,
                           label=f'{r.source} {r.limit:.3g}')
        bad = int((~np.isfinite(v)).sum())
        ax.set_title(m + (f' ({bad} not finite)' if bad else ''), fontsize=9)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _scatter(res: McResult, path: Path) -> None:
    import matplotlib.pyplot as plt
    rise = res.metric('rise_time_s')
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, name, log in zip(axes, ('load_mass', 'chamber_pressure'), (True, False)):
        if name not in res.names:
            ax.set_visible(False)
            continue
        x = res.values[:, res.names.index(name)]
        for model, color in (('linear', 'tab:blue'), ('orifice', 'tab:orange')):
            sel = np.array([m == model for m in res.models])
            if sel.any():
                ax.scatter(x[sel], rise[sel], s=3, alpha=0.4, color=color, label=f'{model} valve')
        ax.set_xscale('log' if log else 'linear')
        ax.set_xlabel('load mass M (kg)' if name == 'load_mass' else 'chamber pressure P_i (Pa)')
        ax.legend(fontsize=8)
    axes[0].set_ylabel('rise time 0-90 % (s)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _worst(res: McResult, job: Job, summary: McSummary, path: Path) -> list[int]:
    """Replay the worst samples of the step rows offline and plot them over the envelope."""
    import matplotlib.pyplot as plt

    from .replay import offline_run
    picked: list[int] = []
    for r in summary['rows']:
        if r['metric'] in ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'envelope_violation_m'):
            for w in summary['worst'][r['row']][:WORST_ROWS]:
                if w['index'] not in picked and len(picked) < 8:
                    picked.append(w['index'])
    sc = job.scenario
    fig, ax = plt.subplots(figsize=(9, 5))
    lo, hi = job.envelope
    t_env = np.arange(len(lo)) * sc.dt
    if len(lo):
        ax.fill_between(t_env, lo / sc.step_m, hi / sc.step_m, color='tab:green', alpha=0.2, label='T_L/T_U')
    sampler = job.sampler()
    for i in picked:
        p = sampler.params(i, 1)[0]
        out = offline_run(job, p, substeps_for(p, sc.dt, sc.substeps))
        k = sc.n_load
        ax.plot(out.t[:k], out.position[:k] / sc.step_m, lw=0.9,
                label=f'#{i} {p.valve_model}, M={p.load_mass:.2g} kg')
    ax.set_xlabel('t (s)')
    ax.set_ylabel('y / step')
    ax.set_title('worst samples of the step rows (replayed offline)')
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return picked


def write_report(out: Path, res: McResult, job: Job, rows: list[SpecRow], summary: McSummary) -> list[str]:
    """Write ``out/report.md`` and its PNGs; returns the PNG names."""
    import matplotlib
    matplotlib.use('Agg')
    _hist(res, rows, out / 'histograms.png')
    _scatter(res, out / 'scatter_rise.png')
    picked = _worst(res, job, summary, out / 'worst.png')
    pngs = ['histograms.png', 'scatter_rise.png', 'worst.png']
    run = summary['run']
    lines = [f'# Monte Carlo: {Path(job.spec.path).stem} ({job.case}), {run["samples"]} samples',
             '',
             f'Controller `{job.spec.path}`, parameter set `{summary["job"]["parameter_set"]}`, sampler '
             f'`{job.config.sampler}` seed {job.seed}, box `{job.config.box}`, valve models '
             f'{list(job.config.valve_models)}, friction model `{job.config.friction_model}`; scenario: '
             f'{1e3 * job.scenario.step_m:g} mm step at 0 s, {job.scenario.force_n:g} N load at '
             f'{job.scenario.load_time_s:g} s, {job.scenario.duration_s:g} s at {job.scenario.rate_hz:g} Hz.',
             '',
             f'{run["chunks"]} chunks on {run["workers"]} workers: {run["wall_s"]:.1f} s, '
             f'{run["samples_per_s"]:.1f} samples/s, {run["plant_s_per_s"]:.0f} closed-loop plant-s/s.',
             '', f'The goal rows (the table, the load goal, at rest) met by {100 * summary["yield_goal"]:.2f} % of the '
             f'samples, all rows by {100 * summary["yield_all_rows"]:.2f} %.', '']
    lines += yield_table(summary)
    lines += ['', '| metric | q01 | q05 | median | q95 | q99 | max | NaN | inf |', '|' + '---|' * 9]
    for m in METRICS:
        q = summary['quantiles'][m]
        cells = [fmt_value(q.get(k), m) for k in ('q01', 'q05', 'q50', 'q95', 'q99', 'max')]
        lines.append(f'| {m} | ' + ' | '.join(cells)
                     + f' | {q["nan"]} | {q["inf"]} |')
    lines += ['', '![histograms](histograms.png)', '', '![rise time against M and P_i](scatter_rise.png)', '',
              f'![worst responses](worst.png) (samples {picked}; `pneuservo-mc replay DIR --sample I` for one)', '']
    (out / 'report.md').write_text('\n'.join(lines))
    return pngs
