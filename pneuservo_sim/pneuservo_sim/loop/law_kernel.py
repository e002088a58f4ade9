r"""The arithmetic of one period of the discrete 2-DOF law (with optional pressure feedback),
written once for every caller.

:func:`law_lanes` steps ``n`` copies of one law side by side (states in lane layout, one column
per copy, so the loops over copies vectorise). :func:`law_step` is the same function on one
copy: the controller node and the offline loop (:meth:`~.law.TwoDofLaw.step`), the batch
(:func:`law_step_batch`) and the Monte Carlo kernel (:mod:`pneuservo_sim.montecarlo.kernel`) all
run it, so a Monte Carlo sample and its replay through the lockstep cores (or over ROS) compute the
same commands bit for bit. With prefilter :math:`(A_F, B_F, C_F, D_F)`, controller
:math:`(A_K, B_K, C_K, D_K)` and pressure feedback :math:`(A_H, B_H, C_H, D_H)` on the measured
load pressure :math:`p = P_a - P_b` (Pa):

.. math::
    r_f = C_F x_F + D_F K_P r, \quad e = r_f - K_P y, \quad
    u^* = (C_K x_K + D_K \tilde e) - (C_H x_H + D_H p), \quad u = \mathrm{sat}_{u_{max}}(u^*)

then :math:`x_F^+ = A_F x_F + B_F K_P r`, :math:`x_H^+ = A_H x_H + B_H p` and
:math:`x_K^+ = A_K x_K + B_K \tilde e` (:math:`\tilde e`: the error outside the rest band), except that with
``clamp`` the state of K is held while :math:`u` saturates and :math:`C_K (x_K^+ - x_K)` has the
sign of :math:`u^*` (conditional integration). Every sum runs from 0.0 in index order.

**Rest band.** With :math:`\delta > 0` K sees :math:`\tilde e = e` for :math:`|e| > \delta` and
0 inside: a piston that has come to rest within :math:`\delta` of the setpoint is not driven, so
the valve does not integrate a residual error into pressure until the piston breaks away and
jumps (stick-slip hunting). Outside the band the law is the linear one; :math:`\delta = 0`: the
law without a band, bit for bit.

A position-only law has no H (:math:`n_H = 0`, :math:`D_H = 0`): its pressure term is
:math:`0.0 + 0.0 \cdot p = 0.0` for any finite ``p``, and :math:`x - 0.0 = x` exactly, so such a
law gives the commands it gave before H existed, bit for bit.
"""
from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

__all__ = ['LawMatrices', 'LawWork', 'pack_law', 'law_matrices', 'law_orders', 'law_work', 'work_size', 'law_lanes', 'law_step',
           'law_step_batch']

_jit = numba.njit(cache=True, nogil=True, error_model='numpy')
_inline = numba.njit(inline='always', error_model='numpy')


class LawMatrices(NamedTuple):
    r"""The discrete law: prefilter ``fa, fb, fc, fd``, controller ``ka, kb, kc, kd``, pressure
    feedback ``ha, hb, hc, hd`` (V/Pa), the sensor gain :math:`K_P` (V/m), whether K's state is
    clamped while the output saturates and the rest band :math:`\delta` (V; 0: none)."""

    fa: np.ndarray
    fb: np.ndarray
    fc: np.ndarray
    fd: float
    ka: np.ndarray
    kb: np.ndarray
    kc: np.ndarray
    kd: float
    ha: np.ndarray
    hb: np.ndarray
    hc: np.ndarray
    hd: float
    gain: float
    clamp: bool
    rest: float


class LawWork(NamedTuple):
    """Inputs, outputs and scratch of :func:`law_lanes` for ``n`` copies: setpoints ``r`` (m),
    measured positions ``y`` (m), measured load pressures ``p`` (Pa) and limits (V) in; commands
    ``u`` and ``u_unsat`` (V) out."""

    r: np.ndarray
    y: np.ndarray
    p: np.ndarray
    limit: np.ndarray
    u: np.ndarray
    u_unsat: np.ndarray
    rv: np.ndarray
    rf: np.ndarray
    e: np.ndarray
    ckx: np.ndarray
    hold_dot: np.ndarray
    chx: np.ndarray
    xf_next: np.ndarray
    xk_next: np.ndarray
    xh_next: np.ndarray


