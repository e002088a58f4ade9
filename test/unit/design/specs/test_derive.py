"""The design case derived from the specs: the bounds have the rise times and overshoots the
formulas say, the weights scale with the bandwidth, and the document is a valid design.yaml."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pneuservo_design.design_config import parse_design_config
from pneuservo_design.specs import derive
from pneuservo_design.specs.spec_file import parse_specs
from pneuservo_sim.analysis.envelope import bound_polynomial, step_samples
from pneuservo_sim.analysis.metrics import step_metrics

from .test_spec_file import GOOD

DT = 1e-4


def _step(bound: dict, horizon: float):
    t = np.arange(0.0, horizon, DT)
    return step_metrics(t, step_samples(bound_polynomial(bound['num'], 'num'), bound_polynomial(bound['den'], 'den'),
                                        t), 1.0, 0.0)


@pytest.mark.parametrize('rise, overshoot', [(0.5, 2.0), (0.1, 0.0), (2.0, 15.0)])
def test_the_bounds_rise_and_overshoot_as_the_formulas_say(rise, overshoot):
    s = parse_specs({**GOOD, 'rows': {**GOOD['rows'], 'rise_time_s': rise, 'settling_time_s': 2 * rise,
                                      'overshoot_pct': overshoot}})
    lo, up = _step(derive.lower_bound(s), 20 * rise), _step(derive.upper_bound(s), 20 * rise)
    # 6 significant digits in the coefficients and a 0.1 ms grid: 1e-4 relative is the resolution
    assert lo.rise_time_s == pytest.approx(derive.LOWER_RATIO * rise, rel=1e-3)
    assert lo.overshoot_pct == 0.0
    assert up.rise_time_s == pytest.approx(rise / derive.UPPER_RATIO, rel=1e-3)
    assert up.overshoot_pct == pytest.approx(max(overshoot, derive.UPPER_OVERSHOOT_PCT), abs=0.02)
    assert up.rise_time_s < rise < lo.rise_time_s


def test_the_paper_small_rise_time_gives_table_2s_small_weights_and_a_box_around_them():
    s = parse_specs({**GOOD, 'rows': {**GOOD['rows'], 'rise_time_s': 0.292}})
    w = derive.starting_weights(s)
    assert w == {'beta': 100.0, 'a': 2.8e-2, 'wc': 12.5, 'zeta1': 1.8, 'zeta2': 4.96, 'wbc': 50.0, 'Mu': 15.0}
    box = derive.search_box(s)
    assert all(lo < w[k] < hi for k, (lo, hi) in box.items())
    assert box['wc'] == pytest.approx([1.0, 60.0]) and box['wbc'] == pytest.approx([2.0, 300.0])


def test_the_weights_frequencies_scale_inversely_with_the_rise_time():
    a = derive.starting_weights(parse_specs(GOOD))
    slow = dict(GOOD, rows={**GOOD['rows'], 'rise_time_s': 1.0, 'settling_time_s': 1.6})
    b = derive.starting_weights(parse_specs(slow))
    assert b['wc'] == pytest.approx(a['wc'] / 2, rel=1e-5) and b['wbc'] == pytest.approx(a['wbc'] / 2, rel=1e-5)
    assert {k: a[k] for k in ('beta', 'a', 'zeta1', 'zeta2', 'Mu')} == {k: b[k] for k in ('beta', 'a', 'zeta1',
                                                                                           'zeta2', 'Mu')}


def test_the_targets_are_tighter_than_every_row_and_the_horizon_covers_the_step_and_the_load():
    s = parse_specs(GOOD)
    t = derive.targets(s)
    assert t['rise_time_s'] < s.rows['rise_time_s'] and t['settling_time_s'] < s.rows['settling_time_s']
    assert t['overshoot_pct'] < s.rows['overshoot_pct']
    assert t['gm_db'] > s.rows['gm_db'] and t['pm_deg'] > s.rows['pm_deg']
    h = derive.horizon(s)
    assert h >= 4 * s.rows['settling_time_s'] and h >= 2 * s.load.recovery_s and (2 * h) == int(2 * h)


def test_the_document_is_a_design_yaml_of_the_one_case_and_explicit_bounds_are_kept():
    s = parse_specs(GOOD)
    d = parse_design_config(derive.design_document(s), 'derived')
    c = d.case('cyl50')
    assert list(d.cases) == ['cyl50'] and dict(c.table3) == dict(s.rows) and c.controller_order == 4
    assert c.load.recovery_s == 2.0 and c.bounds.lower_poly[1][-1] > 0
    paper = {'T_L': {'num': [4.0e5], 'den': [[1, 4], [1, 20], [1, 50], [1, 100]]},
             'T_U': {'num': [[800, 4000]], 'den': [[1, 10, 40], [1, 100]]}}
    given = dataclasses.replace(s, bounds=paper)
    c2 = parse_design_config(derive.design_document(given), 'derived').case('cyl50')
    assert np.allclose(c2.bounds.lower_poly[1], np.polymul(np.polymul([1, 4], [1, 20]), np.polymul([1, 50], [1, 100])))


def test_the_search_settings_of_the_specs_replace_the_pso_defaults():
    s = parse_specs({**GOOD, 'search': {'swarm': 4, 'iterations': 3}})
    pso = derive.design_document(s)['pso']
    assert (pso['swarm'], pso['iterations'], pso['seed']) == (4, 3, derive.PSO['seed'])


@pytest.mark.parametrize('order', [4, 2])
def test_the_standard_qft_settings_hold_the_specs_margins_rows_and_order(order):
    s = parse_specs(dict(GOOD, rows={**GOOD['rows'], 'order': order}))
    q = parse_design_config(derive.design_document(s), 'derived').case('cyl50').qft
    assert (q.gm_db, q.pm_deg) == (s.rows['gm_db'], s.rows['pm_deg'])
    t = derive.targets(s)
    assert {k: q.constraints[k] for k in ('rise_time_s', 'settling_time_s', 'overshoot_pct')} == \
        {k: t[k] for k in ('rise_time_s', 'settling_time_s', 'overshoot_pct')}
    assert q.real_zeros + 2 * q.complex_zeros <= q.real_poles + 2 * q.complex_poles <= order
    # the crossover band scales with 1/t_r; the frequencies where only the margins bind stay
    r = 0.292 / s.rows['rise_time_s']
    assert min(q.frequencies) == pytest.approx(0.5 * r, rel=1e-3) and max(q.frequencies) == 10000.0
