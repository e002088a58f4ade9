"""The plant's side of the loop protocol, without ROS: lockstep pairing, waits and re-sends, the
real-time watchdog and deadline accounting. The ``plant`` node adapts it to topics; the offline
closed loop drives it directly.

Lockstep: the core owns simulated time. :meth:`PlantCore.start` gives the state at :math:`t_0`;
the plant advances over :math:`[t_k, t_k + T)` only once the command stamped :math:`t_k` (and,
with a load-force stream, the force of period ``k``: :class:`~.lockstep.HeldStream`) is in, and
returns the state at :math:`t_{k+1}`. A command stamped for another period answers an older state
(a restarted controller) and is counted stale. Waiting longer than ``watchdog_timeout`` (wall,
injected clock) makes :meth:`PlantCore.check_wait` ask for the state to be sent again: the
controller answers a repeated state with the command it computed for it. It never skips.

Real time: :meth:`PlantCore.tick` steps once per period with the latest command (zero-order
hold); no command for ``watchdog_timeout`` puts the valve to neutral (0 V) until commands come
back. The watchdog arms at the first command: until then the valve is neutral and the status
says the plant waits for one (a plant started before its controller is a normal start, not an
error). The :class:`~.pacing.Pacer` accounts the deadlines in bounded memory. From the first
command on, :class:`~.health.Health` judges each second of periods (a new command, the deadline
met): the status says "running" with the figures, or "degraded", and :meth:`PlantCore.run_warning`
gives the end-of-run WARN of a degraded run.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import NamedTuple

from ..params import PlantParams
from ..plant import Plant, PlantState
from ..sensor import Potentiometer, PressureSensors
from .health import Health
from .lockstep import HeldStream, period_index
from .pacing import SPIN_MARGIN, Pacer

__all__ = ['PlantSample', 'PlantCore', 'OK', 'WARN', 'ERROR']

OK, WARN, ERROR = 'ok', 'warn', 'error'     # status levels (the node maps them to DiagnosticStatus)
WAITING = (OK, 'realtime: waiting for the first valve command (valve neutral)')


class PlantSample(NamedTuple):
    """What the plant publishes for one instant: stamp, measured position (m), velocity (m/s),
    pneumatic force :math:`A(P_a - P_b)` (N), the chamber pressure transducers' readings (Pa
    absolute, :class:`~pneuservo_sim.sensor.PressureSensors`) and the true position (m). A named
    tuple: one is made per period, in the real-time loop too."""

    stamp_ns: int
    measured: float
    velocity: float
    force: float
    pressure_a: float
    pressure_b: float
    position: float


class PlantCore:
    """Plant + potentiometer behind the loop protocol (see module notes).

    Parameters
    ----------
    params
        Plant parameters.
    mode
        ``'lockstep'`` or ``'realtime'``.
    rate
        Period rate, Hz.
    substeps, initial_position
        Passed to :class:`~pneuservo_sim.plant.Plant`.
    watchdog_timeout
        s of wall time (see module notes).
    load_force
        Whether a load-force stream drives F_L (lockstep waits for it); else F_L = 0.
    n_steps
        Stop after this many periods (-1: never).
    spin_margin
        Real time: see :class:`~.pacing.Pacer`.
    clock
        Monotonic wall time in seconds (injected for tests).

    Attributes
    ----------
    k : int
        Period of the state last given out.
    counts : dict
        Commands received, refused and stale, periods with a command, waits reported, states
        re-sent, watchdog trips.
    status : tuple
        ``(level, message)``, level one of :data:`OK`, :data:`WARN`, :data:`ERROR`.
    events : list
        ``(level, text)`` to log, appended as they happen; the adapter drains it.
    """

    def __init__(self, params: PlantParams, *, mode: str = 'lockstep', rate: float = 1000.0, substeps: int = 10,
                 initial_position: float = 0.0, watchdog_timeout: float = 0.1, load_force: bool = True,
                 n_steps: int = -1, spin_margin: float = SPIN_MARGIN,
                 clock: Callable[[], float] = time.monotonic) -> None:
        if mode not in ('lockstep', 'realtime'):
            raise ValueError(f"mode: expected 'lockstep' or 'realtime', got {mode!r}")
        self.mode = mode
        self.dt = 1.0 / rate
        self.period_ns = int(round(1e9 * self.dt))
        self.plant = Plant(params, substeps=substeps, position=initial_position)
        # one step of a throwaway copy loads the compiled kernel now, not in the first period
        # (numba's cache load took the first real-time periods past the controller's timeout)
        Plant(params, substeps=substeps, position=initial_position).step(0.0, 0.0, self.dt)
        self.sensor = Potentiometer.from_params(params)
        self.pressure_sensors = PressureSensors(params, rate)
        self.watchdog_timeout = watchdog_timeout
        self.load_force = load_force
        self.n_steps = n_steps
        self.clock = clock
        self.pacer = Pacer(self.dt, spin_margin, clock) if mode == 'realtime' else None
        self.k = 0
        self.started = self.finished = False
        self.counts = {'commands_received': 0, 'commands_refused': 0, 'commands_stale': 0,
                       'periods_with_command': 0, 'lockstep_waits_reported': 0, 'states_resent': 0,
                       'watchdog_trips': 0}
        self.status = (OK, f'{mode}: waiting to start')
        self.events: list[tuple[str, str]] = []
        self.watchdog_tripped = False
        self._u = 0.0                       # real time: the held command
        self._fl = 0.0                      # real time: the held force
        self._u_k: float | None = None      # lockstep: the command of period k
        self._forces = HeldStream(0.0)
        self._cmd_new = False
        self._first_cmd_tick: int | None = None
        self.health = Health('valve command', max(1, int(round(rate))))
        self._missed_seen = 0
        self._last_cmd_wall = self._wait_since = clock()

    # -- state ---------------------------------------------------------------------------------
    def set_params(self, params: PlantParams) -> None:
        """New parameters from the next step on (state kept)."""
        self.plant.set_params(params)
        self.pressure_sensors.set_params(params)

    def sample(self, stamp_ns: int, s: PlantState | None = None) -> PlantSample:
        """The current state (``s``, if the caller has it) as published, stamped ``stamp_ns``."""
        s = self.plant.state if s is None else s
        pa, pb = self.pressure_sensors.measure(s.pressure_a, s.pressure_b)
        return PlantSample(stamp_ns, self.sensor.measure_position(s.position), s.velocity, s.force, pa, pb,
                           s.position)

    def start(self, stamp_ns: int = 0) -> PlantSample:
        """Start at period 0; the state to publish (lockstep: stamped 0)."""
        self.started = True
        self._last_cmd_wall = self._wait_since = self.clock()    # the watchdog counts from the start
        if self.pacer is not None:
            self.pacer.start()
        self.status = WAITING if self.mode == 'realtime' and not self.counts['commands_received'] else \
            (OK, f'{self.mode}: running')
        return self.sample(stamp_ns)

    # -- inputs --------------------------------------------------------------------------------
    def command(self, u: float, stamp_ns: int) -> PlantSample | None:
        """A valve command (V) stamped ``stamp_ns``; lockstep: the next state if it completes a period."""
        if not math.isfinite(u):
            self.counts['commands_refused'] += 1
            self.events.append((WARN, f'refused valve command {u!r}: expected one finite effort (V); holding '
                                      f'{self._u:g} V ({self.counts["commands_refused"]} refused)'))
            return None
        self.counts['commands_received'] += 1
        self._last_cmd_wall = self.clock()
        if self.mode == 'realtime':
            self._u = u
            self._cmd_new = True
            return None
        if period_index(stamp_ns, self.period_ns) != self.k or not self.started or self.finished:
            self.counts['commands_stale'] += 1      # answers an older state (e.g. a restarted controller)
            return None
        self._u_k = u
        return self._advance()

    def force(self, f: float, stamp_ns: int) -> PlantSample | None:
        """A load force (N) stamped ``stamp_ns``; lockstep: the next state if it completes a period."""
        ok = math.isfinite(f)
        if not ok:
            self.counts['commands_refused'] += 1
            held = self._fl if self.mode == 'realtime' else self._forces.current
            self.events.append((WARN, f'refused load force {f!r}: expected a finite force (N); holding {held:g} N'))
        if self.mode == 'realtime':
            if ok:
                self._fl = f
            return None
        self._forces.add(period_index(stamp_ns, self.period_ns), f if ok else None)
        return self._advance()

    # -- lockstep ------------------------------------------------------------------------------
    def _advance(self) -> PlantSample | None:
        if self._u_k is None or not self.started or self.finished:
            return None
        if self.load_force:
            if not self._forces.known(self.k):
                return None
            fl = self._forces.value(self.k)
        else:
            fl = 0.0
        u, self._u_k = self._u_k, None
        self.counts['periods_with_command'] += 1
        s = self.plant.step(u, fl, self.dt)
        self.k += 1
        self._wait_since = self.clock()
        if self.status[0] != OK:
            self.status = (OK, 'lockstep: running')
        self._check_end()
        return self.sample(self.k * self.period_ns, s)

    def check_wait(self) -> bool:
        """Lockstep: report a wait longer than ``watchdog_timeout``; True if the state should be
        sent again (the command is the input missing: it may have been lost)."""
        waited = self.clock() - self._wait_since
        if not self.started or self.finished or waited <= self.watchdog_timeout:
            return False
        resend = self._u_k is None
        self.counts['lockstep_waits_reported'] += 1
        self._wait_since = self.clock()
        if resend:
            self.counts['states_resent'] += 1
        what, action = ('command', 'state re-sent, waiting') if resend else ('load force', 'still waiting')
        text = f'lockstep: no {what} for t={self.k * self.dt:.6f} s after {waited:.3f} s wall; {action} (not skipping)'
        self.status = (ERROR, text)
        self.events.append((WARN, text))
        return resend

    # -- real time -----------------------------------------------------------------------------
    def tick(self, stamp_ns: int) -> PlantSample:
        """One real-time period with the held command (the pacer has accounted its deadline)."""
        silent = self.clock() - self._last_cmd_wall
        if self.counts['commands_received'] == 0:      # not armed yet: neutral, and no error
            self.status = WAITING
            u = 0.0
        elif silent > self.watchdog_timeout:
            if not self.watchdog_tripped:
                self.watchdog_tripped = True
                self.counts['watchdog_trips'] += 1
                text = f'watchdog: no valve command for {silent:.4f} s (> {self.watchdog_timeout} s): valve neutral'
                self.status = (ERROR, text)
                self.events.append((ERROR, text))
            u = 0.0
        else:
            if self.watchdog_tripped:
                self.watchdog_tripped = False
                self.status = (OK, 'realtime: commands back')
                self.events.append((OK, 'valve commands back: watchdog cleared'))
            u = self._u
        got = self._cmd_new
        if got:
            self.counts['periods_with_command'] += 1
            self._cmd_new = False
            if self._first_cmd_tick is None:
                self._first_cmd_tick = self.k
        if self._first_cmd_tick is not None:
            missed = self.pacer.missed if self.pacer is not None else 0
            late, self._missed_seen = missed - self._missed_seen, missed
            if self._first_cmd_tick == self.k:
                late = 0                                  # the deadlines before the first command are not the run's
            if (self.health.add(1, 0 if got else 1, late) or self._first_cmd_tick == self.k) and not self.watchdog_tripped:
                self.status = self.health.status()
        s = self.plant.step(u, self._fl, self.dt)
        self.k += 1
        self._check_end()
        return self.sample(stamp_ns, s)

    @property
    def waiting_for_command(self) -> bool:
        """Real time: this period's command has not arrived yet."""
        return not self._cmd_new

    def _check_end(self) -> None:
        if self.k == self.n_steps:
            self.finished = True
            self.status = (OK, f'{self.mode}: finished after {self.k} steps')

    # -- figures -------------------------------------------------------------------------------
    def timing(self) -> dict[str, float]:
        """Real time: period errors (s, how late each tick was; p50/p99 of the last 10000 ticks,
        max and count of all, bounded memory) and the fraction of periods that applied a new
        command from the first one on (before it the controller had not matched the state topic)."""
        if self.pacer is None:
            return {}
        out: dict[str, float] = dict(self.pacer.errors.summary('period_error'))
        if self._first_cmd_tick is not None:
            periods = self.k - self._first_cmd_tick
            out['first_command_step'] = self._first_cmd_tick
            out['command_fraction'] = self.counts['periods_with_command'] / periods if periods > 0 else 1.0
        return out

    def run_warning(self) -> str | None:
        """Real time: the WARN text of a degraded run, with its figures (None if healthy or lockstep)."""
        return self.health.run_warning() if self.mode == 'realtime' else None

    def all_counts(self) -> dict[str, int]:
        """The counters, with the missed deadlines from the pacer (real time)."""
        return {**self.counts, 'deadline_misses': self.pacer.missed if self.pacer is not None else 0}

    def values(self) -> dict[str, object]:
        """Everything the diagnostics show."""
        return {**self.all_counts(), 'step': self.k, 'time_s': f'{self.k * self.dt:.6f}',
                'load_mass_kg': self.plant.params.load_mass, **self.timing()}

    def status_doc(self, run_wall_s: float, start_time_unix: float) -> dict[str, object]:
        """The JSON status of a run (``sil`` waits on it): steps, timing, counts, speed."""
        return {'finished': self.finished, 'steps': self.k, 'mode': self.mode,
                'position_m': self.plant.state.position, 'timing': self.timing(), 'counts': self.all_counts(),
                'run_wall_s': run_wall_s, 'steps_per_s': self.k / run_wall_s if run_wall_s else None,
                'start_time_unix': start_time_unix}

    def summary(self) -> str:
        """One line for the log at stop."""
        t = self.timing()
        text = (f'{self.k} steps ({self.k * self.dt:.3f} s simulated), {self.counts["periods_with_command"]} periods '
                f'with a new command' + (f' ({100 * t["command_fraction"]:.1f} % from the first one)'
                                         if 'command_fraction' in t else '')
                + f', {self.counts["watchdog_trips"]} watchdog trips')
        if 'period_error_p99_s' in t:
            text += (f', period error p99 {1e6 * t["period_error_p99_s"]:.1f} us, '
                     f'{self.all_counts()["deadline_misses"]} deadlines missed')
        return text
