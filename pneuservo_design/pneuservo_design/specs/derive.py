r"""A design case from the specs alone: tracking bounds, starting weights and search boxes.

Every formula below is a starting point the PSO and the prefilter fit work from; the rows of the
spec (:mod:`.spec_file`) are what the design is held to. With :math:`t_r` the rise time (0 -> 90 %),
:math:`t_s` the 2 % settling time and :math:`M_p` the overshoot (%) of the spec.

The bounds are QFT's tracking envelope, looser than the rows, as the paper's are: its T_L and T_U
(eqs 27-30) rise in 0.662 / 0.194 s (small) and 1.78 / 0.507 s (wide) where Table 3 asks 0.292 and
1.03 s, and T_U overshoots by 10 %; the rows themselves are held as separate constraints (the
targets below). The derived bounds have that shape, with ratios of their own:

* **Lower bound** (the slowest step allowed), four equal poles, rising in :math:`\rho_L t_r`,
  :math:`\rho_L` = :data:`LOWER_RATIO` = 1.25, tighter than the paper's 2.27 (small) and 1.73
  (wide): the PSO cost weighs the bounds a hundred times the rows, and on examples/cyl50x200
  a T_L rising in 2 t_r left the worst rise at 0.78 s for a spec of 0.5 s, 1.25 t_r at 0.58 s:

  .. math:: T_L(s) = \frac{1}{(\tau_L s + 1)^4}, \qquad \tau_L = \rho_L t_r / x_{90},

  with :math:`x_{90} = 6.6808` the solution of :math:`1 - e^{-x}(1 + x + x^2/2 + x^3/6) = 0.9`.
  Four poles, as eq 27's T_L has, because the loop's step starts as :math:`t^4` (the plant's
  three poles over its gain, the prefilter's one more pole than zeros): a lower bound of less
  relative degree starts above every response (with a critically damped pair the PSO on
  examples/cyl50x200 met the bound nowhere before 0.15 s).
* **Upper bound** (the fastest step allowed), a second-order system

  .. math:: T_U(s) = \frac{\omega_U^2}{s^2 + 2\zeta_U\omega_U s + \omega_U^2}, \qquad
            \zeta_U = \frac{-\ln m}{\sqrt{\pi^2 + \ln^2 m}},\ m = \frac{\max(M_p, 10)}{100},

  overshooting by the spec's overshoot or 10 % (the paper's T_U: 10.2 % and 9.8 %), whichever is
  larger, with :math:`\omega_U` such that it rises in :math:`t_r/\rho_U`, :math:`\rho_U` =
  :data:`UPPER_RATIO` = 3, looser than the paper's 1.51 (small) and 2.03 (wide): with 1.75 the
  PSO on examples/cyl50x200 traded the rows for the bound (worst rise 0.765 s against 0.694 s).
* **Weights** (eqs 16-17), the paper's small-case Table 2 with its two frequencies scaled by the
  bandwidth ratio :math:`r = 0.292\,\mathrm{s} / t_r` (Table 3's small rise time over the spec's):
  :math:`w_c = 12.5 r`, :math:`w_{bc} = 50 r`; :math:`\beta, a, \zeta_1, \zeta_2, M_u` as printed.
  The wide case's Table 2, scaled alike by :math:`1.03\,\mathrm{s}/t_r`, is a second start of the
  PSO (``starts``): a mass range with a lightly damped heavy end resembles the wide set more.
* **Search box** of the PSO: :math:`w_c \in [w_c/12.5, 4.8 w_c]`, :math:`w_{bc} \in [w_{bc}/25,
  6 w_{bc}]` (the paper's small box relative to Table 2), the other five as the paper's small box.
* **Targets** of the PSO cost and the prefilter fit: the rows with a margin, times times 0.975,
  overshoot times 0.9, GM + 0.05 dB, PM + 0.3 deg (the margins design.yaml gives the paper's small
  case: 0.285/0.292 s, 6.4/6.35 dB).
* **Pressure feedback** (``pressure``, :mod:`pneuservo_design.pressure`), the search where the load
  goal needs it: :math:`H = g s/(s + w_h)` on :math:`P_L` with the pressure loop's crossover
  :math:`g\,2nRTK/V_o` between 3 and 60 rad/s (the paper's cylinder: g from 0.94e-6 to 1.9e-5 V/Pa,
  design.yaml's 1e-6 to 2e-5) and :math:`w_h` from 1 to 100 rad/s, 12 x 12 log-spaced pairs; the
  position margins the spec's, the pressure loop's 6 dB and 45 deg, the spec's load step; the
  transducer lag of plant.yaml (1 kHz if it gives none) and gain errors of 1 %.
* **Horizon** of the step and load checks: :math:`\max(4 t_s, 2 t_{rec}, 1\,\mathrm{s})`, rounded up
  to 0.5 s (the paper's cases: 2.5 s and 5.5 s, where design.yaml gives 3 s and 6 s): the load check
  sees twice the recovery asked for, so a miss reads as a time, not as never.

The result is a design.yaml document (:func:`design_document`): written beside the design, it
is the explicit record of what was derived and can be edited and given back as input.
"""
from __future__ import annotations

