r"""What every sample of a Monte Carlo run shares, and what each yields: the :class:`McScenario`,
the :class:`Job` (small and picklable: one copy per worker) and the names of the figures
(:data:`METRICS`, the columns the kernel writes).

No numba and no scipy.signal here: the driver of a run builds and ships the job with this module
alone; the workers run it (:mod:`.chunk`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..document import Document
from ..errors import ConfigError
from ..loop.controller_file import ControllerSpec
from ..params import PlantParams
from ..uncertainty import UncertaintySet
from .sampling import MonteCarloConfig, Sampler

if TYPE_CHECKING:
    from ..loop.law import TwoDofLaw

__all__ = ['METRICS', 'McScenario', 'parse_scenario', 'SCENARIO_KEYS', 'Job', 'MAX_SUBSTEPS']

METRICS = ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'envelope_violation_m', 'load_peak_m',
           'load_recovery_s', 'steady_error_m', 'iae_m_s', 'saturation_fraction', 'end_stop_fraction', 'stable')
MAX_SUBSTEPS = 1000


@dataclass(frozen=True)
class McScenario:
    """What every sample runs: a step of ``step_m`` at t = 0, a load of ``force_n`` from
    ``load_time_s`` on, until ``duration_s``; ``band_m`` for the load recovery and for rest."""

    step_m: float = 0.01
    force_n: float = 100.0
    load_time_s: float = 3.0
    duration_s: float = 6.0
    band_m: float = 2e-4
    rate_hz: float = 1000.0
    substeps: int = 10

    @property
    def dt(self) -> float:
        return 1.0 / self.rate_hz

    @property
    def steps(self) -> int:
        return int(round(self.duration_s * self.rate_hz))

    @property
    def n_load(self) -> int:
        """The first period with the load force on."""
        return int(round(self.load_time_s * self.rate_hz))

    def as_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


SCENARIO_KEYS = tuple(McScenario.__dataclass_fields__)


def parse_scenario(doc: Any, source: str, defaults: McScenario, half_stroke: float) -> McScenario:
    """A scenario mapping (keys of :class:`McScenario`; absent or ``null``: ``defaults``), validated
    against the stroke; errors name the key and the value."""
    d = Document(doc, source, ConfigError)
    d.check_keys(SCENARIO_KEYS)
    v = {k: (d.data[k] if d.data.get(k) is not None else getattr(defaults, k)) for k in SCENARIO_KEYS}
    d = Document(v, source, ConfigError)
    sc = McScenario(step_m=d.number('step_m', -half_stroke, half_stroke), force_n=d.number('force_n'),
                    load_time_s=d.number('load_time_s', 0.0, 3600.0, lo_open=True),
                    duration_s=d.number('duration_s', 0.0, 3600.0, lo_open=True),
                    band_m=d.number('band_m', 0.0, half_stroke, lo_open=True),
                    rate_hz=d.number('rate_hz', 1.0, 10000.0), substeps=d.integer('substeps', 1, MAX_SUBSTEPS))
    if sc.step_m == 0.0:
        raise ConfigError(f'{d.name("step_m")} = 0: expected a non-zero step within +/-{half_stroke:g} m')
    if not 0 < sc.n_load < sc.steps:
        raise ConfigError(f'{d.name("load_time_s")} = {sc.load_time_s!r}: expected a time after the first period '
                          f'and before duration_s = {sc.duration_s!r}')
    return sc


@dataclass(frozen=True)
class Job:
    """The shared inputs of a run (module notes); :attr:`envelope` is ``(lower, upper)`` in metres at
    periods ``0 .. n_load - 1``, or empty arrays (then the envelope metric is NaN)."""

    spec: ControllerSpec
    nominal: PlantParams
    bounds: dict[str, tuple[float, float]]
    config: MonteCarloConfig
    seed: int
    scenario: McScenario
    envelope: tuple[np.ndarray, np.ndarray] = field(default=(np.empty(0), np.empty(0)))
    case: str = ''

    def sampler(self) -> Sampler:
        return Sampler(UncertaintySet(self.case, self.nominal, (), dict(self.bounds)), self.config, self.seed,
                       pressure=self.spec.uses_pressure)

    def law(self, valve_limit: float) -> TwoDofLaw:
        from ..loop.law import TwoDofLaw  # the workers' import, not the driver's
        return TwoDofLaw(self.spec, self.scenario.rate_hz, valve_limit=valve_limit, load_kernel=False)
