"""Plant speed against real time, measured in one run.

Single plant: 1 kHz control period, 10 RK4 sub-steps, through ``Plant.step`` (the API the nodes
and the closed loop use). Batch: 1000 plants of the wide uncertainty grid/samples via
``BatchPlant.step`` (SIMD lane kernel for these friction-free plants). Goals: single >= 100x
real time, batch of 1000 >= 10x real time.
"""
from __future__ import annotations

import time

import numpy as np
from pneuservo_sim.plant import BatchPlant, Plant
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.uncertainty import uncertainty_set

from pneuservo_sim import cli_support


def _rate(fn, steps: int) -> float:
    fn(10)                       # warm-up: JIT compile / cache load
    t0 = time.perf_counter()
    fn(steps)
    return steps / (time.perf_counter() - t0)


def main() -> None:
    cli_support.parser('bench/plant_bench.py', __doc__).parse_args()
    cfg = load_plant_config()
    dt = 1e-3
    for valve in ('linear', 'orifice'):
        plant = Plant(cfg.nominal.replace(valve_model=valve), substeps=10)

        def run_single(n: int) -> None:
            for k in range(n):
                plant.step(0.5 * np.sin(k * 1e-2), 0.0, dt)
        r1 = _rate(run_single, 20000)
        params = uncertainty_set(cfg, 'wide').sample(1000, seed=0)
        batch = BatchPlant([p.replace(valve_model=valve) for p in params], substeps=10)

        def run_batch(n: int) -> None:
            for k in range(n):
                batch.step(0.5 * np.sin(k * 1e-2), 0.0, dt)
        rb = _rate(run_batch, 500)
        print(f'{valve:>8} valve: single plant {r1:9.0f} steps/s = {r1 * dt:7.1f}x real time (goal >= 100x); '
              f'1000-plant batch {rb:7.1f} steps/s = {rb * dt:6.2f}x real time (goal >= 10x)')


if __name__ == '__main__':
    main()
