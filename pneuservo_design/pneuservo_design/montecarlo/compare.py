"""``pneuservo-mc compare A B [--by PARAM]``: two controllers judged on the same cylinders.

Two runs of one case with the same seed, sample count, Monte Carlo ranges and scenario draw the
same cylinders, sample for sample (a pressure law adds only its transducers' errors, from a
sequence of their own: :mod:`pneuservo_sim.montecarlo.sampling`); this is checked on the runs'
``samples.csv`` before anything is compared. Per spec row of run A: each run's yield and how many
cylinders meet it with one controller only. With ``--by PARAM``, the yields again per quantile bin
of that sampled parameter (each bin holds about the same number of cylinders).
"""
from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.errors import ConfigError
from pneuservo_sim.montecarlo.job import METRICS

from .summary import read_samples_csv

__all__ = ['compare_runs', 'SAME_CYLINDER_KEYS']

#: the job fields two runs must share to have drawn the same cylinders
SAME_CYLINDER_KEYS = ('case', 'parameter_set', 'plant_config', 'seed', 'scenario')
_MC_KEYS = ('sampler', 'valve_models', 'ranges')


def _load(d: Path) -> tuple[dict[str, Any], list[str], np.ndarray, list[str]]:
    """A run's summary, the numeric columns of its samples.csv (header, values) and the valve models."""
    path = d / 'summary.json'
    if not path.is_file():
        raise ConfigError(f'{d}: no summary.json (not a pneuservo-mc run folder)')
    summary = json.loads(path.read_text())
    with open(d / 'samples.csv', newline='') as fh:
        models = [line[1] for line in list(csv.reader(fh))[1:]]
    head, values = read_samples_csv(d / 'samples.csv')
    return summary, head, values, models


def _same_cylinders(a: Path, b: Path, sa: dict[str, Any], sb: dict[str, Any], ha: list[str], ra: np.ndarray,
                    hb: list[str], rb: np.ndarray, ma: list[str], mb: list[str]) -> list[str]:
    """The sampled parameters both runs hold; refuses runs that did not draw the same cylinders."""
    ja, jb = sa.get('job') or {}, sb.get('job') or {}
    for key in SAME_CYLINDER_KEYS:
        if ja.get(key) != jb.get(key):
            raise ConfigError(f'{a} and {b}: job {key} differs ({ja.get(key)!r} vs {jb.get(key)!r}); compare needs '
                              'two runs of the same cylinders (same case, seed, set and scenario)')
    for key in _MC_KEYS:
        if (ja.get('montecarlo') or {}).get(key) != (jb.get('montecarlo') or {}).get(key):
            raise ConfigError(f'{a} and {b}: montecarlo.{key} differs; compare needs the same Monte Carlo ranges')
    if len(ra) != len(rb):
        raise ConfigError(f'{a} has {len(ra)} samples, {b} {len(rb)}: compare needs the same samples')
    params = [h for h in ha if h in hb and h not in METRICS and h not in ('index', 'substeps')]
    for h in params:
        if not np.array_equal(ra[:, ha.index(h)], rb[:, hb.index(h)]):
            raise ConfigError(f"{a} and {b}: parameter {h} differs between the runs' samples (not the same cylinders)")
    if ma != mb:
        raise ConfigError(f'{a} and {b}: the valve models of the samples differ (not the same cylinders)')
    return params


def _meets(v: np.ndarray, limit: float, at_least: bool) -> np.ndarray:
    return ~np.isnan(v) & ((v >= limit) if at_least else (v <= limit))


def compare_runs(dir_a: str | Path, dir_b: str | Path, *, by: str | None = None, bins: int = 4,
                 rows: Sequence[str] = ()) -> str:
    """Markdown (module notes); ``rows`` limits the ``--by`` table to those spec rows (default: all)."""
    a, b = Path(dir_a), Path(dir_b)
    sa, ha, ra, ma = _load(a)
    sb, hb, rb, mb = _load(b)
    params = _same_cylinders(a, b, sa, sb, ha, ra, hb, rb, ma, mb)
    name_a, name_b = Path(sa['job']['controller']).stem, Path(sb['job']['controller']).stem
    spec = [r for r in sa['rows'] if r['metric'] in hb]
    unknown = sorted(set(rows) - {r['row'] for r in spec})
    if unknown:
        raise ConfigError(f'--row {unknown}: not a spec row of {a} (expected one of {[r["row"] for r in spec]})')
    met = {}
    for r in spec:
        va, vb = ra[:, ha.index(r['metric'])], rb[:, hb.index(r['metric'])]
        met[r['row']] = (_meets(va, r['limit'], r['at_least']), _meets(vb, r['limit'], r['at_least']))
    n = len(ra)
    # a run from before the stick/slip model had the smooth one
    fa, fb = ((s['job'].get('montecarlo') or {}).get('friction_model', 'smooth') for s in (sa, sb))
    models = f'{fa} friction' if fa == fb else f'{name_a} with {fa} friction, {name_b} with {fb} friction'
    out = [f'**{name_a}** against **{name_b}** on the same {n} cylinders (case {sa["job"]["case"]}, seed '
           f'{sa["job"]["seed"]}, {models}; the spec rows of {name_a}).\n',
           f'| row | limit | {name_a} yield | {name_b} yield | met by {name_a} only | met by {name_b} only |',
           '|---|---|---|---|---|---|']
    for r in spec:
        x, y = met[r['row']]
        op = '≥' if r['at_least'] else '≤'
        out.append(f'| {r["row"]} | {op} {r["limit"]:g} | {100 * x.mean():.2f} % | {100 * y.mean():.2f} % | '
                   f'{int(np.sum(x & ~y))} | {int(np.sum(y & ~x))} |')
    if by is None:
        return '\n'.join(out) + '\n'
    if by not in params:
        raise ConfigError(f'--by {by!r}: not a sampled parameter of both runs (expected one of {params})')
    v = ra[:, ha.index(by)]
    edges = np.unique(np.quantile(v, np.linspace(0.0, 1.0, bins + 1)))
    chosen = [r for r in spec if not rows or r['row'] in rows]
    out += ['', f'Yields by {by} ({len(edges) - 1} bins of about equal count), {name_a} / {name_b}:\n',
            f'| {by} | cylinders | ' + ' | '.join(r['row'] for r in chosen) + ' |',
            '|' + '---|' * (len(chosen) + 2)]
    for i, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
        inside = (v >= lo) & ((v <= hi) if i == len(edges) - 2 else (v < hi))
        cells = [f'{100 * met[r["row"]][0][inside].mean():.1f} / {100 * met[r["row"]][1][inside].mean():.1f} %'
                 for r in chosen]
        close = ']' if i == len(edges) - 2 else ')'
        out.append(f'| [{lo:.3g}, {hi:.3g}{close} | {int(inside.sum())} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(out) + '\n'
