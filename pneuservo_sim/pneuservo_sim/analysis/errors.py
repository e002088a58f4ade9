"""Exceptions of :mod:`pneuservo_sim.analysis`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['BagError', 'MetricsError']


class BagError(ValueError):
    """A path that is not a bag, or a bag that cannot be read at all; the message says which."""


class MetricsError(ValueError):
    """Signals given to a metric are inconsistent (lengths, non-monotonic time, zero step)."""
