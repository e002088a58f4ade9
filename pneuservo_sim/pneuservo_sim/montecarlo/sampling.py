r"""The samples of a Monte Carlo run: a case's uncertainty box plus the nonlinearity ranges.

Every dimension is a coordinate :math:`u \in [0, 1)` of a scrambled Sobol sequence (or a Latin
hypercube), mapped to its range: uniform, and log-uniform for the load mass. The valve model is
one more coordinate (``u < 1/2``: the first model). ``supply_pressure_rel`` scales the nominal
supply pressure by :math:`1 + r`. ``pressure_ranges`` (the chamber pressure transducers' gain and
offset errors) are dimensions of a run only for a controller that reads the pressures, drawn from
a sequence of their own: a position-only run's samples are as they were without them, and a
pressure run has the same plants, sample for sample, so the two laws are compared on the same
cylinders.

**Boxes.** ``ranges`` is the default box; ``boxes`` names others, each a set of ranges that replace
the default box's (e.g. ``standard_seals``: more friction). A box that changes only the ranges of
the default box's parameters keeps its dimensions, so its sample ``i`` is the default box's
cylinder ``i`` with those parameters rescaled. ``friction_model`` is every sample's friction
model (:data:`pneuservo_sim.params.FRICTION_MODELS`), not a dimension: the same cylinders run
with either.

**Determinism.** Sample ``i`` depends on the seed and ``i`` only. Sobol: the sequence of the
seed's scrambling, fast-forwarded to ``i`` (its points are the same whatever the total).
Latin hypercube: stratified over blocks of :data:`LHS_BLOCK` samples, block ``b`` drawn from the
generator ``(seed, b)``. So any chunking, any number of workers and a replay of one sample give
the same parameters. The sensor noise of sample ``i`` is seeded with ``(seed, i)`` too
(``sensor_seed``).
"""
from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..document import Document
from ..errors import ConfigError
from ..files import find_config
from ..params import FRICTION_MODELS, PlantParams
from ..uncertainty import UncertaintySet

__all__ = ['MonteCarloConfig', 'parse_montecarlo_config', 'load_montecarlo_config', 'Sampler', 'LHS_BLOCK',
           'VALVE_MODELS', 'DEFAULT_BOX']

LHS_BLOCK = 1024
VALVE_MODELS = ('linear', 'orifice')
_RELATIVE = {'supply_pressure_rel': 'supply_pressure'}
_FIELDS = set(PlantParams.__dataclass_fields__) - {'valve_model', 'friction_model', 'sensor_seed'}
_KEYS = ('sampler', 'valve_models', 'friction_model', 'ranges', 'boxes', 'pressure_ranges', 'scenario')
#: the name of montecarlo.yaml's ``ranges``, the box a run samples unless told otherwise
DEFAULT_BOX = 'default'


@dataclass(frozen=True)
class MonteCarloConfig:
    """``config/montecarlo.yaml``, validated: the sampler, the valve models, the friction model and
    the ranges of the box :attr:`box` (:meth:`with_box` picks another of :attr:`boxes`)."""

    sampler: str = 'sobol'
    valve_models: tuple[str, ...] = VALVE_MODELS
    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    source: str = '<memory>'
    scenario: Mapping[str, Any] = field(default_factory=dict)    # raw; checked by job.parse_scenario
    pressure_ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    friction_model: str = 'stick'
    boxes: Mapping[str, Mapping[str, tuple[float, float]]] = field(default_factory=dict)
    box: str = DEFAULT_BOX

    def with_box(self, name: str | None) -> MonteCarloConfig:
        """This config sampling box ``name`` (:data:`DEFAULT_BOX` or one of :attr:`boxes`; None: this one)."""
        if name is None or name == self.box:
            return self
        if name == DEFAULT_BOX:
            raise ConfigError(f'box {name!r}: this config samples box {self.box!r} already')
        if name not in self.boxes:
            raise ConfigError(f'box {name!r}: not a box of {self.source} (expected {DEFAULT_BOX!r} or one of '
                              f'{sorted(self.boxes)})')
        ranges = dict(self.ranges)
        ranges.update(self.boxes[name])
        return dataclasses.replace(self, ranges=ranges, box=name)


