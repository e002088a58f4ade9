"""Time profiles for setpoints and load forces: piecewise-constant steps, pulses, ramps, sines.

A profile is a callable ``t -> value``; :func:`profile_from_dict` builds one from YAML-like data.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping

from .errors import ParameterError

__all__ = ['Profile', 'Steps', 'Pulse', 'Sine', 'Ramp', 'profile_from_dict']

Profile = Callable[[float], float]


def _num(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ParameterError(f'{where}: expected a finite number, got {v!r}')
    return float(v)


@dataclass(frozen=True)
class Steps:
    """Piecewise constant: ``initial`` until ``times[0]``, then ``values[i]`` from ``times[i]``."""

    times: tuple[float, ...]
    values: tuple[float, ...]
    initial: float = 0.0

    def __post_init__(self) -> None:
        if len(self.times) != len(self.values):
            raise ParameterError(f'steps: {len(self.times)} times but {len(self.values)} values')
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ParameterError(f'steps: times {list(self.times)} must be strictly increasing')

    def __call__(self, t: float) -> float:
        v = self.initial
        for ti, vi in zip(self.times, self.values):
            if t + 1e-12 >= ti:
                v = vi
            else:
                break
        return v


@dataclass(frozen=True)
class Pulse:
    """``amplitude`` for ``start <= t < start + width``, else ``offset``."""

    start: float
    width: float
    amplitude: float
    offset: float = 0.0

    def __call__(self, t: float) -> float:
        return self.amplitude if self.start <= t + 1e-12 < self.start + self.width else self.offset


@dataclass(frozen=True)
class Sine:
    """``offset + amplitude * sin(2 pi frequency (t - start))`` for ``t >= start``."""

    amplitude: float
    frequency: float
    offset: float = 0.0
    start: float = 0.0

    def __call__(self, t: float) -> float:
        if t < self.start:
            return self.offset
        return self.offset + self.amplitude * math.sin(2 * math.pi * self.frequency * (t - self.start))


@dataclass(frozen=True)
class Ramp:
    """From ``initial`` at ``start`` with ``slope`` per second until ``final`` is reached."""

    start: float
    slope: float
    initial: float = 0.0
    final: float = 0.0

    def __call__(self, t: float) -> float:
        if t <= self.start:
            return self.initial
        v = self.initial + self.slope * (t - self.start)
        return min(v, self.final) if self.slope >= 0 else max(v, self.final)


def profile_from_dict(d: Mapping[str, Any], where: str = 'profile') -> Profile:
    """Build a profile: ``{type: steps, times: [...], values: [...], initial: 0}``, ``{type: step,
    time, value, initial}``, ``{type: pulse, start, width, amplitude}``, ``{type: sine, ...}``,
    ``{type: ramp, ...}`` or ``{type: constant, value}``."""
    if not isinstance(d, Mapping) or 'type' not in d:
        raise ParameterError(f'{where}: expected a mapping with a "type", got {d!r}')
    kind = d['type']
    if kind not in ('constant', 'step', 'steps', 'pulse', 'sine', 'ramp'):
        raise ParameterError(f'{where}.type: {kind!r} is not one of constant, step, steps, pulse, sine, ramp')
    args = {k: v for k, v in d.items() if k != 'type'}
    try:
        if kind == 'constant':
            return Steps((), (), _num(f'{where}.value', args.get('value', 0.0)))
        if kind == 'step':
            return Steps((_num(f'{where}.time', args.get('time', 0.0)),), (_num(f'{where}.value', args['value']),),
                         _num(f'{where}.initial', args.get('initial', 0.0)))
        if kind == 'steps':
            return Steps(tuple(_num(f'{where}.times', x) for x in args['times']),
                         tuple(_num(f'{where}.values', x) for x in args['values']),
                         _num(f'{where}.initial', args.get('initial', 0.0)))
        cls = {'pulse': Pulse, 'sine': Sine, 'ramp': Ramp}[kind]
        return cls(**{k: _num(f'{where}.{k}', v) for k, v in args.items()})
    except KeyError as exc:
        raise ParameterError(f'{where}: type {kind!r} needs key {exc}; got {sorted(args)}') from None
    except TypeError as exc:
        raise ParameterError(f'{where}: bad keys for type {kind!r}: {exc}') from None


