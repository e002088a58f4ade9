"""What ``pneuservo-design`` prints and writes: Table 3 compared row by row, text tables, a
controller's qualification as text, JSON with non-finite values made explicit."""
from __future__ import annotations

import math
from typing import Any

from pneuservo_sim.loop.controller_file import ControllerSpec

from pneuservo_sim import cli_support, numfmt

from ..judge.qualify import Qualification
from ..judge.two_loop import TwoLoopQualification
from ..specs.rows import ROWS, rows_name
from ..specs.rows import beats_rows as beats_table3
from ..timeresp import STEADY_ERROR_FLOOR_M

__all__ = ['ROWS', 'compare_rows', 'fmt', 'text_table', 'summary_json', 'dump_json', 'print_qualification',
           'position_law']




def compare_rows(table3: dict[str, float], result: dict[str, Any]) -> list[dict[str, Any]]:
    """Row-by-row Table 3 vs computed nominal and worst case; ``beats`` judges the worst case."""
    out = []
    beats = beats_table3(table3, result['worst'])
    for key, label, _ in ROWS:
        out.append({'row': key, 'label': label, 'paper': table3.get(key), 'nominal': result['nominal'].get(key),
                    'worst': result['worst'].get(key), 'beats': beats.get(key)})
    return out


def fmt(v: Any) -> str:
    """A value for a text table: yes/no, 3 decimals (1 from 100 on), the spellings of
    :mod:`pneuservo_sim.numfmt` for no value, NaN and infinities."""
    if isinstance(v, bool):
        return 'yes' if v else 'no'
    if isinstance(v, float) and math.isfinite(v):
        return numfmt.fixed(v, 3 if abs(v) < 100 else 1)
    return numfmt.fixed(v, 3) if v is None or isinstance(v, (int, float)) else str(v)


