"""``config/design.yaml``: validated design settings per case, and the case context built from them."""
from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.document import Document
from pneuservo_sim.files import find_config
from pneuservo_sim.plant_config import PlantConfig, UncertaintySpec, load_plant_config
from pneuservo_sim.uncertainty import UncertaintySet, uncertainty_set

from .errors import DesignConfigError
from .freq import PlantSet, design_grid
from .specs.bounds import TrackingBounds
from .specs.pressure_settings import PressureSettings, parse_pressure
from .specs.qft_settings import QftSettings, parse_qft
from .specs.spec_file import LoadStep
from .specs.weights import WEIGHT_NAMES, WeightParams
from .uncertainty_weight import UncertaintyWeight, fit_uncertainty_weight, multiplicative_envelope

__all__ = ['DesignConfig', 'CaseConfig', 'DesignCase', 'LoadStep', 'load_design_config', 'parse_design_config',
           'default_design_path']


def default_design_path() -> Path:
    """``config/design.yaml`` of the repository, or the installed copy under share/."""
    found = find_config('design.yaml')
    if found is None:
        raise DesignConfigError('design.yaml not found in config/ or share/pneuservo_design/config')
    return found


def _num(d: Mapping[str, Any], key: str, where: str, lo: float = -math.inf, hi: float = math.inf,
         lo_incl: bool = False) -> float:
    """``d[key]`` in ``(lo, hi]`` (``[lo, hi]`` with ``lo_incl``), checked by the one validator."""
    return Document(d, where, DesignConfigError).number(key, lo, hi, lo_open=not lo_incl)


def _int(d: Mapping[str, Any], key: str, where: str, lo: int, hi: int) -> int:
    return Document(d, where, DesignConfigError).integer(key, lo, hi, None)


DEFAULT_CERTIFICATE_ORDER = 3    # common.wm_certificate_order when design.yaml does not give it

_CONSTRAINTS = {'gm_db': 60.0, 'pm_deg': 90.0, 'rise_time_s': 100.0, 'settling_time_s': 100.0,
                'overshoot_pct': 100.0, 'load_recovery_s': 600.0}


@dataclass(frozen=True)
class CaseConfig:
    """Settings of one case (``small`` or ``wide``)."""

    name: str
    horizon: float
    bounds: TrackingBounds
    bounds_raw: Mapping[str, Any]
    table2: WeightParams
    table3: Mapping[str, float]
    controller_order: int
    prefilter_zeros: int
    prefilter_poles: int
    tau_range: tuple[float, float]
    search: Mapping[str, tuple[float, float]]
    constraints: Mapping[str, float]
    load: LoadStep = LoadStep()
    qft: QftSettings | None = None
    pressure: PressureSettings | None = None       # chamber-pressure feedback (pneuservo-design pressure)
    #: more PSO starting points besides ``table2`` (a derived case: :mod:`pneuservo_design.specs.derive`)
    starts: tuple[WeightParams, ...] = ()


@dataclass(frozen=True)
class DesignConfig:
    """All of design.yaml, validated."""

    shift: float
    epsilon: float
    frequency: tuple[float, float, int]
    qft_form: str
    wm_order: int
    dt: float
    pso_dt: float
    time_tolerance: float
    cases: Mapping[str, CaseConfig]
    pso: Mapping[str, Any]
    source: str = '<memory>'
    parameter_set: str | None = None     # plant.yaml's parameter set; None: the file's default
    certificate_order: int = DEFAULT_CERTIFICATE_ORDER   # order of a W_m fitted to a refined K to certify it
    #: the plant.yaml the cases are of (None: :func:`pneuservo_sim.plant_config.default_config_path`)
    plant_path: str | None = None
    #: load-mass sets of the cases that replace plant.yaml's ``uncertainty_sets`` (a project's specs)
    mass_sets: Mapping[str, UncertaintySpec] = dataclasses.field(default_factory=dict)

    def load_plant(self) -> PlantConfig:
        """The plant configuration of the cases: :attr:`plant_path` with :attr:`parameter_set`, its
        uncertainty sets replaced by :attr:`mass_sets`."""
        cfg = load_plant_config(self.plant_path, parameter_set=self.parameter_set)
        if self.mass_sets:
            cfg = dataclasses.replace(cfg, sets={**cfg.sets, **self.mass_sets})
        return cfg

    def case(self, name: str) -> CaseConfig:
        if name not in self.cases:
            raise DesignConfigError(f'case {name!r}: expected one of {sorted(self.cases)}')
        return self.cases[name]


