"""The two-loop design: the linear two-output plant against the nonlinear model's Jacobian, the
position-only special case against the single-loop verification, the committed wide_pressure
certificate, and a destabilised pressure feedback that the certificate refuses."""
from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.freq import margins
from pneuservo_design.pressure.certificate import certify
from pneuservo_design.pressure.loop import Blocks, Tracking, TwoLoopPlants, evaluate, phase_margins
from pneuservo_design.pressure.search import dpf
from pneuservo_design.specs.pressure_settings import parse_pressure
from pneuservo_design.verify.linear import verify
from pneuservo_sim.linear import linearize
from pneuservo_sim.loop.controller_file import load_controller


@pytest.fixture(scope='module')
def wide() -> DesignCase:
    d = load_design_config()
    return DesignCase(d, d.case('wide'))


@pytest.fixture(scope='module')
def settings(wide):
    return wide.case.pressure


def test_the_two_output_plant_is_the_nonlinear_models_linearisation(wide):
    """G_y and G_p of loop.TwoLoopPlants against C (jw - A)^-1 B of the Jacobian (states y, v, P_a,
    P_b; P_L = P_a - P_b) at three plants of the grid: the same to 1e-6 (central differences)."""
    w = np.array([0.3, 3.0, 30.0, 300.0])
    for p in (wide.plants.params[0], wide.plants.params[5], wide.plants.params[-1]):
        lin = linearize(p)
        pl = TwoLoopPlants.from_params([p])
        for c, got in ((lin.c, pl.position_response(w)[0]), (np.array([0, 0, 1.0, -1.0]), pl.pressure_response(w)[0])):
            ref = np.array([c @ np.linalg.solve(1j * wi * np.eye(4) - lin.a, lin.b) for wi in w])
            assert np.allclose(got, ref, rtol=1e-6)


def test_without_h_the_two_loop_evaluation_is_the_single_loop_verification(wide, settings):
    """The same loop two ways: margins within 0.2 %, times within 2 ms, overshoot within 0.02
    points of the step (the verification realises K's pole at -1e9 rad/s, which the two-loop
    evaluation residualises, loop.FAST_POLE_RAD_S: measured 1.7 ms and 0.012 points at most over
    the grid, 3e-5 s median)."""
    spec = load_controller('wide')
    track = Tracking(wide.case.bounds, *wide.envelopes, wide.design.time_tolerance)
    ev = evaluate(TwoLoopPlants.from_params(wide.plants.params), Blocks.from_spec(spec), wide.omega,
                  2 * math.pi * settings.bandwidth_hz, horizon=wide.case.horizon, dt=wide.design.dt, force_n=100.0,
                  band_m=2e-4, tracking=track)
    v = verify(wide, control.tf(list(spec.K.num), list(spec.K.den)), control.tf(list(spec.F.num), list(spec.F.den)))
    for key, ours in (('gm_db', 'position_gm_db'), ('pm_deg', 'position_pm_deg'), ('rise_time_s', 'rise_time_s'),
                      ('settling_time_s', 'settling_time_s'), ('overshoot_pct', 'overshoot_pct')):
        tol = {'abs': 0.02} if key == 'overshoot_pct' else {'rel': 2e-3} if key.endswith(('db', 'deg')) else {'abs': 2e-3}
        assert ev.worst[ours] == pytest.approx(v['worst'][key], **tol), key
    assert ev.worst['load_recovery_s'] == pytest.approx(v['worst']['load_recovery_s'], abs=2e-3)
    # the tracking bounds, plant by plant: the frequency check is the same computation on the same
    # T (to rounding); the time check sees the same 2 ms step shift (measured 1.1e-3 of the step)
    assert np.allclose(ev.per_plant['freq_violation_db'], v['per_plant']['freq_violation_db'], rtol=0, atol=1e-9)
    assert np.allclose(ev.per_plant['time_violation'], v['per_plant']['time_violation'], rtol=0, atol=2e-3)
    assert v['bounds']['time_worst'] > 0.01             # outside T_L/T_U: the check compares real excesses


