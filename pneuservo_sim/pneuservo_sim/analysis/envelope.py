r"""The QFT tracking envelope and the one check against it, shared by the design (every plant's
unit step) and the run metrics (every recorded step).

A response :math:`y` is inside the envelope :math:`[y_L, y_U]` where the violation
:math:`v = \max(y - y_U,\; y_L - y)` is :math:`\le 0`. A recorded step from :math:`a` to
:math:`b` at :math:`t_0` has the envelope :math:`a + (b - a)\,[s_L(t - t_0), s_U(t - t_0)]`, with
:math:`s_L, s_U` the unit-step responses of the bounds :math:`T_L, T_U` of the design case.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..lti import controller_canonical, zoh

__all__ = ['violation', 'Envelope', 'check_step', 'bound_polynomial', 'step_samples', 'case_envelope']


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


def bound_polynomial(value: Any, where: str) -> np.ndarray:
    """Coefficients from a list of numbers, or the product of a list of such lists (factors), as
    design.yaml writes a bound's ``num``/``den``; a :class:`~pneuservo_sim.errors.ConfigError`
    names ``where`` otherwise."""
    if not isinstance(value, list) or not value:
        raise ConfigError(f'{where}: expected a list of numbers or of factors, got {value!r}')
    factors = value if all(isinstance(v, list) for v in value) else [value]
    out = np.array([1.0])
    for f in factors:
        try:
            c = np.array([float(x) for x in f])
        except (TypeError, ValueError):
            raise ConfigError(f'{where}: coefficients must be numbers, got {f!r}') from None
        if c.size == 0 or not np.all(np.isfinite(c)) or c[0] == 0:
            raise ConfigError(f'{where}: factor {f!r} must be finite with a non-zero leading term')
        out = np.convolve(out, c)
    return out


def step_samples(num: Sequence[float], den: Sequence[float], t: np.ndarray) -> np.ndarray:
    r"""Unit-step response of :math:`n(s)/d(s)` at the instants ``t`` (uniform, from 0), exact:
    with the input constant between samples the zero-order-hold discretisation
    :math:`x_{k+1} = A_d x_k + B_d` (:func:`pneuservo_sim.lti.zoh`) holds to rounding; the same
    sums as scipy.signal's ``dlsim``."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return np.full(t.shape, float(num[-1]) / float(den[-1]) if t.size and t[0] > 0 else 0.0)
    a, b, c, d = controller_canonical(num, den)
    ad, bd = zoh(a, b, float(t[1] - t[0]))
    x = np.zeros(a.shape[0])
    y = np.empty(t.size)
    for k in range(t.size):
        y[k] = c[0] @ x + d[0, 0]
        x = ad @ x + bd[:, 0]
    return y


def case_envelope(case: str, design: str | Path | None = None, horizon: float = 30.0,
                  dt: float = 1e-3) -> Envelope:
    """The tracking envelope of design case ``case`` from the ``bounds`` (``T_L``, ``T_U``) of
    ``design`` (default: config/design.yaml of the install), on ``0 .. horizon`` every ``dt``."""
    import yaml

    from ..files import find_config
    path = Path(design) if design is not None else find_config('design.yaml')
    if path is None or not path.is_file():
        raise ConfigError(f'design file {design or "config/design.yaml"!s}: not found')
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f'{path}: cannot be read as YAML: {exc}') from None
    cases = doc.get('cases') if isinstance(doc, Mapping) else None
    if not isinstance(cases, Mapping) or case not in cases:
        raise ConfigError(f'{path}: no design case {case!r} (cases: {sorted(cases or {})})')
    bounds = (cases[case] or {}).get('bounds')
    t = np.arange(int(round(horizon / dt)) + 1) * dt
    steps = []
    for name in ('T_L', 'T_U'):
        b = bounds.get(name) if isinstance(bounds, Mapping) else None
        if not isinstance(b, Mapping) or 'num' not in b or 'den' not in b:
            raise ConfigError(f'{path}: cases.{case}.bounds.{name}: expected {{num: [...], den: [...]}}, got {b!r}')
        where = f'{path}: cases.{case}.bounds.{name}'
        steps.append(step_samples(bound_polynomial(b['num'], f'{where}.num'),
                                  bound_polynomial(b['den'], f'{where}.den'), t))
    return Envelope(case, t, steps[0], steps[1])
