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


def _scan_margins(omega, loop, two_sided=False):
    """The margins of one loop at a time, crossing by crossing (the definition of
    :func:`margins`, written as a scan): the reference the vectorised one must equal bit for bit."""
    lo = np.log(omega)
    out = []
    for L in np.atleast_2d(loop):
        mag = np.abs(L)
        gm, wp, pm, wg = np.inf, np.nan, np.inf, np.nan
        for j in range(L.size - 1):
            if np.sign(L.imag[j]) != np.sign(L.imag[j + 1]) and L.real[j] + L.real[j + 1] < 0:
                f = L.imag[j] / (L.imag[j] - L.imag[j + 1])
                lm = np.exp(np.log(mag[j]) + f * (np.log(mag[j + 1]) - np.log(mag[j])))
                g = abs(20.0 * np.log10(lm)) if two_sided else -20.0 * np.log10(lm)
                if g < gm:
                    gm, wp = g, float(np.exp(lo[j] + f * (lo[j + 1] - lo[j])))
            d0, d1 = np.log(mag[j]), np.log(mag[j + 1])
            if np.sign(d0) != np.sign(d1):
                f = d0 / (d0 - d1)
                p = (np.degrees(np.angle(L[j]) + f * np.angle(L[j + 1] / L[j])) + 180.0 + 180.0) % 360.0 - 180.0
                if p < pm:
                    pm, wg = p, float(np.exp(lo[j] + f * (lo[j + 1] - lo[j])))
        out.append((gm, pm, wg, wp))
    return np.array(out).T


@pytest.mark.parametrize('two_sided', [False, True])
def test_margins_equal_a_scan_of_each_loop(loops, two_sided):
    ps, k = loops
    w = design_grid(1e-2, 1e4, 400, ps.resonances())
    base = tf_response(k, w)[None, :] * ps.response(w)
    # gains that put the crossings on both sides of -1 (negative GM, several crossovers)
    loop = np.concatenate([g * base for g in (0.05, 1.0, 4.0, 40.0)])
    loop[3, 100:] = np.nan                                   # a row that stops: NaN never counts
    loop[4] = np.ones(w.size)                                # |L| = 1 everywhere: no crossover
    mine = margins(w, loop, two_sided=two_sided)
    with np.errstate(invalid='ignore'):
        ref = _scan_margins(w, loop, two_sided)
    # the same formulas on the same elements (bit for bit on this machine); where numpy sends
    # arrays and scalars through other SIMD kernels, log/exp/atan2 may differ by an ulp, which
    # moves a margin by ~1e-15 relative: 1e-12 leaves room, and none for another crossing
    for got, want in zip((mine.gm_db, mine.pm_deg, mine.w_gain, mine.w_phase), ref):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=0.0)
    assert np.isfinite(mine.gm_db).sum() > len(ps) and bool((mine.gm_db < 0).any()) is not two_sided


def test_margins_of_equal_crossings_take_the_lowest_frequency():
    w = np.geomspace(0.1, 10.0, 7)
    # |L| crosses 1 twice with the same phase: PM ties, the first crossover is the one named
    mag = np.array([2.0, 0.5, 0.5, 2.0, 2.0, 0.5, 0.5])
    loop = mag * np.exp(-1j * np.radians(135.0))
    m = margins(w, loop)
    assert m.pm_deg[0] == pytest.approx(45.0) and m.w_gain[0] < w[2]
