"""Plant configuration files (``config/plant.yaml``): the nominal parameters of Table 1, the ranges
of the uncertain ones, named parameter sets over them and the design cases' uncertainty sets, read
and checked through :class:`~pneuservo_sim.document.Document`.
"""
from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .document import Document
from .errors import ConfigError, ParameterError
from .params import _UNCERTAIN, DEFAULT_PARAMETER_SET, ParamRange, PlantParams, _check_range, _number

__all__ = ['UncertaintySpec', 'PlantConfig', 'default_config_path', 'load_plant_config']


@dataclass(frozen=True, slots=True)
class UncertaintySpec:
    """One named uncertainty set: the load-mass interval and how many masses the grid uses."""

    name: str
    load_mass: tuple[float, float]
    n_masses: int


@dataclass(frozen=True, slots=True)
class PlantConfig:
    """A loaded ``plant.yaml``: nominal parameters, ranges of the uncertain ones, named sets.

    ``ranges`` are those of the selected parameter set ``parameter_set`` (a named reading of
    Table 1, see ``parameter_sets:`` in plant.yaml); ``parameter_sets`` holds the ranges of every
    named set, so :meth:`with_set` can switch without reloading. ``sets`` are the load-mass
    ranges of the design cases (``small``, ``wide``).
    """

    nominal: PlantParams
    ranges: Mapping[str, ParamRange]
    sets: Mapping[str, UncertaintySpec] = field(default_factory=dict)
    source: str = '<defaults>'
    parameter_set: str = DEFAULT_PARAMETER_SET
    parameter_sets: Mapping[str, Mapping[str, ParamRange]] = field(default_factory=dict)

    def uncertainty(self, name: str) -> UncertaintySpec:
        """Return the named set, or raise :class:`ParameterError` naming the known ones."""
        try:
            return self.sets[name]
        except KeyError:
            raise ParameterError(f'uncertainty set {name!r} is not defined; known: {sorted(self.sets)}') from None

    def with_set(self, name: str | None) -> PlantConfig:
        """The same configuration with the ranges of parameter set ``name`` (``None``: unchanged).

        Raises
        ------
        ParameterError
            If ``name`` is not one of :attr:`parameter_sets`.
        """
        if name is None or name == self.parameter_set:
            return self
        if name not in self.parameter_sets:
            raise ParameterError(f'parameter set {name!r} is not defined in {self.source}; '
                                 f'expected one of {sorted(self.parameter_sets)}')
        return dataclasses.replace(self, ranges=self.parameter_sets[name], parameter_set=name)


def default_config_path() -> Path:
    """Locate ``plant.yaml``: ``$PNEUSERVO_PLANT_CONFIG``, else :func:`pneuservo_sim.files.find_config`."""
    env = os.environ.get('PNEUSERVO_PLANT_CONFIG')
    if env:
        return Path(env)
    from .files import find_config
    found = find_config('plant.yaml')
    if found is None:
        raise ConfigError('plant.yaml not found (no $PNEUSERVO_ROOT/config, no share/pneuservo_sim/config): set '
                          'PNEUSERVO_PLANT_CONFIG or pass a path')
    return found


def _parse_range(key: str, spec: Mapping[str, Any]) -> ParamRange:
    extra = sorted(set(spec) - {'nominal', 'min', 'max'})
    if extra or 'nominal' not in spec:
        raise ParameterError(f'{key}: an uncertain parameter is {{nominal, min, max}}; got keys {sorted(spec)}')
    nom = _number(f'{key}.nominal', spec['nominal'])
    lo = _number(f'{key}.min', spec.get('min', nom))
    hi = _number(f'{key}.max', spec.get('max', nom))
    return _range(key, key, nom, lo, hi)


def _range(where: str, key: str, nom: float, lo: float, hi: float, nominal: PlantParams | None = None,
           label: str = 'nominal') -> ParamRange:
    """``[lo, hi]`` around ``nom`` for parameter ``key``, each end in the parameter's own range (and,
    given ``nominal``, valid together with the other nominal values)."""
    if lo > hi:
        raise ParameterError(f'{where}: min {lo!r} > max {hi!r}')
    if not lo <= nom <= hi:
        raise ParameterError(f'{where}: {label} {nom!r} is outside [min, max] = [{lo!r}, {hi!r}]')
    for end, v in (('min', lo), ('max', hi)):
        try:
            _check_range(key, v)
            if nominal is not None:
                nominal.replace(**{key: v})
        except ParameterError as exc:
            raise ParameterError(f'{where}.{end}: {exc}') from None
    return ParamRange(nom, lo, hi)


