"""Load-force rejection: the linear load-step family against python-control, the nonlinear plant
with a constant load (valve saturated or not), and the batch law against the scalar one."""
from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.freq import PlantSet
from pneuservo_design.hinf.refine import load_recovery
from pneuservo_design.timeresp import STEADY_ERROR_FLOOR_M, load_step_family
from pneuservo_design.verify.nonlinear import run_nonlinear
from pneuservo_sim.linear import disturbance_tf, plant_tf
from pneuservo_sim.loop.closed_loop import simulate
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.law import TwoDofLaw
from pneuservo_sim.profiles import Steps


@pytest.mark.parametrize('mass', [0.1, 1.0, 100.0])
def test_load_step_family_matches_the_feedback_interconnection(nominal, mass):
    p = nominal.replace(load_mass=mass)
    spec = load_controller('small')
    k = control.tf(list(spec.K.num), list(spec.K.den))
    t, y, final = load_step_family(PlantSet.from_params(p, []), control.ss(k), 100.0, 1.0, 1e-3)
    # y = -G_d F / (1 + K K_P G_p)
    cl = -disturbance_tf(p) / (1 + k * spec.sensor_gain * plant_tf(p))
    _, ref = control.step_response(control.minreal(cl, verbose=False) * 100.0, t)
    assert np.max(np.abs(y[0] - ref)) < 1e-3 * np.max(np.abs(ref))
    assert abs(final[0]) < STEADY_ERROR_FLOOR_M     # the loop rejects a constant load (0 to the solve's accuracy)
    assert np.max(np.abs(y[0])) > 1e-4    # the step did something


def test_recovery_time_is_the_last_exit_from_the_band():
    d = load_design_config()
    ctx = DesignCase(d, d.case('small'))
    spec = load_controller('small')
    k = control.tf(list(spec.K.num), list(spec.K.den))
    rec, peak = load_recovery(ctx, k, 100.0, 2e-4, 1e-3)
    t, y, _ = load_step_family(ctx.plants, control.ss(k), 100.0, ctx.case.horizon, 1e-3)
    i = int(np.argmax(rec))
    after = t >= rec[i]
    assert np.all(np.abs(y[i, after]) <= 2e-4) and np.abs(y[i, t < rec[i]]).max() > 2e-4
    assert peak[i] == pytest.approx(np.abs(y[i]).max())


@pytest.mark.parametrize('name', ['small', 'wide'])
def test_constant_load_leaves_no_steady_state_error_even_after_saturation(nominal, name):
    spec = load_controller(name)
    # a 20 mm step against a 300 N load with the valve limited to 0.1 V: the command saturates
    law = TwoDofLaw(spec, 1000.0, valve_limit=0.1)
    res = simulate(nominal, law, Steps((0.0,), (0.02,)), Steps((0.0,), (300.0,)), 25.0)
    assert np.mean(np.abs(res.u) >= 0.1 - 1e-12) > 0.03          # it did saturate, for > 0.75 s
    err = np.abs(res.position - 0.02)
    assert res.position.max() < 0.0249                            # never pinned at the end stop
    assert err[-500:].max() < 2e-5                                # settles on the setpoint
    assert err[-500:].max() < 0.5 * err[14500:15000].max()        # and is still converging (slow lag)


@pytest.mark.parametrize('name', ['small', 'small_pressure'])
def test_batch_law_equals_the_scalar_law(nominal, name):
    """The nonlinear judge's batch loop is the offline loop of each plant; with pressure feedback
    it reads the transducers as the controller core does (noise off: the judge reads no noise)."""
    spec = load_controller(name)
    plants = [nominal.replace(load_mass=m, pressure_noise_std=0.0) for m in (0.1, 1.0, 5.0)]
    batch = run_nonlinear(spec, plants, horizon=0.5, step_m=0.01, force_n=100.0)
    for p, rec in zip(plants, batch.per_plant['load_peak_m']):
        law = TwoDofLaw(spec, 1000.0, valve_limit=p.valve_limit)
        res = simulate(p, law, Steps((0.0,), (0.01,)), Steps((0.5,), (100.0,)), 1.0)
        assert rec == pytest.approx(np.abs(res.position[500:] - 0.01).max(), rel=1e-9, abs=1e-12)