def test_the_committed_wide_pressure_law_is_certified_and_meets_the_goals(wide, settings):
    spec = load_controller('wide_pressure')
    cert = certify(wide, spec, settings, samples=300, seed=5)
    assert cert.certified, cert.misses
    w = cert.worst
    assert w['load_recovery_s'] <= 1.3 and w['load_steady_error_m'] == 0.0
    assert w['rise_time_s'] <= 1.03 and w['settling_time_s'] <= 1.3 and w['overshoot_pct'] <= 3.0
    assert w['position_gm_db'] >= 9.4 and w['position_pm_deg'] >= 55.7
    assert w['pressure_gm_db'] >= 6.0 and w['pressure_pm_deg'] >= 45.0
    recorded = spec.design.certificate
    assert recorded['certified'] and recorded['plants'] == 2361
    assert recorded['worst']['load_recovery_s'] == pytest.approx(w['load_recovery_s'], abs=0.05)


def test_small_pressure_keeps_what_small_meets_and_recovers_faster():
    """Table 3's small rows ('–' overshoot: at most 0.1 %), its margins and the load goal, as the
    position-only small law meets them; the load back in band faster than small's own recovery."""
    d = load_design_config()
    small = DesignCase(d, d.case('small'))
    s = small.case.pressure
    with_h = certify(small, load_controller('small_pressure'), s, samples=300, seed=5)
    without = certify(small, load_controller('small'), s, samples=300, seed=5)
    assert with_h.certified, with_h.misses
    w = with_h.worst
    assert w['rise_time_s'] <= 0.292 and w['settling_time_s'] <= 0.533 and w['overshoot_pct'] <= 0.1
    assert w['position_gm_db'] >= 6.35 and w['position_pm_deg'] >= 53.2
    assert w['load_recovery_s'] < 0.6 * without.worst['load_recovery_s'] <= 0.6 * 0.533


@pytest.mark.parametrize('scale', [-1.0, 100.0])
def test_a_destabilised_pressure_feedback_fails_the_certificate(wide, settings, scale):
    """The committed H with its gain's sign flipped (positive feedback on the load pressure) or a
    hundred times larger: some plant of the grid is unstable, and the certificate says so."""
    spec = load_controller('wide_pressure')
    h = dpf(scale * spec.H.num[0], spec.H.den[1])
    cert = certify(wide, spec, settings, h, samples=0)
    assert not cert.certified and 'unstable' in cert.misses
    assert cert.worst['max_pole_real'] > 0


def test_phase_margin_of_a_loop_crossing_with_lead_is_its_distance_from_minus_180():
    w = np.geomspace(0.1, 100, 400)
    lead = 3.0 * (1j * w) / (1j * w + 1.0)                         # rises through 1 with ~+70 deg of phase
    lag = 10.0 / ((1j * w) * (1j * w + 1.0))                         # a classical loop
    pm = phase_margins(w, np.stack([lead, lag]))
    wl = w[np.argmin(np.abs(np.abs(lead) - 1))]
    assert pm[0] == pytest.approx(180 - np.degrees(np.angle(3.0 * 1j * wl / (1j * wl + 1.0))), abs=1.0)
    assert pm[0] > 100 and margins(w, lead).pm_deg[0] < 0           # the signed form reads it as negative
    wc = w[np.argmin(np.abs(np.abs(lag) - 1))]
    assert pm[1] == pytest.approx(180 + np.degrees(np.angle(10.0 / ((1j * wc) * (1j * wc + 1.0)))), abs=1.0)


def test_bad_pressure_settings_are_refused_with_the_key(settings):
    good = {'base': 'wide', 'gain_v_per_pa': [1e-6, 2e-5], 'corner_rad_s': [1.0, 50.0], 'points': 12,
            'margins': {'position_gm_db': 9.4, 'position_pm_deg': 55.7, 'pressure_gm_db': 6.0, 'pressure_pm_deg': 45.0},
            'load': {'force_n': 100.0, 'band_m': 2e-4, 'recovery_s': 1.3}, 'transducer_bandwidth_hz': 1000.0,
            'gain_errors': [0.99, 1.01]}
    assert parse_pressure(good, 'x') == settings
    for key, bad, says in (('gain_v_per_pa', [2e-5, 1e-6], 'expected \\[min, max\\]'), ('points', 1, 'points = 1'),
                           ('margins', {'position_gm_db': 9.4}, 'margins'), ('extra', 1, 'unknown key')):
        with pytest.raises(DesignConfigError, match=says):
            parse_pressure({**good, key: bad}, 'x')
    assert dataclasses.replace(settings, points=3).points == 3