def _parse_parameter_sets(doc: Mapping[str, Any], base: Mapping[str, ParamRange],
                          nominal: PlantParams) -> dict[str, dict[str, ParamRange]]:
    """``parameter_sets:``: each a mapping ``{parameter: {min, max}}`` over the base ranges."""
    raw = doc.get('parameter_sets') or {}
    if not isinstance(raw, Mapping):
        raise ParameterError(f'parameter_sets: expected a mapping {{name: {{parameter: {{min, max}}}}}}, got {raw!r}')
    out = {DEFAULT_PARAMETER_SET: dict(base)}
    for name, spec in raw.items():
        if not isinstance(name, str) or not name:
            raise ParameterError(f'parameter_sets: a set name must be a non-empty string, got {name!r}')
        spec = spec or {}
        if not isinstance(spec, Mapping):
            raise ParameterError(f'parameter_sets.{name}: expected {{parameter: {{min, max}}}}, got {spec!r}')
        ranges = dict(base)
        for key, r in spec.items():
            where = f'parameter_sets.{name}.{key}'
            if key not in _UNCERTAIN:
                raise ParameterError(f'{where}: only {list(_UNCERTAIN)} have ranges')
            if not isinstance(r, Mapping) or not r or set(r) - {'min', 'max'}:
                raise ParameterError(f'{where}: expected {{min: value, max: value}} (either or both), got {r!r}')
            nom = getattr(nominal, key)
            lo = _number(f'{where}.min', r.get('min', base[key].min))
            hi = _number(f'{where}.max', r.get('max', base[key].max))
            ranges[key] = _range(where, key, nom, lo, hi, nominal, 'the nominal')
        out[name] = ranges
    return out


def load_plant_config(path: str | os.PathLike[str] | None = None,
                      overrides: Mapping[str, Any] | None = None,
                      parameter_set: str | None = None) -> PlantConfig:
    """Load and validate a plant configuration.

    Parameters
    ----------
    path
        YAML file with ``parameters:`` and optional ``uncertainty_sets:``; default
        :func:`default_config_path`.
    overrides
        ``{name: value}`` replacing nominal values (and ``{nominal, min, max}`` replacing ranges).
    parameter_set
        Name of the parameter set whose ranges :attr:`PlantConfig.ranges` holds; default the
        file's ``parameter_set:``, else :data:`DEFAULT_PARAMETER_SET` (the ranges of
        ``parameters:`` as given).

    Returns
    -------
    PlantConfig

    Raises
    ------
    ConfigError
        Missing/unreadable file or wrong top-level structure.
    ParameterError
        Unknown key, wrong type, out-of-range value, ``min > max``.
    """
    p = Path(path) if path is not None else default_config_path()
    d = Document.load(p, ConfigError)
    if not isinstance(d.data.get('parameters'), dict):
        raise ConfigError(f'plant config {str(p)!r}: expected a mapping with a "parameters:" mapping')
    d.check_keys(('parameters', 'uncertainty_sets', 'parameter_set', 'parameter_sets'))
    doc = d.data
    raw = dict(doc['parameters'])
    raw.update(overrides or {})
    known = {f.name for f in dataclasses.fields(PlantParams)}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise ParameterError(f'unknown plant parameter(s) {unknown}; known: {sorted(known)}')
    values: dict[str, Any] = {}
    ranges: dict[str, ParamRange] = {}
    for key, val in raw.items():
        if isinstance(val, dict):
            if key not in _UNCERTAIN:
                raise ParameterError(f'{key}: only {list(_UNCERTAIN)} may be given as a range')
            ranges[key] = _parse_range(key, val)
            values[key] = ranges[key].nominal
        else:
            values[key] = val
    nominal = PlantParams(**values)
    for key in _UNCERTAIN:
        ranges.setdefault(key, ParamRange(getattr(nominal, key), getattr(nominal, key), getattr(nominal, key)))
    sets: dict[str, UncertaintySpec] = {}
    for name, spec in (doc.get('uncertainty_sets') or {}).items():
        if not isinstance(spec, dict) or set(spec) - {'load_mass', 'n_masses'} or 'load_mass' not in spec:
            raise ParameterError(f'uncertainty_sets.{name}: expected {{load_mass: [min, max], n_masses: N}}, got {spec!r}')
        lm = spec['load_mass']
        if not isinstance(lm, list) or len(lm) != 2:
            raise ParameterError(f'uncertainty_sets.{name}.load_mass: expected [min, max], got {lm!r}')
        lo = _number(f'uncertainty_sets.{name}.load_mass[0]', lm[0])
        hi = _number(f'uncertainty_sets.{name}.load_mass[1]', lm[1])
        if not 0 < lo <= hi:
            raise ParameterError(f'uncertainty_sets.{name}.load_mass: need 0 < min <= max, got {lm!r}')
        n = _number(f'uncertainty_sets.{name}.n_masses', spec.get('n_masses', 5), integer=True)
        if n < 2:
            raise ParameterError(f'uncertainty_sets.{name}.n_masses: {n!r} must be >= 2')
        sets[name] = UncertaintySpec(name, (lo, hi), int(n))
    psets = _parse_parameter_sets(doc, ranges, nominal)
    chosen = doc.get('parameter_set', DEFAULT_PARAMETER_SET) if parameter_set is None else parameter_set
    base = PlantConfig(nominal, ranges, sets, str(p), DEFAULT_PARAMETER_SET, psets)
    if not isinstance(chosen, str):
        raise ParameterError(f'parameter_set: expected a set name, one of {sorted(psets)}; got {chosen!r}')
    return base.with_set(chosen)