def text_table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ['  '.join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    lines.insert(1, '  '.join('-' * w for w in widths))
    return '\n'.join(lines)


def summary_json(v: dict[str, Any]) -> dict[str, Any]:
    return {k: v[k] for k in ('nominal', 'worst', 'plants', 'stable', 'unstable_plants', 'robust_stability', 'bounds',
                              'qft_constraint')}


def dump_json(path: str, doc: Any) -> None:
    """``doc`` to ``path`` (:func:`pneuservo_sim.cli_support.write_json`: atomic, numfmt's spellings)."""
    cli_support.write_json(path, doc)


def _row_value(key: str, v: Any) -> str:
    if key == 'load_steady_error_m' and v is not None and math.isfinite(v):
        return numfmt.fixed(1e3 * v, 4, floor=1e3 * STEADY_ERROR_FLOOR_M)
    if key == 'load_peak_m':
        return fmt(v) if v is None or not math.isfinite(v) else numfmt.fixed(1e3 * v, 3)
    return fmt(v)


def _print_two_loop(q: TwoLoopQualification, table3: dict[str, float], title: str) -> None:
    """A pressure-feedback law's judgement as text (both loops closed: judge/two_loop.py)."""
    c = q.certificate
    print(f'\n== {title}: {q.case} case, parameter set {q.parameter_set!r}, both loops closed: {c.plants} plants '
          f'(grid + {c.samples} random, seed {c.seed}) at transducer gain errors {list(c.gain_errors)}')
    rows = [['row', rows_name(q.case), 'worst', 'beats/meets']]
    for key, label, _ in ROWS:
        rows.append([label + (' (position path)' if key in ('gm_db', 'pm_deg') else ''), fmt(table3.get(key)),
                     fmt(q.worst.get(key)), fmt(q.beats.get(key))])
    m = q.settings.margins
    rows.append(['GM at the pressure loop (dB)', f'>= {m["pressure_gm_db"]:g}', fmt(q.worst['pressure_gm_db']),
                 fmt(q.worst['pressure_gm_db'] >= m['pressure_gm_db'])])
    rows.append(['PM at the pressure loop (deg)', f'>= {m["pressure_pm_deg"]:g}', fmt(q.worst['pressure_pm_deg']),
                 fmt(q.worst['pressure_pm_deg'] >= m['pressure_pm_deg'])])
    print(text_table(rows))
    fb, tb, time_ok = q.tracking_excess
    print(f'bounds frequency {"met" if fb <= 1e-9 else "NOT met"} ({fb:+.3f} dB), time {"met" if time_ok else "NOT met"} '
          f'({100 * tb:+.2f} % of the step); stable with both loops\' margins: '
          f'{"certified" if q.robust else "NOT certified"}; certificate: '
          f'{"certified" if c.certified else "NOT certified: " + "; ".join(c.misses)}; orders K {int(q.worst["order"])}, '
          f'H {q.h_order}')


def print_qualification(q: Qualification | TwoLoopQualification, table3: dict[str, float], title: str) -> None:
    """The verification of one controller as text: Table 3's rows, bounds, robust stability, load."""
    if isinstance(q, TwoLoopQualification):
        _print_two_loop(q, table3, title)
        _print_load_and_nonlinear(q, q.settings.force_n, q.settings.band_m, q.settings.recovery_s)
        return
    g, smp = q.grid, q.sample
    print(f'\n== {title}: {q.case} case, parameter set {q.parameter_set!r}: grid of {g["plants"]} plants'
          + (f' + random sample of {smp["plants"]} (seed {q.seed})' if smp else ''))
    head = ['row', rows_name(q.case), 'nominal', 'worst: grid'] + (['worst: sample'] if smp else []) + ['beats/meets']
    rows = [head]
    for key, label, _ in ROWS:
        rows.append([label, fmt(table3.get(key)), fmt(g['nominal'].get(key)), fmt(g['worst'].get(key))]
                    + ([fmt(smp['worst'].get(key))] if smp else []) + [fmt(q.beats.get(key))])
    print(text_table(rows))
    for name, v in (('grid', g), ('sample', smp)):
        if v is None:
            continue
        b, rs = v['bounds'], v['robust_stability']
        print(f'{name:6s}: bounds frequency {"met" if b["freq_ok"] else "NOT met"} ({b["freq_worst_db"]:+.3f} dB, '
              f'{b["freq_failing_plants"]} plants outside), time {"met" if b["time_ok"] else "NOT met"} '
              f'({100 * b["time_worst"]:+.2f} % of the step, {b["time_failing_plants"]} plants outside); '
              f'W_m bounds the plants: {fmt(rs["wm_bounds_plants"])} (margin {rs["wm_margin_here"]:+.3g}), '
              f'||W_m T0|| = {rs["wm_t_inf"]:.3f}: robust stability {"certified" if rs["certified"] else "NOT certified"}')
    ls = g['load_step']
    _print_load_and_nonlinear(q, ls['force_n'], ls['band_m'], ls['recovery_goal_s'])


def _print_load_and_nonlinear(q: Qualification | TwoLoopQualification, force_n: float, band_m: float,
                              goal_s: float) -> None:
    w = q.worst
    print(f'load step {force_n:g} N: peak {1e3 * w["load_peak_m"]:.3f} mm, back within {1e3 * band_m:g} mm '
          f'after {fmt(w["load_recovery_s"])} s (goal {goal_s:g} s), steady-state error '
          f'{numfmt.sig(w["load_steady_error_m"], 2, floor=STEADY_ERROR_FLOOR_M)} m: '
          f'{"met" if q.load_ok else "NOT met"}')
    for model, r in q.nonlinear.items():
        nw = r.worst
        lin = {k: w.get(k) for k in nw}
        print(f'nonlinear, {model} valve, {len(r.params)} plants (box corners + worst linear plants):')
        tt = [['row', 'linear worst', 'nonlinear worst', 'differ by']]
        for key in nw:
            a_, b_ = lin.get(key), nw[key]
            diff = '-'
            if isinstance(a_, float) and math.isfinite(a_) and math.isfinite(b_) and abs(a_) > 1e-12:
                diff = f'{100 * (b_ - a_) / abs(a_):+.0f} %'
            tt.append([key, _row_value(key, a_), _row_value(key, b_), diff])
        print(text_table(tt))


def position_law(spec: ControllerSpec, command: str) -> ControllerSpec:
    """``spec``, refused (ValueError: exit 2) if it carries pressure feedback, which ``command``
    does not model."""
    if spec.uses_pressure:
        raise ValueError(f'{spec.path}: a law with chamber-pressure feedback; {command} works on a position law: run it '
                         f'on the base law (design.yaml cases.{spec.case}.pressure.base), then pneuservo-design '
                         f'pressure --case {spec.case}; verify, table and compare judge this file with both loops '
                         'closed')
    return spec
