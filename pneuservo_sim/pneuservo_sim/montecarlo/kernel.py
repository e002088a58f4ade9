r"""The closed loop of one Monte Carlo sample, compiled: law, sensor, plant and streaming metrics.

One call runs whole samples from rest at mid-stroke to the end (the parallelism is Dask's: one
chunk per task, one thread per worker). Nothing here is a computation of its own: period
:math:`k` (:math:`t_k = kT`) does what the lockstep cores do (:mod:`pneuservo_sim.loop.closed_loop`)
with the one definition of each step, inlined:

1. fold the true position :math:`y_k` into the sample's figures (:mod:`pneuservo_sim.analysis.folds`);
2. measure :math:`y_{m,k}` (:func:`~pneuservo_sim.sensor.measure_volts`' formula with the sample's
   ``k``-th normal draw) and, for a law with pressure feedback, the chamber pressures
   (:func:`~pneuservo_sim.sensor.transducer_step`'s formula, the one of
   :class:`~pneuservo_sim.sensor.PressureSensors`, with the sample's draws);
3. step the law (:func:`~pneuservo_sim.loop.law_kernel.law_lanes`);
4. advance the plant over :math:`[t_k, t_{k+1})` (:func:`~pneuservo_sim.model.rk4_substep`) with the
   load force :math:`F_L` from period ``n_load`` on.

:func:`run_lanes` runs a group of plants with one valve model and one number of sub-steps side by
side in SIMD lanes (what :mod:`.chunk` uses); :func:`run_samples`, the reference, runs one sample
after the other through the single plant's :func:`~pneuservo_sim.model.advance` and the scalar
:func:`~pneuservo_sim.loop.law_kernel.law_step`. Both give every sample the same numbers bit for
bit (tested), and so does a sample replayed through :func:`~pneuservo_sim.loop.closed_loop.simulate`
or over ROS.

The figures (setpoint :math:`r` held from :math:`t_0`):

* ``rise_time_s``, ``settling_time_s``, ``overshoot_pct``: :func:`~pneuservo_sim.analysis.folds.fold_step`
  on :math:`z = y/r` over the periods before the load (settling NaN if still outside the band at
  the load step);
* ``envelope_violation_m``: :math:`\max_k \max(y_k - y_{U,k}, y_{L,k} - y_k)` against the T_L/T_U
  step envelope (> 0: outside);
* ``load_peak_m``, ``load_recovery_s``: :func:`~pneuservo_sim.analysis.folds.fold_load` on
  :math:`y - r` from the load step, band ``band_m``;
* ``steady_error_m``: the mean of :math:`y - r` over the last 5 % of the run
  (:func:`~pneuservo_sim.analysis.folds.fold_tail`);
* ``iae_m_s``: :math:`\sum_k |r - y_k| T`; ``saturation_fraction``: periods with :math:`u \ne u^*`;
  ``end_stop_fraction``: periods at an end stop (:math:`|y_k| \ge` half stroke);
* ``stable``: 1 if the integration stayed finite and the position spans at most ``band_m`` over
  the last 5 % of the run (at rest, no limit cycle), else 0. A diverged sample has NaN metrics.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from ..analysis.folds import (
    LOAD_START,
    STEP_START,
    TAIL_START,
    finish_step,
    finish_tail,
    fold_load,
    fold_step,
    fold_tail,
)
from ..loop.law_kernel import LawWork, law_lanes, law_matrices, law_step, law_work, work_size
from ..model import I_HALF, _inline, advance, own_name
from ..model_lanes import _lanes_body
from ..sensor import measure_inline, transducer_inline
from .job import METRICS

__all__ = ['METRICS', 'RunSpec', 'SampleInputs', 'run_samples', 'run_lanes']

(_RISE, _SETTLE, _OVER, _ENV, _PEAK, _REC, _STEADY, _IAE, _SAT, _STOP, _STABLE) = range(len(METRICS))
BAND = 0.02         # the settling band, fraction of the step
# rows of the running figures: the step fold (11), the load fold (3), the tail fold (3), then these
_S0, _L0, _T0 = 0, 11, 14
A_ENV, A_IAE, A_SAT, A_STOP, A_DIV = range(17, 22)
N_ACC = 22


class RunSpec(NamedTuple):
    """What every sample of a call runs: period ``dt`` (s), ``steps`` periods, the load ``force_n``
    (N) from period ``n_load`` on, the step ``step_m`` (m), the band ``band_m`` (m) and the T_L/T_U
    envelope at periods ``0 .. n_load - 1`` (m)."""

    dt: float
    steps: int
    n_load: int
    step_m: float
    force_n: float
    band_m: float
    env_lo: np.ndarray
    env_hi: np.ndarray


class SampleInputs(NamedTuple):
    """Per sample (one entry or column each): the prefilter state after the bumpless reset ``xf0``
    (n, n_F), the normal draws ``noise_t`` (steps, n), the sensor gain (V/m), noise std (V) and
    quantisation (V), and the valve limit (V). For a law with pressure feedback: H's state at
    rest ``xh0`` (n, n_H), the transducers' draws ``pnoise_t`` (steps, 2, n; chamber a, then b) and
    their figures ``psens`` (8, n: :data:`PSENS` rows); else ``pnoise_t`` is (0, 2, n)."""

    xf0: np.ndarray
    noise_t: np.ndarray
    gain: np.ndarray
    std: np.ndarray
    quant: np.ndarray
    limit: np.ndarray
    xh0: np.ndarray
    pnoise_t: np.ndarray
    psens: np.ndarray


#: rows of :attr:`SampleInputs.psens`
PSENS = ('pressure_gain_a', 'pressure_gain_b', 'pressure_offset_a', 'pressure_offset_b', 'pressure_noise_std',
         'pressure_quantisation', 'pressure_full_scale', 'lag')


@_inline
def _tail(run: RunSpec) -> int:
    return max(1, run.steps // 20)


@_inline
def _get3(acc: np.ndarray, j: int, i: int) -> tuple[float, float, float]:
    return acc[j, i], acc[j + 1, i], acc[j + 2, i]


@_inline
def _put3(acc: np.ndarray, j: int, i: int, s: tuple) -> None:
    acc[j, i], acc[j + 1, i], acc[j + 2, i] = s


@_inline
def _get_step(acc: np.ndarray, i: int) -> tuple:
    return (acc[0, i], acc[1, i], acc[2, i], acc[3, i], acc[4, i], acc[5, i], acc[6, i], acc[7, i], acc[8, i],
            acc[9, i], acc[10, i])


@_inline
def _put_step(acc: np.ndarray, i: int, s: tuple) -> None:
    (acc[0, i], acc[1, i], acc[2, i], acc[3, i], acc[4, i], acc[5, i], acc[6, i], acc[7, i], acc[8, i], acc[9, i],
     acc[10, i]) = s


@_inline
def _start(acc: np.ndarray) -> None:
    for i in range(acc.shape[1]):
        _put_step(acc, i, STEP_START)
        _put3(acc, _L0, i, LOAD_START)
        _put3(acc, _T0, i, TAIL_START)
        acc[A_ENV, i] = -math.inf
        acc[A_IAE, i] = 0.0
        acc[A_SAT, i] = 0.0
        acc[A_STOP, i] = 0.0
        acc[A_DIV, i] = 0.0


@_inline
def _observe(acc: np.ndarray, k: int, ys: np.ndarray, half: np.ndarray, run: RunSpec) -> None:
    """Fold the true positions ``ys`` of period ``k`` into the running figures (module notes)."""
    n = acc.shape[1]
    if k < run.n_load:
        t, lo, hi = k * run.dt, run.env_lo[k], run.env_hi[k]
        for i in range(n):
            _put_step(acc, i, fold_step(_get_step(acc, i), t, ys[i] / run.step_m, BAND))
            acc[A_ENV, i] = max(acc[A_ENV, i], max(ys[i] - hi, lo - ys[i]))
    else:
        t = (k - run.n_load) * run.dt
        for i in range(n):
            _put3(acc, _L0, i, fold_load(_get3(acc, _L0, i), t, ys[i] - run.step_m, run.band_m))
    for i in range(n):
        acc[A_IAE, i] += abs(ys[i] - run.step_m) * run.dt
        acc[A_STOP, i] += 1.0 if abs(ys[i]) >= half[i] else 0.0
    if k >= run.steps - _tail(run):
        for i in range(n):
            _put3(acc, _T0, i, fold_tail(_get3(acc, _T0, i), ys[i] - run.step_m, ys[i]))


@_inline
def _finish(acc: np.ndarray, i: int, run: RunSpec, o: np.ndarray) -> None:
    """The metrics of lane ``i`` (module notes) from the running figures, into ``o``."""
    if acc[A_DIV, i] != 0.0:
        o[:] = math.nan
        o[_STABLE] = 0.0
        return
    o[_RISE], _, o[_SETTLE], o[_OVER] = finish_step(_get_step(acc, i), BAND)
    o[_ENV] = acc[A_ENV, i]
    o[_PEAK], o[_REC], _ = _get3(acc, _L0, i)
    o[_STEADY], span = finish_tail(_get3(acc, _T0, i), _tail(run))
    o[_IAE] = acc[A_IAE, i]
    o[_SAT] = acc[A_SAT, i] / run.steps
    o[_STOP] = acc[A_STOP, i] / run.steps
    o[_STABLE] = 1.0 if span <= run.band_m else 0.0


@_inline
def _measure(ys: np.ndarray, k: int, smp: SampleInputs, w: LawWork) -> None:
    """The measured positions of period ``k`` (m) into the law's inputs."""
    z = smp.noise_t[k]
    for i in range(w.y.shape[0]):
        w.y[i] = measure_inline(ys[i], smp.gain[i], smp.std[i], smp.quant[i], z[i]) / smp.gain[i]