def pack_law(fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float, ka: np.ndarray, kb: np.ndarray,
             kc: np.ndarray, kd: float, gain: float, clamp: bool, ha: np.ndarray | None = None,
             hb: np.ndarray | None = None, hc: np.ndarray | None = None, hd: float = 0.0,
             rest: float = 0.0) -> np.ndarray:
    r"""The law in one float vector ``[n_F, n_K, n_H, A_F, B_F, C_F, D_F, A_K, B_K, C_K, D_K, A_H, B_H,
    C_H, D_H, K_P, clamp, delta]`` (matrices row-major), which every kernel reads through
    :func:`law_matrices`: arrays cross into compiled code far faster than a tuple of them (measured
    1.5 against 4.9 us per period). No ``ha``: no pressure feedback (:math:`n_H = 0`, ``hd`` 0).
    ``rest``: the rest band :math:`\delta` in volts of the error (module notes; 0: none)."""
    if ha is None:
        ha, hb, hc = np.zeros((0, 0)), np.zeros(0), np.zeros(0)
    nf, nk, nh = fb.shape[0], kb.shape[0], hb.shape[0]
    return np.concatenate([[nf, nk, nh], np.ravel(fa), fb, fc, [fd], np.ravel(ka), kb, kc, [kd], np.ravel(ha), hb, hc,
                           [hd, gain, float(clamp), rest]])


@_inline
def law_matrices(c: np.ndarray) -> LawMatrices:
    """Views of a :func:`pack_law` vector."""
    nf, nk, nh = int(c[0]), int(c[1]), int(c[2])
    j = 3 + nf * nf
    fa = c[3:j].reshape((nf, nf))
    fb, fc, fd = c[j:j + nf], c[j + nf:j + 2 * nf], c[j + 2 * nf]
    j += 2 * nf + 1
    ka = c[j:j + nk * nk].reshape((nk, nk))
    j += nk * nk
    kb, kc, kd = c[j:j + nk], c[j + nk:j + 2 * nk], c[j + 2 * nk]
    j += 2 * nk + 1
    ha = c[j:j + nh * nh].reshape((nh, nh))
    j += nh * nh
    hb, hc = c[j:j + nh], c[j + nh:j + 2 * nh]
    j += 2 * nh
    return LawMatrices(fa, fb, fc, fd, ka, kb, kc, kd, ha, hb, hc, c[j], c[j + 1], c[j + 2] != 0.0, c[j + 3])


def law_orders(c: np.ndarray) -> tuple[int, int, int]:
    """``(n_F, n_K, n_H)`` of a :func:`pack_law` vector."""
    return int(c[0]), int(c[1]), int(c[2])


@_jit
def work_size(nf: int, nk: int, nh: int, n: int) -> int:
    """Floats of a :class:`LawWork` for ``n`` copies of a law of orders ``nf``, ``nk``, ``nh``."""
    return (12 + nf + nk + nh) * n


@_inline
def law_work(buf: np.ndarray, nf: int, nk: int, nh: int, n: int) -> LawWork:
    """A :class:`LawWork` for ``n`` copies, views of ``buf`` (:func:`work_size` floats)."""
    xf_next = buf[12 * n:(12 + nf) * n].reshape((nf, n))
    xk_next = buf[(12 + nf) * n:(12 + nf + nk) * n].reshape((nk, n))
    xh_next = buf[(12 + nf + nk) * n:(12 + nf + nk + nh) * n].reshape((nh, n))
    return LawWork(buf[:n], buf[n:2 * n], buf[2 * n:3 * n], buf[3 * n:4 * n], buf[4 * n:5 * n], buf[5 * n:6 * n],
                   buf[6 * n:7 * n], buf[7 * n:8 * n], buf[8 * n:9 * n], buf[9 * n:10 * n], buf[10 * n:11 * n],
                   buf[11 * n:12 * n], xf_next, xk_next, xh_next)


