"""Design report: PNG plots in the spirit of the paper's Figs 8-13 and a markdown page embedding them."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import control
import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec

from pneuservo_sim import numfmt

from ..design_config import DesignConfig
from ..freq import tf_response
from ..specs.weights import control_weight, performance_weight
from ..timeresp import STEADY_ERROR_FLOOR_M, load_step_family, step_family
from ..verify.case import controller_case, design_weights
from ..verify.linear import verify

__all__ = ['write_report']


def _db(x: np.ndarray) -> np.ndarray:
    return 20 * np.log10(np.maximum(np.abs(x), 1e-300))


def write_report(spec: ControllerSpec, design: DesignConfig, out: Path) -> Path:
    """Write ``bode.png``, ``sensitivity.png``, ``weighted.png``, ``steps.png``, ``load.png``, ``nichols.png`` and
    ``report.md`` for ``spec`` on its case's grid into ``out``; returns the markdown path."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    case = controller_case(design, spec)
    k = control.tf(spec.K.num, spec.K.den)
    f = control.tf(spec.F.num, spec.F.den)
    w = design_weights(spec, case)
    om = case.omega
    kr = tf_response(k, om)
    loop = kr[None, :] * case.plant_response
    s, t = 1 / (1 + loop), loop / (1 + loop)
    wp = tf_response(performance_weight(w.beta, w.a, w.wc, w.zeta1, w.zeta2), om)
    wu = tf_response(control_weight(w.wbc, w.Mu, design.epsilon), om)
    wm = tf_response(case.wm.tf, om)
    figs = {}

    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for lab, h in (('L', loop[0]), ('S', s[0]), ('T', t[0])):
        ax[0].semilogx(om, _db(h), label=lab)
        ax[1].semilogx(om, np.degrees(np.unwrap(np.angle(h))), label=lab)
    ax[0].set_ylabel('magnitude (dB)')
    ax[1].set_ylabel('phase (deg)')
    ax[1].set_xlabel('frequency (rad/s)')
    ax[0].legend()
    ax[0].set_ylim(-80, 80)
    ax[0].set_title(f'{spec.name}: nominal L, S, T (Fig 8)')
    for a in ax:
        a.grid(True, which='both', alpha=0.3)
    figs['bode'] = fig

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.set_xscale('log')
    _family(ax, om, _db(s[1:]), color='0.75', lw=0.6)
    ax.semilogx(om, _db(s[0]), 'C0', label='|S| nominal (grey: grid)')
    ax.semilogx(om, -_db(wp), 'C3--', label='1/|W_p|')
    ax.set_ylim(-60, 20)
    ax.set(xlabel='frequency (rad/s)', ylabel='dB', title='sensitivity under the performance bound (Fig 10)')
    ax.legend(loc='lower right')
    ax.grid(True, which='both', alpha=0.3)
    figs['sensitivity'] = fig

    fig, ax = plt.subplots(figsize=(8, 4.5))
    sig = np.sqrt(np.abs(wp * s[0]) ** 2 + np.abs(wu * kr * s[0]) ** 2 + np.abs(wm * t[0]) ** 2)
    ax.semilogx(om, sig, 'C0', label='sigma_max [W_p S; W_u K S; W_m T]')
    ax.semilogx(om, np.abs(wm * t[0]), 'C2:', label='|W_m T| (robust stability)')
    ax.axhline(1.0, color='k', lw=0.8)
    ax.set(xlabel='frequency (rad/s)', ylabel='gain', title='weighted closed loop, nominal (Fig 9)')
    ax.legend()
    ax.grid(True, which='both', alpha=0.3)
    figs['weighted'] = fig

    load = case.case.load
    if spec.H is None:
        tt, y = step_family(case.plants, control.ss(k), control.ss(f), case.case.horizon, design.dt)
        tl, yl_, _ = load_step_family(case.plants, control.ss(k), load.force_n, case.case.horizon, design.dt)
    else:                            # both loops closed, exactly (the frequency plots are K's own loop)
        tt, y, tl, yl_ = _two_loop_steps(spec, case, load.force_n)
    yl, yu = case.case.bounds.steps(tt)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    _family(ax, tt, y[1:], color='0.6', lw=0.6)
    ax.plot(tt, y[0], 'C0', label='nominal (grey: grid)')
    ax.plot(tt, yl, 'k--', label='T_L')
    ax.plot(tt, yu, 'k-.', label='T_U')
    ax.set(xlabel='time (s)', ylabel='y / r', title='step responses F T of the perturbed set (Fig 13)')
    ax.legend(loc='lower right')
    ax.grid(True, alpha=0.3)
    figs['steps'] = fig

    fig, ax = plt.subplots(figsize=(8, 4.5))
    _family(ax, tl, 1e3 * yl_[1:], color='0.6', lw=0.6)
    ax.plot(tl, 1e3 * yl_[0], 'C0', label='nominal (grey: grid)')
    for sign in (1, -1):
        ax.axhline(sign * 1e3 * load.band_m, color='k', ls='--', lw=0.8)
    ax.axvline(load.recovery_s, color='C3', ls=':', label=f'recovery goal {load.recovery_s:g} s')
    ax.set(xlabel='time after the load step (s)', ylabel='position error (mm)',
           title=f'{load.force_n:g} N load step over the set (band +/- {1e3 * load.band_m:g} mm)')
    ax.legend(loc='upper right')
    ax.grid(True, alpha=0.3)
    figs['load'] = fig

    fig, ax = plt.subplots(figsize=(7, 6))
    sel = (om > 0.1) & (om < 2e3)
    ph = np.degrees(np.unwrap(np.angle(loop[:, sel]), axis=1))
    _family(ax, ph[1:], _db(loop[1:, sel]), color='0.7', lw=0.5)
    ax.plot(ph[0], _db(loop[0, sel]), color='C0', lw=1.2)
    ax.plot([-180], [0], 'r+', ms=14, mew=2)
    ax.set(xlabel='open-loop phase (deg)', ylabel='open-loop gain (dB)', title='Nichols chart of L over the set',
           ylim=(-40, 40), xlim=(-450, 0))
    ax.grid(True, alpha=0.3)
    figs['nichols'] = fig

    for name, fg in figs.items():
        fg.tight_layout()
        fg.savefig(out / f'{name}.png', dpi=110)
        plt.close(fg)

    v = verify(case, k, f, w)
    md = [f'# Design report: {spec.name} ({spec.case} load range)', '',
          f'Controller file `{spec.path}`; K order {spec.K.order}, F order {spec.F.order}; '
          f'{v["plants"]} plants of the grid plus the nominal.', '',
          '| quantity | Table 3 | nominal | worst case |', '|---|---|---|---|']
    t3 = case.case.table3
    keys = ('rise_time_s', 'rise_time_10_90_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg',
            'peak_s', 'peak_t', 'wm_t_inf', 'wp_s_inf', 'wu_ks_inf', 'load_peak_m', 'load_recovery_s',
            'load_steady_error_m', 'order')
    if spec.H is not None:
        seen = (f'the plants seen through the static pressure feedback g = {spec.design.inner_pressure_gain:.4g} V/Pa '
                'it was designed around' if spec.design.inner_pressure_gain else 'the bare plants')
        md[2:2] = [f'The law has pressure feedback H (order {spec.H.order}). The table and the frequency plots are '
                   f'K\'s own loop on {seen}, without its load rows; the step and load plots close both loops '
                   '(pneuservo_design/pressure/loop.py). The two-loop worst case is the file\'s certificate.', '']
        keys = keys[:11] + keys[14:]
    for key in keys:
        md.append(f'| {key} | {_cell(key, t3.get(key))} | {_cell(key, v["nominal"][key])} | '
                  f'{_cell(key, v["worst"][key])} |')
    b = v['bounds']
    md += ['', f'- tracking bounds, frequency domain: **{"met" if b["freq_ok"] else "not met"}** '
           f'(worst {b["freq_worst_db"]:+.2f} dB at {b["freq_worst_at_rad_s"]:.3g} rad/s)',
           f'- tracking bounds, time domain: **{"met" if b["time_ok"] else "not met"}** '
           f'(worst {100 * b["time_worst"]:+.2f} % of the step at {b["time_worst_at_s"]:.3f} s)',
           f'- robust stability: ||W_m T||_inf = {v["robust_stability"]["wm_t_inf"]:.3f} '
           f'({"certified" if v["robust_stability"]["certified"] else "not certified"})',
           *([] if spec.H is not None else [
               f'- load step {load.force_n:g} N: worst peak {1e3 * v["worst"]["load_peak_m"]:.3f} mm, back within '
               f'{1e3 * load.band_m:g} mm after {v["worst"]["load_recovery_s"]:.3f} s (goal {load.recovery_s:g} s), '
               f'steady-state error {_cell("load_steady_error_m", v["worst"]["load_steady_error_m"])} m']),
           f'- parameter set: {case.plant_config.parameter_set}',
           f'- weights: {w.as_dict()}', '']
    for name, title in (('bode', 'Nominal L, S, T'), ('sensitivity', '|S| and 1/|W_p|'),
                        ('weighted', 'Weighted closed loop'), ('steps', 'Step family inside T_L/T_U'),
                        ('load', 'Load step over the set'),
                        ('nichols', 'Nichols chart over the set')):
        md += [f'## {title}', '', f'![{title}]({name}.png)', '']
    path = out / 'report.md'
    path.write_text('\n'.join(md))
    return path