def _case(name: str, d: Any, where: str) -> CaseConfig:
    if not isinstance(d, Mapping):
        raise DesignConfigError(f'{where}: expected a mapping, got {d!r}')
    known = {'horizon', 'bounds', 'table2', 'table3', 'controller_order', 'prefilter', 'search', 'constraints',
             'load', 'qft', 'pressure', 'starts'}
    unknown = sorted(set(d) - known)
    if unknown:
        raise DesignConfigError(f'{where}: unknown key(s) {unknown}; expected {sorted(known)}')
    search = d.get('search') or {}
    if set(search) != set(WEIGHT_NAMES):
        raise DesignConfigError(f'{where}.search: expected exactly the keys {list(WEIGHT_NAMES)}, got {sorted(search)}')
    box = {}
    for k in WEIGHT_NAMES:
        v = search[k]
        if (not isinstance(v, list) or len(v) != 2 or not all(isinstance(x, (int, float)) for x in v)
                or not 0 < v[0] < v[1] or not math.isfinite(v[1])):
            raise DesignConfigError(f'{where}.search.{k} = {v!r}: expected [min, max] with 0 < min < max')
        box[k] = (float(v[0]), float(v[1]))
    pre = d.get('prefilter') or {}
    cons = d.get('constraints') or {}
    for k in cons:
        if k not in _CONSTRAINTS:
            raise DesignConfigError(f'{where}.constraints: unknown key {k!r}; expected {list(_CONSTRAINTS)}')
        _num(cons, k, f'{where}.constraints', 0.0, _CONSTRAINTS[k], lo_incl=True)
    tr = pre.get('tau_range', [2e-3, 2.0])
    if (not isinstance(tr, list) or len(tr) != 2 or not all(isinstance(v, (int, float)) for v in tr)
            or not 0 < tr[0] < tr[1]):
        raise DesignConfigError(f'{where}.prefilter.tau_range = {tr!r}: expected [min, max] with 0 < min < max (s)')
    return CaseConfig(
        name=name, horizon=_num(d, 'horizon', where, 0.0, 600.0),
        bounds=TrackingBounds.from_mapping(d.get('bounds') or {}, f'{where}.bounds'),
        bounds_raw=d.get('bounds'), table2=WeightParams.from_mapping(d.get('table2') or {}, f'{where}.table2'),
        table3=dict(d.get('table3') or {}), controller_order=_int(d, 'controller_order', where, 1, 30),
        prefilter_zeros=_int(pre, 'zeros', f'{where}.prefilter', 0, 4),
        prefilter_poles=_int(pre, 'poles', f'{where}.prefilter', 1, 4),
        tau_range=(float(tr[0]), float(tr[1])), search=box,
        constraints={k: float(v) for k, v in cons.items()}, load=LoadStep.parse(d.get('load'), f'{where}.load'),
        qft=parse_qft(d['qft'], f'{where}.qft') if 'qft' in d else None,
        pressure=parse_pressure(d['pressure'], f'{where}.pressure') if 'pressure' in d else None,
        starts=_starts(d.get('starts'), f'{where}.starts'))


def _starts(d: Any, where: str) -> tuple[WeightParams, ...]:
    if d is None:
        return ()
    if not isinstance(d, list):
        raise DesignConfigError(f'{where} = {d!r}: expected a list of weight sets like table2')
    return tuple(WeightParams.from_mapping(w if isinstance(w, Mapping) else {}, f'{where}[{i}]') for i, w in enumerate(d))


def parse_design_config(doc: Any, source: str = '<memory>') -> DesignConfig:
    """Validate a parsed design.yaml document; errors name the key, the value and what was expected."""
    if not isinstance(doc, Mapping) or not {'common', 'cases', 'pso'} <= set(doc):
        raise DesignConfigError(f'{source}: expected a mapping with common, cases and pso')
    c = doc['common']
    w = f'{source}: common'
    fr = c.get('frequency') or {}
    fmin, fmax = _num(fr, 'min', f'{w}.frequency', 0.0), _num(fr, 'max', f'{w}.frequency', 0.0)
    if fmax <= fmin:
        raise DesignConfigError(f'{w}.frequency: max {fmax} must exceed min {fmin}')
    form = c.get('qft_form', 'db')
    if form not in ('db', 'printed'):
        raise DesignConfigError(f'{w}.qft_form = {form!r}: expected "db" or "printed"')
    cases = {k: _case(k, v, f'{source}: cases.{k}') for k, v in (doc['cases'] or {}).items()}
    pso = dict(doc['pso'] or {})
    if pso.get('method', 'constricted') not in ('constricted', 'paper'):
        raise DesignConfigError(f'{source}: pso.method = {pso.get("method")!r}: expected "constricted" or "paper"')
    for k in ('swarm', 'iterations'):
        _int(pso, k, f'{source}: pso', 1, 10000)
    return DesignConfig(
        shift=_num(c, 'shift', w, 0.0, 100.0), epsilon=_num(c, 'epsilon', w, 0.0, 1.0),
        frequency=(fmin, fmax, _int(fr, 'points', f'{w}.frequency', 10, 100000)), qft_form=form,
        wm_order=_int(c, 'wm_order', w, 1, 8), dt=_num(c, 'dt', w, 0.0, 0.1),
        pso_dt=_num(c, 'pso_dt', w, 0.0, 0.1),
        time_tolerance=_num(c, 'time_tolerance', w, 0.0, 1.0, lo_incl=True), cases=cases, pso=pso, source=source,
        certificate_order=(_int(c, 'wm_certificate_order', w, 1, 8) if 'wm_certificate_order' in c
                           else DEFAULT_CERTIFICATE_ORDER))


