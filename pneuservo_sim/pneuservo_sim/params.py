"""Plant parameters: a typed, immutable record loaded from ``config/plant.yaml`` and validated.

Every uncertain parameter carries its range (Table 1 of the seed paper); the record itself holds
the values of one plant, so one uncertainty corner is just another :class:`PlantParams`.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from .document import check_number
from .errors import ParameterError

__all__ = ['PlantParams', 'ParamRange', 'VALVE_MODELS', 'FRICTION_MODELS', 'DEFAULT_PARAMETER_SET']

VALVE_MODELS = ('linear', 'orifice')
# smooth: sign(v) regularised as tanh(v / friction_smoothing_velocity), a piston creeps under any
# force; stick: Karnopp's stick/slip switching model, a piston stays still below the breakaway
FRICTION_MODELS = ('stick', 'smooth')
_CHOICES = {'valve_model': VALVE_MODELS, 'friction_model': FRICTION_MODELS}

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
    friction_model: str = 'stick'
    stick_velocity: float = _p(1.0e-4)
    sensor_noise_std: float = _p(0.0, lo_incl=True)
    sensor_quantisation: float = _p(0.0, lo_incl=True)
    sensor_seed: int = _p(0, 0.0, 2.0 ** 63, lo_incl=True, integer=True)
    pressure_full_scale: float = _p(1.0e6)
    pressure_noise_std: float = _p(0.0, lo_incl=True)
    pressure_quantisation: float = _p(0.0, lo_incl=True)
    pressure_bandwidth: float = _p(0.0, lo_incl=True)
    pressure_gain_a: float = _p(1.0)
    pressure_gain_b: float = _p(1.0)
    pressure_offset_a: float = _p(0.0, -math.inf)
    pressure_offset_b: float = _p(0.0, -math.inf)

    def __post_init__(self) -> None:
        for name, lo, hi, lo_incl, integer in _NUMERIC:
            value = getattr(self, name)
            if integer or type(value) is not float or not math.isfinite(value):
                value = _number(name, value, integer=integer)      # refuses, or converts an int
                object.__setattr__(self, name, value)
            if not ((value >= lo if lo_incl else value > lo) and value <= hi):
                _check_range(name, value)                          # raises, naming the range
        for key, choices in _CHOICES.items():
            if getattr(self, key) not in choices:
                raise ParameterError(f'{key}: {getattr(self, key)!r} is not one of {choices}')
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
    def half_stroke(self) -> float:
        """Distance from mid-stroke to either end stop (m)."""
        return self.stroke / 2.0

    @property
    def holding_force(self) -> float:
        """Largest load the cylinder can hold, :math:`A_P (P_s - P_{atm})` (N): one chamber at
        supply, the other exhausted to atmosphere."""
        return self.piston_area * (self.supply_pressure - self.atmospheric_pressure)

    def replace(self, **changes: Any) -> PlantParams:
        """Return a copy with ``changes`` applied (validated like the original).

        Raises
        ------
        ParameterError
            If a key is unknown or a value is invalid.
        """
        unknown = sorted(set(changes) - self.__dataclass_fields__.keys())
        if unknown:
            raise ParameterError(f'unknown plant parameter(s) {unknown}; known: '
                                 f'{sorted(f.name for f in dataclasses.fields(self))}')
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """Plain ``{name: value}`` mapping."""
        return dataclasses.asdict(self)


# (name, lo, hi, lo_incl, integer) of every numeric field, in field order: read once, since
# validation runs for every plant of a sample
_NUMERIC = tuple((f.name, *f.metadata['range']) for f in dataclasses.fields(PlantParams) if f.name not in _CHOICES)


