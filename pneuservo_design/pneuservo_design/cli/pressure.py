"""``pneuservo-design pressure``: the chamber-pressure feedback around a position law, and its check.

``pneuservo-design pressure --case {small,wide} [--samples N] [--sample-seed N] [--out DIR] [--force]``
``pneuservo-design pressure --check CONTROLLER [--samples N]``  (exit 1: not certified)
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from pneuservo_sim.loop.controller_file import load_controller

from pneuservo_sim import cli_support

from ..specs.rows import row_goal
from .output import fmt, text_table
from .project_args import design_config

__all__ = ['add_parsers', 'COMMANDS']

_ROWS = (('rise_time_s', 'rise time (s)'), ('settling_time_s', 'settling time (s)'),
         ('overshoot_pct', 'overshoot (%)'), ('position_gm_db', 'GM at the position path (dB)'),
         ('position_pm_deg', 'PM at the position path (deg)'), ('pressure_gm_db', 'GM at the pressure loop (dB)'),
         ('pressure_pm_deg', 'PM at the pressure loop (deg)'), ('load_recovery_s', 'load step back in band (s)'),
         ('load_steady_error_m', 'load steady-state error (m)'))


def _settings(design: Any, case: str) -> Any:
    from ..errors import DesignConfigError
    s = design.case(case).pressure
    if s is None:
        raise DesignConfigError(f'{design.source}: cases.{case} has no pressure section (see cases.wide.pressure)')
    return s


def _goal(key: str, table3: dict[str, float], s: Any) -> str:
    if key in s.margins:
        return f'>= {s.margins[key]:g}'
    if key == 'load_recovery_s':
        return f'<= {s.recovery_s:g}'
    if key == 'load_steady_error_m':
        return '0'
    return f'<= {row_goal(key, table3[key]):g}'


def _print(cert: Any, base: dict[str, float] | None, table3: dict[str, float], s: Any, title: str) -> None:
    rows = [['row', 'goal'] + (['position-only base'] if base else []) + ['with pressure feedback']]
    for key, label in _ROWS:
        v = cert.worst[key]
        rows.append([label, _goal(key, table3, s)] + ([fmt(base.get(key, math.nan))] if base else []) + [fmt(v)])
    print(f'{title}: worst case over {cert.plants} plants (grid + {cert.samples} random, seed {cert.seed}) at '
          f'transducer gain errors {list(cert.gain_errors)}')
    print(text_table(rows))
    print('certified' if cert.certified else 'NOT certified: ' + '; '.join(cert.misses))


def cmd_pressure(args: argparse.Namespace) -> int:
    from ..controller_doc import write_controller
    from ..design_config import DesignCase
    from ..pressure.certificate import certify, design_pressure, pressure_document
    from ..pressure.search import shortfalls
    design = design_config(args)
    if args.check:
        spec = load_controller(args.check)
        if spec.H is None:
            print(f'pneuservo-design pressure: error: {spec.path} has no pressure feedback (a version-2 file with a '
                  'pressure: section)', file=sys.stderr)
            return 2
        s = _settings(design, spec.case)
        ctx = DesignCase(design, design.case(spec.case))
        cert = certify(ctx, spec, s, samples=args.samples, seed=args.sample_seed)
        _print(cert, None, dict(ctx.case.table3), s, str(spec.path))
        return 0 if cert.certified else 1
    if not args.case:
        print('pneuservo-design pressure: error: give --case wide (design) or --check CONTROLLER', file=sys.stderr)
        return 2
    s = _settings(design, args.case)
    out = cli_support.refuse_existing(Path(args.out) / f'{args.case}_pressure.yaml', args.force, 'a controller file')
    base = load_controller(s.base)
    ctx = DesignCase(design, design.case(args.case))
    table3 = dict(ctx.case.table3)
    found = design_pressure(ctx, base, s, samples=args.samples, seed=args.sample_seed)
    chosen, cert = found.chosen, found.certificate
    if chosen is None:
        best = found.found[0]
        print(f'pneuservo-design pressure: no pair of the {len(found.found)} on the grid of design.yaml is feasible '
              f'and certified ({found.tried} feasible on the grid, refused on the sample); the best, g = '
              f'{best.gain:.3g} V/Pa, w_h = {best.corner:.3g} rad/s, misses: '
              f'{"; ".join(shortfalls(best.evaluation.worst, table3, s))}', file=sys.stderr)
        return 1
    base_cert = certify(ctx, base, s, None, samples=args.samples, seed=args.sample_seed)
    write_controller(out, pressure_document(base, chosen.h, cert, s, found.info()),
                     header=f'# Position law {s.base}.yaml plus chamber-pressure feedback, by pneuservo-design.\n'
                            f'# u = K (F K_P r - K_P y) - H (P_a - P_b). Re-run: pneuservo-design pressure --case '
                            f'{args.case} --out {out.parent} --force\n')
    _print(cert, base_cert.worst, table3, s, f'{out}: g = {chosen.gain:.4g} V/Pa, w_h = {chosen.corner:.4g} rad/s')
    print(f'orders: K {len(base.K.den) - 1}, F {len(base.F.den) - 1}, H 1; written {out}')
    return 0


def add_parsers(sub: Any, add_samples: Any) -> None:
    """The ``pressure`` subcommand."""
    p = sub.add_parser('pressure', help='chamber-pressure feedback around a position law (or --check a version-2 '
                       'controller file)')
    p.add_argument('--case', help="the case whose design.yaml pressure section to design (the paper's small or wide, "
                   "or a project's)")
    p.add_argument('--check', metavar='CONTROLLER', help='certify this controller file (exit 1 if not certified)')
    p.add_argument('--out', default='out/design', metavar='DIR',
                   help='folder for <case>_pressure.yaml (default out/design; into config/controllers needs --force)')
    cli_support.add_force(p, 'DIR/<case>_pressure.yaml')
    add_samples(p)


COMMANDS = {'pressure': cmd_pressure}