def load_design_config(path: str | os.PathLike[str] | None = None) -> DesignConfig:
    """Load ``path`` (default :func:`default_design_path`) and validate it."""
    p = Path(path) if path is not None else default_design_path()
    return parse_design_config(dict(Document.load(p, DesignConfigError).data), str(p))


@dataclass
class DesignCase:
    """Everything the design of one case needs: plant set, grid, W_m, bounds, step envelopes."""

    design: DesignConfig
    case: CaseConfig
    plant_config: PlantConfig | None = None    # default: plant.yaml with the design's parameter set
    #: the static load-pressure feedback (V/Pa) the plants are seen through: a cascade's position
    #: law is designed on :meth:`PlantSet.with_pressure_feedback` of the set (0: the bare plants)
    inner_pressure_gain: float = 0.0

    def __post_init__(self) -> None:
        if self.plant_config is None:
            self.plant_config = self.design.load_plant()
        elif self.design.parameter_set is not None:
            self.plant_config = self.plant_config.with_set(self.design.parameter_set)
        force = self.case.load.force_n
        hold = min(p.holding_force for p in (self.plant_config.nominal, *self.uncertainty.grid))
        if not force < hold:
            raise DesignConfigError(
                f'{self.design.source}: cases.{self.case.name}.load.force_n = {force!r} N: expected a load the '
                f'cylinder can hold, below A_P (P_s - P_atm) = {hold:.6g} N')

    def on_sample(self, n: int, seed: int = 0) -> DesignCase:
        """The same case on ``n`` plants drawn from the set's continuous box (seeded,
        :meth:`pneuservo_sim.uncertainty.UncertaintySet.sample`) instead of the grid. W_m stays
        the grid's, so its certificate on the sample says whether it also bounds these plants.

        Raises
        ------
        pneuservo_sim.errors.ParameterError
            If ``n`` is not an integer >= 1.
        """
        us = self.uncertainty
        sample = UncertaintySet(us.name, us.nominal, tuple(us.sample(n, seed)), us.bounds, us.parameter_set)
        other = DesignCase(self.design, self.case, self.plant_config, self.inner_pressure_gain)
        other.__dict__['uncertainty'] = sample
        other.__dict__['wm'] = self.wm
        return other

    def with_weight(self, wm: UncertaintyWeight) -> DesignCase:
        """The same case certified with another W_m (e.g. the one a controller file carries, or
        :func:`pneuservo_design.uncertainty_weight.weight_for_controller`); plants and grids are shared."""
        other = DesignCase(self.design, self.case, self.plant_config, self.inner_pressure_gain)
        for key in ('uncertainty', 'plants', 'omega', 'plant_response'):
            if key in self.__dict__:
                other.__dict__[key] = self.__dict__[key]
        other.__dict__['wm'] = wm
        return other

    @cached_property
    def uncertainty(self) -> UncertaintySet:
        return uncertainty_set(self.plant_config, self.case.name)

    @cached_property
    def plants(self) -> PlantSet:
        bare = PlantSet.from_params(self.uncertainty.nominal, self.uncertainty.grid)
        return bare.with_pressure_feedback(self.inner_pressure_gain)

    @cached_property
    def omega(self) -> np.ndarray:
        lo, hi, n = self.design.frequency
        return design_grid(lo, hi, n, self.plants.resonances())

    @cached_property
    def plant_response(self) -> np.ndarray:
        return self.plants.response(self.omega)

    @cached_property
    def wm(self) -> UncertaintyWeight:
        return fit_uncertainty_weight(self.omega, multiplicative_envelope(self.plants, self.omega),
                                      self.design.wm_order)

    @cached_property
    def t(self) -> np.ndarray:
        return np.arange(int(round(self.case.horizon / self.design.dt)) + 1) * self.design.dt

    @cached_property
    def envelopes(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit-step responses of T_L and T_U on :attr:`t`."""
        return self.case.bounds.steps(self.t)