@_inline
def _measure_pressure(pa: np.ndarray, pb: np.ndarray, q: np.ndarray, first: bool, z: np.ndarray, c: np.ndarray,
                      p_out: np.ndarray) -> None:
    """The measured load pressures :math:`p_a - p_b` (Pa) of one period into ``p_out``: chamber
    pressures ``pa``, ``pb``, the transducers' lag states ``q`` (2, n, advanced), the period's draws
    ``z`` (2, n) and the figures ``c`` (:data:`PSENS` rows, n)."""
    for i in range(p_out.shape[0]):
        q[0, i], ma = transducer_inline(q[0, i], pa[i], first, c[7, i], c[0, i], c[2, i], c[4, i], c[5, i], c[6, i],
                                        z[0, i])
        q[1, i], mb = transducer_inline(q[1, i], pb[i], first, c[7, i], c[1, i], c[3, i], c[4, i], c[5, i], c[6, i],
                                        z[1, i])
        p_out[i] = ma - mb


@_inline
def _diverged(acc: np.ndarray, xs) -> None:  # noqa: ANN001 - xs: the plant's state rows
    """Mark the lanes whose integration left the finite numbers."""
    for i in range(acc.shape[1]):
        ok = math.isfinite(xs[0][i]) and math.isfinite(xs[1][i]) and math.isfinite(xs[2][i]) and math.isfinite(xs[3][i])
        acc[A_DIV, i] = acc[A_DIV, i] if ok else 1.0


