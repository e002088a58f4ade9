"""Validated YAML documents: the one way every configuration file of the project is read.

Plant configs, design configs, scenarios, controller files and the mapping parameters of the
nodes all come through :func:`~pneuservo_sim.yamlio.parse_yaml` (YAML 1.2 numbers: ``6e5`` is a
float) and are checked with :class:`Document` and :func:`check_number`, so a bad value always
reads ``<file>: <key.path>: expected <what>, got <value>`` and raises the loader's own error type
(a :class:`ValueError` subclass).
"""
from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from typing import Any

from .errors import ConfigError
from .yamlio import load_yaml

__all__ = ['Document', 'check_number', 'REQUIRED']


class _Required:
    def __repr__(self) -> str:
        return 'REQUIRED'


REQUIRED: Any = _Required()


def _interval(lo: float, hi: float, lo_open: bool) -> str:
    return f'{"(" if lo_open else "["}{lo:g}, {hi:g}]'


def check_number(where: str, value: Any, lo: float = -math.inf, hi: float = math.inf, *, lo_open: bool = False,
                 integer: bool = False, error: type[ValueError] = ConfigError) -> Any:
    """``value`` as a float (an int if ``integer``) in ``[lo, hi]`` (``(lo, hi]`` if ``lo_open``);
    ``error`` naming ``where``, the value and what was expected otherwise. Bools and strings are
    refused, integers are accepted for floats."""
    kind = 'an integer' if integer else 'a finite number'
    bounded = math.isfinite(lo) or math.isfinite(hi)
    what = kind + (f' in {_interval(lo, hi, lo_open)}' if bounded else '')
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not float(value).is_integer()):
        raise error(f'{where}: expected {what}, got {value!r} ({type(value).__name__})')
    if not math.isfinite(value):
        raise error(f'{where}: expected {what}, got {value!r}')
    if not ((value > lo if lo_open else value >= lo) and value <= hi):
        raise error(f'{where}: {value!r} is outside {_interval(lo, hi, lo_open)}')
    return int(value) if integer else float(value)


class Document:
    """A mapping being validated; every getter names ``where.key``, the value and what was expected.

    Parameters
    ----------
    data
        The parsed mapping (``None`` is an empty one).
    where
        How to name it in messages: a file, ``file: key.path``, a parameter.
    error
        The exception raised (the loader's own, e.g. :class:`~pneuservo_sim.loop.errors.ScenarioError`).
    """

    def __init__(self, data: Any, where: str, error: type[ValueError] = ConfigError) -> None:
        if data is None:
            data = {}
        if not isinstance(data, Mapping):
            raise error(f'{where}: expected a mapping, got {data!r}')
        self.data: Mapping[str, Any] = data
        self.where = where
        self.error = error

    @classmethod
    def load(cls, path: str | os.PathLike[str], error: type[ValueError] = ConfigError) -> Document:
        """Read ``path`` (YAML 1.2 numbers) as a mapping; ``error`` if missing, malformed or not a mapping."""
        try:
            doc = load_yaml(path)
        except ConfigError as exc:
            raise error(str(exc)) from None
        if not isinstance(doc, Mapping):
            raise error(f'{path}: expected a mapping, got {type(doc).__name__}')
        return cls(doc, str(path), error)

    def name(self, key: str) -> str:
        """``where.key`` (``where: key`` for a file)."""
        sep = ': ' if self.where.endswith(('.yaml', '.yml')) else '.'
        return f'{self.where}{sep}{key}'

    def check_keys(self, allowed: Iterable[str], required: Iterable[str] = ()) -> None:
        """Refuse keys outside ``allowed`` and missing ``required`` ones, naming them."""
        allowed = set(allowed)
        unknown = sorted(set(self.data) - allowed)
        if unknown:
            raise self.error(f'{self.where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}')
        for key in required:
            if key not in self.data:
                raise self.error(f'{self.where}: missing key {key!r}')

    def get(self, key: str, default: Any = REQUIRED) -> Any:
        """The raw value of ``key`` (``default`` if absent; an error if absent and required)."""
        if key in self.data:
            return self.data[key]
        if default is REQUIRED:
            raise self.error(f'{self.where}: missing key {key!r}')
        return default

    def number(self, key: str, lo: float = -math.inf, hi: float = math.inf, default: Any = REQUIRED, *,
               lo_open: bool = False) -> float:
        """A finite number in ``[lo, hi]`` (see :func:`check_number`)."""
        return check_number(self.name(key), self.get(key, default), lo, hi, lo_open=lo_open, error=self.error)

    def integer(self, key: str, lo: float = -math.inf, hi: float = math.inf, default: Any = REQUIRED) -> int:
        """An integer in ``[lo, hi]``."""
        return check_number(self.name(key), self.get(key, default), lo, hi, integer=True, error=self.error)

    def positive_range(self, key: str, default: Any = REQUIRED) -> tuple[float, float]:
        """``[min, max]``: two finite numbers with ``0 < min < max``."""
        v = self.get(key, default)
        if (not isinstance(v, (list, tuple)) or len(v) != 2
                or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
                or not 0 < v[0] < v[1]):
            raise self.error(f'{self.name(key)} = {v!r}: expected [min, max] with 0 < min < max')
        return float(v[0]), float(v[1])

    def choice(self, key: str, choices: Iterable[str], default: Any = REQUIRED) -> str:
        """One of ``choices``."""
        choices = tuple(choices)
        v = self.get(key, default)
        if v not in choices:
            raise self.error(f'{self.name(key)}: {v!r} is not one of {", ".join(map(str, choices))}')
        return v

    def mapping(self, key: str, default: Any = None) -> Document:
        """A nested mapping (absent or ``null``: empty) as a :class:`Document`."""
        return Document(self.get(key, default), self.name(key), self.error)
