"""Plant parameters: a typed, immutable record loaded from ``config/plant.yaml`` and validated.

Every uncertain parameter carries its range (Table 1 of the seed paper); the record itself holds
the values of one plant, so one uncertainty corner is just another :class:`PlantParams`.
"""
from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from .document import Document, check_number
from .errors import ConfigError, ParameterError

__all__ = ['PlantParams', 'ParamRange', 'UncertaintySpec', 'PlantConfig', 'load_plant_config',
           'default_config_path', 'VALVE_MODELS', 'DEFAULT_PARAMETER_SET']

VALVE_MODELS = ('linear', 'orifice')

# The reading of Table 1 that reproduces the paper: only the values it prints (see plant.yaml).
DEFAULT_PARAMETER_SET = 'printed'

_UNCERTAIN = ('volume_mid', 'chamber_pressure', 'load_mass', 'viscous_friction', 'valve_gain')


def _number(key: str, value: Any, *, integer: bool = False) -> float:
    """A YAML scalar as float (or int), refusing strings, bools and non-finite values."""
    return check_number(key, value, integer=integer, error=ParameterError)


def _p(default: float, lo: float = 0.0, hi: float = math.inf, *, lo_incl: bool = False,
       integer: bool = False) -> Any:
    """A numeric parameter field: its default and the allowed interval (``lo`` excluded unless ``lo_incl``)."""
    return field(default=default, metadata={'range': (lo, hi, lo_incl, integer)})


def _spec(key: str) -> tuple[float, float, bool, bool]:
    return PlantParams.__dataclass_fields__[key].metadata['range']


def _check_range(key: str, value: float) -> None:
    lo, hi, lo_incl, _ = _spec(key)
    ok_lo = value >= lo if lo_incl else value > lo
    if not (ok_lo and value <= hi):
        bracket = '[' if lo_incl else '('
        raise ParameterError(f'{key}: {value!r} is outside the allowed range {bracket}{lo:g}, {hi:g}]')


@dataclass(frozen=True, slots=True)
class ParamRange:
    """Range of one uncertain parameter: ``min <= nominal <= max``."""

    nominal: float
    min: float
    max: float


