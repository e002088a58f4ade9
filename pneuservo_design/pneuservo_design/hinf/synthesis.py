"""Mixed-sensitivity H-infinity synthesis with the jw-axis shift of eq (15).

Generalized plant. Eq (22) (4 inputs, disturbance through G_d, a 0-row for W_m G_p) and the
closed loop it is said to produce, eq (24) (signs of the first column flipped against the second,
``-W_p S`` under ``W_p S``), do not agree with each other. We build the standard form: exogenous
input ``w = r``, control ``u``, measurement ``v = e = r - G u``, and

.. math:: z = \\begin{bmatrix} W_p e \\\\ W_u u \\\\ W_m G u \\end{bmatrix},\\qquad
          F_l(P, K) = \\begin{bmatrix} W_p S \\\\ W_u K S \\\\ W_m T \\end{bmatrix}

(``control.augw``), whose H-infinity norm is eq (25)'s γ.

Axis shift (eq 15 with p_2 = ∞): :math:`s = \\hat s + p_1` with :math:`p_1 = -\\sigma` (the text's
"p_1 < 0 ... selected to be 0.1" means a shift of σ = 0.1 to the left). The plant's integrator
pole s = 0 becomes :math:`\\hat s = \\sigma` in :math:`\\hat G(\\hat s) = G(\\hat s - \\sigma)`
(realisation :math:`A + \\sigma I`), so no jw-axis pole blocks the Riccati solution. The controller
designed for :math:`\\hat G` is shifted back, :math:`K(s) = \\hat K(s + \\sigma)` (realisation
:math:`A_K - \\sigma I`), so :math:`K(s)G(s) = \\hat K(\\hat s)\\hat G(\\hat s)` and every
closed-loop pole moves left by σ: stability of the shifted loop implies a stability degree σ for
the real one. Only G is shifted, not the weights: Table 2's wide-case W_p has a pole at -0.081,
which a shift of the whole generalized plant by 0.1 would move into the right half plane, where no
controller can stabilise it (the weight states are not reachable from u).
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
import scipy.signal
from slycot import sb10ad
from slycot.exceptions import SlycotArithmeticError

from ..errors import SynthesisError
from ..specs.weights import WeightParams, control_weight, performance_weight

__all__ = ['shift_axis', 'generalized_plant', 'Synthesis', 'synthesize', 'reduce_controller']

_INFO = {
    1: ('jw-axis zeros (A - jwI, B2; C1, D12)', 'the control-to-error channel has a zero on the jw axis'),
    2: ('jw-axis zeros (A - jwI, B1; C2, D21)', 'the disturbance-to-measurement channel has a zero on the '
        'jw axis (an integrator left unshifted?)'),
    3: ('D12 rank', 'D12 has not full column rank: W_u must be biproper (epsilon > 0)'),
    4: ('D21 rank', 'D21 has not full row rank'),
    5: ('numerical', 'SVD did not converge'),
    6: ('infeasible gamma', 'the controller is not admissible: gamma too small'),
    7: ('riccati', 'the X-Riccati equation could not be solved'),
    8: ('riccati', 'the Y-Riccati equation could not be solved'),
    9: ('numerical', 'determinant of Im2 + Tu*D11HAT*Ty*D22 is zero'),
    10: ('numerical', 'singular values of D1111/D1112/D1111\'/D1121\' could not be estimated'),
    11: ('numerical', 'Inp2 - D22*DK or Im2 - DK*D22 singular'),
    12: ('not stabilizable', 'a stabilizing controller cannot be found'),
}


def shift_axis(sys: control.StateSpace, sigma: float) -> control.StateSpace:
    """:math:`H(s - \\sigma)` when ``sigma > 0`` moves poles right: realisation :math:`(A + \\sigma I, B, C, D)`."""
    return control.ss(sys.A + sigma * np.eye(sys.nstates), sys.B, sys.C, sys.D)


def _ss(sys: control.TransferFunction | control.StateSpace) -> tuple[np.ndarray, ...]:
    if isinstance(sys, control.StateSpace):
        return tuple(np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    a, b, c, d = scipy.signal.tf2ss(np.asarray(sys.num[0][0], float), np.asarray(sys.den[0][0], float))
    return a, b, c, np.atleast_2d(d)


def generalized_plant(g: control.StateSpace | control.TransferFunction, wp: control.TransferFunction,
                      wu: control.TransferFunction, wm: control.TransferFunction) -> control.StateSpace:
    r"""Standard mixed-sensitivity plant: inputs ``[r, u]``, outputs ``[W_p e, W_u u, W_m G u, e]``.

    States ``[x_G, x_Wp, x_Wu, x_Wm]``; with :math:`e = r - C_G x_G` (G strictly proper):

    .. math:: \dot x_G = A_G x_G + B_G u,\ \dot x_p = A_p x_p + B_p e,\ \dot x_u = A_u x_u + B_u u,\
              \dot x_m = A_m x_m + B_m C_G x_G

    The same plant as ``control.augw(g, wp, wu, wm)`` (a test compares them), assembled directly
    with numpy because ``augw`` costs ~18 ms per call inside the PSO loop.
    """
    ag, bg, cg, dg = _ss(g)
    if np.any(dg != 0):
        raise SynthesisError('D12 rank', 'the plant must be strictly proper (G(inf) = 0)')
    (ap, bp, cp, dp), (au, bu, cu, du), (am, bm, cm, dm) = _ss(wp), _ss(wu), _ss(wm)
    ng, n_p, nu, nm = ag.shape[0], ap.shape[0], au.shape[0], am.shape[0]
    n = ng + n_p + nu + nm
    a = np.zeros((n, n))
    ip, iu, im = ng, ng + n_p, ng + n_p + nu
    a[:ng, :ng] = ag
    a[ip:iu, :ng] = -bp @ cg
    a[ip:iu, ip:iu] = ap
    a[iu:im, iu:im] = au
    a[im:, :ng] = bm @ cg
    a[im:, im:] = am
    b = np.zeros((n, 2))
    b[:ng, 1:] = bg
    b[ip:iu, :1] = bp
    b[iu:im, 1:] = bu
    c = np.zeros((4, n))
    c[0, :ng], c[0, ip:iu] = (-dp @ cg)[0], cp[0]
    c[1, iu:im] = cu[0]
    c[2, :ng], c[2, im:] = (dm @ cg)[0], cm[0]
    c[3, :ng] = -cg[0]
    d = np.array([[dp[0, 0], 0.0], [0.0, du[0, 0]], [0.0, 0.0], [1.0, 0.0]])
    return control.ss(a, b, c, d)


@dataclass(frozen=True)
class Synthesis:
    """Result of one synthesis: ``K`` for the real plant, ``K_hat`` for the shifted one, γ."""

    K: control.StateSpace
    K_hat: control.StateSpace
    gamma: float
    rcond: np.ndarray
    sigma: float

    @property
    def order(self) -> int:
        return self.K.nstates


def synthesize(g: control.TransferFunction | control.StateSpace, weights: WeightParams,
               wm: control.TransferFunction, eps: float, sigma: float = 0.1,
               gamma0: float = 10.0, wu: control.TransferFunction | None = None) -> Synthesis:
    """H-infinity controller for plant ``g`` (K_P included) with W_p, W_u from ``weights`` and ``wm``.

    γ-iteration is slycot's ``sb10ad`` (bisection to the optimum, the routine behind
    ``control.hinfsyn``) on the plant shifted by ``sigma``. ``control.hinfsyn`` starts the bisection
    at γ = 1e100, which costs ~0.1 s per synthesis; starting at ``gamma0`` = 10 (and retrying from
    1e4, then 1e100, if that is not admissible) gives the same γ to 1e-8 in ~0.01 s. The
    controller is shifted back and the closed loop :math:`(1 + K G)^{-1}` of the *unshifted* plant
    checked for stability. ``wu`` replaces eq 17's
    W_u (e.g. to study a strictly proper one, which violates the D12 rank condition).

    Raises
    ------
    SynthesisError
        With ``condition`` one of the assumptions of the H-infinity solution (D12/D21 rank, jw-axis
        zeros, infeasible γ, Riccati failure) or ``'closed loop unstable'``.
    """
    gs = control.ss(g)
    wp = performance_weight(weights.beta, weights.a, weights.wc, weights.zeta1, weights.zeta2)
    wu = control_weight(weights.wbc, weights.Mu, eps) if wu is None else wu
    p = generalized_plant(shift_axis(gs, sigma), wp, wu, wm)
    tol = np.sqrt(np.finfo(float).eps)
    d12, d21 = p.D[:3, 1:], p.D[3:, :1]
    if np.linalg.svd(d12, compute_uv=False).min() <= tol * max(1.0, np.abs(p.D).max()):
        raise SynthesisError('D12 rank', f'D12 = {d12.ravel().tolist()} has not full column rank: W_u must be '
                             'biproper (epsilon > 0) so that the control input is penalised at all frequencies')
    if np.linalg.svd(d21, compute_uv=False).min() <= tol:
        raise SynthesisError('D21 rank', f'D21 = {d21.ravel().tolist()} has not full row rank')
    for g0 in (gamma0, 1e4, 1e100):
        try:
            gamma, ak, bk, ck, dk, *_, rcond = sb10ad(p.nstates, p.ninputs, p.noutputs, 1, 1, g0,
                                                      p.A, p.B, p.C, p.D)
            break
        except SlycotArithmeticError as exc:
            info = getattr(exc, 'info', 0)
            if info == 6 and g0 < 1e100:
                continue
            cond, detail = _INFO.get(info, ('numerical', str(exc)))
            raise SynthesisError(cond, f'{detail} (slycot sb10ad info={info})') from None
    k_hat = control.ss(ak, bk, ck, dk)
    k = shift_axis(k_hat, -sigma)
    poles = control.feedback(control.series(k, gs), 1).poles()
    if poles.size and poles.real.max() >= 0:
        raise SynthesisError('closed loop unstable',
                             f'unshifted closed-loop pole at {poles[np.argmax(poles.real)]:.4g}')
    return Synthesis(k, k_hat, float(gamma), np.asarray(rcond), float(sigma))


def reduce_controller(k: control.StateSpace, order: int) -> control.StateSpace:
    """Balanced reduction of ``k`` to ``order`` states, DC gain matched (singular perturbation).

    Modes slower than the shift (an integrator-like pole near -σ) are kept by the Hankel
    singular values, which are large for them. ``order >= k.nstates`` returns ``k`` unchanged.
    """
    if order >= k.nstates:
        return k
    return control.balanced_reduction(k, order, method='matchdc')
