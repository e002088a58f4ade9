"""``pneuservo-mc``: Monte Carlo qualification of a controller on the nonlinear plant, on this
machine or on a Dask cluster.

``pneuservo-mc run --controller C --samples N --seed S [--project DIR] [--set default|extended] [--config FILE]
[--box NAME] [--scenario FILE] [--scheduler tcp://HOST:8786] [--workers K] [--chunk M] [--min-yield Y] --out DIR``
    Sample the case's uncertainty box and the nonlinearity ranges of ``config/montecarlo.yaml``
    (its ``ranges``, or those of its box NAME, e.g. ``standard_seals``) with its friction model,
    run every sample's closed loop (:mod:`pneuservo_sim.montecarlo`) as chunks, on K threads of
    this process (default) or on the Dask cluster of the scheduler given, and write ``DIR/samples.csv``,
    ``DIR/summary.json`` (yield per spec row, quantiles, the 10 worst samples per row, the job)
    and ``DIR/report.md`` with PNGs.
``pneuservo-mc replay DIR --sample I [--out DIR2]``
    Sample I alone again with its time series (:mod:`pneuservo_design.montecarlo.replay`); over ROS 2 it is
    ``sil --mc-run DIR --sample I`` (pneuservo_ros).
``pneuservo-mc compare DIR_A DIR_B [--by PARAM] [--bins N] [--row ROW ...]``
    Two controllers on the same cylinders (:mod:`pneuservo_design.montecarlo.compare`): per spec
    row both yields and the cylinders only one meets, optionally per quantile bin of a parameter.
``pneuservo-mc table DIR [DIR ...]``
    The README's table of runs: per spec row the linear grid's worst case next to the Monte
    Carlo yield and worst sample.

Exit 0 on success, 1 if a run fails, a replay check fails or the yield is below ``--min-yield``, 2 on bad
input (named in the message). ``run`` may be left out (``pneuservo-mc --controller ...``).
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

from pneuservo_sim import cli_support

__all__ = ['main', 'run_mc', 'runs_table']


def _close(client: Any, cluster: Any) -> None:
    client.close()
    if cluster is not None:
        cluster.close()


def run_mc(controller: str, samples: int, seed: int, out: Path, *, parameter_set: str = 'default',
           config: str | None = None, scenario: str | None = None, scheduler: str | None = None,
           workers: int | None = None, chunk: int | None = None, progress: bool = True,
           report: bool = True, force: bool = False, box: str | None = None,
           project: str | None = None) -> dict[str, Any]:
    """One run (module notes); returns the summary written to ``out/summary.json``. Without a
    ``scheduler``, on ``workers`` threads here (:func:`~pneuservo_sim.montecarlo.cluster.local_workers`,
    chunks of :func:`~pneuservo_sim.montecarlo.cluster.local_chunk`); with one, chunks of
    :func:`~pneuservo_sim.montecarlo.cluster.default_chunk` for the cluster's workers.
    A folder that holds files already is refused unless ``force``. With ``project`` (a cylinder
    project's folder) the case and the cylinder are the project's, and the run records it."""
    cli_support.refuse_existing(out, force, 'a folder that is not empty (an earlier run?)')
    from pneuservo_sim.montecarlo.cluster import (
        connect_in_background,
        default_chunk,
        local_chunk,
        local_workers,
        run_here,
        run_on_cluster,
        worker_count,
    )
    # a cluster's workers are reached while the job is built; a local run goes to this process's threads
    pending = None if scheduler is None else connect_in_background(scheduler)
    try:
        from ..montecarlo.job import build_job, case_rows
        own = None
        if project is not None:
            from ..project import load_project
            own = load_project(project).design
        job, design = build_job(controller, parameter_set=parameter_set, seed=seed, config=config, scenario=scenario,
                                box=box, design=own)
        rows = case_rows(design, job)
        unit = job.sampler().unit(0, samples)       # drawn here, once, while the workers start
    except BaseException:
        if pending is not None and pending.exception() is None:   # bad input: the cluster started for nothing
            _close(*pending.result())
        raise
    if pending is None:
        out.mkdir(parents=True, exist_ok=True)
        threads = local_workers(samples, workers)
        chunk = chunk or local_chunk(samples)
        res = run_here(job, job.sampler().indices(samples, chunk), threads, progress=progress, unit=unit)
        return _write(out, res, job, rows, samples, seed, chunk, 'local', parameter_set, report, project)
    client, cluster = pending.result()
    closing = None
    try:
        out.mkdir(parents=True, exist_ok=True)
        chunk = chunk or default_chunk(samples, worker_count(client))
        res = run_on_cluster(client, job, job.sampler().indices(samples, chunk), progress=progress, unit=unit)
        closing = _close_in_background(client, cluster)      # while the files are written (~0.5 s)
    finally:
        if closing is None:
            _close(client, cluster)
    try:
        return _write(out, res, job, rows, samples, seed, chunk, scheduler, parameter_set, report, project)
    finally:
        closing.result()


def _close_in_background(client: Any, cluster: Any) -> Future:
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix='pneuservo-mc-close')
    try:
        return pool.submit(_close, client, cluster)
    finally:
        pool.shutdown(wait=False)


def _write(out: Path, res: Any, job: Any, rows: Any, samples: int, seed: int, chunk: int, where: str,
           parameter_set: str, report: bool, project: str | None = None) -> dict[str, Any]:
    """samples.csv, summary.json and (with ``report``) the report of a finished run on ``where`` (a
    scheduler's address, or ``local``); the summary."""
    from ..montecarlo.job import job_document
    from ..montecarlo.summary import summarise, write_samples_csv
    write_samples_csv(res, out / 'samples.csv')
    summary = summarise(res, rows)
    plant_s = samples * job.scenario.duration_s
    summary = {'run': {'controller': job.spec.path, 'case': job.case, 'samples': samples, 'seed': seed,
                       'chunk': chunk, 'chunks': res.chunks, 'workers': res.workers,
                       'cluster': where, 'wall_s': res.wall_s, 'task_s': res.task_s,
                       'samples_per_s': samples / res.wall_s, 'plant_s_per_s': plant_s / res.wall_s,
                       'mean_substeps': float(res.substeps.mean())},
               'samples': samples, **summary, 'job': job_document(job, parameter_set, None, project)}
    cli_support.write_json(out / 'summary.json', summary)
    if report:
        from ..montecarlo.report import write_report
        write_report(out, res, job, rows, summary)
    return summary


def runs_table(dirs: Sequence[str | Path], linear: bool = True) -> str:
    """Markdown: per run, each spec row's linear-grid worst case (``pneuservo-design``'s qualify on
    the case's grid and 2000 random plants), Monte Carlo yield, median (of the finite values) and
    worst sample."""
    from pneuservo_sim.loop.controller_file import load_controller

    from ..montecarlo.job import design_of_document
    from ..montecarlo.replay import load_run
    from ..montecarlo.report import fmt_value
    out = []
    for d in dirs:
        summary, job = load_run(Path(d))
        design = design_of_document(summary['job'])
        grid: dict[str, Any] = {}
        if linear:
            from ..judge.qualify import qualify
            q = qualify(design, load_controller(job.spec.path))
            grid = dict(q.worst)
            grid['envelope_violation_m'] = 0.0 if q.bounds_ok else None
        run = summary['run']
        goal = summary.get('yield_goal')
        goal_text = '–' if goal is None else f'{100 * goal:.2f} %'
        out.append(f'**{Path(job.spec.path).stem}** ({job.case}): {run["samples"]} samples, seed {run["seed"]}, '
                   f'box `{job.config.box}`, {job.config.friction_model} friction, {run["workers"]} workers, '
                   f'{run["wall_s"]:.0f} s; the goal rows (table, load, at rest) met by {goal_text}, all rows by '
                   f'{100 * summary["yield_all_rows"]:.2f} %.\n')
        out.append('| row | limit | linear grid, worst | Monte Carlo yield | median | Monte Carlo worst (sample) |')
        out.append('|---|---|---|---|---|---|')
        step = float((summary.get('job') or {}).get('scenario', {}).get('step_m', 0.01))
        for r in summary['rows']:
            w = summary['worst'][r['row']][0]
            lin = grid.get(r['metric'], '')
            lin_cell = ('inside' if lin == 0.0 else 'outside') if r['metric'] == 'envelope_violation_m' and linear \
                else fmt_value(lin, r['metric'], step) if lin != '' else '–'
            op = '≥' if r['at_least'] else '≤'
            med = summary['quantiles'][r['metric']].get('q50')
            worst = (f'{fmt_value(w[r["metric"]], r["metric"], step)} (#{w["index"]}, {w["valve_model"]}, '
                     f'M = {w["load_mass"]:.3g} kg)')
            out.append(f'| {r["row"]} | {op} {fmt_value(r["limit"])} | {lin_cell} | {100 * r["yield"]:.2f} % | '
                       f'{fmt_value(med, r["metric"], step)} | {worst} |')
        out.append('')
    return '\n'.join(out)


def build_parser() -> argparse.ArgumentParser:
    """``pneuservo-mc run|replay|compare|table`` (module notes)."""
    ap = cli_support.parser('pneuservo-mc', __doc__)
    sub = ap.add_subparsers(dest='cmd', required=True, metavar='{run,replay,compare,table}')
    r = sub.add_parser('run', help='sample, run every closed loop, judge the spec rows: DIR/samples.csv, '
                                   'summary.json, report.md', epilog=cli_support.EXIT_CODES)
    r.add_argument('--controller', required=True, help='controller file or name in config/controllers')
    r.add_argument('--samples', required=True, type=cli_support.integer(1), help='number of samples N')
    r.add_argument('--seed', type=cli_support.integer(0), default=0, help='sampler seed (default 0)')
    r.add_argument('--project', metavar='DIR',
                   help="a cylinder project (plant.yaml + specs.yaml): its case and cylinder (default: config/'s)")
    r.add_argument('--set', default='default', help="plant.yaml's parameter set: default (printed) or extended")
    r.add_argument('--config', help='Monte Carlo config (default config/montecarlo.yaml)')
    r.add_argument('--box', metavar='NAME', help="the config's box to sample: one of its boxes (default: its ranges)")
    r.add_argument('--sample-scenario', '--scenario', dest='scenario', metavar='FILE',
                   help="what every sample runs: a YAML with the keys of montecarlo.yaml's scenario: (overrides them; "
                        'not a sil scenario file). --scenario is the older name')
    r.add_argument('--scheduler', help='Dask scheduler address tcp://HOST:PORT (default: this process)')
    r.add_argument('--workers', type=cli_support.integer(1),
                   help='threads of a local run (default: one per core, at most one per 100 samples)')
    r.add_argument('--chunk', type=cli_support.integer(1),
                   help='samples per task (default: N locally, ceil(N / (4 x workers)) on a cluster; at most 1024)')
    r.add_argument('--min-yield', type=cli_support.number(0.0, 1.0), default=0.0,
                   help='exit 1 if fewer samples than this share meet every row (default 0: no gate)')
    r.add_argument('--no-progress', action='store_true', help='no progress bar')
    r.add_argument('--no-report', action='store_true', help='no report.md and PNGs')
    r.add_argument('--out', required=True, metavar='DIR', help='output folder')
    cli_support.add_force(r, 'DIR')
    rp = sub.add_parser('replay', help='one sample of a run again, with its time series', epilog=cli_support.EXIT_CODES)
    rp.add_argument('run_dir', help='the --out folder of a run')
    rp.add_argument('--sample', required=True, type=cli_support.integer(0), help='sample index')
    rp.add_argument('--out', metavar='DIR', help='output folder (default RUN_DIR/replay_I)')
    cli_support.add_force(rp, 'DIR')
    c = sub.add_parser('compare', help='two runs on the same cylinders: yields side by side (markdown)',
                       epilog=cli_support.EXIT_CODES)
    c.add_argument('run_a', metavar='DIR_A')
    c.add_argument('run_b', metavar='DIR_B')
    c.add_argument('--by', metavar='PARAM', help='also per quantile bin of this sampled parameter (samples.csv column)')
    c.add_argument('--bins', type=cli_support.integer(1), default=4, help='bins of --by (default 4)')
    c.add_argument('--row', action='append', default=[], metavar='ROW',
                   help="a spec row for the --by table (repeatable; default all), e.g. 'load recovery'")
    t = sub.add_parser('table', help='the results table of runs (markdown)', epilog=cli_support.EXIT_CODES)
    t.add_argument('run_dirs', nargs='+', metavar='DIR')
    t.add_argument('--no-linear', action='store_true', help='without the linear-grid column')
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0].startswith('--') and argv[0] != '--help':
        argv.insert(0, 'run')                  # the form before the subcommands: pneuservo-mc --controller ...
    args = build_parser().parse_args(argv)
    return cli_support.run('pneuservo-mc', lambda: _command(args))


def _command(a: argparse.Namespace) -> int:
    if a.cmd == 'replay':
        from ..montecarlo.replay import main_replay
        return main_replay(a)
    if a.cmd == 'compare':
        from ..montecarlo.compare import compare_runs
        print(compare_runs(a.run_a, a.run_b, by=a.by, bins=a.bins, rows=a.row), end='')
        return cli_support.OK
    if a.cmd == 'table':
        print(runs_table(a.run_dirs, linear=not a.no_linear))
        return cli_support.OK
    summary = run_mc(a.controller, a.samples, a.seed, Path(a.out), parameter_set=a.set, config=a.config,
                     scenario=a.scenario, scheduler=a.scheduler, workers=a.workers, chunk=a.chunk,
                     progress=not a.no_progress, report=not a.no_report, force=a.force, box=a.box,
                     project=a.project)
    from ..montecarlo.report import yield_table
    r = summary['run']
    workers = f'{r["workers"]} worker' + ('s' if r['workers'] != 1 else '')
    print(f'{r["samples"]} samples of {Path(r["controller"]).stem} in {r["wall_s"]:.1f} s on {workers} '
          f'({r["samples_per_s"]:.1f} samples/s, {r["plant_s_per_s"]:.0f} plant-s/s); the goal rows (table, load, '
          f'at rest) met by {100 * summary["yield_goal"]:.2f} %, all rows by {100 * summary["yield_all_rows"]:.2f} %')
    print('\n'.join(yield_table(summary)))
    print(f'wrote {a.out}/samples.csv, summary.json' + ('' if a.no_report else ', report.md'))
    if summary['yield_all_rows'] < a.min_yield:
        print(f'pneuservo-mc: {100 * summary["yield_all_rows"]:.2f} % of the samples meet every row, below '
              f'--min-yield {100 * a.min_yield:.2f} %', file=sys.stderr)
        return cli_support.NOT_MET
    return cli_support.OK


if __name__ == '__main__':
    sys.exit(main())
