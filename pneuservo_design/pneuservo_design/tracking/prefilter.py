"""The QFT prefilter fit (the bounds and the constraint: :mod:`pneuservo_design.specs.bounds`).

The prefilter F has the bounds' unit DC gain and real time constants; it is fitted to keep every
plant's closed loop F T_i within the tracking bounds in both domains, on an active set of the worst
plants (see :func:`fit_prefilter`).
"""
from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.optimize
from pneuservo_sim.analysis.metrics import step_metrics_rows

from ..errors import FitError
from ..specs.bounds import BoundCheck, TrackingBounds, check_frequency_bounds, check_time_bounds
from .kernel import filter_rows, filtered_figures

__all__ = ['Prefilter', 'prefilter_tf', 'prefilter_response',
           'prefilter_tustin', 'family_speed', 'TrackingProblem', 'tracking_penalty',
           'fit_prefilter']


@dataclass(frozen=True)
class Prefilter:
    """Fitted prefilter ``F = prod(tau_z s + 1) / prod(tau_p s + 1)`` and its fit summary."""

    tf: control.TransferFunction
    tau_zeros: tuple[float, ...]
    tau_poles: tuple[float, ...]
    freq: BoundCheck
    time: BoundCheck
    worst_rise_time_s: float
    worst_settling_time_s: float
    worst_overshoot_pct: float


def prefilter_tf(tau_zeros: np.ndarray, tau_poles: np.ndarray) -> control.TransferFunction:
    r""":math:`F(s) = \prod_j(\tau_{z,j}s + 1)/\prod_k(\tau_{p,k}s + 1)` (unit DC gain)."""
    num, den = np.array([1.0]), np.array([1.0])
    for t in tau_zeros:
        num = np.polymul(num, [t, 1.0])
    for t in tau_poles:
        den = np.polymul(den, [t, 1.0])
    return control.tf(num, den)


def prefilter_response(tau_zeros: np.ndarray, tau_poles: np.ndarray, omega: np.ndarray) -> np.ndarray:
    r""":math:`F(j\omega)` of :func:`prefilter_tf` straight from the time constants."""
    jw = 1j * np.asarray(omega, dtype=float)
    out = np.ones_like(jw)
    for t in tau_zeros:
        out = out * (1.0 + t * jw)
    for t in tau_poles:
        out = out / (1.0 + t * jw)
    return out


