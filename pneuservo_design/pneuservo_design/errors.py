"""Exceptions of :mod:`pneuservo_design`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['ControllerConfigError', 'DiscretisationError', 'MetricsError']


class ControllerConfigError(ValueError):
    """A controller YAML is missing, malformed, improper or unstable; the message says which key."""


class DiscretisationError(ValueError):
    """A transfer function cannot be discretised as asked (bad rate, prewarp above Nyquist, ...)."""


class MetricsError(ValueError):
    """Signals given to a metric are inconsistent (lengths, non-monotonic time, zero step)."""
