"""Multiplicative uncertainty (eqs 18-19): the envelope over a plant set and a certified W_m fit.

Eqs (20)-(21) as printed are not usable as weights: both denominators have right-half-plane
roots (W_m1: 2.87 ± 202j; W_m2: 0.07 ± 113j) and both numerators too (see
:func:`pneuservo_design.weights.printed_wm_check`). Only their magnitude could carry over; the
design therefore fits its own W_m to the envelope of *our* uncertainty set.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
import scipy.optimize

from .errors import FitError
from .freq import PlantSet, tf_response

__all__ = ['multiplicative_envelope', 'UncertaintyWeight', 'fit_uncertainty_weight']


def multiplicative_envelope(plants: PlantSet, omega: np.ndarray) -> np.ndarray:
    """:math:`\\ell_m(\\omega) = \\max_i |G_i(j\\omega)/G_0(j\\omega) - 1|` over the set (row 0 = nominal)."""
    g = plants.response(omega)
    return np.max(np.abs(g[1:] / g[0][None, :] - 1.0), axis=0)


@dataclass(frozen=True)
class UncertaintyWeight:
    """A fitted W_m and its certificate on the fit grid.

    ``certificate`` is :math:`\\min_\\omega (|W_m(j\\omega)| - \\ell_m(\\omega)) \\ge 0`; ``ratio`` is
    :math:`\\min_\\omega |W_m|/\\ell_m \\ge 1` (the same statement, scale-free).
    """

    tf: control.TransferFunction
    omega: np.ndarray
    envelope: np.ndarray
    certificate: float
    ratio: float
    order: int

    @property
    def num(self) -> list[float]:
        return [float(c) for c in self.tf.num[0][0]]

    @property
    def den(self) -> list[float]:
        return [float(c) for c in self.tf.den[0][0]]


def _build(x: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit-DC-gain product of sections from log-parameters; gain is ``exp(x[0])``."""
    num, den = np.array([math.exp(x[0])]), np.array([1.0])
    k = 1
    for _ in range(order // 2):
        wz, zz, wp, zp = np.exp(x[k:k + 4])
        num = np.polymul(num, np.array([1.0, 2 * zz * wz, wz * wz]) * (wp * wp) / (wz * wz))
        den = np.polymul(den, [1.0, 2 * zp * wp, wp * wp])
        k += 4
    if order % 2:
        z, p = np.exp(x[k:k + 2])
        num = np.polymul(num, np.array([1.0, z]) * (p / z))
        den = np.polymul(den, [1.0, p])
    return num, den


def fit_uncertainty_weight(omega: np.ndarray, envelope: np.ndarray, order: int = 4,
                           margin: float = 1.02) -> UncertaintyWeight:
    """Fit a stable, minimum-phase, biproper W_m of ``order`` with :math:`|W_m| \\ge \\ell_m` on the grid.

    W_m is a product of second-order sections (and one first-order section for odd order), each with
    positive natural frequencies and damping, hence stable and minimum phase by construction. The
    log-magnitude misfit is minimised by least squares with under-bounding penalised 30x, then the gain
    is raised until :math:`|W_m| \\ge` ``margin`` :math:`\\cdot\\ell_m` at every grid point, so the
    certificate holds by construction and is recomputed from the final W_m.

    Raises
    ------
    FitError
        Non-positive ``order``, an envelope that is not finite and positive, or a fit whose
        certificate is negative.
    """
    if order < 1:
        raise FitError(f'W_m order {order!r}: expected an integer >= 1')
    env = np.asarray(envelope, dtype=float)
    if env.shape != np.shape(omega) or not np.all(np.isfinite(env)) or not np.all(env > 0):
        raise FitError('envelope: expected finite positive values on the frequency grid')
    lw, le = np.log(omega), np.log(env)
    s = 1j * np.asarray(omega)

    def resid(x: np.ndarray) -> np.ndarray:
        num, den = _build(x, order)
        r = np.log(np.abs(np.polyval(num, s) / np.polyval(den, s))) - le
        return np.where(r < 0, 30.0 * r, r)

    best = None
    lo, hi = lw.min(), lw.max()
    nsec = order // 2
    lb = [le.min() - 5.0] + [lo - 2.0, math.log(0.01), lo - 2.0, math.log(0.01)] * nsec + [lo - 2.0] * 2 * (order % 2)
    ub = [le.max() + 5.0] + [hi + 2.0, math.log(20.0), hi + 2.0, math.log(20.0)] * nsec + [hi + 2.0] * 2 * (order % 2)
    for trial in range(6):                       # deterministic multi-start over corner placements
        frac = np.linspace(0.2, 0.8, max(1, order // 2 + order % 2)) + 0.08 * (trial - 2.5)
        x0 = [le[0]]
        for j in range(order // 2):
            wc = lo + frac[j] * (hi - lo)
            x0 += [wc, math.log(0.7), wc + 0.5, math.log(0.7)]
        if order % 2:
            wc = lo + frac[-1] * (hi - lo)
            x0 += [wc, wc + 0.5]
        x0 = np.clip(np.array(x0), np.array(lb) + 1e-9, np.array(ub) - 1e-9)
        sol = scipy.optimize.least_squares(resid, x0, bounds=(lb, ub), method='trf', max_nfev=2000)
        if best is None or sol.cost < best.cost:
            best = sol
    num, den = _build(best.x, order)
    mag = np.abs(np.polyval(num, s) / np.polyval(den, s))
    num = num * margin * float(np.max(env / mag))
    w = control.tf(num, den)
    mag = np.abs(tf_response(w, omega))
    cert = float(np.min(mag - env))
    if cert < 0:
        raise FitError(f'W_m fit does not bound the envelope: min(|W_m| - envelope) = {cert:.3g}')
    return UncertaintyWeight(w, np.asarray(omega), env, cert, float(np.min(mag / env)), order)
