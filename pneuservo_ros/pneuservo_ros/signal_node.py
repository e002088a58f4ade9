"""``setpoint`` and ``disturbance`` nodes: a time profile of pneuservo_sim published as messages.

``setpoint`` publishes ``setpoint`` (sensor_msgs/JointState, name ``piston``, position[0] = piston
setpoint m); ``disturbance`` publishes ``load_force`` (geometry_msgs/WrenchStamped, force.x = F_L
N). The profile is a YAML mapping parameter (steps, step, pulse, sine, ramp, chirp, seeded random,
timed sequence: :func:`pneuservo_sim.profiles.profile_from_dict`).

Lockstep: driven by ``/clock``. The signal is a held (zero-order-hold) stream: a sample stamped
``t_j = j T`` with value ``profile(j T)`` holds until the next sample. For the clock at period
``k`` the node has covered every period up to ``k + lead``: it publishes a sample where the value
changes, and always the one at ``k + lead``, which tells the consumers that nothing changed
before it. A consumer thus knows the value of period ``i`` as soon as it holds a sample stamped
``>= t_i`` (one reliable writer delivers in order): the latest one stamped ``<= t_i``. A constant
stretch costs one message per ``/clock`` tick instead of one per period; the loop never waits on
this node. Real time: a wall timer at
``rate`` publishes ``profile(t - t_start)`` stamped now.
"""
from __future__ import annotations

import math
from typing import Any, Callable

from geometry_msgs.msg import WrenchStamped
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.profiles import Profile, profile_from_dict, profile_range
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from . import contract as c
from .common import (Diagnostics, ParamSpec, declare_params, help_text, mapping_param, period_index, run_node,
                     stamp_of, write_status)

__all__ = ['SignalNode', 'main_setpoint', 'main_disturbance', 'params']


def _setpoint_msg() -> JointState:
    return JointState(name=['piston'], position=[0.0])


def _set_setpoint(m: JointState, value: float, stamp: Any) -> None:
    m.position[0] = value
    m.header.stamp = stamp


def _force_msg() -> WrenchStamped:
    m = WrenchStamped()
    m.header.frame_id = 'piston'
    return m


def _set_force(m: WrenchStamped, value: float, stamp: Any) -> None:
    m.wrench.force.x = value
    m.header.stamp = stamp


def params(kind: str, check: Callable[[str], str | None] | None = None) -> list[ParamSpec]:
    """The parameters of the ``setpoint`` or ``disturbance`` node (``check`` validates a profile)."""
    specs = [
        ParamSpec('profile', '{type: constant, value: 0.0}', 'YAML mapping of the profile, e.g. "{type: steps, '
                  'times: [0.5], values: [0.01]}"', check=check),
        ParamSpec('mode', 'lockstep', 'timing mode: lockstep (follows /clock) or realtime', choices=c.MODES,
                  read_only=True),
        ParamSpec('rate', 1000.0, 'sample rate, Hz (lockstep: the plant rate)', 1.0, 10000.0, read_only=True),
        ParamSpec('lead', 20, "lockstep: samples published ahead of /clock (at least the plant's clock_every)",
                  1, 100000, read_only=True),
        ParamSpec('duration', 0.0, 'last sample time, s (0: no end)', 0.0, 1e6, read_only=True),
        ParamSpec('start_on', 'now', 'realtime: t = 0 at start-up (now) or at the first plant state '
                  '(joint_state), so the profile lines up with the run', choices=('now', 'joint_state'),
                  read_only=True),
        ParamSpec('status_file', '', 'write a JSON status (samples published; lockstep: finished) here',
                  read_only=True),
    ]
    if kind == 'setpoint':
        specs.append(ParamSpec('stroke_limit', 0.025, 'profiles reaching beyond +/- this are refused, m',
                               1e-4, 1.0, read_only=True))
    return specs


