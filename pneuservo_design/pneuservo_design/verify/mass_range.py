r"""The margins of one controller against the mass range: on which masses of the set they hold.

A load mass :math:`M` moves the air-spring resonance of eq (13),
:math:`\omega_n = \sqrt{a_0} \propto 1/\sqrt{M}`, and the plant's gain above it,
:math:`|G_p(j\omega)| \approx b_0/\omega^3` with :math:`b_0 \propto 1/M`, while below the resonance
the piston's velocity gain :math:`b_0/a_0` does not depend on :math:`M`. One fixed controller has
to keep its gain and phase margins over the whole range: the heaviest plants put their lightly
damped resonance lowest, closest to the crossover; the lightest carry the most gain above it.

Given the margins of every plant judged (the grid and the sample), :func:`margins_over_mass`
finds the widest interval of masses about the nominal on which *every* plant judged meets both
margin specs: with :math:`\mathcal F` the masses of the plants that miss either margin and
:math:`M_0` the nominal mass, the interval runs between the nearest masses of
:math:`\mathcal F` below and above :math:`M_0` (exclusive), reported by the masses of the plants
judged inside it. A plant whose margin is not a number (an unstable loop) misses.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ['MarginsOverMass', 'margins_over_mass']


@dataclass(frozen=True)
class MarginsOverMass:
    """Masses in kg; ``held_kg`` is None when plants of the nominal mass miss a margin."""

    range_kg: tuple[float, float]       # least and most mass of the plants judged
    nominal_kg: float
    held_kg: tuple[float, float] | None
    specs: dict[str, float]             # 'gm_db', 'pm_deg' -> the spec's least margin
    worst: dict[str, tuple[float, float]]   # row -> (its worst margin, the mass of that plant)

    @property
    def held_everywhere(self) -> bool:
        """Every plant judged meets both margins."""
        return self.held_kg is not None and self.held_kg == self.range_kg

    def text(self) -> str:
        """One line with the numbers: where the margins hold, and the worst of each."""
        def kg(m: float) -> str:
            return f'{m:.3g} kg'
        names = {'gm_db': ('GM', 'dB'), 'pm_deg': ('PM', 'deg')}
        spec = ' and '.join(f'{names[k][0]} >= {v:g} {names[k][1]}' for k, v in self.specs.items())
        lo, hi = self.range_kg
        if self.held_kg is None:
            head = f'{spec} miss at the nominal mass {kg(self.nominal_kg)} already'
        elif self.held_everywhere:
            head = f'{spec} hold on the whole mass range {kg(lo)}-{kg(hi)}'
        else:
            a, b = self.held_kg
            head = f'{spec} hold for masses {kg(a)}-{kg(b)} of the range {kg(lo)}-{kg(hi)}'
        tail = ', '.join(f'worst {names[k][0]} {v:.3g} {names[k][1]} at {kg(m)}' for k, (v, m) in self.worst.items())
        return f'{head} ({tail})'


def margins_over_mass(mass_kg: np.ndarray, margins: dict[str, np.ndarray], specs: dict[str, float],
                      nominal_kg: float) -> MarginsOverMass:
    """The module's interval for plants of masses ``mass_kg`` with per-plant ``margins``
    (``'gm_db'``, ``'pm_deg'``: arrays like ``mass_kg``) against ``specs`` (the same keys: the
    least margin asked)."""
    m = np.asarray(mass_kg, float)
    if m.size == 0:
        raise ValueError('margins_over_mass: no plants')
    miss = np.zeros(m.shape, bool)
    worst: dict[str, tuple[float, float]] = {}
    for key, goal in specs.items():
        v = np.asarray(margins[key], float)
        if v.shape != m.shape:
            raise ValueError(f'margins_over_mass: {key} has {v.shape} values for {m.shape} masses')
        bad = np.isnan(v)
        miss |= bad | (v < goal)
        filled = np.where(bad, -np.inf, v)
        i = int(np.argmin(filled))
        worst[key] = (float(v[i]) if not bad[i] else math.nan, float(m[i]))
    rel = 1e-9 * max(abs(nominal_kg), 1.0)
    failing = m[miss]
    if np.any(np.abs(failing - nominal_kg) <= rel):
        held = None
    else:
        below, above = failing[failing < nominal_kg], failing[failing > nominal_kg]
        lo = below.max() if below.size else -np.inf
        hi = above.min() if above.size else np.inf
        inside = m[(m > lo) & (m < hi)]
        held = (float(inside.min()), float(inside.max())) if inside.size else None
    return MarginsOverMass((float(m.min()), float(m.max())), float(nominal_kg), held, dict(specs), worst)
