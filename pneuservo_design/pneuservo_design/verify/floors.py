r"""Floors a cylinder puts under its specs, before any design: a spec below its floor binds.

* **Valve flow against the rise time.** With the valve open to its limit :math:`u_{max}`, eq (13)'s
  piston reaches the steady speed :math:`v_{max} = u_{max} b_0/a_0 = u_{max} K R T/(A_P P_i)` (the
  chamber volume flow :math:`K u R T/P_i` over the piston area); the slowest plant of the grid
  (least :math:`K`, most :math:`P_i`) takes at least :math:`0.9\,s/v_{max}` to cover 90 % of a step
  :math:`s`, whatever the controller (the acceleration phase only adds to it).
* **The load recovery** any controller certified robustly stable on the set leaves
  (:func:`.limits.recovery_bound`, first order in the controller's effect on the air-spring
  resonance): with the design nominal, and with the best nominal of the grid.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pneuservo_sim.linear import eq13_coefficients

from .limits import recovery_bound, recovery_bound_any_nominal

__all__ = ['Floor', 'valve_rise_floor', 'cylinder_floors']


@dataclass(frozen=True)
class Floor:
    """Spec ``spec`` (a row key, or ``load.recovery_s``) asks ``value``; the cylinder allows no less
    than ``floor``; ``text`` says it with the numbers."""

    spec: str
    value: float
    floor: float
    reachable: bool
    text: str


def valve_rise_floor(plants: Any, step_m: float) -> tuple[float, float]:
    """``(t, v)``: the least 0 -> 90 % rise time of a ``step_m`` step on the slowest plant of
    ``plants`` (:class:`~pneuservo_design.freq.PlantSet`), and that plant's saturated speed (m/s)."""
    def speed(p: Any) -> float:           # eq 13 at steady velocity: u b0 / a0
        b0, _, a0 = eq13_coefficients(p)
        return p.valve_limit * b0 / a0
    v = min(speed(p) for p in plants.params)
    return 0.9 * abs(step_m) / v, v


def cylinder_floors(ctx: Any, specs: Any) -> list[Floor]:
    """The floors of the module notes for the case ``ctx`` (a DesignCase) and its ``specs``."""
    t, v = valve_rise_floor(ctx.plants, specs.step_m)
    rise = specs.rise_time_s
    out = [Floor('rise_time_s', rise, t, t < rise,
                 f'>= {t:.3g} s: the valve at its limit moves the slowest piston at {v:.3g} m/s, '
                 f'{1e3 * 0.9 * specs.step_m:g} mm take {t:.3g} s (spec {rise:g} s)')]
    load = specs.load
    b = recovery_bound(ctx.plants, load.force_n, load.band_m)
    any_s, _ = recovery_bound_any_nominal(ctx.plants, load.force_n, load.band_m)
    best = min(b.worst_s, any_s)
    out.append(Floor('load.recovery_s', load.recovery_s, best, best <= load.recovery_s,
                     f'>= {best:.3g} s for any single-loop controller certified on the set ({b.worst_s:.3g} s about the '
                     f'design nominal, {any_s:.3g} s with the best nominal of the grid; pneuservo-design limits): '
                     f'spec {load.recovery_s:g} s'))
    return out
