"""The offline closed loop: nonlinear plant + potentiometer + discrete 2-DOF law, sample by sample.

Order inside period ``k`` (``t_k = k T``), the same order the ROS lockstep mode follows:
measure ``y_k`` -> ``r_k = r(t_k)`` -> ``u_k = law.step(r_k, y_k)`` -> ``F_k = F_L(t_k)`` ->
plant advances over ``[t_k, t_k + T)`` with ``u_k``, ``F_k`` held. Sample ``k`` records the
values at ``t_k`` together with the command computed from them.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.params import PlantParams
from pneuservo_sim.plant import Plant
from pneuservo_sim.profiles import Profile
from pneuservo_sim.sensor import Potentiometer

from .discrete import TwoDofLaw
from .metrics import control_effort, step_metrics, tracking_errors

__all__ = ['ClosedLoopResult', 'simulate', 'step_summary']

COLUMNS = ('t', 'setpoint', 'position', 'measured', 'velocity', 'pressure_a', 'pressure_b', 'u', 'load_force')


@dataclass(frozen=True)
class ClosedLoopResult:
    """Time series of one run; each array has one entry per control period."""

    t: np.ndarray
    setpoint: np.ndarray
    position: np.ndarray
    measured: np.ndarray
    velocity: np.ndarray
    pressure_a: np.ndarray
    pressure_b: np.ndarray
    u: np.ndarray
    load_force: np.ndarray

    def write_csv(self, path: str | Path) -> None:
        """Write all columns (SI units) with a header row."""
        with open(path, 'w', newline='') as fh:
            w = csv.writer(fh)
            w.writerow(COLUMNS)
            for row in zip(*(getattr(self, c) for c in COLUMNS)):
                w.writerow([repr(float(v)) for v in row])


def simulate(params: PlantParams, law: TwoDofLaw, setpoint: Profile, load_force: Profile,
             duration: float, *, substeps: int = 10, initial_position: float = 0.0) -> ClosedLoopResult:
    """Run the closed loop for ``duration`` seconds at the law's rate (see module notes)."""
    if not (duration > 0 and math.isfinite(duration)):
        raise ValueError(f'duration: expected a finite time > 0 s, got {duration!r}')
    dt = law.dt
    n = int(round(duration / dt))
    plant = Plant(params, substeps=substeps, position=initial_position)
    sensor = Potentiometer.from_params(params)
    out = np.empty((n, len(COLUMNS)))
    x = plant.state
    ym = sensor.measure_position(x.position)
    # bumpless start at the first *measured* position (all a controller can know; the ROS
    # controller node does the same); r(0) may already step
    law.reset(ym, ym)
    for k in range(n):
        t = k * dt
        if k:
            ym = sensor.measure_position(x.position)
        r = setpoint(t)
        u = law.step(r, ym)
        fl = load_force(t)
        out[k] = (t, r, x.position, ym, x.velocity, x.pressure_a, x.pressure_b, u, fl)
        x = plant.step(u, fl, dt)
    return ClosedLoopResult(*(out[:, i].copy() for i in range(len(COLUMNS))))


def step_summary(res: ClosedLoopResult, valve_limit: float, step_time: float = 0.0) -> dict[str, Any]:
    """Step metrics of the first setpoint change at/after ``step_time`` plus run metrics."""
    i0 = int(np.searchsorted(res.t, step_time - 1e-12))
    sm = step_metrics(res.t[i0:], res.position[i0:], target=float(res.setpoint[-1]),
                      initial=float(res.position[i0]))
    out: dict[str, Any] = sm.as_dict()
    out.update(tracking_errors(res.t, res.setpoint, res.position))
    out.update(control_effort(res.u, valve_limit))
    out.update({'pressure_min_pa': float(min(res.pressure_a.min(), res.pressure_b.min())),
                'pressure_max_pa': float(max(res.pressure_a.max(), res.pressure_b.max())),
                'position_min_m': float(res.position.min()), 'position_max_m': float(res.position.max())})
    return out
