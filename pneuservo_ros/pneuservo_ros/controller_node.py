"""``controller`` node: the discrete two-degree-of-freedom law of pneuservo_design in the loop.

Subscribes ``setpoint`` (sensor_msgs/JointState, position[0] = piston setpoint m) and
``joint_state`` (the plant's; position[0] = measured position m). Publishes ``valve_command``
(sensor_msgs/JointState, name ``valve``, effort[0] = valve voltage V) and ``/diagnostics``.
The law is built at start-up from a controller YAML written by ``pneuservo-design`` (paper or
synthesised) at the node's own ``rate``.

Lockstep: every plant state stamped ``t_k`` gets exactly one command stamped ``t_k``, computed from
that state and the setpoint stamped ``t_k`` (the setpoint node publishes ahead). Real time: the
law runs on a wall timer at ``rate`` with the latest setpoint and feedback.

Safety: a setpoint that is NaN/inf is refused (the previous one is kept) and counted; one outside
``+/- stroke_limit`` is clamped to the limit and counted. Feedback older than
``feedback_timeout`` (real time) gives the safe output 0 V (valve neutral) and a warning. The first
feedback resets the law bumplessly at the current position.
"""
from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticStatus
from pneuservo_design.controller_io import load_controller
from pneuservo_design.discrete import TwoDofLaw
from rclpy.node import Node
from sensor_msgs.msg import JointState

from .common import (MODES, SIGNAL_DEPTH, SIGNAL_QOS, Diagnostics, ParamSpec, declare_params, input_qos,
                     period_index, run_node)

__all__ = ['ControllerNode', 'main']


def _specs() -> list[ParamSpec]:
    return [
        ParamSpec('controller', 'wide', 'controller YAML: a path or a name in config/controllers', read_only=True),
        ParamSpec('mode', 'lockstep', 'timing mode: lockstep or realtime', choices=MODES, read_only=True),
        ParamSpec('rate', 1000.0, 'control rate, Hz (lockstep: must equal the plant rate)', 1.0, 10000.0,
                  read_only=True),
        ParamSpec('valve_limit', 10.0, 'valve command saturation, V', 0.01, 100.0, read_only=True),
        ParamSpec('stroke_limit', 0.025, 'setpoints beyond +/- this are clamped to it, m', 1e-4, 1.0),
        ParamSpec('feedback_timeout', 0.05, 'realtime: feedback older than this -> 0 V (valve neutral), s',
                  1e-3, 10.0),
        ParamSpec('setpoint_source', 'topic', 'topic: setpoints from the setpoint topic (lockstep waits for '
                  'them); hold: hold the initial position', choices=('topic', 'hold'), read_only=True),
    ]


