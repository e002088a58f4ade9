"""A law with chamber-pressure feedback judged as :func:`.qualify.qualify` judges a position law.

The set is the same (the case's grid plus the seeded random sample), the loop is the two-loop one
of :mod:`pneuservo_design.pressure.loop` at every transducer gain error of the case's ``pressure``
section, and the figures are :func:`pneuservo_design.pressure.certificate.certify`'s:

* Table 3's rows: rise, settling and overshoot of the whole loop; GM and PM at the position
  loop-breaking point (the pressure loop closed); ``order`` is K's, as for a position law (H's
  order is reported with the pressure loop's margins);
* the tracking bounds, checked on :math:`T_{ry} = F L_y/(1 + L_y)` and its step;
* robust stability: the two-loop certificate's stability and margins at both loop-breaking points
  (a single-loop :math:`\\|W_m T_0\\|_\\infty` does not cover a second measurement);
* the load step and, optionally, the nonlinear plant with both valve models, the pressures read
  through the transducers (:func:`.nonlinear.run_nonlinear`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from pneuservo_sim.loop.controller_file import ControllerSpec

from ..design_config import DesignCase, DesignConfig
from ..errors import DesignConfigError
from ..specs.rows import beats_rows
from ..timeresp import STEADY_ERROR_FLOOR_M
from ..verify.nonlinear import NonlinearResult, run_nonlinear

if TYPE_CHECKING:
    from ..pressure.certificate import Certificate
    from ..specs.pressure_settings import PressureSettings

__all__ = ['TwoLoopQualification', 'judged', 'qualify_two_loop', 'PRESSURE_KEYS']

#: the certificate's figures that are not Table 3's, kept under their own names
PRESSURE_KEYS = ('pressure_gm_db', 'pressure_pm_deg')


@dataclass
class TwoLoopQualification:
    """The two-loop judgement of one pressure-feedback law on one case and parameter set."""

    case: str
    parameter_set: str
    certificate: Certificate
    settings: PressureSettings
    samples: int
    seed: int
    worst: dict[str, float]
    beats: dict[str, bool]
    h_order: int
    nonlinear: dict[str, NonlinearResult] = field(default_factory=dict)

    @property
    def plants(self) -> int:
        """Plants judged (grid and sample, the grid's nominal included)."""
        return int(self.certificate.plants)

    @property
    def tracking_excess(self) -> tuple[float, float, bool]:
        """Worst frequency-bound excess (dB), worst time-bound excess (fraction), time bounds met."""
        tb = self.worst['time_violation']
        return self.worst['freq_violation_db'], tb, bool(tb <= 0)

    @property
    def bounds_ok(self) -> bool:
        fb, _, time_ok = self.tracking_excess
        return bool(fb <= 1e-9 and time_ok)

    @property
    def robust(self) -> bool:
        """Stable with the margins of the case's ``pressure.margins`` at both loop-breaking points."""
        w, m = self.certificate.worst, self.settings.margins
        return bool(w['max_pole_real'] < 0 and all(w[k] >= v for k, v in m.items()))

    @property
    def pressure_margins_ok(self) -> bool:
        """The margins at the pressure loop-breaking point meet the case's ``pressure.margins``."""
        w, m = self.certificate.worst, self.settings.margins
        return bool(w['pressure_gm_db'] >= m['pressure_gm_db'] and w['pressure_pm_deg'] >= m['pressure_pm_deg'])

    @property
    def load_ok(self) -> bool:
        return bool(self.worst['load_recovery_s'] <= self.settings.recovery_s
                    and self.worst['load_steady_error_m'] <= STEADY_ERROR_FLOOR_M)

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary."""
        out = {'case': self.case, 'parameter_set': self.parameter_set, 'samples': self.samples,
               'sample_seed': self.seed, 'plants': self.plants, 'worst': self.worst, 'beats': self.beats,
               'bounds_ok': self.bounds_ok, 'robust_stability_certified': self.robust, 'load_ok': self.load_ok,
               'certificate': self.certificate.as_dict(), 'orders': {'H': self.h_order}}
        if self.nonlinear:
            out['nonlinear'] = {m: {'plants': len(r.params), 'worst': r.worst} for m, r in self.nonlinear.items()}
        return out


def _nonlinear_plants(ctx: DesignCase, cert: Certificate) -> list:
    """The box's corners plus, per row, the worst plant of each set at gain error 1 (as
    :func:`.qualify.nonlinear_plants` picks them for a position law)."""
    from .qualify import nonlinear_plants
    names = {'gm_db': 'position_gm_db', 'pm_deg': 'position_pm_deg'}
    keys = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'load_recovery_s')
    pers, params = [], []
    sets = [ctx.plants.params] + ([ctx.on_sample(cert.samples, cert.seed).plants.params[1:]] if cert.samples else [])
    for i, (ev, plist) in enumerate(zip(cert.evaluations, sets)):
        per = {k: list(ev.per_plant[names.get(k, k)]) for k in keys}
        if i:                       # the sample's set has no nominal row: nonlinear_plants skips row 0
            per = {k: [math.nan] + v for k, v in per.items()}
            plist = (None,) + tuple(plist)
        pers.append(per)
        params.append(list(plist))
    return nonlinear_plants(ctx, pers, params)


def judged(ctx: DesignCase, spec: ControllerSpec, cert: Certificate, s: PressureSettings) -> TwoLoopQualification:
    """The rows, margins and load goal of ``spec`` as its certificate ``cert`` on the case of
    ``ctx`` gives them (no nonlinear runs)."""
    worst = dict(cert.worst)
    worst.update(gm_db=worst['position_gm_db'], pm_deg=worst['position_pm_deg'], order=len(spec.K.den) - 1)
    return TwoLoopQualification(spec.case, ctx.plant_config.parameter_set, cert, s, cert.samples, cert.seed, worst,
                                beats_rows(dict(ctx.case.table3), worst), len(spec.H.den) - 1 if spec.H else 0)


def qualify_two_loop(design: DesignConfig, spec: ControllerSpec, *, samples: int, seed: int = 0,
                     nonlinear: bool = False,
                     valve_models: tuple[str, ...] = ('linear', 'orifice')) -> TwoLoopQualification:
    """Judge the pressure-feedback law ``spec`` on its case of ``design`` (module notes)."""
    from ..pressure.certificate import certify
    s = design.case(spec.case).pressure
    if s is None:
        raise DesignConfigError(f'{design.source}: cases.{spec.case} has no pressure section, which judging '
                                f'{spec.path} (pressure feedback) needs')
    ctx = DesignCase(design, design.case(spec.case))
    cert = certify(ctx, spec, s, samples=samples, seed=seed, tracking=True)
    q = judged(ctx, spec, cert, s)
    if nonlinear:
        plist = _nonlinear_plants(ctx, cert)
        for model in valve_models:
            q.nonlinear[model] = run_nonlinear(spec, plist, horizon=ctx.case.horizon, force_n=s.force_n,
                                               band_m=s.band_m, valve_model=model)
    return q
