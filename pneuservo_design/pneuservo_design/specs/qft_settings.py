r"""Settings of the standard QFT design of one case (``cases.<case>.qft`` in design.yaml), validated.

Every specification is optional; a missing key means the spec is not imposed. Magnitude bounds
are in dB (of the closed-loop function named), the load bound in m/N, margins in dB and degrees.
The output-disturbance bound is a function of frequency,
:math:`|S(j\omega)| \le M\,\omega/\sqrt{\omega^2 + \omega_c^2}` (``db`` = :math:`20\log M`,
``corner_rad_s`` = :math:`\omega_c`, 0 for a constant bound): below the corner it asks for loop
gain :math:`\gtrsim \omega_c/\omega` from every plant, i.e. a disturbance-rejection bandwidth.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pneuservo_sim.document import Document

from ..errors import DesignConfigError

__all__ = ['QftSettings', 'parse_qft', 'margin_ms']

_KEYS = {'frequencies', 'stability_points', 'phase_step_deg', 'samples', 'stability', 'stability_below', 'tracking',
         'tracking_fraction', 'output_disturbance', 'input_disturbance_m_per_n', 'control_effort_db', 'controller',
         'prefilter', 'pso', 'paper', 'constraints'}
_CONTROLLER = {'real_zeros', 'real_poles', 'complex_zeros', 'complex_poles', 'gain', 'corners_rad_s', 'damping'}


@dataclass(frozen=True)
class QftSettings:
    """One case's QFT design problem: design frequencies, specs, the fixed controller structure and
    the search. ``ms`` is :math:`M_s` from the stability margins (:func:`margin_ms`). Every spec
    but tracking also holds at ``stability_points`` log-spaced frequencies over the design range
    and at the set's resonances (:func:`pneuservo_design.qft.case.case_bounds`): a lightly damped
    template changes fast near them."""

    frequencies: tuple[float, ...]
    stability_points: int = 40
    phase_step_deg: float = 1.0
    samples: int = 2000
    gm_db: float | None = None
    pm_deg: float | None = None
    below_rad_s: float = 0.0                    # below this frequency the margins of ``below`` hold
    below_gm_db: float | None = None
    below_pm_deg: float | None = None
    tracking: bool = True
    tracking_fraction: float = 1.0
    output_disturbance_db: float | None = None
    output_disturbance_corner_rad_s: float = 0.0
    input_disturbance_m_per_n: float | None = None
    control_effort_db: float | None = None
    real_zeros: int = 1
    real_poles: int = 2
    complex_zeros: int = 0
    complex_poles: int = 0
    gain: tuple[float, float] = (1e-3, 1e3)
    corners_rad_s: tuple[float, float] = (0.1, 1e4)
    damping: tuple[float, float] = (0.05, 2.0)
    prefilter_zeros: int = 1
    prefilter_poles: int = 2
    tau_range: tuple[float, float] = (2e-3, 3.0)
    swarm: int = 24
    iterations: int = 60
    paper: Mapping[str, float] | None = None        # Table 3's standard-QFT column
    constraints: Mapping[str, float] | None = None  # prefilter targets (rise/settling/overshoot)

    @property
    def ms(self) -> float | None:
        return None if self.gm_db is None and self.pm_deg is None else margin_ms(self.gm_db, self.pm_deg)

    def ms_at(self, omega: float) -> float | None:
        """:math:`M_s` at ``omega``: the tighter of the everywhere margins and, below
        ``below_rad_s``, the ``stability_below`` margins (a loop may peak more at the resonances
        than near its crossover, where the peak costs tracking)."""
        out = [m for m in (self.ms,) if m is not None]
        if omega <= self.below_rad_s and (self.below_gm_db is not None or self.below_pm_deg is not None):
            out.append(margin_ms(self.below_gm_db, self.below_pm_deg))
        return min(out) if out else None

    @property
    def order(self) -> int:
        """The controller's order (poles, complex pairs counted twice)."""
        return self.real_poles + 2 * self.complex_poles

    @property
    def dims(self) -> int:
        """Parameters of the structure: gain, real corners, (corner, damping) per complex pair."""
        return 1 + self.real_zeros + self.real_poles + 2 * (self.complex_zeros + self.complex_poles)


def _range(d: Mapping[str, Any], key: str, where: str, default: tuple[float, float]) -> tuple[float, float]:
    return Document(d, where, DesignConfigError).positive_range(key, list(default))


