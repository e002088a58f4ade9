from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.freq import PlantSet, design_grid, margins, tf_response
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.uncertainty import uncertainty_set


@pytest.fixture(scope='module', params=['small', 'wide'])
def loops(request, plant_config):
    us = uncertainty_set(plant_config, request.param)
    ps = PlantSet.from_params(us.nominal, us.grid[::9])
    spec = load_controller(f'paper_{request.param}')
    return ps, control.tf(spec.K.num, spec.K.den)


def test_plant_response_matches_python_control(loops):
    ps, _ = loops
    w = np.geomspace(0.1, 1e3, 50)
    for i in (0, 3):
        # two evaluations of one rational function (ours and python-control's polyval): the relative
        # error is ~eps times the conditioning of the denominator near the resonance, 1/(2 zeta) < 1e3
        assert ps.response(w)[i] == pytest.approx(tf_response(ps.tf(i), w), rel=1e-12)
        assert np.asarray(ps.tf(i)(1j * w)).ravel() == pytest.approx(ps.response(w)[i], rel=1e-10)


def test_margins_agree_with_stability_margins(loops):
    ps, k = loops
    w = design_grid(1e-2, 1e4, 6000, ps.resonances())
    m = margins(w, tf_response(k, w)[None, :] * ps.response(w))
    for i in range(len(ps)):
        gm, pm, _, _, wpc, wgc = control.stability_margins(k * ps.tf(i))[:6]
        if np.isfinite(gm) and gm > 0 and m.gm_db[i] > 0:
            assert m.gm_db[i] == pytest.approx(20 * np.log10(gm), abs=0.05)
        if np.isfinite(pm) and m.pm_deg[i] > 0:
            assert m.pm_deg[i] == pytest.approx(pm, abs=0.3)


def test_closed_loop_poles_match_feedback(loops):
    ps, k = loops
    mine = ps.max_closed_loop_real(k.num[0][0], k.den[0][0])
    for i in range(len(ps)):
        ref = control.feedback(k * ps.tf(i), 1).poles().real.max()
        # polynomial roots against state-space eigenvalues: simple dominant roots here, agreeing to
        # ~1e-13 (measured: at most 1e-7 of this tolerance), which leaves room for a cluster's sqrt(eps)
        assert mine[i] == pytest.approx(ref, rel=1e-6, abs=1e-9)


def test_design_grid_includes_resonances():
    w = design_grid(1.0, 100.0, 10, np.array([33.3, 500.0]))
    assert 33.3 in w and 500.0 not in w and np.all(np.diff(w) > 0)
