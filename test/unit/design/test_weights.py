from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.freq import tf_response
from pneuservo_design.specs.weights import WeightParams, control_weight, performance_weight, printed_wm_check


def test_performance_weight_dc_and_high_frequency_gains():
    wp = performance_weight(100.0, 0.028, 12.5, 1.8, 4.96)
    assert float(control.dcgain(wp)) == pytest.approx(100.0)
    assert abs(tf_response(wp, np.array([1e7]))[0]) == pytest.approx(0.028, rel=1e-3)
    # Table 2 small case: the reading gives real poles near -0.127 and -12.3 (module notes)
    assert sorted(np.roots(wp.den[0][0]).real) == pytest.approx([-12.27, -0.1274], rel=2e-3)
    assert np.all(np.roots(wp.num[0][0]).real < 0)


def test_control_weight_gains_and_epsilon_parameter():
    for eps in (1e-2, 1e-4):
        wu = control_weight(50.0, 15.0, eps)
        assert float(control.dcgain(wu)) == pytest.approx(1 / 15.0)
        assert abs(tf_response(wu, np.array([1e9]))[0]) == pytest.approx(1 / eps, rel=1e-3)
    with pytest.raises(DesignConfigError, match='epsilon'):
        control_weight(50.0, 15.0, 0.0)


def test_weight_params_validation_names_the_key():
    with pytest.raises(DesignConfigError, match='zeta1'):
        WeightParams(1.0, 0.1, 1.0, -2.0, 1.0, 1.0, 1.0)
    with pytest.raises(DesignConfigError, match=r"missing \['Mu'\]"):
        WeightParams.from_mapping({'beta': 1, 'a': 1, 'wc': 1, 'zeta1': 1, 'zeta2': 1, 'wbc': 1})


@pytest.mark.parametrize('case', ['small', 'wide'])
def test_printed_wm_is_unstable_and_its_reflection_keeps_the_magnitude(case):
    r = printed_wm_check(case)
    assert not r['stable'] and not r['minimum_phase']
    refl = r['reflected']
    assert np.all(np.roots(refl.den[0][0]).real < 0) and np.all(np.roots(refl.num[0][0]).real < 0)
    from pneuservo_design.specs.weights import PRINTED_WM
    w = np.geomspace(0.1, 1e4, 200)
    printed = control.tf(PRINTED_WM[case]['num'], PRINTED_WM[case]['den'])
    # |W| from the printed coefficients and from roots computed and mirrored: the roots are simple
    # (errors ~1e-15 relative; a close pair would give ~sqrt(eps) = 1.5e-8), far below 1e-6
    assert np.abs(tf_response(refl, w)) == pytest.approx(np.abs(tf_response(printed, w)), rel=1e-6)
