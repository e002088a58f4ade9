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
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..document import Document, check_number
from ..files import named_config
from .errors import ControllerConfigError

__all__ = ['TransferFunctionSpec', 'DesignBlock', 'ControllerSpec', 'WEIGHT_KEYS', 'load_controller', 'controller_path',
           'FORMAT_VERSIONS', 'PRESSURE_SIGNALS', 'CASE_NAME']

#: a design case's name: the paper's ``small`` and ``wide``, or a project's own (specs.yaml ``case``)
CASE_NAME = re.compile(r'[A-Za-z][A-Za-z0-9_]{0,39}')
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


#: the keys of a design block's weights (eqs 16-17, Table 2)
WEIGHT_KEYS = ('beta', 'a', 'wc', 'zeta1', 'zeta2', 'wbc', 'Mu')


@dataclass(frozen=True)
class DesignBlock:
    """A controller file's ``design:`` block, read once, by :func:`load_controller`, for every reader
    (the design's verification and reports, the Monte Carlo rows, ``sil``'s report).

    ``method`` is how the law was designed (``H-infinity/QFT`` unless the file says ``standard QFT``);
    ``weights`` the seven weight parameters it was synthesised with; ``wm`` the ``(num, den)`` of the
    multiplicative uncertainty weight that certifies it, ``wm_certificate`` by how much it bounds the
    set's envelope; ``verification`` the linear worst case of
    a position law as its design verified it, ``certificate`` that of a law with pressure feedback;
    ``inner_pressure_gain`` (V/Pa, from ``cascade.inner_pressure_gain_v_per_pa``) the static
    pressure feedback a cascade's K and F were designed around (0: designed on the bare plants);
    ``other`` every other key (provenance, trade-off, search), kept as written.
    """

    method: str = 'H-infinity/QFT'
    weights: Mapping[str, float] | None = None
    wm: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    wm_certificate: float | None = None
    verification: Mapping[str, Any] | None = None
    certificate: Mapping[str, Any] | None = None
    other: Mapping[str, Any] = field(default_factory=dict)
    inner_pressure_gain: float = 0.0

    @classmethod
    def parse(cls, value: Any, where: str) -> DesignBlock:
        """Validate ``value`` (absent: the empty block); errors name ``where``, the key and the value."""
        if value is None:
            return cls()
        d = Document(value, where, ControllerConfigError)
        method = d.get('method', 'H-infinity/QFT')
        if not isinstance(method, str):
            raise ControllerConfigError(f'{where}.method = {method!r}: expected a name (e.g. standard QFT)')
        weights = None
        if d.get('weights', None) is not None:
            w = d.mapping('weights')
            w.check_keys(WEIGHT_KEYS, required=WEIGHT_KEYS)
            weights = {k: w.number(k, 0.0, math.inf, lo_open=True) for k in WEIGHT_KEYS}
        wm, wm_cert = None, None
        if d.get('wm', None) is not None:
            m = d.mapping('wm')
            coeffs = []
            for key in ('num', 'den'):
                c = m.get(key)
                if not isinstance(c, list) or not c:
                    raise ControllerConfigError(f'{where}.wm.{key} = {c!r}: expected a list of coefficients')
                coeffs.append(tuple(check_number(f'{where}.wm.{key}', x, error=ControllerConfigError) for x in c))
            wm = (coeffs[0], coeffs[1])
            cert = m.get('certificate', None)
            wm_cert = None if cert is None else check_number(f'{where}.wm.certificate', cert, error=ControllerConfigError)
        blocks = {}
        for key in ('verification', 'certificate'):
            v = d.get(key, None)
            if v is not None and not isinstance(v, Mapping):
                raise ControllerConfigError(f'{where}.{key} = {v!r}: expected a mapping')
            blocks[key] = v
        inner = 0.0
        if d.get('cascade', None) is not None:
            inner = d.mapping('cascade').number('inner_pressure_gain_v_per_pa', 0.0, math.inf, lo_open=True)
        known = ('method', 'weights', 'wm', 'verification', 'certificate')
        return cls(method, weights, wm, wm_cert, blocks['verification'], blocks['certificate'],
                   {k: v for k, v in d.data.items() if k not in known}, inner)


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
    design: DesignBlock = field(default_factory=DesignBlock)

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
    case = d.get('case')
    if not isinstance(case, str) or not CASE_NAME.fullmatch(case):
        raise ControllerConfigError(f'{p}: case: {case!r}: expected a design case name (small, wide or a '
                                    "project's own: letters, digits and _, starting with a letter)")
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
    keys = ('version', 'case', 'sensor_gain', 'K', 'F', 'pressure', 'source', 'rest_band_m', 'design')
    extra = {key: v for key, v in doc.items() if key not in keys}
    design = DesignBlock.parse(doc.get('design'), f'{p}: design')
    return ControllerSpec(case, k, f, float(kp), doc.get('source') or {}, str(p), extra, h, int(version), float(rest),
                          design)


def _pressure(where: str, value: Any) -> TransferFunctionSpec:
    if not isinstance(value, dict) or set(value) != {'signal', 'H'}:
        raise ControllerConfigError(f'{where}: expected {{signal: load_pressure, H: {{num: [...], den: [...]}}}}, '
                                    f'got {value!r}')
    if value['signal'] not in PRESSURE_SIGNALS:
        raise ControllerConfigError(f'{where}.signal: {value["signal"]!r} is not one of {PRESSURE_SIGNALS}')
    return _tf(f'{where}.H', value['H'], allow_marginal=False)
