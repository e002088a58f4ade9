"""What the ``setpoint`` and ``disturbance`` nodes share: a time profile of pneuservo_sim published
as a held stream (:class:`pneuservo_sim.loop.lockstep.HeldSource`).

The profile is a YAML mapping parameter (steps, step, pulse, sine, ramp, chirp, seeded random,
timed sequence: :func:`pneuservo_sim.profiles.profile_from_dict`). Lockstep: driven by ``/clock``,
covering ``lead`` periods ahead of it, so the loop never waits on this node. Real time: a wall
timer at ``rate`` publishes ``profile(t - t_start)`` stamped now, ``t_start`` being start-up or
the plant's first state (``start_on``).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from pneuservo_sim.errors import ParameterError
from pneuservo_sim.loop import contract as c
from pneuservo_sim.loop.lockstep import HeldSource, period_index
from pneuservo_sim.profiles import Profile, profile_from_dict
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from .diagnostics import Diagnostics
from .messages import ns_of, qos, stamp_of
from .params import declare_params, help_text, load_schema, mapping_param
from .runner import run_node, write_status

__all__ = ['SignalNode', 'signal_main']


class SignalNode(Node):
    """Publishes ``profile(t)`` on ``topic`` as ``msgtype``; ``fill(msg, value, stamp)`` writes a sample.

    ``check(profile) -> error or None`` is the node's own test of a profile (the setpoint's range).
    """

    def __init__(self, kind: str, topic: str, msgtype: type, fill: Callable[[Any, float, Any], None],
                 check: Callable[[SignalNode, Profile], str | None] | None = None) -> None:
        super().__init__(kind)
        self.kind = kind
        self._check_extra = check
        self.p: dict[str, Any] = {}
        self.p = declare_params(self, load_schema(kind, {'profile': self._check_profile}), self._on_change)
        err = self._check_profile(self.p['profile'])    # again, now that every parameter is known
        if err:
            raise ValueError(f'parameter {err}')
        self.profile = self._build(self.p['profile'])
        self.mode = self.p['mode']
        self.dt = 1.0 / self.p['rate']
        self.period_ns = int(round(1e9 * self.dt))
        last = int(round(self.p['duration'] * self.p['rate'])) if self.p['duration'] > 0 else -1
        self.source = HeldSource(lambda t: self.profile(t), self.dt, self.p['lead'], last)
        self._msg = msgtype()                            # reused for every sample
        self._fill = fill
        self._pub = self.create_publisher(msgtype, topic, qos(c.signal_qos(self.mode)))
        self.diag = Diagnostics(self, kind)
        self.published = 0
        self._t0: int | None = None
        self._armed = self.p['start_on'] == 'now'
        if self.mode == 'lockstep':
            # transient local: a node that comes up after the plant published t = 0 still gets that tick
            self.create_subscription(Clock, c.CLOCK, self._on_clock, qos(c.input_qos('lockstep', 100)))
        else:
            if not self._armed:
                self.create_subscription(JointState, c.JOINT_STATE, self._on_plant_state, qos(c.input_qos('realtime', 1)))
            self.create_timer(self.dt, self._on_timer)
        self.get_logger().info(
            f'{self.mode} at {self.p["rate"]:g} Hz in {self.get_namespace()}: {topic} profile {self.p["profile"]}'
            + (f', {self.p["lead"]} samples ahead of /clock' if self.mode == 'lockstep' else
               f', t = 0 at {"start-up" if self.p["start_on"] == "now" else "the first plant state"}')
            + (f', until {self.p["duration"]:g} s' if self.p['duration'] > 0 else ''))

    # -- parameters ----------------------------------------------------------------------------
    def _build(self, text: str) -> Profile:
        return profile_from_dict(mapping_param(text, 'profile'), 'profile')

    def _check_profile(self, text: str) -> str | None:
        try:
            prof = self._build(text)
        except (ValueError, ParameterError) as exc:
            return str(exc)
        return self._check_extra(self, prof) if self._check_extra is not None and self.p else None

    def _on_change(self, new: dict[str, Any]) -> str | None:
        if 'profile' in new:
            self.profile = self._build(new['profile'])
        return None

    # -- publishing ----------------------------------------------------------------------------
    def _send(self, v: float, ns: int) -> None:
        self._fill(self._msg, v, stamp_of(ns))
        self._pub.publish(self._msg)
        self.published += 1

    def _on_clock(self, msg: Clock) -> None:
        was_finished = self.source.finished
        for j, v in self.source.on_clock(period_index(ns_of(msg.clock), self.period_ns)):
            self._send(v, j * self.period_ns)
        if self.source.finished and not was_finished:
            self._status()
        self.diag.publish(stamp=msg.clock, fill=lambda: {'published': self.published, 'next_period': self.source.next_k})

    def _on_plant_state(self, msg: JointState) -> None:
        if not self._armed:                          # t = 0 is the plant's first state
            self._t0 = ns_of(msg.header.stamp)
        self._armed = True

    def _on_timer(self) -> None:
        if not self._armed:
            return                                   # the plant has not started yet
        now = self.get_clock().now().nanoseconds
        self._t0 = now if self._t0 is None else self._t0
        t = (now - self._t0) * 1e-9
        if self.source.last >= 0 and t > self.p['duration']:
            return
        v = self.profile(t)
        if math.isfinite(v):
            self._send(v, now)
        self.diag.publish(fill=lambda: {'published': self.published})

    # -- stop ----------------------------------------------------------------------------------
    def _status(self) -> None:
        write_status(self.p['status_file'], {'published': self.published, 'finished': self.source.finished,
                                             'next_period': self.source.next_k})

    def stop_summary(self) -> str:
        return f'{self.published} samples published'

    def destroy_node(self) -> None:
        self._status()
        super().destroy_node()


def signal_main(kind: str, summary: str, factory: Callable[[], SignalNode], args: list[str] | None) -> int:
    """``main()`` of a signal node."""
    return run_node(factory, args, name=kind, help=lambda: help_text(kind, summary, load_schema(kind)))
