r"""The prefilter fit's inner loop, compiled: the plants' unit steps through a discrete filter, and
each one's figures in the same pass.

The filter is the direct form II transposed of ``scipy.signal.lfilter`` with :math:`a_0 = 1`,
:math:`\deg b = \deg a = n`, zero initial state:

.. math::

    y_k = z_{0} + b_0 x_k, \qquad
    z_i \leftarrow z_{i+1} + b_{i+1} x_k - a_{i+1} y_k \;(i < n - 1), \qquad
    z_{n-1} \leftarrow b_n x_k - a_n y_k,

the same operations in the same order, so :func:`filter_rows` equals ``lfilter(b, a, x, axis=-1)``
bit for bit (tested). :func:`filtered_figures` folds, per row and without storing :math:`y`, the
figures :class:`~.prefilter.TrackingProblem` scores, on sample instants: the largest excursion
outside the time bounds :math:`\max_k \max(y_k - y_{U,k},\; y_{L,k} - y_k)`, the first instant with
:math:`y \ge 0.9` (0-90 % rise), the instant after the last sample outside the band
:math:`|y - 1| > \beta` (settling; 0 when none is, inf when the last one is), and the overshoot
:math:`100 \max(0, \max_k y_k - 1)`. A row holding NaN gets NaN for the excursion and overshoot,
as numpy's maxima give.

The fit calls them thousands of times on a few plants x a few thousand samples; one pass
without temporaries is about five times faster than lfilter and the numpy reductions it replaces.
"""
from __future__ import annotations

import numba
import numpy as np

__all__ = ['filter_rows', 'filtered_figures']

_jit = numba.njit(cache=True, nogil=True, error_model='numpy')
_inline = numba.njit(inline='always', error_model='numpy')


@_inline
def _df2t(b: np.ndarray, a: np.ndarray, z: np.ndarray, x: float) -> float:
    """One sample of the filter; updates the state ``z`` (length ``len(a) - 1``) in place."""
    n = a.shape[0] - 1
    if n == 0:
        return x * b[0]
    y = z[0] + b[0] * x
    for i in range(n - 1):
        z[i] = z[i + 1] + x * b[i + 1] - y * a[i + 1]
    z[n - 1] = x * b[n] - y * a[n]
    return y


@_jit
def filter_rows(b: np.ndarray, a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Each row of ``x`` (2-D) through the filter ``b/a`` (``a[0] == 1``, ``len(b) == len(a)``)
    from zero state."""
    y = np.empty_like(x)
    z = np.zeros(a.shape[0] - 1)
    for r in range(x.shape[0]):
        z[:] = 0.0
        for k in range(x.shape[1]):
            y[r, k] = _df2t(b, a, z, x[r, k])
    return y


@_jit
def filtered_figures(b: np.ndarray, a: np.ndarray, x: np.ndarray, t: np.ndarray, yl: np.ndarray, yu: np.ndarray,
                     band: float) -> np.ndarray:
    """Per row of ``x`` through ``b/a``: ``[excursion outside [yl, yu], rise, settling, overshoot %]``
    (shape ``(rows, 4)``; see the module text)."""
    rows, m = x.shape
    out = np.empty((rows, 4))
    z = np.zeros(a.shape[0] - 1)
    for r in range(rows):
        z[:] = 0.0
        worst = -np.inf
        peak = -np.inf
        nan = False
        first = -1
        last = -1
        for k in range(m):
            y = _df2t(b, a, z, x[r, k])
            if np.isnan(y):
                nan = True
                continue
            up = y - yu[k]
            lo = yl[k] - y
            v = up if up >= lo else lo
            if v > worst:
                worst = v
            if y > peak:
                peak = y
            if first < 0 and y >= 0.9:
                first = k
            if abs(y - 1.0) > band:
                last = k
        out[r, 0] = np.nan if nan else worst
        out[r, 1] = t[first] if first >= 0 else np.inf
        out[r, 2] = 0.0 if last < 0 else (t[last + 1] if last < m - 1 else np.inf)
        out[r, 3] = np.nan if nan else 100.0 * max(0.0, peak - 1.0)
    return out
