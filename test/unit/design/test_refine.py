from __future__ import annotations

import math

import control
import numpy as np
import pytest
from pneuservo_design.controller_doc import design_score
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.errors import DesignConfigError, FitError
from pneuservo_design.hinf.refine import GoalEvaluator, Goals, RootForm, objective, refine
from pneuservo_design.hinf.refine_passes import refine_settings
from pneuservo_design.verify.linear import verify
from pneuservo_sim.loop.controller_file import load_controller


@pytest.fixture(scope='module')
def small():
    design = load_design_config()
    ctx = DesignCase(design, design.case('small'))
    spec = load_controller('small')
    k, f = control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den)
    taus = [float(-1 / r.real) for r in np.roots(spec.F.num)] + [float(-1 / r.real) for r in np.roots(spec.F.den)]
    return ctx, k, f, taus


@pytest.mark.parametrize('num, den', [
    ([0.0084, -6.19, 7234.5, 40589.7], [1.0, 1655.4, 57261.8, 232771.5]),    # RHP complex zeros
    ([2.0, 3.0], np.polymul([1.0, 0.4, 4.0], [1.0, 10.0])),                   # complex poles, real zero
    ([-1.5, 0.5], [1.0, 3.0]),                                                # negative gain, RHP zero
])
def test_root_form_round_trips(num, den):
    tf = control.tf(num, den)
    form, x = RootForm.from_tf(tf)
    back = form.tf(x)
    lead = den[0]
    np.testing.assert_allclose(np.real(back.num[0][0]), np.asarray(num) / lead, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.real(back.den[0][0]), np.asarray(den) / lead, rtol=1e-9)


def test_goal_figures_equal_the_verification(small):
    ctx, k, f, _ = small
    v, raw = GoalEvaluator(ctx, Goals(dict(ctx.case.constraints)), dt=ctx.design.dt)(k, f)
    ver = verify(ctx, k, f)
    assert raw['wm_t_inf'] == pytest.approx(ver['robust_stability']['wm_t_inf'], rel=1e-9)
    assert raw['gm_db'] == pytest.approx(ver['worst']['gm_db'], rel=1e-9)
    assert raw['pm_deg'] == pytest.approx(ver['worst']['pm_deg'], rel=1e-9)
    assert raw['freq_violation_db'] == pytest.approx(ver['bounds']['freq_worst_db'], abs=1e-9)
    assert raw['time_violation'] == pytest.approx(ver['bounds']['time_worst'], abs=1e-9)
    # sample-instant rise/settling (no interpolation) are within one sample of the interpolated ones
    assert abs(raw['rise_time_s'] - ver['worst']['rise_time_s']) <= ctx.design.dt
    assert abs(raw['settling_time_s'] - ver['worst']['settling_time_s']) <= ctx.design.dt
    assert (v['time_bounds'] > 0) == (not ver['bounds']['time_ok'])
    assert (v['robust'] < 0) == (raw['wm_t_inf'] < 0.98)


def test_robust_goal_on_the_envelope_is_the_least_any_weight_asks(small):
    from pneuservo_design.hinf.refine import ENVELOPE_SLACK
    from pneuservo_design.verify.linear import frequency_checks
    ctx, k, f, _ = small
    tg = dict(ctx.case.constraints)
    _, on_w = GoalEvaluator(ctx, Goals(tg))(k, f)
    _, on_env = GoalEvaluator(ctx, Goals(tg, certify='envelope'))(k, f)
    t0 = frequency_checks(ctx, k).t_mag[0]
    assert on_env['wm_t_inf'] == pytest.approx(ENVELOPE_SLACK * float(np.max(ctx.wm.envelope * t0)), rel=1e-12)
    assert on_env['wm_t_inf'] <= ENVELOPE_SLACK * on_w['wm_t_inf']          # every W_m bounds the envelope
    assert Goals(tg, certify='envelope').keep_met({'robust': -1.0}).certify == 'envelope'
    with pytest.raises(ValueError, match="certify = 'loose'"):
        GoalEvaluator(ctx, Goals(tg, certify='loose'))


def test_hard_goals_dominate_soft_ones():
    soft_bad = {'unstable': -1.0, 'robust': -0.1, 'rise_time_s': 0.5}
    hard_bad = {'unstable': -1.0, 'robust': 0.02, 'rise_time_s': -0.5}
    assert objective(hard_bad, frozenset()) > objective(soft_bad, frozenset())
    assert objective({'unstable': 2.0}, frozenset()) > objective(hard_bad, frozenset())
    # a goal made hard weighs more than when soft
    assert objective(soft_bad, frozenset({'rise_time_s'})) > objective(soft_bad, frozenset())


def test_refinement_keeps_order_met_goals_and_never_gets_worse(small):
    ctx, k, f, taus = small
    base = Goals(dict(ctx.case.constraints))
    start_v, _ = GoalEvaluator(ctx, base)(k, f)
    goals = base.keep_met(start_v)
    assert 'robust' in goals.hard and 'freq_bounds' in goals.hard
    r = refine(ctx, k, taus, goals, swarm=4, iterations=2, polish=30)
    assert r.cost <= r.start_cost
    assert len(r.k.den[0][0]) == len(k.den[0][0]) and len(r.f.den[0][0]) == len(f.den[0][0])
    met = [key for key in goals.hard if start_v.get(key, 1.0) <= 0]
    assert {'robust', 'gm_db', 'pm_deg'} <= set(met)
    for key in met:
        assert r.violations[key] <= 0, key
    assert r.evaluations >= 4 * 3 + 1


