"""The synthesised controllers committed under config/controllers/ meet what the README claims for
them, re-verified here on the grid and on the seeded random sample of the default set."""
from __future__ import annotations

import pytest
from pneuservo_design.design_config import load_design_config
from pneuservo_design.judge.qualify import DEFAULT_SAMPLES
from pneuservo_sim.loop.controller_file import load_controller

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group('qualified')]

# What the README claims, per case: the Table 3 rows met or beaten worst case (grid and sample),
# robust stability, and whether the load step is recovered in time.
CLAIMS = {
    'small': {'rows': ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'),
              'robust': True, 'load': True},
    'wide': {'rows': ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'),
             'robust': True, 'load': False},
}


@pytest.fixture(scope='module', params=sorted(CLAIMS))
def both(request, qualified):
    """The qualification the README's table is made of (shared with test_readme_tables)."""
    design = load_design_config()
    spec = load_controller(request.param)
    return request.param, design, spec, qualified(design, spec, samples=DEFAULT_SAMPLES, seed=0, nonlinear=True)


def test_claimed_table3_rows_hold_as_numbers(both):
    name, design, _, q = both
    t3 = dict(design.case(name).table3)
    for key in CLAIMS[name]['rows']:
        worst, paper = q.worst[key], t3[key]
        if key in ('gm_db', 'pm_deg'):
            assert worst >= paper, (key, worst, paper)
        elif key == 'overshoot_pct' and paper == 0.0:
            assert worst <= 0.1, (key, worst)          # Table 3's '-' read as at most 0.1 %
        else:
            assert worst <= paper, (key, worst, paper)
    assert q.beats == {k: (k in CLAIMS[name]['rows']) for k in q.beats}


def test_robust_stability_and_the_load_step_are_as_claimed(both):
    name, design, _, q = both
    assert q.robust is CLAIMS[name]['robust']
    assert q.grid['stable'] and q.sample['stable']
    assert q.load_ok is CLAIMS[name]['load']
    assert q.worst['load_steady_error_m'] <= 1e-9                  # no steady-state error, every plant
    if CLAIMS[name]['load']:
        assert q.worst['load_recovery_s'] <= design.case(name).load.recovery_s


def test_recorded_verification_matches_a_fresh_one(both):
    _, _, spec, q = both
    rec = spec.extra['design']['verification']['worst']
    # The file was written on the designer's machine by the same code (10 significant digits):
    # another CPU's rounding moves these worst cases by ~1e-12 relative (margins from the frequency
    # grid, times interpolated between exact samples); 1e-6 leaves room for the 2 % band or a
    # crossover being touched at a slightly other sample, and none for a different controller.
    for key in ('gm_db', 'pm_deg', 'overshoot_pct', 'rise_time_s', 'settling_time_s'):
        assert rec[key] == pytest.approx(q.grid['worst'][key], rel=1e-6, abs=1e-9)
    # the file's own W_m certifies it, recomputed here on the grid (W_m bounds it, ||W_m T0||)
    rs = spec.extra['design']['verification']['robust_stability']
    assert rs['wm_t_inf'] == pytest.approx(q.grid['robust_stability']['wm_t_inf'], rel=1e-6)
    assert q.grid['robust_stability']['wm_bounds_plants'] and q.grid['robust_stability']['wm_margin_here'] >= 0
    assert spec.K.order <= q.grid['worst']['order'] <= dict(load_design_config().case(spec.case).table3)['order']