def parse_montecarlo_config(doc: Any, source: str = '<memory>') -> MonteCarloConfig:
    """Validate a parsed montecarlo.yaml; errors name the key and the value and say what was expected."""
    if not isinstance(doc, Mapping):
        raise ConfigError(f'{source}: expected a mapping, got {type(doc).__name__}')
    d = Document(doc, source, ConfigError)
    unknown = sorted(set(doc) - set(_KEYS))
    if unknown:
        raise ConfigError(f'{source}: unknown key(s) {unknown}; expected {", ".join(_KEYS)}')
    scenario = doc.get('scenario') or {}
    if not isinstance(scenario, Mapping):
        raise ConfigError(f'{d.name("scenario")} = {scenario!r}: expected a mapping of the scenario keys '
                          '(docs/montecarlo.md)')
    sampler = d.choice('sampler', ('sobol', 'lhs'), 'sobol')
    models = doc.get('valve_models', list(VALVE_MODELS))
    if (not isinstance(models, list) or not models or len(set(models)) != len(models)
            or not set(models) <= set(VALVE_MODELS)):
        raise ConfigError(f'{d.name("valve_models")} = {models!r}: expected a non-empty list of distinct '
                          f'models out of {list(VALVE_MODELS)}')
    friction = d.choice('friction_model', FRICTION_MODELS, 'stick')
    ranges = _ranges(d, doc, 'ranges')
    pressure = _ranges(d, doc, 'pressure_ranges')
    both = sorted(set(ranges) & set(pressure))
    if both:
        raise ConfigError(f'{d.name("pressure_ranges")}: {both} also in ranges; give each parameter once')
    raw_boxes = doc.get('boxes') or {}
    if not isinstance(raw_boxes, Mapping):
        raise ConfigError(f'{d.name("boxes")} = {raw_boxes!r}: expected a mapping of box name: ranges')
    boxes = {}
    for name in raw_boxes:
        if not isinstance(name, str) or not name.isidentifier() or name == DEFAULT_BOX:
            raise ConfigError(f'{d.name("boxes")}: box name {name!r}: expected an identifier other than '
                              f'{DEFAULT_BOX!r} (the name of ranges)')
        boxes[name] = _ranges(d, raw_boxes, name, f'{d.name("boxes")}.{name}')
        clash = sorted(set(boxes[name]) & set(pressure))
        if clash:
            raise ConfigError(f'{d.name("boxes")}.{name}: {clash} also in pressure_ranges; give each parameter once')
    return MonteCarloConfig(sampler, tuple(models), ranges, source, dict(scenario), pressure, friction, boxes)


def _ranges(d: Document, doc: Mapping[str, Any], key: str, where: str | None = None) -> dict[str, tuple[float, float]]:
    where = where or d.name(key)
    raw = doc.get(key) or {}
    if not isinstance(raw, Mapping):
        raise ConfigError(f'{where} = {raw!r}: expected a mapping of parameter: [min, max]')
    ranges = {}
    for name, v in raw.items():
        if name not in _FIELDS and name not in _RELATIVE:
            raise ConfigError(f'{where}.{name}: unknown parameter; expected a PlantParams field '
                              f'or {sorted(_RELATIVE)}')
        if (not isinstance(v, list) or len(v) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                               and math.isfinite(x) for x in v)):
            raise ConfigError(f'{where}.{name} = {v!r}: expected [min, max] (two finite numbers)')
        if v[0] > v[1]:
            raise ConfigError(f'{where}.{name} = {v!r}: min {v[0]} > max {v[1]}')
        ranges[str(name)] = (float(v[0]), float(v[1]))
    return ranges


def load_montecarlo_config(path: str | Path | None = None) -> MonteCarloConfig:
    """Load ``path`` (default ``config/montecarlo.yaml`` through :func:`pneuservo_sim.files.find_config`)."""
    p = Path(path) if path is not None else find_config('montecarlo.yaml')
    if p is None:
        raise ConfigError('montecarlo.yaml: not found (set PNEUSERVO_ROOT or install pneuservo_sim)')
    return parse_montecarlo_config(dict(Document.load(p, ConfigError).data), str(p))


