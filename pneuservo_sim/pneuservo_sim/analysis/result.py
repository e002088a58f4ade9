"""The result of a run's analysis, typed, and its markdown.

:class:`RunMetrics` is what :func:`.run_metrics.run_metrics` returns and :class:`MetricsDocument`
what ``pneuservo-metrics --json`` and ``sil`` (``<run>/metrics.json``) write: plain JSON types,
keys as the README's JSON schema names them (a test holds the two equal). :func:`step_table`
is the one markdown table of steps, used by ``pneuservo-metrics`` (one bag) and ``sil`` (every run
of a scenario); :func:`report_markdown` the report of one bag.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypedDict

from .. import numfmt

__all__ = ['EnvelopeCheck', 'Step', 'Disturbance', 'RunMetrics', 'MetricsDocument', 'fmt', 'step_table', 'disturbance_table',
           'envelope_cell', 'report_markdown']


class EnvelopeCheck(TypedDict, total=False):
    """Where a step's response leaves the QFT tracking envelope (:func:`.envelope.check_step`)."""

    case: str
    inside: bool
    fraction_outside: float
    first_exit_s: float
    first_exit_side: str
    max_violation_m: float
    max_violation_pct: float
    max_violation_at_s: float


# 'from' is a keyword, hence the functional form
Step = TypedDict('Step', {
    't_start_s': float, 't_end_s': float, 'from': float, 'to': float, 'rise_time_s': float | None,
    'rise_time_10_90_s': float | None, 'settling_time_s': float | None, 'overshoot_pct': float | None,
    'steady_state_error': float | None, 'peak_time_s': float | None, 'from_measured': float, 'complete': bool,
    'overshoot_lower_bound': bool, 'envelope': EnvelopeCheck}, total=False)


class Disturbance(TypedDict):
    """One load-force event and the loop's recovery from it."""

    t_s: float
    from_n: float
    to_n: float
    peak_deviation_m: float
    peak_at_s: float
    band_m: float
    recovery_time_s: float | None


class RunMetrics(TypedDict, total=False):
    """Per-step, per-disturbance and per-run metrics of one run (SI units; null where not reached)."""

    samples: int
    time_origin_s: float
    clock: str
    t_start_s: float
    duration_s: float
    steps: list[Step]
    disturbances: list[Disturbance]
    iae: float
    ise: float
    itae: float
    u_peak: float
    u_rms: float
    saturated_fraction: float
    pressure_min_pa: float
    pressure_max_pa: float
    position_min_m: float
    position_max_m: float
    commands: int
    command_periods_expected: int
    command_periods_missing: int
    command_missing_fraction: float | None
    command_gap_max_s: float | None
    command_age_p50_s: float | None
    command_age_p99_s: float | None
    command_age_max_s: float | None
    state_periods_missing: int
    degraded: bool
    envelope_case: str
    all_steps_inside_envelope: bool
    counts: dict[str, int]
    stamps_off_clock: dict[str, int]
    missing_topics: list[str]
    notes: list[str]
    decoded: dict[str, int]


class MetricsDocument(TypedDict):
    """The JSON document of one analysed bag."""

    bag: str
    controller: str | None
    case: str | None
    plots: list[str]
    report: str | None
    metrics: RunMetrics


def fmt(v: Any, spec: str, scale: float = 1.0) -> str:
    """``v`` formatted (times ``scale``); None and non-finite values in :mod:`..numfmt`'s spellings."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return numfmt.fixed(v, 0)
    return format(scale * v, spec)


def envelope_cell(env: EnvelopeCheck | None, after_a_step: bool = False) -> str:
    """A step's envelope check in one table cell."""
    if env is None:
        return 'not checked'
    if env['inside']:
        return 'inside'
    text = (f'leaves {env["first_exit_side"]} at +{env["first_exit_s"]:.3f} s; worst {env["max_violation_pct"]:.1f} % '
            f'of the step at +{env["max_violation_at_s"]:.2f} s; {100 * env["fraction_outside"]:.1f} % of samples outside')
    if after_a_step and env.get('first_exit_s', 1.0) < 2e-3:
        text += ' (from the start: the previous step had not settled)'
    return text


