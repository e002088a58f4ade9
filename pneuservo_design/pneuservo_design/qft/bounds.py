r"""Standard QFT: templates and the bounds they put on the nominal open loop.

A *template* at frequency :math:`\omega` is the set :math:`\{P_i(j\omega)\}` of the uncertainty
set, row 0 the nominal :math:`P_0`. With :math:`L_0 = K P_0` and :math:`g_i = P_i / P_0`, plant
``i``'s loop is :math:`L_i = g_i L_0`. Every closed-loop specification here is a ratio of two
functions linear in :math:`L_0`,

.. math:: \left|a_i + b_i L_0\right| \le W \left|c_i + d_i L_0\right|,

* robust stability, :math:`|L_i/(1+L_i)| \le M_s`: :math:`a=0, b=g_i, c=1, d=g_i, W=M_s`;
* output disturbance (sensitivity), :math:`|1/(1+L_i)| \le W`: :math:`a=1, b=0, c=1, d=g_i`;
* input (load) disturbance, :math:`|G_{d,i}/(1+L_i)| \le W`: :math:`a=G_{d,i}, b=0, c=1, d=g_i`;
* control effort, :math:`|K S_i| = |(L_0/P_0)/(1+L_i)| \le W`: :math:`a=0, b=1/P_0, c=1, d=g_i`.

On the Nichols chart :math:`L_0 = m e^{j\phi}`; for a fixed phase the inequality is the quadratic
:math:`A m^2 + B m + C \le 0` with :math:`A = |b|^2 - W^2|d|^2`,
:math:`B = 2\,\mathrm{Re}(\bar a b e^{j\phi}) - 2W^2\,\mathrm{Re}(\bar c d e^{j\phi})` and
:math:`C = |a|^2 - W^2|c|^2` (the standard method). Its complement in :math:`m > 0` is the
forbidden set of that template point; the bound of the template is their union, reported as
forbidden magnitude intervals in dB per phase (``None`` for :math:`\mp\infty`). A bound can thus
be an upper curve, a lower curve or a closed contour. :func:`brute_force` evaluates a dense grid
of :math:`L_0` against every template point directly, the independent check.

* tracking, :math:`|T_i| \le \delta |T_k|` for every pair of template points:
  :math:`a = g_i, b = d = g_i g_k, c = g_k, W = \delta` (see :func:`tracking_spec`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import DesignConfigError

__all__ = ['Spec', 'stability_spec', 'sensitivity_spec', 'load_spec', 'effort_spec', 'tracking_spec',
           'extreme_points', 'tracking_spread_db', 'forbidden', 'combine', 'brute_force']

Interval = tuple[float | None, float | None]     # forbidden |L0| in dB; None: -inf (lo) or +inf (hi)


@dataclass(frozen=True)
class Spec:
    """``|a + b L0| <= W |c + d L0|`` for every template point: arrays over the template (one
    frequency), ``W`` the bound (linear)."""

    name: str
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    w: float

    def holds(self, l0: np.ndarray) -> np.ndarray:
        """Whether the spec holds for every template point, for each nominal loop value ``l0``."""
        l0 = np.asarray(l0)[..., None]
        return np.all(np.abs(self.a + self.b * l0) <= self.w * np.abs(self.c + self.d * l0) * (1 + 1e-12), axis=-1)


def _bound(name: str, w: float) -> float:
    if not (isinstance(w, (int, float)) and math.isfinite(w) and w > 0):
        raise DesignConfigError(f'{name}: expected a finite bound > 0, got {w!r}')
    return float(w)


def _ratios(template: np.ndarray) -> np.ndarray:
    t = np.asarray(template, dtype=complex)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or t[0] == 0:
        raise DesignConfigError(f'template: expected a non-empty vector of finite P_i(jw) with P_0 != 0, got shape '
                                f'{t.shape}')
    return t / t[0]


def stability_spec(template: np.ndarray, ms: float) -> Spec:
    """Robust stability margin :math:`|L_i/(1+L_i)| \\le M_s`."""
    g = _ratios(template)
    one = np.ones_like(g)
    return Spec('stability', 0 * g, g, one, g, _bound('stability M_s', ms))


def sensitivity_spec(template: np.ndarray, w: float) -> Spec:
    """Output disturbance rejection :math:`|1/(1+L_i)| \\le W`."""
    g = _ratios(template)
    one = np.ones_like(g)
    return Spec('output_disturbance', one, 0 * g, one, g, _bound('output_disturbance', w))


def load_spec(template: np.ndarray, gd: np.ndarray, w: float) -> Spec:
    """Input (load) disturbance rejection :math:`|G_{d,i}/(1+L_i)| \\le W` (eq 14's G_d)."""
    g = _ratios(template)
    gd = np.asarray(gd, dtype=complex)
    if gd.shape != g.shape:
        raise DesignConfigError(f'load G_d: expected one value per template point ({g.size}), got shape {gd.shape}')
    return Spec('input_disturbance', gd, 0 * g, np.ones_like(g), g, _bound('input_disturbance', w))


def extreme_points(template: np.ndarray, phase_deg: Sequence[float] = tuple(range(-360, 1, 3)),
                   mag_db: Sequence[float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    r"""The template points that attain :math:`\max_i |T_i|` and :math:`\min_i |T_i|` somewhere on a
    grid of nominal loops (phases x magnitudes, default -360..0 deg every 3 deg and -60..60 dB every
    0.5 dB): the candidates of the tracking bound's pairs.

    Only these pairs can make the spread; the bound itself is then solved exactly for them.
    """
    g = _ratios(template)
    mags = np.arange(-60.0, 60.0, 0.5) if mag_db is None else np.asarray(mag_db, dtype=float)
    hi, lo = {0}, {0}
    for ph in np.asarray(phase_deg, dtype=float):
        li = (10 ** (mags / 20) * np.exp(1j * math.radians(ph)))[:, None] * g[None, :]
        m = np.abs(li) / np.abs(1 + li)
        hi.update(np.argmax(m, axis=1).tolist())
        lo.update(np.argmin(m, axis=1).tolist())
    return np.array(sorted(hi)), np.array(sorted(lo))


def tracking_spec(template: np.ndarray, spread_db: float,
                  points: tuple[np.ndarray, np.ndarray] | None = None) -> Spec:
    r"""Tracking: the spread :math:`\max_i 20\log|T_i| - \min_k 20\log|T_k| \le` ``spread_db``
    (from T_U/T_L, eqs 27-30), as the pairwise :math:`|T_i| \le \delta |T_k|`: dividing by
    :math:`|L_0|`, :math:`|g_i + g_i g_k L_0| \le \delta |g_k + g_i g_k L_0|`, i.e.
    :math:`a = g_i, b = d = g_i g_k, c = g_k`. The pairs are ``i`` in ``points[0]`` (candidates for
    the largest :math:`|T|`) and ``k`` in ``points[1]`` (the smallest), default
    :func:`extreme_points`."""
    if not (isinstance(spread_db, (int, float)) and math.isfinite(spread_db) and spread_db > 0):
        raise DesignConfigError(f'tracking: expected an allowed spread of |T| > 0 dB (T_U above T_L), got '
                                f'{spread_db!r}')
    g = _ratios(template)
    up, low = extreme_points(template) if points is None else points
    gi, gk = np.meshgrid(g[np.asarray(up, dtype=int)], g[np.asarray(low, dtype=int)], indexing='ij')
    keep = gi != gk
    gi, gk = gi[keep], gk[keep]
    return Spec('tracking', gi, gi * gk, gk, gi * gk, 10 ** (spread_db / 20))


def tracking_spread_db(template: np.ndarray, l0: np.ndarray) -> np.ndarray:
    r"""The spread of :math:`20\log|T_i|` over every template point for each nominal loop value
    ``l0``, evaluated directly (the brute-force side of the tracking bound)."""
    g = _ratios(template)
    li = np.asarray(l0)[..., None] * g
    m = 20 * np.log10(np.abs(li / (1 + li)))
    return m.max(axis=-1) - m.min(axis=-1)


def effort_spec(template: np.ndarray, w: float) -> Spec:
    """Control effort :math:`|K S_i| \\le W`, with :math:`K = L_0/P_0`."""
    t = np.asarray(template, dtype=complex)
    g = _ratios(t)
    return Spec('control_effort', 0 * g, np.full_like(g, 1.0 / t[0]), np.ones_like(g), g, _bound('control_effort', w))


def _merge(iv: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for lo, hi in sorted(iv):
        if out and lo <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def _forbidden_m(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where :math:`A m^2 + B m + C > 0` for :math:`m > 0`, elementwise: at most two intervals per
    element, as ``(lo, hi)`` arrays of shape ``A.shape + (2,)`` (NaN: no interval; 0 and inf allowed)."""
    inf = np.inf
    lo = np.full(A.shape + (2,), np.nan)
    hi = np.full(A.shape + (2,), np.nan)
    lin = np.abs(A) < 1e-14 * (np.abs(B) + np.abs(C) + 1e-300)
    with np.errstate(divide='ignore', invalid='ignore'):
        # linear: B m + C > 0
        r = -C / B
        const = lin & (np.abs(B) < 1e-300)
        sel = const & (C > 0)
        lo[sel, 0], hi[sel, 0] = 0.0, inf
        up = lin & ~const & (B > 0)
        lo[up, 0], hi[up, 0] = np.maximum(r[up], 0.0), inf
        down = lin & ~const & (B < 0) & (r > 0)
        lo[down, 0], hi[down, 0] = 0.0, r[down]
        # quadratic
        q = ~lin
        disc = B * B - 4 * A * C
        sq = np.sqrt(np.maximum(disc, 0.0))
        r1 = np.minimum((-B - sq) / (2 * A), (-B + sq) / (2 * A))
        r2 = np.maximum((-B - sq) / (2 * A), (-B + sq) / (2 * A))
    none = q & (disc <= 0)
    sel = none & (A > 0)                       # positive everywhere
    lo[sel, 0], hi[sel, 0] = 0.0, inf
    two = q & (disc > 0)
    sel = two & (A > 0) & (r1 > 0)             # positive outside the roots
    lo[sel, 0], hi[sel, 0] = 0.0, r1[sel]
    sel = two & (A > 0)
    lo[sel, 1], hi[sel, 1] = np.maximum(r2[sel], 0.0), inf
    sel = two & (A < 0) & (r2 > 0)             # positive between the roots
    lo[sel, 0], hi[sel, 0] = np.maximum(r1[sel], 0.0), r2[sel]
    return lo, hi


def _db(m: float) -> float | None:
    return None if m <= 0 else (None if m == math.inf else 20 * math.log10(m))


def forbidden(spec: Spec, phase_deg: Sequence[float]) -> list[list[Interval]]:
    """The spec's forbidden |L0| intervals in dB at each phase (the union over the template).

    All phases and template points are solved at once (arrays of shape ``(phases, points)``),
    and the union is one sort-and-sweep over all phases: sorted by lower edge, an interval starts
    where its edge lies beyond the running maximum of the upper edges before it.
    """
    phi = np.radians(np.asarray(phase_deg, dtype=float))[:, None]
    w2 = spec.w ** 2
    q = np.conj(spec.a) * spec.b - w2 * np.conj(spec.c) * spec.d     # B = 2 Re(q e^{j phi})
    B = 2 * (q.real[None, :] * np.cos(phi) - q.imag[None, :] * np.sin(phi))
    A = np.broadcast_to(np.abs(spec.b) ** 2 - w2 * np.abs(spec.d) ** 2, B.shape)
    C = np.broadcast_to(np.abs(spec.a) ** 2 - w2 * np.abs(spec.c) ** 2, B.shape)
    lo, hi = _forbidden_m(np.array(A), B, np.array(C))
    lo, hi = lo.reshape(lo.shape[0], -1), hi.reshape(hi.shape[0], -1)
    valid = ~np.isnan(lo) & (hi > lo)
    lo, hi = np.where(valid, lo, np.inf), np.where(valid, hi, -np.inf)     # empty ones sort last
    order = np.argsort(lo, axis=1, kind='stable')
    lo, hi = np.take_along_axis(lo, order, 1), np.take_along_axis(hi, order, 1)
    reach = np.maximum.accumulate(hi, axis=1)
    n = valid.sum(axis=1)
    col = np.arange(lo.shape[1])[None, :]
    prev = np.concatenate([np.full((lo.shape[0], 1), -np.inf), reach[:, :-1]], axis=1)
    start = (col < n[:, None]) & (lo > prev)       # a new interval begins where the sweep left a gap
    rows, cols = np.nonzero(start)
    nxt = np.r_[cols[1:], 0]
    same = np.r_[rows[1:] == rows[:-1], False]
    ends = np.where(same, nxt - 1, n[rows] - 1)
    out: list[list[Interval]] = [[] for _ in range(lo.shape[0])]
    for r, a, b in zip(rows.tolist(), cols.tolist(), ends.tolist()):
        out[r].append((_db(float(lo[r, a])), _db(float(reach[r, b]))))
    return out


def combine(*bounds: list[list[Interval]]) -> list[list[Interval]]:
    """The union of several specs' forbidden intervals, phase by phase (their bounds intersected)."""
    out = []
    for per in zip(*bounds):
        iv = [(-math.inf if lo is None else lo, math.inf if hi is None else hi) for b in per for lo, hi in b]
        out.append([(None if lo == -math.inf else lo, None if hi == math.inf else hi) for lo, hi in _merge(iv)])
    return out


def brute_force(spec: Spec, phase_deg: Sequence[float], mag_db: np.ndarray) -> np.ndarray:
    """Whether each ``(phase, |L0| dB)`` of the grid violates the spec for some template point,
    every point evaluated directly: shape ``(len(phase_deg), len(mag_db))``."""
    ph = np.radians(np.asarray(phase_deg, dtype=float))[:, None]
    l0 = 10 ** (np.asarray(mag_db, dtype=float)[None, :] / 20) * np.exp(1j * ph)
    return ~spec.holds(l0)
