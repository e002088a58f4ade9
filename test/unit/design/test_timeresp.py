from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.freq import PlantSet
from pneuservo_design.timeresp import filter_family, step_family
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.uncertainty import uncertainty_set


def test_step_family_equals_python_control_step_response(plant_config):
    us = uncertainty_set(plant_config, 'small')
    ps = PlantSet.from_params(us.nominal, us.grid[::20])
    spec = load_controller('paper_small')
    k, f = control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den)
    t, y = step_family(ps, control.ss(k), control.ss(f), 1.0, 1e-3)
    for i in range(len(ps)):
        ref = control.step_response(f * control.feedback(k * ps.tf(i), 1), t)
        # exact ZOH samples against python-control's own (scipy's expm, another order of operations) on
        # a unit step: both exact to rounding, 1e-6 of the step is far above it
        assert y[i] == pytest.approx(np.asarray(ref.outputs).ravel(), abs=1e-6)


def test_tustin_filter_preserves_dc_and_tracks_a_smooth_signal():
    t = np.arange(0, 2, 1e-3)
    y = 1 - np.exp(-5 * t)
    out = filter_family(np.array([1.0]), np.array([0.05, 1.0]), y[None, :], 1e-3)[0]
    ref = np.asarray(control.forced_response(control.tf([1.0], [0.05, 1.0]), t, y).outputs).ravel()
    assert out == pytest.approx(ref, abs=1e-5)


@pytest.mark.parametrize('scale', [1e-3, 1.0, 40.0])
def test_batched_expm_equals_scipy_matrix_by_matrix(scale):
    import scipy.linalg
    from pneuservo_design.timeresp import expm_batch
    rng = np.random.default_rng(7)
    a = rng.normal(size=(30, 9, 9)) * scale * rng.uniform(0.1, 1.0, size=(30, 1, 1))
    a[15:] -= np.abs(a[15:]).sum(axis=2).max(axis=1)[:, None, None] * np.eye(9)   # stable (Gershgorin), as a loop
    a[0] = 0.0                                                     # exp(0) = I
    e = expm_batch(a)
    for ai, ei in zip(a, e):
        ref = scipy.linalg.expm(ai)
        assert np.max(np.abs(ei - ref)) <= 1e-11 * max(1.0, np.max(np.abs(ref)))
    assert np.allclose(e[0], np.eye(9), rtol=0, atol=1e-15)


def test_batched_expm_on_the_closed_loops_of_a_case(plant_config):
    import scipy.linalg
    from pneuservo_design.timeresp import closed_loop_matrices, expm_batch
    us = uncertainty_set(plant_config, 'wide')
    spec = load_controller('paper_wide')
    a, _, _ = closed_loop_matrices(PlantSet.from_params(us.nominal, us.grid),
                                   control.ss(control.tf(spec.K.num, spec.K.den)),
                                   control.ss(control.tf(spec.F.num, spec.F.den)))
    for dt in (1e-3, 5e-3):
        e = expm_batch(a * dt)
        ref = np.stack([scipy.linalg.expm(m * dt) for m in a])
        assert np.max(np.abs(e - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_load_final_values_equal_one_solve_per_loop_and_nan_where_singular(plant_config):
    from pneuservo_design.timeresp import _final_values, load_closed_loop_matrices
    us = uncertainty_set(plant_config, 'wide')
    ps = PlantSet.from_params(us.nominal, us.grid[::7])
    spec = load_controller('paper_wide')
    a, b, c = load_closed_loop_matrices(ps, control.ss(control.tf(spec.K.num, spec.K.den)))
    one = np.array([-100.0 * float((c[i] @ np.linalg.solve(a[i], b[i]))[0, 0]) for i in range(len(ps))])
    # the batch solves each loop alone with the same LAPACK routine (equal here to the bit); 1e-12
    # relative is far below the 1 nm floor of STEADY_ERROR_FLOOR_M on these ~1e-4 m values
    np.testing.assert_allclose(_final_values(a, b, c, 100.0), one, rtol=1e-12, atol=0.0)
    a[2] = 0.0                                      # a pole at the origin: that loop alone has no final value
    got = _final_values(a, b, c, 100.0)
    assert np.isnan(got[2]) and np.isfinite(np.delete(got, 2)).all()
    np.testing.assert_allclose(np.delete(got, 2), np.delete(one, 2), rtol=1e-12, atol=0.0)
