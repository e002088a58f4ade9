"""``controller`` node: the discrete 2-DOF law in the loop (:class:`pneuservo_sim.loop.controller_core.ControllerCore`).

Subscribes ``setpoint`` (sensor_msgs/JointState, position[0] = piston setpoint m) and
``joint_state`` (the plant's; position[0] = measured position m) and, only when the controller
file has a pressure feedback (version 2, ``pressure:``), ``chamber_a/pressure`` and
``chamber_b/pressure`` (sensor_msgs/FluidPressure, Pa; paired with the state by stamp). Publishes ``valve_command``
(sensor_msgs/JointState, name ``valve``, effort[0] = valve voltage V) and ``/diagnostics``. The
law comes from a controller YAML written by ``pneuservo-design``, discretised at the node's
``rate``. Pairing, the setpoint guard, stale feedback and the bumpless resets are the core's; in
real time this node also measures the latency, callback entry to command published and feedback
stamp to command published (the transport included), p50/p99 in ``/diagnostics`` and at stop.
"""
from __future__ import annotations

import gc
import time

from pneuservo_sim.loop import contract as c
from pneuservo_sim.loop.controller_core import Command, ControllerCore
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.law import TwoDofLaw
from pneuservo_sim.loop.pacing import WindowStats
from rclpy.clock import Clock, ClockType
from rclpy.executors import Executor
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState

from .diagnostics import Diagnostics
from .messages import fluid_pressure_of, joint_state_of, ns_of, qos
from .params import declare_params, help_text, load_schema
from .runner import log_events, run_node, running, set_fifo_priority, write_status
from .wire import JointStateWriter

__all__ = ['ControllerNode', 'main']


