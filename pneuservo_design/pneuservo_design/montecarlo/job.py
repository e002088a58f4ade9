"""A Monte Carlo job from what a user names (controller, parameter set, config, scenario, seed), and
back from the ``job`` section of a run's ``summary.json`` (for ``pneuservo-mc replay``).

The scenario is the case's: a ``step_m`` step at t = 0 and the case's load step (``load`` in
``config/design.yaml``) at its ``horizon``, for twice the horizon; then ``scenario:`` of
``config/montecarlo.yaml``, then ``--scenario FILE``, each overriding what it sets. The step
envelope comes from the case's T_L/T_U (eqs 27-30).
"""
from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.document import Document
from pneuservo_sim.errors import ConfigError
from pneuservo_sim.loop.controller_file import ControllerSpec, controller_path, load_controller
from pneuservo_sim.montecarlo.job import Job, McScenario, parse_scenario
from pneuservo_sim.montecarlo.sampling import DEFAULT_BOX, load_montecarlo_config, parse_montecarlo_config
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.uncertainty import uncertainty_set

from ..design_config import DesignConfig, load_design_config
from .summary import SpecRow, spec_rows

__all__ = ['build_job', 'job_document', 'job_from_document', 'design_of_document', 'case_rows',
           'FRICTION_KEYS', 'scaled_friction']

#: the Monte Carlo ranges that are forces, and scale with the cylinder's
FRICTION_KEYS = ('coulomb_friction', 'static_friction')


def scaled_friction(doc: Mapping[str, Any], ratio: float) -> dict[str, Any]:
    """A montecarlo.yaml document with the friction ranges of every box (``ranges`` and each of
    ``boxes``) times ``ratio``, e.g. a cylinder's full force :math:`A_P (P_s - P_{atm})` over that of
    the cylinder the file was written for, so that a friction range is the same share of the force."""
    out = copy.deepcopy(dict(doc))
    for box in [out.get('ranges') or {}, *(out.get('boxes') or {}).values()]:
        for key in FRICTION_KEYS:
            if key in box:
                box[key] = [float(f'{ratio * float(v):.6g}') for v in box[key]]
    return out


def _envelope(design: DesignConfig, case: str, sc: McScenario) -> tuple[np.ndarray, np.ndarray]:
    env = design.case(case).bounds.envelope(case, horizon=sc.load_time_s + sc.dt, dt=sc.dt)
    t = np.arange(sc.n_load) * sc.dt
    return env.around(t, 0.0, 0.0, sc.step_m)


def build_job(controller: str, *, parameter_set: str | None = None, seed: int = 0, config: str | None = None,
              scenario: str | None = None, plant_config: str | None = None,
              design: DesignConfig | None = None, box: str | None = None) -> tuple[Job, DesignConfig]:
    """The job of a run (module notes) on the box ``box`` of the Monte Carlo config (None: its
    ``ranges``). Errors (ConfigError, ValueError subclasses) name the value."""
    spec = load_controller(controller_path(controller))
    design = design or load_design_config()
    if spec.case not in design.cases:
        raise ConfigError(f'controller {controller!r}: case {spec.case!r} is not a case of {design.source} '
                          f'({sorted(design.cases)}); a cylinder project\'s law runs with its folder: --project DIR')
    case = design.case(spec.case)
    pset = None if parameter_set in (None, 'default') else parameter_set
    cfg = (dataclasses.replace(design, parameter_set=pset).load_plant() if plant_config is None    # a project's cylinder
           else load_plant_config(plant_config, parameter_set=pset))
    uset = uncertainty_set(cfg, spec.case)
    mc = load_montecarlo_config(config).with_box(box)
    half = uset.nominal.half_stroke
    sc = McScenario(force_n=case.load.force_n, load_time_s=case.horizon, duration_s=2.0 * case.horizon,
                    band_m=case.load.band_m)
    sc = parse_scenario(mc.scenario, f'{mc.source}: scenario', sc, half)
    if scenario is not None:
        d = Document.load(Path(scenario), ConfigError)
        body = d.data.get('scenario', d.data) if isinstance(d.data.get('scenario'), dict) else d.data
        sc = parse_scenario(dict(body), str(scenario), sc, half)
    job = Job(spec, uset.nominal, dict(uset.bounds), mc, seed, sc, _envelope(design, spec.case, sc), spec.case)
    return job, design


