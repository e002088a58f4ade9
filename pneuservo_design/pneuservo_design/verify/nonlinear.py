"""Confirmation on the nonlinear plant: one discrete 2-DOF law on many nonlinear plants at once.

Each plant starts at rest at mid-stroke, the setpoint steps by ``step_m`` at t = 0; after
``horizon`` seconds a load force of ``force_n`` N steps on and stays for another ``horizon``.
Plants are stepped together by :class:`pneuservo_sim.plant.BatchPlant` (the batch integrator)
and the law by :meth:`pneuservo_sim.loop.law.TwoDofLaw.step_batch`, with the order of
:mod:`pneuservo_sim.loop.closed_loop` (measure, command, advance). The position is read without
sensor noise, and a law with pressure feedback reads the chamber pressures through the
transducers (lag, gain, offset, counts) without their noise
(:class:`pneuservo_sim.sensor.BatchPressureSensors`), paired with the position of the same
period as the controller node pairs them. Figures are those of
:func:`pneuservo_design.verify.linear.verify`, in the same units:
rise time 0-90 %, 2 % settling time, overshoot (% of the step), then the load's peak deviation
(m), its recovery time (s after the load step until the position stays within ``band_m``) and
the steady-state error (m, mean over the last 5 % of the run).
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pneuservo_sim.analysis.metrics import load_figures, step_metrics
from pneuservo_sim.loop.controller_file import ControllerSpec
from pneuservo_sim.loop.law import TwoDofLaw
from pneuservo_sim.params import PlantParams
from pneuservo_sim.plant import BatchPlant
from pneuservo_sim.sensor import BatchPressureSensors
from pneuservo_sim.uncertainty import UncertaintySet

__all__ = ['NonlinearResult', 'run_nonlinear', 'box_corners', 'WORST_ROWS']

# the figures of each run; for all of them larger (in magnitude) is worse
WORST_ROWS = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'load_peak_m', 'load_recovery_s',
              'load_steady_error_m')


@dataclass(frozen=True)
class NonlinearResult:
    """Per-plant figures (``per_plant[row]``, one entry per plant) and their worst case."""

    params: tuple[PlantParams, ...]
    per_plant: dict[str, list[float]]
    valve_model: str

    @property
    def worst(self) -> dict[str, float]:
        out = {}
        for key in WORST_ROWS:
            v = np.asarray(self.per_plant[key], float)
            out[key] = math.inf if np.isnan(v).any() else float(np.max(np.abs(v)))
        return out


def box_corners(us: UncertaintySet) -> list[PlantParams]:
    """The 2^5 corners of the set's box (every uncertain parameter at its min or max)."""
    keys = list(us.bounds)
    values = [sorted(set(us.bounds[k])) for k in keys]
    return [us.nominal.replace(**dict(zip(keys, combo))) for combo in itertools.product(*values)]


def run_nonlinear(spec: ControllerSpec, params: Sequence[PlantParams], *, horizon: float, step_m: float = 0.01,
                  force_n: float = 100.0, band_m: float = 2e-4, rate: float = 1000.0, substeps: int = 10,
                  valve_model: str | None = None) -> NonlinearResult:
    """Run the law of ``spec`` on every plant of ``params`` (module notes); ``valve_model``
    overrides the plants' valve model (``linear`` or ``orifice``)."""
    plist = [p.replace(valve_model=valve_model) if valve_model else p for p in params]
    law = TwoDofLaw(spec, rate, valve_limit=plist[0].valve_limit)
    n1 = int(round(horizon * rate))
    steps = 2 * n1
    plant = BatchPlant(plist, substeps=substeps)
    state = law.batch(len(plist))
    y = np.empty((len(plist), steps))
    x = plant.x
    sensors = BatchPressureSensors(plist, rate) if law.uses_pressure else None      # noise-free readings
    for k in range(steps):
        y[:, k] = x[:, 0]
        load_pressure = 0.0
        if sensors is not None:
            pa, pb = sensors.measure(x[:, 2], x[:, 3])
            load_pressure = pa - pb
            if k == 0:                                # the bumpless start of the node (ControllerCore)
                law.rest_pressure_batch(state, load_pressure)
        u = law.step_batch(state, np.full(len(plist), step_m), x[:, 0], load_pressure)
        x = plant.step(u, force_n if k >= n1 else 0.0, law.dt)
    t = np.arange(steps) * law.dt
    per: dict[str, list[float]] = {key: [] for key in WORST_ROWS}
    for row in y:
        m = step_metrics(t[:n1], row[:n1], target=step_m, initial=0.0)
        per['rise_time_s'].append(m.rise_time_s)
        per['settling_time_s'].append(m.settling_time_s)
        per['overshoot_pct'].append(m.overshoot_pct)
    e = y[:, n1:] - step_m
    # the final value of a run is not known exactly: the band check alone decides
    load = load_figures(t[n1:] - t[n1], e, band_m, tail=max(1, steps // 20))
    per['load_peak_m'] = load.peak_m.tolist()
    per['load_recovery_s'] = load.recovery_s.tolist()
    per['load_steady_error_m'] = load.steady_error_m.tolist()
    return NonlinearResult(tuple(plist), per, plist[0].valve_model)
