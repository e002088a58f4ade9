"""pneuservo_sim.lti against scipy.signal, which it replaces at run time: the same numbers bit for
bit, for the committed controllers. Exact equality is what the module claims and what holds on
any CPU: both sides make the same numpy and LAPACK calls (scipy.linalg's expm and gesv) in the
same order on the same machine, with the pinned scipy (requirements.txt); a tolerance would let
a reordered sum through, which would change the law's matrices and every recorded run after."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.signal
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.lti import bilinear, controller_canonical, zoh


def _systems():
    out = []
    for name in ('small', 'wide', 'paper_small', 'paper_wide', 'qft_small', 'qft_wide'):
        spec = load_controller(name)
        out += [(f'{name} K', spec.K.num, spec.K.den), (f'{name} F', spec.F.num, spec.F.den)]
    out += [('strictly proper', (2.0, 3.0), (1.0, 4.0, 5.0, 6.0)), ('tiny lead', (1e-16, 1.0, 2.0), (2.0, 1.0, 3.0)),
            ('leading zeros', (0.0, 0.0, 1.0), (0.0, 1.0, 2.0))]
    return out


@pytest.mark.parametrize(('name', 'num', 'den'), _systems(), ids=[s[0] for s in _systems()])
def test_the_realisation_and_both_maps_equal_scipy_signal_bit_for_bit(name, num, den):
    ours = controller_canonical(num, den)
    ref = [np.atleast_2d(m) for m in scipy.signal.tf2ss(list(num), list(den))]
    for x, y in zip(ours, ref):
        assert x.shape == y.shape and np.array_equal(x, y), name
    ad, bd = zoh(ours[0], ours[1], 1e-3)
    zr = scipy.signal.cont2discrete(tuple(ref), 1e-3, method='zoh')
    assert np.array_equal(ad, zr[0]) and np.array_equal(bd, zr[1])
    br = scipy.signal.cont2discrete(tuple(ref), 1e-3, method='bilinear')
    for x, y in zip(bilinear(*ours, 1e-3), br[:4]):
        assert np.array_equal(x, y), name


def test_a_static_gain_has_no_state():         # (scipy gives it a dummy one)
    a, b, c, d = controller_canonical((3.0,), (2.0,))
    assert a.shape == (0, 0) and b.shape == (0, 1) and c.shape == (1, 0) and d[0, 0] == 1.5


def test_a_bad_polynomial_is_named():
    with pytest.raises(ValueError, match='improper'):
        controller_canonical((1.0, 2.0, 3.0), (1.0, 2.0))
    with pytest.raises(ValueError, match='non-zero'):
        controller_canonical((1.0,), (0.0, 0.0))
