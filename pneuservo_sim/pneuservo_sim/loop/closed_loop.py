"""The offline closed loop: the plant and controller cores of the ROS nodes, driven in lockstep.

:func:`simulate` runs :class:`~.plant_core.PlantCore` and :class:`~.controller_core.ControllerCore`
period by period, handing each the messages the ROS lockstep loop would carry: period ``k``
(:math:`t_k = k T`) starts with the state stamped :math:`t_k` (measured :math:`y_k`, and the chamber
pressure readings stamped :math:`t_k`), the setpoint
:math:`r_k = r(t_k)` goes to the controller, its command :math:`u_k` and the load force
:math:`F_k = F_L(t_k)` go to the plant, which advances over :math:`[t_k, t_k + T)`. The ROS run
is this loop with topics in between, so the two agree by construction; an integration test
checks that they do. Sample ``k`` records the values at :math:`t_k` with the command computed
from them.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.metrics import control_effort, step_metrics, tracking_errors
from ..params import PlantParams
from ..profiles import Profile
from .controller_core import ControllerCore
from .law import TwoDofLaw
from .plant_core import PlantCore, PlantSample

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
             duration: float, *, substeps: int = 10, initial_position: float = 0.0,
             setpoint_limit: float | None = None) -> ClosedLoopResult:
    """Run the closed loop for ``duration`` seconds at the law's rate (see module notes).

    ``setpoint_limit``: the controller's clamp, m (default: the half stroke, what ``sil`` gives
    the controller node).
    """
    if not (duration > 0 and math.isfinite(duration)):
        raise ValueError(f'duration: expected a finite time > 0 s, got {duration!r}')
    dt = law.dt
    n = int(round(duration / dt))
    plant = PlantCore(params, mode='lockstep', rate=law.rate, substeps=substeps, initial_position=initial_position)
    ctrl = ControllerCore(law, mode='lockstep', setpoint_limit=params.half_stroke if setpoint_limit is None
                          else setpoint_limit)
    out = np.empty((n, len(COLUMNS)))
    s: PlantSample | None = plant.start(0)
    for k in range(n):
        if s is None:                    # the cores broke the protocol: a bug, not an input error
            raise RuntimeError(f'lockstep: the plant did not advance at period {k}')
        r = setpoint(k * dt)
        fl = load_force(k * dt)
        ctrl.setpoint(r, s.stamp_ns)
        cmds = ctrl.pressure(0, s.pressure_a, s.stamp_ns) + ctrl.pressure(1, s.pressure_b, s.stamp_ns)
        (cmd,) = cmds + ctrl.feedback(s.measured, s.stamp_ns)
        out[k] = (k * dt, r, s.position, s.measured, s.velocity, s.pressure_a, s.pressure_b, cmd.u, fl)
        plant.force(fl, s.stamp_ns)
        s = plant.command(cmd.u, s.stamp_ns)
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
