"""The controller's side of the loop protocol, without ROS: the setpoint guard, pairing each state
with its setpoint, answers to re-sent states, stale feedback and the bumpless resets. The
``controller`` node adapts it to topics; the offline closed loop drives it directly.

Lockstep: every state stamped :math:`t_k` gets exactly one command stamped :math:`t_k`, computed
from that state and the setpoint of period ``k`` (a held stream: :class:`~.lockstep.HeldStream`),
as soon as both are known, in period order. A state sent again (its command was lost) gets the
same command again; the law does not step twice.

Real time: the law steps once per feedback sample, with the latest setpoint. Feedback older than
``feedback_timeout`` (wall, injected clock) gives the safe output 0 V (valve neutral); when it
comes back, and at the first feedback, the law is reset bumplessly at the measured position
(:meth:`~.law.TwoDofLaw.reset`), so the command resumes from 0 V without a jump. The feedback
stamps count the periods: :class:`~.health.Health` judges each second of them (a period without
a feedback sample is one the plant missed or the link lost), and the status says "running" with
the figures, or "degraded"; :meth:`ControllerCore.run_warning` is the end-of-run WARN.

With ``latest_setpoints`` a lockstep period takes the latest setpoint received instead, whatever
its stamp, and never waits for one: what a setpoint from ``ros2 topic pub`` (unstamped,
volatile) needs, at the price of exact pairing (such a run depends on arrival times).

Setpoints: NaN/inf is refused (the previous one holds), one beyond ``+/- setpoint_limit`` is clamped
to it; both are counted and reported as events.

Pressures (a law with pressure feedback, :attr:`~.law.TwoDofLaw.uses_pressure`): the plant stamps
both chamber readings with its state's stamp. In lockstep a state is answered only once both
readings of its period are in, so state and pressures are one sample whatever the arrival order
(and the ROS run still equals the offline run); in real time the law takes the latest readings.
A non-finite reading is refused (the previous one holds; before any valid reading of a chamber
the law steps with H at rest at 0 Pa, which contributes nothing). The bumpless reset puts the
pressure feedback at rest at the first valid load pressure it steps with.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import NamedTuple

from .health import Health
from .law import TwoDofLaw
from .lockstep import HeldStream, period_index
from .pacing import WindowStats
from .plant_core import OK, WARN

__all__ = ['Command', 'ControllerCore']

RATE_CHECK_SAMPLES = 200     # real time: feedback intervals between two checks of the rate
END_SLACK, END_SLACK_S = 0.1, 0.2   # real time: feedback stopping this close to the run's end is its end


class Command(NamedTuple):
    """A valve command (V); ``stamp_ns`` is the stamp of the state it answers (lockstep) or
    ``None``: stamp it now (real time)."""

    u: float
    stamp_ns: int | None


class ControllerCore:
    """The discrete law behind the loop protocol (see module notes).

    Parameters
    ----------
    law
        The discrete 2-DOF law, at the loop's rate.
    mode
        ``'lockstep'`` or ``'realtime'``.
    setpoint_limit
        Setpoints beyond ``+/-`` this are clamped, m (may change at run time).
    feedback_timeout
        Real time: feedback older than this gives 0 V, s.
    setpoints
        Whether a setpoint stream drives the law (lockstep waits for it); else the law holds the
        first measured position.
    latest_setpoints
        Lockstep: each period takes the latest setpoint received, without waiting (module notes).
    run_duration
        Real time: the run's duration, s (0: none). Feedback that stops after it (less 10 %, at
        least 0.2 s) is the end of the run (an OK event), not stale feedback (a WARN).
    clock
        Monotonic wall time in seconds (injected for tests).
    """

    def __init__(self, law: TwoDofLaw, *, mode: str = 'lockstep', setpoint_limit: float = 0.025,
                 feedback_timeout: float = 0.05, setpoints: bool = True, latest_setpoints: bool = False,
                 run_duration: float = 0.0, clock: Callable[[], float] = time.monotonic) -> None:
        if mode not in ('lockstep', 'realtime'):
            raise ValueError(f"mode: expected 'lockstep' or 'realtime', got {mode!r}")
        self.law = law
        self.mode = mode
        self.period_ns = int(round(1e9 / law.rate))
        self.setpoint_limit = setpoint_limit
        self.feedback_timeout = feedback_timeout
        self.use_setpoints = setpoints
        self.latest_setpoints = latest_setpoints
        self.run_duration = run_duration
        self._first_stamp_ns: int | None = None
        self.clock = clock
        self.counts = {'commands': 0, 'commands_resent': 0, 'setpoints_refused': 0, 'setpoints_clamped': 0,
                       'stale_feedback': 0}
        self.status = (OK, f'{mode}: waiting for feedback')
        self.events: list[tuple[str, str]] = []
        self.feedback_interval = WindowStats(1000)
        self.health = Health('feedback sample', max(1, int(round(law.rate))), deadlines=False)
        self._setpoints = HeldStream()
        self._setpoint: float | None = None      # real time: the latest valid setpoint
        self._pending: list[tuple[int, float, int]] = []   # lockstep: (period, y, stamp) waiting for a setpoint
        self._y: float | None = None
        self._y_wall = -math.inf
        self._y_stamp_ns: int | None = None
        self._last_k = -1
        self._last_cmd: float | None = None
        self._stale = False
        self._rate_warned = False
        self.uses_pressure = law.uses_pressure
        self.counts['pressures_refused'] = 0
        self._press: dict[int, list[float | None]] = {}   # lockstep: period -> [p_a, p_b] readings (Pa)
        self._p_latest: list[float | None] = [None, None]  # the latest valid readings (Pa)
        self._p_wall = -math.inf
        self._h_rest_due = True                  # put H at rest at the next pressure it steps with

    # -- setpoints -------------------------------------------------------------------------------
    def _guard(self, r: float) -> float | None:
        if not math.isfinite(r):
            self.counts['setpoints_refused'] += 1
            keep = self._setpoints.current if self.mode == 'lockstep' else self._setpoint
            self.events.append((WARN, f'refused setpoint {r!r}: expected a finite position (m); keeping {keep!r} '
                                      f'({self.counts["setpoints_refused"]} refused)'))
            return None
        lim = self.setpoint_limit
        if abs(r) > lim:
            self.counts['setpoints_clamped'] += 1
            self.events.append((WARN, f'clamped setpoint {r:g} m to {math.copysign(lim, r):g} m (stroke limit '
                                      f'{lim:g} m; {self.counts["setpoints_clamped"]} clamped)'))
            r = math.copysign(lim, r)
        return r

    def setpoint(self, r: float, stamp_ns: int) -> list[Command]:
        """A setpoint (m) stamped ``stamp_ns``; lockstep: the commands it lets through."""
        r_ok = self._guard(r)
        if self.mode == 'realtime':
            if r_ok is not None:
                self._setpoint = r_ok
            return []
        if self.latest_setpoints:
            if r_ok is not None:
                self._setpoints.current = r_ok       # from the next period answered on
            return []
        self._setpoints.add(period_index(stamp_ns, self.period_ns), r_ok)
        return self._drain()

    # -- pressures -------------------------------------------------------------------------------
    def pressure(self, chamber: int, value: float, stamp_ns: int) -> list[Command]:
        """The reading (Pa absolute) of chamber ``chamber`` (0: a, 1: b) stamped ``stamp_ns``;
        lockstep: the commands it lets through. Ignored by a position-only law."""
        if not self.uses_pressure:
            return []
        if not math.isfinite(value):
            self.counts['pressures_refused'] += 1
            keep = self._p_latest[chamber]
            self.events.append((WARN, f'refused chamber {"ab"[chamber]} pressure {value!r}: expected a finite '
                                      f'pressure (Pa); keeping {keep!r} ({self.counts["pressures_refused"]} refused)'))
            value = keep
        if value is not None:
            self._p_latest[chamber] = value
        self._p_wall = self.clock()
        if self.mode == 'realtime':
            return []
        k = period_index(stamp_ns, self.period_ns)
        if k > self._last_k:
            self._press.setdefault(k, [None, None])[chamber] = value if value is not None else math.nan
        return self._drain()

    def _pressure_of(self, k: int) -> float | None:
        """Lockstep: the load pressure :math:`p_a - p_b` of period ``k`` (Pa), ``None`` while a
        reading is missing."""
        pair = self._press.get(k)
        if pair is None or pair[0] is None or pair[1] is None:
            return None
        del self._press[k]
        for j in [j for j in self._press if j < k]:
            del self._press[j]                   # readings of periods no state will ask for
        return pair[0] - pair[1]

    def _step(self, r: float, y: float, p: float) -> float:
        if self.uses_pressure and not math.isfinite(p):
            # a chamber refused with no valid reading before: H at rest at 0 Pa adds nothing, and
            # is put at rest again at the first valid load pressure
            self.law.rest_pressure(0.0)
            self._h_rest_due = True
            return self.law.step(r, y, 0.0)
        if self.uses_pressure and self._h_rest_due:
            self._h_rest_due = False
            self.law.rest_pressure(p)
        return self.law.step(r, y, p)

    # -- feedback --------------------------------------------------------------------------------
    def feedback(self, y: float, stamp_ns: int) -> list[Command]:
        """A measured position (m) stamped ``stamp_ns``: the commands to publish."""
        if not math.isfinite(y):
            return []
        if self._y is None:
            self.law.reset(y)                    # bumpless start at the current position
            self._h_rest_due = True
            if self._setpoints.current is None:
                self._setpoints.current = y      # hold the position until a setpoint says otherwise
            if self._setpoint is None:
                self._setpoint = y
            self.status = (OK, f'{self.mode}: running')
            self.events.append((OK, f'first feedback at {y:.6f} m: law reset there (bumpless start)'))
        self._y = y
        self._y_wall = self.clock()
        if self.mode == 'realtime':
            return self._realtime_step(y, stamp_ns)
        k = period_index(stamp_ns, self.period_ns)
        if k > self._last_k and (not self._pending or k > self._pending[-1][0]):
            self._pending.append((k, y, stamp_ns))
            return self._drain()
        if k == self._last_k and self._last_cmd is not None:
            # the plant sent this state again (our command was lost): the same command again
            self.counts['commands_resent'] += 1
            return self._out(Command(self._last_cmd, stamp_ns))
        return []                                # older, or a re-sent state still waiting for its setpoint

    def _drain(self) -> list[Command]:
        """Lockstep: answer every pending state whose setpoint is known, in order."""
        out: list[Command] = []
        while self._pending:
            k, y, stamp = self._pending[0]
            if self.latest_setpoints:
                r = self._setpoints.current
            elif self.use_setpoints and not self._setpoints.known(k):
                break                            # the setpoint of period k is not known yet
            else:
                r = self._setpoints.value(k)
            p = 0.0
            if self.uses_pressure:
                got = self._pressure_of(k) if k in self._press else None
                if got is None:
                    break                        # a reading of period k is not in yet
                p = got
            self._pending.pop(0)
            self._last_k = k
            self._last_cmd = self._step(r, y, p)
            out.append(Command(self._last_cmd, stamp))
        return self._out(*out)

    def _realtime_step(self, y: float, stamp_ns: int) -> list[Command]:
        if self._stale:
            self._stale = False
            self.law.reset(y)                    # resume from 0 V without a jump
            self._h_rest_due = True
            self.status = (OK, 'realtime: feedback back')
            self.events.append((OK, f'feedback back at {y:.6f} m: law reset there (bumpless)'))
        if self._y_stamp_ns is not None and stamp_ns > self._y_stamp_ns:
            self.feedback_interval.add((stamp_ns - self._y_stamp_ns) * 1e-9)
            self._check_rate()
            periods = max(1, round((stamp_ns - self._y_stamp_ns) / self.period_ns))
            if self.health.add(periods, periods - 1):
                self.status = self.health.status()
        self._y_stamp_ns = stamp_ns
        if self._first_stamp_ns is None:
            self._first_stamp_ns = stamp_ns
        p = 0.0
        if self.uses_pressure:
            if self._p_latest[0] is None or self._p_latest[1] is None:
                return []                        # no reading of each chamber yet
            p = self._p_latest[0] - self._p_latest[1]
        return self._out(Command(self._step(self._setpoint, y, p), None))

    def _check_rate(self) -> None:
        n = self.feedback_interval.count
        if self._rate_warned or n < RATE_CHECK_SAMPLES or n % RATE_CHECK_SAMPLES:
            return
        # the lower quartile, not the median: a loaded plant that misses deadlines stretches many
        # intervals (a median of 1.22 ms was seen at 1 kHz), a plant at another rate all of them
        (typical,) = self.feedback_interval.quantiles((0.25,))
        if abs(typical * self.law.rate - 1.0) > 0.1:
            self._rate_warned = True
            self.events.append((WARN, f'feedback arrives every {1e3 * typical:.3f} ms (lower quartile) but the law is '
                                      f'discretised at {self.law.rate:g} Hz ({1e3 / self.law.rate:.3f} ms): set '
                                      'the controller rate to the plant rate'))

    def check_stale(self) -> Command | None:
        """Real time: 0 V (valve neutral) while the feedback is older than ``feedback_timeout``."""
        wall = min(self._y_wall, self._p_wall) if self.uses_pressure else self._y_wall
        if self._y is None or self.clock() - wall <= self.feedback_timeout:
            return None
        if not self._stale and self._run_ended():
            self._stale = True
            self.status = (OK, 'the run has ended (duration): valve neutral (0 V)')
            self.events.append((OK, f'feedback stopped after the run\'s duration ({self.run_duration:g} s): valve '
                                    'neutral (0 V)'))
        elif not self._stale:
            self._stale = True
            self.counts['stale_feedback'] += 1
            self.status = (WARN, 'feedback stale: valve neutral (0 V)')
            span = 0.0 if self._first_stamp_ns is None else (self._y_stamp_ns - self._first_stamp_ns) * 1e-9
            self.events.append((WARN, f'feedback older than {self.feedback_timeout:g} s: valve neutral (0 V) '
                                      f'until it comes back ({span:.3f} s of feedback so far)'))
        return self._out(Command(0.0, None))[0]

    def _run_ended(self) -> bool:
        """Real time: the feedback so far spans the run's duration, less :data:`END_SLACK` of it (at
        least :data:`END_SLACK_S`): the first states of a run reach a controller late (measured:
        2.91 s of feedback for a 3 s run started by ros2 launch)."""
        if self.run_duration <= 0.0 or self._first_stamp_ns is None or self._y_stamp_ns is None:
            return False
        slack = max(END_SLACK_S, END_SLACK * self.run_duration)
        return (self._y_stamp_ns - self._first_stamp_ns) * 1e-9 >= self.run_duration - slack

    def _out(self, *cmds: Command) -> list[Command]:
        self.counts['commands'] += len(cmds)
        return list(cmds)

    def run_warning(self) -> str | None:
        """Real time: the WARN text of a degraded run, with its figures (None if healthy or lockstep)."""
        return self.health.run_warning() if self.mode == 'realtime' else None

    def summary(self) -> str:
        """One line for the log at stop."""
        c = self.counts
        return (f'{c["commands"]} commands, {c["setpoints_refused"]} setpoints refused, {c["setpoints_clamped"]} '
                f'clamped, {c["stale_feedback"]} stale-feedback episodes')

