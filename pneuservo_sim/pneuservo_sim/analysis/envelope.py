r"""The QFT tracking envelope and the one check against it, shared by the design (every plant's
unit step) and the run metrics (every recorded step).

A response :math:`y` is inside the envelope :math:`[y_L, y_U]` where the violation
:math:`v = \max(y - y_U,\; y_L - y)` is :math:`\le 0`. A recorded step from :math:`a` to
:math:`b` at :math:`t_0` has the envelope :math:`a + (b - a)\,[s_L(t - t_0), s_U(t - t_0)]`, with
:math:`s_L, s_U` the unit-step responses of the bounds :math:`T_L, T_U` of the design case.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ['violation', 'Envelope', 'check_step']


def violation(y: np.ndarray, y_lower: np.ndarray, y_upper: np.ndarray) -> np.ndarray:
    """:math:`\\max(y - y_U, y_L - y)` elementwise (broadcast): > 0 outside, in ``y``'s units."""
    return np.maximum(y - y_upper, y_lower - y)


@dataclass(frozen=True)
class Envelope:
    """Unit-step responses of the tracking bounds of one design case on a time grid ``t`` (s)."""

    case: str
    t: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    def around(self, t: np.ndarray, t0: float, frm: float, to: float) -> tuple[np.ndarray, np.ndarray]:
        """Envelope of a step ``frm -> to`` at ``t0``: (low, high) in metres on ``t``."""
        tau = np.clip(t - t0, 0.0, None)
        a = frm + (to - frm) * np.interp(tau, self.t, self.lower)
        b = frm + (to - frm) * np.interp(tau, self.t, self.upper)
        return np.minimum(a, b), np.maximum(a, b)


def check_step(t: np.ndarray, y: np.ndarray, env: Envelope, t_start: float, frm: float, to: float) -> dict[str, Any]:
    """Where the response ``y(t)`` of a step ``frm -> to`` at ``t_start`` leaves ``env``.

    Returns ``case``, ``inside``, ``fraction_outside`` and, if it leaves, ``first_exit_s`` (from the
    step), ``first_exit_side`` (above/below), ``max_violation_m``, ``max_violation_pct`` (of the
    step) and ``max_violation_at_s``.
    """
    lo, hi = env.around(t, t_start, frm, to)
    v = violation(y, lo, hi)
    out = v > 0
    res: dict[str, Any] = {'case': env.case, 'inside': bool(not out.any()), 'fraction_outside': float(out.mean())}
    if out.any():
        k = int(np.argmax(v))
        first = int(np.flatnonzero(out)[0])
        res.update({'first_exit_s': float(t[first] - t_start),
                    'first_exit_side': 'above' if y[first] > hi[first] else 'below',
                    'max_violation_m': float(v[k]), 'max_violation_pct': 100.0 * float(v[k]) / abs(to - frm),
                    'max_violation_at_s': float(t[k] - t_start)})
    return res
