"""Step-response and run metrics on recorded arrays: :mod:`.folds`' one definition of each figure.

Rise time follows the paper's definition, 0 -> 90 % of the step: it reproduces the rise times the
paper quotes for its bounds after eq (30) (T_Ls 0.662 s, T_Us 0.194 s, T_Lw 1.78 s, T_Uw 0.507 s;
10 -> 90 % gives 0.571, 0.172, 1.52, 0.449 s). Both are reported. All step quantities are relative
to the *commanded* step (reference), so a response that settles off target does not "settle".
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numba
import numpy as np

from .errors import MetricsError
from .folds import LOAD_START, STEP_START, TAIL_START, finish_step, finish_tail, fold_load, fold_step, fold_tail

__all__ = ['StepMetrics', 'step_metrics', 'step_metrics_rows', 'step_segments', 'tracking_errors', 'control_effort',
           'LoadFigures', 'load_figures']

_jit = numba.njit(cache=True, nogil=True, error_model='numpy')


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of one step; times in s from the step instant, NaN where not reached."""

    rise_time_s: float          # 0 -> 90 % (paper)
    rise_time_10_90_s: float
    settling_time_s: float      # last entry into the +/- band (2 %) around the target
    overshoot_pct: float        # peak beyond the target, % of the step
    steady_state_error: float   # target - final value, in the signal's units
    peak_time_s: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def _check(t: np.ndarray, *signals: np.ndarray) -> None:
    if t.ndim != 1 or t.size < 2:
        raise MetricsError(f'time: expected a 1-D array of >= 2 samples, got shape {t.shape}')
    for s in signals:
        if s.shape != t.shape:
            raise MetricsError(f'signal shape {s.shape} does not match time shape {t.shape}')
    if not np.all(np.diff(t) > 0):
        raise MetricsError('time: samples must be strictly increasing')
    for s in (t, *signals):
        if not np.isfinite(s).all():
            raise MetricsError('signals must be finite (NaN or inf found)')


@_jit
def _scan_steps(t: np.ndarray, z: np.ndarray, band: float) -> np.ndarray:
    """``[t_0.9, t_0.1, settling time, overshoot %]`` of each row of ``z`` (2-D), folded sample by sample."""
    out = np.empty((z.shape[0], 4))
    for r in range(z.shape[0]):
        s = STEP_START
        for i in range(t.shape[0]):
            s = fold_step(s, t[i], z[r, i], band)
        out[r, 0], out[r, 1], out[r, 2], out[r, 3] = finish_step(s, band)
    return out


def _amplitude(target: float, initial: float) -> float:
    amp = float(target) - float(initial)
    if amp == 0.0 or not math.isfinite(amp):
        raise MetricsError(f'step amplitude target - initial = {amp!r}: expected a finite, non-zero step')
    return amp


