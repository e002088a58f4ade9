r"""What a pressure-feedback law is certified for, on which set, and its controller document.

**The claim.** For every plant of the set :math:`\mathcal P` (the case's grid plus a seeded random
sample of its box, the printed set by default) and every transducer gain error :math:`\gamma` of
the case's ``gain_errors`` (and 1), the linear two-loop closed loop (:mod:`.loop`: linear valve,
mid-stroke, the transducers' 1 kHz lag) is

1. stable: every eigenvalue of its state matrix in the open left half plane;
2. robust at both loop-breaking points: gain and phase margins at least the case's
   ``margins``, at the position path (pressure loop closed) and at the pressure measurement
   (position loop closed);

and meets Table 3's step rows and the load goal. This is a verification on a finite set, not a
covering bound: a plant between samples is judged by the nonlinear runs and the Monte Carlo
qualification (``pneuservo-mc``), which also samples the transducers' offsets and gains.
Offsets do not enter the linear loop (H(0) = 0). :func:`certify` with a destabilised H (the sign
of g flipped, or g a hundred times larger) fails it: the tests show both.
"""
from __future__ import annotations

import datetime
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from pneuservo_sim.loop.controller_file import ControllerSpec, TransferFunctionSpec

from ..design_config import DesignCase
from ..specs.pressure_settings import MARGIN_KEYS, PressureSettings
from ..specs.rows import combine_worst
from .loop import Blocks, Evaluation, Tracking, TwoLoopPlants, evaluate
from .search import Candidate, search, shortfalls

__all__ = ['Certificate', 'certify', 'pressure_document', 'CERTIFIED_KEYS', 'PressureDesign', 'design_pressure']

CERTIFIED_KEYS = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'position_gm_db', 'position_pm_deg',
                  'pressure_gm_db', 'pressure_pm_deg', 'load_peak_m', 'load_recovery_s', 'load_steady_error_m',
                  'max_pole_real')


@dataclass
class Certificate:
    """The worst case over the set and the gain errors, and what it misses."""

    plants: int
    samples: int
    seed: int
    gain_errors: tuple[float, ...]
    worst: dict[str, float]
    misses: list[str] = field(default_factory=list)
    #: per set (the grid, then the sample), its evaluation at gain error 1 (per-plant figures)
    evaluations: list[Evaluation] = field(default_factory=list, repr=False)

    @property
    def certified(self) -> bool:
        return not self.misses

    def as_dict(self) -> dict[str, Any]:
        return {'claim': 'stable, margins at both loop-breaking points, Table 3 rows and the load goal; worst case '
                         'over the grid and the sample, at every transducer gain error',
                'plants': self.plants, 'samples': self.samples, 'sample_seed': self.seed,
                'gain_errors': list(self.gain_errors), 'certified': self.certified, 'misses': self.misses,
                'worst': {k: _plain(self.worst[k]) for k in CERTIFIED_KEYS}}


def _plain(v: float) -> float | str:
    return float(v) if math.isfinite(v) else str(v)


def certify(ctx: DesignCase, spec: ControllerSpec, s: PressureSettings, h: TransferFunctionSpec | None = None, *,
            samples: int = 2000, seed: int = 0, tracking: bool = False) -> Certificate:
    """Judge ``spec`` (with ``h`` in place of its H, if given) on the module's set (a law without
    H has no transducer in its loop: one gain error, 1, is enough); with ``tracking``, the worst
    case also holds the case's tracking-bound violations (not part of the claim)."""
    sets = [ctx.plants.params] + ([ctx.on_sample(samples, seed).plants.params[1:]] if samples else [])
    blocks = Blocks.from_spec(spec, h)
    errors = s.gain_errors if blocks.h is not None else (1.0,)
    worst: dict[str, float] = {}
    lag = 2.0 * math.pi * s.bandwidth_hz
    track = Tracking(ctx.case.bounds, *ctx.envelopes, ctx.design.time_tolerance) if tracking else None
    at_one = []
    for params in sets:
        pl = TwoLoopPlants.from_params(params)
        for g in errors:
            ev = evaluate(pl, blocks, ctx.omega, lag, horizon=ctx.case.horizon, dt=ctx.design.dt, force_n=s.force_n,
                          band_m=s.band_m, gain_error=g, tracking=track)
            worst = combine_worst(worst or ev.worst, ev.worst, MARGIN_KEYS)
            if g == 1.0:
                at_one.append(ev)
    return Certificate(sum(len(p) for p in sets), samples, seed, errors, worst, shortfalls(worst, ctx.case.table3, s),
                       at_one)


