"""The standard QFT commands of ``pneuservo-design``.

``pneuservo-design qft --case CASE [--seed N] [--out FILE] [--bounds-json FILE] [--report DIR]``
designs (bounds, loop shaping, prefilter, verification) and writes a controller file;
``pneuservo-design qft --check CONTROLLER [--bounds-json FILE]`` checks any controller file against
its case's bounds instead; ``pneuservo-design compare [--samples N]`` prints Table 3's four columns
(paper standard QFT, ours, paper hybrid, ours) as markdown.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from pneuservo_sim.files import write_atomic
from pneuservo_sim.loop.controller_file import load_controller

from pneuservo_sim import cli_support

from ..specs.rows import row_goal, rows_name
from .output import fmt, position_law, text_table
from .project_args import design_config

__all__ = ['add_parsers', 'cmd_qft', 'cmd_compare', 'COMMANDS']


def _json(path: str, data: Any) -> None:
    write_atomic(path, json.dumps(data, indent=None, separators=(',', ':'), allow_nan=False))


def _coeffs(c: Any) -> list[float]:
    return [float(f'{v:.6g}') for v in c[0][0]]


def _print_check(name: str, chk: dict[str, Any]) -> None:
    met = ', '.join(f'{k} {"met" if v else "NOT met"}' for k, v in chk['met'].items())
    print(f'{name}: bounds at {len(chk["omega"])} design frequencies: {met}; deepest {max(chk["depth_db"]):.2f} dB '
          f'inside on the phase grid; closed loop {"stable" if chk["robust_stable"] else "UNSTABLE"} for '
          f'{chk["plants"] - chk["unstable_plants"]}/{chk["plants"]} plants')


def cmd_qft(args: argparse.Namespace) -> int:
    from ..controller_doc import write_controller
    from ..design_config import DesignCase
    from ..pso import default_workers
    from ..qft.case import case_bounds
    from ..qft.design import check_against_bounds, design_qft, qft_document, settings_of
    design = design_config(args)
    if args.check:
        spec = position_law(load_controller(args.check), 'qft --check')
        ctx = DesignCase(design, design.case(spec.case))
        bounds = case_bounds(ctx, settings_of(design, spec.case), progress=not args.no_progress,
                             workers=args.workers or default_workers())
        chk = check_against_bounds(bounds, spec.K.num, spec.K.den)
        _print_check(str(spec.path), chk)
        if args.bounds_json:
            _json(args.bounds_json, bounds.to_json())
        return 0 if chk['all_met'] and chk['robust_stable'] else 1
    if not args.case:
        print("pneuservo-design qft: error: give --case small|wide (the paper's cases, or a project's) or --check "
              'CONTROLLER', file=sys.stderr)
        return 2
    out = cli_support.refuse_existing(Path(args.out) / f'qft_{args.case}.yaml', args.force, 'a controller file')
    res = design_qft(design, args.case, seed=args.seed, workers=args.workers or default_workers(),
                     progress=not args.no_progress)
    if args.bounds_json:
        _json(args.bounds_json, res.bounds.to_json())
        print(f'bounds written: {args.bounds_json}')
    ctx = DesignCase(design, design.case(args.case))
    write_controller(out, qft_document(res, ctx.plant_config.nominal.sensor_gain),
                     header=f'# Standard QFT design by pneuservo-design. Loop convention as in paper_small.yaml: '
                            f'L = K_P K G_p, y/r = F T.\n# Re-run: pneuservo-design qft --case {args.case} --seed '
                            f'{args.seed} --out {out.parent} --force\n')
    _print_check(out, res.check)
    v = res.verification
    # the paper's cases: its standard QFT column of Table 3; a project's: its spec's rows
    paper_case = rows_name(args.case) == 'Table 3'
    printed_rows = (res.settings.paper or {}) if paper_case else dict(ctx.case.table3)
    rows = [['row', 'Table 3 (standard QFT)' if paper_case else 'spec', 'nominal', 'worst case']]
    for key in ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'):
        printed = printed_rows.get(key)
        goal = f'– (<= {row_goal(key, printed):g})' if key == 'overshoot_pct' and printed == 0.0 else fmt(printed)
        rows.append([key, goal, fmt(v['nominal'][key]), fmt(v['worst'][key])])
    print(text_table(rows))
    b = v['bounds']
    print(f'tracking bounds: frequency {"met" if b["freq_ok"] else "NOT met"} ({b["freq_worst_db"]:+.3f} dB), time '
          f'{"met" if b["time_ok"] else "NOT met"} ({100 * b["time_worst"]:+.3f} % of the step); '
          f'K = {_coeffs(res.k.num)} / {_coeffs(res.k.den)}, high-frequency gain {res.shaping.info["k_hf"]:.4g}; '
          f'written {out}')
    if args.report:
        from ..qft.report import write_qft_report
        print(f'report written: {write_qft_report(res, design, Path(args.report))}')
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from ..judge.compare import compare_table
    print(compare_table(design_config(args), samples=args.samples, seed=args.sample_seed))
    return 0


def add_parsers(sub: Any, add_samples: Any) -> None:
    """The ``qft`` and ``compare`` subcommands."""
    q = sub.add_parser('qft', help='standard QFT design of one case (or --check a controller against its bounds)')
    q.add_argument('--case', help="the design case (the paper's small or wide, or a project's)")
    q.add_argument('--check', metavar='CONTROLLER', help='check this controller file against its case\'s bounds '
                   '(exit 1 if a bound is not met or a plant is unstable)')
    q.add_argument('--seed', type=cli_support.integer(0), default=0, help='seed of the loop-shaping search (default 0)')
    q.add_argument('--out', default='out/design', metavar='DIR',
                   help='folder for qft_<case>.yaml (default out/design; `make design-qft`-style runs into '
                        'config/controllers need --force)')
    cli_support.add_force(q, 'DIR/qft_<case>.yaml')
    q.add_argument('--bounds-json', metavar='FILE', help='write the templates and bounds here (schema: README)')
    q.add_argument('--report', metavar='DIR', help='also write the QFT report (PNGs and markdown) here')
    q.add_argument('--workers', type=cli_support.integer(1), default=None, help='parallel processes (default: all cores)')
    q.add_argument('--no-progress', action='store_true', help='no progress bar')
    c = sub.add_parser('compare', help="Table 3's four columns: paper and our standard QFT, paper and our hybrid "
                       '(markdown)')
    add_samples(c)


COMMANDS = {'qft': cmd_qft, 'compare': cmd_compare}
