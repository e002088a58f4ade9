"""Verification of any (K, F) on a case's whole grid: stability, margins, norms, steps, bound checks.

Everything is computed per plant (row 0 = nominal, rows 1.. = the grid) and summarised as the
nominal value and the worst case over the grid. The step metrics are those of
:mod:`pneuservo_sim.analysis.metrics` (the one implementation); responses are exact samples of the
linear closed loops (:func:`pneuservo_design.timeresp.step_family`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypedDict

import control
import numpy as np
from pneuservo_sim.analysis.metrics import step_metrics_rows

from ..design_config import DesignCase
from ..freq import margins, tf_response
from ..specs.bounds import check_frequency_bounds, check_time_bounds, qft_constraint
from ..specs.rows import WORST_IS_MAX, WORST_IS_MIN
from ..specs.weights import WeightParams, control_weight, performance_weight
from ..timeresp import load_step_family, recovery_times, step_family
from ..uncertainty_weight import multiplicative_envelope

__all__ = ['FrequencyChecks', 'frequency_checks', 'verify', 'WORST_IS_MAX', 'WORST_IS_MIN', 'Verification',
           'RobustStability', 'BoundsSummary', 'LoadStepGoal', 'QftConstraint']



@dataclass(frozen=True)
class FrequencyChecks:
    """Frequency-domain results per plant (arrays of length N) and the QFT constraint (31)."""

    max_pole_real: np.ndarray
    gm_db: np.ndarray
    pm_deg: np.ndarray
    t_mag: np.ndarray          # |T_i(jw)|, (N, n_omega)
    t_resp: np.ndarray         # T_i(jw)
    s_resp: np.ndarray         # S_i(jw)
    k_resp: np.ndarray         # K(jw)
    qft_ok: bool
    qft_worst: float

    @property
    def stable(self) -> np.ndarray:
        return self.max_pole_real < 0


def frequency_checks(case: DesignCase, k: control.TransferFunction) -> FrequencyChecks:
    """Closed-loop poles, margins and the QFT constraint of ``K`` over the case's plant set."""
    num, den = np.asarray(k.num[0][0], float), np.asarray(k.den[0][0], float)
    kr = tf_response(k, case.omega)
    loop = kr[None, :] * case.plant_response
    s = 1.0 / (1.0 + loop)
    t = loop * s
    m = margins(case.omega, loop)
    ok, worst = qft_constraint(case.omega, np.abs(t), case.case.bounds, case.design.qft_form)
    return FrequencyChecks(case.plants.max_closed_loop_real(num, den), m.gm_db, m.pm_deg, np.abs(t), t, s, kr,
                           ok, worst)


def _worst(name: str, values: np.ndarray) -> float:
    v = np.asarray(values, float)
    if np.isnan(v).any():
        return math.nan if name not in WORST_IS_MIN else float(np.nanmin(v))
    return float(v.max() if name in WORST_IS_MAX else v.min())


class LoadStepGoal(TypedDict):
    """The case's load step: force (N), band (m) and recovery goal (s)."""

    force_n: float
    band_m: float
    recovery_goal_s: float


class RobustStability(TypedDict):
    """:math:`\\|W_m T_0\\|_\\infty` on the grid and whether it certifies robust stability."""

    wm_t_inf: float
    certified: bool
    wm_bounds_plants: bool
    wm_margin_here: float
    wm: dict[str, Any]


class BoundsSummary(TypedDict):
    """The frequency (dB) and time tracking-bound checks: met, the worst violation and where."""

    freq_ok: bool
    time_ok: bool
    freq_worst_db: float
    freq_worst_at_rad_s: float
    time_worst: float
    time_worst_at_s: float
    freq_failing_plants: int
    time_failing_plants: int


class QftConstraint(TypedDict):
    """Eq (31) on every plant: met, the worst value, the form checked."""

    ok: bool
    worst: float
    form: str


class Verification(TypedDict):
    """What :func:`verify` returns (its notes); ``nominal`` and ``worst`` map the figures of
    :data:`WORST_IS_MAX` and :data:`WORST_IS_MIN` (and ``order``) to values, ``per_plant`` each
    figure to one value per plant (nominal first)."""

    case: str
    parameter_set: str
    plants: int
    stable: bool
    load_step: LoadStepGoal
    unstable_plants: list[int]
    nominal: dict[str, float]
    worst: dict[str, float]
    robust_stability: RobustStability
    bounds: BoundsSummary
    qft_constraint: QftConstraint
    per_plant: dict[str, list[float]]