@dataclass(frozen=True)
class PressureDesign:
    """What :func:`design_pressure` found: every pair of the grid (best first), the feasible ones,
    how many of those were certified in turn, and the first that passed with its certificate
    (``None`` when none did)."""

    found: list[Candidate]
    feasible: list[Candidate]
    tried: int
    chosen: Candidate | None
    certificate: Certificate | None
    points: int
    gains: tuple[float, ...] | None = None      # the g given in place of the log grid's

    def info(self) -> dict[str, Any]:
        """The ``design.search`` record of the controller file."""
        grid = (f'{self.points} x {self.points} log-spaced pairs' if self.gains is None else
                f'g = {", ".join(f"{g:.6g}" for g in self.gains)} V/Pa x {self.points} log-spaced corners')
        return {'grid': grid, 'evaluated': len(self.found),
                'feasible_on_grid': len(self.feasible), 'certification_attempts': self.tried}


def design_pressure(ctx: DesignCase, base: ControllerSpec, s: PressureSettings, *, samples: int, seed: int = 0,
                    attempts: int | None = None, gains: Sequence[float] | None = None) -> PressureDesign:
    """The pressure feedback around ``base`` (module notes of :mod:`.search`): every pair of the
    grid (``gains`` in place of its g, see :func:`.search.search`) judged on the case's grid of
    plants, then the feasible ones, best first, certified on the sample (:func:`certify`) until
    one passes, at most ``attempts`` of them (None: all)."""
    table3 = dict(ctx.case.table3)
    found = search(base, TwoLoopPlants.from_params(ctx.plants.params), ctx.omega, table3, s,
                   horizon=ctx.case.horizon, dt=ctx.design.dt, gains=gains)
    fixed = None if gains is None else tuple(float(g) for g in gains)
    feasible = [c for c in found if not shortfalls(c.evaluation.worst, table3, s)]      # best first
    tried = 0
    for cand in feasible[:attempts]:
        tried += 1
        cert = certify(ctx, base, s, cand.h, samples=samples, seed=seed)
        if cert.certified:
            return PressureDesign(found, feasible, tried, cand, cert, s.points, fixed)
    return PressureDesign(found, feasible, tried, None, None, s.points, fixed)


def pressure_document(base: ControllerSpec, h: TransferFunctionSpec, cert: Certificate, s: PressureSettings,
                      search_info: Mapping[str, Any]) -> dict[str, Any]:
    """The version-2 controller file: the base law's K and F, the pressure feedback H, and the
    certificate with how it was found."""
    return {
        'version': 2, 'case': base.case, 'sensor_gain': base.sensor_gain,
        'K': {'num': list(base.K.num), 'den': list(base.K.den)},
        'F': {'num': list(base.F.num), 'den': list(base.F.den)},
        'pressure': {'signal': 'load_pressure', 'H': {'num': list(h.num), 'den': list(h.den)}},
        'source': {'K': f'the {s.base} controller (config/controllers/{s.base}.yaml), unchanged',
                   'F': f'the {s.base} controller, unchanged',
                   'H': 'pneuservo-design pressure: dynamic pressure feedback g s/(s + w_h), g and w_h from a log grid '
                        '(pressure/search.py)'},
        'design': {
            'orders': {'K': len(base.K.den) - 1, 'F': len(base.F.den) - 1, 'H': len(h.den) - 1},
            'pressure_feedback': {'gain_v_per_pa': float(h.num[0]), 'corner_rad_s': float(h.den[1])},
            'search': dict(search_info),
            'certificate': cert.as_dict(),
            'date': datetime.date.today().isoformat(),
        },
    }

