"""Design speed, measured in one run: one synthesis (Table 2 weights), and the full
``synthesize --case wide`` pipeline (PSO with design.yaml's settings + prefilter + verification +
trade-off table) serially and on all cores. Goal: full run <= 60 s on 2 cores.
"""
from __future__ import annotations

import time

from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.pipeline import design_case, evaluate_weights, tradeoff
from pneuservo_design.pso import default_workers


def _full(design, workers: int) -> tuple[float, float]:
    t0 = time.perf_counter()
    res = design_case(design, 'wide', workers=workers)
    tradeoff(design, 'wide', res)
    return time.perf_counter() - t0, res.candidate.cost


def main() -> None:
    design = load_design_config()
    for case in ('small', 'wide'):
        ctx = DesignCase(design, design.case(case))
        evaluate_weights(ctx, ctx.case.table2)               # warm caches (W_m fit, responses)
        n = 30
        t0 = time.perf_counter()
        for _ in range(n):
            evaluate_weights(ctx, ctx.case.table2)
        per = (time.perf_counter() - t0) / n
        print(f'{case}: one synthesis + reduction + frequency checks: {1e3 * per:.1f} ms')
    cores = default_workers()
    ts, c1 = _full(design, 1)
    tp, c2 = _full(design, cores)
    same = 'same' if c1 == c2 else f'DIFFERENT ({c1} vs {c2})'
    print(f'synthesize --case wide: serial {ts:.1f} s, {cores} workers {tp:.1f} s, speed-up {ts / tp:.2f}x '
          f'(goal: <= 60 s on 2 cores: {"met" if tp <= 60 else "NOT met"}); cost {c2:.4g}, {same} result')


if __name__ == '__main__':
    main()
