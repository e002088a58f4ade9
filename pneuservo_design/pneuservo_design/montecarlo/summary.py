"""What a Monte Carlo run says against the specs: yield per row, quantiles, the worst samples.

A *row* is one spec a sample meets or not (:func:`spec_rows`): Table 3's rise time, settling time
and overshoot (the standard-QFT column for a standard QFT design) (Table 3's '-' read as at
most :data:`pneuservo_design.specs.rows.OVERSHOOT_NONE_PCT` %, as in
:func:`pneuservo_design.specs.rows.beats_rows`), the same rows against the case's own ``constraints``, the T_L/T_U
step envelope (``time_tolerance`` of the step), the load recovery of the case's ``load`` block,
no end-stop contact, and stable. A metric that is NaN (never reached, or a diverged sample)
fails its row.

The *goal rows* (:func:`goal_rows`) are what a controller is qualified on: the table's rise time,
settling time and overshoot, the load recovery and at rest at the end. ``yield_goal`` is the
share of the samples that meet all of them (``yield_all_rows`` adds the case's constraints, the
T_L/T_U envelope and the end stops).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypedDict

import numpy as np
from pneuservo_sim.montecarlo.cluster import McResult
from pneuservo_sim.montecarlo.job import METRICS

from pneuservo_sim import numfmt

from ..specs.rows import row_goal

__all__ = ['RowYield', 'McSummary', 'SpecRow', 'spec_rows', 'summarise', 'write_samples_csv', 'read_samples_csv',
           'QUANTILES', 'WORST_N', 'goal_rows', 'meets_rows']

QUANTILES = (0.01, 0.05, 0.5, 0.95, 0.99)
WORST_N = 10


@dataclass(frozen=True)
class SpecRow:
    """``metric <= limit`` (``>=`` for stable), from ``source``."""

    name: str
    metric: str
    limit: float
    source: str
    at_least: bool = False

    def passed(self, values: np.ndarray) -> np.ndarray:
        v = np.asarray(values, float)
        with np.errstate(invalid='ignore'):
            ok = v >= self.limit if self.at_least else v <= self.limit
        return ok & ~np.isnan(v)

    def badness(self, values: np.ndarray) -> np.ndarray:
        """Larger is worse (NaN worst of all), to rank the worst samples of the row."""
        v = np.asarray(values, float)
        return np.where(np.isnan(v), np.inf, -v if self.at_least else v)


def spec_rows(table3: dict[str, float], constraints: dict[str, float], recovery_s: float | None,
              envelope_tolerance_m: float | None, table: str = 'Table 3') -> list[SpecRow]:
    """The rows of a case (module notes); ``table`` names the column ``table3`` comes from."""
    rows = []
    for source, goals in ((table, table3), ('constraints', constraints)):
        for metric in ('rise_time_s', 'settling_time_s', 'overshoot_pct'):
            if metric in goals:
                limit = row_goal(metric, float(goals[metric]))
                rows.append(SpecRow(f'{metric} ({source})', metric, limit, source))
    if envelope_tolerance_m is not None:
        rows.append(SpecRow('inside T_L/T_U', 'envelope_violation_m', envelope_tolerance_m, 'bounds (eqs 27-30)'))
    if recovery_s is not None:
        rows.append(SpecRow('load recovery', 'load_recovery_s', recovery_s, 'design.yaml load'))
    rows.append(SpecRow('no end-stop contact', 'end_stop_fraction', 0.0, 'stroke'))
    rows.append(SpecRow('stable', 'stable', 1.0, 'at rest at the end', at_least=True))
    return rows


def goal_rows(rows: list[SpecRow]) -> list[SpecRow]:
    """The goal rows among ``rows`` (module notes)."""
    return [r for r in rows if r.source not in ('constraints', 'bounds (eqs 27-30)', 'stroke')]


def meets_rows(metrics: np.ndarray, rows: list[SpecRow]) -> np.ndarray:
    """Which samples of ``metrics`` (samples x :data:`METRICS`) meet every row of ``rows``."""
    ok = np.ones(len(metrics), bool)
    for row in rows:
        ok &= row.passed(metrics[:, METRICS.index(row.metric)])
    return ok


# One spec row of a run: the row and its metric, the limit (a bound from below when ``at_least``),
# where the limit comes from, the samples that passed and failed, and the share that passed
# (the functional form: ``yield`` is a keyword).
RowYield = TypedDict('RowYield', {'row': str, 'metric': str, 'limit': float, 'at_least': bool,
                                  'source': str, 'passed': int, 'failed': int, 'yield': float})


class McSummary(TypedDict):
    """What :func:`summarise` returns: the yield of every row, the share of samples meeting every
    row, quantiles (``q01`` .. ``q99``, ``max``, counts of ``nan`` and ``inf``) per metric and the
    worst samples per row (:func:`sample_record`: index, valve model, sub-steps, values, metrics)."""

    rows: list[RowYield]
    yield_all_rows: float
    yield_goal: float
    quantiles: dict[str, dict[str, float | int | None]]
    worst: dict[str, list[dict[str, Any]]]


def sample_record(res: McResult, i: int) -> dict[str, Any]:
    """Sample ``i``: its index, valve model, sub-steps, sampled values and metrics."""
    rec: dict[str, Any] = {'index': int(i), 'valve_model': res.models[i], 'substeps': int(res.substeps[i])}
    rec.update({n: float(v) for n, v in zip(res.names, res.values[i])})
    rec.update({m: numfmt.json_safe(float(v)) for m, v in zip(METRICS, res.metrics[i])})
    return rec


def summarise(res: McResult, rows: list[SpecRow]) -> McSummary:
    """Yield per row, quantiles per metric and the :data:`WORST_N` worst samples per row."""
    n = len(res.models)
    out_rows = []
    worst = {}
    for row in rows:
        v = res.metric(row.metric)
        ok = row.passed(v)
        out_rows.append({'row': row.name, 'metric': row.metric, 'limit': row.limit, 'at_least': row.at_least,
                         'source': row.source, 'passed': int(ok.sum()), 'failed': int(n - ok.sum()),
                         'yield': float(ok.mean()) if n else math.nan})
        order = np.argsort(-row.badness(v), kind='stable')[:WORST_N]
        worst[row.name] = [sample_record(res, int(i)) for i in order]
    quant = {}
    for j, m in enumerate(METRICS):
        v = res.metrics[:, j]
        fin = v[np.isfinite(v)]
        q = {f'q{int(round(100 * p)):02d}': float(np.quantile(fin, p)) for p in QUANTILES} if fin.size else {}
        q.update({'max': float(fin.max()) if fin.size else None, 'nan': int(np.isnan(v).sum()),
                  'inf': int(np.isinf(v).sum())})
        quant[m] = q
    all_ok = meets_rows(res.metrics, rows)
    goal_ok = meets_rows(res.metrics, goal_rows(rows))
    return {'rows': out_rows, 'yield_all_rows': float(all_ok.mean()) if n else math.nan,
            'yield_goal': float(goal_ok.mean()) if n else math.nan, 'quantiles': quant, 'worst': worst}


def write_samples_csv(res: McResult, path: str | Path) -> None:
    """One line per sample: index, valve model, sub-steps, the sampled values, the metrics (SI)."""
    with open(path, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow(['index', 'valve_model', 'substeps', *res.names, *METRICS])
        for i in range(len(res.models)):
            w.writerow([i, res.models[i], int(res.substeps[i]), *(repr(float(v)) for v in res.values[i]),
                        *(repr(float(v)) for v in res.metrics[i])])


def read_samples_csv(path: str | Path) -> tuple[list[str], np.ndarray]:
    """The header and the numeric columns after the valve model (index, sub-steps, values, metrics)."""
    with open(path, newline='') as fh:
        r = csv.reader(fh)
        head = next(r)
        rows = [[float(x) for j, x in enumerate(line) if j != 1] for line in r]
    return [h for j, h in enumerate(head) if j != 1], np.array(rows)
