from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_sim.linear import plant_tf
from pneuservo_sim.loop.closed_loop import simulate
from pneuservo_sim.loop.controller_file import ControllerSpec, TransferFunctionSpec, load_controller
from pneuservo_sim.loop.errors import DiscretisationError
from pneuservo_sim.loop.law import TwoDofLaw, residualize_fast_poles, tustin
from pneuservo_sim.profiles import Steps


def _ct(tf: TransferFunctionSpec) -> control.TransferFunction:
    return control.tf(list(tf.num), list(tf.den))


def _step(ss, n):
    x = ss.steady_state(0.0)
    y = []
    for _ in range(n):
        y.append(float(ss.c @ x) + ss.d)
        x = ss.a @ x + ss.b
    return np.array(y)


@pytest.mark.parametrize('name', ['paper_small', 'paper_wide'])
@pytest.mark.parametrize('prewarp', [None, 20.0])
@pytest.mark.parametrize('rate', [1000.0, 250.0])
def test_tustin_preserves_dc_gain_and_stability(name, prewarp, rate):
    c = load_controller(name)
    for tf in (c.K, c.F):
        d = tustin(tf, 1 / rate, prewarp=prewarp)
        assert d.dc_gain() == pytest.approx(tf.dc_gain(), rel=1e-9)
        assert np.all(np.abs(d.poles()) < 1)


def test_prewarp_matches_the_frequency_exactly():
    tf = TransferFunctionSpec((100.0,), (1.0, 10.0, 100.0))
    w, dt = 200.0, 1e-2
    d = tustin(tf, dt, prewarp=w, stiff_factor=None)
    z = np.exp(1j * w * dt)
    hd = d.c @ np.linalg.solve(z * np.eye(d.order) - d.a, d.b) + d.d
    hc = 100.0 / ((1j * w) ** 2 + 10 * 1j * w + 100)
    assert hd == pytest.approx(hc, rel=1e-9)
    with pytest.raises(DiscretisationError, match='prewarp'):
        tustin(tf, dt, prewarp=400.0)


@pytest.mark.parametrize('name, fast', [('paper_small', -4.9e3), ('paper_wide', -6.0e5)])
def test_stiff_prefilter_poles_are_harmless_at_1khz(name, fast):
    c = load_controller(name)
    poles = np.roots(c.F.den)
    assert min(poles.real) == pytest.approx(fast, rel=0.02)
    n = 400
    t = np.arange(n) * 1e-3
    _, yc = control.step_response(_ct(c.F), t)
    yd = _step(tustin(c.F, 1e-3), n)
    # after the first sample the discrete prefilter follows the continuous one closely
    assert np.max(np.abs(yd[2:] - yc[2:])) < 3e-3
    assert np.all(np.abs(tustin(c.F, 1e-3).poles()) < 0.999)
    # plain Tustin of the -6e5 rad/s pole leaves a sign-alternating mode at z = -0.9934 instead
    if name == 'paper_wide':
        raw = tustin(c.F, 1e-3, stiff_factor=None)
        assert min(raw.poles().real) < -0.99
        ripple = np.abs(np.diff(_step(raw, n)[200:300]))
        assert ripple.max() > 1e-3


def test_residualisation_keeps_dc_gain_and_slow_poles():
    tf = TransferFunctionSpec((0.5, 1.0), (1e-6, 0.6, 1.0))
    r = residualize_fast_poles(tf, 3141.6)
    assert r.order == 1 and r.dc_gain() == pytest.approx(1.0)
    assert np.roots(r.den)[0] == pytest.approx(np.roots(tf.den).real.max(), rel=1e-6)


@pytest.mark.parametrize('name, mass', [('paper_small', 1.0), ('paper_wide', 10.0)])
def test_discrete_loop_matches_continuous_on_linear_plant(nominal, name, mass):
    c = load_controller(name)
    p = nominal.replace(load_mass=mass)
    g = plant_tf(p)
    k, f = _ct(c.K), _ct(c.F)
    t = np.arange(3000) * 1e-3
    _, yc = control.step_response(f * control.feedback(c.sensor_gain * k * g, 1), t)
    # the nonlinear plant with the linear valve, 0.1 mm step: linear regime
    res = simulate(p, TwoDofLaw(c), Steps((0.0,), (1e-4,)), Steps((), ()), 3.0)
    assert np.max(np.abs(res.position / 1e-4 - yc)) < 0.01


