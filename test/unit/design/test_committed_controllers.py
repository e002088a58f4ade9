"""The synthesised controllers committed under config/controllers/ are what the pipeline claims."""
from __future__ import annotations

import control
import pytest
from pneuservo_design.controller_io import load_controller
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.report import report_weights
from pneuservo_design.verify import verify


@pytest.fixture(scope='module', params=['small', 'wide'])
def both(request):
    d = load_design_config()
    case = DesignCase(d, d.case(request.param))
    out = {}
    for name in (request.param, f'paper_{request.param}'):
        spec = load_controller(name)
        out[name] = (spec, verify(case, control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den),
                                  report_weights(spec, case)))
    return request.param, case, out


def test_synthesised_controller_is_robustly_stable_and_no_higher_order(both):
    name, case, out = both
    spec, v = out[name]
    assert spec.case == name and v['stable']
    assert v['robust_stability']['certified']
    assert spec.K.order <= case.case.table3['order']


def test_synthesised_controller_beats_the_paper_worst_case(both):
    name, _, out = both
    mine, paper = out[name][1]['worst'], out[f'paper_{name}'][1]['worst']
    assert mine['gm_db'] > paper['gm_db'] + 3.0
    assert mine['pm_deg'] > paper['pm_deg']
    assert mine['overshoot_pct'] < paper['overshoot_pct']
    assert out[name][1]['bounds']['time_worst'] < out[f'paper_{name}'][1]['bounds']['time_worst']


def test_recorded_verification_matches_a_fresh_one(both):
    name, _, out = both
    spec, v = out[name]
    rec = spec.extra['design']['verification']['worst']
    for key in ('gm_db', 'pm_deg', 'overshoot_pct', 'rise_time_s'):
        assert rec[key] == pytest.approx(v['worst'][key], rel=1e-6, abs=1e-9)
