r"""The rest band of a law, chosen on the Monte Carlo cylinders (``pneuservo-design rest-band``).

A piston with static friction sticks where its velocity reaches zero. If that is short of the
setpoint, the valve integrates the residual error into pressure until the piston breaks away;
its friction then drops from the breakaway :math:`F_s` to :math:`F_c` and the excess
:math:`\Delta F = F_s - F_c` throws it by about :math:`2 \Delta F / k_a` against the air spring
:math:`k_a = 2 n A^2 P_i / V_0` (0.24 mm at 10 N on plant.yaml's cylinder), faster than any loop at
1 kHz can act: overshoot, and the next stick on the other side (hunting). The rest band
:math:`\delta` of :mod:`pneuservo_sim.loop.law_kernel` stops the drive inside :math:`|e| \le \delta`,
so a piston that sticks there stays; outside it the law is the linear one, so the linear
certificates are those of the base law.

Which :math:`\delta` is a question of the population, not of one plant: too small and the
pistons that stick outside it hunt, too large and they stop short of the settling band. So the
candidates, fractions :data:`FRACTIONS` of the case's settling band (2 % of the Monte Carlo
step), are ranked by the *goal yield* (:func:`~.summary.goal_rows`: the table's rise, settling and
overshoot, the load goal, at rest) on the first ``screen`` cylinders of the Monte Carlo job
(montecarlo.yaml, its friction model, seed ``seed``), and the best ``keep`` are run again on the
next ``confirm`` cylinders, which the screen has not seen; the best there is chosen (ties: the
smaller band). Seeded and reproducible: the cylinders are a function of the seed and their
index.
"""
from __future__ import annotations

import dataclasses
import datetime
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from pneuservo_sim.loop.controller_file import ControllerSpec
from pneuservo_sim.montecarlo.chunk import run_params
from pneuservo_sim.montecarlo.job import Job
from pneuservo_sim.montecarlo.kernel import BAND

from .summary import SpecRow, goal_rows, meets_rows

__all__ = ['FRACTIONS', 'Candidate', 'RestBandChoice', 'choose_rest_band', 'rest_band_document', 'with_rest_band']

#: the candidate rest bands, as fractions of the settling band
FRACTIONS = (0.0, 0.25, 0.5, 0.65, 0.75, 0.85)


@dataclass
class Candidate:
    """One rest band (m) and its goal yield and per-row yields on the screen and, if it got there,
    on the confirmation cylinders."""

    band_m: float
    screen: float
    screen_rows: dict[str, float]
    confirm: float | None = None
    confirm_rows: dict[str, float] = field(default_factory=dict)


@dataclass
class RestBandChoice:
    """The candidates in :data:`FRACTIONS` order, the chosen one, the cylinders and the time."""

    candidates: list[Candidate]
    chosen: Candidate
    screen: int
    confirm: int
    seed: int
    seconds: float


def with_rest_band(spec: ControllerSpec, band_m: float) -> ControllerSpec:
    """``spec`` with the rest band ``band_m`` (m), a version-3 law."""
    return dataclasses.replace(spec, rest_band_m=float(band_m), version=max(3, spec.version))


def _yields(job: Job, rows: list[SpecRow], band_m: float, start: int, count: int,
            threads: int) -> tuple[float, dict[str, float]]:
    j = dataclasses.replace(job, spec=with_rest_band(job.spec, band_m))
    m = run_params(j, j.sampler().params(start, count), threads)[1]
    per = {r.name: float(meets_rows(m, [r]).mean()) for r in rows}
    return float(meets_rows(m, rows).mean()), per


def choose_rest_band(job: Job, rows: list[SpecRow], *, screen: int = 600, confirm: int = 2000, keep: int = 2,
                     fractions: Sequence[float] = FRACTIONS, threads: int = 1,
                     progress: Callable[[str], None] | None = None) -> RestBandChoice:
    """Rank the rest bands on the job's cylinders (module notes); ``rows``: the run's spec rows
    (their goal rows are used). ``progress`` gets a line per evaluation."""
    t0 = time.perf_counter()
    goals = goal_rows(rows)
    settle = BAND * abs(job.scenario.step_m)
    cands = []
    for i, frac in enumerate(fractions):
        band = frac * settle
        y, per = _yields(job, goals, band, 0, screen, threads)
        cands.append(Candidate(band, y, per))
        if progress:
            progress(f'screen {i + 1}/{len(fractions)}: rest band {1e6 * band:.0f} um, goal yield {100 * y:.1f} %')
    best = sorted(cands, key=lambda c: (-c.screen, c.band_m))[:keep]
    for i, c in enumerate(best):
        c.confirm, c.confirm_rows = _yields(job, goals, c.band_m, screen, confirm, threads)
        if progress:
            progress(f'confirm {i + 1}/{len(best)}: rest band {1e6 * c.band_m:.0f} um, goal yield '
                     f'{100 * c.confirm:.1f} %')
    chosen = sorted(best, key=lambda c: (-(c.confirm or 0.0), c.band_m))[0]
    return RestBandChoice(cands, chosen, screen, confirm, job.seed, time.perf_counter() - t0)


def rest_band_document(base_doc: dict[str, Any], base_name: str, choice: RestBandChoice, job: Job) -> dict[str, Any]:
    """The version-3 controller file: the base file's law and design record unchanged, its rest band
    and how it was chosen."""
    doc = {k: v for k, v in base_doc.items() if k != 'version'}
    out: dict[str, Any] = {'version': 3}
    for key, value in doc.items():
        out[key] = value
        if key == 'sensor_gain':
            out['rest_band_m'] = float(choice.chosen.band_m)
    out.setdefault('rest_band_m', float(choice.chosen.band_m))
    source = dict(out.get('source') or {})
    source['rest_band_m'] = (f'pneuservo-design rest-band --controller {base_name}: ranked on the Monte Carlo '
                             'cylinders (montecarlo/rest_band.py)')
    out['source'] = source
    design = dict(out.get('design') or {})
    design['rest_band'] = {
        'base': base_name, 'friction_model': job.config.friction_model, 'box': job.config.box,
        'seed': choice.seed, 'screen_samples': choice.screen, 'confirm_samples': choice.confirm,
        'goal_rows': sorted(choice.chosen.screen_rows),
        'candidates': [{'band_m': c.band_m, 'screen_goal_yield': round(c.screen, 4),
                        **({'confirm_goal_yield': round(c.confirm, 4)} if c.confirm is not None else {})}
                       for c in choice.candidates],
        'seconds': round(choice.seconds, 1), 'date': datetime.date.today().isoformat(),
    }
    out['design'] = design
    return out
