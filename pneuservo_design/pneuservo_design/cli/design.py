"""``pneuservo-design``: verify the paper, synthesise controllers, write reports.

``pneuservo-design verify-paper [--set NAME] [--samples N] [--json OUT]``
``pneuservo-design verify --controller FILE [--set NAME] [--samples N] [--nonlinear] [--json OUT]``  (exit 1: a
Table 3 row not met or robust stability not certified)
``pneuservo-design table [--samples N] [--no-nonlinear]``  (the README's tables, markdown)
``pneuservo-design synthesize --case CASE [--set NAME] [--seed N] [--out FILE] [--json OUT] [--refine] ...``
``pneuservo-design refine --controller FILE [--out FILE] [--seed N] [--set NAME]``  (once more)
``pneuservo-design report --controller FILE --out DIR [--set NAME]``
``pneuservo-design limits [--set NAME] [--json OUT]``  (what robust stability leaves the load step)
``pneuservo-design qft --case CASE [--seed N] [--out FILE] [--bounds-json FILE] [--report DIR]``
``pneuservo-design qft --check CONTROLLER [--bounds-json FILE]``  (standard QFT, see qft_cli.py)
``pneuservo-design compare [--samples N]``  (Table 3's four columns, markdown)
``pneuservo-design pressure --case wide [--out DIR]`` / ``--check CONTROLLER``  (chamber-pressure feedback,
see cli/pressure.py)
``pneuservo-design auto --project DIR [--samples N] [--mc N] [--swarm N] [--iterations N]``  (from a cylinder's
plant.yaml and specs.yaml to a qualified controller in DIR/out/auto-NNN, see cli/auto.py; exit 1: a spec not met)
``pneuservo-design rest-band --controller C [--screen N] [--confirm N] [--seed S] [--out DIR]``  (the law's
rest band, ranked on the Monte Carlo cylinders, see cli/rest_band.py)

``--set`` names a parameter set of plant.yaml (``printed``, the default, or ``extended``);
``--samples`` is the size of the seeded random sample verified besides the grid.

Exit codes (:mod:`pneuservo_sim.cli_support`): 0 success, 1 a synthesis or fit that failed (or, for
``qft --check``, bounds not met), 2 bad input (config, controller file, arguments).
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pneuservo_sim.loop.controller_file import load_controller

from pneuservo_sim import cli_support

from ..controller_doc import controller_document, write_controller
from ..design_config import DesignCase
from ..hinf.pipeline import design_case, tradeoff
from ..hinf.refine_passes import adopted_refinement, refined_candidates
from ..judge.qualify import DEFAULT_SAMPLES, qualify
from ..specs.bounds import bound_dc_report
from ..specs.rows import PAPER_CASES, rows_name
from ..specs.weights import printed_wm_check
from .auto import COMMANDS as AUTO_COMMANDS
from .auto import add_parsers as add_auto_parsers
from .output import ROWS, compare_rows, dump_json, fmt, position_law, print_qualification, summary_json, text_table
from .pressure import COMMANDS as PRESSURE_COMMANDS
from .pressure import add_parsers as add_pressure_parsers
from .project_args import design_config
from .qft import COMMANDS as QFT_COMMANDS
from .qft import add_parsers as add_qft_parsers
from .rest_band import COMMANDS as REST_COMMANDS
from .rest_band import add_parsers as add_rest_parsers

__all__ = ['main']


def _with_set(design: Any, name: str | None) -> Any:
    return design if name is None else dataclasses.replace(design, parameter_set=name)


def _set_names(args: argparse.Namespace) -> list[str]:
    """The sets a command reports: ``--set``, else every set plant.yaml defines (default first)."""
    if args.set:
        return [args.set]
    cfg = design_config(args).load_plant()
    return [cfg.parameter_set] + sorted(n for n in cfg.parameter_sets if n != cfg.parameter_set)


def cmd_verify_paper(args: argparse.Namespace) -> int:
    base = design_config(args)
    out: dict[str, Any] = {}
    for set_name in _set_names(args):
        design = _with_set(base, set_name)
        out[set_name] = {}
        for case in PAPER_CASES:
            spec = load_controller(f'paper_{case}')
            q = qualify(design, spec, samples=args.samples, seed=args.sample_seed)
            ctx = DesignCase(design, design.case(case))
            print_qualification(q, dict(ctx.case.table3), f'paper controller {spec.path}')
            wm = printed_wm_check(case)
            out[set_name][case] = {**summary_json(q.grid), **q.summary(), 'rows': compare_rows(dict(ctx.case.table3), q.grid),
                                   'bound_dc_gains': bound_dc_report(ctx.case.bounds_raw),
                                   'printed_wm': {k: wm[k] for k in ('eq', 'poles', 'zeros', 'stable', 'minimum_phase')}}
    print('\nprinted W_m (eqs 20-21): right-half-plane poles and zeros, not used (see uncertainty_weight.py); '
          'bound DC gains (used / as printed): ' + ', '.join(
              f'{k} (eq {d["eq"]}) {d["used"]:.4f} / {d["printed"]:.4f}'
              for case in PAPER_CASES for k, d in bound_dc_report(base.case(case).bounds_raw).items()))
    if args.json:
        dump_json(args.json, out)
    return 0


def cmd_verify(args: argparse.Namespace) -> int:
    design = _with_set(design_config(args), args.set)
    out: dict[str, Any] = {}
    for name in args.controller:
        spec = load_controller(name)
        q = qualify(design, spec, samples=args.samples, seed=args.sample_seed, nonlinear=args.nonlinear)
        print_qualification(q, dict(design.case(spec.case).table3), f'controller {spec.path}')
        met = all(q.beats.values()) and q.robust
        print(f'specs (every {rows_name(spec.case)} row met or beaten, robust stability certified): '
              f'{"met" if met else "NOT met"}')
        out[spec.name] = {**q.summary(), 'specs_met': met}
    if args.json:
        dump_json(args.json, out)
    return cli_support.OK if all(v['specs_met'] for v in out.values()) else cli_support.NOT_MET


def cmd_table(args: argparse.Namespace) -> int:
    from ..judge.tables import readme_tables
    print(readme_tables(design_config(args), samples=args.samples, seed=args.sample_seed,
                        nonlinear=not args.no_nonlinear))
    return 0


def cmd_synthesize(args: argparse.Namespace) -> int:
    design = _with_set(design_config(args), args.set)
    ctx_case = design.case(args.case)
    out = cli_support.refuse_existing(Path(args.out) / f'{args.case}.yaml', args.force, 'a controller file')
    res = design_case(design, args.case, seed=args.seed, swarm=args.swarm, iterations=args.iterations,
                      method=args.method, workers=args.workers, progress=not args.no_progress)
    plant_cfg = DesignCase(design, ctx_case).plant_config
    cands = tradeoff(design, args.case, res, limit=args.tradeoff)
    adopted = None
    if args.refine:
        refined = refined_candidates(design, args.case, res, workers=args.workers, progress=not args.no_progress)
        cands[1:1] = refined
        adopted = adopted_refinement(ctx_case.table3, res, refined)
    doc = controller_document(res, plant_cfg.nominal.sensor_gain, adopted)
    if adopted is not None:
        cands[0]['label'] = 'H-infinity design (refined below)'
        adopted['label'] += ' (chosen)'
    doc['design']['tradeoff'] = [{'label': c['label'], 'worst': c['worst'], 'beats': c['beats'],
                                  'bounds': {'freq_ok': c['bounds']['freq_ok'], 'time_ok': c['bounds']['time_ok']},
                                  'weights': c['weights'], 'K': c['K'], 'F': c['F'],
                                  **({'hard_goals': c['hard_goals']} if 'hard_goals' in c else {})} for c in cands]
    write_controller(out, doc)
    v = res.verification if adopted is None else adopted['verification']
    rows = compare_rows(dict(ctx_case.table3), v)
    print(f'\n{args.case}: gamma = {res.candidate.gamma:.4f}, K order {res.candidate.k_full.nstates} -> '
          f'{v["nominal"]["order"]}, {res.pso.evaluations} evaluations; written {out}')
    table = [['row', rows_name(args.case), 'nominal', 'worst case', 'beats']]
    table += [[r['label'], fmt(r['paper']), fmt(r['nominal']), fmt(r['worst']), fmt(r['beats'])] for r in rows]
    print(text_table(table))
    b = v['bounds']
    print(f'bounds: frequency {"met" if b["freq_ok"] else "NOT met"} ({b["freq_worst_db"]:+.3f} dB), time '
          f'{"met" if b["time_ok"] else "NOT met"} ({100 * b["time_worst"]:+.2f} %); robust stability '
          f'||W_m T|| = {v["robust_stability"]["wm_t_inf"]:.3f}')
    print('\ntrade-off between candidate designs (worst case over the grid):')
    tt = [['candidate'] + [lab for _, lab, _ in ROWS] + ['bounds f/t', 'rows beaten']]
    for c in cands:
        tt.append([c['label']] + [fmt(c['worst'].get(k)) for k, _, _ in ROWS]
                  + [f'{fmt(c["bounds"]["freq_ok"])}/{fmt(c["bounds"]["time_ok"])}',
                     f'{sum(1 for r in c["beats"].values() if r)}/{len(ROWS)}'])
    print(text_table(tt))
    if args.json:
        dump_json(args.json, {args.case: {**summary_json(v), 'rows': rows, 'tradeoff': doc['design']['tradeoff']}})
    return 0


def cmd_limits(args: argparse.Namespace) -> int:
    from ..verify.limits import recovery_bound, recovery_bound_any_nominal
    design = _with_set(design_config(args), args.set)
    out: dict[str, Any] = {}
    for case in design.cases:
        ctx = DesignCase(design, design.case(case))
        load, plants = ctx.case.load, ctx.plants
        b = recovery_bound(plants, load.force_n, load.band_m)
        any_s, any_i = recovery_bound_any_nominal(plants, load.force_n, load.band_m)
        mass = [p.load_mass for p in plants.params]
        rows = [['M (kg)', 'resonance (rad/s)', 'natural decay (1/s)', 'max extra decay (1/s)', 'ringing (mm)',
                 'recovery >= (s)']]
        for m in sorted(set(mass)):
            i = [j for j, mj in enumerate(mass) if mj == m]
            extra = float(b.max_extra_rate[i].max())
            rows.append([f'{m:.4g}', f'{b.resonance_rad_s[i].min():.1f}-{b.resonance_rad_s[i].max():.1f}',
                         f'{b.natural_rate[i].min():.3g}', f'{extra:.3g}' if extra < 1e4 else 'no cap',
                         f'{1e3 * b.amplitude_m[i].max():.2f}', f'{b.recovery_s[i].max():.3f}'])
        ok = b.worst_s <= load.recovery_s
        p0 = plants.params[any_i]
        print(f'\n== {case} case, parameter set {ctx.uncertainty.parameter_set!r}: {load.force_n:g} N load step, '
              f'band {1e3 * load.band_m:g} mm, goal {load.recovery_s:g} s; any controller with ||W_m T0|| <= 1 '
              '(first-order estimate, pneuservo_design/verify/limits.py)')
        print(text_table(rows))
        print(f'worst: recovery >= {b.worst_s:.3f} s about the design nominal; >= {any_s:.3f} s with the best nominal of '
              f'the grid (M {p0.load_mass:.4g} kg, V_o {p0.volume_mid:.3g} m^3, P_i {p0.chamber_pressure:.3g} Pa): '
              f'the goal is {"within reach" if ok else "OUT OF REACH for any certified LTI controller"}')
        out[case] = {'goal_s': load.recovery_s, 'worst_s': b.worst_s, 'best_nominal_worst_s': any_s,
                     'reachable': bool(ok), 'per_plant_s': b.recovery_s.tolist()}
    if args.json:
        cli_support.write_json(args.json, out)
    return 0


def cmd_refine(args: argparse.Namespace) -> int:
    from pneuservo_sim.yamlio import load_yaml

    from ..hinf.refine_passes import refine_controller_file
    design = _with_set(design_config(args), args.set)
    spec = position_law(load_controller(args.controller), 'refine')
    out = cli_support.refuse_existing(Path(args.out) / Path(spec.path).name, args.force, 'a controller file')
    doc = load_yaml(Path(spec.path))
    new, row, adopted = refine_controller_file(design, spec, doc, seed=args.seed, workers=args.workers,
                                               progress=not args.no_progress)
    w, rs = row['worst'], row['robust_stability']
    print(f'{spec.path}: {row["label"]}: rise {w["rise_time_s"]:.3f} s, settling {w["settling_time_s"]:.3f} s, '
          f'overshoot {w["overshoot_pct"]:.2f} %, GM {w["gm_db"]:.2f} dB, PM {w["pm_deg"]:.1f} deg, '
          f'{sum(bool(v) for v in row["beats"].values())}/{len(row["beats"])} rows; ||W_m T0|| = {rs["wm_t_inf"]:.3f} '
          f'({"certified" if rs["certified"] else "NOT certified"})')
    if not adopted:
        print('kept the file as it is: the refined design does not rank above it (controller_doc.design_score)')
        return 0
    write_controller(out, new)
    print(f'adopted, written {out}')
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from ..judge.report import write_report
    spec = position_law(load_controller(args.controller), 'report')
    design = _with_set(design_config(args), args.set)
    cli_support.refuse_existing(args.out, args.force, 'a folder that is not empty')
    path = write_report(spec, design, Path(args.out))
    print(f'report written: {path}')
    return 0


DEFAULT_OUT = 'out/design'


def build_parser() -> argparse.ArgumentParser:
    p = cli_support.parser('pneuservo-design', __doc__.split('\n')[0])
    p.add_argument('--design', default=None, help='design settings (default config/design.yaml)')
    p.add_argument('--project', default=None, metavar='DIR',
                   help="a cylinder project (plant.yaml with specs.yaml or design.yaml, docs/your-cylinder.md): the "
                        "commands work on its cylinder and its case")
    sub = p.add_subparsers(dest='cmd', required=True)
    v = sub.add_parser('verify-paper', help="verify the paper's controllers (eqs 36-39) on every parameter set")
    _add_set(v, 'the parameter set (default: every set of plant.yaml)')
    _add_samples(v)
    v.add_argument('--json', help='write the results as JSON here')
    q = sub.add_parser('verify', help='verify controller files on the grid, a random sample and the nonlinear plant')
    q.add_argument('--controller', required=True, action='append', help='a path or a name in config/controllers '
                   '(repeat for more)')
    _add_set(q)
    _add_samples(q)
    q.add_argument('--nonlinear', action='store_true', help='also run the nonlinear plant with both valve models')
    q.add_argument('--json', help='write the results as JSON here')
    t = sub.add_parser('table', help="print the README's verification tables (markdown)")
    _add_samples(t)
    t.add_argument('--no-nonlinear', action='store_true', help='leave out the nonlinear confirmation')
    s = sub.add_parser('synthesize', help='PSO-tuned H-infinity/QFT design of one case')
    s.add_argument('--case', required=True, help="the design case (the paper's small or wide, or a project's)")
    _add_set(s)
    s.add_argument('--seed', type=cli_support.integer(0), default=None, help='PSO seed (default: design.yaml)')
    s.add_argument('--out', default=DEFAULT_OUT, metavar='DIR',
                   help=f'folder for <case>.yaml (default {DEFAULT_OUT}; the committed designs are '
                        'config/controllers: `make design` writes there)')
    cli_support.add_force(s, 'DIR/<case>.yaml')
    s.add_argument('--json', help='write the verification JSON here')
    s.add_argument('--iterations', type=cli_support.integer(1), default=None, help='PSO iterations (default: design.yaml)')
    s.add_argument('--swarm', type=cli_support.integer(1), default=None, help='PSO swarm size (default: design.yaml)')
    s.add_argument('--method', choices=('constricted', 'paper'), default=None)
    s.add_argument('--workers', type=cli_support.integer(1), default=None, help='parallel processes (default: all cores)')
    s.add_argument('--tradeoff', type=int, default=3, help='extra candidate designs in the trade-off table')
    s.add_argument('--refine', action='store_true',
                   help='add three fixed-order refinements to the trade-off and adopt the best (robust stability, '
                        'then Table 3 rows met, then the load step, then the bounds: controller_doc.design_score) if it '
                        'ranks above the H-infinity design (pso.refine settings)')
    s.add_argument('--no-progress', action='store_true', help='no progress bar')
    r = sub.add_parser('report', help='plots and a markdown report for a controller file')
    r.add_argument('--controller', required=True)
    r.add_argument('--out', required=True, metavar='DIR', help='folder for report.md and its plots')
    cli_support.add_force(r, 'DIR')
    _add_set(r)
    rf = sub.add_parser('refine', help='refine a controller file once more (rows first, certified by a W_m fitted '
                        'to it) and keep the result if it ranks above the file')
    rf.add_argument('--controller', required=True)
    rf.add_argument('--out', default=DEFAULT_OUT, metavar='DIR',
                    help=f'folder for the refined file, named as the controller file (default {DEFAULT_OUT})')
    cli_support.add_force(rf, 'DIR/<controller file name> (the file itself with --out its own folder)')
    rf.add_argument('--seed', type=cli_support.integer(0), default=1, help='seed of the refinement (default 1)')
    rf.add_argument('--workers', type=cli_support.integer(1), default=None, help='parallel processes (default: all cores)')
    rf.add_argument('--no-progress', action='store_true', help='no progress bar')
    _add_set(rf)
    lim = sub.add_parser('limits', help='the least load-step recovery time robust stability leaves any controller')
    _add_set(lim)
    lim.add_argument('--json', help='write the results as JSON here')
    add_qft_parsers(sub, _add_samples)
    add_pressure_parsers(sub, _add_samples)
    add_rest_parsers(sub, _add_samples)
    add_auto_parsers(sub, _add_samples)
    for name, sp in sub.choices.items():     # --project after the command too (before it: the one above)
        if name != 'auto':
            sp.add_argument('--project', default=argparse.SUPPRESS, metavar='DIR',
                            help='a cylinder project folder (docs/your-cylinder.md)')
    return p


def _add_set(p: argparse.ArgumentParser, help: str = "the parameter set of plant.yaml (default: the file's "
             "parameter_set, 'printed')") -> None:
    p.add_argument('--set', default=None, metavar='NAME', help=help)


def _add_samples(p: argparse.ArgumentParser) -> None:
    p.add_argument('--samples', type=cli_support.integer(1), default=DEFAULT_SAMPLES,
                   help=f'random plants verified besides the grid (default {DEFAULT_SAMPLES})')
    p.add_argument('--sample-seed', type=cli_support.integer(0), default=0, help='seed of the random sample (default 0)')


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    commands = {'verify-paper': cmd_verify_paper, 'verify': cmd_verify, 'table': cmd_table,
                'synthesize': cmd_synthesize, 'report': cmd_report,
                'limits': cmd_limits, 'refine': cmd_refine, **QFT_COMMANDS, **PRESSURE_COMMANDS, **REST_COMMANDS,
                **AUTO_COMMANDS}

    def command() -> int | None:
        if getattr(args, 'set', None) is not None:
            design_config(args).load_plant().with_set(args.set)
        return commands[args.cmd](args)
    return cli_support.run('pneuservo-design', command)


if __name__ == '__main__':
    sys.exit(main())