import math
from typing import Any

from scipy.optimize import brentq

from .spec_file import Specs

__all__ = ['LOWER_RATIO', 'UPPER_RATIO', 'UPPER_OVERSHOOT_PCT', 'X90', 'lower_bound', 'upper_bound', 'starting_weights',
           'wide_start', 'search_box', 'targets', 'horizon', 'pressure_settings', 'case_document', 'design_document',
           'COMMON', 'PSO']

LOWER_RATIO = 1.25
UPPER_RATIO = 3.0
UPPER_OVERSHOOT_PCT = 10.0
X90 = 6.680783068255864      # 1 - e^-x (1 + x + x^2/2 + x^3/6) = 0.9

#: the paper's small case, the scale the weights start from (Table 2, Table 3, its search box)
_PAPER_RISE_S = 0.292
_TABLE2 = {'beta': 100.0, 'a': 2.8e-2, 'wc': 12.5, 'zeta1': 1.8, 'zeta2': 4.96, 'wbc': 50.0, 'Mu': 15.0}
_TABLE2_WIDE = {'beta': 3.5725, 'a': 1.3e-2, 'wc': 4.94, 'zeta1': 1.38, 'zeta2': 16.1242, 'wbc': 10.01, 'Mu': 11.001}
_PAPER_WIDE_RISE_S = 1.03
_BOX = {'beta': (1.0, 300.0), 'a': (1.0e-3, 0.5), 'zeta1': (0.2, 10.0), 'zeta2': (0.2, 40.0), 'Mu': (1.0, 60.0)}
_FREQ_BOX = {'wc': (1 / 12.5, 4.8), 'wbc': (1 / 25.0, 6.0)}

#: design.yaml's common block and PSO settings, as the paper's cases use them
COMMON: dict[str, Any] = {'shift': 0.1, 'epsilon': 1.0e-3, 'frequency': {'min': 1.0e-2, 'max': 1.0e4, 'points': 500},
                          'qft_form': 'db', 'wm_order': 2, 'wm_certificate_order': 3, 'dt': 1.0e-3,
                          'pso_dt': 5.0e-3, 'time_tolerance': 1.0e-3}
PSO: dict[str, Any] = {'method': 'constricted', 'swarm': 10, 'iterations': 40, 'seed': 0,
                       'constricted': {'chi': 0.7298, 'c1': 2.05, 'c2': 2.05},
                       'refine': {'swarm': 8, 'iterations': 15, 'window': 0.7, 'polish': 200}}


def _sig(x: float) -> float:
    """``x`` to 6 significant digits: the derived numbers are written to YAML as a user reads them."""
    return float(f'{x:.6g}')


def lower_bound(specs: Specs) -> dict[str, Any]:
    """:math:`T_L` of the module notes as design.yaml's ``{num, den}`` (factors)."""
    tau = LOWER_RATIO * specs.rise_time_s / X90
    p = _sig(1.0 / tau)
    return {'num': [_sig(p ** 4)], 'den': [[1, p]] * 4}