class SignalNode(Node):
    """Publishes ``profile(t)``; ``kind`` is ``'setpoint'`` or ``'disturbance'``."""

    def __init__(self, kind: str) -> None:
        super().__init__(kind)
        self.kind = kind
        specs = params(kind, self._check_profile)
        self.p: dict[str, Any] = {}
        self.p = declare_params(self, specs, self._on_change)
        err = self._check_profile(self.p['profile'])    # again, now that stroke_limit is known
        if err:
            raise ValueError(f'parameter {err}')
        self.profile: Profile = self._build(self.p['profile'])
        self.mode = self.p['mode']
        self.dt = 1.0 / self.p['rate']
        self.period_ns = int(round(1e9 * self.dt))
        self.n_last = int(round(self.p['duration'] * self.p['rate'])) if self.p['duration'] > 0 else -1
        topic, mtype = (c.SETPOINT, JointState) if kind == 'setpoint' else (c.LOAD_FORCE, WrenchStamped)
        self._msg = _setpoint_msg() if kind == 'setpoint' else _force_msg()     # reused for every sample
        self._fill: Callable[[Any, float, Any], None] = _set_setpoint if kind == 'setpoint' else _set_force
        self._pub = self.create_publisher(mtype, topic, c.signal_qos(self.mode))
        self.diag = Diagnostics(self, kind)
        self.next_k = 0
        self.published = 0
        self._done = False
        self._last_value: float | None = None    # lockstep: value of the last sample published
        if self.mode == 'lockstep':
            # transient local: a node that comes up after the plant published t = 0 still gets that
            # tick (volatile, it missed it, and the plant waited for its samples for ever: seen once
            # in `make demo`); the plant's /clock (CLOCK_QOS) keeps its history for this
            self.create_subscription(Clock, c.CLOCK, self._on_clock, c.input_qos('lockstep', 100))
        else:
            self._t0 = None
            self._armed = self.p['start_on'] == 'now'
            if not self._armed:
                self.create_subscription(JointState, c.JOINT_STATE, self._on_plant_state, c.input_qos('realtime', 1))
            self.create_timer(self.dt, self._on_timer)
        self.get_logger().info(
            f'{self.mode} at {self.p["rate"]:g} Hz in {self.get_namespace()}: {topic} profile {self.p["profile"]}'
            + (f', {self.p["lead"]} samples ahead of /clock' if self.mode == 'lockstep' else
               f', t = 0 at {"start-up" if self.p["start_on"] == "now" else "the first plant state"}')
            + (f', until {self.p["duration"]:g} s' if self.p['duration'] > 0 else ''))

    # -- parameters ---------------------------------------------------------------------------
    def _build(self, text: str) -> Profile:
        return profile_from_dict(mapping_param(text, 'profile'), 'profile')

    def _check_profile(self, text: str) -> str | None:
        try:
            prof = self._build(text)
        except (ValueError, ParameterError) as exc:
            return str(exc)
        if self.kind == 'setpoint' and 'stroke_limit' in self.p:
            horizon = self.p['duration'] or 60.0
            lo, hi = profile_range(prof, horizon, max(1e-3, horizon / 1e5))
            lim = self.p['stroke_limit']
            if lo < -lim or hi > lim:
                return f'profile: spans [{lo:g}, {hi:g}] m, outside the stroke +/-{lim:g} m'
        return None

    def _on_change(self, new: dict[str, Any]) -> str | None:
        if 'profile' in new:
            self.profile = self._build(new['profile'])
        return None

    def stop_summary(self) -> str:
        return f'{self.published} samples published'

    def destroy_node(self) -> None:
        self._status()
        super().destroy_node()

    # -- publishing ---------------------------------------------------------------------------
    def _on_clock(self, msg: Clock) -> None:
        k = period_index(msg.clock, self.period_ns)
        last = k + self.p['lead'] if self.n_last < 0 else min(k + self.p['lead'], self.n_last)
        while self.next_k <= last:
            j = self.next_k
            v = self.profile(j * self.dt)                   # t_j = j T, as the offline loop computes it
            if j == last or v != self._last_value:          # a change, or the batch's end
                self._send(v, j * self.period_ns)
            self.next_k += 1
        if self.n_last >= 0 and self.next_k > self.n_last and not self._done:
            self._done = True
            self._status()
        self.diag.publish(stamp=msg.clock, fill=lambda: {'published': self.published, 'next_period': self.next_k})

    def _send(self, v: float, ns: int) -> None:
        if math.isfinite(v):
            self._fill(self._msg, v, stamp_of(ns))
            self._pub.publish(self._msg)
            self.published += 1
            self._last_value = v

    def _status(self) -> None:
        write_status(self.p['status_file'], {'published': self.published, 'finished': self._done,
                                             'next_period': self.next_k})

    def _on_plant_state(self, msg: JointState) -> None:
        if not self._armed:                          # t = 0 is the plant's first state
            self._t0 = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        self._armed = True

    def _on_timer(self) -> None:
        if not self._armed:
            return                                   # the plant has not started yet
        now = self.get_clock().now().nanoseconds
        if self._t0 is None:
            self._t0 = now
        t = (now - self._t0) * 1e-9
        if self.n_last >= 0 and t > self.p['duration']:
            return
        self._send(self.profile(t), now)
        self.next_k += 1
        self.diag.publish(fill=lambda: {'published': self.published})


def _main(kind: str, args: list[str] | None) -> int:
    summary = {'setpoint': 'setpoint node: the setpoint profile published as sensor_msgs/JointState (m)',
               'disturbance': 'disturbance node: the load-force profile published as geometry_msgs/WrenchStamped (N)'}
    return run_node(lambda: SignalNode(kind), args, name=kind, help=lambda: help_text(kind, summary[kind], params(kind)))


def main_setpoint(args: list[str] | None = None) -> int:
    return _main('setpoint', args)


def main_disturbance(args: list[str] | None = None) -> int:
    return _main('disturbance', args)
