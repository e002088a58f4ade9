r"""A case's QFT problem: its templates at the design frequencies and the bounds they put on L0.

The template at :math:`\omega` is :math:`\{P_i(j\omega)\}` with :math:`P_i = K_P G_{p,i}` (the
plant the controller multiplies, :mod:`pneuservo_design.freq`) over the case's grid plus a seeded
random sample of its box (the set :mod:`pneuservo_design.judge.qualify` verifies on); row 0 is the
nominal. The bounds are those of :mod:`pneuservo_design.qft.bounds`, one per spec of the case's
:class:`~pneuservo_design.specs.qft_settings.QftSettings`, intersected per frequency. :meth:`QftBounds.to_json`
writes the README's bounds schema.
"""
from __future__ import annotations

import contextlib
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design_config import DesignCase
from ..errors import DesignConfigError
from ..freq import PlantSet
from ..pso import process_pool
from ..specs.qft_settings import QftSettings
from . import bounds as qb

__all__ = ['Templates', 'case_templates', 'design_frequencies', 'RESONANCES', 'FrequencyBounds', 'QftBounds',
           'case_bounds', 'depth_db']


@dataclass(frozen=True)
class Templates:
    """``plants[i, k]`` = :math:`P_i(j\\omega_k)` and ``load[i, k]`` = :math:`G_{d,i}(j\\omega_k)`
    (m/N, eq 14) for the ``N`` plants of ``plant_set`` (row 0 nominal, rows ``1..grid`` the grid)."""

    omega: np.ndarray
    plants: np.ndarray
    load: np.ndarray
    plant_set: PlantSet
    grid: int


def case_templates(ctx: DesignCase, omega: np.ndarray, samples: int, seed: int = 0) -> Templates:
    """The templates of ``ctx``'s grid plus ``samples`` random plants of its box (seed ``seed``)."""
    grid = ctx.plants
    if samples:
        extra = ctx.on_sample(samples, seed).plants
        ps = PlantSet(np.r_[grid.b0, extra.b0[1:]], np.r_[grid.a1, extra.a1[1:]], np.r_[grid.a0, extra.a0[1:]],
                      grid.sensor_gain, grid.params + extra.params[1:])
    else:
        ps = grid
    om = np.asarray(omega, dtype=float)
    s = 1j * om[None, :]
    inv_m = np.array([1.0 / p.load_mass for p in ps.params])[:, None]
    gd = inv_m / (s * s + ps.a1[:, None] * s + ps.a0[:, None])
    return Templates(om, ps.response(om), gd, ps, len(grid) - 1)


@dataclass(frozen=True)
class FrequencyBounds:
    """The bounds at one design frequency: per spec its value (dB), the :class:`~qft_bounds.Spec`
    and its forbidden |L0| intervals per phase; ``combined`` is their union (the bounds intersected)."""

    omega: float
    specs: dict[str, tuple[float, qb.Spec, list[list[qb.Interval]]]]
    combined: list[list[qb.Interval]]


def _intervals(iv: list[qb.Interval]) -> list[list[float | None]]:
    return [[lo, hi] for lo, hi in iv]


def depth_db(intervals: list[qb.Interval], m_db: float) -> float:
    """How deep ``m_db`` lies inside a forbidden interval (dB to the nearer edge), 0 if outside."""
    d = 0.0
    for lo, hi in intervals:
        lo_, hi_ = -math.inf if lo is None else lo, math.inf if hi is None else hi
        if lo_ < m_db < hi_:
            d = max(d, min(m_db - lo_, hi_ - m_db))
    return d


