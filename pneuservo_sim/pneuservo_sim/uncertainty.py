"""Uncertainty sets: the full factorial of Table 1's values x log-spaced load masses, and a seeded
random sample of the continuous box.

A set is the product of a *parameter set* (a named reading of Table 1's ranges, see
``parameter_sets:`` in ``config/plant.yaml``; default ``printed``) and a *case* (``small`` or
``wide``: the load-mass range and how many masses the grid takes).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .params import PlantParams
from .plant_config import PlantConfig

__all__ = ['UncertaintySet', 'uncertainty_set', 'CORNER_PARAMETERS', 'grid_values', 'load_masses']

# Table 1's uncertain parameters other than the load mass, whose range is the case's own.
CORNER_PARAMETERS = ('volume_mid', 'chamber_pressure', 'viscous_friction', 'valve_gain')


def load_masses(lo: float, hi: float, n: int, nominal: float) -> np.ndarray:
    """``n`` log-spaced masses from ``lo`` to ``hi``, plus ``nominal`` when it lies between and is
    not already one of them (to 1e-9 relative)."""
    m = np.geomspace(lo, hi, n)
    if lo <= nominal <= hi and not np.any(np.abs(m / nominal - 1.0) < 1e-9):
        m = np.sort(np.concatenate([m, [nominal]]))
    return m


def grid_values(config: PlantConfig, key: str) -> list[float]:
    """The distinct values the grid takes for ``key``: Table 1's min, nominal and max."""
    r = config.ranges[key]
    return sorted({r.min, r.nominal, r.max})


@dataclass(frozen=True)
class UncertaintySet:
    """A named set of plants: ``grid`` (full factorial x masses), ``nominal``, the box ``bounds``.

    ``name`` is the case (``small``/``wide``), ``parameter_set`` the reading of Table 1.
    """

    name: str
    nominal: PlantParams
    grid: tuple[PlantParams, ...]
    bounds: dict[str, tuple[float, float]]
    parameter_set: str = 'printed'

    def __len__(self) -> int:
        return len(self.grid)

    def sample(self, n: int, seed: int = 0) -> list[PlantParams]:
        """``n`` plants drawn uniformly inside the bounds (load mass log-uniform), seeded.

        Raises
        ------
        ParameterError
            If ``n`` is not an integer >= 1.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ParameterError(f'random sample size {n!r}: expected an integer >= 1')
        rng = np.random.default_rng(seed)
        keys = list(self.bounds)
        lo = np.array([self.bounds[k][0] for k in keys])
        hi = np.array([self.bounds[k][1] for k in keys])
        log = np.array([k == 'load_mass' for k in keys])
        lo_t = np.where(log, np.log(lo), lo)
        hi_t = np.where(log, np.log(hi), hi)
        u = rng.uniform(lo_t, hi_t, size=(int(n), len(keys)))
        u[:, log] = np.exp(u[:, log])
        return [self.nominal.replace(**{k: float(min(max(v, a), b)) for k, v, a, b in zip(keys, row, lo, hi)})
                for row in u]


def uncertainty_set(config: PlantConfig, name: str) -> UncertaintySet:
    r"""Set of case ``name`` on ``config``'s parameter set: every combination of the distinct
    min / nominal / max values of :data:`CORNER_PARAMETERS` (:func:`grid_values`) for each of the
    case's masses (:func:`load_masses`: ``n_masses`` log-spaced, ends and the nominal mass included).

    On the ``printed`` set that is :math:`3 \cdot 2 \cdot 3 \cdot 2 = 36` combinations per mass.
    The nominal plant is ``config.nominal``; the grid holds it as one of its members when the
    nominal mass is on the grid.
    """
    spec = config.uncertainty(name)
    bounds = {k: (config.ranges[k].min, config.ranges[k].max) for k in CORNER_PARAMETERS}
    bounds['load_mass'] = spec.load_mass
    masses = load_masses(spec.load_mass[0], spec.load_mass[1], spec.n_masses, config.nominal.load_mass)
    values = [grid_values(config, k) for k in CORNER_PARAMETERS]
    grid = [config.nominal.replace(load_mass=float(m), **dict(zip(CORNER_PARAMETERS, combo)))
            for m in masses for combo in itertools.product(*values)]
    if not grid or not all(math.isfinite(p.load_mass) for p in grid):   # pragma: no cover - validated upstream
        raise ParameterError(f'uncertainty set {name!r}: empty grid')
    return UncertaintySet(name, config.nominal, tuple(grid), bounds, config.parameter_set)
