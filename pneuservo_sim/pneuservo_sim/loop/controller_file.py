"""Controller files: ``K`` and ``F`` as transfer functions plus the case and the sensor gain, and
(format version 2) an optional pressure feedback ``H``.

Version 1 (no ``version`` key) is the paper's position-only loop. Version 2 may add::

    version: 2
    pressure:
      signal: load_pressure        # p = P_a - P_b (Pa), the two chamber sensors' difference
      H: {num: [...], den: [...]}  # V/Pa: u = K e - H p

Version 3 may add the rest band (:mod:`.law_kernel`'s notes)::

    version: 3
    rest_band_m: 5.0e-5            # m: |e| <= delta drives nothing, so a stuck piston stays at rest

Every version-1 file loads unchanged as a version-2 law without ``H``, and every file of an
earlier version as a version-3 law with no rest band.
"""
from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..document import Document, check_number
from ..files import named_config
from .errors import ControllerConfigError

__all__ = ['TransferFunctionSpec', 'ControllerSpec', 'load_controller', 'controller_path', 'FORMAT_VERSIONS',
           'PRESSURE_SIGNALS']

CASES = ('small', 'wide')
FORMAT_VERSIONS = (1, 2, 3)
PRESSURE_SIGNALS = ('load_pressure',)     # P_a - P_b, Pa


@dataclass(frozen=True)
class TransferFunctionSpec:
    """Polynomial transfer function, coefficients in descending powers of s."""

    num: tuple[float, ...]
    den: tuple[float, ...]

    @property
    def order(self) -> int:
        return len(self.den) - 1

    def poles(self) -> np.ndarray:
        return np.roots(self.den) if len(self.den) > 1 else np.array([])

    def dc_gain(self) -> float:
        return self.num[-1] / self.den[-1] if self.den[-1] != 0 else math.inf

    def as_dict(self) -> dict[str, list[float]]:
        return {'num': list(self.num), 'den': list(self.den)}


def _poly(where: str, value: Any) -> tuple[float, ...]:
    if not isinstance(value, list) or not value:
        raise ControllerConfigError(f'{where}: expected a non-empty list of numbers, got {value!r}')
    out = []
    for i, c in enumerate(value):
        out.append(check_number(f'{where}[{i}]', c, error=ControllerConfigError))
    while len(out) > 1 and out[0] == 0.0:
        out.pop(0)
    return tuple(out)


def _tf(where: str, value: Any, *, allow_marginal: bool) -> TransferFunctionSpec:
    if not isinstance(value, dict) or set(value) != {'num', 'den'}:
        raise ControllerConfigError(f'{where}: expected {{num: [...], den: [...]}}, got {value!r}')
    num, den = _poly(f'{where}.num', value['num']), _poly(f'{where}.den', value['den'])
    if den == (0.0,):
        raise ControllerConfigError(f'{where}.den: the denominator is zero')
    if len(num) > len(den):
        raise ControllerConfigError(f'{where}: improper transfer function (numerator degree {len(num) - 1} > '
                                    f'denominator degree {len(den) - 1}); a causal law needs deg num <= deg den')
    tf = TransferFunctionSpec(num, den)
    poles = tf.poles()
    bad = [p for p in poles if p.real > 0 or (not allow_marginal and p.real >= 0)]
    if bad:
        raise ControllerConfigError(f'{where}: unstable poles {np.round(bad, 6).tolist()} '
                                    f'(expected Re(p) {"<=" if allow_marginal else "<"} 0)')
    return tf


@dataclass(frozen=True)
class ControllerSpec:
    """A two-degree-of-freedom controller: feedback ``K`` (V/V), prefilter ``F``, sensor gain K_P (V/m),
    and optionally the pressure feedback ``H`` (V/Pa) on the measured load pressure (version 2)."""

    case: str
    K: TransferFunctionSpec
    F: TransferFunctionSpec
    sensor_gain: float
    source: Mapping[str, Any] = field(default_factory=dict)
    path: str = '<memory>'
    extra: Mapping[str, Any] = field(default_factory=dict)
    H: TransferFunctionSpec | None = None
    version: int = 1
    rest_band_m: float = 0.0

    @property
    def name(self) -> str:
        return Path(self.path).stem

    @property
    def uses_pressure(self) -> bool:
        """Whether the law reads the chamber pressures (the node then subscribes to them)."""
        return self.H is not None


def controller_path(name_or_path: str) -> Path:
    """Resolve ``paper_small`` or a path to a controller YAML (repo ``config/controllers`` or share)."""
    found = named_config(name_or_path, 'controllers')
    if found is None:
        raise ControllerConfigError(f'controller {name_or_path!r}: no such file, and no '
                                    f'{name_or_path}.yaml in config/controllers')
    return found


def load_controller(path: str | os.PathLike[str]) -> ControllerSpec:
    """Load and validate a controller YAML (see ``config/controllers/paper_small.yaml``).

    Raises
    ------
    ControllerConfigError
        Missing file, bad YAML, missing/unknown keys, non-finite coefficients, an improper ``K``
        or ``F``, poles in the open right half plane (``K``) or on/right of the jw axis (``F``).
    """
    p = controller_path(str(path))
    d = Document.load(p, ControllerConfigError)
    missing = sorted({'case', 'sensor_gain', 'K', 'F'} - set(d.data))
    if missing:
        raise ControllerConfigError(f'{p}: missing key(s) {missing}')
    doc = d.data
    version = doc.get('version', 1)
    if isinstance(version, bool) or version not in FORMAT_VERSIONS:
        raise ControllerConfigError(f'{p}: version: {version!r} is not a controller file version this reader knows '
                                    f'{FORMAT_VERSIONS}')
    case = d.choice('case', CASES)
    kp = d.number('sensor_gain', 0.0, math.inf, lo_open=True)     # V/m
    k = _tf(f'{p}: K', doc['K'], allow_marginal=True)
    f = _tf(f'{p}: F', doc['F'], allow_marginal=False)
    h = None
    if 'pressure' in doc:
        if version < 2:
            raise ControllerConfigError(f'{p}: pressure: needs version: 2 (a version-1 file is position-only)')
        h = _pressure(f'{p}: pressure', doc['pressure'])
    rest = 0.0
    if 'rest_band_m' in doc:
        if version < 3:
            raise ControllerConfigError(f'{p}: rest_band_m: needs version: 3 (an earlier reader would run the law '
                                        'without it)')
        rest = d.number('rest_band_m', 0.0, 1.0)
    keys = ('version', 'case', 'sensor_gain', 'K', 'F', 'pressure', 'source', 'rest_band_m')
    extra = {key: v for key, v in doc.items() if key not in keys}
    return ControllerSpec(case, k, f, float(kp), doc.get('source') or {}, str(p), extra, h, int(version), float(rest))


def _pressure(where: str, value: Any) -> TransferFunctionSpec:
    if not isinstance(value, dict) or set(value) != {'signal', 'H'}:
        raise ControllerConfigError(f'{where}: expected {{signal: load_pressure, H: {{num: [...], den: [...]}}}}, '
                                    f'got {value!r}')
    if value['signal'] not in PRESSURE_SIGNALS:
        raise ControllerConfigError(f'{where}.signal: {value["signal"]!r} is not one of {PRESSURE_SIGNALS}')
    return _tf(f'{where}.H', value['H'], allow_marginal=False)