def case_rows(design: DesignConfig, job: Job) -> list[SpecRow]:
    """The spec rows of the job's case (:func:`pneuservo_design.montecarlo.summary.spec_rows`): Table 3's H-infinity/QFT
    column and the case's ``constraints``, or for a standard QFT design (``design.method`` of its
    file) Table 3's standard-QFT column and ``qft.constraints``, the rows that design answers to."""
    c = design.case(job.case)
    if job.spec.design.method == 'standard QFT':
        return spec_rows(dict(c.qft.paper), dict(c.qft.constraints), c.load.recovery_s,
                         design.time_tolerance * abs(job.scenario.step_m), table='Table 3 QFT')
    return spec_rows(dict(c.table3), dict(c.constraints), c.load.recovery_s,
                     design.time_tolerance * abs(job.scenario.step_m))


def job_document(job: Job, parameter_set: str, plant_config: str | None, project: str | None = None
                 ) -> dict[str, Any]:
    """What ``replay`` needs to rebuild the job, as JSON (``project``: the cylinder project whose
    case and cylinder the run was of, None for config/'s)."""
    cfg = job.config
    doc: dict[str, Any] = {'controller': job.spec.path, 'case': job.case, 'parameter_set': parameter_set,
            'plant_config': plant_config, 'project': project, 'seed': job.seed, 'scenario': job.scenario.as_dict(),
            'montecarlo': {'sampler': cfg.sampler, 'valve_models': list(cfg.valve_models),
                           'friction_model': cfg.friction_model, 'box': cfg.box,
                           'ranges': {k: list(v) for k, v in cfg.ranges.items()}, 'source': cfg.source},
            'rest_band_m': job.spec.rest_band_m, **_blocks(job.spec)}
    doc['montecarlo']['pressure_ranges'] = {k: list(v) for k, v in cfg.pressure_ranges.items()}
    return doc


_BLOCK_KEYS = ('controller_K', 'controller_F', 'controller_H')


def _blocks(spec: ControllerSpec) -> dict[str, dict[str, list[float]]]:
    """The coefficients of K, F (and H, for a law with pressure feedback) as a run's summary holds them."""
    blocks = zip(_BLOCK_KEYS, (spec.K, spec.F, spec.H))
    return {key: {'num': list(tf.num), 'den': list(tf.den)} for key, tf in blocks if tf is not None}


def design_of_document(doc: dict[str, Any]) -> DesignConfig:
    """The design configuration of a run's job document: its ``project``'s, else config/design.yaml."""
    if doc.get('project'):
        from ..project import load_project
        return load_project(doc['project']).design
    return load_design_config()


def job_from_document(doc: dict[str, Any], where: str) -> tuple[Job, DesignConfig]:
    """The job of a run folder's ``summary.json``; refuses a controller file changed since."""
    try:
        keys = ('sampler', 'valve_models', 'ranges', 'pressure_ranges')    # pressure_ranges: since version 2
        mc = parse_montecarlo_config({k: doc['montecarlo'][k] for k in keys if k in doc['montecarlo']}
                                     # a run from before the stick/slip model had the smooth one
                                     | {'friction_model': doc['montecarlo'].get('friction_model', 'smooth')},
                                     f'{where}: montecarlo')
        mc = dataclasses.replace(mc, box=str(doc['montecarlo'].get('box', DEFAULT_BOX)))
        spec = load_controller(doc['controller'])
        design = design_of_document(doc)
        pset = doc.get('parameter_set')
        pset = None if pset in (None, 'default') else pset
        uset = uncertainty_set(dataclasses.replace(design, parameter_set=pset).load_plant() if doc.get('project')
                               else load_plant_config(doc.get('plant_config'), parameter_set=pset), doc['case'])
        sc = McScenario(**doc['scenario'])
    except (KeyError, TypeError) as exc:
        raise ConfigError(f'{where}: not a pneuservo-mc run summary (job section: {exc})') from None
    if ({k: doc[k] for k in _BLOCK_KEYS if k in doc} != _blocks(spec)
            or float(doc.get('rest_band_m', 0.0)) != spec.rest_band_m):
        raise ConfigError(f'{where}: controller {doc["controller"]} has changed since the run; replay needs the '
                          'controller the run used')
    job = Job(spec, uset.nominal, dict(uset.bounds), mc, int(doc['seed']), sc, _envelope(design, doc['case'], sc),
              doc['case'])
    return job, design
