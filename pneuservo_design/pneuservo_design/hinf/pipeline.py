"""The whole design of one case: PSO over the weights -> H-infinity K -> reduction -> prefilter -> verification."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypedDict

import control
import numpy as np

from ..controller_doc import tf_coeffs
from ..design_config import DesignCase, DesignConfig
from ..errors import SynthesisError
from ..freq import tf_response
from ..pso import PsoResult, default_workers, pso_minimize
from ..specs.rows import PAPER_CASES
from ..specs.rows import beats_rows as beats_table3
from ..specs.weights import WEIGHT_NAMES, WeightParams
from ..timeresp import step_family
from ..tracking.prefilter import Prefilter, TrackingProblem, fit_prefilter, tracking_penalty
from ..verify.linear import BoundsSummary, frequency_checks, verify
from .synthesis import reduce_controller, synthesize

__all__ = ['TradeoffRow', 'Candidate', 'evaluate_weights', 'candidate_cost', 'DesignResult', 'design_case', 'finish_candidate',
           'tradeoff', 'beats_table3']

PENALTY = 1e3


@dataclass(frozen=True)
class Candidate:
    """One weight vector turned into a controller, with the quantities the PSO cost uses."""

    weights: WeightParams
    gamma: float
    k_full: control.StateSpace
    k: control.TransferFunction
    stable: bool
    max_pole_real: float
    qft_worst: float
    gm_db: float
    pm_deg: float
    wm_t_inf: float
    cost: float
    taus: tuple[float, ...] = ()
    tracking: tuple[float, ...] = ()


def _tf(k: control.StateSpace) -> control.TransferFunction:
    t = control.ss2tf(k)
    return control.tf(np.real(t.num[0][0]), np.real(t.den[0][0]))


def evaluate_weights(case: DesignCase, weights: WeightParams, taus: np.ndarray | None = None) -> Candidate:
    r"""Synthesise, reduce to the case's controller order, and score ``weights`` (and a prefilter).

    Cost (eq 25 subject to eq 31): :math:`\gamma` plus penalties :math:`10^3` for any unstable
    plant of the grid, :math:`100\,\max(0, \text{QFT violation in dB})`,
    :math:`100\,\max(0, \|W_m T_0\|_\infty - 1)` (robust stability) and, for the case's
    ``constraints``, :math:`10\,\max(0, GM^* - \min GM)` + :math:`\max(0, PM^* - \min PM)`.
    With prefilter time constants ``taus`` (zeros first), the tracking penalty of
    :func:`pneuservo_design.tracking.prefilter.tracking_penalty` (bounds in both domains, rise/settling/overshoot
    targets) on step responses sampled every ``pso_dt`` is added too.

    Raises
    ------
    SynthesisError
        From :func:`pneuservo_design.hinf.synthesis.synthesize`.
    """
    syn = synthesize(case.plants.tf(0), weights, case.wm.tf, case.design.epsilon, case.design.shift)
    k = _tf(reduce_controller(syn.K, case.case.controller_order))
    fc = frequency_checks(case, k)
    wm = np.abs(tf_response(case.wm.tf, case.omega))
    wm_t = float(np.max(wm * fc.t_mag[0]))
    stable = bool(fc.stable.all())
    gm, pm = float(np.min(fc.gm_db)), float(np.min(fc.pm_deg))
    pen = 0.0
    if not stable:
        pen += PENALTY + 100.0 * float(np.sum(~fc.stable))
    pen += 100.0 * max(0.0, fc.qft_worst) + 100.0 * max(0.0, wm_t - 1.0)
    cons = case.case.constraints
    if 'gm_db' in cons:
        pen += 10.0 * max(0.0, cons['gm_db'] - gm)
    if 'pm_deg' in cons:
        pen += max(0.0, cons['pm_deg'] - pm)
    score: tuple[float, ...] = ()
    if taus is not None and stable:
        nz = case.case.prefilter_zeros
        dt = case.design.pso_dt
        t, y = step_family(case.plants, control.ss(k), None, case.case.horizon, dt)
        problem = TrackingProblem(case.omega, fc.t_resp, t, y, case.case.bounds, case.design.time_tolerance)
        score = problem.score(taus[:nz], taus[nz:])
        pen += tracking_penalty(score, cons)
    return Candidate(weights, syn.gamma, syn.K, k, stable, float(fc.max_pole_real.max()), fc.qft_worst, gm, pm,
                     wm_t, syn.gamma + pen, tuple(float(v) for v in (taus if taus is not None else ())), score)


class WeightSearch:
    """The PSO objective of :func:`design_case`: the case is built where it is first evaluated (in
    each pool worker, from the design and the case name, which are all that is pickled)."""

    def __init__(self, design: DesignConfig, case: str, inner_pressure_gain: float = 0.0) -> None:
        self.design, self.case, self.inner_pressure_gain = design, case, inner_pressure_gain
        self._ctx: DesignCase | None = None

    def __getstate__(self) -> dict[str, Any]:
        return {'design': self.design, 'case': self.case, 'inner_pressure_gain': self.inner_pressure_gain,
                '_ctx': None}

    def __call__(self, x: np.ndarray) -> tuple[float, dict[str, float] | None]:
        if self._ctx is None:
            self._ctx = DesignCase(self.design, self.design.case(self.case),
                                   inner_pressure_gain=self.inner_pressure_gain)
        return candidate_cost(self._ctx, x)


def candidate_cost(ctx: DesignCase, x: np.ndarray) -> tuple[float, dict[str, float] | None]:
    """PSO objective: cost of ``x`` = the seven weights (order of :data:`WEIGHT_NAMES`) followed by
    the prefilter time constants, and the worst-case rows it reached (for trade-offs)."""
    try:
        c = evaluate_weights(ctx, WeightParams.from_vector(x[:7]), x[7:])
    except (SynthesisError, np.linalg.LinAlgError, ValueError, ArithmeticError):
        return 1e6, None
    info = {'gamma': c.gamma, 'gm_db': c.gm_db, 'pm_deg': c.pm_deg, 'stable': c.stable, 'qft_worst': c.qft_worst,
            'wm_t_inf': c.wm_t_inf}
    if c.tracking:
        info.update(dict(zip(('freq_violation_db', 'time_violation', 'rise_time_s', 'settling_time_s',
                              'overshoot_pct'), c.tracking)))
    return c.cost, info


@dataclass(frozen=True)
class DesignResult:
    """Outcome of :func:`design_case`."""

    case: str
    candidate: Candidate
    prefilter: Prefilter
    verification: dict[str, Any]
    pso: PsoResult
    seed: int
    method: str
    swarm: int = 0
    iterations: int = 0
    inner_pressure_gain: float = 0.0     # V/Pa: the static pressure feedback the plants were seen through


def design_case(design: DesignConfig, case: str, *, seed: int | None = None, swarm: int | None = None,
                iterations: int | None = None, method: str | None = None, workers: int | None = None,
                progress: bool = False, inner_pressure_gain: float = 0.0) -> DesignResult:
    """Run the whole pipeline for ``case``; PSO settings default to design.yaml's ``pso`` block.
    With ``inner_pressure_gain`` g > 0 the law is designed on the plants seen through the static
    pressure feedback g (:meth:`pneuservo_design.freq.PlantSet.with_pressure_feedback`): the outer
    loop of a cascade (:mod:`pneuservo_design.pressure.cascade`), not a law for the bare plant."""
    pso = design.pso
    method = method or pso.get('method', 'constricted')
    settings = dict(pso.get(method) or {})
    seed = int(pso.get('seed', 0) if seed is None else seed)
    if method == 'paper':
        swarm = swarm or int(settings.get('swarm', 10))
        iterations = iterations or int(settings.get('iterations', 100))
    swarm = swarm or int(pso['swarm'])
    iterations = iterations or int(pso['iterations'])
    workers = default_workers() if workers is None else workers
    ctx = DesignCase(design, design.case(case), inner_pressure_gain=inner_pressure_gain)
    nf = ctx.case.prefilter_zeros + ctx.case.prefilter_poles
    box = [ctx.case.search[k] for k in WEIGHT_NAMES] + [ctx.case.tau_range] * nf
    starts = [np.concatenate([w.vector(), np.geomspace(0.02, 0.1, nf)]) for w in (ctx.case.table2, *ctx.case.starts)]
    res = pso_minimize(WeightSearch(design, case, inner_pressure_gain), box, seed=seed, swarm=swarm, iterations=iterations,
                       method=method, settings=settings, workers=workers, progress=progress, x0=starts)
    cand, pf, ver = finish_candidate(ctx, res.x)
    return DesignResult(case, cand, pf, ver, res, seed, method, swarm, iterations, inner_pressure_gain)


def finish_candidate(ctx: DesignCase, x: np.ndarray, dt: float | None = None
                     ) -> tuple[Candidate, Prefilter, dict[str, Any]]:
    """Weights + prefilter start ``x`` -> controller, fitted prefilter (on steps sampled every ``dt``,
    default the design's ``dt``) and the exact verification."""
    cand = evaluate_weights(ctx, WeightParams.from_vector(x[:7]), x[7:])
    t, y_t = step_family(ctx.plants, control.ss(cand.k), None, ctx.case.horizon, dt or ctx.design.dt)
    fc = frequency_checks(ctx, cand.k)
    problem = TrackingProblem(ctx.omega, fc.t_resp, t, y_t, ctx.case.bounds, ctx.design.time_tolerance)
    pf = fit_prefilter(problem, ctx.case.bounds, ctx.case.prefilter_zeros, ctx.case.prefilter_poles,
                       ctx.case.tau_range, targets=ctx.case.constraints, start=x[7:])
    return cand, pf, verify(ctx, cand.k, pf.tf, cand.weights)


class TradeoffRow(TypedDict):
    """One candidate of :func:`tradeoff`: its label, worst case, Table 3 row marks, bound checks,
    weights and the continuous ``K`` and ``F`` (``{'num': [...], 'den': [...]}``)."""

    label: str
    worst: dict[str, float]
    beats: dict[str, bool]
    bounds: BoundsSummary
    weights: dict[str, float]
    K: dict[str, list[float]]
    F: dict[str, list[float]]


def tradeoff(design: DesignConfig, case: str, result: DesignResult, limit: int = 3) -> list[TradeoffRow]:
    """Candidate designs that trade Table 3's rows against each other, each verified exactly.

    From the PSO archive: the chosen design (least cost), the fastest (least worst rise time), the
    most robust (largest worst GM) and the one closest to the tracking bounds, plus, for the
    paper's cases, the paper's controller for reference. ``limit`` caps the extra candidates.
    """
    ctx = DesignCase(design, design.case(case))
    table3 = dict(ctx.case.table3)
    rows = [('chosen (least cost)', result.pso.x, result.verification, result.candidate, result.prefilter)]
    ok = [(x, info) for x, _, info in result.pso.archive if info and info.get('stable') and 'rise_time_s' in info]
    picks = []
    if ok:
        picks.append(('fastest (least worst rise time)', min(ok, key=lambda e: e[1]['rise_time_s'])[0]))
        picks.append(('most robust (largest worst GM)', max(ok, key=lambda e: e[1]['gm_db'])[0]))
        picks.append(('closest to the bounds', min(ok, key=lambda e: max(e[1]['freq_violation_db'] / 20, 0)
                                                     + max(e[1]['time_violation'], 0))[0]))
    seen = [tuple(np.round(np.log(result.pso.x), 6))]
    for label, x in picks[:limit]:
        key = tuple(np.round(np.log(x), 6))
        if key in seen:
            continue
        seen.append(key)
        try:
            cand, pf, ver = finish_candidate(ctx, x, design.pso_dt)
        except (SynthesisError, ArithmeticError, ValueError):
            continue
        rows.append((label, x, ver, cand, pf))
    out = [{'label': label, 'worst': ver['worst'], 'beats': beats_table3(table3, ver['worst']), 'bounds': ver['bounds'],
            'weights': cand.weights.as_dict(), 'K': tf_coeffs(cand.k), 'F': tf_coeffs(pf.tf)}
           for label, x, ver, cand, pf in rows]
    if case not in PAPER_CASES:          # a project's cylinder: the paper's controller is not of its set
        return out
    from pneuservo_sim.loop.controller_file import load_controller
    spec = load_controller(f'paper_{case}')
    pv = verify(ctx, control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den))
    out.append({'label': 'paper (eqs 36-39)', 'worst': pv['worst'], 'beats': beats_table3(table3, pv['worst']),
                'bounds': pv['bounds'], 'weights': ctx.case.table2.as_dict(),
                'K': {'num': list(spec.K.num), 'den': list(spec.K.den)},
                'F': {'num': list(spec.F.num), 'den': list(spec.F.den)}})
    return out


