"""Signals and metrics of a recorded run (rosbags/mcap + numpy; no rclpy).

:func:`read_run` decodes the loop's topics (see :mod:`.bagread`) into arrays on their header
stamps. :func:`run_metrics` then computes, with the one step-metric implementation of
:mod:`pneuservo_sim.analysis.metrics`:

* per setpoint step: rise time (0-90 % and 10-90 %), 2 % settling, overshoot, steady-state error
  and, given the design case, whether the response stays inside the QFT tracking envelope (the
  step responses of T_L and T_U scaled to the step), where it leaves it and by how much;
* per load-force event (a change of F_L by more than ``force_step``): the peak deviation from the
  setpoint and the recovery time back into the 2 % band, the band being 2 % of the latest setpoint
  step (of the half stroke if there was none);
* per run: IAE/ISE/ITAE, control effort (RMS, peak, % of samples saturated), chamber pressure
  range, position range;
* the command link (:func:`command_link`): control periods without a command, the longest gap,
  and, when the stamps are wall-clock times (real time), the age of each command when the
  recorder received it, which is what a delaying link adds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
from .errors import MetricsError
from .metrics import control_effort, step_segments, tracking_errors

from .reader import Bag, open_bag, read_topics

__all__ = ['RunSignals', 'read_run', 'run_metrics', 'command_link', 'LOOP_TOPICS', 'REQUIRED', 'Envelope',
           'case_envelope']

# topic (relative to the namespace) -> (field in the bag, name in RunSignals)
LOOP_TOPICS: dict[str, dict[str, str]] = {
    'joint_state': {'position0': 'position', 'velocity0': 'velocity', 'effort0': 'effort'},
    'setpoint': {'position0': 'position'},
    'valve_command': {'effort0': 'u'},
    'load_force': {'force.x': 'force'},
    'chamber_a/pressure': {'fluid_pressure': 'pressure'},
    'chamber_b/pressure': {'fluid_pressure': 'pressure'},
}
REQUIRED = ('joint_state', 'setpoint')


@dataclass
class RunSignals:
    """Arrays per topic (times in s from the header stamps); what is missing and what was noted."""

    t: dict[str, np.ndarray] = field(default_factory=dict)
    received: dict[str, np.ndarray] = field(default_factory=dict)   # recorder's log times, s, in stamp order
    values: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    decode: dict[str, int] = field(default_factory=dict)
    topics: dict[str, str] = field(default_factory=dict)
    bag_topics: dict[str, int | None] = field(default_factory=dict)


def resolve_topics(namespace: str = '/pneuservo', overrides: Mapping[str, str] | None = None) -> dict[str, str]:
    """Full topic name of each loop signal: ``<namespace>/<name>`` unless overridden."""
    ns = namespace.rstrip('/')
    names = {k: f'{ns}/{k}' for k in LOOP_TOPICS}
    for k, v in (overrides or {}).items():
        if k not in LOOP_TOPICS:
            raise MetricsError(f'topic override {k!r}: not one of {sorted(LOOP_TOPICS)}')
        names[k] = v
    return names


def read_run(bag: str | Path | Bag, namespace: str = '/pneuservo',
             overrides: Mapping[str, str] | None = None) -> RunSignals:
    """Decode the loop topics of ``bag`` (path or :class:`Bag`); other topics are never decoded."""
    b = bag if isinstance(bag, Bag) else open_bag(bag)
    names = resolve_topics(namespace, overrides)
    out = RunSignals(topics=names, bag_topics={t: b.topics[t].count for t in sorted(b.topics)})
    usable = {}
    for key, topic in names.items():
        info = b.topics.get(topic)
        if info is None:
            out.missing.append(topic)
        elif info.serialization != 'cdr':
            out.missing.append(topic)
            out.notes.append(f'{topic}: serialization format {info.serialization!r}, expected cdr; not used')
        elif info.msgtype not in _TYPES[key]:
            out.missing.append(topic)
            out.notes.append(f'{topic}: type {info.msgtype}, expected {" or ".join(_TYPES[key])}; not used')
        else:
            usable[key] = topic
    sig, out.decode = read_topics(b, usable.values())
    out.notes = list(b.notes) + out.notes
    others = sorted(set(b.topics) - set(usable.values()))
    if others:
        out.notes.append(f'not needed, not decoded: {", ".join(others)}')
    for key, topic in usable.items():
        d = sig.get(topic)
        if d is None or d['log_time'].size == 0:
            out.missing.append(topic)
            continue
        t = d['stamp'] if 'stamp' in d else d['log_time'] * 1e-9
        order = np.argsort(t, kind='stable')
        out.t[key] = t[order]
        out.received[key] = d['log_time'][order] * 1e-9
        out.values[key] = {name: d[f][order] for f, name in LOOP_TOPICS[key].items() if f in d}
        out.counts[key] = int(t.size)
    return out


_TYPES = {'joint_state': ('sensor_msgs/msg/JointState',), 'setpoint': ('sensor_msgs/msg/JointState',),
          'valve_command': ('sensor_msgs/msg/JointState',), 'load_force': ('geometry_msgs/msg/WrenchStamped',),
          'chamber_a/pressure': ('sensor_msgs/msg/FluidPressure',),
          'chamber_b/pressure': ('sensor_msgs/msg/FluidPressure',)}


@dataclass(frozen=True)
class Envelope:
    """Unit-step responses of the QFT bounds T_L (lower) and T_U (upper) of one design case."""

    case: str
    lower: Callable[[np.ndarray], np.ndarray]
    upper: Callable[[np.ndarray], np.ndarray]

    def around(self, t: np.ndarray, t0: float, frm: float, to: float) -> tuple[np.ndarray, np.ndarray]:
        """Envelope of a step ``frm -> to`` at ``t0``: (low, high) in metres on ``t``."""
        tau = np.clip(t - t0, 0.0, None)
        a, b = frm + (to - frm) * self.lower(tau), frm + (to - frm) * self.upper(tau)
        return np.minimum(a, b), np.maximum(a, b)


def case_envelope(case: str, horizon: float = 30.0, dt: float = 1e-3) -> Envelope:
    """The tracking envelope of ``case`` (``small``/``wide``) from config/design.yaml."""
    from pneuservo_design.design_config import load_design_config
    bounds = load_design_config().case(case).bounds
    tg = np.arange(0.0, horizon + dt, dt)
    lo, up = bounds.steps(tg)
    return Envelope(case, lambda x: np.interp(x, tg, lo), lambda x: np.interp(x, tg, up))


def _hold(t_src: np.ndarray, v_src: np.ndarray, t: np.ndarray, initial: float) -> np.ndarray:
    """Zero-order hold of (t_src, v_src) sampled at t (``initial`` before the first sample)."""
    i = np.searchsorted(t_src, t + 1e-9, side='right') - 1
    return np.where(i >= 0, v_src[np.clip(i, 0, None)], initial)


def _envelope_check(t: np.ndarray, y: np.ndarray, env: Envelope, seg: dict[str, Any], end: int) -> dict[str, Any]:
    i0 = int(np.searchsorted(t, seg['t_start_s'] - 1e-9))
    tt, yy = t[i0:end], y[i0:end]
    lo, hi = env.around(tt, seg['t_start_s'], seg['from'], seg['to'])
    viol = np.maximum(yy - hi, lo - yy)
    out = viol > 0
    amp = abs(seg['to'] - seg['from'])
    res: dict[str, Any] = {'case': env.case, 'inside': bool(not out.any()), 'fraction_outside': float(out.mean())}
    if out.any():
        k = int(np.argmax(viol))
        first = int(np.flatnonzero(out)[0])
        res.update({'first_exit_s': float(tt[first] - seg['t_start_s']),
                    'first_exit_side': 'above' if yy[first] > hi[first] else 'below',
                    'max_violation_m': float(viol[k]), 'max_violation_pct': 100.0 * float(viol[k]) / amp,
                    'max_violation_at_s': float(tt[k] - seg['t_start_s'])})
    return res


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
                 window: tuple[float, float] | None = None) -> dict[str, Any]:
    r"""What the link between controller and plant did to the commands.

    With command stamps :math:`t_i` (sorted) at control period :math:`T`, the periods that had no
    command are :math:`\sum_i \max(0, \operatorname{round}((t_{i+1} - t_i)/T) - 1)`, out of
    :math:`\operatorname{round}((t_n - t_0)/T) + 1` expected. If the stamps are wall-clock times
    (after the year 2001, i.e. a real-time run) the age of a command on arrival at the recorder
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
    if received is not None and np.size(received) == np.size(t_cmd) and float(np.min(t_cmd)) > 1e9:
        age = np.asarray(received, dtype=float) - np.asarray(t_cmd, dtype=float)
        out.update({'command_age_p50_s': float(np.percentile(age, 50)),
                    'command_age_p99_s': float(np.percentile(age, 99)), 'command_age_max_s': float(age.max())})
    return out


