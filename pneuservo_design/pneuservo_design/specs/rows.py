"""The rows a design answers to (Table 3's for the paper, a project's specs.yaml for a cylinder of
yours), defined once, and how a worst case is held against them (no python-control: the Monte
Carlo summary and the tables read these without loading the synthesis stack).

A row is met when the worst case over the set is no worse than the printed figure: times,
overshoot and order no higher, the margins (:data:`WORST_IS_MIN`) no lower. Table 3 prints ``–``
for an overshoot it does not give; it is read as no overshoot, at most :data:`OVERSHOOT_NONE_PCT`
%, in every column alike. A time never reached (NaN) meets no row.
"""
from __future__ import annotations

import math

__all__ = ['ROWS', 'PAPER_CASES', 'rows_name', 'TABLE3_KEYS', 'WORST_IS_MAX', 'WORST_IS_MIN',
           'OVERSHOOT_NONE_PCT', 'row_goal', 'beats_rows', 'combine_worst']

#: the rows: key, label, decimals. Times are exact samples of the step response at 1 ms,
#: interpolated (ms resolution: 3 decimals); overshoot in % to 0.01; margins to 0.01 dB and 0.1 deg,
#: as the paper prints them.
ROWS = (('rise_time_s', 'rise time 0–90 % (s)', 3), ('settling_time_s', 'settling 2 % (s)', 3),
        ('overshoot_pct', 'overshoot (%)', 2), ('gm_db', 'GM (dB)', 2), ('pm_deg', 'PM (deg)', 1),
        ('order', 'order', 0))
TABLE3_KEYS = tuple(key for key, _, _ in ROWS)
#: the paper's design cases, whose rows are Table 3's
PAPER_CASES = ('small', 'wide')


def rows_name(case: str) -> str:
    """What a case's rows are called in tables and messages: ``Table 3`` for the paper's cases,
    ``spec`` for a project's own."""
    return 'Table 3' if case in PAPER_CASES else 'spec'
WORST_IS_MAX = ('rise_time_s', 'rise_time_10_90_s', 'settling_time_s', 'overshoot_pct', 'peak_s', 'peak_t',
                'wm_t_inf', 'wp_s_inf', 'wu_ks_inf', 'load_peak_m', 'load_recovery_s', 'load_steady_error_m')
WORST_IS_MIN = ('gm_db', 'pm_deg')
OVERSHOOT_NONE_PCT = 0.1


def row_goal(key: str, printed: float) -> float:
    """The figure a worst case is held to for the printed value of row ``key`` (``–`` overshoot,
    stored as 0: :data:`OVERSHOOT_NONE_PCT`)."""
    return OVERSHOOT_NONE_PCT if key == 'overshoot_pct' and printed == 0.0 else printed


def beats_rows(table3: dict[str, float], worst: dict[str, float]) -> dict[str, bool]:
    """Per Table 3 row present in both: does ``worst`` meet or beat it (module notes)?"""
    out = {}
    for key in TABLE3_KEYS:
        if key not in table3 or key not in worst:
            continue
        w, goal = worst[key], row_goal(key, table3[key])
        if isinstance(w, float) and math.isnan(w):
            out[key] = False
        else:
            out[key] = bool(w >= goal) if key in WORST_IS_MIN else bool(w <= goal)
    return out


def combine_worst(a: dict[str, float], b: dict[str, float],
                  minimised: tuple[str, ...] = WORST_IS_MIN) -> dict[str, float]:
    """Worst case of two worst-case dicts: for the keys of ``minimised`` (margins) the smaller, for
    the rest the larger, NaN winning; a key missing from ``b`` keeps ``a``'s value."""
    out = {}
    for key, x in a.items():
        y = b.get(key, x)
        if key in minimised:
            out[key] = min(x, y)
        else:
            out[key] = math.nan if math.isnan(x) or math.isnan(y) else max(x, y)
    return out