def prefilter_tustin(tau_zeros: np.ndarray, tau_poles: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    r"""Tustin equivalent ``(b, a)`` (descending powers of z) of :func:`prefilter_tf`.

    With :math:`s = \frac{2}{T}\frac{z - 1}{z + 1}` each factor maps as
    :math:`\tau s + 1 = \frac{(1 + 2\tau/T) z + (1 - 2\tau/T)}{z + 1}`, so
    :math:`F(z) = (z + 1)^{n_p - n_z} \prod_j((1 + c_j) z + 1 - c_j) / \prod_k((1 + c_k) z + 1 - c_k)`
    with :math:`c = 2\tau/T`: the same filter as ``scipy.signal.bilinear`` without its polynomial
    algebra (the prefilter fit calls it thousands of times).
    """
    b, a = np.array([1.0]), np.array([1.0])
    for t in tau_zeros:
        c = 2.0 * t / dt
        b = np.convolve(b, [1.0 + c, 1.0 - c])
    for t in tau_poles:
        c = 2.0 * t / dt
        a = np.convolve(a, [1.0 + c, 1.0 - c])
    for _ in range(len(tau_poles) - len(tau_zeros)):
        b = np.convolve(b, [1.0, 1.0])
    return b / a[0], a / a[0]


_IDENTITY = np.ones(1)      # the filter y = x, exactly (x * 1.0)


def family_speed(t: np.ndarray, y: np.ndarray, band: float = 0.02) -> tuple[float, float, float]:
    """Worst (max over rows) 0-90 % rise time, 2 % settling time and overshoot (%) of unit steps,
    on sample instants (no interpolation): the fast form used inside optimisation loops; reported
    numbers come from :func:`pneuservo_sim.analysis.metrics.step_metrics`."""
    t = np.asarray(t, dtype=float)
    unbounded = np.full(t.size, np.inf)
    fig = filtered_figures(_IDENTITY, _IDENTITY, np.atleast_2d(np.asarray(y, dtype=float)), t, -unbounded, unbounded,
                           band)
    return float(fig[:, 1].max()), float(fig[:, 2].max()), float(fig[:, 3].max())


class TrackingProblem:
    r"""Bounds and closed-loop data of one feedback design, to score prefilters quickly.

    ``t_resp`` is :math:`T_i(j\omega)`, ``y_t`` the unit-step responses of :math:`T_i` on ``t``
    (uniform sampling). :meth:`score` applies a candidate F, given by its time constants, to both
    (frequency response product, Tustin filter on the samples) and returns the violations and the
    worst speed figures; :meth:`rows` gives the same figures per plant and :meth:`subset` the
    problem restricted to some plants (the active set of :func:`fit_prefilter`).
    """

    def __init__(self, omega: np.ndarray, t_resp: np.ndarray, t: np.ndarray, y_t: np.ndarray,
                 bounds: TrackingBounds, tol: float = 0.0) -> None:
        self.omega, self.t, self.y_t, self.tol = omega, t, y_t, tol
        self.dt = float(t[1] - t[0])
        self.yl, self.yu = bounds.steps(t)
        lo, up = bounds.magnitudes(omega)
        self.band = lo >= bounds.floor
        self.lo_db, self.up_db = 20 * np.log10(lo), 20 * np.log10(up)
        self.t_mag = np.abs(t_resp)
        self.tmag_db = 20 * np.log10(self.t_mag)

    def __len__(self) -> int:
        return int(self.y_t.shape[0])

    def subset(self, rows: Sequence[int]) -> TrackingProblem:
        """The same problem on the plants ``rows`` only (shares the bound data)."""
        sub = copy.copy(self)
        idx = np.asarray(rows, dtype=int)
        sub.y_t, sub.t_mag, sub.tmag_db = self.y_t[idx], self.t_mag[idx], self.tmag_db[idx]
        return sub

    def filtered(self, tau_zeros: np.ndarray, tau_poles: np.ndarray) -> np.ndarray:
        """The plants' steps through F (Tustin on the samples), one row per plant."""
        b, a = prefilter_tustin(tau_zeros, tau_poles, self.dt)
        return filter_rows(b, a, self.y_t)

    def rows(self, tau_zeros: np.ndarray, tau_poles: np.ndarray) -> dict[str, np.ndarray]:
        """Per-plant figures of F: ``freq_upper``/``freq_lower`` (dB outside), ``time`` (fraction of
        the step outside beyond ``tol``), ``rise``, ``settling`` (s) and ``overshoot`` (%)."""
        f_db = 20 * np.log10(np.abs(prefilter_response(tau_zeros, tau_poles, self.omega)))
        m = self.tmag_db + f_db[None, :]
        out = {'freq_upper': (m - self.up_db).max(axis=1),
               'freq_lower': ((self.lo_db[self.band] - m[:, self.band]).max(axis=1) if self.band.any()
                              else np.full(len(self), -np.inf))}
        b, a = prefilter_tustin(tau_zeros, tau_poles, self.dt)
        fig = filtered_figures(b, a, self.y_t, self.t, self.yl, self.yu, 0.02)
        out['time'] = fig[:, 0] - self.tol
        out['rise'], out['settling'], out['overshoot'] = fig[:, 1], fig[:, 2], fig[:, 3]
        return out

    def score(self, tau_zeros: np.ndarray, tau_poles: np.ndarray) -> tuple[float, float, float, float, float]:
        """``(freq violation dB, time violation, worst rise, worst settling, worst overshoot %)``;
        violations <= 0 mean inside the bounds."""
        r = self.rows(tau_zeros, tau_poles)
        return (float(max(r['freq_upper'].max(), r['freq_lower'].max())), float(r['time'].max()),
                float(r['rise'].max()), float(r['settling'].max()), float(r['overshoot'].max()))

    def worst_rows(self, tau_zeros: np.ndarray, tau_poles: np.ndarray, k: int = 3) -> set[int]:
        """The ``k`` worst plants of each figure of :meth:`rows`."""
        out: set[int] = set()
        for v in self.rows(tau_zeros, tau_poles).values():
            out.update(int(i) for i in np.argsort(-v, kind='stable')[:k])
        return out


def _worst(values: Sequence[float]) -> float:
    """The largest of ``values`` that is not NaN (a time never reached), NaN if all are."""
    return float(np.fmax.reduce(np.asarray(values, dtype=float))) if len(values) else math.nan


def tracking_penalty(score: tuple[float, float, float, float, float], targets: Mapping[str, float]) -> float:
    """Penalty of a :meth:`TrackingProblem.score`: 1000 x (dB/20 + step fraction) of bound violation,
    plus 10 x the relative excess of the worst rise/settling time and :data:`OVERSHOOT_WEIGHT` x the
    overshoot excess (percentage points)."""
    vf, vt, tr, ts, os_ = score
    pen = 1000.0 * (max(vf / 20.0, 0.0) + max(vt, 0.0))
    for key, val in (('rise_time_s', tr), ('settling_time_s', ts)):
        if key in targets:
            pen += 10.0 * max(0.0, min(val, 100.0) / targets[key] - 1.0)
    if 'overshoot_pct' in targets:
        pen += OVERSHOOT_WEIGHT * max(0.0, os_ - targets['overshoot_pct'])
    return pen


# a point of overshoot over its target weighs as a rise or settling time 10 % over its own: with a
# weight of 1 the fit of the standard QFT small prefilter bought 0.03 s of rise time with 0.88 %
# worst-case overshoot, where Table 3's column prints none (measured: 0.00 % at weight 10)
OVERSHOOT_WEIGHT = 10.0


ACTIVE_ROWS = 3          # worst plants per figure added to the active set of the prefilter fit
ACTIVE_ROUNDS = 8        # at most this many active-set rounds


def fit_prefilter(problem: TrackingProblem, bounds: TrackingBounds, zeros: int = 1, poles: int = 2,
                  tau_range: tuple[float, float] = (2e-3, 5.0), targets: Mapping[str, float] | None = None,
                  start: Sequence[float] | None = None) -> Prefilter:
    r"""Fit F (``zeros`` lead/lag zeros, ``poles`` real poles) so that :math:`F T_i` lies inside the
    bounds for every plant, in both domains, and is as fast as the targets ask.

    Minimises :func:`tracking_penalty` plus the worst rise and settling times (in units of the
    targets) by Nelder-Mead over :math:`\log\tau`, from ``start`` (e.g. the PSO's prefilter) and a
    few deterministic starts.

    Every figure is a maximum over the plants, and only a few plants attain it, so the search runs
    on an active set: the :data:`ACTIVE_ROWS` worst plants of each figure at every start. After each
    Nelder-Mead run the full objective is evaluated; if it exceeds the active set's (a plant outside
    the set became worst), that plant's figures' worst rows join the set and the search resumes from
    the point found. Since the full objective is :math:`\ge` the active set's everywhere and equal
    at the end, the end point is a local minimum of the full objective as well.
    The returned checks are recomputed on the final F over all plants; the time check there uses
    the step samples of ``problem`` (the verification recomputes them exactly).

    Raises
    ------
    FitError
        If ``zeros > poles`` (F must be proper) or no start gives a finite objective.
    """
    if zeros > poles or poles < 1 or zeros < 0:
        raise FitError(f'prefilter with {zeros} zeros and {poles} poles: expected 0 <= zeros <= poles, poles >= 1')
    tg = {'rise_time_s': 1.0, 'settling_time_s': 1.0, **(targets or {})}
    lb, ub = math.log(tau_range[0]), math.log(tau_range[1])

    def taus_of(x: np.ndarray) -> np.ndarray:
        return np.exp(np.clip(x, lb, ub))

    def objective_on(prob: TrackingProblem):  # noqa: ANN202 - a closure for scipy
        def objective(x: np.ndarray) -> float:
            tau = taus_of(x)
            sc = prob.score(tau[:zeros], tau[zeros:])
            speed = min(sc[2], 100.0) / tg['rise_time_s'] + min(sc[3], 100.0) / tg['settling_time_s']
            return tracking_penalty(sc, tg) + speed
        return objective

    full = objective_on(problem)
    starts = [np.log(np.clip(start, *tau_range))] if start is not None else []
    for a in (0.03, 0.15):
        starts.append(np.log(np.clip([a] * zeros + [a * (1.5 + i) for i in range(poles)], *tau_range)))
    active: set[int] = set()
    for x0 in starts:
        tau = taus_of(x0)
        active |= problem.worst_rows(tau[:zeros], tau[zeros:], ACTIVE_ROWS)
    opts = {'xatol': 1e-3, 'fatol': 1e-5, 'maxiter': 150 * (zeros + poles)}
    best_x, best_full = None, math.inf
    for x in starts:                       # each start to its own local minimum of the full objective
        for _ in range(ACTIVE_ROUNDS):
            r = scipy.optimize.minimize(objective_on(problem.subset(sorted(active))), x, method='Nelder-Mead',
                                        options=opts)
            x, f_full = r.x, full(r.x)
            if f_full < best_full:
                best_x, best_full = x, f_full
            tau = taus_of(x)
            new = problem.worst_rows(tau[:zeros], tau[zeros:], ACTIVE_ROWS) - active
            if f_full <= r.fun + 1e-9 * (1.0 + abs(r.fun)) or not new:
                break
            active |= new
    if best_x is None or not math.isfinite(best_full):
        raise FitError('prefilter fit: no start gave a finite objective')
    taus = taus_of(best_x)
    tf = prefilter_tf(taus[:zeros], taus[zeros:])
    fc = check_frequency_bounds(problem.omega, problem.t_mag * np.abs(prefilter_response(taus[:zeros], taus[zeros:],
                                                                                        problem.omega)), bounds)
    y = problem.filtered(taus[:zeros], taus[zeros:])
    tc = check_time_bounds(problem.t, y, problem.yl, problem.yu, problem.tol)
    ms = step_metrics_rows(problem.t, y, 1.0, 0.0)
    return Prefilter(tf, tuple(float(v) for v in taus[:zeros]), tuple(float(v) for v in taus[zeros:]), fc, tc,
                     _worst([m.rise_time_s for m in ms]), _worst([m.settling_time_s for m in ms]),
                     float(max(m.overshoot_pct for m in ms)))