class Sampler:
    """Sample ``i`` of a run: the box of ``uset`` (a case's uncertainty set) and the ranges of
    ``config`` (with ``pressure``, its pressure ranges too), seeded by ``seed``. :attr:`names`
    lists the dimensions in coordinate order."""

    def __init__(self, uset: UncertaintySet, config: MonteCarloConfig, seed: int = 0, *,
                 pressure: bool = False) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ConfigError(f'seed {seed!r}: expected an integer >= 0')
        self.uset, self.config, self.seed = uset, config, int(seed)
        box = dict(uset.bounds)
        box.update(config.ranges)
        self._plant_dims = len(box)
        self._valve_dim = 1 if len(config.valve_models) > 1 else 0
        if pressure:
            box.update(config.pressure_ranges)
        self.names = tuple(box)
        self.lo = np.array([box[k][0] for k in self.names])
        self.hi = np.array([box[k][1] for k in self.names])
        self.log = np.array([k == 'load_mass' for k in self.names])
        self.dims = len(self.names) + self._valve_dim

    def unit(self, start: int, count: int) -> np.ndarray:
        """Coordinates in [0, 1) of samples ``start .. start + count - 1``, shape ``(count, dims)``:
        the plant's (and the valve model's) from one sequence, the transducers' from another, so a
        pressure run has the plants of the position-only run sample for sample."""
        if start < 0 or count < 0:
            raise ConfigError(f'samples {start}..{start + count}: expected start >= 0 and count >= 0')
        if count == 0:
            return np.empty((0, self.dims))
        plant = self._plant_dims + self._valve_dim
        parts = [self._sequence(plant, 0, start, count)]
        if self.dims > plant:
            parts.append(self._sequence(self.dims - plant, 3, start, count))
        return np.hstack(parts)

    def _sequence(self, dims: int, stream: int, start: int, count: int) -> np.ndarray:
        from scipy.stats import qmc  # here: the driver imports this module, the workers draw
        if self.config.sampler == 'sobol':
            s = qmc.Sobol(dims, scramble=True, seed=np.random.default_rng([self.seed, stream]))
            if start:
                s.fast_forward(start)
            with warnings.catch_warnings():     # balance over powers of 2: a run's total, not a chunk's
                warnings.simplefilter('ignore', UserWarning)
                return s.random(count)
        out = []
        for b in range(start // LHS_BLOCK, (start + count - 1) // LHS_BLOCK + 1):
            seq = [self.seed, 1, b] if stream == 0 else [self.seed, 1, b, stream]
            block = qmc.LatinHypercube(dims, seed=np.random.default_rng(seq)).random(LHS_BLOCK)
            lo, hi = max(start, b * LHS_BLOCK) - b * LHS_BLOCK, min(start + count, (b + 1) * LHS_BLOCK) - b * LHS_BLOCK
            out.append(block[lo:hi])
        return np.concatenate(out)

    def values(self, start: int, count: int, unit: np.ndarray | None = None) -> tuple[np.ndarray, list[str]]:
        """The physical values ``(count, len(names))`` and the valve model of each sample, from
        ``unit`` if given (what :meth:`unit` returns for these samples, drawn elsewhere)."""
        u = self.unit(start, count) if unit is None else self._checked_unit(unit, count)
        n, v_dim = self._plant_dims, self._valve_dim
        x = np.hstack([u[:, :n], u[:, n + v_dim:]])
        lo_t, hi_t = self.lo.copy(), self.hi.copy()
        lo_t[self.log], hi_t[self.log] = np.log(self.lo[self.log]), np.log(self.hi[self.log])
        v = lo_t + x * (hi_t - lo_t)
        v[:, self.log] = np.exp(v[:, self.log])
        v = np.clip(v, self.lo, self.hi)
        models = list(self.config.valve_models)
        if len(models) > 1:
            pick = np.minimum((u[:, n] * len(models)).astype(int), len(models) - 1)
            return v, [models[k] for k in pick]
        return v, models * count

    def _checked_unit(self, unit: np.ndarray, count: int) -> np.ndarray:
        u = np.asarray(unit, dtype=float)
        if u.shape != (count, self.dims):
            raise ConfigError(f'unit coordinates of shape {u.shape}: expected ({count}, {self.dims})')
        return u

    def params(self, start: int, count: int) -> list[PlantParams]:
        """The plants of samples ``start .. start + count - 1``."""
        return self.draw(start, count)[2]

    def draw(self, start: int, count: int,
             unit: np.ndarray | None = None) -> tuple[np.ndarray, list[str], list[PlantParams]]:
        """:meth:`values` and :meth:`params` of samples ``start .. start + count - 1`` at once
        (``unit``: as for :meth:`values`)."""
        v, models = self.values(start, count, unit)
        nominal = self.uset.nominal
        out = []
        for j, (row, model) in enumerate(zip(v, models)):
            kw: dict[str, Any] = {}
            for name, val in zip(self.names, row):
                if name in _RELATIVE:
                    kw[_RELATIVE[name]] = getattr(nominal, _RELATIVE[name]) * (1.0 + float(val))
                else:
                    kw[name] = float(val)
            if 'static_friction' in kw:
                kw['static_friction'] = max(kw['static_friction'], kw.get('coulomb_friction', nominal.coulomb_friction))
            seed = int(np.random.default_rng([self.seed, 2, start + j]).integers(0, 2 ** 62))
            out.append(nominal.replace(valve_model=model, friction_model=self.config.friction_model,
                                       sensor_seed=seed, **kw))
        return v, models, out

    def indices(self, n: int, chunk: int) -> Sequence[tuple[int, int]]:
        """``(start, count)`` of the chunks of a run of ``n`` samples."""
        if n < 1 or chunk < 1:
            raise ConfigError(f'samples {n!r}, chunk {chunk!r}: expected integers >= 1')
        return [(s, min(chunk, n - s)) for s in range(0, n, chunk)]
