"""``plant`` node: the nonlinear cylinder of pneuservo_sim in the loop.

Publishes (relative names, SI units, stamped): ``joint_state`` (sensor_msgs/JointState: measured
position m, velocity m/s, pneumatic force A(P_a - P_b) N as effort), ``chamber_a/pressure`` and
``chamber_b/pressure`` (sensor_msgs/FluidPressure, Pa absolute), ``/diagnostics`` and, in
lockstep, ``/clock``. Subscribes ``valve_command`` (sensor_msgs/JointState, effort[0] = valve
voltage V) and ``load_force`` (geometry_msgs/WrenchStamped, force.x N).

Modes
-----
``lockstep``: the plant owns simulated time. It publishes the state at ``t_k = k T`` with
``/clock = t_k`` and advances over ``[t_k, t_k + T)`` only once the command stamped ``t_k`` (and,
with ``load_force_source: topic``, the load force stamped ``t_k``) has arrived. Waiting longer
than ``watchdog_timeout`` of wall time is reported as an error diagnostic; it neither skips nor
gives up. ``realtime``: paced by the wall clock at ``rate``, holding the latest command (ZOH);
period errors are measured and deadline misses counted; no command for ``watchdog_timeout`` puts
the valve to neutral (0 V) with an error diagnostic until commands come back.
"""
from __future__ import annotations

import gc
import math
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from pneuservo_sim.errors import ConfigError, ParameterError
from pneuservo_sim.params import PlantParams, load_plant_config
from pneuservo_sim.plant import Plant, PlantState
from pneuservo_sim.sensor import Potentiometer
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState

from .common import (CLOCK_QOS, LATEST_QOS, MODES, SIGNAL_DEPTH, SIGNAL_QOS, Diagnostics, ParamSpec,
                     declare_params, input_qos, mapping_param, period_index, run_node, running, stamp_of,
                     write_status)

__all__ = ['PlantNode', 'main']

TOPICS = ('joint_state', 'chamber_a/pressure', 'chamber_b/pressure')
SPIN_MARGIN = 1e-3     # s before a real-time deadline after which no callback is started


def _specs() -> list[ParamSpec]:
    return [
        ParamSpec('mode', 'lockstep', 'timing mode: lockstep (plant owns /clock) or realtime (wall clock)',
                  choices=MODES, read_only=True),
        ParamSpec('rate', 1000.0, 'control/step rate, Hz', 1.0, 10000.0, read_only=True),
        ParamSpec('substeps', 10, 'RK4 sub-steps per period', 1, 1000, read_only=True),
        ParamSpec('duration', 0.0, 'stop stepping after this much simulated time, s (0: run until stopped)',
                  0.0, 1e6, read_only=True),
        ParamSpec('plant_config', '', 'plant YAML (empty: config/plant.yaml of the install)', read_only=True),
        ParamSpec('plant', '', 'YAML mapping of plant parameter overrides, e.g. "{supply_pressure: 6e5}"',
                  read_only=True),
        ParamSpec('load_mass', 0.0, 'load mass, kg (0: the config/override value); may change while running',
                  0.0, 1000.0),
        ParamSpec('initial_position', 0.0, 'piston position at start, m (0 = mid-stroke)', -0.5, 0.5,
                  read_only=True),
        ParamSpec('watchdog_timeout', 0.1, 'realtime: no command for this long -> valve neutral; '
                  'lockstep: waiting this long (wall) for a command -> error diagnostic, s', 1e-3, 60.0),
        ParamSpec('load_force_source', 'topic', 'topic: F_L from load_force (lockstep waits for it); none: F_L = 0',
                  choices=('topic', 'none'), read_only=True),
        ParamSpec('min_subscribers', 1, 'start once joint_state has this many subscribers and valve_command a '
                  'publisher (lockstep always; realtime with wait_for_loop)', 0, 100,
                  read_only=True),
        ParamSpec('wait_for_loop', False, 'realtime: start the clock only once the loop is connected '
                  '(min_subscribers, a valve_command publisher); false: at once, controller or not',
                  read_only=True),
        ParamSpec('joint_name', 'piston', 'JointState joint name', read_only=True),
        ParamSpec('status_file', '', 'write a JSON status (steps, messages published) here', read_only=True),
    ]


