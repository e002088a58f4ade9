"""Exceptions of :mod:`pneuservo_sim`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['ConfigError', 'ParameterError', 'SimulationError', 'SchedulerError', 'MonteCarloError']


class ConfigError(ValueError):
    """A configuration file is missing, unreadable or has the wrong structure."""


class ParameterError(ValueError):
    """A parameter has a bad name, type or value; the message names key, value and what was expected."""


class SimulationError(ArithmeticError):
    """The integration produced or was given a non-finite value."""


class SchedulerError(ConnectionError):
    """A Dask scheduler could not be reached (or was lost); names the address and the time waited."""


class MonteCarloError(RuntimeError):
    """A Monte Carlo run failed (a chunk raised, or a run folder is not one); names what and where."""
