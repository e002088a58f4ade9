r"""What static friction leaves any law at 1 kHz: the jump of a restart (``pneuservo-design friction-limits``).

A piston that sticks short of the setpoint moves again only when the applied force passes the
breakaway :math:`F_s`. Sliding, friction falls to :math:`F_c` within the Stribeck velocity, so the
drop :math:`\Delta F = F_s - F_c` accelerates the piston, and no command can change the chamber
pressures before :math:`T_r = T + \tau_v`: the law sees the motion a sample period :math:`T` later,
and the valve answers with its lag :math:`\tau_v`. By then the piston has moved at least

.. math:: x_{min} = \min\left(\frac{\Delta F\, T_r^2}{2 M},\ x_{free}\right)

(the air spring :math:`k_a = 2 n A^2 P_i / V_0` takes back :math:`k_a x`, negligible over so
short a distance), and left to the air spring it swings through :math:`x_{free} = 2 \Delta F / k_a`
(undamped), the amplitude of stick-slip hunting. Two readings follow for a cylinder with a drop:

* **overshoot**: a restart from a stick closer to the setpoint than :math:`x_{min}` minus the
  overshoot allowance overshoots, whatever the law. Table 3's ``–`` read as 0.1 % of the step
  (10 um of 10 mm) is therefore met on such a cylinder only if it never restarts near the
  setpoint: it must come to rest, where it first sticks, close enough to stay;
* **rest**: a law that does not restart inside its rest band :math:`\delta` (the error within
  which it drives nothing) rests with :math:`|e| \le \delta`: the nonlinear reading of "no
  steady-state error" is a steady-state error within :math:`\delta`, which must lie inside the
  settling band (2 % of the step). Where :math:`x_{free}` exceeds the settling band, a restart
  outside it can land outside it on the other side, and no band inside the settling band rules
  the hunting out.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pneuservo_sim.params import PlantParams

__all__ = ['RestartJumps', 'restart_jumps']


@dataclass(frozen=True)
class RestartJumps:
    """Per cylinder: the friction drop (N), :math:`x_{min}` and :math:`x_{free}` (m), module notes."""

    drop_n: np.ndarray
    min_jump_m: np.ndarray
    free_jump_m: np.ndarray

    def share(self, values: np.ndarray, limit: float) -> float:
        """The share of the cylinders with ``values > limit``."""
        return float(np.mean(np.asarray(values) > limit)) if len(values) else float('nan')


def restart_jumps(plants: Sequence[PlantParams], period_s: float) -> RestartJumps:
    """:class:`RestartJumps` of ``plants`` under a law sampled every ``period_s`` (module notes)."""
    drop = np.array([max(0.0, p.static_friction - p.coulomb_friction) if p.static_friction > 0.0 else 0.0
                     for p in plants])
    reach = np.array([period_s + p.valve_time_constant for p in plants])
    mass = np.array([p.load_mass for p in plants])
    spring = np.array([2.0 * p.polytropic_exponent * p.piston_area ** 2 * p.chamber_pressure / p.volume_mid
                       for p in plants])
    free = 2.0 * drop / spring
    return RestartJumps(drop, np.minimum(drop * reach ** 2 / (2.0 * mass), free), free)
