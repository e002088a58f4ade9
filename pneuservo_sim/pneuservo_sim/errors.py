"""Exceptions of :mod:`pneuservo_sim`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['ConfigError', 'ParameterError', 'SimulationError']


class ConfigError(ValueError):
    """A configuration file is missing, unreadable or has the wrong structure."""


class ParameterError(ValueError):
    """A parameter has a bad name, type or value; the message names key, value and what was expected."""


class SimulationError(ArithmeticError):
    """The integration produced or was given a non-finite value."""