def verify(case: DesignCase, k: control.TransferFunction, f: control.TransferFunction,
           weights: WeightParams | None = None) -> Verification:
    """Verify ``(K, F)`` on ``case``; returns the JSON-ready dict of ``pneuservo-design verify-paper``.

    Keys: ``nominal`` and ``worst`` (rise_time_s [0-90 %, the paper's], rise_time_10_90_s,
    settling_time_s [2 %], overshoot_pct [of F T], gm_db, pm_deg, peak_s, peak_t, wm_t_inf,
    wp_s_inf, wu_ks_inf, load_peak_m, load_recovery_s, load_steady_error_m [after the case's load
    step, linear, see :func:`pneuservo_design.timeresp.load_step_family`], order), ``plants``
    (grid size), ``stable`` (all plants),
    ``robust_stability`` (:math:`\\|W_m T_0\\|_\\infty` on the grid, < 1 certifies robust stability
    against the fitted multiplicative set when W_m also bounds these plants: ``wm_bounds_plants``,
    ``wm_margin_here`` = :math:`\\min_\\omega(|W_m| - \\ell_m)` over this case's plants), ``bounds``
    (frequency and time checks with the worst violation and where), ``qft_constraint`` and
    ``per_plant`` lists. ``weights`` (default Table 2 of the case) give W_p, W_u for the weighted
    norms.
    """
    w = weights or case.case.table2
    fc = frequency_checks(case, k)
    om = case.omega
    wp = np.abs(tf_response(performance_weight(w.beta, w.a, w.wc, w.zeta1, w.zeta2), om))
    wu = np.abs(tf_response(control_weight(w.wbc, w.Mu, case.design.epsilon), om))
    wm = np.abs(tf_response(case.wm.tf, om))
    wm_margin = float(np.min(wm - multiplicative_envelope(case.plants, om)))
    fr = tf_response(f, om)
    ft = fc.t_resp * fr[None, :]
    fb = check_frequency_bounds(om, ft, case.case.bounds)
    t, y = step_family(case.plants, control.ss(k), control.ss(f), case.case.horizon, case.design.dt)
    yl, yu = case.envelopes
    tb = check_time_bounds(t, y, yl, yu, case.design.time_tolerance)
    steps = step_metrics_rows(t, y, 1.0, 0.0)
    load = case.case.load
    tl, yl_, final = load_step_family(case.plants, control.ss(k), load.force_n, case.case.horizon, case.design.dt)
    recovery = recovery_times(tl, yl_, final, load.band_m)
    per = {
        'stable': fc.stable.tolist(),
        'rise_time_s': [m.rise_time_s for m in steps],
        'rise_time_10_90_s': [m.rise_time_10_90_s for m in steps],
        'settling_time_s': [m.settling_time_s for m in steps],
        'overshoot_pct': [m.overshoot_pct for m in steps],
        'gm_db': fc.gm_db.tolist(), 'pm_deg': fc.pm_deg.tolist(),
        'peak_s': np.abs(fc.s_resp).max(axis=1).tolist(), 'peak_t': fc.t_mag.max(axis=1).tolist(),
        'wm_t_inf': (wm[None, :] * fc.t_mag).max(axis=1).tolist(),
        'wp_s_inf': (wp[None, :] * np.abs(fc.s_resp)).max(axis=1).tolist(),
        'wu_ks_inf': (wu[None, :] * np.abs(fc.k_resp[None, :] * fc.s_resp)).max(axis=1).tolist(),
        'freq_violation_db': fb.violation.tolist(), 'time_violation': tb.violation.tolist(),
        'load_peak_m': np.abs(yl_).max(axis=1).tolist(), 'load_recovery_s': recovery.tolist(),
        'load_steady_error_m': np.abs(np.nan_to_num(final, nan=np.inf)).tolist(),
    }
    order = len(k.den[0][0]) - 1
    nominal = {key: float(per[key][0]) for key in WORST_IS_MAX + WORST_IS_MIN}
    worst = {key: _worst(key, per[key][1:]) for key in WORST_IS_MAX + WORST_IS_MIN}
    if not fc.stable.all():            # margins and times of an unstable loop mean nothing
        for key in worst:
            worst[key] = math.inf if key in WORST_IS_MAX else -math.inf
    nominal['order'] = worst['order'] = order
    unstable = [i for i in range(1, len(case.plants)) if not fc.stable[i]]
    return {
        'case': case.case.name, 'parameter_set': case.plant_config.parameter_set,
        'plants': len(case.plants) - 1, 'stable': bool(fc.stable.all()),
        'load_step': {'force_n': load.force_n, 'band_m': load.band_m, 'recovery_goal_s': load.recovery_s},
        'unstable_plants': unstable,
        'nominal': nominal, 'worst': worst,
        'robust_stability': {'wm_t_inf': nominal['wm_t_inf'],
                             'certified': bool(nominal['wm_t_inf'] < 1.0 and wm_margin >= -1e-12),
                             'wm_bounds_plants': bool(wm_margin >= -1e-12), 'wm_margin_here': wm_margin,
                             'wm': {'num': case.wm.num, 'den': case.wm.den, 'certificate': case.wm.certificate}},
        'bounds': {'freq_ok': fb.ok, 'time_ok': tb.ok, 'freq_worst_db': fb.worst, 'freq_worst_at_rad_s': fb.at,
                   'time_worst': tb.worst, 'time_worst_at_s': tb.at,
                   'freq_failing_plants': int(np.sum(fb.violation > 1e-9)),
                   'time_failing_plants': int(np.sum(tb.violation > 0))},
        'qft_constraint': {'ok': fc.qft_ok, 'worst': fc.qft_worst, 'form': case.design.qft_form},
        'per_plant': per,
    }