def step_table(rows: Sequence[tuple[Sequence[str], Sequence[Step]]], lead: Sequence[str] = ()) -> list[str]:
    """Markdown lines: one row per step; ``rows`` pairs the leading cells (e.g. run, load mass) with
    that run's steps, ``lead`` names the leading columns."""
    head = [*lead, 'step', 'at s', 'from→to mm', 't_r0-90 s', 't_r10-90 s', 't_s2% s', 'OS %', 'e_ss mm',
            'QFT envelope']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for cells, steps in rows:
        for i, s in enumerate(steps):
            lines.append('| ' + ' | '.join([
                *cells, str(i + 1), f'{s["t_start_s"]:.3f}', f'{fmt(s["from"], ".1f", 1e3)}→{fmt(s["to"], ".1f", 1e3)}',
                fmt(s['rise_time_s'], '.3f'), fmt(s['rise_time_10_90_s'], '.3f'), fmt(s['settling_time_s'], '.3f'),
                fmt(s['overshoot_pct'], '.2f'), fmt(s['steady_state_error'], '.3f', 1e3),
                envelope_cell(s.get('envelope'), i > 0)]) + ' |')
    return lines


def disturbance_table(rows: Sequence[tuple[Sequence[str], Sequence[Disturbance]]], lead: Sequence[str] = ()) -> list[str]:
    """Markdown lines: one row per load event."""
    head = [*lead, 'load event', 'at s', 'F_L N', 'peak deviation mm', 'at +s', 'recovery (2 % band) s']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for cells, events in rows:
        for i, d in enumerate(events):
            lines.append('| ' + ' | '.join([
                *cells, str(i + 1), f'{d["t_s"]:.3f}', f'{d["from_n"]:.1f}→{d["to_n"]:.1f}',
                fmt(d['peak_deviation_m'], '.3f', 1e3), f'{d["peak_at_s"]:.3f}', fmt(d['recovery_time_s'], '.3f')]) + ' |')
    return lines


def report_markdown(doc: MetricsDocument, title: str = '') -> str:
    """The markdown report of one analysed bag."""
    m = doc['metrics']
    lines = [f'# {title or "Run"}: metrics from `{doc["bag"]}`', '']
    if doc.get('controller'):
        lines.append(f'Controller `{doc["controller"]}`, case `{doc["case"]}`.')
    origin = (f'{m["clock"]}-clock stamp {m["time_origin_s"]:.6f} s' if 'clock' in m else 'its stamp')
    lines += [f'{m["samples"]} feedback samples over {m["duration_s"]:.3f} s. Times are in s since the run\'s first '
              f'message ({origin}). Decoded: {m["decoded"]}.', '']
    lines += step_table([((), m['steps'])])
    if m['disturbances']:
        lines += [''] + disturbance_table([((), m['disturbances'])])
    lines += ['', f'Run: IAE {fmt(m["iae"], ".4g", 1e3)} mm·s, ISE {fmt(m["ise"], ".4g", 1e6)} mm²·s, '
              f'ITAE {fmt(m["itae"], ".4g", 1e3)} mm·s²; |u| peak {fmt(m.get("u_peak"), ".3f")} V, RMS '
              f'{fmt(m.get("u_rms"), ".3f")} V, saturated {fmt(m.get("saturated_fraction"), ".1f", 100)} %; '
              f'pressures {fmt(m.get("pressure_min_pa"), ".0f")}–{fmt(m.get("pressure_max_pa"), ".0f")} Pa; '
              f'position {fmt(m["position_min_m"], ".2f", 1e3)}…{fmt(m["position_max_m"], ".2f", 1e3)} mm.']
    if m.get('command_periods_expected'):
        lines += ['', f'Commands: {m["commands"]} for {m["command_periods_expected"]} periods, '
                  f'{m["command_periods_missing"]} periods without one '
                  f'({fmt(m["command_missing_fraction"], ".1f", 100)} %), longest gap '
                  f'{fmt(m["command_gap_max_s"], ".1f", 1e3)} ms; age on arrival at the recorder p50 '
                  f'{fmt(m["command_age_p50_s"], ".1f", 1e3)} ms, p99 {fmt(m["command_age_p99_s"], ".1f", 1e3)} ms, '
                  f'max {fmt(m["command_age_max_s"], ".1f", 1e3)} ms. Periods without a plant state '
                  f'(its missed deadlines): {m.get("state_periods_missing", 0)}. '
                  + ('**Degraded run** (see the notes).' if m.get('degraded') else 'Not degraded.')]
    if m['missing_topics'] or m['notes']:
        lines += ['', '## Notes', ''] + [f'- missing: `{t}`' for t in m['missing_topics']] + [f'- {n}' for n in m['notes']]
    if doc.get('plots'):
        lines += ['', '## Plots', ''] + [f'![{Path(p).stem}]({Path(p).name})' for p in doc['plots']]
    return '\n'.join(lines) + '\n'