class PlantNode(Node):
    """Thin wrapper: parameters -> :class:`pneuservo_sim.plant.Plant`; inputs -> ``step()`` -> messages."""

    def __init__(self) -> None:
        super().__init__('plant')
        self.p = declare_params(self, _specs(), self._on_change)
        try:
            overrides = dict(mapping_param(self.p['plant'], 'plant'))
            self._cfg = load_plant_config(self.p['plant_config'] or None, overrides)
            params = self._params_with_mass(self.p['load_mass'])
        except (ConfigError, ParameterError) as exc:
            raise ValueError(str(exc)) from None
        self.mode = self.p['mode']
        self.dt = 1.0 / self.p['rate']
        self.period_ns = int(round(1e9 * self.dt))
        self.n_steps = int(round(self.p['duration'] * self.p['rate'])) if self.p['duration'] > 0 else -1
        self.plant = Plant(params, substeps=self.p['substeps'], position=self.p['initial_position'])
        self.sensor = Potentiometer.from_params(params)
        self._js = JointState(name=[self.p['joint_name']], position=[0.0], velocity=[0.0], effort=[0.0])
        self._pa_msg = FluidPressure()
        self._pa_msg.header.frame_id = 'chamber_a'
        self._pb_msg = FluidPressure()
        self._pb_msg.header.frame_id = 'chamber_b'
        self._clock_msg = Clock()
        self._pub_js = self.create_publisher(JointState, 'joint_state', SIGNAL_QOS)
        self._pub_pa = self.create_publisher(FluidPressure, 'chamber_a/pressure', SIGNAL_QOS)
        self._pub_pb = self.create_publisher(FluidPressure, 'chamber_b/pressure', SIGNAL_QOS)
        self._pub_clock = self.create_publisher(Clock, '/clock', CLOCK_QOS) if self.mode == 'lockstep' else None
        self.create_subscription(JointState, 'valve_command', self._on_command, LATEST_QOS)
        if self.p['load_force_source'] == 'topic':
            self.create_subscription(WrenchStamped, 'load_force', self._on_force, input_qos(self.mode, SIGNAL_DEPTH))
        self.diag = Diagnostics(self, 'plant')
        self.k = 0                      # period index of the state last published
        self.started = False
        self.finished = False
        self._u = 0.0
        self._fl = 0.0
        self._u_k: float | None = None  # lockstep: command for period k
        self._forces: dict[int, float] = {}
        self._last_cmd_wall = time.monotonic()
        self._wait_since = time.monotonic()
        self.counts = {'commands_refused': 0, 'commands_stale': 0, 'lockstep_waits_reported': 0,
                       'states_resent': 0, 'watchdog_trips': 0, 'deadline_misses': 0}
        self.published_topics = {t: 0 for t in TOPICS}
        self.period_errors: list[float] = []
        self._wall_start = self._wall_run = 0.0
        self.watchdog_tripped = False
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: waiting to start')

    # -- parameters ---------------------------------------------------------------------------
    def _params_with_mass(self, load_mass: float) -> PlantParams:
        nominal = self._cfg.nominal
        return nominal if load_mass == 0.0 else nominal.replace(load_mass=load_mass)

    def _on_change(self, new: dict[str, float]) -> str | None:
        if 'load_mass' in new:
            try:
                params = self._params_with_mass(new['load_mass'])
            except ParameterError as exc:
                return str(exc)
            self.plant.set_params(params)      # from the next step on, state kept
        return None

    # -- inputs -------------------------------------------------------------------------------
    def _on_command(self, msg: JointState) -> None:
        u = msg.effort[0] if len(msg.effort) == 1 else math.nan
        if not math.isfinite(u):
            self.counts['commands_refused'] += 1
            return
        self._last_cmd_wall = time.monotonic()
        if self.mode == 'realtime':
            self._u = u
            return
        k = period_index(msg.header.stamp, self.period_ns)
        if k != self.k or not self.started or self.finished:
            self.counts['commands_stale'] += 1      # answers an older state (e.g. a restarted controller)
            return
        self._u_k = u
        self._advance()

    def _on_force(self, msg: WrenchStamped) -> None:
        f = msg.wrench.force.x
        if not math.isfinite(f):
            self.counts['commands_refused'] += 1
            return
        if self.mode == 'realtime':
            self._fl = f
            return
        k = period_index(msg.header.stamp, self.period_ns)
        if k >= self.k:
            self._forces[k] = f
            self._advance()

    # -- lockstep -----------------------------------------------------------------------------
    def start(self) -> None:
        """Publish the initial state (and /clock) at t = 0."""
        self.started = True
        self._wall_start = time.monotonic()
        self._wait_since = self._last_cmd_wall = time.monotonic()   # the watchdog counts from the start
        self._publish(self.plant.state, 0 if self.mode == 'lockstep' else self.get_clock().now().nanoseconds)
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: running')

    def _advance(self) -> None:
        if self._u_k is None:
            return
        if self._pub_clock is not None and self.p['load_force_source'] == 'topic':
            if self.k not in self._forces:
                return
            fl = self._forces.pop(self.k)
        else:
            fl = 0.0
        u = self._u_k
        self._u_k = None
        s = self.plant.step(u, fl, self.dt)
        self.k += 1
        self._wait_since = time.monotonic()
        if self.diag.level != DiagnosticStatus.OK:
            self.diag.set(DiagnosticStatus.OK, 'lockstep: running')
        self._publish(s, self.k * self.period_ns)
        if self.k == self.n_steps:
            self._finish()

    def check_lockstep_wait(self) -> None:
        waited = time.monotonic() - self._wait_since
        if self.started and not self.finished and waited > self.p['watchdog_timeout']:
            what = 'command' if self._u_k is None else 'load force'
            self.counts['lockstep_waits_reported'] += 1
            self._wait_since = time.monotonic()
            action = 'still waiting'
            if self._u_k is None:
                # the command may have been lost: send the state again; the controller answers a
                # repeated state with the command it computed for it (its law does not step twice)
                self._pub_js.publish(self._js)
                self.published_topics['joint_state'] += 1
                self.counts['states_resent'] += 1
                action = 'state re-sent, waiting'
            self.diag.values.update(self._diag_values())
            self.diag.set(DiagnosticStatus.ERROR, f'lockstep: no {what} for t={self.k * self.dt:.6f} s after '
                          f'{waited:.3f} s wall; {action} (not skipping)')

    # -- realtime -----------------------------------------------------------------------------
    def tick(self, period_error: float) -> None:
        """One real-time period: watchdog, step with the held command, publish."""
        self.period_errors.append(period_error)
        silent = time.monotonic() - self._last_cmd_wall
        if silent > self.p['watchdog_timeout']:
            if not self.watchdog_tripped:
                self.watchdog_tripped = True
                self.counts['watchdog_trips'] += 1
                self.diag.set(DiagnosticStatus.ERROR, f'watchdog: no valve command for {silent:.4f} s '
                              f'(> {self.p["watchdog_timeout"]} s): valve neutral')
            u = 0.0
        else:
            if self.watchdog_tripped:
                self.watchdog_tripped = False
                self.diag.set(DiagnosticStatus.OK, 'realtime: commands back')
            u = self._u
        s = self.plant.step(u, self._fl, self.dt)
        self.k += 1
        self._publish(s, self.get_clock().now().nanoseconds)
        if self.k == self.n_steps:
            self._finish()

    # -- output -------------------------------------------------------------------------------
    def _publish(self, s: PlantState, ns: int) -> None:
        # joint_state first: the controller answers it while the plant publishes the rest. The
        # message objects are reused (constructing rclpy messages costs more than filling them).
        stamp = stamp_of(ns)
        js = self._js
        js.header.stamp = stamp
        js.position[0] = self.sensor.measure_position(s.position)
        js.velocity[0] = s.velocity
        js.effort[0] = s.force
        self._pub_js.publish(js)
        if self._pub_clock is not None:
            self._clock_msg.clock = stamp
            self._pub_clock.publish(self._clock_msg)
        for pub, m, value in ((self._pub_pa, self._pa_msg, s.pressure_a), (self._pub_pb, self._pb_msg, s.pressure_b)):
            m.header.stamp = stamp
            m.fluid_pressure = value
            pub.publish(m)
        for t in TOPICS:
            self.published_topics[t] += 1
        self.diag.publish(stamp=stamp, fill=self._diag_values)

    def _diag_values(self) -> dict[str, object]:
        return {**self.counts, 'step': self.k, 'time_s': f'{self.k * self.dt:.6f}',
                'load_mass_kg': self.plant.params.load_mass, **self.timing()}

    def timing(self) -> dict[str, float]:
        """Real-time period error statistics (s): p50/p99/max of |error|."""
        if not self.period_errors:
            return {}
        e = np.abs(np.asarray(self.period_errors))
        return {'period_error_p50_s': float(np.percentile(e, 50)), 'period_error_p99_s': float(np.percentile(e, 99)),
                'period_error_max_s': float(e.max())}

    def _finish(self) -> None:
        self.finished = True
        self._wall_run = time.monotonic() - self._wall_start
        self.diag.values.update(self._diag_values())
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: finished after {self.k} steps')
        self.write_status()

    def write_status(self) -> None:
        write_status(self.p['status_file'], {
            'finished': self.finished, 'steps': self.k, 'mode': self.mode,
            'published': dict(self.published_topics), 'counts': self.counts, 'timing': self.timing(),
            'run_wall_s': self._wall_run, 'steps_per_s': self.k / self._wall_run if self._wall_run else None})

    def destroy_node(self) -> None:
        self.write_status()
        super().destroy_node()


