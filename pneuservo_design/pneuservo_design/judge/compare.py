"""Table 3's four columns side by side, produced by ``pneuservo-design compare`` (never typed in).

Per case: the paper's standard-QFT column and its hybrid column as printed, and our standard QFT
(``config/controllers/qft_<case>.yaml``), our hybrid (``config/controllers/<case>.yaml``) and our
hybrid with chamber-pressure feedback (``<case>_pressure.yaml``, :mod:`.two_loop`) as verified,
worst case over the case's grid and the same seeded random sample of its box.
"""
from __future__ import annotations

from pneuservo_sim.loop.controller_file import load_controller

from ..design_config import DesignConfig
from ..qft.design import settings_of
from ..specs.rows import OVERSHOOT_NONE_PCT, ROWS, TABLE3_KEYS, beats_rows, row_goal
from .qualify import DEFAULT_SAMPLES, qualify
from .tables import CASES, _mark, bounds_cell, cell, has_pressure_laws

__all__ = ['compare_table']

_LABELS = {key: (label, decimals) for key, label, decimals in ROWS}


def compare_table(design: DesignConfig, *, samples: int = DEFAULT_SAMPLES, seed: int = 0) -> str:
    """Markdown: one row per Table 3 row, four columns per case; ✓/✗ mark ours against the paper's
    column of the same method (times, overshoot and order no higher, margins no lower)."""
    cols: dict[tuple[str, str], tuple[dict, dict | None, str]] = {}
    pressure = has_pressure_laws()
    for case in CASES:
        paper_qft = dict(settings_of(design, case).paper or {})
        paper_hyb = dict(design.case(case).table3)
        q_qft = qualify(design, load_controller(f'qft_{case}'), samples=samples, seed=seed)
        q_hyb = qualify(design, load_controller(case), samples=samples, seed=seed)
        q_p = qualify(design, load_controller(f'{case}_pressure'), samples=samples, seed=seed) if pressure else None
        cols[(case, 'paper QFT')] = (paper_qft, None, '')
        cols[(case, 'our QFT')] = (q_qft.worst, beats_rows(paper_qft, q_qft.worst), bounds_cell(q_qft))
        cols[(case, 'paper hybrid')] = (paper_hyb, None, '')
        cols[(case, 'our hybrid')] = (q_hyb.worst, beats_rows(paper_hyb, q_hyb.worst), bounds_cell(q_hyb))
        if q_p is not None:
            cols[(case, 'our hybrid + P_L')] = (q_p.worst, beats_rows(paper_hyb, q_p.worst), bounds_cell(q_p))
    head = ['row'] + [f'{case}: {who}' for case, who in cols]
    lines = [f'Worst case over the grid and {samples} random plants (seed {seed}); paper columns as printed in '
             f'Table 3, whose "–" overshoot is read as at most {OVERSHOOT_NONE_PCT:g} % in every column. ✓/✗: ours '
             'meets or beats the paper\'s column of the same method' + (
                 '; *our hybrid + P_L* is our hybrid with chamber-pressure feedback (`<case>_pressure.yaml`, both '
                 'loops closed; GM/PM at the position path, order of K), held to the hybrid column' if pressure
                 else '') + '.\n', '| ' + ' | '.join(head) + ' |',
             '|' + '---|' * len(head)]
    for key in TABLE3_KEYS:
        label, f = _LABELS[key]
        cells = [label]
        for vals, beats, _ in cols.values():
            v = vals.get(key)
            if key == 'overshoot_pct' and beats is None and v == 0.0:
                cells.append(f'– (≤ {row_goal(key, v):g})')
                continue
            cells.append(cell(v, f) + (_mark(beats.get(key)) if beats is not None and key in beats else ''))
        lines.append('| ' + ' | '.join(cells) + ' |')
    lines.append('| tracking bounds freq / time | ' + ' | '.join(b for _, _, b in cols.values()) + ' |')
    return '\n'.join(lines) + '\n'