def test_saturation_and_anti_windup(nominal):
    # a PI-type K (integrator): its state winds up while the valve saturates
    pi = ControllerSpec('small', TransferFunctionSpec((0.2, 0.4), (1.0, 0.0)), TransferFunctionSpec((1.0,), (1.0,)), 400.0)
    p = nominal.replace(valve_limit=0.1)
    runs = {}
    for aw in ('clamp', 'none'):
        law = TwoDofLaw(pi, valve_limit=0.1, anti_windup=aw)
        runs[aw] = simulate(p, law, Steps((0.0,), (0.01,)), Steps((), ()), 4.0)
        assert np.max(np.abs(runs[aw].u)) <= 0.1
        assert np.mean(np.abs(runs[aw].u) >= 0.1) > 0.05
    os_clamp = runs['clamp'].position.max() - 0.01
    os_none = runs['none'].position.max() - 0.01
    assert os_clamp < 0.5 * os_none
    assert TwoDofLaw(pi).anti_windup == 'clamp'
    assert TwoDofLaw(load_controller('paper_small')).anti_windup == 'none'


def test_bumpless_reset_and_bad_arguments():
    c = load_controller('paper_wide')
    law = TwoDofLaw(c)
    law.reset(0.01)
    assert law.step(0.01, 0.01) == pytest.approx(0.0, abs=1e-12)
    for kw in ({'rate': 0.0}, {'rate': float('nan')}, {'valve_limit': -1.0}, {'anti_windup': 'magic'}):
        with pytest.raises(DiscretisationError):
            TwoDofLaw(c, **kw)
    spec = ControllerSpec('small', c.K, c.F, 400.0)
    assert TwoDofLaw(spec).k.order == 5


def test_a_far_pole_zero_pair_is_residualised_together():
    # K with a far parasitic pair (pole -8e8, zero +2e9 rad/s) beyond the 1 kHz Nyquist frequency
    slow_num, slow_den = np.array([0.5, 1.0]), np.array([1.0, 3.0])
    num = np.polymul(slow_num, [1.0, -2.0e9])
    den = np.polymul(slow_den, [1.0, 8.0e8])
    tf = TransferFunctionSpec(tuple(num), tuple(den))
    r = residualize_fast_poles(tf, np.pi / 1e-3)
    assert r.order == 1 and len(r.num) == 2
    assert r.dc_gain() == pytest.approx(tf.dc_gain(), rel=1e-9)
    w = 50.0                                          # below Nyquist the response is unchanged
    h = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    hr = np.polyval(r.num, 1j * w) / np.polyval(r.den, 1j * w)
    assert abs(hr - h) < 1e-6 * abs(h)
    d = tustin(tf, 1e-3)
    assert d.order == 1 and np.all(np.abs(d.poles() + 1.0) > 0.1)   # no mode at z = -1


@pytest.mark.parametrize('name', ['paper_small', 'paper_wide', 'small', 'wide'])
def test_reset_at_a_position_away_from_the_setpoint_resumes_without_a_jump(name):
    """Stale feedback ends with the valve at 0 V; the law reset at the measured position y goes on
    from there: F starts at rest at y, so the first command is only the feedthrough
    D_K D_F K_P (r - y) of F's response, not K's D_K K_P (r - y) of a whole step (the old reset
    put F at rest at the setpoint and ignored y), and the next ones follow F's smooth response."""
    spec = load_controller(name)
    law = TwoDofLaw(spec, valve_limit=1e6)
    y, r = -0.004, 0.006                              # 10 mm from the setpoint
    law.reset(y)
    u = [law.step(r, y) for _ in range(20)]
    kp, dk, df = spec.sensor_gain, law.k.d, law.f.d
    assert u[0] == pytest.approx(dk * df * kp * (r - y), rel=1e-9, abs=1e-15)
    assert abs(df) < 0.9                              # Tustin of a strictly proper F: a partial feedthrough
    old = TwoDofLaw(spec, valve_limit=1e6)            # F at rest at the setpoint: K sees the whole step
    old.reset(r)
    u_old = [old.step(r, y) for _ in range(20)]
    assert u_old[0] == pytest.approx(dk * kp * (r - y), rel=1e-9, abs=1e-15)
    assert np.max(np.abs(u)) <= np.max(np.abs(u_old)) + 1e-12
    assert np.max(np.abs(np.diff([0.0, *u]))) < 0.2   # no step in the command: < 0.2 V per period


