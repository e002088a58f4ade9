"""The standard QFT design of one case, end to end, and the check of any controller against its
bounds.

Bounds (:mod:`pneuservo_design.qft.case`) -> automatic loop shaping
(:mod:`pneuservo_design.qft.shaping`) -> prefilter fitted so that every :math:`|F T_i|` lies
within :math:`[T_L, T_U]` in both domains
(:func:`pneuservo_design.tracking.prefilter.fit_prefilter`, the same fit as the H-infinity path)
-> verification on the case's grid (:func:`pneuservo_design.verify.linear.verify`).
"""
from __future__ import annotations

import datetime
import platform
from dataclasses import dataclass
from typing import Any

import control
import numpy as np

from ..controller_doc import certificate_doc, monic, tf_coeffs, verification_doc
from ..design_config import DesignCase, DesignConfig
from ..errors import DesignConfigError
from ..specs.qft_settings import QftSettings
from ..timeresp import step_family
from ..tracking.prefilter import Prefilter, TrackingProblem, fit_prefilter
from ..verify.linear import frequency_checks, verify
from .case import QftBounds, case_bounds
from .shaping import ShapingResult, shape_loop

__all__ = ['QftResult', 'minimal', 'settings_of', 'design_qft', 'check_against_bounds', 'qft_document']


def minimal(num: Any, den: Any, rtol: float = 1e-6) -> control.TransferFunction:
    """``num/den`` without pole-zero pairs closer than ``rtol`` relative (the same loop, lower order)."""
    z, p = list(np.roots(num)), list(np.roots(den))
    gain = float(np.asarray(num, float)[0] / np.asarray(den, float)[0])
    for zi in list(z):
        match = [pj for pj in p if abs(pj - zi) <= rtol * max(abs(zi), 1e-12)]
        if match:
            z.remove(zi)
            p.remove(match[0])
    return control.tf(gain * np.real(np.poly(z)) if z else [gain], np.real(np.poly(p)))


def settings_of(design: DesignConfig, case: str) -> QftSettings:
    """The case's ``qft`` settings, or a :class:`DesignConfigError` naming the missing block."""
    st = design.case(case).qft
    if st is None:
        raise DesignConfigError(f'{design.source}: cases.{case}.qft: missing; expected the QFT design settings '
                                '(frequencies, specs, controller structure)')
    return st


def check_against_bounds(bounds: QftBounds, num: Any, den: Any) -> dict[str, Any]:
    """Whether the loop :math:`L_0 = K P_0` of any K meets every spec at every design frequency
    (exactly, on every template point), how deep it enters the combined forbidden region on the
    phase grid, and whether every plant of the template set is stable in closed loop."""
    num, den = np.asarray(num, dtype=float), np.asarray(den, dtype=float)
    t = bounds.templates
    s = 1j * t.omega
    l0 = np.polyval(num, s) / np.polyval(den, s) * t.plants[0]
    met = bounds.met(l0)
    poles = t.plant_set.max_closed_loop_real(num, den)
    depth = bounds.depth(l0)
    return {'met': {k: all(v) for k, v in met.items()}, 'per_frequency': met,
            'omega': [float(w) for w in t.omega], 'depth_db': [float(d) for d in depth],
            'all_met': bool(all(all(v) for v in met.values())),
            'nominal_stable': bool(poles[0] < 0), 'robust_stable': bool(np.all(poles < 0)),
            'unstable_plants': int(np.sum(poles >= 0)), 'plants': int(poles.size)}


@dataclass(frozen=True)
class QftResult:
    """One case's QFT design: the bounds, the shaped K, the prefilter, the checks and the verification."""

    case: str
    seed: int
    settings: QftSettings
    bounds: QftBounds
    shaping: ShapingResult
    prefilter: Prefilter
    check: dict[str, Any]
    verification: dict[str, Any]

    @property
    def k(self) -> control.TransferFunction:
        """K with coinciding poles and zeros cancelled (the search may park a pair on the box edge)."""
        return minimal(self.shaping.num, self.shaping.den)


def design_qft(design: DesignConfig, case: str, *, seed: int = 0, workers: int = 1,
               progress: bool = False) -> QftResult:
    """Bounds, loop shaping (seeded), prefilter and verification of ``case``."""
    st = settings_of(design, case)
    ctx = DesignCase(design, design.case(case))
    bounds = case_bounds(ctx, st, seed=0, progress=progress, workers=workers)
    shaped = shape_loop(bounds, st, seed=seed, workers=workers, progress=progress)
    k = minimal(shaped.num, shaped.den)
    t, y_t = step_family(ctx.plants, control.ss(k), None, ctx.case.horizon, ctx.design.dt)
    fc = frequency_checks(ctx, k)
    # the fit filters sampled steps (Tustin), which leads a steep rise by about half a sample; it
    # aims inside the envelope (tolerance 0) so that the exact verification's tolerance covers that
    problem = TrackingProblem(ctx.omega, fc.t_resp, t, y_t, ctx.case.bounds, 0.0)
    pf = fit_prefilter(problem, ctx.case.bounds, st.prefilter_zeros, st.prefilter_poles, st.tau_range,
                       targets=st.constraints)
    return QftResult(case, seed, st, bounds, shaped, pf, check_against_bounds(bounds, k.num[0][0], k.den[0][0]),
                     verify(ctx, k, pf.tf))


def qft_document(result: QftResult, sensor_gain: float) -> dict[str, Any]:
    """The controller YAML content (the format every node and command reads) with QFT provenance."""
    st = result.settings
    v = result.verification
    structure = {'real_zeros': st.real_zeros, 'real_poles': st.real_poles, 'complex_zeros': st.complex_zeros,
                 'complex_poles': st.complex_poles}
    return {
        'case': result.case, 'sensor_gain': float(sensor_gain),
        'K': monic(tf_coeffs(result.k)), 'F': tf_coeffs(result.prefilter.tf),
        'source': {'K': f'pneuservo-design qft --case {result.case} --seed {result.seed} (standard QFT: bounds on the '
                        'Nichols chart, automatic loop shaping for the least high-frequency gain)',
                   'F': 'pneuservo-design prefilter fit (QFT tracking bounds, both domains)'},
        'design': {
            'method': 'standard QFT', 'structure': structure,
            'parameters': [float(x) for x in result.shaping.x], 'k_hf': result.shaping.info['k_hf'],
            'specs': {'ms': st.ms, 'gm_db': st.gm_db, 'pm_deg': st.pm_deg, 'tracking_fraction': st.tracking_fraction,
                      'frequencies': list(st.frequencies)},
            'bounds_check': {k: result.check[k] for k in ('met', 'all_met', 'nominal_stable', 'robust_stable')},
            'wm': certificate_doc(v),
            'provenance': {'seed': result.seed, 'swarm': st.swarm, 'iterations': st.iterations,
                           'evaluations': result.shaping.pso.evaluations, 'date': datetime.date.today().isoformat(),
                           'python': platform.python_version()},
            'verification': verification_doc(v),
        },
    }