def _rise_unit(zeta: float) -> float:
    """0 -> 90 % rise time of :math:`1/(s^2 + 2\\zeta s + 1)` (rad)."""
    def step(t: float) -> float:
        wd = math.sqrt(1.0 - zeta * zeta)
        return 1.0 - math.exp(-zeta * t) * (math.cos(wd * t) + zeta / wd * math.sin(wd * t)) - 0.9
    return float(brentq(step, 1e-9, math.pi / math.sqrt(1.0 - zeta * zeta)))


def upper_bound(specs: Specs) -> dict[str, Any]:
    """:math:`T_U` of the module notes as design.yaml's ``{num, den}``."""
    m = max(specs.overshoot_pct, UPPER_OVERSHOOT_PCT) / 100.0
    zeta = -math.log(m) / math.sqrt(math.pi ** 2 + math.log(m) ** 2)
    w = _sig(_rise_unit(zeta) * UPPER_RATIO / specs.rise_time_s)
    return {'num': [_sig(w * w)], 'den': [1, _sig(2.0 * zeta * w), _sig(w * w)]}


def _scaled(table: dict[str, float], paper_rise_s: float, specs: Specs) -> dict[str, float]:
    """A Table 2 row with its two frequencies times the bandwidth ratio (its case's rise time over the spec's)."""
    r = paper_rise_s / specs.rise_time_s
    return {k: _sig(v * r) if k in _FREQ_BOX else v for k, v in table.items()}


def starting_weights(specs: Specs) -> dict[str, float]:
    """Table 2's small case with :math:`w_c, w_{bc}` times :math:`r = 0.292/t_r`."""
    return _scaled(_TABLE2, _PAPER_RISE_S, specs)


def wide_start(specs: Specs) -> dict[str, float]:
    """Table 2's wide case with :math:`w_c, w_{bc}` times :math:`1.03/t_r`."""
    return _scaled(_TABLE2_WIDE, _PAPER_WIDE_RISE_S, specs)


def search_box(specs: Specs) -> dict[str, list[float]]:
    """The PSO box of the seven weights (module notes)."""
    w = starting_weights(specs)
    box = {k: [lo, hi] for k, (lo, hi) in _BOX.items()}
    for k, (lo, hi) in _FREQ_BOX.items():
        box[k] = [_sig(w[k] * lo), _sig(w[k] * hi)]
    return {k: box[k] for k in _TABLE2}


def targets(specs: Specs) -> dict[str, float]:
    """The rows with the design margin (module notes): what the PSO cost and the prefilter aim at."""
    r = specs.rows
    return {'gm_db': _sig(r['gm_db'] + 0.05), 'pm_deg': _sig(r['pm_deg'] + 0.3),
            'rise_time_s': _sig(0.975 * r['rise_time_s']), 'settling_time_s': _sig(0.975 * r['settling_time_s']),
            'overshoot_pct': _sig(0.9 * r['overshoot_pct'])}


def horizon(specs: Specs) -> float:
    """:math:`\\max(4 t_s, 2 t_{rec}, 1)` rounded up to 0.5 s."""
    h = max(4.0 * specs.settling_time_s, 2.0 * specs.load.recovery_s, 1.0)
    return math.ceil(2.0 * h - 1e-9) / 2.0


def pressure_settings(specs: Specs, plant: Any) -> dict[str, Any]:
    """The ``pressure`` block of the case (module notes) for the nominal plant ``plant``
    (:class:`pneuservo_sim.params.PlantParams`)."""
    per_g = 2.0 * plant.polytropic_exponent * plant.gas_constant * plant.temperature * plant.valve_gain / plant.volume_mid
    r = specs.rows
    return {'base': specs.case, 'gain_v_per_pa': [_sig(3.0 / per_g), _sig(60.0 / per_g)], 'corner_rad_s': [1.0, 100.0],
            'points': 12,
            'margins': {'position_gm_db': r['gm_db'], 'position_pm_deg': r['pm_deg'], 'pressure_gm_db': 6.0,
                        'pressure_pm_deg': 45.0},
            'load': {'force_n': specs.load.force_n, 'band_m': specs.load.band_m, 'recovery_s': specs.load.recovery_s},
            'transducer_bandwidth_hz': plant.pressure_bandwidth or 1000.0, 'gain_errors': [0.99, 1.01]}


