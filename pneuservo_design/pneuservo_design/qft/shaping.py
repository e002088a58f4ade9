r"""Automatic QFT loop shaping: a fixed-structure K whose nominal loop clears every bound.

Structure (all parameters positive, searched in :math:`\log`):

.. math:: K(s) = k\,\frac{\prod_j (1 + s/z_j)\,\prod_j (1 + 2\zeta_j s/\omega_j + s^2/\omega_j^2)}
                        {\prod_l (1 + s/p_l)\,\prod_l (1 + 2\zeta_l s/\omega_l + s^2/\omega_l^2)},

``k`` the DC gain. QFT's optimality criterion is the smallest high-frequency gain
:math:`k_{hf} = \lim_{s\to\infty} s^{e} K(s)` (``e`` the pole excess): the least sensor noise
and actuator activity that still meets the specs. The cost is

.. math:: \log_{10} k_{hf} + 10 \sum_\omega d(\omega) + [\text{a plant unstable}]\,
          (10^4 (1 + [\text{the nominal}]) + 100 \max_i \max \mathrm{Re}\,p_i),

with :math:`d(\omega)` how deep (dB) :math:`L_0(j\omega)` lies inside the combined forbidden region
(:meth:`~pneuservo_design.qft.case.QftBounds.depth`). The global search is the seeded PSO of
:mod:`pneuservo_design.pso` (parallel over spawned workers), polished by Nelder-Mead.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize

from ..freq import PlantSet
from ..pso import PsoResult, pso_minimize
from ..specs.qft_settings import QftSettings
from .case import FrequencyBounds, QftBounds

__all__ = ['Structure', 'ShapingProblem', 'ShapingResult', 'shape_loop', 'shaping_cost']

DEPTH_WEIGHT = 10.0
UNSTABLE = 1.0e4
POLISH = 100          # Nelder-Mead iterations per parameter after the PSO (serial: the bulk of the time)


def _pair(w: float, zeta: float) -> list[float]:
    """:math:`1 + 2\\zeta s/\\omega + s^2/\\omega^2` in descending powers of s."""
    return [1.0 / (w * w), 2.0 * zeta / w, 1.0]


@dataclass(frozen=True)
class Structure:
    """Counts of K's real zeros and poles and of its complex zero and pole pairs."""

    real_zeros: int
    real_poles: int
    complex_zeros: int = 0
    complex_poles: int = 0

    @classmethod
    def of(cls, st: QftSettings) -> Structure:
        return cls(st.real_zeros, st.real_poles, st.complex_zeros, st.complex_poles)

    def box(self, st: QftSettings) -> list[tuple[float, float]]:
        """The search box of the parameter vector ``[k, z.., p.., (w, zeta) of zero pairs, of pole pairs]``."""
        return ([st.gain] + [st.corners_rad_s] * (self.real_zeros + self.real_poles)
                + [st.corners_rad_s, st.damping] * (self.complex_zeros + self.complex_poles))

    def tf(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(num, den)`` of K in descending powers of s."""
        x = np.asarray(x, dtype=float)
        num, den = np.array([x[0]]), np.array([1.0])
        i = 1
        for _ in range(self.real_zeros):
            num, i = np.polymul(num, [1.0 / x[i], 1.0]), i + 1
        for _ in range(self.real_poles):
            den, i = np.polymul(den, [1.0 / x[i], 1.0]), i + 1
        for _ in range(self.complex_zeros):
            num, i = np.polymul(num, _pair(x[i], x[i + 1])), i + 2
        for _ in range(self.complex_poles):
            den, i = np.polymul(den, _pair(x[i], x[i + 1])), i + 2
        return num / den[0], den / den[0]


@dataclass(frozen=True)
class ShapingProblem:
    """What the cost needs, light enough to send to workers: the design frequencies, the nominal
    plant there, the combined bounds and the plant set (for closed-loop stability)."""

    omega: np.ndarray
    p0: np.ndarray
    bounds: QftBounds
    plants: PlantSet
    structure: Structure

    @classmethod
    def of(cls, bounds: QftBounds, st: QftSettings) -> ShapingProblem:
        """The problem of ``bounds``; closed-loop stability inside the search is judged on the
        grid (the nominal first), the random sample's plants enter through their templates and
        the final check (:func:`pneuservo_design.qft.design.check_against_bounds`) takes them all."""
        t = bounds.templates
        light = QftBounds(bounds.case, bounds.phase_deg, t, [
            FrequencyBounds(fb.omega, {}, fb.combined) for fb in bounds.frequencies])
        ps, n = t.plant_set, t.grid + 1
        grid = PlantSet(ps.b0[:n], ps.a1[:n], ps.a0[:n], ps.sensor_gain, ps.params[:n])
        return cls(t.omega, t.plants[0], light, grid, Structure.of(st))

    def loop(self, num: np.ndarray, den: np.ndarray) -> np.ndarray:
        s = 1j * self.omega
        return np.polyval(num, s) / np.polyval(den, s) * self.p0


def shaping_cost(problem: ShapingProblem, x: np.ndarray) -> tuple[float, dict[str, float]]:
    """The cost of the module notes and its parts (``k_hf``, ``depth_db``, ``max_pole_real``)."""
    num, den = problem.structure.tf(x)
    k_hf = abs(num[0] / den[0])                 # den is monic: K(s) ~ num[0] s^-e
    depth = problem.bounds.depth(problem.loop(num, den))
    poles = problem.plants.max_closed_loop_real(num, den)
    worst = float(poles.max())
    cost = math.log10(k_hf) + DEPTH_WEIGHT * float(np.sum(np.minimum(depth, 100.0)))
    if worst >= 0:                               # graded, so that the search can climb out
        cost += UNSTABLE * (2.0 if poles[0] >= 0 else 1.0) + 100.0 * min(worst, 100.0)
    return cost, {'k_hf': k_hf, 'depth_db': float(np.max(depth)), 'max_pole_real': worst}


@dataclass(frozen=True)
class ShapingResult:
    """The shaped K, its parameters and cost parts, and the search that found it."""

    x: np.ndarray
    num: np.ndarray
    den: np.ndarray
    cost: float
    info: dict[str, float]
    pso: PsoResult


def shape_loop(bounds: QftBounds, st: QftSettings, *, seed: int = 0, workers: int = 1,
               progress: bool = False, x0: Any = ()) -> ShapingResult:
    """Find K by the PSO (``st.swarm`` x ``st.iterations``, seeded) and a Nelder-Mead polish in
    :math:`\\log x`; the same seed gives the same K with any number of workers."""
    problem = ShapingProblem.of(bounds, st)
    box = problem.structure.box(st)
    res = pso_minimize(functools.partial(shaping_cost, problem), box, seed=seed, swarm=st.swarm,
                       iterations=st.iterations, workers=workers, progress=progress, x0=x0)
    lo, hi = np.log([b[0] for b in box]), np.log([b[1] for b in box])

    def f(z: np.ndarray) -> float:
        return shaping_cost(problem, np.exp(np.clip(z, lo, hi)))[0]

    r = scipy.optimize.minimize(f, np.log(res.x), method='Nelder-Mead',
                                options={'xatol': 1e-4, 'fatol': 1e-6, 'maxiter': POLISH * len(box)})
    x = np.exp(np.clip(r.x, lo, hi)) if r.fun < res.cost else res.x
    cost, info = shaping_cost(problem, x)
    num, den = problem.structure.tf(x)
    return ShapingResult(x, num, den, cost, info, res)
