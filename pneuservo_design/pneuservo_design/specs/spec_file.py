r"""``specs.yaml``: what a controller for one cylinder must do, under a case name of the user's.

A spec is the worst case over the cylinder's uncertainty set that a design answers to: the
time-domain rows of a step of ``step_m`` (rise time 0 -> 90 %, 2 % settling time, overshoot), the
margins, the controller order, the load step and its recovery, and the load-mass range that,
with the uncertain parameters of plant.yaml, spans the set. ``bounds`` (T_L/T_U) are optional;
without them :mod:`.derive` builds them from the rows. Example (``examples/cyl32x100/specs.yaml``)::

    case: cyl32
    mass: {min: 0.1, max: 2.0, points: 6}      # kg, log-spaced, ends included
    step_m: 0.01
    rows: {rise_time_s: 0.3, settling_time_s: 0.5, overshoot_pct: 1.0, gm_db: 6.0, pm_deg: 45.0, order: 4}
    load: {force_n: 10.0, band_m: 2.0e-4, recovery_s: 1.0}

An overshoot row of 0 is read as ``–`` is in Table 3: at most 0.1 % (:mod:`.rows`).
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pneuservo_sim.document import Document
from pneuservo_sim.loop.controller_file import CASE_NAME

from ..errors import DesignConfigError

__all__ = ['LoadStep', 'Specs', 'SPEC_ROWS', 'parse_specs', 'load_specs', 'CASE_NAME']

#: the rows a spec gives, with the largest value each accepts
SPEC_ROWS = {'rise_time_s': 100.0, 'settling_time_s': 100.0, 'overshoot_pct': 100.0, 'gm_db': 60.0, 'pm_deg': 90.0,
             'order': 30}



@dataclass(frozen=True)
class LoadStep:
    """The load-rejection goal of a case: after a step of ``force_n`` N the position is back within
    ``band_m`` of the setpoint after at most ``recovery_s``, and stays (no steady-state error)."""

    force_n: float = 100.0
    band_m: float = 2.0e-4
    recovery_s: float = 1.0

    @classmethod
    def parse(cls, d: Any, where: str) -> LoadStep:
        """``{force_n: N, band_m: m, recovery_s: s}`` (all three), or the defaults for None."""
        if d is None:
            return cls()
        if not isinstance(d, Mapping) or set(d) != {'force_n', 'band_m', 'recovery_s'}:
            raise DesignConfigError(f'{where} = {d!r}: expected {{force_n: N, band_m: m, recovery_s: s}}')
        doc = Document(d, where, DesignConfigError)
        return cls(doc.number('force_n', 0.0, 1e6, lo_open=True), doc.number('band_m', 0.0, 1.0, lo_open=True),
                   doc.number('recovery_s', 0.0, 600.0, lo_open=True))


@dataclass(frozen=True)
class Specs:
    """A validated specs.yaml (module notes). ``rows`` holds every key of :data:`SPEC_ROWS`."""

    case: str
    rows: Mapping[str, float]
    load: LoadStep
    mass: tuple[float, float]
    mass_points: int = 6
    step_m: float = 0.01
    bounds: Mapping[str, Any] | None = None
    search: Mapping[str, int] = field(default_factory=dict)
    source: str = '<memory>'

    @property
    def rise_time_s(self) -> float:
        return float(self.rows['rise_time_s'])

    @property
    def settling_time_s(self) -> float:
        return float(self.rows['settling_time_s'])

    @property
    def overshoot_pct(self) -> float:
        return float(self.rows['overshoot_pct'])


def parse_specs(data: Any, source: str = '<memory>') -> Specs:
    """Validate a parsed specs.yaml; a :class:`~pneuservo_design.errors.DesignConfigError` names the
    file, the key, the value and what was expected."""
    d = Document(data, source, DesignConfigError)
    d.check_keys(('case', 'mass', 'step_m', 'rows', 'load', 'bounds', 'search'), required=('case', 'mass', 'rows'))
    case = d.get('case')
    if not isinstance(case, str) or not CASE_NAME.fullmatch(case):
        raise DesignConfigError(f'{source}: case = {case!r}: expected a name of letters, digits and _ that starts '
                                'with a letter (at most 40 characters)')
    rows_doc = d.mapping('rows')
    rows_doc.check_keys(SPEC_ROWS, required=SPEC_ROWS)
    rows: dict[str, float] = {}
    for key, hi in SPEC_ROWS.items():
        if key == 'order':
            rows[key] = rows_doc.integer(key, 1, hi)
        elif key == 'overshoot_pct':
            rows[key] = rows_doc.number(key, 0.0, hi)
        else:
            rows[key] = rows_doc.number(key, 0.0, hi, lo_open=True)
    if rows['settling_time_s'] < rows['rise_time_s']:
        raise DesignConfigError(f'{source}: rows.settling_time_s = {rows["settling_time_s"]!r} s: expected at least '
                                f'rows.rise_time_s = {rows["rise_time_s"]!r} s (a step settles after it rises)')
    mass = d.mapping('mass')
    mass.check_keys(('min', 'max', 'points'), required=('min', 'max'))
    lo, hi = mass.number('min', 0.0, 1e5, lo_open=True), mass.number('max', 0.0, 1e5, lo_open=True)
    if hi < lo:
        raise DesignConfigError(f'{source}: mass = {{min: {lo!r}, max: {hi!r}}}: expected min <= max (kg)')
    points = mass.integer('points', 2, 50, 6)
    step = d.number('step_m', 0.0, 1.0, 0.01, lo_open=True)
    bounds = d.get('bounds', None)
    if bounds is not None and (not isinstance(bounds, Mapping) or not {'T_L', 'T_U'} <= set(bounds)):
        raise DesignConfigError(f'{source}: bounds = {bounds!r}: expected {{T_L: {{num, den}}, T_U: {{num, den}}}}')
    search_doc = d.mapping('search')
    search_doc.check_keys(('swarm', 'iterations', 'seed'))
    search = {k: search_doc.integer(k, 0 if k == 'seed' else 1, 10000) for k in ('swarm', 'iterations', 'seed')
              if search_doc.get(k, None) is not None}
    return Specs(case, rows, LoadStep.parse(d.get('load', None), f'{source}: load'), (lo, hi), points, step,
                 dict(bounds) if bounds is not None else None, search, source)


def load_specs(path: str | os.PathLike[str]) -> Specs:
    """Load and validate ``path`` (:func:`parse_specs`)."""
    p = Path(path)
    return parse_specs(Document.load(p, DesignConfigError).data, str(p))