@numba.njit(cache=True, nogil=True, error_model='numpy')
def run_samples(params: np.ndarray, substeps: np.ndarray, x0: np.ndarray, law: np.ndarray, smp: SampleInputs,
                run: RunSpec, out: np.ndarray) -> None:
    """Every sample alone (module notes): plant ``params[i]`` (:func:`~pneuservo_sim.model.pack_params`)
    from ``x0[i]`` with ``substeps[i]`` RK4 sub-steps; metrics into ``out[i]``."""
    m = law_matrices(law)
    nf, nk, nh = m.fa.shape[0], m.ka.shape[0], m.ha.shape[0]
    acc = np.empty((N_ACC, 1))
    buf = np.empty(work_size(nf, nk, nh, 1))
    ys = np.empty(1)
    half = np.empty(1)
    use_p = smp.pnoise_t.shape[0] > 0
    q = np.empty((2, 1))
    pm = np.zeros(1)
    for i in range(params.shape[0]):
        x, xf, xk, xh = x0[i].copy(), smp.xf0[i].copy(), np.zeros(nk), smp.xh0[i].copy()
        half[0] = params[i, I_HALF]
        _start(acc)
        for k in range(run.steps):
            ys[0] = x[0]
            _observe(acc, k, ys, half, run)
            ym = measure_inline(x[0], smp.gain[i], smp.std[i], smp.quant[i], smp.noise_t[k, i]) / smp.gain[i]
            if use_p:
                _measure_pressure(x[2:3], x[3:4], q, k == 0, smp.pnoise_t[k, :, i:i + 1], smp.psens[:, i:i + 1], pm)
            u, u_unsat = law_step(xf, xk, xh, law, run.step_m, ym, pm[0], smp.limit[i], buf)
            acc[A_SAT, 0] += 1.0 if u != u_unsat else 0.0
            advance(x, u, run.force_n if k >= run.n_load else 0.0, run.dt, substeps[i], params[i])
            _diverged(acc, (x[0:1], x[1:2], x[2:3], x[3:4]))
            if acc[A_DIV, 0] != 0.0:
                break
        _finish(acc, 0, run, out[i])