@pytest.mark.determinism
@pytest.mark.parametrize('aw', ['clamp', 'none'])
def test_batch_rows_follow_the_scalar_law_bit_for_bit(aw):
    """step_batch and step run one compiled kernel (law_kernel.law_lanes, over N lanes or one):
    same numbers, saturating or not, and the scalar law's state arithmetic against the matrix form
    it replaces.

    Exact equality: each lane performs the scalar law's operations in the same order (sums from
    0.0 in index order, no fastmath)."""
    pi = ControllerSpec('small', TransferFunctionSpec((0.2, 0.4, 3.0), (1.0, 5.0, 0.0)),
                        TransferFunctionSpec((1.0,), (0.05, 1.0)), 400.0)
    law = TwoDofLaw(pi, valve_limit=0.5, anti_windup=aw)
    n = 5
    rng = np.random.default_rng(0)
    r = rng.uniform(-0.02, 0.02, (200, n))
    y = rng.uniform(-0.02, 0.02, (200, n))
    st = law.batch(n)
    batch = np.array([law.step_batch(st, r[k], y[k]) for k in range(200)])
    for i in range(n):
        scalar = TwoDofLaw(pi, valve_limit=0.5, anti_windup=aw)
        scalar.reset(0.0)
        u = np.array([scalar.step(r[k, i], y[k, i]) for k in range(200)])
        assert np.array_equal(u, batch[:, i])
    assert np.mean(np.abs(batch) >= 0.5) > 0.1                        # it saturated
    # the matrix form, unsaturated: rf = C_F x_F + D_F K_P r, u = C_K x_K + D_K e
    law = TwoDofLaw(pi, valve_limit=1e6, anti_windup=aw)
    xf, xk = law.f.steady_state(0.0), np.zeros(law.k.order)
    for k in range(50):
        rv = 400.0 * r[k, 0]
        e = float(law.f.c @ xf) + law.f.d * rv - 400.0 * y[k, 0]
        want = float(law.k.c @ xk) + law.k.d * e
        xf, xk = law.f.a @ xf + law.f.b * rv, law.k.a @ xk + law.k.b * e
        assert law.step(r[k, 0], y[k, 0]) == pytest.approx(want, rel=1e-12, abs=1e-12)


def _banded(name: str, band: float) -> ControllerSpec:
    import dataclasses
    return dataclasses.replace(load_controller(name), rest_band_m=band, version=3)


def test_outside_its_rest_band_the_law_is_the_linear_one_bit_for_bit():
    """While |e| > delta the banded law computes what the law without a band computes; with
    delta = 0 it is that law."""
    plain, banded, zero = TwoDofLaw(load_controller('small')), TwoDofLaw(_banded('small', 1.7e-4)), \
        TwoDofLaw(_banded('small', 0.0))
    for k in range(400):
        y = -0.002 - 0.006 * np.exp(-k / 150.0)         # 2 mm or more below the prefilter's output (>= 0)
        u = plain.step(0.01, y)
        assert banded.step(0.01, y) == u and zero.step(0.01, y) == u


def test_inside_its_rest_band_the_law_drives_nothing():
    """At rest 0.1 mm from the setpoint (inside a 0.17 mm band) the banded law's command stays 0 V;
    the law without a band drives the valve, which integrates the error into pressure."""
    banded, plain = TwoDofLaw(_banded('small', 1.7e-4)), TwoDofLaw(load_controller('small'))
    for law in (banded, plain):
        law.reset(0.0099)
    u_banded = [banded.step(0.01, 0.0099) for _ in range(2000)]
    u_plain = [plain.step(0.01, 0.0099) for _ in range(2000)]
    assert max(map(abs, u_banded)) == 0.0
    assert abs(u_plain[-1]) > 0.01


def test_a_rest_band_ends_stick_slip_hunting(nominal):
    """A cylinder with a 15 N Stribeck drop: the law without a band sticks short, breaks away,
    jumps past the setpoint and hunts (a 0.34 mm span in the last second); with the band it
    sticks inside it and stays, inside the 0.2 mm settling band and without overshoot."""
    p = nominal.replace(coulomb_friction=3.5, static_friction=18.3, load_mass=0.98, valve_time_constant=2.1e-3)
    runs = {band: simulate(p, TwoDofLaw(_banded('small', band)), Steps((0.0,), (0.01,)), Steps((0.0,), (0.0,)), 4.0)
            for band in (0.0, 1.7e-4)}
    hunting, resting = (r.position[r.t > 3.0] for r in runs.values())
    assert np.ptp(hunting) > 1e-4 and runs[0.0].position.max() > 0.01 + 1e-4
    assert np.ptp(resting) < 1e-6
    assert abs(resting[-1] - 0.01) <= 1.7e-4 and runs[1.7e-4].position.max() <= 0.01
