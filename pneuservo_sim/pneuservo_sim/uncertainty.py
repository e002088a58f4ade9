"""Uncertainty sets: Table 1 corners x log-spaced load masses, and seeded random sampling."""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .params import PlantConfig, PlantParams

__all__ = ['UncertaintySet', 'uncertainty_set', 'CORNER_PARAMETERS']

# Table 1's uncertain parameters other than the load mass, whose range is the set's own.
CORNER_PARAMETERS = ('volume_mid', 'chamber_pressure', 'viscous_friction', 'valve_gain')


def _masses(lo: float, hi: float, n: int, nominal: float) -> np.ndarray:
    m = np.geomspace(lo, hi, n)
    if lo <= nominal <= hi:
        m = np.unique(np.concatenate([m, [nominal]]))
    return m


@dataclass(frozen=True)
class UncertaintySet:
    """A named set of plants: ``grid`` (corners x masses) and ``nominal``."""

    name: str
    nominal: PlantParams
    grid: tuple[PlantParams, ...]
    bounds: dict[str, tuple[float, float]]

    def __len__(self) -> int:
        return len(self.grid)

    def sample(self, n: int, seed: int = 0) -> list[PlantParams]:
        """``n`` plants drawn uniformly inside the bounds (load mass log-uniform), seeded."""
        rng = np.random.default_rng(seed)
        out = []
        for _ in range(n):
            ch = {}
            for k, (lo, hi) in self.bounds.items():
                if k == 'load_mass':
                    ch[k] = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
                else:
                    ch[k] = float(rng.uniform(lo, hi))
            out.append(self.nominal.replace(**ch))
        return out


def uncertainty_set(config: PlantConfig, name: str) -> UncertaintySet:
    """Build set ``name`` of ``config``: every corner of :data:`CORNER_PARAMETERS` (min/max) for
    each of ``n_masses`` log-spaced load masses (endpoints and the nominal mass included).

    The nominal plant is ``config.nominal``; the grid does not repeat it unless it is a corner.
    """
    spec = config.uncertainty(name)
    bounds = {k: (config.ranges[k].min, config.ranges[k].max) for k in CORNER_PARAMETERS}
    bounds['load_mass'] = spec.load_mass
    masses = _masses(spec.load_mass[0], spec.load_mass[1], spec.n_masses, config.nominal.load_mass)
    corner_values = [sorted({bounds[k][0], bounds[k][1]}) for k in CORNER_PARAMETERS]
    grid = []
    for m in masses:
        for combo in itertools.product(*corner_values):
            grid.append(config.nominal.replace(load_mass=float(m), **dict(zip(CORNER_PARAMETERS, combo))))
    return UncertaintySet(name, config.nominal, tuple(grid), bounds)
