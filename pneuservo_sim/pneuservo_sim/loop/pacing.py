"""Real-time pacing: deadline accounting and bounded statistics (no ROS here, clock injected).

A node that runs for an hour at 1 kHz takes 3.6 M samples of its period error; keeping them all
and sorting them at every diagnostics publish is what a loop must not do. :class:`WindowStats`
keeps the last ``capacity`` samples in a preallocated ring (O(1) per sample, fixed memory) plus
the all-time count and maximum, and computes quantiles of the window on demand.
"""
from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

__all__ = ['WindowStats', 'Pacer', 'SPIN_MARGIN', 'run_paced']

SPIN_MARGIN = 3e-4   # s before a deadline after which no new wait for callbacks is started


class WindowStats:
    """Quantiles of the last ``capacity`` samples, count and maximum of all of them.

    Parameters
    ----------
    capacity
        Size of the window (samples kept); memory is ``8 * capacity`` bytes, allocated once.

    Notes
    -----
    ``quantiles(q)`` is ``numpy.quantile`` (linear interpolation) of the window, i.e. exact for
    runs of at most ``capacity`` samples and the recent behaviour for longer ones.
    """

    def __init__(self, capacity: int = 10_000) -> None:
        if capacity < 1:
            raise ValueError(f'capacity: expected a positive integer, got {capacity!r}')
        self._buf = np.zeros(int(capacity))
        self._n = 0
        self.maximum = -np.inf

    @property
    def capacity(self) -> int:
        return int(self._buf.size)

    @property
    def count(self) -> int:
        """Samples added since the start (not only those in the window)."""
        return self._n

    def add(self, x: float) -> None:
        self._buf[self._n % self._buf.size] = x
        self._n += 1
        if x > self.maximum:
            self.maximum = x

    def window(self) -> np.ndarray:
        """A copy of the samples in the window, oldest first."""
        n, cap = self._n, self._buf.size
        if n <= cap:
            return self._buf[:n].copy()
        i = n % cap
        return np.concatenate([self._buf[i:], self._buf[:i]])

    def quantiles(self, qs: tuple[float, ...] = (0.5, 0.99)) -> tuple[float, ...]:
        """Quantiles of the window (NaN for each while empty)."""
        if self._n == 0:
            return tuple(float('nan') for _ in qs)
        data = self._buf[:min(self._n, self._buf.size)]
        return tuple(float(v) for v in np.quantile(data, qs))

    def summary(self, prefix: str, scale: float = 1.0) -> dict[str, float | int]:
        """``{prefix}_p50``, ``_p99``, ``_max`` (times ``scale``) and ``{prefix}_n``; empty if no sample."""
        if self._n == 0:
            return {}
        p50, p99 = self.quantiles((0.5, 0.99))
        return {f'{prefix}_p50_s': p50 * scale, f'{prefix}_p99_s': p99 * scale,
                f'{prefix}_max_s': float(self.maximum) * scale, f'{prefix}_n': self._n}


class Pacer:
    """Deadline accounting of a loop that ticks every ``period`` seconds and handles callbacks
    in between.

    The loop asks :meth:`budget` how long it may wait for callbacks (``spin_once`` with that
    timeout), then busy-waits the last ``margin`` seconds (:meth:`wait`) and calls :meth:`tick`
    at the deadline. ``margin`` covers how far ``spin_once`` overshoots its timeout (measured
    here: about 90 us at p50, 300 us at worst with rclpy 7.1.6), so a tick is not made late by
    the wait. :meth:`must_spin` is true until callbacks were handled once in the current period:
    however short the period, the loop then calls ``spin_once(0)`` once, so inputs are never
    starved (the earlier loop skipped spinning whenever less than 1 ms was left, which at 1 kHz
    was always: the plant never received a command).

    Parameters
    ----------
    period
        Tick period T, s.
    margin
        Busy-waited time before each deadline, s; capped at 0.4 T.
    clock
        Monotonic time source in seconds (injected for tests).

    Notes
    -----
    Deadlines are ``t_0 + k T``. A tick that is ``late`` seconds after its deadline records
    ``late`` in :attr:`errors` and skips ``floor(late / T)`` deadlines, counted in
    :attr:`missed`; the next deadline stays on the grid.
    """

    def __init__(self, period: float, margin: float = SPIN_MARGIN,
                 clock: Callable[[], float] = time.monotonic, window: int = 10_000) -> None:
        if not period > 0:
            raise ValueError(f'period: expected a positive number of seconds, got {period!r}')
        self.period = float(period)
        self.margin = min(float(margin), 0.4 * self.period)
        self.clock = clock
        self.errors = WindowStats(window)
        self.missed = 0
        self.ticks = 0
        self.next = float('nan')
        self._spun = False

    def start(self) -> None:
        """The first deadline is one period from now."""
        self.next = self.clock() + self.period
        self._spun = False

    def budget(self, waiting: bool = False) -> float:
        """Seconds the loop may still wait for callbacks before it must busy-wait (<= 0: none).

        ``waiting``: an input the period needs has not arrived yet (the plant's valve command);
        the loop then waits for callbacks up to the deadline itself, accepting that ``spin_once``
        may overshoot it, rather than busy-waiting while the command sits unread.
        """
        return self.next - (0.0 if waiting else self.margin) - self.clock()

    def must_spin(self) -> bool:
        """True if no callback has been handled in this period yet."""
        return not self._spun

    def spun(self) -> None:
        """Record that callbacks were handled in this period."""
        self._spun = True

    def wait(self) -> None:
        """Busy-wait until the deadline."""
        while self.clock() < self.next:
            pass

    def tick(self) -> float:
        """Account the tick that happens now; returns how late it is (s, >= 0)."""
        late = max(0.0, self.clock() - self.next)
        skipped = int(late // self.period)
        self.missed += skipped
        self.ticks += 1
        self.errors.add(late)
        self.next += (skipped + 1) * self.period
        self._spun = False
        return late


def run_paced(pacer: Pacer, spin: Callable[[float], None], tick: Callable[[], None], running: Callable[[], bool],
              waiting: Callable[[], bool] = lambda: False) -> None:
    """The real-time loop: wait for callbacks (``spin(timeout)``) while the budget lasts, at least
    once per period however short it is, busy-wait the margin, ``tick()`` at the deadline.

    Until the period's input is in (``waiting()``), the wait for callbacks goes on to the deadline
    itself: a late command is applied in its period at the cost of a tick up to ~0.1 ms late,
    instead of one period late. ``pacer.start()`` must have been called.
    """
    while running():
        budget = pacer.budget(waiting=waiting())
        if budget > 0 or pacer.must_spin():
            spin(max(budget, 0.0))
            pacer.spun()
            if budget > 0:
                continue
        pacer.wait()
        pacer.tick()
        tick()
