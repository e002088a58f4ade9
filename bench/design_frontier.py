"""Which of the design goals (design.yaml constraints) can be met together? A global fixed-order search per goal set, one run.

The H-infinity pipeline only explores controllers that some weight choice produces. This bench
searches fixed-order controllers directly, by differential evolution (scipy, seeded) over a
generic structure of the case's order (a real zero/pole pair plus complex zero/pole pairs,
dampings free, so pairs may also be two real roots or right-half-plane zeros) and the prefilter
F = (t_z s + 1)/((t_1 s + 1)(t_2 s + 1)), with the goals of :mod:`pneuservo_design.hinf.refine`
(worst case over the grid; hard goals weigh 100x). Goal sets:

1. Table 3 rows (the case's ``constraints``: Table 3 plus small margins) only,
2. rows + robust stability ||W_m T_0|| <= 0.98 (hard),
3. rows + robust stability + tracking bounds in both domains (all hard).

It prints the best design found per set, verified exactly, and whether every row is beaten. A
set not met here is not proven infeasible, only not found by a search of this size.

Usage: ``./env.sh python bench/design_frontier.py [--case small|wide] [--iterations N] [--popsize N]``
"""
from __future__ import annotations

import math
import time

import control
import numpy as np
import scipy.optimize
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.hinf.pipeline import beats_table3
from pneuservo_design.hinf.refine import GoalEvaluator, Goals, objective
from pneuservo_design.pso import default_workers, process_pool
from pneuservo_design.tracking.prefilter import prefilter_tf
from pneuservo_design.verify.linear import verify

from pneuservo_sim import cli_support


def _build(x: np.ndarray, order: int) -> tuple[control.TransferFunction, control.TransferFunction]:
    """x = [log g, log z1, log p1, (log wz, zeta_z, log wp, zeta_p) per pair, log tz, log t1, log t2]."""
    num, den = np.array([math.exp(x[0])]), np.array([1.0])
    num = np.polymul(num, [1.0 / math.exp(x[1]), 1.0])
    den = np.polymul(den, [1.0 / math.exp(x[2]), 1.0])
    k = 3
    for _ in range((order - 1) // 2):
        wz, zz, wp, zp = math.exp(x[k]), x[k + 1], math.exp(x[k + 2]), x[k + 3]
        num = np.polymul(num, [1.0 / wz ** 2, 2.0 * zz / wz, 1.0])
        den = np.polymul(den, [1.0 / wp ** 2, 2.0 * zp / wp, 1.0])
        k += 4
    t = np.exp(x[k:k + 3])
    return control.tf(num, den), prefilter_tf(t[:1], t[1:])


def _box(order: int) -> list[tuple[float, float]]:
    box = [(math.log(1e-4), math.log(10.0)), (math.log(0.1), math.log(1e4)), (math.log(1.0), math.log(1e5))]
    for _ in range((order - 1) // 2):
        box += [(math.log(0.1), math.log(1e4)), (-0.9, 3.0), (math.log(1.0), math.log(1e5)), (0.05, 3.0)]
    return box + [(math.log(2e-3), math.log(2.0))] * 3


class _Cost:
    """The goal set's objective of a point (picklable: the evaluator is built where it is first called)."""

    def __init__(self, case: str, goals: Goals) -> None:
        self.case, self.goals = case, goals
        self._ev: GoalEvaluator | None = None

    def __getstate__(self) -> dict:
        return {'case': self.case, 'goals': self.goals, '_ev': None}

    def __call__(self, x: np.ndarray) -> float:
        if self._ev is None:
            design = load_design_config()
            ctx = DesignCase(design, design.case(self.case))
            self._ev, self.order = GoalEvaluator(ctx, self.goals), ctx.case.controller_order
        try:
            k, f = _build(x, self.order)
            c = objective(self._ev(k, f)[0], self.goals.hard)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return 1e6
        return c if math.isfinite(c) else 1e6


def main() -> None:
    ap = cli_support.parser('bench/design_frontier.py', __doc__)
    ap.add_argument('--case', choices=('small', 'wide'), default='small')
    ap.add_argument('--iterations', type=int, default=80)
    ap.add_argument('--popsize', type=int, default=15)
    ap.add_argument('--seed', type=int, default=1)
    args = ap.parse_args()
    design = load_design_config()
    ctx = DesignCase(design, design.case(args.case))
    targets, table3 = dict(ctx.case.constraints), dict(ctx.case.table3)
    sets = (('rows only', Goals(targets, frozenset(), wm_margin=-1e9)),
            ('rows + robust stability', Goals(targets, frozenset({'robust'}))),
            ('rows + robust stability + bounds', Goals(targets)))
    order = ctx.case.controller_order
    print(f'{args.case}: order {order}, Table 3 {table3}; targets {targets}; DE {args.iterations} generations x '
          f'{args.popsize * len(_box(order))} members')
    for label, goals in sets:
        t0 = time.perf_counter()
        cost = _Cost(args.case, goals)
        with process_pool(default_workers(), cost) as pool:
            # DE's `workers` maps its wrapper of `cost` over the population; the pool holds `cost` itself
            r = scipy.optimize.differential_evolution(cost, _box(order), seed=args.seed, maxiter=args.iterations,
                                                      popsize=args.popsize, polish=False, tol=1e-8,
                                                      updating='deferred', workers=lambda _, xs: list(pool.map(xs)))
        pr = scipy.optimize.minimize(cost, r.x, method='Nelder-Mead', options={'maxiter': 1500, 'xatol': 1e-5})
        x = pr.x if pr.fun < r.fun else r.x
        k, f = _build(x, order)
        v = verify(ctx, k, f)
        w, b = v['worst'], v['bounds']
        beats = beats_table3(table3, w)
        print(f'{label:34s} rise {w["rise_time_s"]:.3f} s, settling {w["settling_time_s"]:.3f} s, overshoot '
              f'{w["overshoot_pct"]:.3f} %, GM {w["gm_db"]:.2f} dB, PM {w["pm_deg"]:.1f} deg, '
              f'||W_m T0|| {v["robust_stability"]["wm_t_inf"]:.3f}, bounds f/t {b["freq_ok"]}/{b["time_ok"]} '
              f'({b["freq_worst_db"]:+.2f} dB, {100 * b["time_worst"]:+.2f} %); rows beaten '
              f'{sum(beats.values())}/{len(beats)}; {r.nfev + pr.nfev} evaluations, {time.perf_counter() - t0:.0f} s')


if __name__ == '__main__':
    main()
