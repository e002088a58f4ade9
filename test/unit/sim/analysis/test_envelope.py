"""The tracking envelope computed without the design stack (scipy only): the same step responses
as python-control's, from the same design.yaml, and bad design files named."""
from __future__ import annotations

import numpy as np
import pytest
from pneuservo_sim.analysis.envelope import bound_polynomial, case_envelope
from pneuservo_sim.errors import ConfigError


@pytest.mark.parametrize('case', ['small', 'wide'])
def test_case_envelope_is_the_designs_step_responses(case):
    import control
    from pneuservo_design.design_config import load_design_config
    env = case_envelope(case, horizon=6.0)
    b = load_design_config().case(case).bounds
    for ours, tf in ((env.lower, b.lower), (env.upper, b.upper)):
        ref = np.asarray(control.step_response(tf, env.t).outputs).reshape(-1)
        # two exact ZOH discretisations (scipy's and python-control's): rounding of a few
        # operations on a unit step, ~1e-15; 1e-9 is far above it and far below any real change
        assert np.max(np.abs(ours - ref)) <= 1e-9
    assert env.lower[-1] == pytest.approx(1.0, abs=1e-3) and env.upper[-1] == pytest.approx(1.0, abs=1e-3)
    assert np.all(env.lower <= env.upper + 1e-9)


def test_bound_polynomial_multiplies_factors():
    assert bound_polynomial([[1, 4], [1, 20]], 'x').tolist() == [1.0, 24.0, 80.0]
    assert bound_polynomial([2.0, 3.0], 'x').tolist() == [2.0, 3.0]


@pytest.mark.parametrize('text, words', [
    ('cases: {small: {}}\n', 'bounds.T_L'),
    ('cases: {}\n', "no design case 'small'"),
    ('cases: {small: {bounds: {T_L: {num: [1], den: [[0, 1]]}, T_U: {num: [1], den: [1, 1]}}}}\n', 'non-zero leading'),
    ('[1, 2\n', 'cannot be read as YAML'),
])
def test_a_bad_design_file_is_named(tmp_path, text, words):
    p = tmp_path / 'design.yaml'
    p.write_text(text)
    with pytest.raises(ConfigError, match=words) as exc:
        case_envelope('small', p)
    assert str(p) in str(exc.value)
