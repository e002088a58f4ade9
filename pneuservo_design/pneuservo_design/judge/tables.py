"""The README's verification tables, produced by ``pneuservo-design table`` (never typed in).

Worst case over the grid and the random sample together, the paper's controllers against the
committed ones (the position laws and the same laws with chamber-pressure feedback,
:mod:`.two_loop`), on every parameter set of plant.yaml; then the committed controllers on the
nonlinear plant with both valve models, next to their linear worst case.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from pneuservo_sim.files import named_config
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.plant_config import load_plant_config

from pneuservo_sim import numfmt

from ..design_config import DesignConfig
from ..specs.rows import PAPER_CASES, ROWS
from ..timeresp import STEADY_ERROR_FLOOR_M
from .qualify import DEFAULT_SAMPLES, Qualification, qualify
from .two_loop import TwoLoopQualification

__all__ = ['readme_tables', 'bounds_cell', 'cell', 'CASES', 'COLUMNS', 'has_pressure_laws']

CASES = PAPER_CASES         # the tables are the paper's project's

#: The load-step rows: key, label, scale to the printed unit, decimals, floor (printed unit). The
#: steady-state error is 0 to the accuracy of the final-value solve (STEADY_ERROR_FLOOR_M).
_LOAD = (('load_peak_m', 'load step: peak (mm)', 1e3, 2, None),
         ('load_recovery_s', 'load step: back within 0.2 mm (s)', 1.0, 3, None),
         ('load_steady_error_m', 'load step: steady-state error (mm)', 1e3, 4, 1e3 * STEADY_ERROR_FLOOR_M))


_FLOOR_NOTE = (f'A steady-state error below {numfmt.power(STEADY_ERROR_FLOOR_M)} m, the accuracy of the exact '
               f'final-value solve, prints as {numfmt.below(1e3 * STEADY_ERROR_FLOOR_M)} mm: zero to the accuracy of '
               'the computation.')


_PRESSURE_NOTE = ('**ours + P_L**: the same K and F with chamber-pressure feedback H on P_a − P_b '
                  '(`config/controllers/<case>_pressure.yaml`), judged with both loops closed at every transducer '
                  'gain error of design.yaml (GM/PM: at the position path; order: of K).')


def cell(v: Any, decimals: int, floor: float | None = None) -> str:
    """One figure of a table (:func:`pneuservo_sim.numfmt.fixed`; NaN: a time never reached)."""
    return numfmt.fixed(v, decimals, floor=floor)


def _mark(ok: bool | None) -> str:
    return '' if ok is None else (' ✓' if ok else ' ✗')


def _t3(key: str, table3: dict[str, float]) -> str:
    v = table3.get(key)
    if key == 'overshoot_pct' and v == 0.0:
        return '– (≤ 0.1)'
    return cell(v, dict((k, d) for k, _, d in ROWS)[key])


def bounds_cell(q: Qualification | TwoLoopQualification) -> str:
    """The tracking-bound check of a qualification over grid and sample: ``freq / time``, each
    ``met`` or how far outside (dB, % of the step)."""
    fb, tb, time_ok = q.tracking_excess
    freq = 'met' if fb <= 1e-9 else (f'+{fb:.2f} dB' if fb >= 0.01 else f'+{numfmt.sig(fb, 1)} dB')
    time = 'met' if time_ok else f'+{100 * tb:.2f} %'
    return f'{freq} / {time}'


def _checks(q: Qualification | TwoLoopQualification) -> dict[str, str]:
    if isinstance(q, TwoLoopQualification):
        w = q.worst
        return {'bounds': bounds_cell(q) + _mark(q.bounds_ok), 'robust': 'two-loop margins' + _mark(q.robust),
                'pressure': f'{cell(w["pressure_gm_db"], 2)} / {cell(w["pressure_pm_deg"], 1)} / {q.h_order}'
                            + _mark(q.pressure_margins_ok)}
    rs = q.grid['robust_stability']
    return {'bounds': bounds_cell(q) + _mark(q.bounds_ok),
            'robust': f'{rs["wm_t_inf"]:.3f}' + _mark(q.robust), 'pressure': ''}


#: the columns of a case after Table 3's: who, and the controller file (``{case}`` filled in); the
#: pressure column only where every case has its ``<case>_pressure.yaml``
COLUMNS = (('paper', 'paper_{case}'), ('**ours**', '{case}'), ('**ours + P_L**', '{case}_pressure'))


def has_pressure_laws() -> bool:
    """Whether every case has a committed pressure-feedback law (``config/controllers/<case>_pressure.yaml``)."""
    return all(named_config(f'{case}_pressure', 'controllers') is not None for case in CASES)


def _columns() -> tuple[tuple[str, str], ...]:
    return COLUMNS if has_pressure_laws() else COLUMNS[:2]


def _pressure_goal(design: DesignConfig, case: str) -> str:
    s = design.case(case).pressure
    if s is None:
        return ''
    return f'≥ {s.margins["pressure_gm_db"]:g} / ≥ {s.margins["pressure_pm_deg"]:g} / –'


def _set_table(quals: dict[tuple[str, str], Qualification | TwoLoopQualification],
               design: DesignConfig) -> list[str]:
    head = ['row']
    for case in CASES:
        head += [f'{case}: Table 3'] + [who for who, _ in _columns()]
    whos = [who for who, _ in _columns()]
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for key, label, decimals in ROWS:
        cells = [label]
        for case in CASES:
            t3 = dict(design.case(case).table3)
            cells.append(_t3(key, t3))
            for who in whos:
                q = quals[(case, who)]
                cells.append(cell(q.worst.get(key), decimals) + _mark(q.beats.get(key)))
        lines.append('| ' + ' | '.join(cells) + ' |')
    parts = (('pressure loop GM (dB) / PM (deg) / order of H', 'pressure'),) if len(whos) > 2 else ()
    for label, part in parts + (('tracking bounds freq / time', 'bounds'),
                        ('robust stability: ‖W_m T₀‖∞, or both loops\' margins', 'robust')):
        cells = [label]
        for case in CASES:
            cells.append(_pressure_goal(design, case) if part == 'pressure' else '')
            cells += [_checks(quals[(case, who)])[part] for who in whos]
        lines.append('| ' + ' | '.join(cells) + ' |')
    for key, label, scale, decimals, floor in _LOAD:
        cells = [label]
        for case in CASES:
            goal = design.case(case).load
            cells.append(f'≤ {goal.recovery_s:g}' if key == 'load_recovery_s' else ('0' if 'steady' in key else ''))
            for who in whos:
                q = quals[(case, who)]
                v = q.worst[key]
                ok = None
                if key == 'load_recovery_s':
                    ok = v <= goal.recovery_s
                elif key == 'load_steady_error_m':
                    ok = v <= STEADY_ERROR_FLOOR_M
                cells.append(cell(v * scale if math.isfinite(v) else v, decimals, floor) + _mark(ok))
        lines.append('| ' + ' | '.join(cells) + ' |')
    return lines


def readme_tables(design: DesignConfig, *, samples: int = DEFAULT_SAMPLES, seed: int = 0,
                  nonlinear: bool = True) -> str:
    """Markdown: one table per parameter set (default first), then the nonlinear confirmation."""
    cfg = load_plant_config()
    sets = [cfg.parameter_set] + sorted(n for n in cfg.parameter_sets if n != cfg.parameter_set)
    out = []
    ours_default: dict[str, Qualification | TwoLoopQualification] = {}
    for set_name in sets:
        d = dataclasses.replace(design, parameter_set=set_name)
        quals: dict[tuple[str, str], Qualification | TwoLoopQualification] = {}
        for case in CASES:
            for who, name in _columns():
                quals[(case, who)] = qualify(d, load_controller(name.format(case=case)), samples=samples, seed=seed,
                                             nonlinear=nonlinear and who != 'paper' and set_name == sets[0])
        n = {case: (quals[(case, '**ours**')].grid['plants'], samples) for case in CASES}
        out.append(f'Parameter set `{set_name}`{" (default)" if set_name == sets[0] else ""}: worst case over the '
                   f'grid and {samples} random plants (seed {seed}); grid {n["small"][0]} (small) / {n["wide"][0]} '
                   f'(wide) plants. ✓/✗: meets or beats Table 3 (and the goal). '
                   f'{_PRESSURE_NOTE + " " if has_pressure_laws() else ""}{_FLOOR_NOTE}\n')
        out += _set_table(quals, d)
        out.append('')
        if set_name == sets[0]:
            ours_default = {name.format(case=case): quals[(case, who)] for case in CASES
                            for who, name in _columns() if who != 'paper'}
    if nonlinear:
        out.append('Committed controllers on the nonlinear plant (10 mm step, then the 100 N load step for the '
                   "case's horizon, 3 s / 6 s), box corners plus the worst linear plants of each row, against their "
                   'linear worst case (whose last column is the exact final value; the nonlinear one is the mean '
                   f'error over the last 5 % of the run). {_FLOOR_NOTE}\n')
        head = ['controller', 'valve', 'plants', 'rise (s)', 'settling (s)', 'overshoot (%)', 'load peak (mm)',
                'load back within 0.2 mm (s)', 'error at the end (mm)']
        out += ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
        for name, q in ours_default.items():
            rows = [('linear model', q.plants, q.worst)]
            rows += [(f'nonlinear, {m}', len(r.params), r.worst) for m, r in q.nonlinear.items()]
            for label, count, w in rows:
                cells = [name, label, str(count), cell(w['rise_time_s'], 3), cell(w['settling_time_s'], 3),
                         cell(w['overshoot_pct'], 2), cell(1e3 * w['load_peak_m'], 2), cell(w['load_recovery_s'], 3),
                         numfmt.sig(1e3 * abs(w['load_steady_error_m']), 2, floor=1e3 * STEADY_ERROR_FLOOR_M)]
                out.append('| ' + ' | '.join(cells) + ' |')
        out.append('')
    return '\n'.join(out)
