"""The synthesised controllers committed under config/controllers/ meet what the README claims for
them, re-verified here on the grid and on the seeded random sample of the default set."""
from __future__ import annotations

import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.judge.qualify import DEFAULT_SAMPLES, margins_against_mass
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
    rec = spec.design.verification['worst']
    # The file was written on the designer's machine by the same code (10 significant digits):
    # another CPU's rounding moves these worst cases by ~1e-12 relative (margins from the frequency
    # grid, times interpolated between exact samples); 1e-6 leaves room for the 2 % band or a
    # crossover being touched at a slightly other sample, and none for a different controller.
    for key in ('gm_db', 'pm_deg', 'overshoot_pct', 'rise_time_s', 'settling_time_s'):
        assert rec[key] == pytest.approx(q.grid['worst'][key], rel=1e-6, abs=1e-9)
    # the file's own W_m certifies it, recomputed here on the grid (W_m bounds it, ||W_m T0||)
    rs = spec.design.verification['robust_stability']
    assert rs['wm_t_inf'] == pytest.approx(q.grid['robust_stability']['wm_t_inf'], rel=1e-6)
    assert q.grid['robust_stability']['wm_bounds_plants'] and q.grid['robust_stability']['wm_margin_here'] >= 0
    assert spec.K.order <= q.grid['worst']['order'] <= dict(load_design_config().case(spec.case).table3)['order']


@pytest.fixture(scope='module', params=['small_pressure', 'wide_pressure'])
def with_pressure(request, qualified):
    """A committed pressure-feedback law, judged whole (judge/two_loop.py) as the README's table
    judges it."""
    design = load_design_config()
    spec = load_controller(request.param)
    return design, spec, qualified(design, spec, samples=DEFAULT_SAMPLES, seed=0, nonlinear=True)


def test_pressure_laws_meet_every_row_the_goal_and_their_recorded_certificate(with_pressure):
    design, spec, q = with_pressure
    case = design.case(spec.case)
    assert q.beats and all(q.beats.values()), q.beats
    assert q.robust and q.pressure_margins_ok and q.load_ok
    assert q.worst['load_steady_error_m'] == 0.0
    for model, r in q.nonlinear.items():                # the nonlinear plant, both valve models
        assert r.worst['load_recovery_s'] <= case.load.recovery_s, model
        assert r.worst['settling_time_s'] <= dict(case.table3)['settling_time_s'], model
    rec = spec.design.certificate
    # the file's certificate is this computation on this set (grid + 2000 random plants, seed 0)
    assert rec['plants'] == q.plants and rec['samples'] == DEFAULT_SAMPLES and rec['sample_seed'] == 0
    for key in ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'position_gm_db', 'position_pm_deg',
                'pressure_gm_db', 'pressure_pm_deg'):
        assert rec['worst'][key] == pytest.approx(q.worst[key], rel=1e-6, abs=1e-9), key
    # the recovery is the last 1 ms sample outside the band: another CPU's rounding may move it by a
    # sample where a response grazes the band's edge
    assert rec['worst']['load_recovery_s'] == pytest.approx(q.worst['load_recovery_s'], abs=2.5e-3)


def _margins_over_the_mass_set(design, spec, q):
    ctx = DesignCase(design, design.case(spec.case))
    m = margins_against_mass(ctx, q)
    assert m.held_everywhere, m.text()
    lo, hi = ctx.uncertainty.bounds['load_mass']
    assert m.range_kg[0] == pytest.approx(lo) and m.range_kg[1] <= hi
    return m


def test_margins_against_the_mass_range_hold_everywhere_and_are_the_worst_case(both):
    """Every committed law meets its GM and PM rows, so on every mass of the set; the per-plant
    minimum is the qualification's worst case."""
    _, design, spec, q = both
    m = _margins_over_the_mass_set(design, spec, q)
    for key in ('gm_db', 'pm_deg'):
        assert m.worst[key][0] == pytest.approx(q.worst[key], rel=1e-12)


def test_margins_of_a_two_loop_law_against_the_mass_range(with_pressure):
    """A two-loop law's worst case is over the transducer gain errors too, so its figures at gain
    error 1 can only be higher."""
    design, spec, q = with_pressure
    m = _margins_over_the_mass_set(design, spec, q)
    for key in ('gm_db', 'pm_deg'):
        assert m.worst[key][0] >= q.worst[key] - 1e-9
