from __future__ import annotations

import numpy as np
import pytest
from pneuservo_design.errors import FitError
from pneuservo_design.freq import PlantSet, design_grid, tf_response
from pneuservo_design.uncertainty_weight import fit_uncertainty_weight, multiplicative_envelope
from pneuservo_sim.uncertainty import uncertainty_set


@pytest.fixture(scope='module')
def small_set(plant_config):
    us = uncertainty_set(plant_config, 'small')
    ps = PlantSet.from_params(us.nominal, us.grid)
    w = design_grid(1e-2, 1e4, 300, ps.resonances())
    return ps, w


def test_envelope_is_the_max_relative_error(small_set):
    ps, w = small_set
    env = multiplicative_envelope(ps, w)
    one = PlantSet.from_params(ps.params[0], [ps.params[5]])
    assert np.all(env >= multiplicative_envelope(one, w) - 1e-12)
    # low frequency: the velocity gain ratio b0 a0' / (b0' a0) - 1 of the extreme plants
    gain = ps.b0 / ps.a0
    assert env[0] == pytest.approx(np.max(np.abs(gain[1:] / gain[0] - 1)), rel=1e-3)


@pytest.mark.parametrize('order', [1, 2, 3])
def test_wm_bounds_the_envelope_everywhere_and_is_stable_minimum_phase(small_set, order):
    ps, w = small_set
    env = multiplicative_envelope(ps, w)
    fit = fit_uncertainty_weight(w, env, order)
    mag = np.abs(tf_response(fit.tf, w))
    assert np.all(mag >= env)
    assert fit.certificate == pytest.approx(float(np.min(mag - env)))
    assert fit.certificate >= 0 and fit.ratio >= 1.0
    assert np.all(np.roots(fit.den).real < 0) and np.all(np.roots(fit.num).real < 0)
    assert len(fit.den) == order + 1


def test_wm_fit_rejects_bad_input(small_set):
    _, w = small_set
    with pytest.raises(FitError, match='order'):
        fit_uncertainty_weight(w, np.ones_like(w), 0)
    bad = np.ones_like(w)
    bad[3] = np.nan
    with pytest.raises(FitError, match='envelope'):
        fit_uncertainty_weight(w, bad, 2)


def test_a_weight_fitted_to_the_loop_bounds_the_set_and_certifies_it_no_worse_than_least_squares():
    import control
    from pneuservo_design.design_config import DesignCase, load_design_config
    from pneuservo_design.uncertainty_weight import weight_for_controller, weight_from_tf
    from pneuservo_design.verify.linear import frequency_checks
    from pneuservo_sim.loop.controller_file import load_controller
    d = load_design_config()
    ctx = DesignCase(d, d.case('wide'))
    spec = load_controller('paper_wide')
    t0 = frequency_checks(ctx, control.tf(spec.K.num, spec.K.den)).t_mag[0]
    env = ctx.wm.envelope
    ls = fit_uncertainty_weight(ctx.omega, env, 2)
    fit = weight_for_controller(ctx.omega, env, t0, 2)
    assert fit.certificate >= 0 and np.all(np.abs(tf_response(fit.tf, ctx.omega)) >= env)
    assert np.all(np.real(control.poles(fit.tf)) < 0) and np.all(np.real(control.zeros(fit.tf)) < 0)
    norm = lambda w: float(np.max(np.abs(tf_response(w.tf, ctx.omega)) * t0))      # noqa: E731
    assert norm(fit) <= norm(ls)
    assert norm(fit) >= float(np.max(env * t0))          # no W_m that bounds the set does better
    # a weight below the envelope is reported as not bounding it
    half = weight_from_tf(control.tf(list(0.5 * np.array(fit.num)), fit.den), ctx.omega, env)
    assert half.certificate < 0 and half.ratio < 1


def test_a_controller_file_is_certified_with_the_weight_it_carries(tmp_path):
    import yaml
    from pneuservo_design.design_config import load_design_config
    from pneuservo_design.verify.case import controller_case
    from pneuservo_sim.files import find_config
    from pneuservo_sim.loop.controller_file import load_controller
    d = load_design_config()
    doc = yaml.safe_load(find_config('controllers/wide.yaml').read_text())
    spec = load_controller('wide')
    stored = doc['design']['wm']
    ctx = controller_case(d, spec)
    np.testing.assert_allclose(ctx.wm.num, stored['num'], rtol=1e-12)
    assert ctx.wm.certificate >= 0
    doc['design']['wm']['num'] = [0.5 * v for v in stored['num']]
    p = tmp_path / 'wide_half_wm.yaml'
    p.write_text(yaml.safe_dump(doc))
    assert controller_case(d, load_controller(str(p))).wm.certificate < 0