class ControllerNode(Node):
    """Thin wrapper: parameters -> :class:`TwoDofLaw`; feedback + setpoint -> ``step()`` -> command."""

    def __init__(self) -> None:
        super().__init__('controller')
        self.p = declare_params(self, _specs())
        spec = load_controller(self.p['controller'])           # ControllerConfigError is a ValueError
        self.law = TwoDofLaw(spec, rate=self.p['rate'], valve_limit=self.p['valve_limit'])
        self.mode = self.p['mode']
        self.period_ns = int(round(1e9 / self.p['rate']))
        self._pub = self.create_publisher(JointState, 'valve_command', SIGNAL_QOS)
        # feedback: newest sample also for a late (re)start, so a restarted controller resumes
        self.create_subscription(JointState, 'joint_state', self._on_feedback, input_qos(self.mode, 1))
        if self.p['setpoint_source'] == 'topic':
            self.create_subscription(JointState, 'setpoint', self._on_setpoint, input_qos(self.mode, SIGNAL_DEPTH))
        self.diag = Diagnostics(self, 'controller')
        self.counts = {'commands': 0, 'commands_resent': 0, 'setpoints_refused': 0, 'setpoints_clamped': 0,
                       'stale_feedback': 0}
        self._setpoints: dict[int, float] = {}  # lockstep: period -> setpoint
        self._setpoint: float | None = None     # latest valid setpoint
        self._pending: list[tuple[int, float, object]] = []   # lockstep: states waiting for a setpoint
        self._y: float | None = None
        self._y_wall = -math.inf
        self._last_k = -1
        self._last_cmd: float | None = None
        self._stale = False
        if self.mode == 'realtime':
            self.create_timer(1.0 / self.p['rate'], self._on_timer)
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: waiting for feedback ({spec.name}, {self.law.rate:g} Hz)')

    # -- setpoints ----------------------------------------------------------------------------
    def _valid_setpoint(self, msg: JointState) -> float | None:
        r = msg.position[0] if len(msg.position) >= 1 else math.nan
        if not math.isfinite(r):
            self.counts['setpoints_refused'] += 1
            return None
        lim = self.p['stroke_limit']
        if abs(r) > lim:
            self.counts['setpoints_clamped'] += 1
            r = math.copysign(lim, r)
        return r

    def _on_setpoint(self, msg: JointState) -> None:
        r = self._valid_setpoint(msg)
        if self.mode == 'realtime':
            if r is not None:
                self._setpoint = r
            return
        k = period_index(msg.header.stamp, self.period_ns)
        if r is None:  # refused: the period still gets a setpoint (the previous valid one)
            r = self._setpoints.get(k - 1, self._setpoint)
        if r is not None:
            self._setpoints[k] = r
        self._drain()

    # -- feedback -----------------------------------------------------------------------------
    def _on_feedback(self, msg: JointState) -> None:
        y = msg.position[0] if len(msg.position) >= 1 else math.nan
        if not math.isfinite(y):
            return
        if self._y is None:
            self.law.reset(y, y)                 # bumpless start at the current position
            if self._setpoint is None:
                self._setpoint = y
            self.diag.set(DiagnosticStatus.OK, f'{self.mode}: running')
        self._y = y
        self._y_wall = time.monotonic()
        if self.mode == 'lockstep':
            k = period_index(msg.header.stamp, self.period_ns)
            if k > self._last_k and (not self._pending or k > self._pending[-1][0]):
                self._pending.append((k, y, msg.header.stamp))
                self._drain()
            elif k > self._last_k:
                pass            # a re-sent state that is already waiting for its setpoint
            elif k == self._last_k and self._last_cmd is not None:
                # the plant sent this state again (our command was lost): the same command again
                self.counts['commands_resent'] += 1
                self._publish(self._last_cmd, msg.header.stamp)

    def _drain(self) -> None:
        """Lockstep: answer every pending state whose setpoint is known, in order."""
        while self._pending:
            k, y, stamp = self._pending[0]
            if self.p['setpoint_source'] == 'hold':
                r = self._setpoint
            elif k in self._setpoints:
                r = self._setpoints.pop(k)
                self._setpoint = r
            else:
                return
            self._pending.pop(0)
            for old in [j for j in self._setpoints if j < k]:
                del self._setpoints[old]
            self._last_k = k
            self._last_cmd = self.law.step(r, y)
            self._publish(self._last_cmd, stamp)

    def _on_timer(self) -> None:
        if self._y is None:
            return
        if time.monotonic() - self._y_wall > self.p['feedback_timeout']:
            if not self._stale:
                self._stale = True
                self.counts['stale_feedback'] += 1
                self.diag.set(DiagnosticStatus.WARN, 'feedback stale: valve neutral (0 V)')
            u = 0.0
        else:
            if self._stale:
                self._stale = False
                self.law.reset(self._setpoint, self._y)   # resume without a jump
                self.diag.set(DiagnosticStatus.OK, 'realtime: feedback back')
            u = self.law.step(self._setpoint, self._y)
        self._publish(u, self.get_clock().now().to_msg())

    def _publish(self, u: float, stamp: object) -> None:
        msg = JointState(name=['valve'], effort=[u])
        msg.header.stamp = stamp
        self._pub.publish(msg)
        self.counts['commands'] += 1
        self.diag.publish(stamp=stamp, fill=lambda: {**self.counts, 'saturated': self.law.saturated})


def main(args: list[str] | None = None) -> int:
    return run_node(ControllerNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
