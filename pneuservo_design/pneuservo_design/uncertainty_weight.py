"""Multiplicative uncertainty (eqs 18-19): the envelope over a plant set and a certified W_m fit.

Eqs (20)-(21) as printed are not usable as weights: both denominators have right-half-plane
roots (W_m1: 2.87 ± 202j; W_m2: 0.07 ± 113j) and both numerators too (see
:func:`pneuservo_design.specs.weights.printed_wm_check`). Only their magnitude could carry over; the
design therefore fits its own W_m to the envelope of *our* uncertainty set.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .errors import FitError
from .freq import PlantSet, tf_response

if TYPE_CHECKING:         # python-control is loaded by the functions that build or read its systems
    import control

__all__ = ['multiplicative_envelope', 'UncertaintyWeight', 'fit_uncertainty_weight', 'weight_for_controller',
           'weight_from_tf']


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
    """Unit-DC-gain product of sections from log-parameters; gain is ``exp(x[0])``.

    Every leading coefficient is positive, so ``np.convolve`` is ``np.polymul`` to the bit (without
    its poly1d round trips, which were most of a weight fit's time)."""
    num, den = np.array([math.exp(x[0])]), np.array([1.0])
    k = 1
    for _ in range(order // 2):
        wz, zz, wp, zp = np.exp(x[k:k + 4])
        num = np.convolve(num, np.array([1.0, 2 * zz * wz, wz * wz]) * (wp * wp) / (wz * wz))
        den = np.convolve(den, [1.0, 2 * zp * wp, wp * wp])
        k += 4
    if order % 2:
        z, p = np.exp(x[k:k + 2])
        num = np.convolve(num, np.array([1.0, z]) * (p / z))
        den = np.convolve(den, [1.0, p])
    return num, den


def _checked(omega: np.ndarray, envelope: np.ndarray, order: int) -> np.ndarray:
    if order < 1:
        raise FitError(f'W_m order {order!r}: expected an integer >= 1')
    env = np.asarray(envelope, dtype=float)
    if env.shape != np.shape(omega) or not np.all(np.isfinite(env)) or not np.all(env > 0):
        raise FitError('envelope: expected finite positive values on the frequency grid')
    return env


def _ls_fit(omega: np.ndarray, env: np.ndarray, order: int) -> np.ndarray:
    """Parameters of :func:`_build` from the weighted least-squares log-magnitude fit."""
    import scipy.optimize  # on first use (package notes)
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
    return best.x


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
    env = _checked(omega, envelope, order)
    s = 1j * np.asarray(omega)
    best_x = _ls_fit(omega, env, order)
    num, den = _build(best_x, order)
    mag = np.abs(np.polyval(num, s) / np.polyval(den, s))
    num = num * margin * float(np.max(env / mag))
    import control
    w = control.tf(num, den)
    mag = np.abs(tf_response(w, omega))
    cert = float(np.min(mag - env))
    if cert < 0:
        raise FitError(f'W_m fit does not bound the envelope: min(|W_m| - envelope) = {cert:.3g}')
    return UncertaintyWeight(w, np.asarray(omega), env, cert, float(np.min(mag / env)), order)


def weight_from_tf(tf: control.TransferFunction, omega: np.ndarray, envelope: np.ndarray) -> UncertaintyWeight:
    """A given W_m (e.g. the one a controller file carries) with its certificate on ``omega``;
    the certificate is negative when it does not bound ``envelope``."""
    mag = np.abs(tf_response(tf, omega))
    env = np.asarray(envelope, dtype=float)
    return UncertaintyWeight(tf, np.asarray(omega), env, float(np.min(mag - env)), float(np.min(mag / env)),
                             int(len(tf.den[0][0]) - 1))


CONTROLLER_WEIGHT_STARTS = 12     # seeded random starts of the controller-aware fit, besides the LS fit


def weight_for_controller(omega: np.ndarray, envelope: np.ndarray, t0_mag: np.ndarray, order: int = 2,
                          margin: float = 1.02, seed: int = 0) -> UncertaintyWeight:
    r"""The W_m of ``order`` that certifies a given loop best: minimise :math:`\|W_m T_0\|_\infty`
    over the weights that bound the set, :math:`|W_m| \ge` ``margin`` :math:`\cdot\ell_m` on ``omega``.

    Robust stability needs *some* W_m that bounds the set with :math:`\|W_m T_0\|_\infty < 1`; the
    least-squares fit of :func:`fit_uncertainty_weight` is one, chosen without looking at the loop.
    Here the shape follows :math:`T_0` (``t0_mag`` = :math:`|T_0(j\omega)|`): low where the loop has
    gain, high where it has rolled off, like the D-scales of a D-K iteration. Every candidate shape
    is scaled to bound the envelope (so the result does by construction); Nelder-Mead on
    :math:`\log\max_\omega |W_m||T_0|` from the least-squares fit and from
    :data:`CONTROLLER_WEIGHT_STARTS` seeded random starts. Never worse than the least-squares fit.

    Raises
    ------
    FitError
        As :func:`fit_uncertainty_weight`.
    """
    import scipy.optimize
    env = _checked(omega, envelope, order)
    t0 = np.asarray(t0_mag, dtype=float)
    s = 1j * np.asarray(omega)

    def scaled(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        num, den = _build(x, order)
        with np.errstate(all='ignore'):
            mag = np.abs(np.polyval(num, s) / np.polyval(den, s))
        if not np.all(np.isfinite(mag)) or np.any(mag <= 0):
            return None
        g = margin * float(np.max(env / mag))
        return num * g, den, mag * g

    def cost(x: np.ndarray) -> float:
        if np.any(np.abs(x) > 60):
            return 1e9
        r = scaled(x)
        return 1e9 if r is None else float(np.log(np.max(r[2] * t0)))

    rng = np.random.default_rng(seed)
    starts = [_ls_fit(omega, env, order)]
    lo, hi = float(np.log(np.min(omega))), float(np.log(np.max(omega)))
    for _ in range(CONTROLLER_WEIGHT_STARTS):
        x0 = [0.0]
        for _j in range(order // 2):
            wc = rng.uniform(lo, hi)
            x0 += [wc, math.log(rng.uniform(0.1, 1.0)), wc + rng.uniform(0.0, 1.5), math.log(rng.uniform(0.05, 1.0))]
        if order % 2:
            wc = rng.uniform(lo, hi)
            x0 += [wc, wc + rng.uniform(0.0, 2.0)]
        starts.append(np.array(x0))
    best_x, best = None, math.inf
    for x0 in starts:
        r = scipy.optimize.minimize(cost, x0, method='Nelder-Mead',
                                    options={'maxiter': 3000 * order, 'xatol': 1e-5, 'fatol': 1e-7})
        if r.fun < best:
            best_x, best = r.x, float(r.fun)
    num, den, _ = scaled(best_x)      # the least-squares start is one of them: never worse than it
    import control
    w = control.tf(num, den)
    cert = weight_from_tf(w, omega, env)
    if cert.certificate < 0:
        raise FitError(f'controller-aware W_m fit does not bound the envelope: certificate {cert.certificate:.3g}')
    return cert
