r"""The closed loop of one Monte Carlo sample, compiled: law, sensor, plant and streaming metrics.

One call runs whole samples from rest at mid-stroke to the end (the parallelism is Dask's: one
chunk per task, one thread per worker). :func:`run_lanes` runs a group of plants with one valve
model and one number of sub-steps side by side in the SIMD lanes of
:mod:`pneuservo_sim.model_lanes` (what :mod:`.chunk` uses); :func:`run_samples`, the reference,
runs one sample after the other through the single plant's kernel. Both give every sample the
same numbers bit for bit (tested); the lanes are 15x faster on the box with the linear valve
(113 ns against 1.8 us per sample and period, one thread). Period :math:`k` (:math:`t_k = kT`)
does what the lockstep cores do (:mod:`pneuservo_sim.loop.closed_loop`): measure
:math:`y_{m,k}` (:func:`~pneuservo_sim.sensor.measure_volts` with the sample's ``k``-th normal
draw), step the law (:func:`~pneuservo_sim.loop.law_kernel.law_step`), advance the plant over
:math:`[t_k, t_{k+1})` (:func:`~pneuservo_sim.model.advance`, the single plant's kernel) with the
load force :math:`F_L` from period ``n_load`` on. The same three kernels run in the nodes, so a
sample replayed through :func:`~pneuservo_sim.loop.closed_loop.simulate` or over ROS gives the
same numbers bit for bit.

Nothing is kept per period. The metrics (true position :math:`y`, setpoint :math:`r` held from
:math:`t_0`) follow :func:`pneuservo_sim.analysis.metrics.step_metrics` on the periods before the
load and :func:`pneuservo_design.timeresp.recovery_times` after it:

* ``rise_time_s``: first :math:`z = y/r \ge 0.9`, interpolated; ``settling_time_s``: re-entry
  into :math:`|z - 1| \le 0.02` for good, interpolated (NaN if outside at the load step);
  ``overshoot_pct``: :math:`100 \max(0, \max z - 1)`;
* ``envelope_violation_m``: :math:`\max_k \max(y_k - y_{U,k}, y_{L,k} - y_k)` against the T_L/T_U
  step envelope (> 0: outside);
* ``load_peak_m``: :math:`\max |y - r|` after the load step; ``load_recovery_s``: from the load
  step to the first period after the last one outside ``band_m`` (0 if never outside, inf if
  outside at the end); ``steady_error_m``: mean of :math:`y - r` over the last 5 % of the run;
* ``iae_m_s``: :math:`\sum_k |r - y_k| T`; ``saturation_fraction``: periods with :math:`u \ne u^*`;
  ``end_stop_fraction``: periods at an end stop (:math:`|y_k| \ge` half stroke);
* ``stable``: 1 if the integration stayed finite and the position spans at most ``band_m`` over
  the last 5 % of the run (at rest, no limit cycle), else 0. A diverged sample has NaN metrics.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from ..loop.law_kernel import law_step
from ..model import I_HALF, _inline, advance
from ..model_lanes import _lanes_body
from ..sensor import measure_volts

__all__ = ['METRICS', 'run_samples', 'run_lanes']

METRICS = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'envelope_violation_m', 'load_peak_m',
           'load_recovery_s', 'steady_error_m', 'iae_m_s', 'saturation_fraction', 'end_stop_fraction', 'stable')
(_RISE, _SETTLE, _OVER, _ENV, _PEAK, _REC, _STEADY, _IAE, _SAT, _STOP, _STABLE) = range(len(METRICS))
BAND = 0.02         # the settling band, fraction of the step
# slots of a sample's running figures
(A_T90, A_ZPREV, A_LAST, A_ZOUT, A_ZAFTER, A_ZMAX, A_ENV, A_PEAK, A_LLAST, A_STEADY, A_IAE, A_SAT, A_STOP,
 A_YLO, A_YHI, A_DIV) = range(16)
N_ACC = 16


@_inline
def _start(a: np.ndarray) -> None:
    a[:] = 0.0
    a[A_T90] = math.nan
    a[A_LAST] = a[A_LLAST] = -1.0
    a[A_ZMAX] = a[A_ENV] = a[A_YHI] = -math.inf
    a[A_YLO] = math.inf


@_inline
def _observe(a: np.ndarray, k: int, y: float, half: float, step_m: float, n_load: int, steps: int, tail: int,
             dt: float, band_m: float, env_lo: np.ndarray, env_hi: np.ndarray) -> None:
    """Fold the true position ``y`` at period ``k`` into the running figures ``a``."""
    e = y - step_m
    a[A_IAE] += abs(e) * dt
    if abs(y) >= half:
        a[A_STOP] += 1.0
    if k < n_load:
        z = y / step_m
        if math.isnan(a[A_T90]) and z >= 0.9:
            zp = a[A_ZPREV]
            a[A_T90] = 0.0 if k == 0 else (k - 1) * dt + (0.9 - zp) / (z - zp) * (k * dt - (k - 1) * dt)
        if k > 0 and a[A_LAST] == k - 1:
            a[A_ZAFTER] = z
        if abs(z - 1.0) > BAND:
            a[A_LAST] = k
            a[A_ZOUT] = z
        a[A_ZMAX] = max(a[A_ZMAX], z)
        a[A_ENV] = max(a[A_ENV], max(y - env_hi[k], env_lo[k] - y))
        a[A_ZPREV] = z
    else:
        a[A_PEAK] = max(a[A_PEAK], abs(e))
        if abs(e) > band_m:
            a[A_LLAST] = k
    if k >= steps - tail:
        a[A_STEADY] += e
        a[A_YLO] = min(a[A_YLO], y)
        a[A_YHI] = max(a[A_YHI], y)


@_inline
def _finish(a: np.ndarray, steps: int, n_load: int, tail: int, dt: float, band_m: float, o: np.ndarray) -> None:
    """The metrics (module notes) from the running figures ``a``, into ``o``."""
    if a[A_DIV] != 0.0:
        for j in range(o.shape[0]):
            o[j] = math.nan
        o[_STABLE] = 0.0
        return
    o[_RISE] = a[A_T90]
    last = int(a[A_LAST])
    if last < 0:
        o[_SETTLE] = 0.0
    elif last == n_load - 1:
        o[_SETTLE] = math.nan
    else:
        z_out, z_after = a[A_ZOUT], a[A_ZAFTER]
        edge = 1.0 + BAND if z_out > 1.0 else 1.0 - BAND
        frac = (edge - z_out) / (z_after - z_out) if z_after != z_out else 1.0
        o[_SETTLE] = last * dt + frac * ((last + 1) * dt - last * dt)
    o[_OVER] = 100.0 * max(0.0, a[A_ZMAX] - 1.0)
    o[_ENV] = a[A_ENV]
    o[_PEAK] = a[A_PEAK]
    llast = int(a[A_LLAST])
    o[_REC] = 0.0 if llast < 0 else (math.inf if llast == steps - 1 else (llast + 1 - n_load) * dt)
    o[_STEADY] = a[A_STEADY] / tail
    o[_IAE] = a[A_IAE]
    o[_SAT] = a[A_SAT] / steps
    o[_STOP] = a[A_STOP] / steps
    o[_STABLE] = 1.0 if a[A_YHI] - a[A_YLO] <= band_m else 0.0


@numba.njit(cache=True, nogil=True, error_model='numpy')
def run_samples(params: np.ndarray, substeps: np.ndarray, x0: np.ndarray, xf0: np.ndarray, noise: np.ndarray,
                sensor: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float,
                ka: np.ndarray, kb: np.ndarray, kc: np.ndarray, kd: float, law_gain: float, limits: np.ndarray,
                clamp: bool, dt: float, steps: int, n_load: int, step_m: float, force_n: float, band_m: float,
                env_lo: np.ndarray, env_hi: np.ndarray, out: np.ndarray) -> None:
    """Run sample ``i`` of the arrays for every row (module notes); metrics into ``out[i]``.

    Parameters
    ----------
    params
        Packed plant parameters (N, N_PARAMS) (:func:`pneuservo_sim.model.pack_params`).
    substeps
        RK4 sub-steps per period of each sample (N,).
    x0
        The initial plant states (N, 5): at rest at mid-stroke.
    xf0
        The prefilter state after the bumpless reset at the first measurement (N, n_F).
    noise
        Standard normal draws (N, steps), the sample's sensor generator in order.
    sensor
        Per sample: sensor gain (V/m), noise std (V), quantisation (V) (N, 3).
    fa, fb, fc, fd, ka, kb, kc, kd, law_gain, limits, clamp
        The discrete law (:class:`~pneuservo_sim.loop.law.TwoDofLaw`), its valve limit per sample (V).
    steps, n_load, step_m, force_n, band_m
        Periods per run, first period with the load, the step (m), the load (N), the band (m).
    env_lo, env_hi
        The T_L/T_U step envelope of the step at periods ``0 .. n_load - 1`` (m).
    """
    tail = max(1, steps // 20)
    a = np.empty(N_ACC)
    sf, sk = np.empty(fa.shape[0]), np.empty(ka.shape[0])
    for i in range(params.shape[0]):
        p = params[i]
        half = p[I_HALF]
        gain, std, quant = sensor[i, 0], sensor[i, 1], sensor[i, 2]
        x = x0[i].copy()
        xf = xf0[i].copy()
        xk = np.zeros(ka.shape[0])
        _start(a)
        for k in range(steps):
            _observe(a, k, x[0], half, step_m, n_load, steps, tail, dt, band_m, env_lo, env_hi)
            ym = measure_volts(x[0], gain, std, quant, noise[i, k]) / gain
            u, u_unsat = law_step(xf, xk, fa, fb, fc, fd, ka, kb, kc, kd, law_gain, step_m, ym, limits[i], clamp,
                                  sf, sk)
            if u != u_unsat:
                a[A_SAT] += 1.0
            advance(x, u, force_n if k >= n_load else 0.0, dt, substeps[i], p)
            if not (math.isfinite(x[0]) and math.isfinite(x[1]) and math.isfinite(x[2]) and math.isfinite(x[3])):
                a[A_DIV] = 1.0
                break
        _finish(a, steps, n_load, tail, dt, band_m, out[i])


@_inline
def _lanes_dot(c: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """``out[i] = sum_j c[j] x[j, i]``, summed from 0.0 in index order (as ``law_kernel._dot``)."""
    for i in range(out.shape[0]):
        out[i] = 0.0
    for j in range(c.shape[0]):
        cj = c[j]
        for i in range(out.shape[0]):
            out[i] += cj * x[j, i]


@_inline
def _lanes_matvec(a: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """``out[r, i] = sum_j a[r, j] x[j, i]`` for every row ``r``, as :func:`_lanes_dot`."""
    for r in range(a.shape[0]):
        _lanes_dot(a[r], x, out[r])


def run_lanes(xl: np.ndarray, cl: np.ndarray, orifice: bool, friction: bool, substeps: int, xf0: np.ndarray,
              noise_t: np.ndarray,
              sensor: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float,
              ka: np.ndarray, kb: np.ndarray, kc: np.ndarray, kd: float, law_gain: float, limits: np.ndarray,
              clamp: bool, dt: float, steps: int, n_load: int, step_m: float, force_n: float, band_m: float,
              env_lo: np.ndarray, env_hi: np.ndarray, out: np.ndarray) -> None:
    """:func:`run_samples` for the ``n`` plants of one lane group: states ``xl`` (5, L) and the lane
    table ``cl`` (:func:`pneuservo_sim.model_lanes.lane_table`, one chunk) with ``L >= n``; the
    noise draws transposed, ``noise_t`` (steps, n); the other arguments have one row per plant
    (``n = out.shape[0]``).

    Sensor, law and metrics run over the lanes too (loops over plants with selects only, so they
    vectorise), each lane with the operations of :func:`~pneuservo_sim.sensor.measure_volts`,
    :func:`~pneuservo_sim.loop.law_kernel.law_step` and :func:`_observe` in their order: the
    figures equal :func:`run_samples` bit for bit (a test checks). The valve model and whether
    any plant has Coulomb/Stribeck friction are compile-time constants of four kernels (a run-time
    flag cost the plant loop most of its speed: measured 400 against 113 ns per sample and period).
    """
    kernel = _KERNELS[(bool(orifice), bool(friction))]
    kernel(xl, cl, substeps, xf0, noise_t, sensor, fa, fb, fc, fd, ka, kb, kc, kd, law_gain, limits, clamp, dt, steps,
           n_load, step_m, force_n, band_m, env_lo, env_hi, out)


def _lanes_loop(orifice: bool, friction: bool):  # noqa: ANN202 - returns a numba dispatcher
    """The closed-loop lane kernel for one valve model (module notes of :func:`run_lanes`)."""
    @numba.njit(cache=True, nogil=True, error_model='numpy')
    def run(xl: np.ndarray, cl: np.ndarray, substeps: int, xf0: np.ndarray, noise_t: np.ndarray,
            sensor: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray, fd: float,
            ka: np.ndarray, kb: np.ndarray, kc: np.ndarray, kd: float, law_gain: float, limits: np.ndarray,
            clamp: bool, dt: float, steps: int, n_load: int, step_m: float, force_n: float, band_m: float,
            env_lo: np.ndarray, env_hi: np.ndarray, out: np.ndarray) -> None:
        n = out.shape[0]
        width = xl.shape[1]
        nf, nk = fa.shape[0], ka.shape[0]
        tail = max(1, steps // 20)
        xf = np.ascontiguousarray(xf0.T)
        xk = np.zeros((nk, n))
        xfn = np.empty((nf, n))
        xkn = np.empty((nk, n))
        gain = sensor[:, 0].copy()
        std = sensor[:, 1].copy()
        quant = sensor[:, 2].copy()
        lim = limits.copy()
        half = cl[I_HALF, :n].copy()
        ys = xl[0]
        ul = np.zeros(width)
        fl = np.zeros(width)
        ym = np.empty(n)
        rf = np.empty(n)
        e = np.empty(n)
        ckx = np.empty(n)
        uu = np.empty(n)
        hold_dot = np.empty(n)
        t90 = np.full(n, math.nan)
        cross = np.zeros(n, dtype=np.bool_)
        zp_k = np.zeros(n)
        zprev = np.zeros(n)
        last = np.full(n, -1.0)
        zout = np.zeros(n)
        zafter = np.zeros(n)
        zmax = np.full(n, -math.inf)
        env = np.full(n, -math.inf)
        peak = np.zeros(n)
        llast = np.full(n, -1.0)
        steady = np.zeros(n)
        iae = np.zeros(n)
        sat = np.zeros(n)
        stop = np.zeros(n)
        ylo = np.full(n, math.inf)
        yhi = np.full(n, -math.inf)
        div = np.zeros(n)
        rv = law_gain * step_m
        for k in range(steps):
            force = force_n if k >= n_load else 0.0
            # metrics of the states at t_k (as _observe)
            if k < n_load:
                lo_k, hi_k = env_lo[k], env_hi[k]
                tk, tk1 = k * dt, (k - 1) * dt
                ncross = 0
                zp_k[:] = zprev
                for i in range(n):
                    y = ys[i]
                    ee = y - step_m
                    iae[i] += abs(ee) * dt
                    stop[i] += 1.0 if abs(y) >= half[i] else 0.0
                    z = y / step_m
                    crossing = math.isnan(t90[i]) and z >= 0.9
                    ncross += 1 if crossing else 0
                    cross[i] = crossing
                    zafter[i] = z if (k > 0 and last[i] == k - 1) else zafter[i]
                    out_band = abs(z - 1.0) > BAND
                    last[i] = k if out_band else last[i]
                    zout[i] = z if out_band else zout[i]
                    zmax[i] = max(zmax[i], z)
                    env[i] = max(env[i], max(y - hi_k, lo_k - y))
                    zprev[i] = z
                if ncross:          # once per lane in a run: the interpolation outside the vector loop
                    for i in range(n):
                        if cross[i]:
                            z, zp = ys[i] / step_m, zp_k[i]
                            t90[i] = 0.0 if k == 0 else tk1 + (0.9 - zp) / (z - zp) * (tk - tk1)
            else:
                for i in range(n):
                    y = ys[i]
                    ee = y - step_m
                    iae[i] += abs(ee) * dt
                    stop[i] += 1.0 if abs(y) >= half[i] else 0.0
                    peak[i] = max(peak[i], abs(ee))
                    llast[i] = k if abs(ee) > band_m else llast[i]
            if k >= steps - tail:
                for i in range(n):
                    y = ys[i]
                    steady[i] += y - step_m
                    ylo[i] = min(ylo[i], y)
                    yhi[i] = max(yhi[i], y)
            # the sensor (as measure_volts, then / gain)
            zk = noise_t[k]
            for i in range(n):
                v = gain[i] * ys[i]
                v = v + std[i] * zk[i] if std[i] > 0.0 else v
                v = quant[i] * np.rint(v / quant[i]) if quant[i] > 0.0 else v
                ym[i] = v / gain[i]
            # the law (as law_step: every sum from 0.0 in index order)
            _lanes_dot(fc, xf, rf)
            _lanes_matvec(fa, xf, xfn)
            for r in range(nf):
                for i in range(n):
                    xfn[r, i] = xfn[r, i] + fb[r] * rv
            _lanes_dot(kc, xk, ckx)
            for i in range(n):
                rf[i] = rf[i] + fd * rv
                e[i] = rf[i] - law_gain * ym[i]
                uu[i] = ckx[i] + kd * e[i]
            _lanes_matvec(ka, xk, xkn)
            for r in range(nk):
                for i in range(n):
                    xkn[r, i] = xkn[r, i] + kb[r] * e[i]
            _lanes_dot(kc, xkn, hold_dot)
            for i in range(n):
                u = min(max(uu[i], -lim[i]), lim[i])
                s_i = u != uu[i]
                sat[i] += 1.0 if s_i else 0.0
                hold = clamp and s_i and (hold_dot[i] - ckx[i]) * uu[i] > 0.0
                for r in range(nk):
                    xk[r, i] = xk[r, i] if hold else xkn[r, i]
                ul[i] = u
                fl[i] = force
            for r in range(nf):
                for i in range(n):
                    xf[r, i] = xfn[r, i]
            _lanes_body(xl[0], xl[1], xl[2], xl[3], xl[4], ul, fl, dt, substeps, orifice, friction, cl)
            for i in range(n):
                ok = (math.isfinite(xl[0, i]) and math.isfinite(xl[1, i]) and math.isfinite(xl[2, i])
                      and math.isfinite(xl[3, i]))
                div[i] = div[i] if ok else 1.0
        a = np.empty(N_ACC)
        for i in range(n):
            a[A_T90], a[A_ZPREV], a[A_LAST], a[A_ZOUT], a[A_ZAFTER] = t90[i], zprev[i], last[i], zout[i], zafter[i]
            a[A_ZMAX], a[A_ENV], a[A_PEAK], a[A_LLAST], a[A_STEADY] = zmax[i], env[i], peak[i], llast[i], steady[i]
            a[A_IAE], a[A_SAT], a[A_STOP] = iae[i], sat[i], stop[i]
            a[A_YLO], a[A_YHI], a[A_DIV] = ylo[i], yhi[i], div[i]
            _finish(a, steps, n_load, tail, dt, band_m, out[i])
    return run


_KERNELS = {(o, f): _lanes_loop(o, f) for o in (False, True) for f in (False, True)}
