"""``pneuservo-design``: verify the paper, synthesise controllers, write reports.

``pneuservo-design verify-paper [--json OUT]``
``pneuservo-design synthesize --case small|wide [--seed N] [--out FILE] [--json OUT] [--iterations N] [--refine] ...``
``pneuservo-design report --controller FILE --out DIR``

Exit codes: 0 success, 2 bad input (config, controller file, arguments), 3 synthesis failed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any, Sequence

import control

from .controller_io import load_controller
from .design_config import DesignCase, load_design_config
from .errors import ControllerConfigError, DesignConfigError, FitError, SynthesisError
from .pipeline import (beats_table3, controller_document, design_case, keeps_everything, refined_candidates,
                       tradeoff, write_controller)
from .qft import bound_dc_report
from .verify import verify
from .weights import printed_wm_check

__all__ = ['main', 'ROWS', 'compare_rows']

# Table 3 rows: key, label, better-is ('min' = smaller is better)
ROWS = (('rise_time_s', 'Rise time 0-90 % (s)', 'min'), ('settling_time_s', 'Settling time 2 % (s)', 'min'),
        ('overshoot_pct', 'Overshoot (%)', 'min'), ('gm_db', 'GM (dB)', 'max'), ('pm_deg', 'PM (deg)', 'max'),
        ('order', 'Controller order', 'min'))

_WHY = {
    'rise_time_s': 'Table 3 gives one value per case (evidently the nominal plant); the grid adds a 2.25x spread '
                   'of the loop gain RTK/(A P_i) (P_i 2-4 bar, K 3.2-3.6e-3)',
    'settling_time_s': 'lightly damped members of the grid ring or creep outside the 2 % band longer',
    'overshoot_pct': 'high-gain members of the grid overshoot where the nominal hardly does',
    'gm_db': 'Table 3 is nominal; the worst member has its lightly damped resonance nearer the crossover',
    'pm_deg': 'Table 3 is nominal; higher-gain members cross over later, with more phase lag',
    'order': 'the same controller on every plant',
}


def _worst_plant(ctx: DesignCase, per: dict[str, Any], key: str) -> str:
    import numpy as np
    vals = np.asarray(per.get(key, []), float)[1:]
    if key == 'order' or vals.size == 0:
        return ''
    if key in ('gm_db', 'pm_deg'):
        i = int(np.nanargmin(vals))
    else:
        i = int(np.argmax(np.where(np.isnan(vals), np.inf, vals)))
    p = ctx.plants.params[i + 1]
    return (f'; worst plant: M {p.load_mass:.3g} kg, P_i {p.chamber_pressure / 1e5:.3g} bar, '
            f'V_o {p.volume_mid * 1e4:.3g}e-4 m^3, f {p.viscous_friction:.3g} N.s/m, K {p.valve_gain * 1e3:.3g}e-3')


def compare_rows(table3: dict[str, float], result: dict[str, Any]) -> list[dict[str, Any]]:
    """Row-by-row Table 3 vs computed nominal and worst case; ``beats`` judges the worst case."""
    out = []
    beats = beats_table3(table3, result['worst'])
    for key, label, _ in ROWS:
        out.append({'row': key, 'label': label, 'paper': table3.get(key), 'nominal': result['nominal'].get(key),
                    'worst': result['worst'].get(key), 'beats': beats.get(key)})
    return out


def _fmt(v: Any) -> str:
    if v is None:
        return '-'
    if isinstance(v, bool):
        return 'yes' if v else 'no'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return 'not reached'
        if math.isinf(v):
            return 'inf' if v > 0 else '-inf'
        return f'{v:.3f}' if abs(v) < 100 else f'{v:.1f}'
    return str(v)


def _table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ['  '.join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    lines.insert(1, '  '.join('-' * w for w in widths))
    return '\n'.join(lines)


def _summary_json(v: dict[str, Any]) -> dict[str, Any]:
    return {k: v[k] for k in ('nominal', 'worst', 'plants', 'stable', 'unstable_plants', 'robust_stability', 'bounds',
                              'qft_constraint')}


def _json_default(o: Any) -> Any:
    if hasattr(o, 'tolist'):                    # numpy scalars and arrays
        return o.tolist()
    raise TypeError(f'not JSON serialisable: {type(o).__name__}')


def _dump(path: str, doc: Any) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(_finite(doc), indent=2, default=_json_default) + '\n')


def _finite(o: Any) -> Any:
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None if math.isnan(o) else (1e308 if o > 0 else -1e308)
    return o


def cmd_verify_paper(args: argparse.Namespace) -> int:
    design = load_design_config(args.design)
    out: dict[str, Any] = {}
    for case in ('small', 'wide'):
        ctx = DesignCase(design, design.case(case))
        spec = load_controller(f'paper_{case}')
        v = verify(ctx, control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den))
        rows = compare_rows(dict(ctx.case.table3), v)
        wm = printed_wm_check(case)
        out[case] = {**_summary_json(v), 'rows': rows, 'bound_dc_gains': bound_dc_report(ctx.case.bounds_raw),
                     'printed_wm': {k: wm[k] for k in ('eq', 'poles', 'zeros', 'stable', 'minimum_phase')}}
        print(f'\n== {case} load range ({v["plants"]} plants of the grid + nominal), controller {spec.path}')
        table = [['row', 'Table 3', 'nominal', 'worst case', 'worst beats/meets Table 3', 'why they differ']]
        for r in rows:
            table.append([r['label'], _fmt(r['paper']), _fmt(r['nominal']), _fmt(r['worst']), _fmt(r['beats']),
                          _WHY[r['row']] + _worst_plant(ctx, v['per_plant'], r['row'])])
        print(_table(table))
        b = v['bounds']
        print(f'tracking bounds, frequency domain: {"met" if b["freq_ok"] else "NOT met"} '
              f'(worst {b["freq_worst_db"]:+.2f} dB at {b["freq_worst_at_rad_s"]:.3g} rad/s, '
              f'{b["freq_failing_plants"]} plants outside)')
        print(f'tracking bounds, time domain:      {"met" if b["time_ok"] else "NOT met"} '
              f'(worst {100 * b["time_worst"]:+.1f} % of the step at t = {b["time_worst_at_s"]:.3f} s, '
              f'{b["time_failing_plants"]} plants outside)')
        q = v['qft_constraint']
        print(f'QFT constraint (31), {q["form"]} form: {"holds" if q["ok"] else "violated"} (worst {q["worst"]:+.3g})')
        rs = v['robust_stability']
        print(f'robust stability ||W_m T||_inf = {rs["wm_t_inf"]:.3g} with the fitted W_m (certificate '
              f'{rs["wm"]["certificate"]:.3g} >= 0): {"certified" if rs["certified"] else "NOT certified"}')
        print(f'printed W_m (eq {wm["eq"]}): stable {_fmt(wm["stable"])}, minimum phase {_fmt(wm["minimum_phase"])}; '
              'not used (see uncertainty_weight.py)')
        dcs = out[case]['bound_dc_gains']
        print('bound DC gains (used / as printed): ' + ', '.join(
            f'{k} (eq {d["eq"]}) {d["used"]:.4f} / {d["printed"]:.4f}' for k, d in dcs.items()))
    if args.json:
        _dump(args.json, out)
    return 0


def cmd_synthesize(args: argparse.Namespace) -> int:
    design = load_design_config(args.design)
    ctx_case = design.case(args.case)
    res = design_case(design, args.case, seed=args.seed, swarm=args.swarm, iterations=args.iterations,
                      method=args.method, workers=args.workers, progress=not args.no_progress)
    plant_cfg = DesignCase(design, ctx_case).plant_config
    cands = tradeoff(design, args.case, res, limit=args.tradeoff)
    adopted = None
    if args.refine:
        refined = refined_candidates(design, args.case, res, workers=args.workers, progress=not args.no_progress)
        cands[1:1] = refined
        chosen = {**cands[0], 'robust_stability': res.verification['robust_stability']}
        if keeps_everything(chosen, refined[0]):
            adopted = refined[0]
    doc = controller_document(res, plant_cfg.nominal.sensor_gain, adopted)
    if adopted is not None:
        cands[0]['label'] = 'H-infinity design (refined below)'
        adopted['label'] += ' (chosen)'
    doc['design']['tradeoff'] = [{'label': c['label'], 'worst': c['worst'], 'beats': c['beats'],
                                  'bounds': {'freq_ok': c['bounds']['freq_ok'], 'time_ok': c['bounds']['time_ok']},
                                  'weights': c['weights'], 'K': c['K'], 'F': c['F'],
                                  **({'hard_goals': c['hard_goals']} if 'hard_goals' in c else {})} for c in cands]
    out = args.out or f'config/controllers/{args.case}.yaml'
    write_controller(out, doc)
    v = res.verification if adopted is None else adopted['verification']
    rows = compare_rows(dict(ctx_case.table3), v)
    print(f'\n{args.case}: gamma = {res.candidate.gamma:.4f}, K order {res.candidate.k_full.nstates} -> '
          f'{v["nominal"]["order"]}, {res.pso.evaluations} evaluations; written {out}')
    table = [['row', 'Table 3', 'nominal', 'worst case', 'beats']]
    table += [[r['label'], _fmt(r['paper']), _fmt(r['nominal']), _fmt(r['worst']), _fmt(r['beats'])] for r in rows]
    print(_table(table))
    b = v['bounds']
    print(f'bounds: frequency {"met" if b["freq_ok"] else "NOT met"} ({b["freq_worst_db"]:+.3f} dB), time '
          f'{"met" if b["time_ok"] else "NOT met"} ({100 * b["time_worst"]:+.2f} %); robust stability '
          f'||W_m T|| = {v["robust_stability"]["wm_t_inf"]:.3f}')
    print('\ntrade-off between candidate designs (worst case over the grid):')
    tt = [['candidate'] + [lab for _, lab, _ in ROWS] + ['bounds f/t', 'rows beaten']]
    for c in cands:
        tt.append([c['label']] + [_fmt(c['worst'].get(k)) for k, _, _ in ROWS]
                  + [f'{_fmt(c["bounds"]["freq_ok"])}/{_fmt(c["bounds"]["time_ok"])}',
                     f'{sum(1 for r in c["beats"].values() if r)}/{len(ROWS)}'])
    print(_table(tt))
    if args.json:
        _dump(args.json, {args.case: {**_summary_json(v), 'rows': rows, 'tradeoff': doc['design']['tradeoff']}})
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from .report import write_report
    spec = load_controller(args.controller)
    design = load_design_config(args.design)
    path = write_report(spec, design, Path(args.out))
    print(f'report written: {path}')
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog='pneuservo-design', description=__doc__.split('\n')[0])
    p.add_argument('--design', default=None, help='design settings (default config/design.yaml)')
    sub = p.add_subparsers(dest='cmd', required=True)
    v = sub.add_parser('verify-paper', help="verify the paper's controllers (eqs 36-39) on the whole grid")
    v.add_argument('--json', help='write the results as JSON here')
    s = sub.add_parser('synthesize', help='PSO-tuned H-infinity/QFT design of one case')
    s.add_argument('--case', required=True, choices=('small', 'wide'))
    s.add_argument('--seed', type=int, default=None)
    s.add_argument('--out', help='controller YAML (default config/controllers/<case>.yaml)')
    s.add_argument('--json', help='write the verification JSON here')
    s.add_argument('--iterations', type=int, default=None, help='PSO iterations (default: design.yaml)')
    s.add_argument('--swarm', type=int, default=None, help='PSO swarm size (default: design.yaml)')
    s.add_argument('--method', choices=('constricted', 'paper'), default=None)
    s.add_argument('--workers', type=int, default=None, help='parallel processes (default: all cores)')
    s.add_argument('--tradeoff', type=int, default=3, help='extra candidate designs in the trade-off table')
    s.add_argument('--refine', action='store_true',
                   help='add two fixed-order refinements to the trade-off and adopt the first if it keeps every row, '
                        'bound and certificate the H-infinity design has (pso.refine settings)')
    s.add_argument('--no-progress', action='store_true', help='no progress bar')
    r = sub.add_parser('report', help='plots and a markdown report for a controller file')
    r.add_argument('--controller', required=True)
    r.add_argument('--out', required=True)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    for name in ('iterations', 'swarm', 'workers'):
        val = getattr(args, name, None)
        if val is not None and val < 1:
            print(f'pneuservo-design: error: --{name} {val}: expected an integer >= 1', file=sys.stderr)
            return 2
    try:
        return {'verify-paper': cmd_verify_paper, 'synthesize': cmd_synthesize, 'report': cmd_report}[args.cmd](args)
    except (DesignConfigError, ControllerConfigError) as exc:
        print(f'pneuservo-design: error: {exc}', file=sys.stderr)
        return 2
    except (SynthesisError, FitError) as exc:
        print(f'pneuservo-design: {exc}', file=sys.stderr)
        return 3


if __name__ == '__main__':
    sys.exit(main())
