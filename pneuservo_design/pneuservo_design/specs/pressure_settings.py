"""The ``pressure`` section of a design case (config/design.yaml), validated."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pneuservo_sim.document import Document

from ..errors import DesignConfigError

__all__ = ['PressureSettings', 'parse_pressure', 'MARGIN_KEYS']

MARGIN_KEYS = ('position_gm_db', 'position_pm_deg', 'pressure_gm_db', 'pressure_pm_deg')
_KEYS = {'base', 'gain_v_per_pa', 'corner_rad_s', 'points', 'margins', 'load', 'transducer_bandwidth_hz',
         'gain_errors'}


@dataclass(frozen=True)
class PressureSettings:
    """What :mod:`.search` searches and what a candidate must meet (see design.yaml)."""

    base: str
    gain_range: tuple[float, float]          # g, V/Pa
    corner_range: tuple[float, float]        # w_h, rad/s
    points: int
    margins: Mapping[str, float]
    force_n: float
    band_m: float
    recovery_s: float
    bandwidth_hz: float
    gain_errors: tuple[float, ...]


def _pos(d: Mapping[str, Any], key: str, where: str) -> float:
    return Document(d, where, DesignConfigError).number(key, 0.0, math.inf, lo_open=True)


def parse_pressure(d: Any, where: str) -> PressureSettings:
    """Validate a case's ``pressure`` mapping; errors name the key, the value and what was expected."""
    doc = Document(d, where, DesignConfigError)      # a mapping, or the error naming it
    doc.check_keys(_KEYS)
    if not isinstance(d.get('base'), str) or not d['base']:
        raise DesignConfigError(f'{where}.base = {d.get("base")!r}: expected a controller name (e.g. wide)')
    pts = d.get('points')
    if isinstance(pts, bool) or not isinstance(pts, int) or not 2 <= pts <= 200:
        raise DesignConfigError(f'{where}.points = {pts!r}: expected an integer in [2, 200]')
    m = d.get('margins') or {}
    if not isinstance(m, Mapping) or set(m) != set(MARGIN_KEYS):
        raise DesignConfigError(f'{where}.margins = {m!r}: expected exactly the keys {list(MARGIN_KEYS)}')
    load = d.get('load') or {}
    if not isinstance(load, Mapping) or set(load) != {'force_n', 'band_m', 'recovery_s'}:
        raise DesignConfigError(f'{where}.load = {load!r}: expected {{force_n: N, band_m: m, recovery_s: s}}')
    errs = d.get('gain_errors', [1.0])
    if not isinstance(errs, list) or not errs or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                         and 0 < x < math.inf for x in errs):
        raise DesignConfigError(f'{where}.gain_errors = {errs!r}: expected a non-empty list of gains > 0')
    return PressureSettings(
        d['base'], doc.positive_range('gain_v_per_pa'), doc.positive_range('corner_rad_s'), pts,
        {k: _pos(m, k, f'{where}.margins') for k in MARGIN_KEYS}, _pos(load, 'force_n', f'{where}.load'),
        _pos(load, 'band_m', f'{where}.load'), _pos(load, 'recovery_s', f'{where}.load'),
        _pos(d, 'transducer_bandwidth_hz', where), tuple(sorted({1.0, *(float(x) for x in errs)})))
