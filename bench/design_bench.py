"""Design speed, measured in one run: one synthesis (Table 2 weights) per case, and the default
``synthesize --case small|wide`` pipeline (PSO with design.yaml's settings + prefilter fit +
verification + trade-off table) on all cores, then the wide case serially for the speed-up.
Then the standard QFT design (``pneuservo-design qft``: bounds, loop shaping, prefilter,
verification) per case on all cores. Goal: <= 60 s per case on 2 cores, both paths. Every timing
is printed with the evaluations it made and whether the result meets its bounds.
"""
from __future__ import annotations

import time

from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.hinf.pipeline import design_case, evaluate_weights, tradeoff
from pneuservo_design.pso import default_workers
from pneuservo_design.qft.design import design_qft

from pneuservo_sim import cli_support


def _full(design, case: str, workers: int) -> tuple[float, float, int]:
    t0 = time.perf_counter()
    res = design_case(design, case, workers=workers)
    tradeoff(design, case, res)
    return time.perf_counter() - t0, res.candidate.cost, res.pso.evaluations


def main() -> None:
    cli_support.parser('bench/design_bench.py', __doc__).parse_args()
    design = load_design_config()
    for case in ('small', 'wide'):
        ctx = DesignCase(design, design.case(case))
        evaluate_weights(ctx, ctx.case.table2)               # warm caches (W_m fit, responses)
        n = 20
        t0 = time.perf_counter()
        for _ in range(n):
            evaluate_weights(ctx, ctx.case.table2)
        per = (time.perf_counter() - t0) / n
        print(f'{case}: one synthesis + reduction + frequency checks over {len(ctx.plants)} plants: '
              f'{1e3 * per:.1f} ms ({n} timed)')
    cores = default_workers()
    results = {}
    for case in ('small', 'wide'):
        tp, cost, evals = _full(design, case, cores)
        results[case] = (tp, cost)
        print(f'synthesize --case {case}: {cores} workers {tp:.1f} s for {evals} syntheses '
              f'(goal <= 60 s: {"met" if tp <= 60 else "NOT met"}); cost {cost:.4g}')
    ts, c1, evals = _full(design, 'wide', 1)
    tp, c2 = results['wide']
    same = 'same' if c1 == c2 else f'DIFFERENT ({c1} vs {c2})'
    print(f'synthesize --case wide serial: {ts:.1f} s for {evals} syntheses, speed-up {ts / tp:.2f}x, {same} result')
    for case in ('small', 'wide'):
        t0 = time.perf_counter()
        r = design_qft(design, case, workers=cores)
        tq = time.perf_counter() - t0
        b = r.verification['bounds']
        print(f'qft --case {case}: {cores} workers {tq:.1f} s for {r.shaping.pso.evaluations} loop evaluations over '
              f'{len(r.bounds.frequencies)} design frequencies (goal <= 60 s: {"met" if tq <= 60 else "NOT met"}); '
              f'QFT bounds {"met" if r.check["all_met"] else "NOT met"}, every plant '
              f'{"stable" if r.check["robust_stable"] else "NOT stable"}, tracking bounds '
              f'{"met" if b["freq_ok"] and b["time_ok"] else "NOT met"}')


if __name__ == '__main__':
    main()
