"""The lockstep protocol, once: period indices, held streams and how a signal source publishes one.

Lockstep time is the plant's: period ``k`` starts at :math:`t_k = k T`. Every message carries the
stamp of the period it belongs to, so the receivers pair by stamp, never by arrival.

A *held stream* (the setpoint and the load force) is a zero-order hold: a sample stamped
:math:`t_j` with value :math:`v_j` holds until the next sample. The source publishes a sample
where the value changes and always one at the end of each batch it covers, so a receiver that
holds a sample stamped :math:`\\ge t_i` knows the value of period ``i``: the latest one stamped
:math:`\\le t_i` (one reliable writer delivers in order). A constant stretch costs one message
per batch, not one per period.

No ROS here: stamps are integer nanoseconds; the nodes convert messages.
"""
from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Iterator

__all__ = ['period_index', 'HeldStream', 'HeldSource', 'run_counts']


def period_index(stamp_ns: int, period_ns: int) -> int:
    """Period ``k`` of a stamp :math:`k T` in ns (the nearest, so stamps need not be exact)."""
    return (stamp_ns + period_ns // 2) // period_ns


def run_counts(steps: int, clock_every: int) -> dict[str, int]:
    """Messages a lockstep run of ``steps`` periods publishes, without losses: the states
    :math:`t_0 .. t_n` (``states``), one command per state (``commands``) and ``/clock`` with every
    ``clock_every``-th state (``clock``). A state re-sent after a lost command comes on top."""
    n = steps + 1
    return {'states': n, 'commands': n, 'clock': (n - 1) // clock_every + 1}


class HeldStream:
    """The receiving end of a held stream.

    Parameters
    ----------
    initial
        The value before the first sample (``None``: unknown until one arrives).

    Notes
    -----
    :meth:`add` takes samples in stamp order; a refused sample (``value=None``: NaN on the wire)
    still moves the horizon, so the previous value holds for its period instead of stalling the
    loop. :meth:`known` says whether period ``k``'s value is decided, :meth:`value` returns it
    and drops the samples it has passed.
    """

    def __init__(self, initial: float | None = None) -> None:
        self._due: deque[tuple[int, float]] = deque()
        self.horizon = -1
        self.current = initial

    def add(self, k: int, value: float | None) -> None:
        """A sample for period ``k`` (``None``: refused, the previous value holds)."""
        self.horizon = max(self.horizon, k)
        if value is not None:
            self._due.append((k, value))

    def known(self, k: int) -> bool:
        """Whether the value of period ``k`` is decided (a sample stamped at or after it is in)."""
        return self.horizon >= k

    def value(self, k: int) -> float | None:
        """The value of period ``k``: the latest sample stamped at or before it (call once known)."""
        while self._due and self._due[0][0] <= k:
            self.current = self._due.popleft()[1]
        return self.current


class HeldSource:
    """The sending end: which samples of ``profile`` to publish when the clock reaches period ``k``.

    Parameters
    ----------
    profile
        Value as a function of time, s -> signal.
    dt
        Period T, s.
    lead
        Periods covered ahead of the clock (at least the plant's ``/clock`` interval, so the loop
        never waits on the source).
    last
        Last period to cover (``-1``: no end).
    """

    def __init__(self, profile: Callable[[float], float], dt: float, lead: int, last: int = -1) -> None:
        self.profile = profile
        self.dt = dt
        self.lead = lead
        self.last = last
        self.next_k = 0
        self._sent: float | None = None

    @property
    def finished(self) -> bool:
        """True once every period up to ``last`` is covered."""
        return self.last >= 0 and self.next_k > self.last

    def on_clock(self, k: int) -> Iterator[tuple[int, float]]:
        """Samples ``(j, value)`` to publish for the clock at period ``k``: the periods up to
        ``k + lead`` (or ``last``) not yet covered, where the value changes and at the batch's end.
        A non-finite value is skipped (the previous one holds, as a receiver would refuse it)."""
        end = k + self.lead if self.last < 0 else min(k + self.lead, self.last)
        while self.next_k <= end:
            j = self.next_k
            v = self.profile(j * self.dt)                 # t_j = j T, as the offline loop computes it
            if (j == end or v != self._sent) and math.isfinite(v):
                self._sent = v
                yield j, v
            self.next_k += 1