@dataclass(frozen=True)
class QftBounds:
    """Templates and bounds of one case on the phase grid ``phase_deg`` (-360..0)."""

    case: str
    phase_deg: np.ndarray
    templates: Templates
    frequencies: list[FrequencyBounds]

    def depth(self, l0: np.ndarray) -> np.ndarray:
        """Per design frequency, how far (dB) the nominal loop values ``l0`` lie inside the combined
        forbidden region, 0 where allowed. The phase falls between two grid phases; both
        neighbours' intervals count (conservative between grid points)."""
        step = float(self.phase_deg[1] - self.phase_deg[0])
        out = np.zeros(len(self.frequencies))
        for k, (fb, v) in enumerate(zip(self.frequencies, np.asarray(l0))):
            if v == 0 or not np.isfinite(v):
                out[k] = math.inf
                continue
            ph = math.degrees(math.atan2(v.imag, v.real)) % 360.0 - 360.0
            j = min(int((ph - self.phase_deg[0]) // step), len(self.phase_deg) - 2)
            m = 20 * math.log10(abs(v))
            out[k] = max(depth_db(fb.combined[j], m), depth_db(fb.combined[j + 1], m))
        return out

    def met(self, l0: np.ndarray) -> dict[str, list[bool]]:
        """Per spec, whether the loop values ``l0`` meet it at each design frequency, evaluated
        exactly on every template point (no phase grid)."""
        out: dict[str, list[bool]] = {}
        for fb, v in zip(self.frequencies, np.asarray(l0)):
            for name, (_, spec, _) in fb.specs.items():
                out.setdefault(name, []).append(bool(spec.holds(np.array([v]))[0]))
        return out

    def to_json(self) -> dict[str, Any]:
        """The bounds schema of the README (``pneuservo-design qft --bounds-json``)."""
        t = self.templates
        return {'case': self.case, 'phase_deg': [float(p) for p in self.phase_deg],
                'frequencies': [{'omega': fb.omega,
                                 'nominal': [float(t.plants[0, k].real), float(t.plants[0, k].imag)],
                                 'template': [[float(p.real), float(p.imag)] for p in t.plants[:, k]],
                                 'specs': {name: {'value_db': val, 'forbidden_db': [_intervals(iv) for iv in bnd]}
                                           for name, (val, _, bnd) in fb.specs.items()},
                                 'combined_forbidden_db': [_intervals(iv) for iv in fb.combined]}
                                for k, fb in enumerate(self.frequencies)]}


RESONANCES = 9     # quantiles of the set's resonances added to the design frequencies


def design_frequencies(ctx: DesignCase, st: QftSettings) -> tuple[np.ndarray, np.ndarray]:
    r"""All design frequencies and the mask of those the tracking spec applies at: ``st.frequencies``
    (tracking there, within the band), plus ``st.stability_points`` log-spaced ones over their
    range and :data:`RESONANCES` quantiles of the set's resonances :math:`\sqrt{a_0}` (the other
    specs only)."""
    given = np.asarray(st.frequencies, dtype=float)
    extra = np.geomspace(given[0], given[-1], st.stability_points) if st.stability_points else np.array([])
    res = np.quantile(ctx.plants.resonances(), np.linspace(0, 1, RESONANCES))
    om = np.unique(np.r_[given, extra, res])
    return om, np.isin(om, given)


def _specs(ctx: DesignCase, st: QftSettings, t: Templates, k: int, tracking: bool) -> dict[str, tuple[float, qb.Spec]]:
    p, w = t.plants[:, k], t.omega[k]
    out: dict[str, tuple[float, qb.Spec]] = {}
    ms = st.ms_at(float(w))
    if ms is not None:
        out['stability'] = (20 * math.log10(ms), qb.stability_spec(p, ms))
    if st.tracking and tracking:
        lo, up = ctx.case.bounds.magnitudes(np.array([w]))
        if lo[0] >= ctx.case.bounds.floor:          # the tracking band, as in the QFT constraint (31)
            spread = st.tracking_fraction * float(20 * np.log10(up[0] / lo[0]))
            if spread <= 0:
                raise DesignConfigError(
                    f'{ctx.design.source}: cases.{ctx.case.name}.qft.frequencies: at {w:g} rad/s T_U lies '
                    f'{-spread / st.tracking_fraction:.3g} dB below T_L: no loop can track there; expected '
                    'frequencies where T_U is above T_L')
            out['tracking'] = (spread, qb.tracking_spec(p, spread))
    if st.output_disturbance_db is not None:
        wc = st.output_disturbance_corner_rad_s
        bound = 10 ** (st.output_disturbance_db / 20) * w / math.hypot(w, wc)
        out['output_disturbance'] = (20 * math.log10(bound), qb.sensitivity_spec(p, bound))
    if st.input_disturbance_m_per_n is not None:
        out['input_disturbance'] = (20 * math.log10(st.input_disturbance_m_per_n),
                                    qb.load_spec(p, t.load[:, k], st.input_disturbance_m_per_n))
    if st.control_effort_db is not None:
        out['control_effort'] = (st.control_effort_db, qb.effort_spec(p, 10 ** (st.control_effort_db / 20)))
    return out


def case_bounds(ctx: DesignCase, st: QftSettings, seed: int = 0, progress: bool = False, workers: int = 1
                ) -> QftBounds:
    """Templates of ``ctx`` at the :func:`design_frequencies` and every spec's bounds on a phase
    grid of ``st.phase_step_deg`` from -360 to 0 deg. The frequencies are independent of each
    other: with ``workers`` > 1 they are shared out among that many processes
    (:func:`pneuservo_design.pso.process_pool`), with the same bounds."""
    omega, tracked = design_frequencies(ctx, st)
    t = case_templates(ctx, omega, st.samples, seed)
    n = int(round(360.0 / st.phase_step_deg))
    phases = np.linspace(-360.0, 0.0, n + 1)
    one = functools.partial(_frequency_bounds, ctx, st, t, tracked, phases)
    with contextlib.ExitStack() as stack:
        pool = stack.enter_context(process_pool(workers, one)) if workers > 1 and t.omega.size > 1 else None
        it = pool.map(range(t.omega.size)) if pool else map(one, range(t.omega.size))
        if progress:
            from tqdm import tqdm
            it = tqdm(it, total=t.omega.size, desc=f'QFT bounds ({ctx.case.name})', unit='freq')
        freqs = list(it)
    return QftBounds(ctx.case.name, phases, t, freqs)


def _frequency_bounds(ctx: DesignCase, st: QftSettings, t: Templates, tracked: np.ndarray, phases: np.ndarray,
                      k: int) -> FrequencyBounds:
    """Every spec's bounds at the ``k``-th design frequency, and their intersection."""
    specs = {name: (val, spec, qb.forbidden(spec, phases))
             for name, (val, spec) in _specs(ctx, st, t, k, bool(tracked[k])).items()}
    combined = qb.combine(*(b for _, _, b in specs.values())) if specs else [[] for _ in phases]
    return FrequencyBounds(float(t.omega[k]), specs, combined)
