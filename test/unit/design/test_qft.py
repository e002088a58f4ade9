from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.design_config import load_design_config
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.metrics import step_metrics
from pneuservo_design.qft import (TrackingBounds, TrackingProblem, bound_dc_report, check_time_bounds,
                                  fit_prefilter, qft_constraint)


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
