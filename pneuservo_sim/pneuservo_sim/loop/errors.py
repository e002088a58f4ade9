"""Exceptions of :mod:`pneuservo_sim.loop`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['ControllerConfigError', 'DiscretisationError', 'ScenarioError']


class ControllerConfigError(ValueError):
    """A controller YAML is missing, malformed, improper or unstable; the message says which key."""


class DiscretisationError(ValueError):
    """A transfer function cannot be discretised as asked (bad rate, prewarp above Nyquist, ...)."""


class ScenarioError(ValueError):
    """A scenario YAML is missing, malformed or asks for something out of range; names the key."""
