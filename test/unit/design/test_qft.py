from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.design_config import load_design_config
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.specs.bounds import TrackingBounds, bound_dc_report, check_time_bounds, qft_constraint
from pneuservo_design.tracking.prefilter import TrackingProblem, fit_prefilter
from pneuservo_sim.analysis.metrics import step_metrics


@pytest.fixture(scope='module')
def design():
    return load_design_config()


def test_printed_t_lw_has_dc_gain_one_tenth_and_the_used_one_unity(design):
    rep = bound_dc_report(design.case('wide').bounds_raw)
    assert rep['T_L']['printed'] == pytest.approx(0.1, rel=1e-3)
    assert rep['T_L']['used'] == pytest.approx(1.0, rel=1e-3)
    for case in ('small', 'wide'):
        for name in ('T_L', 'T_U'):
            assert bound_dc_report(design.case(case).bounds_raw)[name]['used'] == pytest.approx(1.0, abs=2e-4)


def test_bound_with_wrong_dc_gain_is_refused():
    with pytest.raises(DesignConfigError, match=r'DC gain 0\.(1|0999)'):
        TrackingBounds.from_mapping({'T_L': {'num': [3600.0], 'den': [[1, 2.3], [1, 2.127], [1, 166.1, 7359]]},
                                     'T_U': {'num': [1.0], 'den': [1.0, 1.0]}})


def test_bound_rise_times_match_the_paper_text(design):
    # after eq 30: T_Ls 0.662 s, T_Us 0.194 s, T_Lw 1.78 s, T_Uw 0.507 s (0-90 %)
    expect = {'small': (0.662, 0.194), 'wide': (1.78, 0.507)}      # quoted to 3 digits
    for case, (rl, ru) in expect.items():
        b = design.case(case).bounds
        t = np.arange(0, 8, 1e-3)
        yl, yu = b.steps(t)
        assert step_metrics(t, yl, 1.0, 0.0).rise_time_s == pytest.approx(rl, abs=4e-3)
        assert step_metrics(t, yu, 1.0, 0.0).rise_time_s == pytest.approx(ru, abs=4e-3)


def test_db_constraint_is_invariant_to_a_common_gain_and_printed_form_is_not(design):
    b = design.case('small').bounds
    w = np.geomspace(0.1, 100, 200)
    tl, tu = b.magnitudes(w)
    fam = np.stack([tl ** a * tu ** (1 - a) for a in (0.5, 0.8, 0.2)])   # spread (tu/tl)^0.6 < tu/tl
    ok, worst = qft_constraint(w, fam, b)
    ok2, worst2 = qft_constraint(w, 3.0 * fam, b)
    assert ok and ok2 and worst == pytest.approx(worst2)
    wide = np.stack([tl, tl * 0.5, tu])              # spread larger than the bounds allow
    assert not qft_constraint(w, wide, b)[0]


def test_time_bound_check_locates_a_violation():
    t = np.linspace(0, 1, 101)
    yl, yu = 1 - np.exp(-3 * t), 1 - np.exp(-30 * t)
    y = np.stack([0.5 * (yl + yu), 0.5 * (yl + yu)])
    assert check_time_bounds(t, y, yl, yu).ok
    y[1, 50] = yu[50] + 0.1
    c = check_time_bounds(t, y, yl, yu)
    assert not c.ok and c.at == pytest.approx(0.5) and c.worst == pytest.approx(0.1)
    assert list(c.violation > 0) == [False, True]


def test_prefilter_fit_puts_a_family_inside_the_bounds(design):
    b = design.case('small').bounds
    w = np.geomspace(0.05, 300, 300)
    t = np.arange(0, 3, 2e-3)
    fam = [control.tf([k], [1, k]) for k in (20.0, 30.0, 40.0)]        # fast, similar closed loops
    tr = np.stack([np.asarray(f(1j * w)).ravel() for f in fam])
    y = np.stack([np.asarray(control.step_response(f, t).outputs).ravel() for f in fam])
    pf = fit_prefilter(TrackingProblem(w, tr, t, y, b, tol=1e-3), b, 1, 2)
    assert pf.time.ok and pf.freq.ok
    assert float(control.dcgain(pf.tf)) == pytest.approx(1.0)


