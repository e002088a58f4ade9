r"""The cascade: a position law designed around the pressure loop, not a pressure loop added to a
position law.

The position-only laws are capped by the certificate where the set's resonances are lightly
damped (``pneuservo-design limits``): a heavy load on a stiff air spring rings at
:math:`\omega_n = \sqrt{a_0}` with :math:`\zeta = a_1/(2\omega_n)` of a few per cent, and its
peak, which moves with the mass, must stay below the loop's gain everywhere. The classical remedy
closes the inner loop first. A load-pressure feedback :math:`u = u_c - g P_L` makes the chambers
leak at the rate :math:`\lambda = g k_q` (:math:`k_q = 2nRTK/V_o`), and every plant keeps the
form of eq (13),

.. math:: G'(s) = \frac{K_P b_0}{s\,(s^2 + (a_1 + \lambda)s + a_0 + a_1\lambda)}

(:meth:`pneuservo_design.freq.PlantSet.with_pressure_feedback`), with its resonance damped by
:math:`\lambda`. The position law is then designed on that set with the same H-infinity/QFT
pipeline (:func:`pneuservo_design.hinf.pipeline.design_case` with ``inner_pressure_gain``), its
W_m the damped set's, its margin targets raised (:func:`outer_case`) for what H's corner takes.

**The gain.** :math:`g = \omega_{\min}/k_{q,0}`: the nominal leak rate equals the lowest
resonance of the set, :math:`\lambda_0 = \omega_{\min}`, which damps the heaviest plant to
:math:`\zeta \approx (a_1 + \omega_{\min})/(2\sqrt{2}\,\omega_{\min}) \ge 0.35` and costs the
light plants :math:`a_1\lambda/a_0` of their velocity gain (8 % on examples/cyl50x200, where
:math:`\zeta_{\min}` goes from 0.022 to 0.19).

**The law on the cylinder.** The valve gets :math:`H(s) = g s/(s + \omega_h)`, not the static
g: at DC H = 0, so a held load needs no steady command from the position law, and the
transducers' offsets do not reach the valve. A load step first meets the leaking chambers and is
then taken back at about the rate :math:`\omega_h` at which H lets go, so the corner trades the
load recovery against the margins. It is chosen on the case's corner grid with g fixed
(:func:`choose_corner`; the margins and the load do not depend on F): the corner with the
least worst-case recovery among those with the margins at both loop-breaking points. Then, with
K and H fixed, the prefilter F is fitted again on the exact two-loop closed loops of the grid
(:func:`refit_prefilter`, as the H-infinity pipeline fits it on the single loops), and the law is
judged on the two-loop closed loops (:func:`.certificate.certify`: stable, the margins, the rows
and the load goal, on the grid and the sample at every transducer gain error). The pressure loop
of a cascade is conditionally stable (without it the position law would not be), so its gain
margin is two-sided (:func:`pneuservo_design.freq.margins`).
"""
from __future__ import annotations

import dataclasses
import datetime
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec, TransferFunctionSpec

from ..controller_doc import controller_document, tf_coeffs
from ..design_config import CaseConfig, DesignCase, DesignConfig
from ..freq import PlantSet
from ..specs.pressure_settings import PressureSettings
from ..timeresp import _zoh_steps
from ..tracking.prefilter import Prefilter, TrackingProblem, fit_prefilter
from .certificate import Certificate, certify
from .loop import Blocks, TwoLoopPlants, closed_loop, loop_responses
from .search import Candidate, search

if TYPE_CHECKING:
    from ..hinf.pipeline import DesignResult

__all__ = ['GM_HEADROOM_DB', 'PM_HEADROOM_DEG', 'cascade_gain', 'outer_case', 'outer_law', 'choose_corner',
           'refit_prefilter', 'Cascade', 'design_cascade', 'cascade_document']

#: what the outer design's margin targets add to the case's: H's high-pass and the velocity gain it
#: gives back below :math:`\omega_h` cost the static-g design margin (on examples/cyl50x200,
#: 0.4 dB and 1.8 deg at :math:`\omega_h` = 1 rad/s, 1.1 dB and 4.8 deg at 3 rad/s)
GM_HEADROOM_DB = 1.5
PM_HEADROOM_DEG = 6.0


