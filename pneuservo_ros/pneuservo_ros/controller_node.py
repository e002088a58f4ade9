"""``controller`` node: the discrete two-degree-of-freedom law of pneuservo_design in the loop.

Subscribes ``setpoint`` (sensor_msgs/JointState, position[0] = piston setpoint m) and
``joint_state`` (the plant's; position[0] = measured position m). Publishes ``valve_command``
(sensor_msgs/JointState, name ``valve``, effort[0] = valve voltage V) and ``/diagnostics``.
The law is built at start-up from a controller YAML written by ``pneuservo-design`` (paper or
synthesised) at the node's own ``rate``.

Lockstep: every plant state stamped ``t_k`` gets exactly one command stamped ``t_k``, computed from
that state and the setpoint of period ``k``: the latest setpoint stamped ``<= t_k``, known once a
setpoint stamped ``>= t_k`` has arrived (the setpoint node publishes ahead, a held stream). Real time: the
law steps once per feedback sample, as soon as it arrives (sample-triggered, as a controller on
hardware runs on its sensor's sample), with the latest setpoint; the law is discretised at
``rate``, so the plant must sample at that rate (a mismatch is warned about). Its latency is
measured: callback entry to command published, and the feedback's stamp to command published
(the transport included), p50/p99 in ``/diagnostics`` and at stop.

Safety: a setpoint that is NaN/inf is refused (the previous one is kept) and counted; one outside
``+/- stroke_limit`` is clamped to the limit and counted (both WARN, throttled). Feedback older
than ``feedback_timeout`` (real time) gives the safe output 0 V (valve neutral), published every
half timeout, and a WARN. The first feedback, and feedback that comes back, reset the law
bumplessly at the measured position.
"""
from __future__ import annotations

import gc
import math
import time
from collections import deque

from diagnostic_msgs.msg import DiagnosticStatus
from pneuservo_design.controller_io import load_controller
from pneuservo_design.discrete import TwoDofLaw
from rclpy.clock import Clock, ClockType
from rclpy.executors import Executor
from rclpy.node import Node
from sensor_msgs.msg import JointState

from . import contract as c
from .common import (Diagnostics, ParamSpec, declare_params, help_text, period_index, run_node, running,
                     set_fifo_priority, write_status)
from .pacing import WindowStats

__all__ = ['ControllerNode', 'main', 'params']

WARN_THROTTLE = 2.0    # s between two WARN lines of the same kind


def params() -> list[ParamSpec]:
    """The controller node's parameters."""
    return [
        ParamSpec('controller', 'wide', 'controller YAML: a path or a name in config/controllers', read_only=True),
        ParamSpec('mode', 'lockstep', 'timing mode: lockstep or realtime', choices=c.MODES, read_only=True),
        ParamSpec('rate', 1000.0, 'control rate, Hz (lockstep: must equal the plant rate)', 1.0, 10000.0,
                  read_only=True),
        ParamSpec('valve_limit', 10.0, 'valve command saturation, V', 0.01, 100.0, read_only=True),
        ParamSpec('stroke_limit', 0.025, 'setpoints beyond +/- this are clamped to it, m', 1e-4, 1.0),
        ParamSpec('feedback_timeout', 0.05, 'realtime: feedback older than this -> 0 V (valve neutral), s',
                  1e-3, 10.0),
        ParamSpec('rt_priority', 50, 'realtime: run the node under SCHED_FIFO at this priority (0: normal '
                  'scheduling), like ros2_control\'s thread_priority; a WARN if not permitted', 0, 99,
                  read_only=True),
        ParamSpec('status_file', '', 'write a JSON status (counts, real-time latency) here when the node stops',
                  read_only=True),
        ParamSpec('setpoint_source', 'topic', 'topic: setpoints from the setpoint topic (lockstep waits for '
                  'them); hold: hold the initial position', choices=('topic', 'hold'), read_only=True),
    ]


