from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.controller_io import load_controller
from pneuservo_design.freq import PlantSet
from pneuservo_design.timeresp import filter_family, step_family
from pneuservo_sim.uncertainty import uncertainty_set


def test_step_family_equals_python_control_step_response(plant_config):
    us = uncertainty_set(plant_config, 'small')
    ps = PlantSet.from_params(us.nominal, us.grid[::20])
    spec = load_controller('paper_small')
    k, f = control.tf(spec.K.num, spec.K.den), control.tf(spec.F.num, spec.F.den)
    t, y = step_family(ps, control.ss(k), control.ss(f), 1.0, 1e-3)
    for i in range(len(ps)):
        ref = control.step_response(f * control.feedback(k * ps.tf(i), 1), t)
        assert y[i] == pytest.approx(np.asarray(ref.outputs).ravel(), abs=1e-6)


def test_tustin_filter_preserves_dc_and_tracks_a_smooth_signal():
    t = np.arange(0, 2, 1e-3)
    y = 1 - np.exp(-5 * t)
    out = filter_family(np.array([1.0]), np.array([0.05, 1.0]), y[None, :], 1e-3)[0]
    ref = np.asarray(control.forced_response(control.tf([1.0], [0.05, 1.0]), t, y).outputs).ravel()
    assert out == pytest.approx(ref, abs=1e-5)
