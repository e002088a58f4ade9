"""``plant`` node: the nonlinear cylinder in the loop (:class:`pneuservo_sim.loop.plant_core.PlantCore`).

Publishes (relative names, SI units, stamped): ``joint_state`` (sensor_msgs/JointState: measured
position m, velocity m/s, pneumatic force A(P_a - P_b) N as effort), ``chamber_a/pressure`` and
``chamber_b/pressure`` (sensor_msgs/FluidPressure, Pa absolute), ``/diagnostics`` and, in
lockstep, ``/clock``. Subscribes ``valve_command`` (sensor_msgs/JointState, effort[0] = valve
voltage V) and ``load_force`` (geometry_msgs/WrenchStamped, force.x N). The protocol (lockstep
pairing, waits and re-sends, the real-time watchdog and deadlines) is the core's; this node
converts messages and paces the loop.
"""
from __future__ import annotations

import gc
import math
import time

from geometry_msgs.msg import WrenchStamped
from pneuservo_sim.errors import ConfigError, ParameterError
from pneuservo_sim.loop import contract as c
from pneuservo_sim.loop.pacing import run_paced
from pneuservo_sim.loop.plant_core import PlantCore, PlantSample
from pneuservo_sim.plant_config import load_plant_config
from rclpy.executors import Executor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState

from .diagnostics import Diagnostics
from .messages import joint_state_of, ns_of, qos, stamp_of
from .params import declare_params, help_text, load_schema, mapping_param
from .runner import log_events, run_node, running, write_status
from .wire import FluidPressureWriter, JointStateWriter

__all__ = ['PlantNode', 'main', 'LINGER_S']

LINGER_S = 0.5      # exit_after_duration: what is still in flight reaches the recorder first


class PlantNode(Node):
    """Parameters -> :class:`PlantCore`; messages -> core calls -> messages."""

    def __init__(self) -> None:
        super().__init__('plant')
        self.p = declare_params(self, load_schema('plant'), self._on_change)
        try:
            self._cfg = load_plant_config(self.p['plant_config'] or None, dict(mapping_param(self.p['plant'], 'plant')))
            params = self._cfg.nominal.replace(load_mass=self.p['load_mass']) if self.p['load_mass'] else self._cfg.nominal
        except (ConfigError, ParameterError, ValueError) as exc:   # mapping_param raises ValueError
            raise ValueError(f'parameter plant_config/plant: {exc}') from None
        self.mode = self.p['mode']
        rate = self.p['rate']
        self.core = PlantCore(params, mode=self.mode, rate=rate, substeps=self.p['substeps'],
                              initial_position=self.p['initial_position'], watchdog_timeout=self.p['watchdog_timeout'],
                              load_force=self.p['load_force_source'] == 'topic',
                              n_steps=int(round(self.p['duration'] * rate)) if self.p['duration'] > 0 else -1,
                              spin_margin=self.p['spin_margin'])
        # the states and pressures as CDR bytes packed into templates (:mod:`.wire`): a typed
        # message costs more to fill and serialize than the plant costs to step
        self._js = JointStateWriter(self.p['joint_name'])
        self._js_bytes = self._js.pack(0, 0.0, 0.0, 0.0)
        variance = params.pressure_noise_std ** 2                     # Pa^2, the transducers' noise
        self._pa, self._pb = FluidPressureWriter('chamber_a', variance), FluidPressureWriter('chamber_b', variance)
        self._clock_msg = Clock()
        sq = qos(c.signal_qos(self.mode))
        self._pubs = [self.create_publisher(JointState, c.JOINT_STATE, sq),
                      self.create_publisher(FluidPressure, c.PRESSURE_A, sq),
                      self.create_publisher(FluidPressure, c.PRESSURE_B, sq)]
        self.published = {t: 0 for t in (c.JOINT_STATE, c.PRESSURE_A, c.PRESSURE_B)}
        self._pub_clock = self.create_publisher(Clock, c.CLOCK, qos(c.clock_qos())) if self.mode == 'lockstep' else None
        # commands: volatile in both modes (a restarted controller's stale answers are refused by stamp)
        self.create_subscription(JointState, c.VALVE_COMMAND, self._on_command, qos(c.input_qos('realtime', 100)),
                                 raw=True)
        if self.core.load_force:
            self.create_subscription(WrenchStamped, c.LOAD_FORCE, self._on_force,
                                     qos(c.input_qos(self.mode, c.LOCKSTEP_DEPTH)))
        self.diag = Diagnostics(self, 'plant')
        self._shown = self.core.status
        self.diag.show(self._shown)
        self._wall_start = self._wall_run = self._unix_start = 0.0
        self._exit_at = math.inf                  # exit_after_duration: wall time to stop at
        self.get_logger().info(
            f'{self.mode} at {rate:g} Hz in {self.get_namespace()}: plant config {self._cfg.source}, load mass '
            f'{params.load_mass:g} kg, valve {params.valve_model}'
            + (f', {params.friction_model} friction F_c {params.coulomb_friction:g} N, F_s {params.static_friction:g} N'
               if params.coulomb_friction > 0.0 or params.static_friction > 0.0 else '')
            + f', {self.p["substeps"]} RK4 sub-steps, watchdog '
            f'{self.p["watchdog_timeout"]:g} s, load force from {self.p["load_force_source"]}'
            + (f', /clock every {self.p["clock_every"]} period(s)' if self.mode == 'lockstep' else
               f', deadline loop busy-waits the last {1e6 * self.core.pacer.margin:.0f} us of each period')
            + (f', {self.core.n_steps} steps' if self.core.n_steps > 0 else ''))

    def _on_change(self, new: dict[str, float]) -> str | None:
        if 'load_mass' in new:
            try:
                self.core.set_params(self._cfg.nominal.replace(load_mass=new['load_mass'] or
                                                               self._cfg.nominal.load_mass))
            except ParameterError as exc:
                return str(exc)
        return None

    # -- messages <-> core -----------------------------------------------------------------------
    def _on_command(self, data: bytes) -> None:
        stamp_ns, _, _, effort = joint_state_of(data)
        self._after(self.core.command(effort[0] if len(effort) == 1 else math.nan, stamp_ns))

    def _on_force(self, msg: WrenchStamped) -> None:
        self._after(self.core.force(msg.wrench.force.x, ns_of(msg.header.stamp)))

    def _after(self, sample: PlantSample | None) -> None:
        if sample is not None:
            self._publish(sample)
            if self.core.finished:
                self._finish()
        if self.core.events:
            log_events(self, self.core.events)
        if self.core.status is not self._shown:
            self._shown = self.core.status
            self.diag.show(self._shown)

    def _publish(self, s: PlantSample) -> None:
        # joint_state first: the controller answers it while the plant publishes the rest
        ns = s.stamp_ns
        self._js_bytes = self._js.pack(ns, s.measured, s.velocity, s.force)
        pubs = self._pubs
        pubs[0].publish(self._js_bytes)
        if self._pub_clock is not None and self.core.k % self.p['clock_every'] == 0:
            self._clock_msg.clock = stamp_of(ns)
            self._pub_clock.publish(self._clock_msg)
        pubs[1].publish(self._pa.pack(ns, s.pressure_a))
        pubs[2].publish(self._pb.pack(ns, s.pressure_b))
        published = self.published
        for t in published:
            published[t] += 1
        self.diag.publish(stamp=ns, fill=self.core.values)

    def start(self) -> None:
        self._wall_start, self._unix_start = time.monotonic(), time.time()
        self._after(self.core.start(0 if self.mode == 'lockstep' else self.get_clock().now().nanoseconds))

    def check_lockstep_wait(self) -> None:
        if self.core.check_wait():
            self._pubs[0].publish(self._js_bytes)        # the state again: its command may be lost
            self.published[c.JOINT_STATE] += 1
            self.diag.values.update(self.core.values())
        self._after(None)

    def tick(self) -> None:
        if not self.core.finished:
            self._after(self.core.tick(self.get_clock().now().nanoseconds))

    # -- stop --------------------------------------------------------------------------------------
    def stop_summary(self) -> str:
        return self.core.summary()

    def run_warning(self) -> str | None:
        """The WARN at stop of a degraded real-time run (:meth:`PlantCore.run_warning`)."""
        return self.core.run_warning()

    def _finish(self) -> None:
        self._wall_run = time.monotonic() - self._wall_start
        self.diag.values.update(self.core.values())
        self.get_logger().info(f'finished: {self.core.summary()}')
        self.write_status()
        if self.p['exit_after_duration']:
            self._exit_at = time.monotonic() + LINGER_S
            self.get_logger().info(f'exit_after_duration: stopping in {LINGER_S:g} s')

    def keep_running(self) -> bool:
        """:func:`running`, and with ``exit_after_duration`` not past the linger after the end."""
        return running(self) and time.monotonic() < self._exit_at

    def write_status(self) -> None:
        write_status(self.p['status_file'], {**self.core.status_doc(self._wall_run, self._unix_start),
                                             'published': dict(self.published)})

    def destroy_node(self) -> None:
        self.write_status()
        super().destroy_node()


