"""The Monte Carlo closed loop: a sample's metrics are those of its offline lockstep run, the SIMD
lane path equals the row path bit for bit, stiff samples get the sub-steps they need, a diverged
sample is reported and not raised, and the scenario is validated."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from pneuservo_sim.analysis.metrics import step_metrics
from pneuservo_sim.errors import ConfigError, SimulationError
from pneuservo_sim.loop.closed_loop import simulate
from pneuservo_sim.loop.controller_file import controller_path, load_controller
from pneuservo_sim.montecarlo import chunk as chunk_mod
from pneuservo_sim.montecarlo.chunk import run_chunk, run_params, substeps_for
from pneuservo_sim.montecarlo.job import METRICS, Job, McScenario, parse_scenario
from pneuservo_sim.montecarlo.sampling import MonteCarloConfig, load_montecarlo_config
from pneuservo_sim.plant import Plant
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.profiles import Steps
from pneuservo_sim.uncertainty import uncertainty_set

SC = McScenario(step_m=0.01, force_n=100.0, load_time_s=0.8, duration_s=1.6, band_m=2e-4)


def _job(config: MonteCarloConfig, controller: str = 'small', sc: McScenario = SC) -> Job:
    spec = load_controller(controller_path(controller))
    us = uncertainty_set(load_plant_config(), spec.case)
    # a made-up envelope (the design's needs python-control): +-30 % around a first-order step
    t = np.arange(sc.n_load) * sc.dt
    s = 1.0 - np.exp(-t / 0.08)
    env = (0.7 * s * sc.step_m, np.minimum(1.3 * s, 1.002) * sc.step_m)
    return Job(spec, us.nominal, dict(us.bounds), config, 3, sc, env, spec.case)


def _m(row: np.ndarray) -> dict[str, float]:
    return dict(zip(METRICS, row.tolist()))


@pytest.fixture(scope='module')
def full_job() -> Job:
    return _job(load_montecarlo_config())


def _offline(job: Job, p, nsub):
    sc = job.scenario
    return simulate(p, job.law(p.valve_limit), Steps((0.0,), (sc.step_m,)),
                    Steps(((sc.n_load - 0.5) * sc.dt,), (sc.force_n,)), sc.duration_s, substeps=nsub)


@pytest.mark.parametrize('index', [0, 5, 11])
@pytest.mark.determinism
def test_sample_metrics_are_those_of_its_offline_lockstep_run(full_job, index):
    """Exact (``==``) where the kernel and the offline loop compute a figure the same way from
    samples that are bit-for-bit the same (one plant, law and sensor kernel in one binary: a peak,
    a fraction); within 1e-12 s or 1e-15 m where the offline side uses another routine on those
    samples (:func:`step_metrics`' interpolation, a numpy sum), i.e. rounding of a few operations."""
    job, sc = full_job, full_job.scenario
    p = job.sampler().params(index, 1)[0]
    assert p.coulomb_friction > 0 and p.sensor_noise_std > 0 and p.valve_time_constant > 0   # nonlinear
    nsub, m = run_params(job, [p])
    got = _m(m[0])
    res = _offline(job, p, int(nsub[0]))
    y, n1 = res.position, sc.n_load
    ref = step_metrics(res.t[:n1], y[:n1], target=sc.step_m, initial=0.0)
    assert got['rise_time_s'] == pytest.approx(ref.rise_time_s, abs=1e-12)
    if math.isnan(ref.settling_time_s):
        assert math.isnan(got['settling_time_s'])
    else:
        assert got['settling_time_s'] == pytest.approx(ref.settling_time_s, abs=1e-12)
    assert got['overshoot_pct'] == pytest.approx(ref.overshoot_pct, abs=1e-12)
    e = y[n1:] - sc.step_m
    assert got['load_peak_m'] == np.abs(e).max()
    out = np.flatnonzero(np.abs(e) > sc.band_m)
    want_rec = 0.0 if not out.size else (math.inf if out[-1] == e.size - 1 else (out[-1] + 1) * sc.dt)
    assert got['load_recovery_s'] == pytest.approx(want_rec, abs=1e-12)
    assert got['iae_m_s'] == pytest.approx(np.sum(np.abs(y - sc.step_m)) * sc.dt, rel=1e-12)
    assert got['saturation_fraction'] == np.mean(np.abs(res.u) >= p.valve_limit)
    lo, hi = job.envelope
    assert got['envelope_violation_m'] == pytest.approx(np.max(np.maximum(y[:n1] - hi, lo - y[:n1])), abs=1e-15)
    tail = y[-(res.t.size // 20):]
    assert got['stable'] == float(np.ptp(tail) <= sc.band_m)
    assert got['steady_error_m'] == pytest.approx(np.mean(tail - sc.step_m), abs=1e-15)


@pytest.mark.determinism
@pytest.mark.parametrize('friction', [None, 'stick', 'smooth'])
def test_lane_path_equals_row_path_bit_for_bit(monkeypatch, friction):
    """The SIMD lane kernels (both valve models; without Coulomb/Stribeck friction and with either
    friction model; the smooth one also brings several sub-step counts) against run_samples, the
    single plant's kernel per sample.

    Exact equality: the lane kernel performs the single plant's operations in the same order on
    each lane (no reassociation, no fastmath)."""
    ranges = {'sensor_noise_std': (0.0, 2e-3), 'sensor_quantisation': (0.0, 1e-3),
              'valve_time_constant': (5e-4, 5e-3)}
    if friction:
        ranges.update({'coulomb_friction': (0.0, 20.0), 'static_friction': (0.0, 30.0)})
    job = _job(MonteCarloConfig(valve_models=('linear', 'orifice'), ranges=ranges,
                                friction_model=friction or 'stick'), 'small')
    plist = job.sampler().params(0, 48)
    nsub = np.array([substeps_for(p, SC.dt) for p in plist])
    groups = chunk_mod._groups(np.stack([chunk_mod.pack_params(p) for p in plist]), nsub)
    assert len(groups) >= 2 and all(f == bool(friction) for _, f in groups)
    assert (len(set(nsub.tolist())) > 1) == (friction == 'smooth')
    _, lanes = run_params(job, plist)
    monkeypatch.setattr(chunk_mod, 'LANES', False)
    _, rows = run_params(job, plist)
    assert np.array_equal(lanes, rows, equal_nan=True)
    assert (lanes[:, METRICS.index('iae_m_s')] > 0).all() and np.isfinite(lanes[:, METRICS.index('rise_time_s')]).all()


def test_a_stiff_sample_gets_the_substeps_it_needs(full_job, monkeypatch):
    """Light piston with smooth stiction: 10 sub-steps are stable but wrong (the stick-slip is
    smeared out); substeps_for's count agrees with twice as many. The stick/slip model has no
    stiff slope at rest: it needs no more than the frictionless plant. A fast valve lag: 10
    sub-steps diverge."""
    nom = load_plant_config().nominal
    assert substeps_for(nom, 1e-3) == 10                          # the paper's plant: the default
    p = nom.replace(load_mass=0.1, coulomb_friction=5.0, static_friction=25.0, viscous_friction=40.0)
    assert substeps_for(p, 1e-3) == substeps_for(p.replace(coulomb_friction=0.0, static_friction=0.0), 1e-3)
    p = p.replace(friction_model='smooth')
    n = substeps_for(p, 1e-3)
    assert n > 50

    def metrics(count: int) -> dict[str, float]:
        monkeypatch.setattr(chunk_mod, 'substeps_for', lambda q, dt, base=10: count)
        return _m(run_params(full_job, [p])[1][0])
    ours, finer, coarse = metrics(n), metrics(2 * n), metrics(10)
    for key in ('rise_time_s', 'overshoot_pct', 'load_peak_m', 'load_recovery_s', 'iae_m_s'):
        assert ours[key] == pytest.approx(finer[key], rel=1e-3, abs=1e-6), key
    assert abs(coarse['iae_m_s'] - ours['iae_m_s']) > 10 * abs(finer['iae_m_s'] - ours['iae_m_s'])
    lag = nom.replace(valve_time_constant=1e-5)
    with pytest.raises(SimulationError):
        plant = Plant(lag, substeps=10)
        for _ in range(50):
            plant.step(0.1, 0.0, 1e-3)
    plant = Plant(lag, substeps=substeps_for(lag, 1e-3))
    for _ in range(50):
        plant.step(0.1, 0.0, 1e-3)


def test_a_diverged_sample_is_reported_not_raised(full_job, monkeypatch):
    p = load_plant_config().nominal.replace(valve_time_constant=1e-5, coulomb_friction=1.0)
    monkeypatch.setattr(chunk_mod, 'substeps_for', lambda q, dt, base=10: 2)
    nsub, m = run_params(full_job, [p, full_job.nominal])
    bad, good = _m(m[0]), _m(m[1])
    assert math.isnan(bad['rise_time_s']) and math.isnan(bad['iae_m_s']) and bad['stable'] == 0.0
    assert math.isfinite(good['iae_m_s'])


@pytest.mark.determinism
def test_chunk_result_is_independent_of_the_chunking(full_job):
    """Exact equality: a sample depends on (seed, index) alone, whatever chunk runs it."""
    whole = run_chunk(full_job, 4, 6)
    parts = [run_chunk(full_job, 4, 2), run_chunk(full_job, 6, 4)]
    assert np.array_equal(whole.metrics, np.concatenate([r.metrics for r in parts]), equal_nan=True)
    assert np.array_equal(whole.values, np.concatenate([r.values for r in parts]))
    assert whole.models == parts[0].models + parts[1].models


@pytest.mark.parametrize('over, words', [
    ({'step_m': 0.0}, 'step_m = 0'),
    ({'step_m': 0.5}, 'step_m'),
    ({'load_time_s': 2.0}, 'load_time_s'),
    ({'rate_hz': 0.0}, 'rate_hz'),
    ({'substeps': 0}, 'substeps'),
    ({'colour': 1}, 'colour'),
])
def test_bad_scenarios_name_the_value(over, words):
    with pytest.raises(ConfigError, match=words):
        parse_scenario({**dataclasses.asdict(SC), **over}, 'mc.yaml', SC, 0.025)


def test_scenario_nulls_keep_the_defaults():
    sc = parse_scenario({'force_n': None, 'step_m': -0.005}, 'mc.yaml', SC, 0.025)
    assert sc.force_n == SC.force_n and sc.step_m == -0.005 and sc.n_load == 800 and sc.steps == 1600


@pytest.fixture(scope='module')
def pressure_job() -> Job:
    sc = McScenario(step_m=0.01, force_n=100.0, load_time_s=1.0, duration_s=2.5, band_m=2e-4)
    return _job(load_montecarlo_config(), 'wide_pressure', sc)


@pytest.mark.determinism
def test_a_pressure_law_sample_is_its_offline_lockstep_run_transducers_included(pressure_job):
    """The kernel's transducers (lag, gain, offset, noise, quantisation) and the law's pressure
    input against PlantCore's PressureSensors through ControllerCore: the same load figures
    exactly; the pressure ranges are sampled for this law only."""
    job, sc = pressure_job, pressure_job.scenario
    names = job.sampler().names
    assert {'pressure_gain_a', 'pressure_offset_b'} <= set(names)
    assert 'pressure_gain_a' not in _job(load_montecarlo_config()).sampler().names
    for index in (0, 3):
        p = job.sampler().params(index, 1)[0]
        assert p.pressure_noise_std > 0 and p.pressure_offset_a != 0.0 and p.pressure_gain_b != 1.0
        nsub, m = run_params(job, [p])
        got = _m(m[0])
        res = _offline(job, p, int(nsub[0]))
        e = res.position[sc.n_load:] - sc.step_m
        assert got['load_peak_m'] == np.abs(e).max()
        assert got['iae_m_s'] == pytest.approx(np.sum(np.abs(res.position - sc.step_m)) * sc.dt, rel=1e-12)


@pytest.mark.determinism
def test_a_pressure_law_lane_path_equals_the_row_path_bit_for_bit(pressure_job, monkeypatch):
    plist = pressure_job.sampler().params(0, 12)
    _, lanes = run_params(pressure_job, plist)
    monkeypatch.setattr(chunk_mod, 'LANES', False)
    _, rows = run_params(pressure_job, plist)
    assert np.array_equal(lanes, rows, equal_nan=True)


@pytest.mark.slow
def test_sticking_friction_needs_no_more_substeps_for_the_population(monkeypatch):
    """Stick-slip makes one cylinder sensitive to the step size (where it sticks), not the
    population: each row's yield over 200 frictional cylinders at 10 sub-steps (what substeps_for
    gives almost all of them) is within 3 points of the yield at 40."""
    job = _job(load_montecarlo_config(), 'small')
    plist = job.sampler().params(0, 200)
    assert sum(substeps_for(p, SC.dt) == 10 for p in plist) >= 195
    assert sum(p.static_friction > p.coulomb_friction for p in plist) > 100
    limits = {'rise_time_s': 0.292, 'settling_time_s': 0.533, 'overshoot_pct': 0.1, 'load_recovery_s': 0.533}
    yields = {}
    for n in (10, 40):
        monkeypatch.setattr(chunk_mod, 'substeps_for', lambda q, dt, base=10, n=n: n)
        m = run_params(job, plist)[1]
        yields[n] = {k: float(np.mean(m[:, METRICS.index(k)] <= v)) for k, v in limits.items()}
        yields[n]['stable'] = float(np.mean(m[:, METRICS.index('stable')] >= 1))
    for key in yields[10]:
        assert abs(yields[10][key] - yields[40][key]) <= 0.03, (key, yields)
