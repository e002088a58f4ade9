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
