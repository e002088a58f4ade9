"""The refinement passes of the design pipeline: after the PSO's synthesis, K and F are refined
towards the Table 3 rows (:mod:`pneuservo_design.hinf.refine`), rows first, then bounds, then the load step, and a
design is refined once more from its controller file (``pneuservo-design refine``)."""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import control
import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec
from pneuservo_sim.loop.errors import ControllerConfigError

from ..controller_doc import certificate_doc, design_score, monic, tf_coeffs, verification_doc
from ..design_config import DesignCase, DesignConfig
from ..errors import DesignConfigError
from ..pso import default_workers, side_by_side
from ..specs.rows import beats_rows as beats_table3
from ..specs.weights import WeightParams
from ..uncertainty_weight import weight_for_controller
from ..verify.linear import frequency_checks, verify
from .pipeline import DesignResult
from .refine import GoalEvaluator, Goals, RefineResult, refine

__all__ = ['REFINE_DEFAULTS', 'refine_settings', 'refine_targets', 'refined_candidates', 'adopted_refinement',
           'refine_controller_file',
           'BOUND_GOALS', 'LOAD_GOALS', 'LOAD_MARGIN']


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
            'bounds': ver['bounds'], 'weights': weights.as_dict(), 'K': tf_coeffs(r.k), 'F': tf_coeffs(r.f),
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
    """Three or four fixed-order refinements (:func:`pneuservo_design.hinf.refine.refine`) of the chosen design.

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
      envelope itself (x :data:`pneuservo_design.hinf.refine.ENVELOPE_SLACK`), and then certified by the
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
    seed, weights = result.seed, result.candidate.weights
    first_goals = Goals(base.targets, frozenset({'robust'}), ignore=BOUND_GOALS | LOAD_GOALS)
    (keep, _, _), (first, r1, _) = _refinements(
        [(ctx, 'refined: keep what is met', base.keep_met(start_v), k0, taus, seed),
         (ctx, 'refined: Table 3 rows first', first_goals, k0, taus, seed)], cfg, weights, w, progress)
    rows = [keep, first]

    def last_from(cw: DesignCase, r: RefineResult) -> tuple[Any, ...]:
        v, _ = GoalEvaluator(cw, base)(r.k, r.f)
        then = Goals(base.targets, frozenset({'robust'})).keep_met(v)     # what it meets hard, the rest soft
        return cw, 'refined: rows first, then the bounds and the load', then, r.k, r.taus, seed

    if all(first['beats'].values()):
        (last, _, _), = _refinements([last_from(ctx, r1)], cfg, weights, w, progress)
        return [*rows, last]
    # the last pass starts from the better of `first` and `again`: it is run from `first` beside
    # `again`, and again from `again` only where that one ranks higher
    (again, r2, cw2), (last, _, _) = _refinements(
        [(ctx, 'refined: rows first, certified by a W_m fitted to K', dataclasses.replace(first_goals, certify='envelope'),
          r1.k, r1.taus, seed + 1), last_from(ctx, r1)], cfg, weights, w, progress)
    if design_score(again) > design_score(first):
        (last, _, _), = _refinements([last_from(cw2, r2)], cfg, weights, w, progress)
    return [*rows, again, last]


def _refinements(calls: Sequence[tuple[Any, ...]], cfg: Mapping[str, float], weights: WeightParams, workers: int,
                 progress: bool) -> list[tuple[dict[str, Any], RefineResult, DesignCase]]:
    """:func:`_refine_row` of each of ``calls`` (``(ctx, label, goals, k, taus, seed)``), which do
    not depend on each other, side by side where there is a core for each
    (:func:`pneuservo_design.pso.side_by_side`): a refinement's Nelder-Mead polish is serial and
    takes most of its time. The same rows either way (the PSO's do not depend on its workers)."""
    return side_by_side(_refine_row, [(*c[:5], cfg, c[5], weights) for c in calls], workers, progress)


def adopted_refinement(table3: Mapping[str, float], result: DesignResult,
                       refined: Sequence[Mapping[str, Any]]) -> Mapping[str, Any] | None:
    """The best of the ``refined`` rows (:func:`refined_candidates`) if it ranks above the
    H-infinity design it started from (:func:`~pneuservo_design.controller_doc.design_score`), else None."""
    v = result.verification
    start = {'worst': v['worst'], 'beats': beats_table3(dict(table3), v['worst']), 'bounds': v['bounds'],
             'robust_stability': v['robust_stability'], 'verification': v}
    best = max(refined, key=design_score)
    return best if design_score(best) > design_score(start) else None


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
    from ..verify.case import controller_case, design_weights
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
    weights = design_weights(spec, ctx)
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
        new['K'] = monic(row['K'])
        new['F'] = dict(row['F'])
        src = dict(doc.get('source') or {})
        new['source'] = {key: f'{src.get(key, "?")}; then {row["label"]} (pneuservo-design refine, seed {seed})'
                         for key in ('K', 'F')}
        d = dict(doc.get('design') or {})
        d['wm'] = certificate_doc(v)
        d['verification'] = verification_doc(v)
        trade = [dict(t) for t in d.get('tradeoff') or []]
        for t in trade:
            t['label'] = str(t.get('label', '')).replace(' (chosen)', '')
        trade.append({'label': row['label'] + ' (chosen)', 'worst': row['worst'], 'beats': row['beats'],
                      'bounds': {'freq_ok': row['bounds']['freq_ok'], 'time_ok': row['bounds']['time_ok']},
                      'weights': row['weights'], 'K': row['K'], 'F': row['F'], 'hard_goals': row['hard_goals']})
        d['tradeoff'] = trade
        new['design'] = d
    return new, row, adopted
