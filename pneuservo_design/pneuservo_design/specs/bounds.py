"""QFT tracking bounds (eqs 26-30), the constraint (31)-(33) and the checks against the bounds.

Bound DC gains. Every tracking bound must have unit DC gain (a step must settle at the setpoint).
As printed, T_Ls, T_Us and T_Uw do (1.000, 1.000, 1.0000); T_Lw of eq (29) has 3600 /
(2.3 x 2.127 x 7359) = 0.1000: the numerator lost a zero. config/design.yaml uses 36000 and keeps the
printed value beside it; :func:`bound_dc_report` computes both.

Constraint (31)-(33). As printed, :math:`\\delta_L = |T(\\hat G)| - |T(G_0)|` and
:math:`\\delta_R = |T_U| - |T_L|` compare *linear* magnitudes against the nominal. A prefilter
multiplies every :math:`|T_i|` by the same :math:`|F|`, so what it cannot fix is the *ratio*
:math:`\\max_i |T_i| / \\min_i |T_i|`; the condition for a prefilter to exist is
:math:`\\max_i 20\\log|T_i| - \\min_i 20\\log|T_i| \\le 20\\log|T_U| - 20\\log|T_L|` (Horowitz).
That is the default form (``'db'``); ``'printed'`` evaluates eq (32)-(33) literally.
The lower bound only matters inside the tracking bandwidth: both constraints and the frequency
bound check apply where :math:`|T_L| \\ge` ``floor`` (default -20 dB).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from pneuservo_sim.analysis.envelope import Envelope, bound_polynomial, step_samples, violation
from pneuservo_sim.errors import ConfigError

from ..errors import DesignConfigError
from ..freq import poly_response

if TYPE_CHECKING:         # python-control is loaded by the properties that build its systems
    import control

__all__ = ['poly', 'TrackingBounds', 'bound_dc_report', 'qft_constraint', 'BoundCheck', 'check_frequency_bounds',
           'check_time_bounds']


def poly(value: Any, where: str) -> np.ndarray:
    """Coefficients from a list of numbers, or the product of a list of such lists (factors)
    (:func:`pneuservo_sim.analysis.envelope.bound_polynomial`, with a design error)."""
    try:
        return bound_polynomial(value, where)
    except ConfigError as exc:
        raise DesignConfigError(str(exc)) from None


Poly = tuple[np.ndarray, np.ndarray]       # (numerator, denominator), descending powers of s


def _tf(d: Any, where: str) -> Poly:
    if not isinstance(d, Mapping) or 'num' not in d or 'den' not in d:
        raise DesignConfigError(f'{where}: expected {{num: [...], den: [...]}}, got {d!r}')
    num, den = poly(d['num'], f'{where}.num'), poly(d['den'], f'{where}.den')
    if np.any(np.roots(den).real >= 0):
        raise DesignConfigError(f'{where}: a tracking bound must be stable, poles {np.roots(den)}')
    return num, den


@dataclass(frozen=True)
class TrackingBounds:
    """Lower and upper tracking bounds of one case as ``(num, den)`` polynomials, and the magnitude
    floor of the lower bound; :attr:`lower` and :attr:`upper` are the python-control systems."""

    lower_poly: Poly
    upper_poly: Poly
    floor: float = 0.1

    @cached_property
    def lower(self) -> control.TransferFunction:
        import control
        return control.tf(*self.lower_poly)

    @cached_property
    def upper(self) -> control.TransferFunction:
        import control
        return control.tf(*self.upper_poly)

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = 'bounds') -> TrackingBounds:
        lo, up = _tf(d.get('T_L'), f'{where}.T_L'), _tf(d.get('T_U'), f'{where}.T_U')
        for name, b in (('T_L', lo), ('T_U', up)):
            dc = float(b[0][-1] / b[1][-1])
            if abs(dc - 1.0) > 1e-3:
                raise DesignConfigError(f'{where}.{name}: DC gain {dc:.6g}, expected 1 (a step must settle at '
                                        'its setpoint; eq 29 as printed has 0.1)')
        floor = float(d.get('lower_floor', 0.1))
        if not 0 < floor < 1:
            raise DesignConfigError(f'{where}.lower_floor = {floor!r}: expected 0 < floor < 1')
        return cls(lo, up, floor)

    def magnitudes(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.abs(poly_response(*self.lower_poly, omega)), np.abs(poly_response(*self.upper_poly, omega))

    def band(self, omega: np.ndarray) -> np.ndarray:
        """Mask of the frequencies where the lower bound applies (:math:`|T_L| \\ge` floor)."""
        return self.magnitudes(omega)[0] >= self.floor

    def steps(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unit-step responses of T_L and T_U on ``t`` (:func:`~pneuservo_sim.analysis.envelope.step_samples`,
        the computation ``pneuservo-metrics`` uses too)."""
        return step_samples(*self.lower_poly, t), step_samples(*self.upper_poly, t)

    def envelope(self, case: str, horizon: float = 30.0, dt: float = 1e-3) -> Envelope:
        """The tracking envelope the run metrics check recorded steps against."""
        t = np.arange(0.0, horizon + dt, dt)
        return Envelope(case, t, *self.steps(t))


