"""Metrics of a recorded run (numpy; no rclpy), from the signals :func:`.signals.read_run` decodes,
with the one step-metric implementation of :mod:`.metrics`:

* per setpoint step: rise time (0-90 % and 10-90 %), 2 % settling, overshoot, steady-state error
  and, given the design case, whether the response stays inside the QFT tracking envelope
  (:func:`.envelope.check_step`), where it leaves it and by how much;
* per load-force event (a change of F_L by more than ``force_step``): the peak deviation from the
  setpoint and the recovery time back into the 2 % band, the band being 2 % of the latest setpoint
  step (of the half stroke if there was none);
* per run: IAE/ISE/ITAE, control effort (RMS, peak, % of samples saturated), chamber pressure
  range, position range;
* the command link (:func:`command_link`): control periods without a command, the longest gap,
  and, when the stamps are wall-clock times (real time), the age of each command when the
  recorder received it, which is what a delaying link adds.

Every time is in s since the run's first message (``t = 0``; :attr:`.signals.RunSignals.origin`,
whose stamp is ``time_origin_s``), in lockstep and real time alike.

The result is a :class:`.result.RunMetrics`, the ``metrics`` of the README's JSON document.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..loop import contract as c
from ..loop.health import DEGRADED_FRACTION, Tally, degraded_text
from .envelope import Envelope, check_step
from .errors import MetricsError
from .metrics import control_effort, step_segments, tracking_errors
from .result import RunMetrics
from .signals import RunSignals

__all__ = ['run_metrics', 'command_link']


def _hold(t_src: np.ndarray, v_src: np.ndarray, t: np.ndarray, initial: float) -> np.ndarray:
    """Zero-order hold of (t_src, v_src) sampled at t (``initial`` before the first sample)."""
    i = np.searchsorted(t_src, t + 1e-9, side='right') - 1
    return np.where(i >= 0, v_src[np.clip(i, 0, None)], initial)


def _disturbance_events(t: np.ndarray, y: np.ndarray, r: np.ndarray, tf: np.ndarray, f: np.ndarray,
                        steps: list[dict[str, Any]], half_stroke: float, force_step: float) -> list[dict[str, Any]]:
    idx = np.flatnonzero(np.abs(np.diff(f)) > force_step) + 1
    events = []
    changes = [s['t_start_s'] for s in steps]
    for j, i in enumerate(idx):
        te = float(tf[i])
        t_next = min([float(tf[k]) for k in idx[j + 1:j + 2]] + [c for c in changes if c > te] + [float(t[-1])])
        win = (t >= te) & (t < t_next)
        if win.sum() < 3:
            continue
        prior = [s for s in steps if s['t_start_s'] <= te]
        band = 0.02 * (abs(prior[-1]['to'] - prior[-1]['from']) if prior else half_stroke)
        e = y[win] - r[win]
        tw = t[win]
        k = int(np.argmax(np.abs(e)))
        outside = np.flatnonzero(np.abs(e) > band)
        if outside.size == 0:
            rec: float | None = 0.0
        elif outside[-1] == e.size - 1:
            rec = None             # not back in the band before the next event
        else:
            rec = float(tw[outside[-1] + 1] - te)
        events.append({'t_s': te, 'from_n': float(f[i - 1]), 'to_n': float(f[i]), 'peak_deviation_m': float(e[k]),
                       'peak_at_s': float(tw[k] - te), 'band_m': band, 'recovery_time_s': rec})
    return events


def command_link(t_cmd: np.ndarray, received: np.ndarray | None, period: float,
                 window: tuple[float, float] | None = None, wall_clock: bool | None = None) -> dict[str, Any]:
    r"""What the link between controller and plant did to the commands.

    With command stamps :math:`t_i` (sorted) at control period :math:`T`, the periods that had no
    command are :math:`\sum_i \max(0, \operatorname{round}((t_{i+1} - t_i)/T) - 1)`, out of
    :math:`\operatorname{round}((t_n - t_0)/T) + 1` expected. If the stamps are wall-clock times
    (a real-time run) the age of a command on arrival at the recorder
    is :math:`a_i = t^{rx}_i - t_i`; in lockstep the stamps are simulated time and no age is given.

    Parameters
    ----------
    t_cmd : array
        Header stamps of the commands, s.
    received : array or None
        The recorder's receive times of the same messages, s (same order).
    period : float
        Control period T, s.
    window : (float, float), optional
        The plant's run, first and last state stamp: only commands stamped within
        :math:`[t_{first} - T/2, t_{last} + T]` count. Before the first state and after the last one
        the controller sends only its stale-feedback 0 V, every half ``feedback_timeout``, which
        is not the link losing commands (counted as such, it made a loss-free 200 Hz run show
        14 % of its periods without a command).
    wall_clock : bool, optional
        Whether the stamps are wall-clock times; by default, whether they are after the year 2001.

    Returns
    -------
    dict
        ``commands``, ``command_periods_expected``, ``command_periods_missing``,
        ``command_missing_fraction``, ``command_gap_max_s``, and ``command_age_p50_s``,
        ``command_age_p99_s``, ``command_age_max_s`` (``None`` when not wall-clock stamps).
    """
    t_cmd = np.asarray(t_cmd, dtype=float)
    if window is not None:
        keep = (t_cmd >= window[0] - period / 2) & (t_cmd <= window[1] + period)
        t_cmd = t_cmd[keep]
        received = None if received is None or np.size(received) != keep.size else np.asarray(received)[keep]
    t = np.unique(t_cmd)                               # a command re-sent for the same state counts once
    out: dict[str, Any] = {'commands': int(t.size), 'command_periods_expected': 0, 'command_periods_missing': 0,
                           'command_missing_fraction': None, 'command_gap_max_s': None,
                           'command_age_p50_s': None, 'command_age_p99_s': None, 'command_age_max_s': None}
    if t.size < 2 or not period > 0:
        return out
    gaps = np.diff(t)
    missing = int(np.maximum(np.rint(gaps / period) - 1, 0).sum())
    expected = int(np.rint((t[-1] - t[0]) / period)) + 1
    out.update({'command_periods_expected': expected, 'command_periods_missing': missing,
                'command_missing_fraction': missing / expected, 'command_gap_max_s': float(gaps.max())})
    if wall_clock is None:
        wall_clock = float(np.min(t_cmd)) > 1e9
    if received is not None and np.size(received) == np.size(t_cmd) and wall_clock:
        age = np.asarray(received, dtype=float) - np.asarray(t_cmd, dtype=float)
        out.update({'command_age_p50_s': float(np.percentile(age, 50)),
                    'command_age_p99_s': float(np.percentile(age, 99)), 'command_age_max_s': float(age.max())})
    return out


def _health(link: dict[str, Any], t_state: np.ndarray, period: float) -> dict[str, Any]:
    """The verdict of :mod:`..loop.health` from the bag: periods without a state (the plant's
    missed deadlines: its stamps skip them) and periods without a command, against
    :data:`~..loop.health.DEGRADED_FRACTION`; a WARNING note with the figures when degraded."""
    late = int(np.maximum(np.rint(np.diff(t_state) / period) - 1, 0).sum()) if t_state.size > 1 else 0
    tally = Tally(link['command_periods_expected'], link['command_periods_missing'], late)
    out: dict[str, Any] = {'state_periods_missing': late, 'degraded': tally.degraded()}
    if out['degraded']:
        n = max(tally.periods, 1)
        out['degraded_note'] = (f'WARNING: degraded run: {degraded_text("valve command", tally, deadlines=False)}, '
                                f'{late} periods without a plant state ({100 * late / n:.1f} %: the plant\'s missed '
                                f'deadlines); a run is degraded above {100 * DEGRADED_FRACTION:g} %')
    return out


def _finite_or_none(d: dict[str, Any]) -> dict[str, Any]:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def run_metrics(sig: RunSignals, valve_limit: float = 10.0, half_stroke: float = 0.025,
                envelope: Envelope | None = None, min_step: float = 1e-5, force_step: float = 1.0) -> RunMetrics:
    """Per-step, per-disturbance and per-run metrics of a decoded run (see the module docstring).

    Raises
    ------
    MetricsError
        Without feedback and setpoint in the bag (naming the missing topics), or with fewer than
        two feedback samples.
    """
    missing_req = [sig.topics.get(k, k) for k in c.REQUIRED if k not in sig.t]
    if missing_req:
        present = ', '.join(f'{t} x{n}' if n is not None else t for t, n in sig.bag_topics.items()) or 'nothing'
        what = 'no pneuservo topics' if len(missing_req) == len(c.REQUIRED) else 'not all pneuservo topics'
        why = ''.join(f'; {n}' for n in sig.notes if 'expected' in n)
        raise MetricsError(f'{what}: the bag has no usable messages on {", ".join(missing_req)} (it holds: '
                           f'{present}){why}; use --namespace or --topic NAME=TOPIC if they are named differently')
    rt = {k: sig.since_start(k) for k in sig.t}               # every time since the run's first message
    t = rt[c.JOINT_STATE]
    y = sig.values[c.JOINT_STATE]['position']
    if t.size < 2:
        raise MetricsError(f'only {t.size} {c.JOINT_STATE} sample(s) in the bag')
    keep = np.concatenate([[True], np.diff(t) > 0])          # duplicates (e.g. a replayed tail)
    t, y = t[keep], y[keep]
    r = _hold(rt[c.SETPOINT], sig.values[c.SETPOINT]['position'], t, float(y[0]))
    load_changes = None
    if c.LOAD_FORCE in rt:
        f = sig.values[c.LOAD_FORCE]['force']
        load_changes = rt[c.LOAD_FORCE][np.flatnonzero(np.abs(np.diff(f)) > force_step) + 1]
    ts, rs = rt[c.SETPOINT], sig.values[c.SETPOINT]['position']
    commanded = ts[np.flatnonzero(np.abs(np.diff(rs)) > min_step) + 1]    # the setpoint's own stamps of its steps
    # a load change ends a step's window
    steps = step_segments(t, r, y, min_step, breaks=load_changes, step_times=commanded)
    for s in steps:
        if envelope is not None:
            end = t.size if s['t_end_s'] >= t[-1] else int(np.searchsorted(t, s['t_end_s'] - 1e-9))
            i0 = int(np.searchsorted(t, s['t_start_s'] - 1e-9))
            s['envelope'] = check_step(t[i0:end], y[i0:end], envelope, s['t_start_s'], s['from'], s['to'])
    out: dict[str, Any] = {'samples': int(t.size), 'time_origin_s': sig.origin,
                           'clock': 'wall' if sig.wall_clock else 'simulated',
                           't_start_s': float(t[0]), 'duration_s': float(t[-1] - t[0]),
                           'steps': [_finite_or_none(s) for s in steps], 'counts': sig.counts,
                           'stamps_off_clock': dict(sig.stamps_off_clock), 'missing_topics': sig.missing, 'notes': sig.notes,
                           'decoded': sig.decode}
    out.update(tracking_errors(t, r, y))
    if c.VALVE_COMMAND in sig.t:
        out.update(control_effort(sig.values[c.VALVE_COMMAND]['u'], valve_limit))
        period = float(np.median(np.diff(t)))                 # the plant's period: one state per period
        rx = sig.received.get(c.VALVE_COMMAND)
        out.update(command_link(rt[c.VALVE_COMMAND], None if rx is None else rx - sig.origin, period,
                                window=(float(t[0]), float(t[-1])), wall_clock=sig.wall_clock))
        out.update(_health(out, t, period))
    if 'degraded_note' in out:
        out['notes'] = [*out['notes'], out.pop('degraded_note')]
    pa = sig.values.get(c.PRESSURE_A, {}).get('pressure')
    pb = sig.values.get(c.PRESSURE_B, {}).get('pressure')
    if pa is not None and pb is not None:
        out.update({'pressure_min_pa': float(min(pa.min(), pb.min())),
                    'pressure_max_pa': float(max(pa.max(), pb.max()))})
    out['position_min_m'] = float(y.min())
    out['position_max_m'] = float(y.max())
    out['disturbances'] = []
    if c.LOAD_FORCE in rt:
        out['disturbances'] = _disturbance_events(t, y, r, rt[c.LOAD_FORCE], sig.values[c.LOAD_FORCE]['force'],
                                                  steps, half_stroke, force_step)
    if envelope is not None:
        out['envelope_case'] = envelope.case
        out['all_steps_inside_envelope'] = all(s['envelope']['inside'] for s in steps)
    return out
