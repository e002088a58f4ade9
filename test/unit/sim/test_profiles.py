from __future__ import annotations

import math

import pytest
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.profiles import profile_from_dict


def test_steps_pulse_sine_ramp():
    s = profile_from_dict({'type': 'steps', 'times': [0.5, 1.0], 'values': [0.01, -0.01], 'initial': 0.0})
    assert [s(0.0), s(0.5), s(0.99), s(1.0), s(5.0)] == [0.0, 0.01, 0.01, -0.01, -0.01]
    p = profile_from_dict({'type': 'pulse', 'start': 1.0, 'width': 0.5, 'amplitude': 100.0})
    assert [p(0.9), p(1.0), p(1.49), p(1.5)] == [0.0, 100.0, 100.0, 0.0]
    w = profile_from_dict({'type': 'sine', 'amplitude': 2.0, 'frequency': 1.0})
    assert w(0.25) == pytest.approx(2.0)
    r = profile_from_dict({'type': 'ramp', 'start': 1.0, 'slope': 0.01, 'final': 0.005})
    assert [r(0.5), r(1.2), r(10.0)] == [0.0, pytest.approx(0.002), 0.005]
    assert profile_from_dict({'type': 'constant', 'value': 3.0})(7.0) == 3.0


@pytest.mark.parametrize('d, words', [
    ({'type': 'steps', 'times': [1.0, 0.5], 'values': [1, 2]}, ['increasing']),
    ({'type': 'steps', 'times': [1.0], 'values': [1, 2]}, ['1 times but 2 values']),
    ({'type': 'pulse', 'start': 1.0}, ['pulse', 'width']),
    ({'type': 'sine', 'amplitude': math.nan, 'frequency': 1.0}, ['amplitude', 'finite']),
    ({'type': 'wobble'}, ['wobble', 'not one of']),
    ({'value': 1.0}, ['type']),
])
def test_bad_profiles(d, words):
    with pytest.raises(ParameterError) as exc:
        profile_from_dict(d)
    for w in words:
        assert w in str(exc.value)