def bound_dc_report(d: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """DC gain of both bounds of a case's ``bounds`` mapping, as used and as printed in the paper."""
    out = {}
    for name in ('T_L', 'T_U'):
        b = d[name]
        den = poly(b['den'], name)
        used = float(poly(b['num'], name)[-1] / den[-1])
        printed = float(poly(b.get('printed_num', b['num']), name)[-1] / den[-1])
        out[name] = {'used': used, 'printed': printed, 'eq': b.get('eq')}
    return out


def qft_constraint(omega: np.ndarray, t_mag: np.ndarray, bounds: TrackingBounds,
                   form: str = 'db') -> tuple[bool, float]:
    """Check (31): :math:`\\delta_L \\le \\delta_R` on ``omega`` within the tracking band.

    ``t_mag`` holds :math:`|T_i(j\\omega)|`, shape ``(N, len(omega))``, row 0 the nominal. Returns
    ``(ok, worst)`` with ``worst`` = :math:`\\max_\\omega(\\delta_L - \\delta_R)` (dB for ``'db'``,
    linear for ``'printed'``): <= 0 when the constraint holds.
    """
    lo, up = bounds.magnitudes(omega)
    band = lo >= bounds.floor
    if form == 'db':
        tl = 20 * np.log10(t_mag[:, band])
        d = (tl.max(axis=0) - tl.min(axis=0)) - 20 * np.log10(up[band] / lo[band])
    elif form == 'printed':
        d = (t_mag[1:, band] - t_mag[0, band][None, :]).max(axis=0) - (up[band] - lo[band])
    else:
        raise DesignConfigError(f'qft form {form!r}: expected "db" or "printed"')
    worst = float(d.max()) if d.size else -math.inf
    return worst <= 0.0, worst


@dataclass(frozen=True)
class BoundCheck:
    """Result of a bound check: ``ok`` for all plants; ``worst`` violation (dB or fraction of step,
    <= 0 when inside), per-plant ``violation`` and where the worst happens (``at``: rad/s or s)."""

    ok: bool
    worst: float
    violation: np.ndarray
    at: float


def check_frequency_bounds(omega: np.ndarray, ft: np.ndarray, bounds: TrackingBounds) -> BoundCheck:
    """:math:`|T_L| \\le |F T_i| \\le |T_U|` in dB; the lower side only within the tracking band."""
    lo, up = bounds.magnitudes(omega)
    band = lo >= bounds.floor
    m = 20 * np.log10(np.abs(ft))
    v_up = m - 20 * np.log10(up)[None, :]
    v_lo = np.where(band[None, :], 20 * np.log10(lo)[None, :] - m, -np.inf)
    v = np.maximum(v_up, v_lo)
    per = v.max(axis=1)
    i, j = np.unravel_index(int(np.argmax(v)), v.shape)
    return BoundCheck(bool(per.max() <= 1e-9), float(per.max()), per, float(omega[j]))


def check_time_bounds(t: np.ndarray, y: np.ndarray, y_lower: np.ndarray, y_upper: np.ndarray,
                      tol: float = 0.0) -> BoundCheck:
    """:math:`y_L(t) - tol \\le y_i(t) \\le y_U(t) + tol` for unit steps (violation in fractions of the step)."""
    v = violation(y, y_lower[None, :], y_upper[None, :]) - tol
    per = v.max(axis=1)
    i, j = np.unravel_index(int(np.argmax(v)), v.shape)
    return BoundCheck(bool(per.max() <= 0), float(per.max()), per, float(t[j]))
