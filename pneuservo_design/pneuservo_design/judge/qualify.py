"""One controller file judged on a whole uncertainty set: the grid, a seeded random sample of the
continuous box, and (optionally) the nonlinear plant with both valve models.

The rows are Table 3's (rise time 0-90 %, 2 % settling, overshoot, GM, PM, order), judged on the
worst case over the grid *and* the sample; then the tracking bounds in both domains, robust
stability (W_m bounds the plants and :math:`\\|W_m T_0\\|_\\infty < 1`), and the load step
(peak deviation, recovery into the band, steady-state error).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import control
import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec

from ..design_config import DesignCase, DesignConfig
from ..specs.rows import TABLE3_KEYS, WORST_IS_MIN, beats_rows, combine_worst
from ..timeresp import STEADY_ERROR_FLOOR_M
from ..verify.case import controller_case
from ..verify.linear import Verification, verify
from ..verify.mass_range import MarginsOverMass, margins_over_mass
from ..verify.nonlinear import NonlinearResult, box_corners, run_nonlinear
from .two_loop import TwoLoopQualification, qualify_two_loop

__all__ = ['Qualification', 'qualify', 'beats_rows', 'TABLE3_KEYS', 'DEFAULT_SAMPLES', 'nonlinear_plants',
           'margins_against_mass']

DEFAULT_SAMPLES = 2000


@dataclass
class Qualification:
    """Verification of one controller on one case and parameter set."""

    case: str
    parameter_set: str
    grid: Verification
    sample: Verification | None
    samples: int
    seed: int
    worst: dict[str, float]
    beats: dict[str, bool]
    nonlinear: dict[str, NonlinearResult] = field(default_factory=dict)

    @property
    def plants(self) -> int:
        """Plants the worst case is over (the grid and the sample)."""
        return self.grid['plants'] + (self.sample['plants'] if self.sample else 0)

    @property
    def tracking_excess(self) -> tuple[float, float, bool]:
        """Worst frequency-bound excess (dB), worst time-bound excess (fraction), time bounds met."""
        parts = [self.grid] + ([self.sample] if self.sample else [])
        return (max(p['bounds']['freq_worst_db'] for p in parts), max(p['bounds']['time_worst'] for p in parts),
                all(p['bounds']['time_ok'] for p in parts))

    @property
    def bounds_ok(self) -> bool:
        checks = [self.grid] + ([self.sample] if self.sample else [])
        return all(c['bounds']['freq_ok'] and c['bounds']['time_ok'] for c in checks)

    @property
    def robust(self) -> bool:
        checks = [self.grid] + ([self.sample] if self.sample else [])
        return all(c['robust_stability']['certified'] for c in checks)

    @property
    def load_ok(self) -> bool:
        goal = self.grid['load_step']['recovery_goal_s']
        return self.worst['load_recovery_s'] <= goal and self.worst['load_steady_error_m'] <= STEADY_ERROR_FLOOR_M

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary (no per-plant lists)."""
        def part(v: dict[str, Any] | None) -> dict[str, Any] | None:
            if v is None:
                return None
            return {k: v[k] for k in ('plants', 'nominal', 'worst', 'stable', 'robust_stability', 'bounds',
                                      'load_step')}
        out = {'case': self.case, 'parameter_set': self.parameter_set, 'samples': self.samples,
               'sample_seed': self.seed, 'worst': self.worst, 'beats': self.beats, 'bounds_ok': self.bounds_ok,
               'robust_stability_certified': self.robust, 'load_ok': self.load_ok, 'grid': part(self.grid),
               'sample': part(self.sample)}
        if self.nonlinear:
            out['nonlinear'] = {m: {'plants': len(r.params), 'worst': r.worst} for m, r in self.nonlinear.items()}
        return out


