"""Signals and step metrics from a recorded run (rosbags + numpy; no rclpy).

:func:`read_run` decodes the loop's topics of one namespace into arrays on their header stamps;
:func:`run_metrics` segments the run at setpoint changes and computes, with the one step-metric
implementation of :mod:`pneuservo_design.metrics`, per step: rise times, 2 % settling,
overshoot, steady-state error; per run: IAE/ISE/ITAE, control effort, pressure range.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_design.errors import MetricsError
from pneuservo_design.metrics import control_effort, step_segments, tracking_errors
from rosbags.highlevel import AnyReader

from .bagio import TYPESTORE

__all__ = ['RunSignals', 'read_run', 'run_metrics', 'LOOP_TOPICS']

LOOP_TOPICS = ('joint_state', 'setpoint', 'valve_command', 'load_force', 'chamber_a/pressure', 'chamber_b/pressure')


@dataclass
class RunSignals:
    """Arrays per topic, times in s from the header stamps; ``missing`` lists absent topics."""

    t: dict[str, np.ndarray] = field(default_factory=dict)
    values: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)


def _stamp(msg: Any) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


_FIELDS = {
    'joint_state': lambda m: {'position': m.position[0], 'velocity': m.velocity[0], 'effort': m.effort[0]},
    'setpoint': lambda m: {'position': m.position[0]},
    'valve_command': lambda m: {'u': m.effort[0]},
    'load_force': lambda m: {'force': m.wrench.force.x},
    'chamber_a/pressure': lambda m: {'pressure': m.fluid_pressure},
    'chamber_b/pressure': lambda m: {'pressure': m.fluid_pressure},
}


def read_run(bag: str | Path, namespace: str = '/pneuservo') -> RunSignals:
    """Decode the loop topics under ``namespace`` from ``bag`` (rosbag2 folder or bare .mcap)."""
    ns = namespace.rstrip('/')
    out = RunSignals()
    with AnyReader([Path(bag)], default_typestore=TYPESTORE) as reader:
        conns = {c.topic: c for c in reader.connections}
        rows: dict[str, list[tuple[float, dict[str, float]]]] = {}
        wanted = [conns[f'{ns}/{t}'] for t in LOOP_TOPICS if f'{ns}/{t}' in conns]
        for conn, _, raw in reader.messages(connections=wanted):
            name = conn.topic[len(ns) + 1:]
            msg = reader.deserialize(raw, conn.msgtype)
            rows.setdefault(name, []).append((_stamp(msg), _FIELDS[name](msg)))
    for name in LOOP_TOPICS:
        r = rows.get(name)
        if not r:
            out.missing.append(f'{ns}/{name}')
            continue
        r.sort(key=lambda x: x[0])
        out.t[name] = np.array([x[0] for x in r])
        out.values[name] = {k: np.array([x[1][k] for x in r]) for k in r[0][1]}
        out.counts[name] = len(r)
    return out


def _hold(t_src: np.ndarray, v_src: np.ndarray, t: np.ndarray, initial: float) -> np.ndarray:
    """Zero-order hold of (t_src, v_src) sampled at t (``initial`` before the first sample)."""
    i = np.searchsorted(t_src, t + 1e-9, side='right') - 1
    return np.where(i >= 0, v_src[np.clip(i, 0, None)], initial)


def run_metrics(sig: RunSignals, valve_limit: float = 10.0, min_step: float = 1e-5) -> dict[str, Any]:
    """Per-step and per-run metrics of a decoded run (see the module docstring)."""
    if 'joint_state' not in sig.t:
        raise MetricsError(f'no feedback in the bag: missing {sig.missing}')
    t = sig.t['joint_state']
    y = sig.values['joint_state']['position']
    if t.size < 2:
        raise MetricsError(f'only {t.size} joint_state sample(s) in the bag')
    if 'setpoint' in sig.t:
        r = _hold(sig.t['setpoint'], sig.values['setpoint']['position'], t, float(y[0]))
    else:
        r = np.full_like(y, y[0])
    steps = step_segments(t, r, y, min_step)
    out: dict[str, Any] = {'samples': int(t.size), 'duration_s': float(t[-1] - t[0]), 'steps': steps,
                           'counts': sig.counts, 'missing_topics': sig.missing}
    out.update(tracking_errors(t, r, y))
    if 'valve_command' in sig.t:
        out.update(control_effort(sig.values['valve_command']['u'], valve_limit))
    pa = sig.values.get('chamber_a/pressure', {}).get('pressure')
    pb = sig.values.get('chamber_b/pressure', {}).get('pressure')
    if pa is not None and pb is not None:
        out.update({'pressure_min_pa': float(min(pa.min(), pb.min())),
                    'pressure_max_pa': float(max(pa.max(), pb.max()))})
    out['position_min_m'] = float(y.min())
    out['position_max_m'] = float(y.max())
    for s in steps:
        for k, v in s.items():
            if isinstance(v, float) and not math.isfinite(v):
                s[k] = None       # JSON: not reached
    return out
