"""Fixed-order refinement of a synthesised (K, F) against the worst case of the whole grid.

The H-infinity step optimises one weighted norm on the *nominal* plant; Table 3's rows and the
tracking bounds are worst-case figures over the grid. This step tunes the reduced controller's
poles, zeros and gain and the prefilter's time constants directly, in the spirit of structured
H-infinity tuning (``systune``/``hinfstruct``): hard goals (closed-loop stability of every plant,
robust stability :math:`\\|W_m T_0\\|_\\infty < 1`, and whichever of the others :class:`Goals`
names hard) and soft goals (the rest of: tracking bounds, worst rise/settling time, overshoot, GM,
PM against the case's ``constraints``) are turned into normalised violations :math:`v_j`
(<= 0 when met) and

.. math:: J = \\max_{soft} v_j + w_h \\textstyle\\sum_{hard} \\max(v_k, 0)
          + 10^{-2}\\textstyle\\sum_{soft} \\max(v_j, 0)

with :math:`w_h` = 100 is minimised by a seeded PSO in a box around the start, polished by
Nelder-Mead. The controller keeps its order and its pole/zero pattern (real roots stay real,
pairs stay pairs), so Table 3's order row is kept by construction.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.optimize

from ..design_config import DesignCase
from ..errors import FitError
from ..freq import tf_response
from ..pso import pso_minimize
from ..specs.bounds import check_frequency_bounds, check_time_bounds
from ..timeresp import load_step_family, recovery_times, step_family
from ..tracking.prefilter import family_speed, prefilter_tf
from ..verify.linear import frequency_checks

__all__ = ['RootForm', 'Goals', 'GoalEvaluator', 'objective', 'RefineResult', 'refine', 'load_recovery']

HARD_WEIGHT = 100.0
# a rational W_m cannot follow the envelope exactly: goals judged on the envelope ask this much
# more of it (measured on refined wide controllers: an order-3 W_m fitted to the K certifies within
# 2 % of its envelope figure, an order-2 one within 4-11 %)
ENVELOPE_SLACK = 1.05


@dataclass(frozen=True)
class RootForm:
    """A real-rational SISO transfer function as gain and roots, with a smooth parameter vector.

    :math:`H(s) = g\\,\\prod_i (s - z_i)/\\prod_j (s - p_j)`. Parameters: :math:`\\log|g|`; per real
    root :math:`\\log|r|` (its sign is kept); per complex pair :math:`\\log|r|` and
    :math:`\\operatorname{artanh}\\zeta` with :math:`\\zeta = -\\operatorname{Re} r/|r|` (the pair
    may cross into the right half-plane, which the stability goals then judge). Poles at the
    origin (integral action) are fixed: they carry no parameter, so tuning keeps them there.
    """

    gain_sign: float
    zero_signs: tuple[float, ...]    # per real zero: sign; complex pairs are marked with 0
    pole_signs: tuple[float, ...]
    integrators: int = 0             # poles fixed at the origin (integral action), no parameter

    @staticmethod
    def _split(roots: np.ndarray) -> tuple[list[float], list[complex]]:
        real, pairs = [], []
        for r in roots:
            if abs(r.imag) <= 1e-9 * max(1.0, abs(r)):
                real.append(float(r.real))
            elif r.imag > 0:
                pairs.append(complex(r))
        return real, pairs

    @classmethod
    def from_tf(cls, tf: control.TransferFunction) -> tuple[RootForm, np.ndarray]:
        """The form of ``tf`` and its parameter vector."""
        num, den = np.real(tf.num[0][0]), np.real(tf.den[0][0])
        num = np.trim_zeros(num, 'f')
        g = float(num[0] / den[0])
        x = [math.log(abs(g))]
        signs = []
        integrators = len(den) - len(np.trim_zeros(den, 'b'))   # exact zeros at the end of den: s^n
        for roots in (np.roots(num), np.roots(den[:len(den) - integrators])):
            real, pairs = cls._split(roots)
            s = []
            for r in real:
                s.append(1.0 if r >= 0 else -1.0)
                x.append(math.log(max(abs(r), 1e-12)))
            for p in pairs:
                s.append(0.0)
                zeta = float(np.clip(-p.real / abs(p), -0.999999, 0.999999))
                x += [math.log(abs(p)), math.atanh(zeta)]
            signs.append(tuple(s))
        return cls(1.0 if g > 0 else -1.0, signs[0], signs[1], integrators), np.array(x)

    def _poly(self, signs: tuple[float, ...], x: np.ndarray, k: int) -> tuple[np.ndarray, int]:
        p = np.array([1.0])
        for s in signs:
            if s != 0.0:
                p = np.convolve(p, [1.0, -s * math.exp(x[k])])   # monic: np.polymul to the bit
                k += 1
            else:
                w, z = math.exp(x[k]), math.tanh(x[k + 1])
                p = np.convolve(p, [1.0, 2.0 * z * w, w * w])
                k += 2
        return p, k

    def tf(self, x: np.ndarray) -> control.TransferFunction:
        """The transfer function of parameter vector ``x``."""
        num, k = self._poly(self.zero_signs, x, 1)
        den, _ = self._poly(self.pole_signs, x, k)
        if self.integrators:
            den = np.concatenate([den, np.zeros(self.integrators)])
        return control.tf(self.gain_sign * math.exp(x[0]) * num, den)


@dataclass(frozen=True)
class Goals:
    """Targets of the refinement (the case's ``constraints``) and which goals are hard.

    ``hard`` names violation keys of :class:`GoalEvaluator` (``robust`` is always hard); the others
    are soft. :meth:`keep_met` makes every goal a start point already meets hard: losing one then
    costs 100x its violation (a penalty, not a barrier; callers that must not lose any check the
    result, as :func:`pneuservo_design.hinf.pipeline.keeps_everything` does).
    """

    targets: Mapping[str, float]
    hard: frozenset[str] = frozenset({'robust', 'freq_bounds', 'time_bounds'})
    wm_margin: float = 0.02          # robust stability asks ||W_m T_0|| <= 1 - wm_margin
    ignore: frozenset[str] = frozenset()   # goals left out of the objective (e.g. the bounds)
    # 'weight': robust stability judged with the case's W_m; 'envelope': with ENVELOPE_SLACK x the
    # set's envelope itself (the least any W_m can be), to be certified afterwards by a W_m fitted
    # to the result (pneuservo_design.uncertainty_weight.weight_for_controller)
    certify: str = 'weight'

    def keep_met(self, violations: Mapping[str, float]) -> Goals:
        met = {k for k, v in violations.items() if k != 'unstable' and v <= 0 and k not in self.ignore}
        return Goals(self.targets, frozenset(self.hard | met | {'robust'}), self.wm_margin, self.ignore, self.certify)


class GoalEvaluator:
    """Violations of every goal for many (K, F) on one case; caches what does not depend on them."""

    def __init__(self, ctx: DesignCase, goals: Goals, dt: float | None = None) -> None:
        self.ctx, self.goals = ctx, goals
        self.dt = dt or ctx.design.pso_dt
        if goals.certify == 'envelope':
            self.wm = ENVELOPE_SLACK * ctx.wm.envelope
        elif goals.certify == 'weight':
            self.wm = np.abs(tf_response(ctx.wm.tf, ctx.omega))
        else:
            raise ValueError(f'Goals.certify = {goals.certify!r}: expected "weight" or "envelope"')
        n = int(round(ctx.case.horizon / self.dt))
        self.yl, self.yu = ctx.case.bounds.steps(np.arange(n + 1) * self.dt)

    def __call__(self, k: control.TransferFunction, f: control.TransferFunction
                 ) -> tuple[dict[str, float], dict[str, float]]:
        """Normalised violations (<= 0: met), worst case over the grid, and the raw figures.

        As in :func:`pneuservo_design.verify.linear.verify`: the bounds are checked on every plant
        including the nominal, the Table 3 figures are the worst over the grid (rows 1..).

        Violations: ``unstable`` (plants with a closed-loop pole at or right of the axis, plus K's
        own right-half-plane poles), ``robust`` (:math:`\\|W_m T_0\\|_\\infty - (1 - m)`),
        ``freq_bounds`` (dB outside / 20), ``time_bounds`` (fraction of the step outside beyond the
        design's tolerance, x 10), ``rise_time_s``/``settling_time_s`` (relative excess over the
        target), ``overshoot_pct`` (excess in units of 10 % of the step), ``gm_db``/``pm_deg``
        (relative shortfall), ``load_recovery_s`` (relative excess of the worst time back inside
        the load band after the case's load step, :func:`load_recovery`; only when the targets
        name it). Steps are exact samples every ``dt``.
        """
        ctx = self.ctx
        fc = frequency_checks(ctx, k)
        kp = control.poles(k)
        unstable = float(np.sum(~fc.stable) + np.sum((np.real(kp) >= 0) & (np.abs(kp) > 1e-9)))
        raw: dict[str, float] = {'unstable': unstable}
        v: dict[str, float] = {'unstable': unstable if unstable else -1.0}
        if unstable:
            return v, raw
        raw['wm_t_inf'] = float(np.max(self.wm * fc.t_mag[0]))
        v['robust'] = raw['wm_t_inf'] - (1.0 - self.goals.wm_margin)
        vf = check_frequency_bounds(ctx.omega, fc.t_resp * tf_response(f, ctx.omega)[None, :], ctx.case.bounds).worst
        t, y = step_family(ctx.plants, control.ss(k), control.ss(f), ctx.case.horizon, self.dt)
        vt = check_time_bounds(t, y, self.yl, self.yu, ctx.design.time_tolerance).worst
        tr, ts, os_ = family_speed(t, y[1:])
        raw.update({'freq_violation_db': vf, 'time_violation': vt, 'rise_time_s': tr, 'settling_time_s': ts,
                    'overshoot_pct': os_, 'gm_db': float(fc.gm_db[1:].min()), 'pm_deg': float(fc.pm_deg[1:].min())})
        v['freq_bounds'] = vf / 20.0
        v['time_bounds'] = 10.0 * vt
        tg = self.goals.targets
        for key in ('rise_time_s', 'settling_time_s'):
            if key in tg:
                v[key] = min(raw[key], 100.0) / tg[key] - 1.0
        if 'overshoot_pct' in tg:
            v['overshoot_pct'] = (os_ - tg['overshoot_pct']) / 10.0
        for key in ('gm_db', 'pm_deg'):
            if key in tg:
                v[key] = (tg[key] - min(raw[key], 1e3)) / tg[key]
        if 'load_recovery_s' in tg:
            load = ctx.case.load
            rec, peak = load_recovery(ctx, k, load.force_n, load.band_m, self.dt)
            raw['load_recovery_s'], raw['load_peak_m'] = float(rec.max()), float(peak.max())
            v['load_recovery_s'] = min(raw['load_recovery_s'], 100.0) / tg['load_recovery_s'] - 1.0
        return v, raw


def load_recovery(ctx: DesignCase, k: control.TransferFunction, force: float, band: float, dt: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Per plant (nominal first): time after a load step of ``force`` N until the position stays
    within ``band`` m of the setpoint, and the peak deviation (m). Linear loops, exact samples over
    the case's horizon; a loop still outside at the horizon, or with a non-zero final value,
    gets ``inf``."""
    t, y, final = load_step_family(ctx.plants, control.ss(k), force, ctx.case.horizon, dt)
    return recovery_times(t, y, final, band), np.abs(y).max(axis=1)


def objective(v: Mapping[str, float], hard: frozenset[str], ignore: frozenset[str] = frozenset()) -> float:
    """:math:`J` of the module docstring from :meth:`GoalEvaluator.__call__`'s violations; goals
    in ``ignore`` do not count."""
    if v['unstable'] > 0:
        return 1e3 + 100.0 * v['unstable']
    hard = (hard | {'robust'}) - ignore
    soft = [val for key, val in v.items() if key not in hard and key not in ignore and key != 'unstable']
    return (max(soft, default=0.0) + HARD_WEIGHT * sum(max(v[k], 0.0) for k in hard if k in v)
            + 1e-2 * sum(max(val, 0.0) for val in soft))


@dataclass(frozen=True)
class RefineResult:
    """Refined K and F, their violations and raw figures (at the refinement's ``dt``), the costs."""

    k: control.TransferFunction
    f: control.TransferFunction
    taus: tuple[float, ...]
    violations: dict[str, float]
    raw: dict[str, float]
    cost: float
    start_cost: float
    evaluations: int


class _Problem:
    """Parameter vector <-> (K, F) around a start, and its cost; picklable for PSO workers."""

    def __init__(self, ctx: DesignCase, k: control.TransferFunction, taus: np.ndarray, goals: Goals,
                 dt: float | None) -> None:
        self.nz = ctx.case.prefilter_zeros
        self.form, xk = RootForm.from_tf(k)
        self.nk = xk.size
        self.x0 = np.concatenate([xk, np.log(taus)])
        self.lo_t, self.hi_t = (math.log(v) for v in ctx.case.tau_range)
        self.evaluator = GoalEvaluator(ctx, goals, dt)

    def unpack(self, x: np.ndarray) -> tuple[control.TransferFunction, control.TransferFunction, np.ndarray]:
        tt = np.exp(np.clip(x[self.nk:], self.lo_t, self.hi_t))
        return self.form.tf(x[:self.nk]), prefilter_tf(tt[:self.nz], tt[self.nz:]), tt

    def cost(self, x: np.ndarray) -> float:
        try:
            k, f, _ = self.unpack(x)
            goals = self.evaluator.goals
            c = objective(self.evaluator(k, f)[0], goals.hard, goals.ignore)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return 1e6
        return c if math.isfinite(c) else 1e6

    def swarm_cost(self, r: np.ndarray) -> float:
        """PSO objective: ``r`` is exp(offset from the start) per parameter (the PSO searches in log)."""
        return self.cost(self.x0 + np.log(r))


def refine(ctx: DesignCase, k: control.TransferFunction, taus: Sequence[float] | np.ndarray, goals: Goals, *,
           swarm: int = 12, iterations: int = 20, window: float = 0.7, polish: int = 400, seed: int = 0,
           workers: int = 1, dt: float | None = None, progress: bool = False) -> RefineResult:
    """Minimise :math:`J` (module docstring) over K's roots and gain and F's time constants.

    ``taus`` are the prefilter's time constants (zeros first). A seeded PSO
    (:func:`pneuservo_design.pso.pso_minimize`, ``swarm`` x ``iterations``) searches a box of
    +/- ``window`` around the start in the parameters of :class:`RootForm` (log-magnitudes,
    artanh of dampings, log time constants), the start itself one of its particles; Nelder-Mead
    (``polish`` iterations) then polishes the best point. The result is never worse than the start.

    Raises
    ------
    FitError
        If ``taus`` has the wrong length or sign, or the start gives no finite cost.
    """
    nz = ctx.case.prefilter_zeros
    taus = np.asarray(taus, float)
    if taus.size != nz + ctx.case.prefilter_poles or not np.all(taus > 0):
        raise FitError(f'prefilter time constants {taus.tolist()}: expected {nz + ctx.case.prefilter_poles} '
                       'positive values (zeros first)')
    prob = _Problem(ctx, k, taus, goals, dt)
    start = prob.cost(prob.x0)
    if start >= 1e6:
        raise FitError('refinement: the starting controller and prefilter give no finite cost')
    best_x, best, evals = prob.x0, start, 1
    if swarm and iterations:
        dim = prob.x0.size
        res = pso_minimize(prob.swarm_cost, [(math.exp(-window), math.exp(window))] * dim, seed=seed, swarm=swarm,
                           iterations=iterations, workers=workers, progress=progress, x0=[np.ones(dim)])
        evals += res.evaluations
        if res.cost < best:
            best_x, best = prob.x0 + np.log(res.x), res.cost
    if polish:
        step = 0.05
        simplex = np.vstack([best_x] + [best_x + step * np.eye(best_x.size)[i] for i in range(best_x.size)])
        r = scipy.optimize.minimize(prob.cost, best_x, method='Nelder-Mead',
                                    options={'initial_simplex': simplex, 'maxiter': polish,
                                             'xatol': 1e-4, 'fatol': 1e-6})
        evals += int(r.nfev)
        if r.fun < best:
            best_x, best = r.x, float(r.fun)
    kk, ff, tt = prob.unpack(best_x)
    v, raw = prob.evaluator(kk, ff)
    return RefineResult(kk, ff, tuple(float(t) for t in tt), v, raw, best, start, evals)