def _two_loop_steps(spec: ControllerSpec, case: Any, force: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The reference step (y/r) and the load step (m) of the law with its pressure feedback, both
    loops closed, on the case's grid (:func:`pneuservo_design.pressure.loop.closed_loop`, the
    case's transducer lag): ``(t, y, t, y_load)``."""
    import math

    from ..pressure.loop import Blocks, TwoLoopPlants, closed_loop
    from ..timeresp import _zoh_steps
    s = case.case.pressure
    lag = 2.0 * math.pi * (s.bandwidth_hz if s is not None else 1000.0)
    a, b = closed_loop(TwoLoopPlants.from_params(case.plants.params), Blocks.from_spec(spec), lag)
    tt, y = _zoh_steps(a, b[:, :, :1], case.case.horizon, case.design.dt)
    tl, yl = _zoh_steps(a, b[:, :, 1:] * force, case.case.horizon, case.design.dt)
    return tt, y, tl, yl


def _family(ax: Any, x: np.ndarray, ys: np.ndarray, **style: Any) -> None:
    """One curve per row of ``ys`` (over ``x``, shared or one row each), as one collection: a plot of
    a few hundred plants' curves draws in a fraction of the time of as many lines."""
    from matplotlib.collections import LineCollection
    xs = np.broadcast_to(x, ys.shape)
    ax.add_collection(LineCollection(np.stack([xs, ys], axis=-1), **style))
    ax.autoscale_view()


def _cell(key: str, v: Any) -> str:
    """4 significant digits; the steady-state error under its floor (:data:`STEADY_ERROR_FLOOR_M`)."""
    floor = STEADY_ERROR_FLOOR_M if key == 'load_steady_error_m' else None
    return numfmt.sig(v, 4, floor=floor)
