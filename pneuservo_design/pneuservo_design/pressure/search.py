r"""The pressure feedback around a committed position law: a dynamic pressure feedback (DPF).

Structure. :math:`H(s) = g\,s/(s + \omega_h)` on the measured load pressure :math:`P_L = P_a - P_b`,
subtracted from the position law's command (:mod:`.loop`). Why this one:

* Above :math:`\omega_h` it acts as a static feedback :math:`g P_L`: with :math:`\dot P_L = k_q u - k_c v`
  the chambers then leak at the rate :math:`\lambda = g k_q`, and the air-spring resonance
  :math:`\omega_n = \sqrt{A k_c/M}` (29 rad/s at 100 kg) is damped directly, which no position-only
  controller certified with one multiplicative W_m can do (``pneuservo-design limits``).
* At DC :math:`H(0) = 0`: a constant load needs :math:`P_L = F_L/A` at rest, which a static pressure
  feedback would oppose with a steady command, i.e. a steady position error through K. With the
  high-pass the valve integrator still gives zero steady-state error, and the transducers'
  offsets (``pressure_offset_a/b``) do not reach the valve either.
* Low-frequency loop gain :math:`G_y \approx k_q/(k_c s)` is unchanged, so the position law's
  tracking design (the QFT bounds, the prefilter) still applies.

The classical cascade procedure closes the inner loop first; here the outer law is the committed,
certified position design (``base``), and the two parameters of H are chosen with it closed: every
pair of a log grid over the case's ranges is judged worst case over the grid of plants
(:func:`~.loop.evaluate`), and the feasible pair (Table 3's rows, the margins at both loop-breaking
points, the load goal) with the least worst-case recovery wins. :func:`~.certificate.certify` then
judges it on the random sample and the transducer gain errors; the first candidate that passes
is the design.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec, TransferFunctionSpec

from ..specs.pressure_settings import PressureSettings
from ..specs.rows import row_goal
from .loop import Blocks, Evaluation, TwoLoopPlants, evaluate

__all__ = ['dpf', 'Candidate', 'feasible', 'search', 'shortfalls']


def dpf(gain: float, corner: float) -> TransferFunctionSpec:
    """:math:`H(s) = g s/(s + \\omega_h)` (V/Pa)."""
    return TransferFunctionSpec((float(gain), 0.0), (1.0, float(corner)))


@dataclass(frozen=True)
class Candidate:
    gain: float
    corner: float
    evaluation: Evaluation

    @property
    def h(self) -> TransferFunctionSpec:
        return dpf(self.gain, self.corner)


def shortfalls(worst: Mapping[str, float], table3: Mapping[str, float], s: PressureSettings) -> list[str]:
    """What ``worst`` misses: Table 3's step rows (its ``–`` overshoot read as
    :func:`~pneuservo_design.specs.rows.row_goal` does), the margins, the load goal (empty: feasible)."""
    miss = []
    for key in ('rise_time_s', 'settling_time_s', 'overshoot_pct'):
        v, goal = worst[key], row_goal(key, table3[key])
        if not (v <= goal):
            miss.append(f'{key} {v:.3g} > {goal:g}')
    for key, goal in s.margins.items():
        if not (worst[key] >= goal):
            miss.append(f'{key} {worst[key]:.3g} < {goal:g}')
    if not (worst['load_recovery_s'] <= s.recovery_s):
        miss.append(f'load_recovery_s {worst["load_recovery_s"]:.3g} > {s.recovery_s:g}')
    if not (worst['load_steady_error_m'] == 0.0):
        miss.append(f'load_steady_error_m {worst["load_steady_error_m"]:.3g} != 0')
    if not (worst['max_pole_real'] < 0):
        miss.append('unstable')
    return miss


def feasible(ev: Evaluation, table3: Mapping[str, float], s: PressureSettings) -> bool:
    return not shortfalls(ev.worst, table3, s)


def _slack(ev: Evaluation, s: PressureSettings) -> float:
    """The least relative margin excess (a tie-breaker: the more robust of two equal recoveries)."""
    return min(ev.worst[k] / g - 1.0 for k, g in s.margins.items())


def search(base: ControllerSpec, plants: TwoLoopPlants, omega: np.ndarray, table3: Mapping[str, float],
           s: PressureSettings, *, horizon: float, dt: float, gains: Sequence[float] | None = None
           ) -> list[Candidate]:
    """Every grid pair's evaluation on ``plants``, feasible ones first (least worst-case recovery,
    then the largest margin slack), then the rest by recovery. ``gains`` replaces the settings' log
    grid of g (a cascade's g is fixed: only its corner is searched)."""
    lag = 2.0 * math.pi * s.bandwidth_hz
    out = []
    for g in np.geomspace(*s.gain_range, s.points) if gains is None else gains:
        for wh in np.geomspace(*s.corner_range, s.points):
            ev = evaluate(plants, Blocks.from_spec(base, dpf(g, wh)), omega, lag, horizon=horizon, dt=dt,
                          force_n=s.force_n, band_m=s.band_m)
            out.append(Candidate(float(g), float(wh), ev))

    def rank(c: Candidate) -> tuple[int, float, float]:
        rec = c.evaluation.worst['load_recovery_s']
        return (0 if feasible(c.evaluation, table3, s) else 1, rec if math.isfinite(rec) else math.inf,
                -_slack(c.evaluation, s))
    return sorted(out, key=rank)