def cascade_gain(plants: PlantSet) -> float:
    r""":math:`g = \omega_{\min}/k_{q,0}` (V/Pa) of the module notes: the nominal plant's leak rate
    (row 0) at the lowest resonance :math:`\sqrt{a_0}` of the set."""
    p0 = plants.params[0]
    kq0 = float(plants.b0[0]) * p0.load_mass / p0.piston_area
    return float(np.sqrt(plants.a0).min() / kq0)


def outer_case(case: CaseConfig) -> CaseConfig:
    """``case`` with its GM and PM targets raised by :data:`GM_HEADROOM_DB` and
    :data:`PM_HEADROOM_DEG`: the case the outer law is designed on."""
    cons = dict(case.constraints)
    rows = case.table3
    cons['gm_db'] = max(cons.get('gm_db', rows.get('gm_db', 0.0)), rows.get('gm_db', 0.0)) + GM_HEADROOM_DB
    cons['pm_deg'] = max(cons.get('pm_deg', rows.get('pm_deg', 0.0)), rows.get('pm_deg', 0.0)) + PM_HEADROOM_DEG
    return dataclasses.replace(case, constraints=cons)


def outer_law(doc: Mapping[str, Any], path: str) -> ControllerSpec:
    """The position law of a controller document (``controller_document`` of the outer design) as
    a spec in memory: never a file of its own, since it is not stable without its pressure loop."""
    k, f = doc['K'], doc['F']
    return ControllerSpec(str(doc['case']), TransferFunctionSpec(tuple(k['num']), tuple(k['den'])),
                          TransferFunctionSpec(tuple(f['num']), tuple(f['den'])), float(doc['sensor_gain']),
                          path=path)


def choose_corner(found: Sequence[Candidate], s: PressureSettings) -> Candidate:
    """Of the corners ``found`` (g fixed), the one with the least worst-case load recovery among
    those stable with the margins of ``s`` at both loop-breaking points; where none has them, the
    stable one that misses the fewest margins (ties: the least recovery)."""
    def misses(c: Candidate) -> int:
        return sum(not (c.evaluation.worst[k] >= v) for k, v in s.margins.items())

    def rec(c: Candidate) -> float:
        r = c.evaluation.worst['load_recovery_s']
        return r if math.isfinite(r) else math.inf
    return min(found, key=lambda c: (not c.evaluation.stable, misses(c), rec(c)))


def refit_prefilter(ctx: DesignCase, base: ControllerSpec, h: TransferFunctionSpec, s: PressureSettings,
                    start: Sequence[float] | None = None) -> Prefilter:
    r"""F fitted on the two-loop closed loops of the case's grid: :math:`T_i = L_{y,i}/(1 + L_{y,i})`
    (:func:`.loop.loop_responses`) and its exact unit steps, with K and H fixed, as
    :func:`pneuservo_design.tracking.prefilter.fit_prefilter` fits it on a single loop (the
    case's bounds, prefilter structure and targets); ``start`` its time constants to start from."""
    lag = 2.0 * math.pi * s.bandwidth_hz
    plants = TwoLoopPlants.from_params(ctx.plants.params)
    blocks = Blocks(base.K, TransferFunctionSpec((1.0,), (1.0,)), h)
    a, b = closed_loop(plants, blocks, lag)
    t, y = _zoh_steps(a, b[:, :, :1], ctx.case.horizon, ctx.design.dt)
    ly, _ = loop_responses(plants, blocks, ctx.omega, lag)
    c = ctx.case
    problem = TrackingProblem(ctx.omega, ly / (1.0 + ly), t, y, c.bounds, ctx.design.time_tolerance)
    return fit_prefilter(problem, c.bounds, c.prefilter_zeros, c.prefilter_poles, c.tau_range,
                         targets=c.constraints, start=start)


