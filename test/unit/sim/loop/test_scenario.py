from __future__ import annotations

import numpy as np
import pytest
import yaml
from pneuservo_sim.analysis.metrics import step_segments
from pneuservo_sim.loop.closed_loop import simulate
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.errors import ScenarioError
from pneuservo_sim.loop.law import TwoDofLaw
from pneuservo_sim.loop.scenario import load_scenario, run_offline

from ....conftest import ROOT


@pytest.mark.parametrize('name', ['demo', 'paper_small', 'small', 'qft_small', 'paper_wide', 'wide', 'qft_wide'])
def test_shipped_scenarios_load(name):
    sc = load_scenario(ROOT / 'config' / 'scenarios' / f'{name}.yaml')
    assert sc.mode == 'lockstep' and len(sc.runs) == (3 if name == 'demo' else 2)
    masses = [sc.plant_params(r).load_mass for r in sc.runs]
    assert masses[0] < masses[1]                       # load-mass change between runs


def test_the_demo_runs_the_heavy_load_with_both_laws():
    sc = load_scenario(ROOT / 'config' / 'scenarios' / 'demo.yaml')
    heavy, again = sc.run('heavy'), sc.run('heavy_pressure')
    assert sc.plant_params(heavy) == sc.plant_params(again)
    assert not sc.controller_spec(heavy).uses_pressure and sc.controller_spec(again).uses_pressure
    assert [c.rsplit('/', 1)[-1] for c in sc.controllers] == ['wide.yaml', 'wide_pressure.yaml']


def test_a_run_with_its_own_controller_runs_that_law_offline(tmp_path):
    p = _write(tmp_path, controller='small', runs=[{'name': 'a'}, {'name': 'b', 'controller': 'small_pressure'}],
               disturbance={'type': 'step', 'time': 0.25, 'value': 100.0})
    sc = load_scenario(p)
    for run, name in (('a', 'small'), ('b', 'small_pressure')):
        params = sc.plant_params(sc.run(run))
        law = TwoDofLaw(load_controller(name), rate=sc.rate, valve_limit=params.valve_limit)
        ref = simulate(params, law, sc.setpoint_profile(), sc.disturbance_profile(), sc.duration)
        assert np.array_equal(run_offline(sc, sc.run(run)).u, ref.u), run
    assert not np.array_equal(run_offline(sc, sc.run('a')).u, run_offline(sc, sc.run('b')).u)


def _write(tmp_path, **doc):
    base = {'controller': 'paper_small', 'duration': 0.5, 'setpoint': {'type': 'step', 'time': 0.1, 'value': 0.01}}
    base.update(doc)
    p = tmp_path / 's.yaml'
    p.write_text(yaml.safe_dump(base))
    return p


@pytest.mark.parametrize('doc, words', [
    ({'mode': 'fast'}, ['mode', 'fast']),
    ({'rate': 0.0}, ['rate', '0']),
    ({'duration': 'long'}, ['duration', 'long']),
    ({'speed': 1}, ['unknown key', 'speed']),
    ({'controller': 'nope'}, ['controller', 'nope']),
    ({'setpoint': {'type': 'step', 'time': 0.1, 'value': 0.03}}, ['outside the stroke']),
    ({'disturbance': {'type': 'warp'}}, ['disturbance.type', 'warp']),
    ({'runs': [{'name': 'a'}, {'name': 'a'}]}, ['unique']),
    ({'runs': [{'name': 'x', 'plant': {'load_mass': -1.0}}]}, ['load_mass', '-1']),
    ({'runs': [{'name': 'bad name'}]}, ['bad name']),
    ({'runs': [{'name': 'x', 'controller': 'nope'}]}, ['runs[0].controller', 'nope']),
    ({'runs': [{'name': 'x', 'controller': 'wide'}]}, ["run 'x'", "case 'wide'", "scenario's case 'small'"]),
    ({'runs': [{'name': 'x', 'control': 'wide'}]}, ['runs[0]', 'control']),
    ({'disturbance': {'type': 'step', 'time': 0.1, 'value': -3000.0}}, ['-3000', 'can hold at most', '2493.']),
])
def test_bad_scenarios_name_the_problem(tmp_path, doc, words):
    with pytest.raises(ScenarioError) as exc:
        load_scenario(_write(tmp_path, **doc))
    for w in words:
        assert w in str(exc.value)


def test_run_offline_applies_run_overrides_and_profiles(tmp_path):
    p = _write(tmp_path, disturbance={'type': 'step', 'time': 0.3, 'value': 40.0},
               runs=[{'name': 'light', 'plant': {'load_mass': 0.5}}, {'name': 'heavy', 'plant': {'load_mass': 5.0}}])
    sc = load_scenario(p)
    light, heavy = (run_offline(sc, sc.run(n)) for n in ('light', 'heavy'))
    assert light.t.size == 500 and light.load_force[299] == 0.0 and light.load_force[300] == 40.0
    assert not np.array_equal(light.position, heavy.position)
    with pytest.raises(ScenarioError, match='no run'):
        sc.run('medium')


def test_step_segments_cut_at_every_setpoint_change():
    t = np.arange(3000) * 1e-3
    r = np.where(t >= 0.5, 1.0, 0.0) - np.where(t >= 2.0, 2.0, 0.0)
    y = np.zeros_like(t)
    for k in range(1, t.size):                         # first-order lag, tau 0.1 s
        y[k] = y[k - 1] + (r[k - 1] - y[k - 1]) * (1 - np.exp(-1e-3 / 0.1))
    seg = step_segments(t, r, y)
    assert [(s['from'], s['to']) for s in seg] == [(0.0, 1.0), (1.0, -1.0)]
    assert seg[0]['t_start_s'] == pytest.approx(0.5)
    # first order: 0 -> 90 % at tau ln 10, settling (2 %) at tau ln 50, no overshoot
    assert seg[0]['rise_time_s'] == pytest.approx(0.1 * np.log(10), abs=2e-3)
    assert seg[0]['settling_time_s'] == pytest.approx(0.1 * np.log(50), abs=2e-3)
    assert seg[0]['overshoot_pct'] == 0.0
    assert seg[0]['t_end_s'] == pytest.approx(2.0) and seg[1]['t_end_s'] == pytest.approx(t[-1])
    # a load change ends a step's window: the second step is judged only until t = 2.3 s
    cut = step_segments(t, r, y, breaks=np.array([0.2, 2.3]))
    assert cut[0]['t_end_s'] == pytest.approx(2.0) and cut[1]['t_end_s'] == pytest.approx(2.3)
    assert np.isnan(cut[1]['settling_time_s']) and not np.isnan(seg[1]['settling_time_s'])
