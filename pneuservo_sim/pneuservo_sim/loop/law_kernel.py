r"""The arithmetic of one period of the discrete 2-DOF law, compiled once for every caller.

:meth:`~.law.TwoDofLaw.step` (the controller node and the offline loop), :meth:`~.law.TwoDofLaw.step_batch`
and the Monte Carlo kernel (:mod:`pneuservo_sim.montecarlo.kernel`) all call :func:`law_step`, so a
Monte Carlo sample and its replay through the lockstep cores (or over ROS) compute the same
commands bit for bit. With prefilter :math:`(A_F, B_F, C_F, D_F)` and controller
:math:`(A_K, B_K, C_K, D_K)`:

.. math::
    r_f = C_F x_F + D_F K_P r, \quad e = r_f - K_P y, \quad
    u^* = C_K x_K + D_K e, \quad u = \mathrm{sat}_{u_{max}}(u^*)

then :math:`x_F^+ = A_F x_F + B_F K_P r` and :math:`x_K^+ = A_K x_K + B_K e`, except that with
``clamp`` the state of K is held while :math:`u` saturates and :math:`C_K (x_K^+ - x_K)` has the
sign of :math:`u^*` (conditional integration). Sums run in index order.
"""
from __future__ import annotations

import numba
import numpy as np

__all__ = ['law_step', 'law_step_rows']

_jit = numba.njit(cache=True, nogil=True, error_model='numpy')


@_jit
def _dot(c: np.ndarray, x: np.ndarray) -> float:
    s = 0.0
    for i in range(c.shape[0]):
        s += c[i] * x[i]
    return s


@_jit
def law_step(xf: np.ndarray, xk: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float,
             ka: np.ndarray, kb: np.ndarray, kc: np.ndarray, kd: float, gain: float, setpoint: float,
             position: float, limit: float, clamp: bool, sf: np.ndarray, sk: np.ndarray) -> tuple[float, float]:
    """One period (module notes); updates ``xf`` and ``xk`` in place (``sf``, ``sk``: scratch of their
    sizes), returns ``(u, u_unsat)`` in V."""
    nf = xf.shape[0]
    nk = xk.shape[0]
    rv = gain * setpoint
    rf = _dot(fc, xf) + fd * rv
    xf_next = sf
    for i in range(nf):
        xf_next[i] = _dot(fa[i], xf) + fb[i] * rv
    e = rf - gain * position
    ck_x = _dot(kc, xk)
    u_unsat = ck_x + kd * e
    xk_next = sk
    for i in range(nk):
        xk_next[i] = _dot(ka[i], xk) + kb[i] * e
    u = min(max(u_unsat, -limit), limit)
    hold = clamp and u != u_unsat and (_dot(kc, xk_next) - ck_x) * u_unsat > 0.0
    for i in range(nf):
        xf[i] = xf_next[i]
    if not hold:
        for i in range(nk):
            xk[i] = xk_next[i]
    return u, u_unsat


@_jit
def law_step_rows(xf: np.ndarray, xk: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float,
                  ka: np.ndarray, kb: np.ndarray, kc: np.ndarray, kd: float, gain: float, setpoints: np.ndarray,
                  positions: np.ndarray, limit: float, clamp: bool, out: np.ndarray) -> None:
    """:func:`law_step` for every row of ``xf`` (N, n_F) and ``xk`` (N, n_K); commands into ``out``."""
    sf = np.empty(xf.shape[1])
    sk = np.empty(xk.shape[1])
    for i in range(xf.shape[0]):
        out[i] = law_step(xf[i], xk[i], fa, fb, fc, fd, ka, kb, kc, kd, gain, setpoints[i], positions[i],
                          limit, clamp, sf, sk)[0]