def _ready_to_start(node: PlantNode) -> bool:
    if node.mode == 'realtime' and not node.p['wait_for_loop']:
        return True
    if node.count_publishers('valve_command') < 1:
        return False
    if node.p['load_force_source'] == 'topic' and node.mode == 'lockstep' and node.count_publishers('load_force') < 1:
        return False
    return node.count_subscribers('joint_state') >= node.p['min_subscribers']


def _wait_for_loop(node: PlantNode, executor: SingleThreadedExecutor) -> bool:
    """Spin until the loop is connected (:func:`_ready_to_start`); False if asked to stop first.

    Lockstep always waits; real time with ``wait_for_loop`` (``sil`` sets it): a real-time plant
    that starts its clock before the controller has loaded runs its first seconds with the valve
    neutral (measured: a 2 s SIL run on this machine ended before the setpoint node had started).
    """
    while not _ready_to_start(node):
        if not running(node):
            return False
        executor.spin_once(timeout_sec=0.02)
        node.diag.publish()
    return True


def _loop(node: PlantNode, executor: SingleThreadedExecutor) -> None:
    if not _wait_for_loop(node, executor):
        return
    if node.mode == 'lockstep':
        node.start()
        while running(node):
            executor.spin_once(timeout_sec=0.05)
            node.check_lockstep_wait()
            node.diag.publish()
        return
    # realtime: handle messages in spin_once until SPIN_MARGIN before the deadline (a callback
    # then cannot run into it), busy-wait the rest, tick. The collector is frozen and paused so a
    # collection cannot land on a deadline; it runs when the node stops.
    gc.freeze()
    gc.disable()
    # (SCHED_FIFO was measured to make it worse: a busy-waiting FIFO thread hits the kernel's RT
    # throttling, 50 ms stalls and ~5 % missed ticks, against ~0.1 % with normal scheduling.)
    node.start()
    period = node.dt
    nxt = time.monotonic() + period
    while running(node):
        remaining = nxt - time.monotonic()
        if remaining > SPIN_MARGIN:
            executor.spin_once(timeout_sec=remaining - SPIN_MARGIN)
            continue
        while time.monotonic() < nxt:
            pass
        late = time.monotonic() - nxt
        missed = int(late // period)
        node.counts['deadline_misses'] += missed
        if not node.finished:
            node.tick(late)
        nxt += (missed + 1) * period


def main(args: list[str] | None = None) -> int:
    return run_node(PlantNode, args, _loop)


if __name__ == '__main__':
    raise SystemExit(main())
