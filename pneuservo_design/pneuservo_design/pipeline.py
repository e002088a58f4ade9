"""The whole design of one case: PSO over the weights -> H-infinity K -> reduction -> prefilter -> verification."""
from __future__ import annotations

import dataclasses
import datetime
import math
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping, Sequence

import control
import numpy as np
import yaml
from pneuservo_sim.loop.controller_file import ControllerSpec
from pneuservo_sim.loop.errors import ControllerConfigError

from .design_config import DesignCase, DesignConfig
from .errors import DesignConfigError, SynthesisError
from .freq import tf_response
from .pso import PsoResult, default_workers, pso_minimize
from .qft import Prefilter, TrackingProblem, fit_prefilter, tracking_penalty
from .qualify import beats_rows as beats_table3
from .refine import GoalEvaluator, Goals, RefineResult, refine
from .synthesis import reduce_controller, synthesize
from .timeresp import step_family
from .uncertainty_weight import weight_for_controller
from .verify import frequency_checks, verify
from .weights import WEIGHT_NAMES, WeightParams

__all__ = ['Candidate', 'evaluate_weights', 'candidate_cost', 'DesignResult', 'design_case', 'finish_candidate',
           'tradeoff', 'refined_candidates', 'refine_settings', 'REFINE_DEFAULTS', 'beats_table3',
           'design_score', 'refine_targets', 'refine_controller_file',
           'controller_document', 'write_controller']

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
    :func:`pneuservo_design.qft.tracking_penalty` (bounds in both domains, rise/settling/overshoot
    targets) on step responses sampled every ``pso_dt`` is added too.

    Raises
    ------
    SynthesisError
        From :func:`pneuservo_design.synthesis.synthesize`.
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


_CTX: dict[str, DesignCase] = {}


def _init_worker(design: DesignConfig, case: str) -> None:
    ctx = DesignCase(design, design.case(case))
    ctx.wm, ctx.plant_response          # noqa: B018 - build the cached parts once per worker
    _CTX['case'] = ctx


def candidate_cost(x: np.ndarray) -> tuple[float, dict[str, float] | None]:
    """PSO objective in a worker: cost of ``x`` = the seven weights (order of :data:`WEIGHT_NAMES`)
    followed by the prefilter time constants, and the worst-case rows it reached (for trade-offs)."""
    try:
        c = evaluate_weights(_CTX['case'], WeightParams.from_vector(x[:7]), x[7:])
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


def design_case(design: DesignConfig, case: str, *, seed: int | None = None, swarm: int | None = None,
                iterations: int | None = None, method: str | None = None, workers: int | None = None,
                progress: bool = False) -> DesignResult:
    """Run the whole pipeline for ``case``; PSO settings default to design.yaml's ``pso`` block."""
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
    ctx = DesignCase(design, design.case(case))
    nf = ctx.case.prefilter_zeros + ctx.case.prefilter_poles
    box = [ctx.case.search[k] for k in WEIGHT_NAMES] + [ctx.case.tau_range] * nf
    x0 = np.concatenate([ctx.case.table2.vector(), np.geomspace(0.02, 0.1, nf)])
    res = pso_minimize(candidate_cost, box, seed=seed, swarm=swarm, iterations=iterations, method=method,
                       settings=settings, workers=workers, initializer=_init_worker, initargs=(design, case),
                       progress=progress, x0=[x0])
    cand, pf, ver = finish_candidate(ctx, res.x)
    return DesignResult(case, cand, pf, ver, res, seed, method, swarm, iterations)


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