def nonlinear_plants(ctx: DesignCase, per_plant: list[dict[str, Any]], plants: list[tuple]) -> list:
    """The box's corners plus, per row, the worst linear plant of each verification."""
    chosen = list(box_corners(ctx.uncertainty))
    for per, params in zip(per_plant, plants):
        for key in ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'load_recovery_s'):
            v = np.asarray(per[key], float)[1:]
            if v.size == 0:
                continue
            if key in WORST_IS_MIN:
                i = int(np.nanargmin(v))
            else:
                i = int(np.argmax(np.nan_to_num(v, nan=np.inf)))
            chosen.append(params[i + 1])
    unique = []
    for p in chosen:
        if p not in unique:
            unique.append(p)
    return unique


def qualify(design: DesignConfig, spec: ControllerSpec, *, samples: int = DEFAULT_SAMPLES, seed: int = 0,
            nonlinear: bool = False,
            valve_models: tuple[str, ...] = ('linear', 'orifice')) -> Qualification | TwoLoopQualification:
    """Verify ``spec`` on its case of ``design`` (whose ``parameter_set`` selects the ranges): on
    the grid, on ``samples`` random plants (0: none) and, with ``nonlinear``, on the nonlinear
    plant (:func:`nonlinear_plants`, each valve model of ``valve_models``). A law with pressure
    feedback is judged whole, with both loops closed (:func:`.two_loop.qualify_two_loop`)."""
    if spec.uses_pressure:
        return qualify_two_loop(design, spec, samples=samples, seed=seed, nonlinear=nonlinear,
                                valve_models=valve_models)
    ctx = controller_case(design, spec)
    k = control.tf(list(spec.K.num), list(spec.K.den))
    f = control.tf(list(spec.F.num), list(spec.F.den))
    grid = verify(ctx, k, f)
    sample = None
    worst = dict(grid['worst'])
    sctx = None
    if samples:
        sctx = ctx.on_sample(samples, seed)
        sample = verify(sctx, k, f)
        worst = combine_worst(worst, sample['worst'])
    q = Qualification(spec.case, ctx.plant_config.parameter_set, grid, sample, samples, seed, worst,
                      beats_rows(dict(ctx.case.table3), worst))
    if nonlinear:
        pers = [grid['per_plant']] + ([sample['per_plant']] if sample else [])
        params = [ctx.plants.params] + ([sctx.plants.params] if sctx else [])
        plist = nonlinear_plants(ctx, pers, params)
        load = ctx.case.load
        for model in valve_models:
            q.nonlinear[model] = run_nonlinear(spec, plist, horizon=ctx.case.horizon, force_n=load.force_n,
                                               band_m=load.band_m, valve_model=model)
    return q


def margins_against_mass(ctx: DesignCase, q: Qualification | TwoLoopQualification) -> MarginsOverMass:
    """:func:`..verify.mass_range.margins_over_mass` on every plant ``q`` judged (the grid of
    ``ctx``'s case and ``q``'s sample; a two-loop law at transducer gain error 1), against the
    case's GM and PM rows."""
    sets = [ctx.plants.params]
    if q.samples:
        sets.append(ctx.on_sample(q.samples, q.seed).plants.params[1:])
    if isinstance(q, TwoLoopQualification):
        names = {'gm_db': 'position_gm_db', 'pm_deg': 'position_pm_deg'}
        pers = [{k: list(ev.per_plant[n]) for k, n in names.items()} for ev in q.certificate.evaluations]
    else:
        pers = [q.grid['per_plant']] + ([{k: v[1:] for k, v in q.sample['per_plant'].items()}] if q.sample else [])
    mass = np.array([p.load_mass for plist in sets for p in plist])
    margins = {k: np.concatenate([np.asarray(per[k], float) for per in pers]) for k in ('gm_db', 'pm_deg')}
    rows = dict(ctx.case.table3)
    specs = {k: float(rows[k]) for k in ('gm_db', 'pm_deg') if k in rows}
    return margins_over_mass(mass, margins, specs, ctx.uncertainty.nominal.load_mass)
