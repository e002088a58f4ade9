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
from collections import deque

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from pneuservo_sim.errors import ConfigError, ParameterError
from pneuservo_sim.params import PlantParams, load_plant_config
from pneuservo_sim.plant import Plant, PlantState
from pneuservo_sim.sensor import Potentiometer
from rclpy.executors import Executor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState

from . import contract as c
from .common import (Diagnostics, ParamSpec, declare_params, help_text, mapping_param, period_index, run_node,
                     running, stamp_of, write_status)
from .pacing import SPIN_MARGIN, Pacer

__all__ = ['PlantNode', 'main', 'params']

TOPICS = (c.JOINT_STATE, c.PRESSURE_A, c.PRESSURE_B)
WARN_THROTTLE = 2.0    # s between two WARN lines of the same kind


def params() -> list[ParamSpec]:
    """The plant node's parameters."""
    return [
        ParamSpec('mode', 'lockstep', 'timing mode: lockstep (plant owns /clock) or realtime (wall clock)',
                  choices=c.MODES, read_only=True),
        ParamSpec('rate', 1000.0, 'control/step rate, Hz', 1.0, 10000.0, read_only=True),
        ParamSpec('clock_every', 1, 'lockstep: publish /clock every this many periods (the stamps stay '
                  'exact; like ros2 bag play --clock, nodes then see time in steps of this many periods)', 1,
                  1000, read_only=True),
        ParamSpec('spin_margin', SPIN_MARGIN, 'realtime: the last this many seconds before each deadline are '
                  'busy-waited instead of waiting in spin_once (which overshoots its timeout by ~0.1 ms)',
                  0.0, 0.01, read_only=True),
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
        self.p = declare_params(self, params(), self._on_change)
        try:
            overrides = dict(mapping_param(self.p['plant'], 'plant'))
            self._cfg = load_plant_config(self.p['plant_config'] or None, overrides)
            pp = self._params_with_mass(self.p['load_mass'])
        except (ConfigError, ParameterError, ValueError) as exc:   # mapping_param raises ValueError
            raise ValueError(f'parameter plant_config/plant: {exc}') from None
        self.mode = self.p['mode']
        self.dt = 1.0 / self.p['rate']
        self.period_ns = int(round(1e9 * self.dt))
        self.n_steps = int(round(self.p['duration'] * self.p['rate'])) if self.p['duration'] > 0 else -1
        self.plant = Plant(pp, substeps=self.p['substeps'], position=self.p['initial_position'])
        self.sensor = Potentiometer.from_params(pp)
        self._js = JointState(name=[self.p['joint_name']], position=[0.0], velocity=[0.0], effort=[0.0])
        self._pa_msg = FluidPressure()
        self._pa_msg.header.frame_id = 'chamber_a'
        self._pb_msg = FluidPressure()
        self._pb_msg.header.frame_id = 'chamber_b'
        self._clock_msg = Clock()
        qos = c.signal_qos(self.mode)
        self._pub_js = self.create_publisher(JointState, c.JOINT_STATE, qos)
        self._pub_pa = self.create_publisher(FluidPressure, c.PRESSURE_A, qos)
        self._pub_pb = self.create_publisher(FluidPressure, c.PRESSURE_B, qos)
        self._pub_clock = self.create_publisher(Clock, c.CLOCK, c.clock_qos()) if self.mode == 'lockstep' else None
        self._clock_every = self.p['clock_every']
        # commands: volatile in both modes (a restarted controller's stale answers are refused by stamp)
        self.create_subscription(JointState, c.VALVE_COMMAND, self._on_command, c.input_qos('realtime', 100))
        if self.p['load_force_source'] == 'topic':
            self.create_subscription(WrenchStamped, c.LOAD_FORCE, self._on_force,
                                     c.input_qos(self.mode, c.LOCKSTEP_DEPTH))
        self.diag = Diagnostics(self, 'plant')
        self.k = 0                      # period index of the state last published
        self.started = False
        self.finished = False
        self._u = 0.0
        self._fl = 0.0
        self._u_k: float | None = None  # lockstep: command for period k
        self._forces: deque[tuple[int, float]] = deque()   # lockstep: (period, F_L) not yet due
        self._force_horizon = -1                # lockstep: newest load-force period seen
        self._last_cmd_wall = time.monotonic()
        self._wait_since = time.monotonic()
        self.counts = {'commands_received': 0, 'commands_refused': 0, 'commands_stale': 0,
                       'periods_with_command': 0, 'lockstep_waits_reported': 0, 'states_resent': 0,
                       'watchdog_trips': 0}
        self.published_topics = {t: 0 for t in TOPICS}
        self.pacer = Pacer(self.dt, self.p['spin_margin']) if self.mode == 'realtime' else None
        self._cmd_new = False
        self._first_cmd_tick: int | None = None
        self._wall_start = self._wall_run = self._unix_start = 0.0
        self.watchdog_tripped = False
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: waiting to start')
        self.get_logger().info(
            f'{self.mode} at {self.p["rate"]:g} Hz in {self.get_namespace()}: plant config '
            f'{self._cfg.source}'
            f', load mass {pp.load_mass:g} kg, valve {pp.valve_model}, {self.p["substeps"]} RK4 sub-steps, '
            f'watchdog {self.p["watchdog_timeout"]:g} s, load force from '
            f'{"topic" if self.p["load_force_source"] == "topic" else "none"}'
            + (f', /clock every {self._clock_every} period(s)' if self.mode == 'lockstep' else
               f', deadline loop busy-waits the last {1e6 * self.pacer.margin:.0f} us of each period')
            + (f', {self.n_steps} steps' if self.n_steps > 0 else ''))

    # -- parameters ---------------------------------------------------------------------------
    def _params_with_mass(self, load_mass: float) -> PlantParams:
        nominal = self._cfg.nominal
        return nominal if load_mass == 0.0 else nominal.replace(load_mass=load_mass)

    def _on_change(self, new: dict[str, float]) -> str | None:
        if 'load_mass' in new:
            try:
                pp = self._params_with_mass(new['load_mass'])
            except ParameterError as exc:
                return str(exc)
            self.plant.set_params(pp)      # from the next step on, state kept
        return None

    # -- inputs -------------------------------------------------------------------------------
    def _on_command(self, msg: JointState) -> None:
        u = msg.effort[0] if len(msg.effort) == 1 else math.nan
        if not math.isfinite(u):
            self.counts['commands_refused'] += 1
            self.get_logger().warning(f'refused valve command {list(msg.effort)!r}: expected one finite '
                                      f'effort (V); holding {self._u:g} V ({self.counts["commands_refused"]} refused)',
                                      throttle_duration_sec=WARN_THROTTLE)
            return
        self.counts['commands_received'] += 1
        self._last_cmd_wall = time.monotonic()
        if self.mode == 'realtime':
            self._u = u
            self._cmd_new = True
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
            if self.mode == 'lockstep':             # the previous force holds for this period
                self._force_horizon = max(self._force_horizon, period_index(msg.header.stamp, self.period_ns))
                self._advance()
            self.get_logger().warning(f'refused load force {f!r}: expected a finite force (N); holding {self._fl:g} N',
                                      throttle_duration_sec=WARN_THROTTLE)
            return
        if self.mode == 'realtime':
            self._fl = f
            return
        # lockstep: a held stream; the force of period k is the latest stamped <= t_k, known once
        # one stamped >= t_k has arrived (see signal_node)
        self._forces.append((period_index(msg.header.stamp, self.period_ns), f))
        self._force_horizon = max(self._force_horizon, self._forces[-1][0])
        self._advance()

    # -- lockstep -----------------------------------------------------------------------------
    def start(self) -> None:
        """Publish the initial state (and /clock) at t = 0."""
        self.started = True
        self._wall_start = time.monotonic()
        self._unix_start = time.time()
        self._wait_since = self._last_cmd_wall = time.monotonic()   # the watchdog counts from the start
        self._publish(self.plant.state, 0 if self.mode == 'lockstep' else self.get_clock().now().nanoseconds)
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: running')

    def _advance(self) -> None:
        if self._u_k is None:
            return
        if self._pub_clock is not None and self.p['load_force_source'] == 'topic':
            if self._force_horizon < self.k:
                return
            while self._forces and self._forces[0][0] <= self.k:
                self._fl = self._forces.popleft()[1]
            fl = self._fl
        else:
            fl = 0.0
        u = self._u_k
        self._u_k = None
        self.counts['periods_with_command'] += 1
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
                self.published_topics[c.JOINT_STATE] += 1
                self.counts['states_resent'] += 1
                action = 'state re-sent, waiting'
            self.diag.values.update(self._diag_values())
            text = f'lockstep: no {what} for t={self.k * self.dt:.6f} s after {waited:.3f} s wall; {action} (not skipping)'
            self.diag.set(DiagnosticStatus.ERROR, text)
            self.get_logger().warning(text, throttle_duration_sec=WARN_THROTTLE)

    # -- realtime -----------------------------------------------------------------------------
    def tick(self) -> None:
        """One real-time period (the pacer has accounted its deadline): watchdog, step with the held
        command, publish."""
        silent = time.monotonic() - self._last_cmd_wall
        if silent > self.p['watchdog_timeout']:
            if not self.watchdog_tripped:
                self.watchdog_tripped = True
                self.counts['watchdog_trips'] += 1
                text = f'watchdog: no valve command for {silent:.4f} s (> {self.p["watchdog_timeout"]} s): valve neutral'
                self.diag.set(DiagnosticStatus.ERROR, text)
                self.get_logger().error(text, throttle_duration_sec=WARN_THROTTLE)
            u = 0.0
        else:
            if self.watchdog_tripped:
                self.watchdog_tripped = False
                self.diag.set(DiagnosticStatus.OK, 'realtime: commands back')
                self.get_logger().info('valve commands back: watchdog cleared')
            u = self._u
        if self._cmd_new:
            self.counts['periods_with_command'] += 1
            self._cmd_new = False
            if self._first_cmd_tick is None:
                self._first_cmd_tick = self.k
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
        if self._pub_clock is not None and self.k % self._clock_every == 0:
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
        return {**self.all_counts(), 'step': self.k, 'time_s': f'{self.k * self.dt:.6f}',
                'load_mass_kg': self.plant.params.load_mass, **self.timing()}

    def timing(self) -> dict[str, float]:
        """Real-time period errors (s, how late each tick was): p50/p99 of the last 10000 ticks, max
        and count of all; bounded memory whatever the run length."""
        if self.pacer is None:
            return {}
        out: dict[str, float] = dict(self.pacer.errors.summary('period_error'))
        if self._first_cmd_tick is not None:
            # periods that applied a new command, from the first command on (before it, the
            # controller had not yet matched the plant's state topic)
            periods = self.k - self._first_cmd_tick
            out['first_command_step'] = self._first_cmd_tick
            out['command_fraction'] = self.counts['periods_with_command'] / periods if periods > 0 else 1.0
        return out

    def all_counts(self) -> dict[str, int]:
        """The counters, with the missed deadlines from the pacer (real time)."""
        return {**self.counts, 'deadline_misses': self.pacer.missed if self.pacer is not None else 0}

    def stop_summary(self) -> str:
        t = self.timing()
        text = (f'{self.k} steps ({self.k * self.dt:.3f} s simulated), {self.counts["periods_with_command"]} periods '
                f'with a new command' + (f' ({100 * t["command_fraction"]:.1f} % from the first one)'
                                         if 'command_fraction' in t else '')
                + f', {self.counts["watchdog_trips"]} watchdog trips')
        if 'period_error_p99_s' in t:
            text += (f', period error p99 {1e6 * t["period_error_p99_s"]:.1f} us, '
                     f'{self.all_counts()["deadline_misses"]} deadlines missed')
        return text

    def _finish(self) -> None:
        self.finished = True
        self._wall_run = time.monotonic() - self._wall_start
        self.diag.values.update(self._diag_values())
        self.diag.set(DiagnosticStatus.OK, f'{self.mode}: finished after {self.k} steps')
        self.get_logger().info(f'finished: {self.stop_summary()}')
        self.write_status()

    def write_status(self) -> None:
        write_status(self.p['status_file'], {
            'finished': self.finished, 'steps': self.k, 'mode': self.mode, 'position_m': self.plant.state.position,
            'published': dict(self.published_topics), 'timing': self.timing(), 'counts': self.all_counts(),
            'run_wall_s': self._wall_run, 'steps_per_s': self.k / self._wall_run if self._wall_run else None,
            'start_time_unix': self._unix_start})

    def destroy_node(self) -> None:
        self.write_status()
        super().destroy_node()


def _ready_to_start(node: PlantNode) -> bool:
    if node.mode == 'realtime' and not node.p['wait_for_loop']:
        return True
    if node.count_publishers(c.VALVE_COMMAND) < 1:
        return False
    if node.p['load_force_source'] == 'topic' and node.mode == 'lockstep' and node.count_publishers(c.LOAD_FORCE) < 1:
        return False
    return node.count_subscribers(c.JOINT_STATE) >= node.p['min_subscribers']


def _wait_for_loop(node: PlantNode, executor: Executor) -> bool:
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


def _loop(node: PlantNode, executor: Executor) -> None:
    if not _wait_for_loop(node, executor):
        return
    if node.mode == 'lockstep':
        node.start()
        while running(node):
            executor.spin_once(timeout_sec=0.05)
            node.check_lockstep_wait()
            node.diag.publish()
        return
    # realtime (pacing.Pacer): wait for callbacks in spin_once while the budget lasts, at least
    # once per period however short it is, busy-wait the margin, tick at the deadline. Until the
    # period's command is in, the wait goes on to the deadline itself (a late command is applied in
    # its period at the cost of a tick up to ~0.1 ms late, instead of one period late). The
    # collector is frozen and paused so a collection cannot land on a deadline; it runs when the
    # node stops. (SCHED_FIFO was measured to make it worse: a busy-waiting FIFO thread hits the
    # kernel's RT throttling, 50 ms stalls and ~5 % missed ticks.)
    gc.freeze()
    gc.disable()
    pacer = node.pacer
    node.start()
    pacer.start()
    while running(node):
        budget = pacer.budget(waiting=not node._cmd_new)
        if budget > 0 or pacer.must_spin():
            executor.spin_once(timeout_sec=max(budget, 0.0))
            pacer.spun()
            if budget > 0:
                continue
        pacer.wait()
        pacer.tick()
        if not node.finished:
            node.tick()


def main(args: list[str] | None = None) -> int:
    return run_node(PlantNode, args, _loop, name='plant',
                    help=lambda: help_text('plant', __doc__.splitlines()[0], params()))


if __name__ == '__main__':
    raise SystemExit(main())