def parse_qft(d: Any, where: str) -> QftSettings:
    """Validate a case's ``qft`` mapping; errors name the key, the value and what was expected."""
    if not isinstance(d, Mapping):
        raise DesignConfigError(f'{where}: expected a mapping, got {d!r}')
    unknown = sorted(set(d) - _KEYS)
    if unknown:
        raise DesignConfigError(f'{where}: unknown key(s) {unknown}; expected {sorted(_KEYS)}')
    doc = Document(d, where, DesignConfigError)
    freqs = d.get('frequencies')
    if (not isinstance(freqs, list) or not freqs
            or not all(isinstance(w, (int, float)) and math.isfinite(w) and w > 0 for w in freqs)):
        raise DesignConfigError(f'{where}.frequencies = {freqs!r}: expected a non-empty list of frequencies > 0 rad/s')
    if sorted(set(freqs)) != list(freqs):
        raise DesignConfigError(f'{where}.frequencies = {freqs!r}: expected increasing, without repeats')
    stab = d.get('stability') or {}
    if not isinstance(stab, Mapping) or set(stab) - {'gm_db', 'pm_deg'}:
        raise DesignConfigError(f'{where}.stability = {stab!r}: expected {{gm_db: dB, pm_deg: deg}}')
    sdoc = Document(stab, f'{where}.stability', DesignConfigError)
    gm = sdoc.number('gm_db', 0.0, 60.0, lo_open=True) if 'gm_db' in stab else None
    pm = sdoc.number('pm_deg', 0.0, 179.0, lo_open=True) if 'pm_deg' in stab else None
    opt: dict[str, float] = {}
    if 'stability_below' in d:
        sb = d['stability_below']
        if not isinstance(sb, Mapping) or 'rad_s' not in sb or set(sb) - {'rad_s', 'gm_db', 'pm_deg'}:
            raise DesignConfigError(f'{where}.stability_below = {sb!r}: expected {{rad_s: frequency, gm_db: dB, '
                                    'pm_deg: deg}}')
        bdoc = Document(sb, f'{where}.stability_below', DesignConfigError)
        opt['below_rad_s'] = bdoc.number('rad_s', 0.0, 1e6, lo_open=True)
        if 'gm_db' in sb:
            opt['below_gm_db'] = bdoc.number('gm_db', 0.0, 60.0, lo_open=True)
        if 'pm_deg' in sb:
            opt['below_pm_deg'] = bdoc.number('pm_deg', 0.0, 179.0, lo_open=True)
    if 'control_effort_db' in d:
        opt['control_effort_db'] = doc.number('control_effort_db', -200.0, 200.0)
    if 'output_disturbance' in d:
        od = d['output_disturbance']
        if not isinstance(od, Mapping) or set(od) - {'db', 'corner_rad_s'} or 'db' not in od:
            raise DesignConfigError(f'{where}.output_disturbance = {od!r}: expected {{db: peak of |S| in dB, '
                                    'corner_rad_s: below it the bound falls as w/corner (optional)}}')
        odoc = Document(od, f'{where}.output_disturbance', DesignConfigError)
        opt['output_disturbance_db'] = odoc.number('db', -200.0, 200.0)
        opt['output_disturbance_corner_rad_s'] = odoc.number('corner_rad_s', 0.0, 1e6, 0.0, lo_open=False)
    if 'input_disturbance_m_per_n' in d:
        opt['input_disturbance_m_per_n'] = doc.number('input_disturbance_m_per_n', 0.0, 1.0, lo_open=True)
    c = d.get('controller') or {}
    if not isinstance(c, Mapping) or set(c) - _CONTROLLER:
        raise DesignConfigError(f'{where}.controller: unknown key(s) {sorted(set(c) - _CONTROLLER)}; expected '
                                f'{sorted(_CONTROLLER)}')
    cd = Document(c, f'{where}.controller', DesignConfigError)
    counts = {k: cd.integer(k, 0, 6, default) for k, default in
              (('real_zeros', 1), ('real_poles', 2), ('complex_zeros', 0), ('complex_poles', 0))}
    if counts['real_zeros'] + 2 * counts['complex_zeros'] > counts['real_poles'] + 2 * counts['complex_poles']:
        raise DesignConfigError(f'{where}.controller = {dict(c)!r}: more zeros than poles; expected a proper K')
    if counts['real_poles'] + counts['complex_poles'] == 0:
        raise DesignConfigError(f'{where}.controller: expected at least one pole')
    pre = d.get('prefilter') or {}
    pdoc = Document(pre, f'{where}.prefilter', DesignConfigError)
    pso = d.get('pso') or {}
    odoc = Document(pso, f'{where}.pso', DesignConfigError)
    return QftSettings(
        frequencies=tuple(float(w) for w in freqs), stability_points=doc.integer('stability_points', 0, 1000, 40),
        phase_step_deg=doc.number('phase_step_deg', 0.0, 5.0, 1.0, lo_open=True),
        samples=doc.integer('samples', 0, 100000, 2000), gm_db=gm, pm_deg=pm, tracking=bool(d.get('tracking', True)),
        tracking_fraction=doc.number('tracking_fraction', 0.0, 1.0, 1.0, lo_open=True),
        **opt, **counts,
        gain=_range(c, 'gain', f'{where}.controller', (1e-3, 1e3)),
        corners_rad_s=_range(c, 'corners_rad_s', f'{where}.controller', (0.1, 1e4)),
        damping=_range(c, 'damping', f'{where}.controller', (0.05, 2.0)),
        prefilter_zeros=pdoc.integer('zeros', 0, 4, 1), prefilter_poles=pdoc.integer('poles', 1, 4, 2),
        tau_range=_range(pre, 'tau_range', f'{where}.prefilter', (2e-3, 3.0)),
        swarm=odoc.integer('swarm', 2, 1000, 24), iterations=odoc.integer('iterations', 1, 10000, 60),
        paper=dict(d['paper']) if 'paper' in d else None,
        constraints=dict(d['constraints']) if 'constraints' in d else None)


def margin_ms(gm_db: float | None = None, pm_deg: float | None = None) -> float:
    """The :math:`M_s` of a gain/phase-margin requirement: :math:`|T| \\le M` guarantees
    GM :math:`\\ge 20\\log_{10}(1 + 1/M)` and PM :math:`\\ge 2\\arcsin(1/(2M))`; the smaller
    :math:`M` of the two asked for."""
    ms = []
    if gm_db is not None:
        if not gm_db > 0:
            raise DesignConfigError(f'gm_db: expected a gain margin > 0 dB, got {gm_db!r}')
        ms.append(1.0 / (10 ** (gm_db / 20) - 1.0))
    if pm_deg is not None:
        if not 0 < pm_deg < 180:
            raise DesignConfigError(f'pm_deg: expected a phase margin in (0, 180) deg, got {pm_deg!r}')
        ms.append(1.0 / (2.0 * math.sin(math.radians(pm_deg) / 2.0)))
    if not ms:
        raise DesignConfigError('margin_ms: give gm_db, pm_deg or both')
    return min(ms)
