from __future__ import annotations

import math

import numpy as np
import pytest
from pneuservo_sim.analysis.errors import MetricsError
from pneuservo_sim.analysis.metrics import control_effort, step_metrics, tracking_errors


def test_first_order_analytic():
    tau = 0.2
    t = np.linspace(0, 3, 300001)
    y = 2.0 * (1 - np.exp(-t / tau))
    m = step_metrics(t, y, target=2.0)
    assert m.rise_time_s == pytest.approx(tau * math.log(10), abs=1e-5)
    assert m.rise_time_10_90_s == pytest.approx(tau * math.log(9), abs=1e-5)
    assert m.settling_time_s == pytest.approx(tau * math.log(50), abs=1e-5)
    assert m.overshoot_pct == 0.0
    assert m.steady_state_error == pytest.approx(2.0 * math.exp(-3 / tau), abs=1e-9)
    e = tracking_errors(t, np.full_like(t, 2.0), y)
    assert e['iae'] == pytest.approx(2.0 * tau, rel=1e-5)
    assert e['ise'] == pytest.approx(4.0 * tau / 2, rel=1e-5)
    assert e['itae'] == pytest.approx(2.0 * tau ** 2, rel=1e-4)


@pytest.mark.parametrize('zeta', [0.2, 0.5, 0.7])
def test_second_order_analytic(zeta):
    wn = 10.0
    wd = wn * math.sqrt(1 - zeta ** 2)
    t = np.linspace(0, 5, 500001)
    phi = math.acos(zeta)
    y = 1 - np.exp(-zeta * wn * t) / math.sqrt(1 - zeta ** 2) * np.sin(wd * t + phi)
    m = step_metrics(t, y, target=1.0)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)), rel=1e-5)
    assert m.peak_time_s == pytest.approx(math.pi / wd, abs=1e-4)
    # settling: the last time the response leaves the 2 % band is where the envelope-weighted sine hits it
    i = np.flatnonzero(np.abs(y - 1) > 0.02)[-1]
    assert m.settling_time_s == pytest.approx(t[i], abs=2e-5)


def test_negative_step_and_offset_start():
    t = np.linspace(0, 2, 20001)
    y = 0.01 - 0.03 * (1 - np.exp(-t / 0.1))
    m = step_metrics(t, y, target=-0.02)
    assert m.rise_time_s == pytest.approx(0.1 * math.log(10), abs=1e-4)


def test_never_rising_or_settling_gives_nan():
    t = np.linspace(0, 1, 101)
    m = step_metrics(t, 0.5 * t, target=1.0)
    assert math.isnan(m.rise_time_s) and math.isnan(m.settling_time_s)


def test_bad_inputs():
    t = np.linspace(0, 1, 11)
    with pytest.raises(MetricsError, match='amplitude'):
        step_metrics(t, np.zeros(11), target=0.0)
    with pytest.raises(MetricsError, match='finite'):
        step_metrics(t, np.full(11, np.nan), target=1.0)
    with pytest.raises(MetricsError, match='increasing'):
        step_metrics(t[::-1], np.zeros(11), target=1.0)
    with pytest.raises(MetricsError, match='shape'):
        tracking_errors(t, np.zeros(10), np.zeros(11))


def test_control_effort():
    u = np.array([0.0, 5.0, 10.0, -10.0, 3.0])
    c = control_effort(u, 10.0)
    assert c['u_peak'] == 10.0 and c['saturated_fraction'] == pytest.approx(0.4)
    assert c['u_rms'] == pytest.approx(math.sqrt(np.mean(u ** 2)))


def test_the_rows_of_a_family_are_each_rows_step_metrics_bit_for_bit():
    from pneuservo_sim.analysis.metrics import step_metrics_rows
    rng = np.random.default_rng(4)
    t = np.arange(3000) * 1e-3
    zeta, wn = rng.uniform(0.1, 1.5, 40), rng.uniform(2.0, 40.0, 40)
    y = np.array([1.0 - np.exp(-z * w * t) * np.cos(w * math.sqrt(abs(1.0 - z * z)) * t) for z, w in zip(zeta, wn)])
    y[0] = 0.5 * (1.0 - np.exp(-t))                # never reaches 90 %: NaN rise and settling
    y[1, -1] = 1.5                                 # outside the band at the end: never settles
    got = step_metrics_rows(t, y, 1.0, 0.0)
    want = [step_metrics(t, row, 1.0, 0.0) for row in y]
    assert len(got) == len(want) == 40
    for g, w in zip(got, want):
        assert np.array_equal(np.array(list(g.as_dict().values())), np.array(list(w.as_dict().values())),
                              equal_nan=True), (g, w)
    assert math.isnan(got[0].rise_time_s) and math.isnan(got[1].settling_time_s)
    assert step_metrics_rows(t, y[:0], 1.0, 0.0) == []


@pytest.mark.parametrize('y, words', [
    (np.zeros(5), '2-D'), (np.zeros((2, 4)), 'does not match'), (np.array([[0.0, 1.0, np.nan, 1.0, 1.0]]), 'finite'),
])
def test_bad_rows_name_the_problem(y, words):
    from pneuservo_sim.analysis.metrics import step_metrics_rows
    with pytest.raises(MetricsError, match=words):
        step_metrics_rows(np.arange(5) * 1e-3, y, 1.0, 0.0)
    with pytest.raises(MetricsError, match='amplitude'):
        step_metrics_rows(np.arange(5) * 1e-3, np.zeros((1, 5)), 1.0, 1.0)
