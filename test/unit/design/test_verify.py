from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.verify.linear import verify
from pneuservo_sim.analysis.metrics import step_metrics
from pneuservo_sim.loop.controller_file import load_controller


@pytest.fixture(scope='module', params=['small', 'wide'])
def paper(request):
    d = load_design_config()
    case = DesignCase(d, d.case(request.param))
    spec = load_controller(f'paper_{request.param}')
    k, f = control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den)
    return case, k, f, verify(case, k, f)


def test_paper_controllers_do_not_meet_their_bounds_in_the_time_domain(paper):
    _, _, _, v = paper
    assert v['stable']
    assert v['bounds']['time_ok'] is False and v['bounds']['time_worst'] > 0.02   # 14 % small, 3.4 % wide


def test_nominal_figures_are_independent_computations(paper):
    case, k, f, v = paper
    g = case.plants.tf(0)
    gm, pm, *_ = control.stability_margins(k * g)
    assert v['nominal']['gm_db'] == pytest.approx(20 * np.log10(gm), abs=0.05)
    assert v['nominal']['pm_deg'] == pytest.approx(pm, abs=0.2)
    t = np.arange(0, case.case.horizon, 1e-3)
    y = np.asarray(control.step_response(f * control.feedback(k * g, 1), t).outputs).ravel()
    m = step_metrics(t, y, 1.0, 0.0)
    assert v['nominal']['rise_time_s'] == pytest.approx(m.rise_time_s, abs=2e-3)
    assert v['nominal']['overshoot_pct'] == pytest.approx(m.overshoot_pct, abs=0.05)
    assert v['nominal']['peak_t'] == pytest.approx(float(control.linfnorm(control.feedback(k * g, 1))[0]), rel=0.01)


def test_worst_case_is_the_extreme_over_the_grid(paper):
    _, _, _, v = paper
    per = v['per_plant']
    assert v['worst']['gm_db'] == pytest.approx(min(per['gm_db'][1:]))
    assert v['worst']['overshoot_pct'] == pytest.approx(max(per['overshoot_pct'][1:]))
    assert v['worst']['gm_db'] <= v['nominal']['gm_db']
    assert len(per['gm_db']) == v['plants'] + 1