@dataclass(frozen=True)
class Cascade:
    """What :func:`design_cascade` found: the static gain, the outer design, the corners tried,
    the chosen one, the refitted F, the law (K, F, H) and its two-loop certificate."""

    gain: float
    outer: DesignResult
    found: list[Candidate]
    chosen: Candidate
    prefilter: Prefilter
    law: ControllerSpec
    certificate: Certificate


def design_cascade(design: DesignConfig, ctx: DesignCase, s: PressureSettings, *, samples: int,
                   workers: int | None = None, progress: bool = False, path: str = '<memory>') -> Cascade:
    """The cascade of the module notes for the case of ``ctx``: g, the outer law on the damped set
    (the case with :func:`outer_case`'s margins), the corner, F refitted, the two-loop certificate
    on the grid and ``samples`` plants of the box."""
    from ..hinf.pipeline import design_case
    case = ctx.case.name
    g = cascade_gain(ctx.plants)
    outer_design = dataclasses.replace(design, cases={**design.cases, case: outer_case(ctx.case)})
    res = design_case(outer_design, case, workers=workers, progress=progress, inner_pressure_gain=g)
    base = outer_law(controller_document(res, ctx.plant_config.nominal.sensor_gain), path)
    found = search(base, TwoLoopPlants.from_params(ctx.plants.params), ctx.omega, dict(ctx.case.table3), s,
                   horizon=ctx.case.horizon, dt=ctx.design.dt, gains=[g])
    cand = choose_corner(found, s)
    nz = ctx.case.prefilter_zeros
    pf = refit_prefilter(ctx, base, cand.h, s, start=[*res.prefilter.tau_zeros[:nz], *res.prefilter.tau_poles])
    f = tf_coeffs(pf.tf)
    law = dataclasses.replace(base, F=TransferFunctionSpec(tuple(f['num']), tuple(f['den'])), H=cand.h, version=2)
    return Cascade(g, res, found, cand, pf, law, certify(ctx, law, s, samples=samples, seed=0))


def cascade_document(casc: Cascade, s: PressureSettings) -> dict[str, Any]:
    """The version-2 controller file of a cascade: the outer design's K, the refitted F, H, and
    the two-loop certificate with how the law was found."""
    law, h = casc.law, casc.chosen.h
    outer = controller_document(casc.outer, law.sensor_gain)
    design = outer['design']
    return {
        'version': 2, 'case': law.case, 'sensor_gain': law.sensor_gain,
        'K': {'num': list(law.K.num), 'den': list(law.K.den)}, 'F': {'num': list(law.F.num), 'den': list(law.F.den)},
        'pressure': {'signal': 'load_pressure', 'H': {'num': list(h.num), 'den': list(h.den)}},
        'source': {'K': f'pneuservo-design auto, cascade: {outer["source"]["K"]}, on the plants seen through the '
                        f'static pressure feedback g = {casc.gain:.6g} V/Pa (pressure/cascade.py)',
                   'F': 'the prefilter fit on the two-loop closed loops of the grid, K and H fixed '
                        '(pressure/cascade.py refit_prefilter)',
                   'H': 'g s/(s + w_h): g of the cascade (the lowest resonance of the set over the nominal k_q), '
                        'w_h from the case\'s corner grid (pressure/cascade.py choose_corner)'},
        'design': {
            'orders': {'K': law.K.order, 'F': law.F.order, 'H': h.order},
            'pressure_feedback': {'gain_v_per_pa': float(h.num[0]), 'corner_rad_s': float(h.den[1])},
            'weights': design['weights'],
            'cascade': {'inner_pressure_gain_v_per_pa': float(casc.gain), 'gamma': design['gamma'],
                        'provenance': design['provenance'],
                        'outer_worst_on_the_damped_set': design['verification']['worst']},
            'search': {'grid': f'g = {casc.gain:.6g} V/Pa x {len(casc.found)} log-spaced corners',
                       'evaluated': len(casc.found)},
            'certificate': casc.certificate.as_dict(),
            'date': datetime.date.today().isoformat(),
        },
    }