def step_metrics(t: np.ndarray, y: np.ndarray, target: float, initial: float | None = None,
                 band: float = 0.02, origin: float | None = None, peak: str = 'sample') -> StepMetrics:
    """Metrics of a step response ``y(t)`` from ``initial`` (default ``y[0]``) to ``target``.

    With the normalised response :math:`z = (y - y_0)/(r - y_0)`, folded sample by sample
    (:func:`~.folds.fold_step`): rise time is the first time :math:`z \\ge 0.9` (linear
    interpolation), the 10-90 % rise time is :math:`t_{0.9} - t_{0.1}`, settling time is the time
    after which :math:`|z - 1| \\le` ``band`` holds to the end (NaN if it does not hold at the last
    sample), overshoot is :math:`100 \\max(0, \\max z - 1)`.
    Times are measured from ``origin`` (default ``t[0]``), e.g. the commanded step time between
    two samples. ``peak='parabola'`` places the peak at the vertex of the parabola through the
    largest sample and its neighbours (error O(dt^2) instead of up to dt/2); the overshoot stays
    the largest sample's.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    _check(t, y)
    y0 = float(y[0]) if initial is None else float(initial)
    amp = _amplitude(target, y0)
    tt = t - (t[0] if origin is None else float(origin))
    z = (y - y0) / amp
    t90, t10, ts, overshoot = (float(v) for v in _scan_steps(np.ascontiguousarray(tt),
                                                              np.ascontiguousarray(z)[None, :], float(band))[0])
    ipk = int(np.argmax(z))
    t_pk = float(tt[ipk])
    if peak == 'parabola' and 0 < ipk < z.size - 1:
        z0, z1, z2 = z[ipk - 1], z[ipk], z[ipk + 1]
        curv = z0 - 2.0 * z1 + z2
        if curv < 0.0:                     # a strict maximum: vertex between the neighbours
            d = 0.5 * (z0 - z2) / curv     # in units of the local spacing, |d| <= 1/2
            t_pk += d * (tt[ipk + 1] - tt[ipk - 1]) / 2.0
    return StepMetrics(rise_time_s=t90, rise_time_10_90_s=t90 - t10 if math.isfinite(t90) else math.nan,
                       settling_time_s=ts, overshoot_pct=overshoot,
                       steady_state_error=float(target) - float(y[-1]), peak_time_s=t_pk)


def step_metrics_rows(t: np.ndarray, y: np.ndarray, target: float, initial: float,
                      band: float = 0.02) -> list[StepMetrics]:
    """:func:`step_metrics` (``peak='sample'``, times from ``t[0]``) of every row of ``y`` (shape
    ``(n, len(t))``, e.g. a family of plants' steps), with one check of ``t`` and one kernel call
    for all rows: the same figures, bit for bit, without a Python call per row."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.ndim != 2:
        raise MetricsError(f'signal rows: expected a 2-D array (rows x samples), got shape {y.shape}')
    _check(t, *y[:1])
    if y.shape[1] != t.size:
        raise MetricsError(f'signal shape {y.shape[1:]} does not match time shape {t.shape}')
    if not np.isfinite(y).all():
        raise MetricsError('signals must be finite (NaN or inf found)')
    amp = _amplitude(target, initial)
    tt = t - t[0]
    z = (y - float(initial)) / amp
    res = _scan_steps(np.ascontiguousarray(tt), np.ascontiguousarray(z), float(band))
    t_pk = tt[np.argmax(z, axis=1)] if z.shape[0] else np.zeros(0)
    return [StepMetrics(rise_time_s=float(r[0]),
                        rise_time_10_90_s=float(r[0] - r[1]) if math.isfinite(r[0]) else math.nan,
                        settling_time_s=float(r[2]), overshoot_pct=float(r[3]),
                        steady_state_error=float(target) - float(yr[-1]), peak_time_s=float(tp))
            for r, yr, tp in zip(res, y, t_pk)]


def step_segments(t: np.ndarray, r: np.ndarray, y: np.ndarray, min_step: float = 1e-5,
                  breaks: np.ndarray | None = None, step_times: np.ndarray | None = None,
                  band: float = 0.02) -> list[dict[str, Any]]:
    """Step metrics of every setpoint change in a run.

    The run is cut where ``|r[i] - r[i-1]| > min_step`` (``r`` is the setpoint held on the samples
    ``t``). Step ``j`` is the change from the previous setpoint ``from`` to the new one ``to``,
    commanded at :math:`t_c`: the latest of ``step_times`` (the setpoint's own stamps of its
    changes) at or before the first sample that holds the new value, or that sample's time
    without them. Every time is measured from :math:`t_c`, crossings interpolated linearly
    between samples, the peak by a parabola (:func:`step_metrics`); the quantities are relative to
    the commanded step ``from -> to``. ``from_measured`` is the position at :math:`t_c`
    (interpolated), the measured baseline. The window runs from the sample before the change to the
    sample before the next change or the first of ``breaks`` after it (e.g. load-force changes).
    ``t_end_s`` is the end of the window; ``complete`` is false when the run ends inside the window
    before the response has settled: then ``settling_time_s`` is None and ``overshoot_pct`` is a
    lower bound (``overshoot_lower_bound``). Windows of fewer than 3 samples are skipped.
    """
    t, r, y = (np.asarray(a, dtype=float) for a in (t, r, y))
    _check(t, r, y)
    changes = np.flatnonzero(np.abs(np.diff(r)) > min_step) + 1
    ends = list(changes[1:]) + [t.size]
    cuts = np.sort(np.asarray(breaks, dtype=float)) if breaks is not None else np.zeros(0)
    commanded = np.sort(np.asarray(step_times, dtype=float)) if step_times is not None else np.zeros(0)
    out = []
    for a, b in zip(changes, ends):
        by_run_end = b == t.size
        later = cuts[cuts > t[a] + 1e-12]
        if later.size and later[0] <= t[b - 1] + 1e-12:
            b = int(np.searchsorted(t, later[0] - 1e-12))
            by_run_end = False
        if b - a < 3:
            continue
        k = int(np.searchsorted(commanded, t[a] + 1e-9, side='right')) - 1
        t_c = float(commanded[k]) if k >= 0 and commanded[k] > t[a - 1] - 1e-9 else float(t[a])
        frm, to = float(r[a - 1]), float(r[a])
        sm = step_metrics(t[a - 1:b], y[a - 1:b], target=to, initial=frm, band=band, origin=t_c,
                          peak='parabola').as_dict()
        complete = not (by_run_end and not math.isfinite(sm['settling_time_s']))
        sm.update({'t_start_s': t_c, 't_end_s': float(t[b]) if b < t.size else float(t[-1]), 'from': frm, 'to': to,
                   'from_measured': float(np.interp(t_c, t, y)), 'complete': complete})
        if not complete:
            sm['settling_time_s'] = None
            sm['overshoot_lower_bound'] = True
        out.append(sm)
    return out


def tracking_errors(t: np.ndarray, r: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """IAE, ISE and ITAE of ``e = r - y`` (trapezoidal rule, time from ``t[0]``).

    .. math:: IAE = \\int |e|\\,dt,\\quad ISE = \\int e^2\\,dt,\\quad ITAE = \\int t|e|\\,dt
    """
    t, r, y = (np.asarray(a, dtype=float) for a in (t, r, y))
    _check(t, r, y)
    e = r - y
    tt = t - t[0]
    return {'iae': float(np.trapezoid(np.abs(e), tt)), 'ise': float(np.trapezoid(e * e, tt)),
            'itae': float(np.trapezoid(tt * np.abs(e), tt))}


def control_effort(u: np.ndarray, limit: float, t: np.ndarray | None = None) -> dict[str, float]:
    """Peak and RMS of ``u`` and the fraction of samples at the saturation limit."""
    u = np.asarray(u, dtype=float)
    if u.size == 0 or not np.isfinite(u).all():
        raise MetricsError('control signal: expected a non-empty finite array')
    if not limit > 0:
        raise MetricsError(f'limit: expected > 0, got {limit!r}')
    return {'u_peak': float(np.max(np.abs(u))), 'u_rms': float(np.sqrt(np.mean(u * u))),
            'saturated_fraction': float(np.mean(np.abs(u) >= limit * (1.0 - 1e-12)))}


@dataclass(frozen=True)
class LoadFigures:
    """Per run (one entry per row): the peak deviation (m), the recovery time (s) and, over the last
    ``tail`` samples, the steady error (m) and the position's span (m) (:mod:`.folds`)."""

    peak_m: np.ndarray
    recovery_s: np.ndarray
    steady_error_m: np.ndarray
    tail_span_m: np.ndarray


@_jit
def _scan_load(t: np.ndarray, e: np.ndarray, band: float, tail: int, out: np.ndarray) -> None:
    n = t.shape[0]
    for r in range(e.shape[0]):
        s, rest = LOAD_START, TAIL_START
        for i in range(n):
            s = fold_load(s, t[i], e[r, i], band)
            if i >= n - tail:
                rest = fold_tail(rest, e[r, i], e[r, i])
        out[r, 0], out[r, 1] = s[0], s[1]
        out[r, 2], out[r, 3] = finish_tail(rest, tail)


def load_figures(t: np.ndarray, e: np.ndarray, band: float, tail: int = 1) -> LoadFigures:
    """The load figures of every row of ``e`` (runs x samples), the deviation from the setpoint at
    times ``t`` measured from the load step (module notes of :mod:`.folds`); ``tail`` samples at
    the end give the steady error and the span."""
    t = np.ascontiguousarray(t, dtype=float)
    e = np.ascontiguousarray(np.atleast_2d(e), dtype=float)
    if t.ndim != 1 or e.shape[1] != t.size or t.size < 1:
        raise MetricsError(f'load_figures: expected times (n,) and deviations (runs, n), got {t.shape} and {e.shape}')
    if not 1 <= tail <= t.size:
        raise MetricsError(f'tail: expected 1 .. {t.size} samples, got {tail!r}')
    out = np.empty((e.shape[0], 4))
    _scan_load(t, e, float(band), int(tail), out)
    return LoadFigures(*(out[:, j].copy() for j in range(4)))