class ControllerNode(Node):
    """Parameters -> :class:`TwoDofLaw` and :class:`ControllerCore`; messages -> core calls -> commands."""

    def __init__(self) -> None:
        super().__init__('controller')
        self.p = declare_params(self, load_schema('controller'), self._on_change)
        try:
            spec = load_controller(self.p['controller'])
        except ValueError as exc:                                # ControllerConfigError
            raise ValueError(f'parameter controller: {exc}') from None
        law = TwoDofLaw(spec, rate=self.p['rate'], valve_limit=self.p['valve_limit'])
        self.mode = self.p['mode']
        self.core = ControllerCore(law, mode=self.mode, setpoint_limit=self.p['setpoint_limit'],
                                   feedback_timeout=self.p['feedback_timeout'],
                                   setpoints=self.p['setpoint_source'] != 'hold',
                                   latest_setpoints=self.p['setpoint_source'] == 'latest',
                                   run_duration=self.p['duration'])
        self._pub = self.create_publisher(JointState, c.VALVE_COMMAND, qos(c.signal_qos(self.mode)))
        # feedback: newest sample also for a late (re)start, so a restarted controller resumes
        # the hot inputs as CDR bytes, read by :mod:`.wire` (cheaper than rclpy's message objects)
        self.create_subscription(JointState, c.JOINT_STATE, self._on_feedback, qos(c.input_qos(self.mode, 1)),
                                 raw=True)
        if self.core.uses_pressure:              # the state's pressures: the same QoS as the state
            for chamber, topic in enumerate((c.PRESSURE_A, c.PRESSURE_B)):
                self.create_subscription(FluidPressure, topic, self._pressure_callback(chamber),
                                         qos(c.input_qos(self.mode, 1)), raw=True)
        if self.core.use_setpoints:
            # latest: a volatile reader, which matches every reliable writer (ros2 topic pub, rqt,
            # Foxglove, and the setpoint node); topic in lockstep: transient local, for the lead
            mode = 'realtime' if self.p['setpoint_source'] == 'latest' else self.mode
            self.create_subscription(JointState, c.SETPOINT, self._on_setpoint,
                                     qos(c.input_qos(mode, c.LOCKSTEP_DEPTH)))
        self.diag = Diagnostics(self, 'controller')
        self._msg = JointStateWriter(c.VALVE, ('effort',))      # commands as CDR bytes (:mod:`.wire`)
        self.compute_latency = WindowStats()      # callback entry -> command published, s
        self.feedback_latency = WindowStats()     # feedback stamp -> command published, s (wall stamps)
        if self.mode == 'realtime':
            # the law runs on each feedback sample; this wall timer only watches for stale feedback
            self.create_timer(self.p['feedback_timeout'] / 2, self._check_stale,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._shown = self.core.status
        self.diag.show(self._shown)
        self.get_logger().info(
            f'{self.mode} at {law.rate:g} Hz in {self.get_namespace()}: controller {spec.name} ({spec.path}, case '
            f'{spec.case}, K order {spec.K.order}, F order {spec.F.order}'
            + (f', pressure feedback H order {spec.H.order} on {c.PRESSURE_A} - {c.PRESSURE_B}' if spec.H else '')
            + f', anti-windup {law.anti_windup}), valve '
            f'limit {self.p["valve_limit"]:g} V, setpoint limit {self.p["setpoint_limit"]:g} m, setpoints from '
            f'{self.p["setpoint_source"]}' + (f', feedback timeout {self.p["feedback_timeout"]:g} s, law stepped on '
                                              'each feedback sample' if self.mode == 'realtime' else ''))

    def _on_change(self, new: dict[str, float]) -> None:
        self.core.setpoint_limit = new.get('setpoint_limit', self.core.setpoint_limit)
        self.core.feedback_timeout = new.get('feedback_timeout', self.core.feedback_timeout)

    # -- messages <-> core -----------------------------------------------------------------------
    def _on_setpoint(self, msg: JointState) -> None:
        self._send(self.core.setpoint(msg.position[0] if len(msg.position) >= 1 else float('nan'),
                                      ns_of(msg.header.stamp)))

    def _pressure_callback(self, chamber: int):  # noqa: ANN202 - a subscription callback
        def on_pressure(data: bytes) -> None:
            stamp_ns, value = fluid_pressure_of(data)
            self._send(self.core.pressure(chamber, value, stamp_ns))
        return on_pressure

    def _on_feedback(self, data: bytes) -> None:
        t_in = time.perf_counter()
        stamp_ns, position, _, _ = joint_state_of(data)
        cmds = self.core.feedback(position[0] if position else float('nan'), stamp_ns)
        self._send(cmds)
        if self.mode == 'realtime' and cmds:
            self.compute_latency.add(time.perf_counter() - t_in)
            self.feedback_latency.add((time.time_ns() - stamp_ns) * 1e-9)   # the plant stamps with system time

    def _check_stale(self) -> None:
        cmd = self.core.check_stale()
        self._send([cmd] if cmd is not None else [])

    def _send(self, cmds: list[Command]) -> None:
        for cmd in cmds:
            stamp_ns = cmd.stamp_ns if cmd.stamp_ns is not None else self.get_clock().now().nanoseconds
            self._pub.publish(self._msg.pack(stamp_ns, cmd.u))
            self.diag.publish(stamp=stamp_ns, fill=self._diag_values)
        if self.core.events:
            log_events(self, self.core.events)
        if self.core.status is not self._shown:
            self._shown = self.core.status
            self.diag.show(self._shown)

    # -- figures -----------------------------------------------------------------------------------
    def latency(self) -> dict[str, float | int]:
        """Real-time latency (s): compute and feedback, p50/p99 of the last 10000 and the max."""
        return {**self.compute_latency.summary('compute_latency'), **self.feedback_latency.summary('feedback_latency')}

    def _diag_values(self) -> dict[str, object]:
        return {**self.core.counts, 'saturated': self.core.law.saturated, **self.latency()}

    def stop_summary(self) -> str:
        lat = self.latency()
        return self.core.summary() + (
            f', latency compute p50/p99 {1e6 * lat["compute_latency_p50_s"]:.0f}/'
            f'{1e6 * lat["compute_latency_p99_s"]:.0f} us, feedback stamp to command p50/p99 '
            f'{1e6 * lat["feedback_latency_p50_s"]:.0f}/{1e6 * lat["feedback_latency_p99_s"]:.0f} us' if lat else '')

    def run_warning(self) -> str | None:
        """The WARN at stop of a degraded real-time run (:meth:`ControllerCore.run_warning`)."""
        return self.core.run_warning()

    def destroy_node(self) -> None:
        write_status(self.p['status_file'], {'counts': self.core.counts, 'latency': self.latency(), 'mode': self.mode})
        super().destroy_node()


def _loop(node: ControllerNode, executor: Executor) -> None:
    """Spin until stopped; in real time with the collector frozen and paused, as in the plant, so
    that a collection never lands between a feedback sample and its command (it runs at stop),
    under SCHED_FIFO if permitted (``rt_priority``)."""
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
                    help=lambda: help_text('controller', __doc__, load_schema('controller')))


if __name__ == '__main__':
    raise SystemExit(main())