def _finite_or_none(d: dict[str, Any]) -> dict[str, Any]:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def run_metrics(sig: RunSignals, valve_limit: float = 10.0, half_stroke: float = 0.025,
                envelope: Envelope | None = None, min_step: float = 1e-5, force_step: float = 1.0) -> dict[str, Any]:
    """Per-step, per-disturbance and per-run metrics of a decoded run (see the module docstring).

    Raises
    ------
    MetricsError
        Without feedback and setpoint in the bag (naming the missing topics), or with fewer than
        two feedback samples.
    """
    missing_req = [sig.topics.get(k, k) for k in REQUIRED if k not in sig.t]
    if missing_req:
        present = ', '.join(f'{t} x{n}' if n is not None else t for t, n in sig.bag_topics.items()) or 'nothing'
        what = 'no pneuservo topics' if len(missing_req) == len(REQUIRED) else 'not all pneuservo topics'
        why = ''.join(f'; {n}' for n in sig.notes if 'expected' in n)
        raise MetricsError(f'{what}: the bag has no usable messages on {", ".join(missing_req)} (it holds: '
                           f'{present}){why}; use --namespace or --topic NAME=TOPIC if they are named differently')
    t = sig.t['joint_state']
    y = sig.values['joint_state']['position']
    if t.size < 2:
        raise MetricsError(f'only {t.size} joint_state sample(s) in the bag')
    keep = np.concatenate([[True], np.diff(t) > 0])          # duplicates (e.g. a replayed tail)
    t, y = t[keep], y[keep]
    r = _hold(sig.t['setpoint'], sig.values['setpoint']['position'], t, float(y[0]))
    load_changes = None
    if 'load_force' in sig.t:
        f = sig.values['load_force']['force']
        load_changes = sig.t['load_force'][np.flatnonzero(np.abs(np.diff(f)) > force_step) + 1]
    steps = step_segments(t, r, y, min_step, breaks=load_changes)   # a load change ends a step's window
    for s in steps:
        if envelope is not None:
            end = t.size if s['t_end_s'] >= t[-1] else int(np.searchsorted(t, s['t_end_s'] - 1e-9))
            s['envelope'] = _envelope_check(t, y, envelope, s, end)
    out: dict[str, Any] = {'samples': int(t.size), 't_start_s': float(t[0]), 'duration_s': float(t[-1] - t[0]),
                           'steps': [_finite_or_none(s) for s in steps], 'counts': sig.counts,
                           'missing_topics': sig.missing, 'notes': sig.notes, 'decoded': sig.decode}
    out.update(tracking_errors(t, r, y))
    if 'valve_command' in sig.t:
        out.update(control_effort(sig.values['valve_command']['u'], valve_limit))
        period = float(np.median(np.diff(t)))                 # the plant's period: one state per period
        out.update(command_link(sig.t['valve_command'], sig.received.get('valve_command'), period,
                                window=(float(t[0]), float(t[-1]))))
    pa = sig.values.get('chamber_a/pressure', {}).get('pressure')
    pb = sig.values.get('chamber_b/pressure', {}).get('pressure')
    if pa is not None and pb is not None:
        out.update({'pressure_min_pa': float(min(pa.min(), pb.min())),
                    'pressure_max_pa': float(max(pa.max(), pb.max()))})
    out['position_min_m'] = float(y.min())
    out['position_max_m'] = float(y.max())
    out['disturbances'] = []
    if 'load_force' in sig.t:
        out['disturbances'] = _disturbance_events(t, y, r, sig.t['load_force'], sig.values['load_force']['force'],
                                                  steps, half_stroke, force_step)
    if envelope is not None:
        out['envelope_case'] = envelope.case
        out['all_steps_inside_envelope'] = all(s['envelope']['inside'] for s in steps)
    return out
