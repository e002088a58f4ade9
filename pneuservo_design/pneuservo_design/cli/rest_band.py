"""``pneuservo-design rest-band`` (a law's rest band, ranked on the Monte Carlo cylinders) and
``friction-limits`` (what static friction leaves any law).

``pneuservo-design rest-band --controller C [--controller C2 ...] [--screen N] [--confirm N] [--seed S]
[--box NAME] [--workers K] [--out DIR] [--force] [--no-progress]`` writes ``DIR/<C>_rest.yaml``
(:mod:`pneuservo_design.montecarlo.rest_band`): the law, of those given, with the rest band whose
goal yield is best on the confirmation cylinders. Exit 0 when written, 2 on bad input.

``pneuservo-design friction-limits (--controller C | --run DIR ...) [--samples N] [--seed S] [--box NAME]
[--json OUT]``: the restart jumps of :mod:`pneuservo_design.judge.friction_limits` over the
Monte Carlo cylinders of C's case (or of the first run), and with ``--run`` each run's overshoot
and at-rest yields per class of cylinder. Exit 0, 2 on bad input.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import yaml

from pneuservo_sim import cli_support

from .output import text_table

__all__ = ['add_parsers', 'COMMANDS']


def cmd_rest_band(args: argparse.Namespace) -> int:
    from pneuservo_sim.loop.controller_file import controller_path
    from pneuservo_sim.montecarlo.cluster import local_workers

    from ..controller_doc import write_controller
    from ..montecarlo.job import build_job, case_rows
    from ..montecarlo.rest_band import choose_rest_band, rest_band_document
    paths = [controller_path(c) for c in args.controller]
    outs = [cli_support.refuse_existing(Path(args.out) / f'{p.stem}_rest.yaml', args.force, 'a controller file')
            for p in paths]
    jobs, rows = [], []
    for p in paths:
        job, design = build_job(str(p), seed=args.seed, box=args.box)
        if job.spec.rest_band_m:
            print(f'pneuservo-design rest-band: error: {p} has a rest band already ({job.spec.rest_band_m:g} m); '
                  'give the law without one', file=sys.stderr)
            return cli_support.BAD_INPUT
        if jobs and job.case != jobs[0].case:
            print(f'pneuservo-design rest-band: error: {p} is of case {job.case!r}, {paths[0]} of {jobs[0].case!r}; '
                  'the laws ranked together must share their cylinders (one case)', file=sys.stderr)
            return cli_support.BAD_INPUT
        jobs.append(job)
        rows.append(case_rows(design, job))
    threads = local_workers(args.screen + args.confirm, args.workers)

    def say(line: str) -> None:
        if not args.no_progress:
            print(f'  {line}', file=sys.stderr, flush=True)
    choice = choose_rest_band(jobs, rows, screen=args.screen, confirm=args.confirm, threads=threads, progress=say)
    k = choice.chosen.law
    base_path, out = paths[k], outs[k]
    names = [p.stem for p in paths]
    doc = rest_band_document(yaml.safe_load(base_path.read_text()), base_path.stem, choice, jobs[k], names)
    write_controller(out, doc, header=f'# The law of {base_path.name} with a rest band, by pneuservo-design: |e| <= '
                                      'rest_band_m drives nothing.\n# Re-run: pneuservo-design rest-band '
                                      + ' '.join(f'--controller {n}' for n in names)
                                      + f' --out {out.parent} --force\n')
    row_names = list(choice.chosen.screen_rows)
    table = [['law', 'rest band (um)', f'goal yield, cylinders 0-{choice.screen - 1}', *row_names,
              f'goal yield, cylinders {choice.screen}-{choice.screen + choice.confirm - 1}']]
    for c in choice.candidates:
        table.append([names[c.law], f'{1e6 * c.band_m:.0f}' + (' (chosen)' if c is choice.chosen else ''),
                      f'{100 * c.screen:.1f} %', *(f'{100 * c.screen_rows.get(n, float("nan")):.1f} %' for n in row_names),
                      '–' if c.confirm is None else f'{100 * c.confirm:.1f} %'])
    print(f'rest bands on the Monte Carlo cylinders of the {jobs[0].case} case ({jobs[0].config.friction_model} '
          f'friction, box `{jobs[0].config.box}`, seed {choice.seed}, {threads} worker{"s" if threads != 1 else ""})')
    print(text_table(table))
    print(f'chosen: {names[k]} with {1e6 * choice.chosen.band_m:.0f} um; {choice.seconds:.0f} s; written {out}')
    return cli_support.OK


def cmd_friction_limits(args: argparse.Namespace) -> int:
    import numpy as np
    from pneuservo_sim.montecarlo.kernel import BAND

    from ..judge.friction_limits import restart_jumps
    from ..montecarlo.job import build_job
    from ..montecarlo.replay import load_run
    from ..montecarlo.summary import read_samples_csv
    if not args.controller and not args.run:
        print('pneuservo-design friction-limits: error: give --controller C or --run DIR', file=sys.stderr)
        return cli_support.BAD_INPUT
    runs = [(Path(d), *load_run(Path(d))) for d in args.run]
    if runs:
        job = runs[0][2]
        n = int(runs[0][1]['samples'])
    else:
        job, _ = build_job(args.controller, seed=args.seed, box=args.box)
        n = args.samples
    sc = job.scenario
    plants = job.sampler().params(0, n)
    j = restart_jumps(plants, sc.dt)
    step = abs(sc.step_m)
    over, settle = 1e-3 * step, BAND * step
    classes = {f'x_min <= {1e6 * over:g} um': j.min_jump_m <= over,
               f'x_min > {1e6 * over:g} um, x_free <= {1e6 * settle:g} um': (j.min_jump_m > over)
               & (j.free_jump_m <= settle),
               f'x_free > {1e6 * settle:g} um': j.free_jump_m > settle}
    print(f'{n} Monte Carlo cylinders of the {job.case} case ({job.config.friction_model} friction, box '
          f'`{job.config.box}`, seed {job.seed}), a law at {sc.rate_hz:g} Hz, a {1e3 * step:g} mm step: the jump of a '
          'restart from a stick (pneuservo_design/judge/friction_limits.py)')
    q = [['', 'median', 'q95', 'max']]
    for label, v, scale in (('friction drop F_s - F_c (N)', j.drop_n, 1.0),
                            ('least jump x_min (um)', j.min_jump_m, 1e6), ('free jump 2 dF / k_a (um)', j.free_jump_m, 1e6)):
        q.append([label, *(f'{scale * x:.3g}' for x in np.quantile(v, [0.5, 0.95, 1.0]))])
    print(text_table(q))
    rows = [['cylinders', 'share', *(f'{p.name}: overshoot <= 0.1 %, at rest' for p, _, _ in runs)]]
    doc: dict[str, Any] = {'samples': n, 'case': job.case, 'overshoot_allowance_m': over, 'settling_band_m': settle,
                           'classes': {}}
    metrics = []
    for d, _, _ in runs:
        head, values = read_samples_csv(d / 'samples.csv')
        if len(values) != n:
            print(f'pneuservo-design friction-limits: error: {d} has {len(values)} samples, the first run {n}',
                  file=sys.stderr)
            return cli_support.BAD_INPUT
        metrics.append((values[:, head.index('overshoot_pct')], values[:, head.index('stable')]))
    for label, mask in classes.items():
        cells = []
        for os_, st in metrics:
            k = max(1, int(mask.sum()))
            cells.append(f'{100 * np.sum(mask & (os_ <= 0.1)) / k:.1f} %, {100 * np.sum(mask & (st >= 1)) / k:.1f} %')
        rows.append([label, f'{100 * mask.mean():.1f} %', *cells])
        doc['classes'][label] = float(mask.mean())
    print(text_table(rows))
    print(f'A cylinder of the second or third class overshoots {1e6 * over:g} um if it restarts closer than x_min to the '
          f'setpoint; in the third a restart can swing past the {1e6 * settle:g} um settling band: no rest band inside '
          'the settling band rules its hunting out.')
    if args.json:
        cli_support.write_json(args.json, doc)
    return cli_support.OK


def add_parsers(sub: Any, add_samples: Any) -> None:
    """The ``rest-band`` and ``friction-limits`` subcommands."""
    del add_samples
    p = sub.add_parser('rest-band', help='a rest band for one of the laws given, ranked by the goal yield on the '
                       'Monte Carlo cylinders')
    p.add_argument('--controller', required=True, action='append',
                   help='a law (a path or a name in config/controllers) without a rest band; repeat to rank several '
                        'laws of one case')
    p.add_argument('--screen', type=cli_support.integer(1), default=600,
                   help='cylinders every candidate runs on (default 600)')
    p.add_argument('--confirm', type=cli_support.integer(1), default=2000,
                   help='further cylinders the two best run on (default 2000)')
    p.add_argument('--seed', type=cli_support.integer(0), default=0, help='Monte Carlo seed (default 0)')
    p.add_argument('--box', metavar='NAME', help="montecarlo.yaml's box (default: its ranges)")
    p.add_argument('--workers', type=cli_support.integer(1), default=None, help='threads (default: all cores)')
    p.add_argument('--out', default='out/design', metavar='DIR',
                   help='folder for <controller>_rest.yaml (default out/design; into config/controllers needs --force)')
    cli_support.add_force(p, 'DIR/<controller>_rest.yaml')
    p.add_argument('--no-progress', action='store_true', help='no progress lines')
    f = sub.add_parser('friction-limits', help='the jump of a restart from a stick, over the Monte Carlo cylinders')
    f.add_argument('--controller', help="a law of the case (its Monte Carlo job's cylinders)")
    f.add_argument('--run', action='append', default=[], metavar='DIR',
                   help='a pneuservo-mc run of the case: its cylinders and its yields per class (repeat for more)')
    f.add_argument('--samples', type=cli_support.integer(1), default=10000, help='cylinders (default 10000)')
    f.add_argument('--seed', type=cli_support.integer(0), default=0, help='Monte Carlo seed (default 0)')
    f.add_argument('--box', metavar='NAME', help="montecarlo.yaml's box (default: its ranges)")
    f.add_argument('--json', help='write the shares as JSON here')


COMMANDS = {'rest-band': cmd_rest_band, 'friction-limits': cmd_friction_limits}
