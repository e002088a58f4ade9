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


def test_chirp_phase_and_window():
    c = profile_from_dict({'type': 'chirp', 'amplitude': 2.0, 'f0': 1.0, 'f1': 5.0, 'duration': 2.0, 'start': 1.0})
    assert c(0.5) == 0.0 and c(3.5) == 0.0
    # instantaneous frequency f0 + (f1 - f0) tau / T: phase at tau = T is (f0 + f1) T / 2 = 6 cycles
    assert c(3.0) == pytest.approx(2.0 * math.sin(2 * math.pi * 6.0), abs=1e-9)
    assert c(1.25) == pytest.approx(2.0 * math.sin(2 * math.pi * (0.25 + 4 * 0.0625 / 4)), abs=1e-12)


def test_random_hold_is_seeded_pure_and_held():
    d = {'type': 'random', 'std': 10.0, 'hold': 0.1, 'duration': 1.0, 'seed': 4, 'limit': 15.0}
    a, b = profile_from_dict(d), profile_from_dict(d)
    ts = [k * 1e-3 for k in range(1200)]
    va = [a(t) for t in ts]
    assert va == [b(t) for t in ts]                                # same seed, same values
    assert va != [profile_from_dict({**d, 'seed': 5})(t) for t in ts]
    assert a(0.1) == a(0.15) == a(0.199) and a(0.2) != a(0.1)      # held for 0.1 s
    assert max(abs(v) for v in va) <= 15.0 and a(1.05) == 0.0      # clipped, off after duration
    free = profile_from_dict({**d, 'limit': 0.0})
    assert len({free(t) for t in ts[:1000]}) == 10                 # ten holds of 0.1 s in 1 s


def test_sequence_switches_profiles_on_the_absolute_clock():
    s = profile_from_dict({'type': 'sequence', 'initial': -1.0, 'segments': [
        {'at': 1.0, 'profile': {'type': 'constant', 'value': 2.0}},
        {'at': 2.0, 'profile': {'type': 'ramp', 'start': 2.0, 'slope': 1.0, 'initial': 2.0, 'final': 3.0}}]})
    assert (s(0.5), s(1.0), s(1.99), s(2.5), s(9.0)) == (-1.0, 2.0, 2.0, 2.5, 3.0)


@pytest.mark.parametrize('d, words', [
    ({'type': 'chirp', 'amplitude': 1.0, 'f0': 1.0, 'f1': 2.0, 'duration': 0.0}, ['duration', '> 0']),
    ({'type': 'random', 'std': 1.0, 'hold': 0.0, 'duration': 1.0}, ['hold']),
    ({'type': 'random', 'std': 1.0, 'hold': 0.1, 'duration': 1.0, 'seed': -2}, ['seed', '-2']),
    ({'type': 'sequence', 'segments': []}, ['segments', 'non-empty']),
    ({'type': 'sequence', 'segments': [{'at': 1.0, 'profile': {'type': 'nope'}}]}, ['segments[0].profile.type']),
    ({'type': 'sequence', 'segments': [{'at': 2.0, 'profile': {'type': 'constant'}},
                                       {'at': 1.0, 'profile': {'type': 'constant'}}]}, ['increasing']),
])
def test_bad_new_profiles(d, words):
    with pytest.raises(ParameterError) as exc:
        profile_from_dict(d)
    for w in words:
        assert w in str(exc.value)
