"""Compile every numba kernel of the package into numba's on-disk cache, once, at build time.

The kernels are ``cache=True``: the first process that calls one compiles it (seconds to a minute
for the parallel lane kernels) and every later process loads it from ``NUMBA_CACHE_DIR``. Run
after an install (``make build`` does), this takes that cost out of the first node start, the
first ``sil`` run and the test suite. It calls each kernel through its public API with the types
the loop uses: the single plant and the batch plant (lanes and rows, both valve models, with and
without friction), the 2-DOF law (scalar and batch), the sensor, the step and load metrics, and the Monte Carlo kernels
(lanes and rows).

Run as ``python -m pneuservo_sim.precompile``; it prints the kernels compiled and the time.
"""
from __future__ import annotations

import time
from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .loop.controller_file import ControllerSpec
    from .params import PlantParams

__all__ = ['precompile', 'montecarlo_kernels', 'main']


def precompile() -> list[str]:
    """Call every kernel once on a tiny input; returns what was run."""
    import numpy as np

    from .loop.controller_file import load_controller
    from .loop.law import TwoDofLaw
    from .plant import BatchPlant, Plant
    from .plant_config import load_plant_config
    from .sensor import BatchPressureSensors, Potentiometer, PressureSensors

    done = []
    nominal = load_plant_config().nominal
    variants = {(valve, fric): nominal.replace(valve_model=valve, coulomb_friction=5.0 * fric,
                                               static_friction=8.0 * fric)
                for valve in ('linear', 'orifice') for fric in (0, 1)}
    for (valve, fric), p in variants.items():
        Plant(p).step(0.1, 0.0, 1e-3)
        BatchPlant([p, p.replace(load_mass=2.0)]).step(np.array([0.1, 0.1]), np.zeros(2), 1e-3)
        done.append(f'plant and batch plant ({valve} valve, friction {"on" if fric else "off"})')
    from . import model
    x = np.array([0.0, 0.0, nominal.chamber_pressure, nominal.chamber_pressure, 0.0])
    model.derivative(x, 0.0, 0.0, model.pack_params(nominal))          # the linearisation's Jacobian
    Potentiometer(nominal.sensor_gain, 1e-3, 1e-4, seed=0).measure(0.001)
    PressureSensors(nominal.replace(pressure_noise_std=1e3, pressure_quantisation=244.0), 1000.0).measure(3e5, 3e5)
    BatchPressureSensors([nominal, nominal], 1000.0).measure(np.full(2, 3e5), np.full(2, 3e5))
    spec = load_controller('small')
    law = TwoDofLaw(spec, 1000.0)
    law.step(0.01, 0.0)
    law.step_batch(law.batch(2), np.array([0.01, 0.01]), np.zeros(2))
    done += ['plant right-hand side', 'sensor', '2-DOF law (scalar, batch)']
    from .analysis.metrics import load_figures, step_metrics
    t = np.arange(5) * 1e-3
    step_metrics(t, np.array([0.0, 0.5, 0.95, 1.01, 1.0]), 1.0, 0.0)
    load_figures(t, np.zeros((2, 5)), 1e-3, tail=2)
    done.append('step and load metrics')
    montecarlo_kernels(spec, variants.values())
    done.append('Monte Carlo kernels (lanes and rows)')
    return done


def montecarlo_kernels(spec: ControllerSpec | None = None, plants: Iterable[PlantParams] | None = None,
                       rows: bool = True) -> None:
    """Run the Monte Carlo kernels once for each (valve model, friction) variant of ``plants`` (the
    lane kernels, and with ``rows`` the reference row kernel), on two periods of ``spec`` (default:
    the committed small controller)."""
    from .loop.controller_file import load_controller
    from .montecarlo import chunk
    from .montecarlo.job import Job, McScenario
    from .montecarlo.sampling import load_montecarlo_config
    from .plant_config import load_plant_config
    from .uncertainty import uncertainty_set

    spec = spec or load_controller('small')
    cfg = load_plant_config()
    if plants is None:
        plants = [cfg.nominal.replace(valve_model=v, coulomb_friction=5.0 * f, static_friction=8.0 * f)
                  for v in ('linear', 'orifice') for f in (0, 1)]
    us = uncertainty_set(cfg, spec.case)
    sc = McScenario(step_m=0.01, force_n=100.0, load_time_s=0.001, duration_s=0.002, band_m=2e-4)
    job = Job(spec, us.nominal, dict(us.bounds), load_montecarlo_config(), 0, sc, case=spec.case)
    plist = [p.replace(sensor_noise_std=1e-3, sensor_seed=1) for p in plants]
    lanes = chunk.LANES
    try:
        for chunk.LANES in ((True, False) if rows else (True,)):
            for p in plist:                  # one plant a call: each (valve, friction) kernel is run
                chunk.run_params(job, [p])
    finally:
        chunk.LANES = lanes


def main() -> None:
    t0 = time.perf_counter()
    done = precompile()
    print(f'pneuservo_sim.precompile: {len(done)} groups of numba kernels compiled or loaded from the cache '
          f'in {time.perf_counter() - t0:.1f} s: ' + '; '.join(done))


if __name__ == '__main__':
    main()
