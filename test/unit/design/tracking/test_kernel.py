"""The compiled prefilter loop against the scipy/numpy computations it replaces, bit for bit."""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal
from pneuservo_design.tracking.kernel import filter_rows, filtered_figures
from pneuservo_design.tracking.prefilter import family_speed, prefilter_tustin

DT = 1e-3
T = np.arange(0.0, 3.0, DT)


def _steps(rng: np.random.Generator, rows: int) -> np.ndarray:
    """Damped unit steps, some oscillating, some too slow to reach 90 % in the window."""
    rate = rng.uniform(0.3, 30.0, rows)[:, None]
    freq = rng.uniform(0.0, 20.0, rows)[:, None]
    return 1.0 - np.exp(-rate * T) * np.cos(freq * T)


def _numpy_figures(y: np.ndarray, yl: np.ndarray, yu: np.ndarray, band: float) -> np.ndarray:
    """The figures as numpy reductions over the stored responses (the form the kernel replaced)."""
    reached = y >= 0.9
    rise = np.where(reached.any(axis=1), T[np.argmax(reached, axis=1)], np.inf)
    out = np.abs(y - 1.0) > band
    last = out.shape[1] - 1 - np.argmax(out[:, ::-1], axis=1)
    settle = np.where(out.any(axis=1), np.where(last < out.shape[1] - 1, T[np.minimum(last + 1, out.shape[1] - 1)],
                                                 np.inf), 0.0)
    return np.column_stack([np.maximum(y - yu, yl - y).max(axis=1), rise, settle,
                            100.0 * np.maximum(0.0, y.max(axis=1) - 1.0)])


@pytest.mark.parametrize('zeros,poles', [(0, 1), (1, 1), (1, 2), (0, 3), (2, 3), (3, 4)])
def test_the_filter_is_lfilter_bit_for_bit(zeros, poles):
    rng = np.random.default_rng(10 * zeros + poles)
    x = _steps(rng, 6)
    for _ in range(20):
        taus = np.exp(rng.uniform(math.log(2e-3), math.log(5.0), zeros + poles))
        b, a = prefilter_tustin(taus[:zeros], taus[zeros:], DT)
        assert np.array_equal(filter_rows(b, a, x), scipy.signal.lfilter(b, a, x, axis=-1))


def test_a_pure_gain_is_a_product():
    x = _steps(np.random.default_rng(0), 3)
    assert np.array_equal(filter_rows(np.array([0.5]), np.array([1.0]), x), 0.5 * x)


def test_the_folded_figures_are_the_reductions_of_the_stored_responses():
    rng = np.random.default_rng(7)
    yl, yu = 1.0 - np.exp(-T / 0.4), 1.02 - 1.02 * np.exp(-T / 0.05)
    x = _steps(rng, 30)
    x[0] = 1.0                                    # inside the band from the first sample: settled at 0
    x[1, -1] = 1.5                                # outside at the last sample: never settles
    x[2] = 0.5 * (1.0 - np.exp(-T))               # never reaches 90 %
    for _ in range(10):
        taus = np.exp(rng.uniform(math.log(2e-3), math.log(1.0), 3))
        b, a = prefilter_tustin(taus[:1], taus[1:], DT)
        got = filtered_figures(b, a, x, T, yl, yu, 0.02)
        want = _numpy_figures(filter_rows(b, a, x), yl, yu, 0.02)
        assert np.array_equal(got, want)
    ident = np.ones(1)
    got = filtered_figures(ident, ident, x, T, yl, yu, 0.02)
    assert got[0, 2] == 0.0 and got[1, 2] == math.inf and got[2, 1] == math.inf


def test_a_row_holding_nan_has_nan_excursion_and_overshoot_as_numpy_gives():
    x = _steps(np.random.default_rng(3), 2)
    x[1, 100] = np.nan
    ident = np.ones(1)
    got = filtered_figures(ident, ident, x, T, np.zeros(T.size), np.full(T.size, 2.0), 0.02)
    want = _numpy_figures(x, np.zeros(T.size), np.full(T.size, 2.0), 0.02)
    assert np.isnan(got[1, 0]) and np.isnan(got[1, 3]) and np.isnan(want[1, 0]) and np.isnan(want[1, 3])
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1, 1:3], want[1, 1:3])


def test_family_speed_of_first_order_steps_is_their_closed_form_on_the_samples():
    taus = np.array([0.1, 0.25, 0.4])
    y = 1.0 - np.exp(-T[None, :] / taus[:, None])
    tr, ts, os_ = family_speed(T, y)
    worst = taus.max()
    # the first sample at or past tau ln 10 (90 %) and past tau ln 50 (inside 2 %), one sample of slack
    assert worst * math.log(10.0) <= tr <= worst * math.log(10.0) + DT
    assert worst * math.log(50.0) <= ts <= worst * math.log(50.0) + DT
    assert os_ == 0.0