def tradeoff(design: DesignConfig, case: str, result: DesignResult, limit: int = 3) -> list[dict[str, Any]]:
    """Candidate designs that trade Table 3's rows against each other, each verified exactly.

    From the PSO archive: the chosen design (least cost), the fastest (least worst rise time), the
    most robust (largest worst GM) and the one closest to the tracking bounds, plus the paper's
    controller for reference. ``limit`` caps the extra candidates.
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
            'weights': cand.weights.as_dict(), 'K': _coeffs(cand.k), 'F': _coeffs(pf.tf)}
           for label, x, ver, cand, pf in rows]
    from pneuservo_sim.loop.controller_file import load_controller
    spec = load_controller(f'paper_{case}')
    pv = verify(ctx, control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den))
    out.append({'label': 'paper (eqs 36-39)', 'worst': pv['worst'], 'beats': beats_table3(table3, pv['worst']),
                'bounds': pv['bounds'], 'weights': ctx.case.table2.as_dict(),
                'K': {'num': list(spec.K.num), 'den': list(spec.K.den)},
                'F': {'num': list(spec.F.num), 'den': list(spec.F.den)}})
    return out


REFINE_DEFAULTS = {'swarm': 12, 'iterations': 20, 'window': 0.7, 'polish': 300}


def refine_settings(pso: Mapping[str, Any]) -> dict[str, float]:
    """design.yaml's ``pso.refine`` over :data:`REFINE_DEFAULTS`, validated.

    Raises
    ------
    DesignConfigError
        An unknown key, or a value that is not a number >= 0 (``window`` > 0).
    """
    given = pso.get('refine') or {}
    if not isinstance(given, Mapping):
        raise DesignConfigError(f'pso.refine = {given!r}: expected a mapping of {sorted(REFINE_DEFAULTS)}')
    cfg = {**REFINE_DEFAULTS, **given}
    for key, val in cfg.items():
        bad = (key not in REFINE_DEFAULTS or isinstance(val, bool) or not isinstance(val, (int, float))
               or not math.isfinite(val) or val < 0 or (key == 'window' and val <= 0))
        if bad:
            raise DesignConfigError(f'pso.refine.{key} = {val!r}: expected one of {sorted(REFINE_DEFAULTS)} '
                                    'with a finite value >= 0 (window > 0)')
    return cfg


def _refine_row(ctx: DesignCase, label: str, goals: Goals, k: control.TransferFunction, taus: Sequence[float],
                cfg: Mapping[str, float], seed: int, weights: WeightParams, workers: int, progress: bool
                ) -> tuple[dict[str, Any], RefineResult, DesignCase]:
    """One refinement, verified exactly. Goals judged on the envelope (``certify='envelope'``) are
    certified with the W_m fitted to the refined K; the case used for that is returned as well."""
    r = refine(ctx, k, taus, goals, swarm=int(cfg['swarm']), iterations=int(cfg['iterations']),
               window=float(cfg['window']), polish=int(cfg['polish']), seed=seed, workers=workers, progress=progress)
    if goals.certify == 'envelope':
        ctx = ctx.with_weight(weight_for_controller(ctx.omega, ctx.wm.envelope, frequency_checks(ctx, r.k).t_mag[0],
                                                    ctx.design.certificate_order))
    ver = verify(ctx, r.k, r.f, weights)
    return {'label': label, 'worst': ver['worst'], 'beats': beats_table3(dict(ctx.case.table3), ver['worst']),
            'bounds': ver['bounds'], 'weights': weights.as_dict(), 'K': _coeffs(r.k), 'F': _coeffs(r.f),
            'hard_goals': sorted(goals.hard - goals.ignore), 'ignored_goals': sorted(goals.ignore),
            'robust_stability': ver['robust_stability'], 'evaluations': r.evaluations,
            'verification': ver}, r, ctx


BOUND_GOALS = frozenset({'freq_bounds', 'time_bounds'})
LOAD_GOALS = frozenset({'load_recovery_s'})


LOAD_MARGIN = 0.95


def refine_targets(ctx: DesignCase) -> dict[str, float]:
    """The refinement's targets: the case's ``constraints`` (Table 3 with a margin) and the load
    step's recovery time x :data:`LOAD_MARGIN` (the refinement samples every ``pso_dt``; measured
    every ``dt`` an oscillating recovery can end up to a few % later)."""
    return {'load_recovery_s': LOAD_MARGIN * ctx.case.load.recovery_s, **ctx.case.constraints}


def refined_candidates(design: DesignConfig, case: str, result: DesignResult, *, workers: int | None = None,
                       progress: bool = False) -> list[dict[str, Any]]:
    """Three or four fixed-order refinements (:func:`pneuservo_design.refine.refine`) of the chosen design.

    * ``refined: keep what is met``: every goal the chosen design meets (robust stability, bounds,
      Table 3 rows and the load step, at the case's targets :func:`refine_targets`) is hard, the
      others are improved;
    * ``refined: Table 3 rows first``: only robust stability is hard; the rows are improved, the
      tracking bounds and the load step left out (where the load step is far from its goal its
      relative violation would otherwise set the pace);
    * ``refined: rows first, certified by a W_m fitted to K``: only when the previous one still
      misses a row. Robust stability needs *some* W_m that bounds the set with
      :math:`\\|W_m T_0\\|_\\infty < 1`, and the case's least-squares W_m ignores the loop. So the
      same goals again, from the previous result, with robust stability judged on the set's
      envelope itself (x :data:`pneuservo_design.refine.ENVELOPE_SLACK`), and then certified by the
      W_m of design.yaml's ``wm_certificate_order`` that fits this K best
      (:func:`pneuservo_design.uncertainty_weight.weight_for_controller`, like the D-scales of
      mu-synthesis); the row is verified, and the YAML written, with that W_m. The better-ranked of
      the two (:func:`design_score`) goes on;
    * ``refined: rows first, then the bounds and the load``: from the previous one, everything it meets is hard
      and the tracking bounds and the load step are improved.

    Settings: design.yaml's ``pso.refine`` (``swarm``, ``iterations``, ``window``, ``polish``),
    defaults :data:`REFINE_DEFAULTS`. Rows in the format of :func:`tradeoff`, verified exactly.
    """
    cfg = refine_settings(design.pso)
    ctx = DesignCase(design, design.case(case))
    pf = result.prefilter
    taus = (*pf.tau_zeros, *pf.tau_poles)
    w = default_workers() if workers is None else workers
    base = Goals(refine_targets(ctx))
    k0, f0 = result.candidate.k, pf.tf
    start_v, _ = GoalEvaluator(ctx, base)(k0, f0)
    args = (cfg, result.seed, result.candidate.weights, w, progress)
    keep, _, _ = _refine_row(ctx, 'refined: keep what is met', base.keep_met(start_v), k0, taus, *args)
    first_goals = Goals(base.targets, frozenset({'robust'}), ignore=BOUND_GOALS | LOAD_GOALS)
    first, r1, _ = _refine_row(ctx, 'refined: Table 3 rows first', first_goals, k0, taus, *args)
    rows = [keep, first]
    cw = ctx
    if not all(first['beats'].values()):
        again, r2, cw2 = _refine_row(ctx, 'refined: rows first, certified by a W_m fitted to K',
                                     dataclasses.replace(first_goals, certify='envelope'), r1.k, r1.taus, cfg,
                                     result.seed + 1, *args[2:])
        rows.append(again)
        if design_score(again) > design_score(first):
            r1, cw = r2, cw2
    v1, _ = GoalEvaluator(cw, base)(r1.k, r1.f)
    then = Goals(base.targets, frozenset({'robust'})).keep_met(v1)     # what it meets hard, the rest soft
    last, _, _ = _refine_row(cw, 'refined: rows first, then the bounds and the load', then, r1.k, r1.taus, *args)
    return [*rows, last]


def refine_controller_file(design: DesignConfig, spec: ControllerSpec, doc: Mapping[str, Any], *, seed: int = 1,
                           workers: int | None = None, progress: bool = False
                           ) -> tuple[dict[str, Any], dict[str, Any], bool]:
    """Refine a controller file once more: the rows-first goals of :func:`refined_candidates`,
    robust stability judged on the envelope and certified by a W_m fitted to the result.

    ``spec`` is the loaded file (:class:`pneuservo_sim.loop.controller_file.ControllerSpec`), ``doc``
    its YAML content. Returns ``(new document, refined row, adopted)``: ``adopted`` when the
    refined design ranks above the file's (:func:`design_score`, both verified here); the new
    document is the old one with K, F, W_m, the verification and the source replaced and the row
    appended to the trade-off table (or unchanged when not adopted).

    Raises
    ------
    ControllerConfigError
        If F is not of the form prod(tau s + 1)/prod(tau s + 1) with design.yaml's numbers of real
        time constants.
    """
    from .qualify import controller_case
    from .report import report_weights
    ctx = controller_case(design, spec)
    k = control.tf(list(spec.K.num), list(spec.K.den))
    f = control.tf(list(spec.F.num), list(spec.F.den))
    roots = [np.roots(np.asarray(spec.F.num, float)), np.roots(np.asarray(spec.F.den, float))]
    if any(np.any(np.abs(r.imag) > 1e-9) or np.any(r.real >= 0) for r in roots) or \
            len(roots[0]) != ctx.case.prefilter_zeros or len(roots[1]) != ctx.case.prefilter_poles:
        raise ControllerConfigError(f'{spec.path}: F must have {ctx.case.prefilter_zeros} real zeros and '
                       f'{ctx.case.prefilter_poles} real poles in the left half-plane (design.yaml\'s prefilter), '
                       f'got zeros {roots[0].tolist()} and poles {roots[1].tolist()}')
    taus = [float(-1.0 / r.real) for r in roots[0]] + [float(-1.0 / r.real) for r in roots[1]]
    weights = report_weights(spec, ctx)
    base = Goals(refine_targets(ctx))
    goals = Goals(base.targets, frozenset({'robust'}), ignore=BOUND_GOALS | LOAD_GOALS, certify='envelope')
    cfg = refine_settings(design.pso)
    w = default_workers() if workers is None else workers
    row, _, _ = _refine_row(ctx, 'refined again: rows first, certified by a W_m fitted to K', goals, k, taus,
                            cfg, seed, weights, w, progress)
    ver = verify(ctx, k, f, weights)
    old = {'worst': ver['worst'], 'beats': beats_table3(dict(ctx.case.table3), ver['worst']), 'bounds': ver['bounds'],
           'robust_stability': ver['robust_stability'], 'verification': ver}
    adopted = design_score(row) > design_score(old)
    new = dict(doc)
    if adopted:
        v = row['verification']
        new['K'] = _monic(row['K'])
        new['F'] = dict(row['F'])
        src = dict(doc.get('source') or {})
        new['source'] = {key: f'{src.get(key, "?")}; then {row["label"]} (pneuservo-design refine, seed {seed})'
                         for key in ('K', 'F')}
        d = dict(doc.get('design') or {})
        d['wm'] = _certificate_doc(v)
        d['verification'] = _verification_doc(v)
        trade = [dict(t) for t in d.get('tradeoff') or []]
        for t in trade:
            t['label'] = str(t.get('label', '')).replace(' (chosen)', '')
        trade.append({'label': row['label'] + ' (chosen)', 'worst': row['worst'], 'beats': row['beats'],
                      'bounds': {'freq_ok': row['bounds']['freq_ok'], 'time_ok': row['bounds']['time_ok']},
                      'weights': row['weights'], 'K': row['K'], 'F': row['F'], 'hard_goals': row['hard_goals']})
        d['tradeoff'] = trade
        new['design'] = d
    return new, row, adopted


def design_score(row: Mapping[str, Any]) -> tuple[int, int, int, int, float]:
    """Rank of a trade-off row (higher is better): robust stability certified, then the number of
    Table 3 rows met or beaten, then the load step recovered in time, then the bounds met (0-2),
    then how far outside them it is (dB outside / 20 + 10 x fraction of the step outside)."""
    ver = row.get('verification') or {}
    worst = row['worst']
    goal = (ver.get('load_step') or {}).get('recovery_goal_s', math.inf)
    load_ok = int(worst.get('load_recovery_s', math.inf) <= goal and worst.get('load_steady_error_m', 1.0) <= 1e-9)
    b = row['bounds']
    outside = max(b.get('freq_worst_db', 0.0), 0.0) / 20.0 + 10.0 * max(b.get('time_worst', 0.0), 0.0)
    return (int(bool(row.get('robust_stability', {}).get('certified', False))), sum(bool(v) for v in row['beats'].values()),
            load_ok, int(b['freq_ok']) + int(b['time_ok']), -outside)


def _coeffs(tf: control.TransferFunction) -> dict[str, list[float]]:
    return {'num': [float(f'{c:.10g}') for c in np.real(tf.num[0][0])],
            'den': [float(f'{c:.10g}') for c in np.real(tf.den[0][0])]}


def controller_document(result: DesignResult, sensor_gain: float,
                        adopted: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The controller YAML content: ``case``, ``sensor_gain``, ``K``, ``F`` plus design provenance.

    ``adopted`` (a row of :func:`refined_candidates`) replaces K, F and the verification by the
    refined ones; weights, gamma and provenance stay those of the synthesis it started from.
    """
    c = result.candidate
    k = _monic(_coeffs(c.k) if adopted is None else adopted['K'])
    versions = {}
    for pkg in ('control', 'slycot', 'scipy', 'numpy'):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:   # pragma: no cover
            versions[pkg] = 'unknown'
    v = result.verification if adopted is None else adopted['verification']
    src_k = f'pneuservo-design synthesize (H-infinity, reduced from order {c.k_full.nstates})'
    src_f = 'pneuservo-design prefilter fit (QFT tracking bounds, both domains)'
    if adopted is not None:
        src_k += f', then {adopted["label"]} (refine.py)'
        src_f += f', then {adopted["label"]}'
    return {
        'case': result.case, 'sensor_gain': float(sensor_gain), 'K': k,
        'F': _coeffs(result.prefilter.tf) if adopted is None else dict(adopted['F']),
        'source': {'K': src_k, 'F': src_f},
        'design': {
            'weights': c.weights.as_dict(), 'gamma': c.gamma, 'cost': c.cost,
            'wm': _certificate_doc(v),
            'provenance': {'seed': result.seed, 'pso_method': result.method, 'swarm': result.swarm,
                           'iterations': result.iterations, 'evaluations': result.pso.evaluations,
                           'date': datetime.date.today().isoformat(), 'python': platform.python_version(),
                           'packages': versions},
            'verification': _verification_doc(v),
        },
    }


def _monic(k: Mapping[str, Sequence[float]]) -> dict[str, list[float]]:
    lead = k['den'][0]
    return {'num': [v / lead for v in k['num']], 'den': [v / lead for v in k['den']]}


def _certificate_doc(v: Mapping[str, Any]) -> dict[str, Any]:
    """The W_m a verification ``v`` certified with, as the controller file carries it."""
    wm = v['robust_stability']['wm']
    return {'num': wm['num'], 'den': wm['den'], 'certificate': wm['certificate']}


def _verification_doc(v: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a verification ``v`` the controller file records."""
    rs = v['robust_stability']
    return {'nominal': v['nominal'], 'worst': v['worst'], 'bounds': v['bounds'],
            'robust_stability': {'wm_t_inf': rs['wm_t_inf'], 'certified': rs['certified']}}


def write_controller(path: str | Path, doc: dict[str, Any]) -> Path:
    """Write a controller YAML atomically (temp file + rename: a failed write keeps the old file)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_suffix(p.suffix + '.tmp')
    header = ('# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:\n'
              '# L = K_P K G_p, y/r = F T. Re-run: make design (pneuservo-design synthesize --case ' + doc['case']
              + ' --refine ..., then pneuservo-design refine; the exact steps: source below)\n')
    tmp.write_text(header + yaml.safe_dump(_plain(doc), sort_keys=False, default_flow_style=None, width=110))
    tmp.replace(p)
    return p


def _plain(o: Any) -> Any:
    if isinstance(o, dict):
        return {str(k): _plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_plain(v) for v in o]
    if isinstance(o, (np.floating, float)):
        f = float(o)
        return f if math.isfinite(f) else str(f)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, np.bool_):
        return bool(o)
    return o
