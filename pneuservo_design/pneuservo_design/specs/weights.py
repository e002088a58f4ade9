"""Mixed-sensitivity weights W_p (eq 16) and W_u (eq 17), and the printed W_m of eqs (20)-(21).

Eq (16) reading. The OCR text prints
``beta(a s^2 + 2 zeta1 wc sqrt(a s + wc^2)) / (beta s^2 + 2 zeta2 wc sqrt(beta) s + wc^2)``; a square
root over ``a s + wc^2`` is not rational, and the denominator pattern shows the intended form:

.. math:: W_p(s) = \\beta\\,\\frac{a s^2 + 2\\zeta_1 w_c\\sqrt{a}\\,s + w_c^2}
                              {\\beta s^2 + 2\\zeta_2 w_c\\sqrt{\\beta}\\,s + w_c^2}

so that :math:`W_p(0) = \\beta` (low-frequency sensitivity bound :math:`1/\\beta`) and
:math:`W_p(\\infty) = a` ("a is the high frequency gain"), as the text after eq (17) says. With
Table 2 (small case) this gives poles -0.127, -12.3 and zeros -20.8, -268: ``1/|W_p|`` rises
from 0.01 to ~1 at 12.5 rad/s, a sensible sensitivity bound, which supports the reading.

Eq (17): :math:`W_u(s) = (s^2 + 2 w_{bc} s/\\sqrt{M_u} + w_{bc}^2/M_u)/(\\varepsilon s^2 +
2\\sqrt{\\varepsilon} w_{bc} s + w_{bc}^2)`: DC gain :math:`1/M_u`, high-frequency gain
:math:`1/\\varepsilon`. ε is not given in the paper; it is a parameter (config/design.yaml).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from pneuservo_sim.loop.controller_file import WEIGHT_KEYS

from ..errors import DesignConfigError

if TYPE_CHECKING:         # python-control is loaded by the functions that build or read its systems
    import control

__all__ = ['WeightParams', 'WEIGHT_NAMES', 'performance_weight', 'control_weight', 'PRINTED_WM',
           'printed_wm_check']

WEIGHT_NAMES = WEIGHT_KEYS      # eqs 16-17's seven parameters, as a controller file's design block names them


@dataclass(frozen=True)
class WeightParams:
    """The seven PSO-tuned weight parameters of Table 2 (all > 0)."""

    beta: float
    a: float
    wc: float
    zeta1: float
    zeta2: float
    wbc: float
    Mu: float

    def __post_init__(self) -> None:
        for k, v in asdict(self).items():
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise DesignConfigError(f'weight parameter {k} = {v!r}: expected a finite number > 0')

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = 'weights') -> WeightParams:
        missing = [k for k in WEIGHT_NAMES if k not in d]
        unknown = sorted(set(d) - set(WEIGHT_NAMES))
        if missing or unknown:
            raise DesignConfigError(f'{where}: missing {missing} / unknown {unknown}; '
                                    f'expected keys {list(WEIGHT_NAMES)}')
        return cls(**{k: d[k] for k in WEIGHT_NAMES})

    @classmethod
    def from_vector(cls, x: np.ndarray) -> WeightParams:
        return cls(*(float(v) for v in x))

    def vector(self) -> np.ndarray:
        return np.array([getattr(self, k) for k in WEIGHT_NAMES])

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


def performance_weight(beta: float, a: float, wc: float, zeta1: float, zeta2: float) -> control.TransferFunction:
    """W_p(s) of eq (16) as read in the module notes: DC gain β, high-frequency gain a."""
    import control
    num = beta * np.array([a, 2.0 * zeta1 * wc * math.sqrt(a), wc * wc])
    den = np.array([beta, 2.0 * zeta2 * wc * math.sqrt(beta), wc * wc])
    return control.tf(num, den)


def control_weight(wbc: float, Mu: float, eps: float) -> control.TransferFunction:
    """W_u(s) of eq (17): DC gain 1/M_u, high-frequency gain 1/ε, corner near w_bc."""
    import control
    if not (math.isfinite(eps) and eps > 0):
        raise DesignConfigError(f'epsilon = {eps!r}: expected a finite number > 0')
    num = [1.0, 2.0 * wbc / math.sqrt(Mu), wbc * wbc / Mu]
    den = [eps, 2.0 * math.sqrt(eps) * wbc, wbc * wbc]
    return control.tf(num, den)


#: Eqs (20) and (21) exactly as printed (descending powers of s).
PRINTED_WM = {
    'small': {'num': [-0.3917, 0.1147, -153680.0, 1.978e6, -6.056e9],
              'den': [1.0, 10.28, 416300.0, -1.496e6, 1.538e10], 'eq': 20},
    'wide': {'num': [-0.9989, 1.06e-7, -13020.0, -1261.0, -295200.0],
             'den': [1.0, 0.5313, 14520.0, 8203.0, 2.262e7], 'eq': 21},
}


def printed_wm_check(case: str) -> dict[str, Any]:
    r"""Poles, zeros, stability and minimum-phase property of the printed W_m of ``case``.

    A weight must be stable (and, to be inverted in the bound, minimum phase). Returns a dict with
    ``poles``/``zeros`` (as [re, im] pairs), ``stable``, ``minimum_phase``, ``dc_gain``,
    ``hf_gain`` and ``reflected``: the stable, minimum-phase weight with the same
    :math:`|W_m(j\omega)|` (right-half-plane roots mirrored, :math:`p \to -\bar p`; the ratio is an
    all-pass factor), which is the only use a magnitude bound can make of the printed formula.
    The design never uses the printed weights; it fits its own.
    """
    import control
    d = PRINTED_WM[case]
    poles, zeros = np.roots(d['den']), np.roots(d['num'])
    mirror = lambda r: np.where(r.real > 0, -r.conj(), r)  # noqa: E731
    reflected = control.tf(d['num'][0] * np.real(np.poly(mirror(zeros))), np.real(np.poly(mirror(poles))))
    return {'eq': d['eq'], 'poles': [[float(p.real), float(p.imag)] for p in poles],
            'zeros': [[float(z.real), float(z.imag)] for z in zeros],
            'stable': bool(np.all(poles.real < 0)), 'minimum_phase': bool(np.all(zeros.real < 0)),
            'dc_gain': d['num'][-1] / d['den'][-1], 'hf_gain': d['num'][0] / d['den'][0],
            'reflected': reflected}
