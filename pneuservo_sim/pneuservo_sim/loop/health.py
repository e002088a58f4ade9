"""Whether a real-time run is healthy, in one place for the plant, the controller and the metrics
of a bag (no ROS here).

A node counts its periods, those without a new input (the plant: a valve command; the controller:
a feedback sample) and the deadlines it missed. Over a window (one second of periods) and over the
whole run, the run is **degraded** when either fraction exceeds :data:`DEGRADED_FRACTION`:

.. math:: \\frac{n_{missing}}{n} > f_{deg} \\quad\\text{or}\\quad \\frac{n_{late}}{n} > f_{deg}.

The nodes show the window's verdict in ``/diagnostics`` (WARN while degraded) and log a WARN at
the end of a degraded run; ``pneuservo-metrics`` gives the same verdict from a bag's stamps.
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ['DEGRADED_FRACTION', 'Tally', 'Health', 'degraded_text']

DEGRADED_FRACTION = 0.01     # 1 % of the periods without a new input, or with a missed deadline


@dataclass
class Tally:
    """Periods counted, those without a new input, deadlines missed."""

    periods: int = 0
    missing: int = 0
    late: int = 0

    def degraded(self, threshold: float = DEGRADED_FRACTION) -> bool:
        """Whether more than ``threshold`` of the periods lacked an input or missed their deadline."""
        return self.periods > 0 and (self.missing > threshold * self.periods or self.late > threshold * self.periods)


def degraded_text(what: str, tally: Tally, deadlines: bool = True) -> str:
    """The figures of a tally in words: ``a new <what> in 95.8 % of 28654 periods, 369 deadlines
    missed (1.3 %)``."""
    n = max(tally.periods, 1)
    text = f'a new {what} in {100 * (1 - tally.missing / n):.1f} % of {tally.periods} periods'
    if deadlines:
        text += f', {tally.late} deadline{"s" if tally.late != 1 else ""} missed ({100 * tally.late / n:.1f} %)'
    return text


class Health:
    """Windowed and whole-run verdicts of a real-time loop (module notes).

    Parameters
    ----------
    what
        The input a period should bring (``'valve command'``, ``'feedback sample'``).
    window
        Periods per verdict (the loop's rate: one second).
    threshold
        :data:`DEGRADED_FRACTION` unless given.
    deadlines
        Whether the node has deadlines to miss (the plant does; the controller is event-driven).
    """

    def __init__(self, what: str, window: int, threshold: float = DEGRADED_FRACTION, deadlines: bool = True) -> None:
        if window < 1:
            raise ValueError(f'window: expected a positive number of periods, got {window!r}')
        self.what = what
        self.window = int(window)
        self.threshold = threshold
        self.deadlines = deadlines
        self.run = Tally()
        self.recent = Tally()
        self.last: Tally | None = None       # the latest complete window

    def add(self, periods: int = 1, missing: int = 0, late: int = 0) -> bool:
        """Count ``periods`` (``missing`` of them without an input, ``late`` deadlines missed); True
        when a window has just completed (its tally is :attr:`last`)."""
        for t in (self.run, self.recent):
            t.periods += periods
            t.missing += missing
            t.late += late
        if self.recent.periods < self.window:
            return False
        self.last, self.recent = self.recent, Tally()
        return True

    def status(self, mode: str = 'realtime') -> tuple[str, str]:
        """``(level, message)`` of the latest window: ``('warn', '... degraded: ...')`` or ``('ok', '... running: ...')``."""
        t = self.last or self.recent
        figures = degraded_text(self.what, t, self.deadlines)
        if t.degraded(self.threshold):
            return 'warn', f'{mode}: degraded: {figures} (the latest); degraded above {100 * self.threshold:g} %'
        return 'ok', f'{mode}: running, {self.run.periods} periods so far; {figures} (the latest)'

    def run_warning(self) -> str | None:
        """A WARN text for the end of a degraded run, with its figures; None if the run was healthy."""
        if not self.run.degraded(self.threshold):
            return None
        return (f'degraded run: {degraded_text(self.what, self.run, self.deadlines)}; a run is degraded above '
                f'{100 * self.threshold:g} %')
