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

Which :math:`\delta`, and which base law, is a question of the population, not of one plant: too
small and the pistons that stick outside it hunt, too large and they stop short of the settling
band. So the candidates, each base law given (of one case, so they run on the same cylinders)
with each fraction of :data:`FRACTIONS` of the case's settling band (2 % of the Monte Carlo
step), are ranked by the *goal yield* (:func:`~.summary.goal_rows`: the table's rise, settling and
overshoot, the load goal, at rest) on the first ``screen`` cylinders of the Monte Carlo job
(montecarlo.yaml, its friction model, seed ``seed``), and the best ``keep`` are run again on the
next ``confirm`` cylinders, which the screen has not seen; the best there is chosen (ties: the
smaller band, then the first law given). Seeded and reproducible: the cylinders are a function of the seed and their
index.
"""
from __future__ import annotations

import dataclasses
import datetime
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pneuservo_sim.loop.controller_file import ControllerSpec
from pneuservo_sim.montecarlo.chunk import run_params
from pneuservo_sim.montecarlo.job import Job
from pneuservo_sim.montecarlo.kernel import BAND

from .summary import SpecRow, goal_rows, meets_rows

__all__ = ['FRACTIONS', 'Candidate', 'RestBandChoice', 'choose_rest_band', 'rest_band_document', 'with_rest_band',
           'yields']

#: the candidate rest bands, as fractions of the settling band
FRACTIONS = (0.0, 0.25, 0.5, 0.65, 0.75, 0.85)


@dataclass
class Candidate:
    """One base law (its index in the jobs given) with one rest band (m), and its goal yield and
    per-row yields on the screen and, if it got there, on the confirmation cylinders."""

    band_m: float
    screen: float
    screen_rows: dict[str, float]
    confirm: float | None = None
    confirm_rows: dict[str, float] = field(default_factory=dict)
    law: int = 0


@dataclass
class RestBandChoice:
    """The candidates (per law, in :data:`FRACTIONS` order), the chosen one, the cylinders and the
    time."""

    candidates: list[Candidate]
    chosen: Candidate
    screen: int
    confirm: int
    seed: int
    seconds: float


def with_rest_band(spec: ControllerSpec, band_m: float) -> ControllerSpec:
    """``spec`` with the rest band ``band_m`` (m), a version-3 law."""
    return dataclasses.replace(spec, rest_band_m=float(band_m), version=max(3, spec.version))


def yields(job: Job, rows: list[SpecRow], start: int, count: int, threads: int
           ) -> tuple[float, dict[str, float], np.ndarray]:
    """The job's law on cylinders ``start .. start + count - 1``: the share meeting every row of
    ``rows``, the share meeting each (by row name), and the metrics (cylinders x METRICS)."""
    m = run_params(job, job.sampler().params(start, count), threads)[1]
    per = {r.name: float(meets_rows(m, [r]).mean()) for r in rows}
    return float(meets_rows(m, rows).mean()), per, m


def _yields(job: Job, rows: list[SpecRow], band_m: float, start: int, count: int,
            threads: int) -> tuple[float, dict[str, float]]:
    return yields(dataclasses.replace(job, spec=with_rest_band(job.spec, band_m)), rows, start, count, threads)[:2]


def choose_rest_band(jobs: Sequence[Job], rows: Sequence[list[SpecRow]], *, screen: int = 600, confirm: int = 2000,
                     keep: int = 2, fractions: Sequence[float] = FRACTIONS, threads: int = 1,
                     progress: Callable[[str], None] | None = None) -> RestBandChoice:
    """Rank the base laws of ``jobs`` (one case, one seed: the same cylinders) with the rest bands
    on their cylinders (module notes); ``rows``: each job's spec rows (their goal rows are used).
    ``progress`` gets a line per evaluation.

    Raises
    ------
    ValueError
        If the jobs are not of one case and one seed, or none is given.
    """
    if not jobs or len(jobs) != len(rows):
        raise ValueError(f'rest band: {len(jobs)} laws and {len(rows)} row sets; expected one set per law, at least one')
    if len({(j.case, j.seed, j.scenario) for j in jobs}) != 1:
        raise ValueError('rest band: the laws are not of one case and one seed, so not on the same cylinders '
                         f'(cases {sorted({j.case for j in jobs})})')
    t0 = time.perf_counter()
    settle = BAND * abs(jobs[0].scenario.step_m)
    cands = []
    total = len(jobs) * len(fractions)
    for law, (job, r) in enumerate(zip(jobs, rows)):
        goals = goal_rows(r)
        for frac in fractions:
            band = frac * settle
            y, per = _yields(job, goals, band, 0, screen, threads)
            cands.append(Candidate(band, y, per, law=law))
            if progress:
                progress(f'screen {len(cands)}/{total}: {job.spec.name}, rest band {1e6 * band:.0f} um, goal yield '
                         f'{100 * y:.1f} %')
    best = sorted(cands, key=lambda c: (-c.screen, c.band_m, c.law))[:keep]
    for i, c in enumerate(best):
        c.confirm, c.confirm_rows = _yields(jobs[c.law], goal_rows(rows[c.law]), c.band_m, screen, confirm, threads)
        if progress:
            progress(f'confirm {i + 1}/{len(best)}: {jobs[c.law].spec.name}, rest band {1e6 * c.band_m:.0f} um, goal '
                     f'yield {100 * c.confirm:.1f} %')
    chosen = sorted(best, key=lambda c: (-(c.confirm or 0.0), c.band_m, c.law))[0]
    return RestBandChoice(cands, chosen, screen, confirm, jobs[0].seed, time.perf_counter() - t0)


def rest_band_document(base_doc: dict[str, Any], base_name: str, choice: RestBandChoice, job: Job,
                       laws: Sequence[str] | None = None) -> dict[str, Any]:
    """The version-3 controller file: the chosen base file's law and design record unchanged, its
    rest band and how it was chosen (``laws``: the names of the laws ranked, the chosen one's
    ``base_name`` among them; default that one alone)."""
    laws = list(laws) if laws is not None else [base_name]
    doc = {k: v for k, v in base_doc.items() if k != 'version'}
    out: dict[str, Any] = {'version': 3}
    for key, value in doc.items():
        out[key] = value
        if key == 'sensor_gain':
            out['rest_band_m'] = float(choice.chosen.band_m)
    out.setdefault('rest_band_m', float(choice.chosen.band_m))
    source = dict(out.get('source') or {})
    source['rest_band_m'] = ('pneuservo-design rest-band ' + ' '.join(f'--controller {n}' for n in laws)
                             + ': ranked on the Monte Carlo cylinders (montecarlo/rest_band.py)')
    out['source'] = source
    design = dict(out.get('design') or {})
    design['rest_band'] = {
        'base': base_name, 'friction_model': job.config.friction_model, 'box': job.config.box,
        'seed': choice.seed, 'screen_samples': choice.screen, 'confirm_samples': choice.confirm,
        'goal_rows': sorted(choice.chosen.screen_rows),
        'candidates': [{'law': laws[c.law], 'band_m': c.band_m, 'screen_goal_yield': round(c.screen, 4),
                        **({'confirm_goal_yield': round(c.confirm, 4)} if c.confirm is not None else {})}
                       for c in choice.candidates],
        'seconds': round(choice.seconds, 1), 'date': datetime.date.today().isoformat(),
    }
    out['design'] = design
    return out
