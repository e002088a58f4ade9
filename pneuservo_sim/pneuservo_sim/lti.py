r"""The few linear-system maps the runtime needs: a realisation of :math:`n(s)/d(s)` and its
zero-order-hold and bilinear discretisations, with scipy.linalg only.

They are scipy.signal's ``tf2ss`` and ``cont2discrete`` (methods ``'zoh'`` and ``'bilinear'``),
the same operations in the same order, so the results are the same bit for bit (tested), without
importing scipy.signal: its import alone (~1 s) was most of the fixed cost of a Monte Carlo run's
driver and of each of its workers.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ['controller_canonical', 'zoh', 'bilinear']


def controller_canonical(num: Sequence[float], den: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                            np.ndarray]:
    r""":math:`(A, B, C, D)` of the proper :math:`n(s)/d(s)` in controller canonical form, shapes
    ``(n, n), (n, 1), (1, n), (1, 1)``: with :math:`d` monic of degree :math:`n` and :math:`n(s)`
    padded to degree :math:`n`, :math:`A` has :math:`-d_{1..n}` in its first row and ones below
    the diagonal, :math:`B = e_1`, :math:`C = n_{1..n} - n_0 d_{1..n}`, :math:`D = n_0`.

    Raises
    ------
    ValueError
        An improper ``num``/``den`` or a zero denominator.
    """
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), 'f')
    num = np.atleast_1d(np.asarray(num, dtype=float))
    if den.size == 0 or num.size == 0:
        raise ValueError(f'numerator {num.tolist()} over denominator {den.tolist()}: expected non-zero polynomials')
    num, den = num / den[0], den / den[0]
    lead = 0                    # leading numerator terms below 1e-14 dropped, one kept (as scipy's normalize)
    while lead < num.size - 1 and abs(num[lead]) <= 1e-14:
        lead += 1
    num = num[lead:]
    if num.size > den.size:
        raise ValueError(f'improper: numerator of degree {num.size - 1} over denominator of degree {den.size - 1}')
    n = den.size - 1
    num = np.concatenate([np.zeros(den.size - num.size), num])
    d = np.array([[num[0]]])
    if n == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), d
    a = np.vstack([-den[1:][None, :], np.eye(n - 1, n)])
    b = np.eye(n, 1)
    c = num[None, 1:] - np.outer(num[:1], den[1:])
    return a, b, c, d


def zoh(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    r""":math:`(A_d, B_d)` of the zero-order hold over ``dt``: :math:`[A_d\; B_d] = [I\; 0]
    \exp\left(\begin{bmatrix} A & B \\ 0 & 0\end{bmatrix} T\right)`."""
    import scipy.linalg
    n, m = a.shape[0], b.shape[1]
    em = np.vstack((np.hstack((a, b)), np.zeros((m, n + m))))
    ms = scipy.linalg.expm(dt * em)[:n, :]
    return ms[:, :n], ms[:, n:]


def bilinear(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray,
             dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""Tustin's map :math:`s = \frac{2}{T}\frac{z-1}{z+1}`: with :math:`M = I - \frac{T}{2}A`,
    :math:`A_d = M^{-1}(I + \frac{T}{2}A)`, :math:`B_d = M^{-1} T B`, :math:`C_d = C M^{-1}`,
    :math:`D_d = D + \frac12 C B_d`."""
    import scipy.linalg
    ima = np.eye(a.shape[0]) - 0.5 * dt * a
    ad = scipy.linalg.solve(ima, np.eye(a.shape[0]) + 0.5 * dt * a)
    bd = scipy.linalg.solve(ima, dt * b)
    cd = scipy.linalg.solve(ima.transpose(), c.transpose()).transpose()
    dd = d + 0.5 * np.dot(c, bd)
    return ad, bd, cd, dd