@dataclass(frozen=True, slots=True)
class PlantParams:
    """Parameters of one plant, SI units (see ``config/plant.yaml`` for the meaning of each)."""

    piston_area: float = _p(0.005)
    piston_diameter: float = _p(0.080)
    stroke: float = _p(0.050)
    air_density: float = _p(1.185)
    gas_constant: float = _p(287.0)
    temperature: float = _p(293.15)
    polytropic_exponent: float = _p(1.4, 1.0, 1.67, lo_incl=True)
    volume_mid: float = _p(2.5e-4)
    chamber_pressure: float = _p(3.0e5)
    load_mass: float = _p(1.0)
    viscous_friction: float = _p(60.0, lo_incl=True)
    valve_gain: float = _p(3.4e-3)
    supply_pressure: float = _p(6.0e5)
    atmospheric_pressure: float = _p(1.01325e5)
    sensor_gain: float = _p(400.0)
    valve_limit: float = _p(10.0)
    valve_model: str = 'linear'
    valve_time_constant: float = _p(0.0, 0.0, 1.0, lo_incl=True)
    critical_pressure_ratio: float = _p(0.3, 0.0, 1.0, lo_incl=True)
    laminar_pressure_ratio: float = _p(0.995, 0.0, 1.0)
    valve_leakage: float = _p(0.0, 0.0, 1.0, lo_incl=True)
    coulomb_friction: float = _p(0.0, lo_incl=True)
    static_friction: float = _p(0.0, lo_incl=True)
    stribeck_velocity: float = _p(0.01)
    friction_smoothing_velocity: float = _p(0.001)
    sensor_noise_std: float = _p(0.0, lo_incl=True)
    sensor_quantisation: float = _p(0.0, lo_incl=True)
    sensor_seed: int = _p(0, 0.0, 2.0 ** 63, lo_incl=True, integer=True)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name == 'valve_model':
                continue
            value = _number(f.name, getattr(self, f.name), integer=_spec(f.name)[3])
            _check_range(f.name, value)
            object.__setattr__(self, f.name, value)
        if self.valve_model not in VALVE_MODELS:
            raise ParameterError(f'valve_model: {self.valve_model!r} is not one of {VALVE_MODELS}')
        swept = self.piston_area * self.stroke / 2.0
        if self.volume_mid <= swept:
            raise ParameterError(
                f'volume_mid: {self.volume_mid!r} m^3 must exceed the half-stroke swept volume '
                f'piston_area*stroke/2 = {swept:g} m^3, or a chamber volume reaches zero at an end stop')
        if self.atmospheric_pressure >= self.supply_pressure:
            raise ParameterError(f'supply_pressure: {self.supply_pressure!r} Pa must exceed '
                                 f'atmospheric_pressure = {self.atmospheric_pressure!r} Pa')
        if not self.atmospheric_pressure < self.chamber_pressure < self.supply_pressure:
            raise ParameterError(f'chamber_pressure: {self.chamber_pressure!r} Pa must lie between '
                                 f'atmospheric ({self.atmospheric_pressure:g}) and supply '
                                 f'({self.supply_pressure:g}) pressure')
        if self.laminar_pressure_ratio <= self.critical_pressure_ratio:
            raise ParameterError(f'laminar_pressure_ratio: {self.laminar_pressure_ratio!r} must exceed '
                                 f'critical_pressure_ratio = {self.critical_pressure_ratio!r}')
        if self.static_friction and self.static_friction < self.coulomb_friction:
            raise ParameterError(f'static_friction: {self.static_friction!r} N must be 0 (off) or >= '
                                 f'coulomb_friction = {self.coulomb_friction!r} N')

    @property
    def dead_volume(self) -> float:
        """Volume left in a chamber at its end stop, ``V_o - A_P*stroke/2`` (m^3)."""
        return self.volume_mid - self.piston_area * self.stroke / 2.0

    @property
    def half_stroke(self) -> float:
        """Distance from mid-stroke to either end stop (m)."""
        return self.stroke / 2.0

    @property
    def holding_force(self) -> float:
        """Largest load the cylinder can hold, :math:`A_P (P_s - P_{atm})` (N): one chamber at
        supply, the other exhausted to atmosphere."""
        return self.piston_area * (self.supply_pressure - self.atmospheric_pressure)

    def replace(self, **changes: Any) -> 'PlantParams':
        """Return a copy with ``changes`` applied (validated like the original).

        Raises
        ------
        ParameterError
            If a key is unknown or a value is invalid.
        """
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ParameterError(f'unknown plant parameter(s) {unknown}; known: '
                                 f'{sorted(f.name for f in dataclasses.fields(self))}')
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """Plain ``{name: value}`` mapping."""
        return dataclasses.asdict(self)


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

    def with_set(self, name: str | None) -> 'PlantConfig':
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
    if lo > hi:
        raise ParameterError(f'{key}: min {lo!r} > max {hi!r}')
    if not lo <= nom <= hi:
        raise ParameterError(f'{key}: nominal {nom!r} is outside [min, max] = [{lo!r}, {hi!r}]')
    for label, v in (('min', lo), ('max', hi)):
        try:
            _check_range(key, v)
        except ParameterError as exc:
            raise ParameterError(f'{key}.{label}: {exc}') from None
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
            if lo > hi:
                raise ParameterError(f'{where}: min {lo!r} > max {hi!r}')
            if not lo <= nom <= hi:
                raise ParameterError(f'{where}: the nominal {nom!r} is outside [min, max] = [{lo!r}, {hi!r}]')
            for label, v in (('min', lo), ('max', hi)):
                try:
                    _check_range(key, v)
                    nominal.replace(**{key: v})
                except ParameterError as exc:
                    raise ParameterError(f'{where}.{label}: {exc}') from None
            ranges[key] = ParamRange(nom, lo, hi)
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