def run_lanes(xl: np.ndarray, cl: np.ndarray, kind: tuple[bool, bool], substeps: int, law: np.ndarray,
              smp: SampleInputs, run: RunSpec, out: np.ndarray) -> None:
    """:func:`run_samples` for the ``n = out.shape[0]`` plants of one lane group: states ``xl``
    (5, L) and parameters ``cl`` (:func:`pneuservo_sim.model_lanes.lane_table`, one chunk) with
    ``L >= n``, one valve model and one number of sub-steps.

    ``kind`` is ``(orifice valve, any Coulomb/Stribeck friction)``: compile-time constants of four
    kernels (a run-time flag cost the plant loop most of its speed: measured 400 against 113 ns
    per sample and period)."""
    _KERNELS[(bool(kind[0]), bool(kind[1]))](xl, cl, substeps, law, smp, run, out)


def _lanes_loop(orifice: bool, friction: bool):  # noqa: ANN202 - returns a numba dispatcher
    """The closed-loop lane kernel for one valve model and friction flag (:func:`run_lanes`), under a
    name of its own (:func:`~pneuservo_sim.model.own_name`)."""
    def run(xl: np.ndarray, cl: np.ndarray, substeps: int, packed: np.ndarray, smp: SampleInputs, spec: RunSpec,
            out: np.ndarray) -> None:
        n = out.shape[0]
        law = law_matrices(packed)
        nf, nk, nh = law.fa.shape[0], law.ka.shape[0], law.ha.shape[0]
        xf = np.ascontiguousarray(smp.xf0.T)
        xk = np.zeros((nk, n))
        xh = np.ascontiguousarray(smp.xh0.T)
        w = law_work(np.empty(work_size(nf, nk, nh, n)), nf, nk, nh, n)
        w.r[:] = spec.step_m
        w.p[:] = 0.0
        use_p = smp.pnoise_t.shape[0] > 0
        q = np.empty((2, n))
        w.limit[:] = smp.limit
        acc = np.empty((N_ACC, n))
        _start(acc)
        half = cl[I_HALF, :n].copy()
        xs = (xl[0], xl[1], xl[2], xl[3], xl[4])
        ul = np.zeros(xl.shape[1])
        fl = np.zeros(xl.shape[1])
        for k in range(spec.steps):
            _observe(acc, k, xs[0], half, spec)
            _measure(xs[0], k, smp, w)
            if use_p:
                _measure_pressure(xs[2], xs[3], q, k == 0, smp.pnoise_t[k], smp.psens, w.p)
            law_lanes(xf, xk, xh, law, w)
            for i in range(n):
                acc[A_SAT, i] += 1.0 if w.u[i] != w.u_unsat[i] else 0.0
                ul[i] = w.u[i]
                fl[i] = spec.force_n if k >= spec.n_load else 0.0
            _lanes_body(xs, ul, fl, spec.dt, substeps, orifice, friction, cl)
            _diverged(acc, xs)
        for i in range(n):
            _finish(acc, i, spec, out[i])
    return numba.njit(cache=True, nogil=True, error_model='numpy')(own_name(run, orifice, friction))


_KERNELS = {(o, f): _lanes_loop(o, f) for o in (False, True) for f in (False, True)}