class ControllerNode(Node):
    """Thin wrapper: parameters -> :class:`TwoDofLaw`; feedback + setpoint -> ``step()`` -> command."""

    def __init__(self) -> None:
        super().__init__('controller')
        self.p = declare_params(self, params())
        try:
            spec = load_controller(self.p['controller'])
        except ValueError as exc:                                # ControllerConfigError
            raise ValueError(f'parameter controller: {exc}') from None
        self.law = TwoDofLaw(spec, rate=self.p['rate'], valve_limit=self.p['valve_limit'])
        self.mode = self.p['mode']
        self.period_ns = int(round(1e9 / self.p['rate']))
        self._pub = self.create_publisher(JointState, c.VALVE_COMMAND, c.signal_qos(self.mode))
        # feedback: newest sample also for a late (re)start, so a restarted controller resumes
        self.create_subscription(JointState, c.JOINT_STATE, self._on_feedback, c.input_qos(self.mode, 1))
        if self.p['setpoint_source'] == 'topic':
            self.create_subscription(JointState, c.SETPOINT, self._on_setpoint,
                                     c.input_qos(self.mode, c.LOCKSTEP_DEPTH))
        self.diag = Diagnostics(self, 'controller')
        self._msg = JointState(name=['valve'], effort=[0.0])
        self.compute_latency = WindowStats()      # callback entry -> command published, s
        self.feedback_latency = WindowStats()     # feedback stamp -> command published, s (wall stamps)
        self.feedback_interval = WindowStats(1000)
        self._y_stamp_ns: int | None = None
        self._rate_warned = False
        self.counts = {'commands': 0, 'commands_resent': 0, 'setpoints_refused': 0, 'setpoints_clamped': 0,
                       'stale_feedback': 0}
        self._setpoints: deque[tuple[int, float]] = deque()   # lockstep: (period, setpoint) not yet due
        self._sp_horizon = -1                   # lockstep: newest setpoint period seen
        self._setpoint: float | None = None     # latest valid setpoint
        self._pending: list[tuple[int, float, object]] = []   # lockstep: states waiting for a setpoint
        self._y: float | None = None
        self._y_wall = -math.inf
        self._last_k = -1
        self._last_cmd: float | None = None
        self._stale = False
        if self.mode == 'realtime':
            # the law runs on each feedback sample; this wall timer only watches for stale feedback
            self.create_timer(self.p['feedback_timeout'] / 2, self._check_stale,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: waiting for feedback ({spec.name}, {self.law.rate:g} Hz)')
        self.get_logger().info(
            f'{self.mode} at {self.law.rate:g} Hz in {self.get_namespace()}: controller {spec.name} ({spec.path}, '
            f'case {spec.case}, K order {spec.K.order}, F order {spec.F.order}, anti-windup {self.law.anti_windup}), '
            f'valve limit {self.p["valve_limit"]:g} V, stroke limit {self.p["stroke_limit"]:g} m, setpoints from '
            f'{self.p["setpoint_source"]}' + (f', feedback timeout {self.p["feedback_timeout"]:g} s, law stepped on '
                                              'each feedback sample' if self.mode == 'realtime' else ''))

    # -- setpoints ----------------------------------------------------------------------------
    def _valid_setpoint(self, msg: JointState) -> float | None:
        r = msg.position[0] if len(msg.position) >= 1 else math.nan
        if not math.isfinite(r):
            self.counts['setpoints_refused'] += 1
            self.get_logger().warning(f'refused setpoint {list(msg.position)!r}: expected a finite position[0] (m); '
                                      f'keeping {self._setpoint!r} ({self.counts["setpoints_refused"]} refused)',
                                      throttle_duration_sec=WARN_THROTTLE)
            return None
        lim = self.p['stroke_limit']
        if abs(r) > lim:
            self.counts['setpoints_clamped'] += 1
            self.get_logger().warning(f'clamped setpoint {r:g} m to {math.copysign(lim, r):g} m (stroke limit '
                                      f'{lim:g} m; {self.counts["setpoints_clamped"]} clamped)',
                                      throttle_duration_sec=WARN_THROTTLE)
            r = math.copysign(lim, r)
        return r

    def _on_setpoint(self, msg: JointState) -> None:
        r = self._valid_setpoint(msg)
        if self.mode == 'realtime':
            if r is not None:
                self._setpoint = r
            return
        k = period_index(msg.header.stamp, self.period_ns)
        self._sp_horizon = max(self._sp_horizon, k)
        if r is not None:           # refused: the previous valid setpoint holds
            self._setpoints.append((k, r))
        self._drain()

    # -- feedback -----------------------------------------------------------------------------
    def _on_feedback(self, msg: JointState) -> None:
        t_in = time.perf_counter()
        y = msg.position[0] if len(msg.position) >= 1 else math.nan
        if not math.isfinite(y):
            return
        if self._y is None:
            self.law.reset(y, y)                 # bumpless start at the current position
            if self._setpoint is None:
                self._setpoint = y
            self.diag.set(DiagnosticStatus.OK, f'{self.mode}: running')
            self.get_logger().info(f'first feedback at {y:.6f} m: law reset there (bumpless start)')
        self._y = y
        self._y_wall = time.monotonic()
        if self.mode == 'realtime':
            self._realtime_step(msg, t_in)
            return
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

    def _realtime_step(self, msg: JointState, t_in: float) -> None:
        """Real time: one law step per feedback sample, published at once; latency measured."""
        stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        if self._stale:
            self._stale = False
            self.law.reset(self._setpoint, self._y)   # resume without a jump
            self.diag.set(DiagnosticStatus.OK, 'realtime: feedback back')
            self.get_logger().info(f'feedback back at {self._y:.6f} m: law reset there (bumpless)')
        if self._y_stamp_ns is not None and stamp_ns > self._y_stamp_ns:
            self.feedback_interval.add((stamp_ns - self._y_stamp_ns) * 1e-9)
            self._check_rate()
        self._y_stamp_ns = stamp_ns
        u = self.law.step(self._setpoint, self._y)
        self._publish(u, self.get_clock().now().to_msg())
        self.compute_latency.add(time.perf_counter() - t_in)
        self.feedback_latency.add((time.time_ns() - stamp_ns) * 1e-9)   # the plant stamps with system time

    def _check_rate(self) -> None:
        n = self.feedback_interval.count
        if self._rate_warned or n < 200 or n % 200:
            return
        (median,) = self.feedback_interval.quantiles((0.5,))
        if abs(median * self.law.rate - 1.0) > 0.1:
            self._rate_warned = True
            self.get_logger().warning(f'feedback arrives every {1e3 * median:.3f} ms (median) but the law is '
                                      f'discretised at {self.law.rate:g} Hz ({1e3 / self.law.rate:.3f} ms): set the '
                                      'controller rate to the plant rate')

    def _drain(self) -> None:
        """Lockstep: answer every pending state whose setpoint is known, in order."""
        while self._pending:
            k, y, stamp = self._pending[0]
            if self.p['setpoint_source'] == 'topic':
                if self._sp_horizon < k:
                    return                  # the setpoint of period k is not known yet
                while self._setpoints and self._setpoints[0][0] <= k:
                    self._setpoint = self._setpoints.popleft()[1]
            r = self._setpoint
            self._pending.pop(0)
            self._last_k = k
            self._last_cmd = self.law.step(r, y)
            self._publish(self._last_cmd, stamp)

    def _check_stale(self) -> None:
        """Real time: feedback older than ``feedback_timeout`` -> 0 V (valve neutral), re-sent each check."""
        if self._y is None or time.monotonic() - self._y_wall <= self.p['feedback_timeout']:
            return
        if not self._stale:
            self._stale = True
            self.counts['stale_feedback'] += 1
            self.diag.set(DiagnosticStatus.WARN, 'feedback stale: valve neutral (0 V)')
            self.get_logger().warning(f'feedback older than {self.p["feedback_timeout"]:g} s: valve neutral (0 V) '
                                      'until it comes back', throttle_duration_sec=WARN_THROTTLE)
        self._publish(0.0, self.get_clock().now().to_msg())

    def _publish(self, u: float, stamp: object) -> None:
        msg = self._msg                          # reused: filling a message costs less than building one
        msg.effort[0] = u
        msg.header.stamp = stamp
        self._pub.publish(msg)
        self.counts['commands'] += 1
        self.diag.publish(stamp=stamp, fill=self._diag_values)

    def latency(self) -> dict[str, float | int]:
        """Real-time latency statistics (s): compute (callback entry -> published) and feedback
        (the feedback's stamp -> published), p50/p99 of the last 10000 and the max."""
        return {**self.compute_latency.summary('compute_latency'), **self.feedback_latency.summary('feedback_latency')}

    def _diag_values(self) -> dict[str, object]:
        return {**self.counts, 'saturated': self.law.saturated, **self.latency()}

    def destroy_node(self) -> None:
        write_status(self.p['status_file'], {'counts': self.counts, 'latency': self.latency(), 'mode': self.mode})
        super().destroy_node()

    def stop_summary(self) -> str:
        text = (f'{self.counts["commands"]} commands, {self.counts["setpoints_refused"]} setpoints refused, '
                f'{self.counts["setpoints_clamped"]} clamped, {self.counts["stale_feedback"]} stale-feedback episodes')
        lat = self.latency()
        if lat:
            text += (f', latency compute p50/p99 {1e6 * lat["compute_latency_p50_s"]:.0f}/'
                     f'{1e6 * lat["compute_latency_p99_s"]:.0f} us, feedback stamp to command p50/p99 '
                     f'{1e6 * lat["feedback_latency_p50_s"]:.0f}/{1e6 * lat["feedback_latency_p99_s"]:.0f} us')
        return text


def _loop(node: ControllerNode, executor: Executor) -> None:
    """Spin until stopped; in real time with the collector frozen and paused, as in the plant, so
    that a collection never lands between a feedback sample and its command (it runs at stop)."""
    if node.mode == 'realtime':
        gc.freeze()
        gc.disable()
        err = set_fifo_priority(node.p['rt_priority'])
        if err:
            node.get_logger().warning(f'{err}; running with normal scheduling')
        elif node.p['rt_priority']:
            node.get_logger().info(f'SCHED_FIFO priority {node.p["rt_priority"]}')
    while running(node):
        executor.spin_once(timeout_sec=0.1)


def main(args: list[str] | None = None) -> int:
    return run_node(ControllerNode, args, _loop, name='controller',
                    help=lambda: help_text('controller', __doc__.splitlines()[0], params()))


if __name__ == '__main__':
    raise SystemExit(main())