def _ready(node: PlantNode) -> bool:
    if node.mode == 'realtime' and not node.p['wait_for_loop']:
        return True
    if node.count_publishers(c.VALVE_COMMAND) < 1:
        return False
    if node.core.load_force and node.mode == 'lockstep' and node.count_publishers(c.LOAD_FORCE) < 1:
        return False
    return node.count_subscribers(c.JOINT_STATE) >= node.p['min_subscribers']


def _loop(node: PlantNode, executor: Executor) -> None:
    """Wait until the loop is connected (lockstep always; real time with ``wait_for_loop``, which
    ``sil`` sets: a plant that starts its clock before the controller has loaded runs its first
    seconds with the valve neutral), then step: lockstep on messages, real time paced by
    :func:`~pneuservo_sim.loop.pacing.run_paced` with the collector frozen and paused, so a
    collection cannot land on a deadline (it runs when the node stops). SCHED_FIFO was measured to
    make the busy-waiting plant worse: the kernel's RT throttling, 50 ms stalls, ~5 % missed ticks."""
    while not _ready(node):
        if not running(node):
            return
        executor.spin_once(timeout_sec=0.02)
        node.diag.publish()
    if node.mode == 'lockstep':
        node.start()
        while node.keep_running():
            executor.spin_once(timeout_sec=0.05)
            node.check_lockstep_wait()
            node.diag.publish()
        return
    gc.freeze()
    gc.disable()
    node.start()
    run_paced(node.core.pacer, lambda timeout: executor.spin_once(timeout_sec=timeout), node.tick,
              node.keep_running, lambda: node.core.waiting_for_command)


def main(args: list[str] | None = None) -> int:
    return run_node(PlantNode, args, _loop, name='plant',
                    help=lambda: help_text('plant', __doc__, load_schema('plant')))


if __name__ == '__main__':
    raise SystemExit(main())
