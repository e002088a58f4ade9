"""The QFT design report: templates and bounds on the Nichols chart, the |F T_i| family and the step
family in their bounds, and a markdown page embedding them (``pneuservo-design qft --report DIR``)."""
from __future__ import annotations

from pathlib import Path

import control
import numpy as np

from ..design_config import DesignCase, DesignConfig
from ..freq import tf_response
from ..timeresp import step_family
from .design import QftResult

__all__ = ['write_qft_report']


def _nichols(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Phase in (-360, 0] deg and magnitude in dB."""
    return np.degrees(np.angle(z)) % 360.0 - 360.0, 20 * np.log10(np.abs(z))


def write_qft_report(res: QftResult, design: DesignConfig, out: Path) -> Path:
    """Write ``templates.png``, ``bounds.png``, ``tracking.png``, ``steps.png`` and ``report.md``."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    ctx = DesignCase(design, design.case(res.case))
    b, t = res.bounds, res.bounds.templates
    listed = [k for k, fb in enumerate(b.frequencies) if fb.omega in set(res.settings.frequencies)]
    shown = listed[::-(-len(listed) // 8)]          # at most 8 of the frequencies design.yaml lists
    colors = plt.cm.viridis(np.linspace(0, 1, len(shown)))

    fig, ax = plt.subplots(figsize=(8, 6))
    for c, k in zip(colors, shown):
        ph, m = _nichols(t.plants[:, k])
        ax.plot(ph, m, '.', ms=1.5, color=c, alpha=0.5)
        ax.plot(ph[0], m[0], 'o', color=c, mec='k', label=f'{t.omega[k]:g} rad/s (nominal: circle)')
    ax.set(xlabel='phase (deg)', ylabel='magnitude (dB)', xlim=(-360, 0),
           title=f'{res.case}: templates P_i(jw), {t.plants.shape[0]} plants (grid {t.grid} + sample)')
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    fig.savefig(out / 'templates.png', dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 7))
    mags = np.linspace(-60.0, 80.0, 561)
    l0_design = tf_response(res.k, t.omega) * t.plants[0]
    for c, k in zip(colors, shown):               # the boundary of each frequency's forbidden region
        mask = np.zeros((mags.size, b.phase_deg.size))
        for j, iv in enumerate(b.frequencies[k].combined):
            for lo, hi in iv:
                mask[:, j] += (mags > (-np.inf if lo is None else lo)) & (mags < (np.inf if hi is None else hi))
        if mask.any():
            ax.contour(b.phase_deg, mags, (mask > 0).astype(float), levels=[0.5], colors=[c], linewidths=1.2)
        ph, m = _nichols(l0_design[k:k + 1])
        ax.plot(ph, m, 'o', color=c, mec='k', label=f'{t.omega[k]:g} rad/s: bound and L0(jw)')
    om = np.geomspace(t.omega[0] / 3, t.omega[-1], 800)
    ph, m = _nichols(tf_response(res.k, om) * ctx.plants.response(om)[0])
    ax.plot(ph, m, 'k', lw=1.2, label='L0 = K P0')
    ax.set(xlabel='phase (deg)', ylabel='|L0| (dB)', xlim=(-360, 0), ylim=(-60, 80),
           title=f'{res.case}: QFT bounds (L0 must stay outside each closed curve / on the allowed side) and L0')
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    fig.savefig(out / 'bounds.png', dpi=110)
    plt.close(fig)

    fom = ctx.omega
    ft = (tf_response(res.k, fom) * ctx.plant_response / (1 + tf_response(res.k, fom) * ctx.plant_response)
          * tf_response(res.prefilter.tf, fom)[None, :])
    lo, up = ctx.case.bounds.magnitudes(fom)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.semilogx(fom, 20 * np.log10(np.abs(ft[1:])).T, color='0.7', lw=0.5)
    ax.semilogx(fom, 20 * np.log10(np.abs(ft[0])), 'C0', label='|F T| nominal (grey: grid)')
    ax.semilogx(fom, 20 * np.log10(up), 'C3--', label='T_U')
    ax.semilogx(fom, 20 * np.log10(lo), 'C2--', label='T_L')
    ax.set(xlabel='frequency (rad/s)', ylabel='dB', ylim=(-80, 10), title=f'{res.case}: |F T_i| within [T_L, T_U]')
    ax.legend()
    ax.grid(True, which='both', alpha=0.3)
    fig.savefig(out / 'tracking.png', dpi=110)
    plt.close(fig)

    tt, y = step_family(ctx.plants, control.ss(res.k), control.ss(res.prefilter.tf), ctx.case.horizon, ctx.design.dt)
    yl, yu = ctx.envelopes
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(tt, y[1:].T, color='0.7', lw=0.5)
    ax.plot(tt, y[0], 'C0', label='nominal (grey: grid)')
    ax.plot(ctx.t, yu, 'C3--', label='T_U step')
    ax.plot(ctx.t, yl, 'C2--', label='T_L step')
    ax.set(xlabel='time (s)', ylabel='position / setpoint', title=f'{res.case}: step family in its envelope')
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.savefig(out / 'steps.png', dpi=110)
    plt.close(fig)

    v = res.verification
    w = v['worst']
    lines = [f'# Standard QFT design, {res.case} case (seed {res.seed})', '',
             f'K = {[float(f"{v:.6g}") for v in res.k.num[0][0]]} / {[float(f"{v:.6g}") for v in res.k.den[0][0]]}, '
             f'high-frequency gain {res.shaping.info["k_hf"]:.4g}; F time constants: zeros '
             f'{[round(x, 5) for x in res.prefilter.tau_zeros]}, poles {[round(x, 5) for x in res.prefilter.tau_poles]} s.',
             '', 'Bounds at the design frequencies (exact, every template point): '
             + ', '.join(f'{k} {"met" if ok else "NOT met"}' for k, ok in res.check['met'].items())
             + f'; closed loop stable for {res.check["plants"] - res.check["unstable_plants"]}/{res.check["plants"]} '
             'plants.', '',
             f'Worst case over the grid: rise {w["rise_time_s"]:.3f} s, settling {w["settling_time_s"]:.3f} s, overshoot '
             f'{w["overshoot_pct"]:.2f} %, GM {w["gm_db"]:.2f} dB, PM {w["pm_deg"]:.1f} deg, order {w["order"]}.', '']
    for name, title in (('templates', 'Templates'), ('bounds', 'Bounds and L0 on the Nichols chart'),
                        ('tracking', '|F T_i| against T_L / T_U'), ('steps', 'Step family in the envelope')):
        lines += [f'## {title}', '', f'![{name}]({name}.png)', '']
    path = out / 'report.md'
    path.write_text('\n'.join(lines))
    return path