def test_refinement_rejects_bad_prefilter_constants(small):
    ctx, k, _, _ = small
    with pytest.raises(FitError, match=r'\[0.1, -0.2\].*5 positive'):
        refine(ctx, k, [0.1, -0.2], Goals({}), swarm=0, polish=0)


@pytest.mark.parametrize('given, word', [({'swarms': 3}, 'swarms'), ({'window': 0}, 'window'),
                                         ({'polish': -1}, 'polish'), ({'iterations': math.nan}, 'iterations'),
                                         ([1, 2], 'mapping')])
def test_refine_settings_name_the_bad_value(given, word):
    with pytest.raises(DesignConfigError, match=word):
        refine_settings({'refine': given})
    assert refine_settings({})['swarm'] >= 1


def _row(beats: dict, freq: bool, time: bool, certified: bool = True, recovery: float = 0.4) -> dict:
    return {'beats': beats, 'bounds': {'freq_ok': freq, 'time_ok': time}, 'robust_stability': {'certified': certified},
            'worst': {'load_recovery_s': recovery, 'load_steady_error_m': 0.0},
            'verification': {'load_step': {'recovery_goal_s': 0.533}}}


def test_designs_rank_by_robustness_then_rows_then_load_then_bounds():
    rows3 = {'gm_db': True, 'pm_deg': True, 'rise_time_s': True}
    rows2 = {'gm_db': True, 'pm_deg': True, 'rise_time_s': False}
    assert design_score(_row(rows3, False, False)) > design_score(_row(rows2, True, True))
    assert design_score(_row(rows2, True, True)) > design_score(_row(rows3, True, True, certified=False))
    assert design_score(_row(rows3, False, False)) > design_score(_row(rows3, True, True, recovery=0.6))
    assert design_score(_row(rows3, True, False)) > design_score(_row(rows3, False, False))
    assert design_score(_row(rows3, True, True)) == (1, 3, 1, 2, -0.0)
    near, far = _row(rows3, False, True), _row(rows3, False, True)
    near['bounds']['freq_worst_db'], far['bounds']['freq_worst_db'] = 1.0, 5.0
    assert design_score(near) > design_score(far)


@pytest.mark.slow
def test_synthesize_refine_adds_the_verified_refinements(tmp_path, capsys):
    import yaml
    from pneuservo_design.cli.design import main
    from pneuservo_design.design_config import default_design_path
    doc = yaml.safe_load(default_design_path().read_text())
    doc['pso']['refine'] = {'swarm': 3, 'iterations': 1, 'window': 0.3, 'polish': 10}
    dy = tmp_path / 'design.yaml'
    dy.write_text(yaml.safe_dump(doc))
    out = tmp_path / 'small.yaml'
    assert main(['--design', str(dy), 'synthesize', '--case', 'small', '--seed', '2', '--swarm', '3',
                 '--iterations', '1', '--workers', '1', '--tradeoff', '0', '--refine', '--out', str(tmp_path),
                 '--no-progress']) == 0
    text = capsys.readouterr().out
    assert 'refined: keep what is met' in text and 'refined: Table 3 rows first' in text
    assert 'refined: rows first, then the bounds' in text
    spec = load_controller(str(out))
    rows = spec.design.other['tradeoff']
    labels = [r['label'] for r in rows]
    assert any(lab.startswith('refined: Table 3 rows first') for lab in labels)
    first = next(r for r in rows if r['label'].startswith('refined: Table 3 rows first') and 'second' not in r['label'])
    # the pass certified by its own W_m runs exactly when the first one still misses a row
    assert any('certified by a W_m fitted to K' in lab for lab in labels) == (not all(first['beats'].values()))
    hard = next(r['hard_goals'] for r in rows if r['label'].startswith('refined: keep'))
    assert 'robust' in hard
    assert spec.K.order <= 3


def test_root_form_keeps_integrators_fixed_and_slow_poles_free():
    # a far parasitic pole (7.7e8 rad/s) must not turn the slow pole at -0.21 into an integrator
    den = np.polymul(np.polymul([1.0, 7.7e8], [1.0, 0.21]), [1.0, 15.6, 67.4])
    form, x = RootForm.from_tf(control.tf([2.0, 1.0], den))
    assert form.integrators == 0
    np.testing.assert_allclose(np.real(form.tf(x).den[0][0]), den, rtol=1e-9)
    form, x = RootForm.from_tf(control.tf([3.0, 1.0, 2.0], np.polymul([1.0, 40.0, 0.0], [1.0, 5.0])))
    assert form.integrators == 1
    back = form.tf(x + 0.1)                                         # moved: the integrator stays put
    assert np.real(back.den[0][0])[-1] == 0.0 and abs(np.real(back.den[0][0])[-2]) > 0
