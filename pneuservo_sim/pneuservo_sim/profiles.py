"""Time profiles for setpoints and load forces: steps, pulses, ramps, sines, chirps, seeded random
holds and timed sequences of these.

A profile is a pure callable ``t -> value`` (the same ``t`` always gives the same value, which the
lockstep ROS mode relies on); :func:`profile_from_dict` builds one from YAML-like data.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .document import check_number
from .errors import ParameterError

__all__ = ['Profile', 'Steps', 'Pulse', 'Sine', 'Ramp', 'Chirp', 'RandomHold', 'Sequence',
           'profile_from_dict', 'profile_range']

Profile = Callable[[float], float]
_KINDS = ('constant', 'step', 'steps', 'pulse', 'sine', 'ramp', 'chirp', 'random', 'sequence')


def _num(where: str, v: Any) -> float:
    return check_number(where, v, error=ParameterError)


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


@dataclass(frozen=True)
class Chirp:
    """Linear chirp from ``f0`` to ``f1`` Hz over ``duration`` s, starting at ``start``:

    .. math:: v(t) = o + A \\sin\\big(2\\pi (f_0 \\tau + (f_1 - f_0) \\tau^2 / (2 T))\\big),
              \\quad \\tau = t - t_0 \\in [0, T]

    and ``offset`` outside that window.
    """

    amplitude: float
    f0: float
    f1: float
    duration: float
    start: float = 0.0
    offset: float = 0.0

    def __post_init__(self) -> None:
        if self.duration <= 0:
            raise ParameterError(f'chirp.duration: expected > 0 s, got {self.duration!r}')

    def __call__(self, t: float) -> float:
        tau = t - self.start
        if tau < 0 or tau > self.duration:
            return self.offset
        phase = self.f0 * tau + (self.f1 - self.f0) * tau * tau / (2.0 * self.duration)
        return self.offset + self.amplitude * math.sin(2 * math.pi * phase)


class RandomHold:
    """Seeded random values, each held for ``hold`` s from ``start`` to ``start + duration``:
    value ``i`` is ``offset + std * N(0, 1)``, clipped to ``+/- limit`` when a limit is given.

    The values are drawn once from ``numpy.random.default_rng(seed)``, so the profile is a pure
    function of ``t``.
    """

    def __init__(self, std: float, hold: float, duration: float, seed: int = 0, start: float = 0.0,
                 offset: float = 0.0, limit: float = 0.0) -> None:
        if not hold > 0:
            raise ParameterError(f'random.hold: expected > 0 s, got {hold!r}')
        if not 0 < duration <= 1e5 * hold:
            raise ParameterError(f'random.duration: expected 0 < duration <= 1e5 * hold, got {duration!r}')
        self.hold, self.start, self.offset, self.duration = hold, start, offset, duration
        n = int(math.ceil(duration / hold))
        v = offset + std * np.random.default_rng(int(seed)).standard_normal(n)
        self._values = np.clip(v, -limit, limit) if limit > 0 else v

    def __call__(self, t: float) -> float:
        tau = t - self.start
        if tau < 0 or tau >= self.duration:
            return self.offset
        return float(self._values[min(int(tau / self.hold + 1e-9), len(self._values) - 1)])


@dataclass(frozen=True)
class Sequence:
    """Timed sequence: ``profiles[i]`` applies from ``times[i]`` (on the same absolute clock) until
    ``times[i + 1]``; before ``times[0]`` the value is ``initial``."""

    times: tuple[float, ...]
    profiles: tuple[Profile, ...]
    initial: float = 0.0

    def __post_init__(self) -> None:
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ParameterError(f'sequence: start times {list(self.times)} must be strictly increasing')

    def __call__(self, t: float) -> float:
        v = self.initial
        for ti, prof in zip(self.times, self.profiles):
            if t + 1e-12 >= ti:
                v = prof(t)
            else:
                break
        return v


def profile_range(profile: Profile, duration: float, dt: float = 1e-3) -> tuple[float, float]:
    """(min, max) of ``profile`` sampled every ``dt`` over ``[0, duration]``."""
    n = int(round(duration / dt)) + 1
    vals = [profile(k * dt) for k in range(n)]
    return min(vals), max(vals)


def profile_from_dict(d: Mapping[str, Any], where: str = 'profile') -> Profile:
    """Build a profile: ``{type: steps, times: [...], values: [...], initial: 0}``, ``{type: step,
    time, value, initial}``, ``{type: pulse, start, width, amplitude}``, ``{type: sine, ...}``,
    ``{type: ramp, ...}``, ``{type: chirp, amplitude, f0, f1, duration, start, offset}``,
    ``{type: random, std, hold, duration, seed, start, offset, limit}``,
    ``{type: sequence, segments: [{at: 0.0, profile: {...}}, ...], initial}`` or
    ``{type: constant, value}``."""
    if not isinstance(d, Mapping) or 'type' not in d:
        raise ParameterError(f'{where}: expected a mapping with a "type", got {d!r}')
    kind = d['type']
    if kind not in _KINDS:
        raise ParameterError(f'{where}.type: {kind!r} is not one of {", ".join(_KINDS)}')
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
        if kind == 'sequence':
            segs = args['segments']
            if not isinstance(segs, list) or not segs:
                raise ParameterError(f'{where}.segments: expected a non-empty list of {{at, profile}}, got {segs!r}')
            times, profs = [], []
            for i, seg in enumerate(segs):
                if not isinstance(seg, Mapping) or set(seg) != {'at', 'profile'}:
                    raise ParameterError(f'{where}.segments[{i}]: expected keys at, profile; got {seg!r}')
                times.append(_num(f'{where}.segments[{i}].at', seg['at']))
                profs.append(profile_from_dict(seg['profile'], f'{where}.segments[{i}].profile'))
            return Sequence(tuple(times), tuple(profs), _num(f'{where}.initial', args.get('initial', 0.0)))
        if kind == 'random':
            seed = args.get('seed', 0)
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise ParameterError(f'{where}.seed: expected an integer >= 0, got {seed!r}')
            return RandomHold(seed=seed, **{k: _num(f'{where}.{k}', v) for k, v in args.items() if k != 'seed'})
        cls = {'pulse': Pulse, 'sine': Sine, 'ramp': Ramp, 'chirp': Chirp}[kind]
        return cls(**{k: _num(f'{where}.{k}', v) for k, v in args.items()})
    except KeyError as exc:
        raise ParameterError(f'{where}: type {kind!r} needs key {exc}; got {sorted(args)}') from None
    except TypeError as exc:
        raise ParameterError(f'{where}: bad keys for type {kind!r}: {exc}') from None


