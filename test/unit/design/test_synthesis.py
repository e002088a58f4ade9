from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.errors import SynthesisError
from pneuservo_design.freq import PlantSet, tf_response
from pneuservo_design.hinf.synthesis import generalized_plant, reduce_controller, shift_axis, synthesize
from pneuservo_design.specs.weights import WeightParams, control_weight, performance_weight
from pneuservo_sim.uncertainty import uncertainty_set

T2 = WeightParams(100.0, 2.8e-2, 12.5, 1.8, 4.96, 50.0, 15.0)
WM = control.tf([5.0, 50.0, 600.0], [1.0, 300.0, 1e4])


@pytest.fixture(scope='module')
def g(plant_config):
    us = uncertainty_set(plant_config, 'small')
    return PlantSet.from_params(us.nominal, us.grid).tf(0)


def test_generalized_plant_equals_augw(g):
    wp = performance_weight(T2.beta, T2.a, T2.wc, T2.zeta1, T2.zeta2)
    wu = control_weight(T2.wbc, T2.Mu, 1e-3)
    mine = generalized_plant(control.ss(g), wp, wu, WM)
    ref = control.augw(control.ss(g), wp, wu, WM)
    def resp(p, s):
        return p.C @ np.linalg.solve(s * np.eye(p.nstates) - p.A, p.B) + p.D
    for s in 1j * np.geomspace(0.1, 1e3, 40):
        a, b = resp(mine, s), resp(ref, s)
        # two realisations of one transfer matrix (ours and control.augw), compared by response: the
        # solve at each s costs ~eps cond(sI - A), below 1e-9 on this grid
        assert np.abs(a - b).max() <= 1e-7 * np.abs(b).max()


def _charpoly_mismatch(a: np.ndarray, b: np.ndarray, shift: float) -> float:
    r"""How far :math:`\det(sI - A)` is from :math:`\det((s + \sigma)I - B)` on the imaginary
    axis: the largest :math:`|p_A(j\omega)/p_B(j\omega + \sigma) - 1|` over 60 frequencies."""
    eye = np.eye(a.shape[0])
    worst = 0.0
    for s in 1j * np.geomspace(1e-2, 1e4, 60):
        sa, la = np.linalg.slogdet(s * eye - a)
        sb, lb = np.linalg.slogdet((s + shift) * eye - b)
        worst = max(worst, abs(sa / sb * np.exp(la - lb) - 1.0))
    return worst


def test_shift_back_moves_every_closed_loop_pole_left_by_sigma(g):
    """Compared as characteristic polynomials, not as sorted roots: the closed loop has a root at
    -2 sigma next to a near cancellation, where the roots themselves are determined only to about
    sqrt(eps) of their scale (2e-6 apart on another CPU). Its polynomial, evaluated at points of
    the imaginary axis (0.2 or more from every root), is an LU determinant with a relative error of
    ~n eps cond: 1e-16 measured here, and a shift wrong by 1e-6 already gives 5e-6; 1e-9 lies between."""
    sigma = 0.1
    syn = synthesize(g, T2, WM, 1e-3, sigma)
    gs = control.ss(g)
    real = control.feedback(control.series(syn.K, gs), 1)
    shifted = control.feedback(control.series(syn.K_hat, shift_axis(gs, sigma)), 1)
    assert real.nstates == shifted.nstates
    assert _charpoly_mismatch(np.asarray(real.A), np.asarray(shifted.A), sigma) <= 1e-9
    assert real.poles().real.max() < -sigma + 1e-9          # stability degree sigma on the real plant
    assert _charpoly_mismatch(np.asarray(syn.K.A), np.asarray(syn.K_hat.A), sigma) <= 1e-9
    assert _charpoly_mismatch(np.asarray(real.A), np.asarray(shifted.A), 1.01 * sigma) > 1e-6   # it can fail


def test_gamma_is_the_norm_of_the_shifted_weighted_loop(g):
    syn = synthesize(g, T2, WM, 1e-3)
    wp = performance_weight(T2.beta, T2.a, T2.wc, T2.zeta1, T2.zeta2)
    wu = control_weight(T2.wbc, T2.Mu, 1e-3)
    gh = shift_axis(control.ss(g), 0.1)
    kh = syn.K_hat
    w = np.geomspace(1e-3, 1e5, 4000)
    L = tf_response(kh, w) * tf_response(gh, w)
    s, t = 1 / (1 + L), L / (1 + L)
    sig = np.sqrt(np.abs(tf_response(wp, w) * s) ** 2 + np.abs(tf_response(wu, w) * tf_response(kh, w) * s) ** 2
                  + np.abs(tf_response(WM, w) * t) ** 2)
    assert sig.max() <= syn.gamma * (1 + 1e-3)
    assert sig.max() >= 0.95 * syn.gamma


def test_unshifted_integrator_fails_with_a_named_condition(g):
    with pytest.raises(SynthesisError) as exc:
        synthesize(g, T2, WM, 1e-3, sigma=0.0)
    assert 'jw-axis' in exc.value.condition


def test_strictly_proper_wu_fails_the_d12_rank_condition(g):
    with pytest.raises(SynthesisError) as exc:
        synthesize(g, T2, WM, 1e-3, wu=control.tf([1.0], [0.01, 1.0]))
    assert exc.value.condition == 'D12 rank' and 'D12' in str(exc.value)


def test_reduction_keeps_dc_gain_and_order(g):
    syn = synthesize(g, T2, WM, 1e-3)
    kr = reduce_controller(syn.K, 3)
    assert kr.nstates == 3
    # DC-matched reduction keeps the gain exactly in exact arithmetic; slycot's balancing costs
    # ~eps times the Hankel conditioning (1e4-1e8 for these controllers)
    assert float(control.dcgain(kr)) == pytest.approx(float(control.dcgain(syn.K)), rel=1e-6)
    assert reduce_controller(syn.K, 50) is syn.K
