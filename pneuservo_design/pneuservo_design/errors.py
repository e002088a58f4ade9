"""Exceptions of :mod:`pneuservo_design`; each subclasses the builtin a caller would expect."""
from __future__ import annotations

__all__ = ['DesignConfigError', 'SynthesisError', 'FitError']





class DesignConfigError(ValueError):
    """``config/design.yaml`` (or an override) is missing a key or holds a bad value; names which."""


class SynthesisError(ArithmeticError):
    """H-infinity synthesis failed; ``condition`` names the violated assumption.

    Conditions: ``'D12 rank'``, ``'D21 rank'``, ``'jw-axis zeros (A - jwI, B2; C1, D12)'``,
    ``'jw-axis zeros (A - jwI, B1; C2, D21)'``, ``'infeasible gamma'``, ``'riccati'``,
    ``'not stabilizable'``, ``'numerical'``, ``'closed loop unstable'``.
    """

    def __init__(self, condition: str, detail: str) -> None:
        super().__init__(f'H-infinity synthesis failed: {condition}: {detail}')
        self.condition = condition
        self.detail = detail


class FitError(ArithmeticError):
    """A weight or prefilter fit could not meet its constraint (envelope bound, tracking bounds)."""

