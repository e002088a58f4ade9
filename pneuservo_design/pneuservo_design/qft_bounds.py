r"""Standard QFT: templates and the bounds they put on the nominal open loop (the start of issue 16).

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

Not yet here (issue 16): the tracking spec, automatic loop shaping, the prefilter, the command.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .errors import DesignConfigError

__all__ = ['Spec', 'stability_spec', 'sensitivity_spec', 'load_spec', 'effort_spec', 'forbidden', 'combine',
           'brute_force', 'margin_ms']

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


def margin_ms(gm_db: float | None = None, pm_deg: float | None = None) -> float:
    """The :math:`M_s` of a gain/phase-margin requirement: :math:`|T| \\le M` guarantees
    GM :math:`\\ge 20\\log_{10}(1 + 1/M)` and PM :math:`\\ge 2\\arcsin(1/(2M))`; the smaller
    :math:`M` of the two asked for."""
    ms = []
    if gm_db is not None:
        if not gm_db > 0:
            raise DesignConfigError(f'gm_db: expected a gain margin > 0 dB, got {gm_db!r}')
        ms.append(1.0 / (10 ** (gm_db / 20) - 1.0))
    if pm_deg is not None:
        if not 0 < pm_deg < 180:
            raise DesignConfigError(f'pm_deg: expected a phase margin in (0, 180) deg, got {pm_deg!r}')
        ms.append(1.0 / (2.0 * math.sin(math.radians(pm_deg) / 2.0)))
    if not ms:
        raise DesignConfigError('margin_ms: give gm_db, pm_deg or both')
    return min(ms)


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


def _forbidden_m(A: float, B: float, C: float) -> list[tuple[float, float]]:
    """Where :math:`A m^2 + B m + C > 0` for :math:`m > 0`, as intervals of m (0 and inf allowed)."""
    inf = math.inf
    if abs(A) < 1e-14 * (abs(B) + abs(C) + 1e-300):
        if abs(B) < 1e-300:
            return [(0.0, inf)] if C > 0 else []
        r = -C / B
        if B > 0:
            return [(max(r, 0.0), inf)]
        return [(0.0, r)] if r > 0 else []
    disc = B * B - 4 * A * C
    if disc <= 0:
        return [(0.0, inf)] if A > 0 else []
    s = math.sqrt(disc)
    r1, r2 = sorted(((-B - s) / (2 * A), (-B + s) / (2 * A)))
    if A > 0:                                  # positive outside the roots
        iv = [(0.0, r1)] if r1 > 0 else []
        return iv + [(max(r2, 0.0), inf)]
    return [(max(r1, 0.0), r2)] if r2 > 0 else []   # positive between the roots


def forbidden(spec: Spec, phase_deg: Sequence[float]) -> list[list[Interval]]:
    """The spec's forbidden |L0| intervals in dB at each phase (the union over the template)."""
    out = []
    w2 = spec.w ** 2
    for ph in phase_deg:
        u = np.exp(1j * math.radians(ph))
        A = np.abs(spec.b) ** 2 - w2 * np.abs(spec.d) ** 2
        B = 2 * np.real(np.conj(spec.a) * spec.b * u) - 2 * w2 * np.real(np.conj(spec.c) * spec.d * u)
        C = np.abs(spec.a) ** 2 - w2 * np.abs(spec.c) ** 2
        iv: list[tuple[float, float]] = []
        for k in range(A.size):
            iv += _forbidden_m(float(A[k]), float(B[k]), float(C[k]))
        out.append([(None if lo <= 0 else 20 * math.log10(lo), None if hi == math.inf else 20 * math.log10(hi))
                    for lo, hi in _merge(iv) if hi > lo])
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