def test_tustin_and_frequency_response_of_the_time_constants_equal_the_transfer_function_forms():
    import scipy.signal
    from pneuservo_design.freq import tf_response
    from pneuservo_design.tracking.prefilter import prefilter_response, prefilter_tf, prefilter_tustin
    rng = np.random.default_rng(3)
    for zeros, poles in ((0, 1), (1, 2), (2, 3), (3, 3)):
        tz, tp = np.exp(rng.uniform(-6, 1, zeros)), np.exp(rng.uniform(-6, 1, poles))
        f = prefilter_tf(tz, tp)
        bz, az = scipy.signal.bilinear(f.num[0][0], f.den[0][0], fs=1e3)
        b, a = prefilter_tustin(tz, tp, 1e-3)
        assert np.allclose(b, bz / az[0], rtol=1e-10, atol=1e-14) and np.allclose(a, az / az[0], rtol=1e-10)
        w = np.geomspace(1e-2, 1e4, 60)
        assert np.allclose(prefilter_response(tz, tp, w), tf_response(f, w), rtol=1e-12)


def _family(design, gains):
    b = design.case('small').bounds
    w = np.geomspace(0.05, 300, 200)
    t = np.arange(0, 3, 5e-3)
    fam = [control.tf([k * k], [1, 1.2 * k, k * k]) for k in gains]
    tr = np.stack([np.asarray(f(1j * w)).ravel() for f in fam])
    y = np.stack([np.asarray(control.step_response(f, t).outputs).ravel() for f in fam])
    return b, TrackingProblem(w, tr, t, y, b, tol=1e-3)


def test_scores_are_maxima_over_the_rows_and_the_worst_rows_hold_every_maximum(design):
    _, prob = _family(design, np.geomspace(8.0, 60.0, 25))
    tz, tp = np.array([0.05]), np.array([0.08, 0.01])
    rows = prob.rows(tz, tp)
    sc = prob.score(tz, tp)
    assert sc[0] == max(rows['freq_upper'].max(), rows['freq_lower'].max())
    assert sc[1:] == (rows['time'].max(), rows['rise'].max(), rows['settling'].max(), rows['overshoot'].max())
    assert prob.subset(range(len(prob))).score(tz, tp) == sc
    worst = prob.worst_rows(tz, tp, 2)
    for v in rows.values():
        assert int(np.argmax(v)) in worst
    part = sorted(worst)
    assert prob.subset(part).score(tz, tp) == sc          # the active set carries the full score


def test_prefilter_fit_on_its_active_set_ends_at_a_local_minimum_of_the_full_objective(design):
    # 40 plants, of which only a few are ever the worst: the fit searches on those, and the result
    # must still be a local minimum over all 40 (no excluded plant got worse than the set says)
    b, prob = _family(design, np.geomspace(6.0, 80.0, 40))
    tg = {'rise_time_s': 1.0, 'settling_time_s': 1.0}
    pf = fit_prefilter(prob, b, 1, 2, targets=tg)
    from pneuservo_design.tracking.prefilter import tracking_penalty

    def full(x):
        tau = np.exp(x)
        sc = prob.score(tau[:1], tau[1:])
        return tracking_penalty(sc, tg) + min(sc[2], 100) + min(sc[3], 100)
    x = np.log(np.array(pf.tau_zeros + pf.tau_poles))
    f0 = full(x)
    for i in range(3):
        for d in (-0.02, 0.02):
            xd = x.copy()
            xd[i] += d
            assert full(xd) >= f0 - 1e-3 * abs(f0)
    sc = prob.score(np.array(pf.tau_zeros), np.array(pf.tau_poles))
    assert pf.freq.worst == pytest.approx(sc[0], abs=1e-9)