# the paper's small QFT design grid (design.yaml, rad/s), scaled like the weights
_QFT_GRID = (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50, 70, 100, 150, 200, 300, 500, 1000, 3000, 10000)


def qft_settings(specs: Specs) -> dict[str, Any]:
    r"""The ``qft`` block of the case: the standard QFT design (:mod:`pneuservo_design.qft`) of the
    spec, as design.yaml gives the paper's small case, with its design frequencies below
    1000 rad/s scaled by :math:`r = 0.292\,\mathrm{s}/t_r` (the ones above, where only the margins
    bind, kept), the spec's margins as the stability bound, the rows with the design margin
    (:func:`targets`) as the time constraints, and the controller's structure within the spec's
    order: one real zero and up to two real poles, the prefilter as the H-infinity design's."""
    r = _PAPER_RISE_S / specs.rise_time_s
    grid = sorted({_sig(f * r) for f in _QFT_GRID if f < 1000} | {f for f in _QFT_GRID if f >= 1000})
    t = targets(specs)
    order = int(specs.rows['order'])
    return {'frequencies': [float(f) for f in grid], 'stability_points': 150, 'phase_step_deg': 1.0, 'samples': 2000,
            'stability': {'gm_db': float(specs.rows['gm_db']), 'pm_deg': float(specs.rows['pm_deg'])},
            'tracking': True, 'tracking_fraction': 0.5,
            'controller': {'real_zeros': min(1, order - 1), 'real_poles': min(2, order), 'complex_zeros': 0,
                           'complex_poles': 0, 'gain': [1.0e-3, 100.0], 'corners_rad_s': [_sig(0.1 * r), 3000.0],
                           'damping': [0.3, 2.0]},
            'prefilter': {'zeros': 2, 'poles': 3, 'tau_range': [2.0e-3, max(3.0, _sig(2.0 * specs.settling_time_s))]},
            'pso': {'swarm': 24, 'iterations': 60},
            'constraints': {k: t[k] for k in ('rise_time_s', 'settling_time_s', 'overshoot_pct')}}


def case_document(specs: Specs, plant: Any = None) -> dict[str, Any]:
    """The ``cases.<case>`` block of design.yaml for ``specs``: the spec's bounds if it gives them,
    else :func:`lower_bound`/:func:`upper_bound`; the spec's rows as the case's table; with the
    nominal ``plant``, the :func:`pressure_settings` too."""
    bounds = dict(specs.bounds) if specs.bounds is not None else {'T_L': lower_bound(specs), 'T_U': upper_bound(specs)}
    bounds.setdefault('lower_floor', 0.1)
    load = specs.load
    return {
        'horizon': horizon(specs),
        'bounds': bounds,
        'table2': starting_weights(specs),
        'starts': [wide_start(specs)],
        'table3': dict(specs.rows),
        'controller_order': int(specs.rows['order']),
        'prefilter': {'zeros': 2, 'poles': 3, 'tau_range': [2.0e-3, max(3.0, _sig(2.0 * specs.settling_time_s))]},
        'search': search_box(specs),
        'constraints': targets(specs),
        'load': {'force_n': load.force_n, 'band_m': load.band_m, 'recovery_s': load.recovery_s},
        'qft': qft_settings(specs),
        **({'pressure': pressure_settings(specs, plant)} if plant is not None else {}),
    }


def design_document(specs: Specs, plant: Any = None) -> dict[str, Any]:
    """A whole design.yaml (``common``, ``cases`` with the one case, ``pso``) for ``specs`` (and the
    nominal ``plant``, for the pressure settings); the spec's ``search`` (swarm, iterations, seed)
    replaces the PSO defaults."""
    pso = {**PSO, **dict(specs.search)}
    return {'common': dict(COMMON), 'cases': {specs.case: case_document(specs, plant)}, 'pso': pso}