@_inline
def _dot(c: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """``out[i] = sum_j c[j] x[j, i]``, summed from 0.0 in index order."""
    for i in range(out.shape[0]):
        out[i] = 0.0
    for j in range(c.shape[0]):
        cj = c[j]
        for i in range(out.shape[0]):
            out[i] += cj * x[j, i]


@_inline
def _affine(a: np.ndarray, x: np.ndarray, b: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """``out[r, i] = sum_j a[r, j] x[j, i] + b[r] v[i]`` (sums as :func:`_dot`)."""
    for r in range(a.shape[0]):
        _dot(a[r], x, out[r])
        for i in range(out.shape[1]):
            out[r, i] = out[r, i] + b[r] * v[i]


@_inline
def law_lanes(xf: np.ndarray, xk: np.ndarray, xh: np.ndarray, law: LawMatrices, w: LawWork) -> None:
    """One period (module notes) of the copies with prefilter states ``xf`` (n_F, n), K states
    ``xk`` (n_K, n) and pressure-feedback states ``xh`` (n_H, n), updated in place; inputs and
    outputs in ``w``."""
    n = w.r.shape[0]
    for i in range(n):
        w.rv[i] = law.gain * w.r[i]
    _affine(law.fa, xf, law.fb, w.rv, w.xf_next)
    _dot(law.fc, xf, w.rf)
    _dot(law.kc, xk, w.ckx)
    _dot(law.hc, xh, w.chx)
    _affine(law.ha, xh, law.hb, w.p, w.xh_next)
    e = w.e
    for i in range(n):
        w.rf[i] = w.rf[i] + law.fd * w.rv[i]
        ei = w.rf[i] - law.gain * w.y[i]
        e[i] = (ei if abs(ei) > law.rest else 0.0) if law.rest > 0.0 else ei
        w.u_unsat[i] = (w.ckx[i] + law.kd * e[i]) - (w.chx[i] + law.hd * w.p[i])
    _affine(law.ka, xk, law.kb, e, w.xk_next)
    _dot(law.kc, w.xk_next, w.hold_dot)
    for i in range(n):
        uu = w.u_unsat[i]
        u = min(max(uu, -w.limit[i]), w.limit[i])
        w.u[i] = u
        hold = law.clamp and u != uu and (w.hold_dot[i] - w.ckx[i]) * uu > 0.0
        for r in range(xk.shape[0]):
            xk[r, i] = xk[r, i] if hold else w.xk_next[r, i]
    for r in range(xf.shape[0]):
        for i in range(n):
            xf[r, i] = w.xf_next[r, i]
    for r in range(xh.shape[0]):
        for i in range(n):
            xh[r, i] = w.xh_next[r, i]


@_jit
def law_step(xf: np.ndarray, xk: np.ndarray, xh: np.ndarray, law: np.ndarray, setpoint: float, position: float,
             pressure: float, limit: float, buf: np.ndarray) -> tuple[float, float]:
    """:func:`law_lanes` on one copy of the :func:`pack_law` vector ``law``: ``xf`` (n_F,), ``xk``
    (n_K,) and ``xh`` (n_H,) updated in place, ``pressure`` the measured load pressure (Pa; any
    finite value without H), ``buf`` its :func:`work_size` scratch; returns ``(u, u_unsat)`` in V."""
    m = law_matrices(law)
    w = law_work(buf, xf.shape[0], xk.shape[0], xh.shape[0], 1)
    w.r[0], w.y[0], w.p[0], w.limit[0] = setpoint, position, pressure, limit
    law_lanes(xf.reshape((xf.shape[0], 1)), xk.reshape((xk.shape[0], 1)), xh.reshape((xh.shape[0], 1)), m, w)
    return w.u[0], w.u_unsat[0]


@_jit
def law_step_batch(xf: np.ndarray, xk: np.ndarray, xh: np.ndarray, law: np.ndarray, setpoints: np.ndarray,
                   positions: np.ndarray, pressures: np.ndarray, limit: float, out: np.ndarray) -> None:
    """:func:`law_lanes` on ``N`` copies in lane layout, ``xf`` (n_F, N), ``xk`` (n_K, N) and ``xh``
    (n_H, N), with one limit; commands into ``out``."""
    nf, nk, nh, n = xf.shape[0], xk.shape[0], xh.shape[0], xf.shape[1]
    w = law_work(np.empty(work_size(nf, nk, nh, n)), nf, nk, nh, n)
    w.r[:] = setpoints
    w.y[:] = positions
    w.p[:] = pressures
    w.limit[:] = limit
    law_lanes(xf, xk, xh, law_matrices(law), w)
    out[:] = w.u
