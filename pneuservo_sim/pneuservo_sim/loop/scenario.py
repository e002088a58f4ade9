"""Scenarios: one YAML that says what a closed-loop run is, for the offline loop and the ROS run alike.

A scenario names the controller file, the timing mode, the control rate, the duration, the
setpoint and load-force profiles (:func:`pneuservo_sim.profiles.profile_from_dict`) and one or
more runs, each with its own plant overrides (for example a load-mass change between runs)::

    name: demo
    controller: wide            # config/controllers/wide.yaml, or a path
    mode: lockstep              # lockstep | realtime
    rate: 1000.0                # Hz
    duration: 6.0               # s per run
    plant: {valve_model: linear}            # overrides for every run
    setpoint: {type: steps, times: [0.2, 2.2], values: [0.01, -0.01]}
    disturbance: {type: pulse, start: 3.0, width: 0.5, amplitude: 100.0}
    runs:
      - {name: light, plant: {load_mass: 1.0}}
      - {name: heavy, plant: {load_mass: 50.0}}
      - {name: heavy_pressure, controller: wide_pressure, plant: {load_mass: 50.0}}   # its own controller
    relay: {drop_fraction: 0.1, delay: 0, seed: 1}   # optional: a lossy link controller -> plant

``plant_config`` names the plant.yaml the runs start from (default config/plant.yaml) and
``design`` the design.yaml whose case bounds (T_L/T_U) judge the steps (default config/design.yaml):
a cylinder project's scenario names its own, relative to the scenario file or absolute.

A run may name its own ``controller`` (of the same case as the scenario's, whose envelope the
steps are judged against), so one scenario sets two laws side by side on the same plant.

:func:`run_offline` runs one of them through :func:`pneuservo_sim.loop.closed_loop.simulate`; the
``sil`` command of pneuservo_ros runs the same file over ROS topics.
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pneuservo_sim.errors import ConfigError, ParameterError
from pneuservo_sim.params import PlantParams
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.profiles import Profile, profile_from_dict, profile_range

from ..document import Document
from ..files import named_config
from .closed_loop import ClosedLoopResult, simulate
from .contract import MODES
from .controller_file import ControllerSpec, controller_path, load_controller
from .errors import ScenarioError
from .law import TwoDofLaw

__all__ = ['RunSpec', 'Scenario', 'load_scenario', 'scenario_path', 'run_offline']
_KEYS = {'name', 'description', 'controller', 'mode', 'rate', 'duration', 'substeps', 'plant', 'plant_config',
         'design', 'setpoint', 'disturbance', 'runs', 'watchdog_timeout', 'relay'}


@dataclass(frozen=True)
class RunSpec:
    """One run of a scenario: a name, the plant overrides on top of the scenario's, and its own
    controller file (resolved path; empty: the scenario's)."""

    name: str
    plant: Mapping[str, Any]
    controller: str = ''


@dataclass(frozen=True)
class Scenario:
    """A validated scenario (see the module docstring for the YAML)."""

    name: str
    path: str
    controller: str
    mode: str
    rate: float
    duration: float
    substeps: int
    plant_config: str | None
    setpoint: Mapping[str, Any]
    disturbance: Mapping[str, Any]
    runs: tuple[RunSpec, ...]
    watchdog_timeout: float = 0.1
    description: str = ''
    plant: Mapping[str, Any] = field(default_factory=dict)
    relay: Mapping[str, Any] = field(default_factory=dict)
    design: str | None = None      # the design.yaml of the case's bounds (None: config/design.yaml)

    @property
    def dt(self) -> float:
        return 1.0 / self.rate

    @property
    def steps(self) -> int:
        """Control periods per run."""
        return int(round(self.duration * self.rate))

    def run(self, name: str | None = None) -> RunSpec:
        """The run called ``name`` (default: the first)."""
        if name is None:
            return self.runs[0]
        for r in self.runs:
            if r.name == name:
                return r
        raise ScenarioError(f'{self.path}: no run {name!r}; runs are {[r.name for r in self.runs]}')

    def plant_params(self, run: RunSpec) -> PlantParams:
        """Nominal plant parameters with the scenario's and then the run's overrides."""
        overrides = {**self.plant, **run.plant}
        try:
            return load_plant_config(self.plant_config, overrides).nominal
        except (ConfigError, ParameterError) as exc:
            raise ScenarioError(f'{self.path}: run {run.name!r}: {exc}') from None

    def controller_of(self, run: RunSpec | None = None) -> str:
        """The controller file of ``run`` (its own, or the scenario's)."""
        return (run.controller if run is not None else '') or self.controller

    def controller_spec(self, run: RunSpec | None = None) -> ControllerSpec:
        return load_controller(self.controller_of(run))

    @property
    def controllers(self) -> tuple[str, ...]:
        """Every controller file the runs use, the scenario's first."""
        out = [self.controller]
        for r in self.runs:
            if self.controller_of(r) not in out:
                out.append(self.controller_of(r))
        return tuple(out)

    def setpoint_profile(self) -> Profile:
        return profile_from_dict(self.setpoint, 'setpoint')

    def disturbance_profile(self) -> Profile:
        return profile_from_dict(self.disturbance, 'disturbance')


def scenario_path(name_or_path: str | os.PathLike[str]) -> Path:
    """A path, or a name in ``config/scenarios``."""
    found = named_config(str(name_or_path), 'scenarios')
    if found is None:
        raise ScenarioError(f'scenario {str(name_or_path)!r}: no such file, and no {name_or_path}.yaml in '
                            'config/scenarios')
    return found


def _relay(d: Document) -> dict[str, Any]:
    """``relay: {drop_fraction: 0..1, delay: periods, seed: int}`` (a lossy link controller -> plant)."""
    d.check_keys(('drop_fraction', 'delay', 'seed'))
    if not d.data:
        return {}
    return {'drop_fraction': d.number('drop_fraction', 0.0, 1.0, 0.0), 'delay': d.integer('delay', 0, 1e9, 0),
            'seed': d.integer('seed', 0, 2**31 - 1, 0)}


def _beside(scenario: Path, value: Any) -> str | None:
    """A file the scenario names: absolute, or relative to the scenario's folder if it is there,
    else as given (relative to the working directory, as before); None if not given."""
    if not value:
        return None
    p = Path(str(value))
    if not p.is_absolute() and (scenario.parent / p).exists():
        return str(scenario.parent / p)
    return str(p)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Load and validate a scenario YAML.

    Raises
    ------
    ScenarioError
        Missing file, unknown keys, bad mode/rate/duration, a profile that does not parse or a
        setpoint that leaves the stroke, a controller file that does not load, bad plant overrides.
    """
    p = scenario_path(path)
    d = Document.load(p, ScenarioError)
    d.check_keys(_KEYS, required=('controller', 'setpoint', 'duration'))
    runs_doc = d.get('runs', None) or [{'name': 'run'}]
    if not isinstance(runs_doc, list):
        raise ScenarioError(f'{p}: runs: expected a list of {{name, plant}}, got {runs_doc!r}')
    runs = []
    try:
        controller = str(controller_path(str(d.get('controller'))))
    except ValueError as exc:
        raise ScenarioError(f'{p}: controller: {exc}') from None
    for i, r in enumerate(runs_doc):
        if not isinstance(r, Mapping) or not set(r) <= {'name', 'plant', 'controller'}:
            raise ScenarioError(f'{p}: runs[{i}]: expected a mapping with name, plant and optionally controller, '
                                f'got {r!r}')
        name = str(r.get('name', f'run{i}'))
        if not name.replace('_', '').replace('-', '').isalnum():
            raise ScenarioError(f'{p}: runs[{i}].name {name!r}: use letters, digits, - and _ only')
        own = ''
        if r.get('controller') is not None:
            try:
                own = str(controller_path(str(r['controller'])))
            except ValueError as exc:
                raise ScenarioError(f'{p}: runs[{i}].controller: {exc}') from None
        runs.append(RunSpec(name, dict(Document(r.get('plant'), f'{p}: runs[{i}].plant', ScenarioError).data), own))
    if len({r.name for r in runs}) != len(runs):
        raise ScenarioError(f'{p}: run names {[r.name for r in runs]} must be unique')
    sc = Scenario(
        name=str(d.get('name', p.stem)), path=str(p), controller=controller, mode=d.choice('mode', MODES, 'lockstep'),
        rate=d.number('rate', 1.0, 10000.0, 1000.0), duration=d.number('duration', 1e-3, 3600.0),
        substeps=d.integer('substeps', 1, 1000, 10),
        plant_config=_beside(p, d.get('plant_config', None)), design=_beside(p, d.get('design', None)),
        setpoint=dict(d.mapping('setpoint').data),
        disturbance=dict(d.mapping('disturbance').data) or {'type': 'constant', 'value': 0.0},
        runs=tuple(runs), watchdog_timeout=d.number('watchdog_timeout', 1e-3, 60.0, 0.1),
        description=str(d.get('description', '')), plant=dict(d.mapping('plant').data),
        relay=_relay(d.mapping('relay')))
    try:
        sp = sc.setpoint_profile()
        dp = sc.disturbance_profile()
        cases = {run.name: sc.controller_spec(run).case for run in sc.runs}
        case = sc.controller_spec().case
    except ValueError as exc:
        raise ScenarioError(f'{p}: {exc}') from None
    for run in sc.runs:
        if cases[run.name] != case:
            raise ScenarioError(f"{p}: run {run.name!r}: controller {run.controller} is of case {cases[run.name]!r}; "
                                f"expected the scenario's case {case!r} (its envelope judges every run)")
    for run in sc.runs:
        half = sc.plant_params(run).half_stroke
        lo, hi = profile_range(sp, sc.duration, sc.dt)
        if lo < -half or hi > half:
            raise ScenarioError(f'{p}: setpoint spans [{lo:g}, {hi:g}] m, outside the stroke +/-{half:g} m')
        hold = sc.plant_params(run).holding_force
        flo, fhi = profile_range(dp, sc.duration, sc.dt)
        if max(-flo, fhi) >= hold:
            raise ScenarioError(f'{p}: disturbance spans [{flo:g}, {fhi:g}] N; the cylinder can hold at most '
                                f'A_P (P_s - P_atm) = {hold:.6g} N (run {run.name!r})')
    return sc


def run_offline(sc: Scenario, run: RunSpec | None = None) -> ClosedLoopResult:
    """One run of the scenario through the offline closed loop (the reference for lockstep)."""
    run = run or sc.runs[0]
    params = sc.plant_params(run)
    law = TwoDofLaw(sc.controller_spec(run), rate=sc.rate, valve_limit=params.valve_limit)
    return simulate(params, law, sc.setpoint_profile(), sc.disturbance_profile(), sc.duration,
                    substeps=sc.substeps)
