"""Linear models: G_p and G_d of eqs (13)-(14), and a numerical linearisation of the nonlinear model.

Derivation (linear valve, chambers at ``P_i``, mid-stroke, :math:`\\Delta P = P_a - P_b`):
:math:`s\\Delta P = (2nRTK/V_o) u - (2nP_iA/V_o) s y` and :math:`M s^2 y + f s y = A\\Delta P - F_L`, so

.. math:: y = \\underbrace{\\frac{2KnRTA/(MV_o)}{s(s^2 + \\frac{f}{M}s + \\frac{2nA^2P_i}{MV_o})}}_{G_p} u
              - \\underbrace{\\frac{1/M}{s^2 + \\frac{f}{M}s + \\frac{2nA^2P_i}{MV_o}}}_{G_d} F_L

G_p is eq (13) exactly. Eq (14) as printed has an extra ``s`` in the denominator of G_d; the
derivation (and the Jacobian of the nonlinear model, see the tests) gives none: with the valve
closed the air springs hold a constant load at a finite deflection. :func:`disturbance_tf` returns
the derived form; ``printed=True`` gives eq (14) as printed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .params import PlantParams

if TYPE_CHECKING:         # python-control is loaded by the functions that build its systems
    import control

__all__ = ['eq13_coefficients', 'plant_tf', 'disturbance_tf', 'LinearModel', 'linearize', 'markov_tf']


def eq13_coefficients(params: PlantParams) -> tuple[float, float, float]:
    """``(b0, a1, a0)`` of :math:`G_p = b_0 / (s (s^2 + a_1 s + a_0))`, eq (13)."""
    n, r, t = params.polytropic_exponent, params.gas_constant, params.temperature
    a, m, v0 = params.piston_area, params.load_mass, params.volume_mid
    b0 = 2.0 * params.valve_gain * n * r * t * a / (m * v0)
    a1 = params.viscous_friction / m
    a0 = 2.0 * n * a * a * params.chamber_pressure / (m * v0)
    return b0, a1, a0


def plant_tf(params: PlantParams) -> control.TransferFunction:
    """G_p(s), valve command (V) to piston position (m), eq (13)."""
    import control
    b0, a1, a0 = eq13_coefficients(params)
    return control.tf([b0], [1.0, a1, a0, 0.0])


def disturbance_tf(params: PlantParams, *, printed: bool = False) -> control.TransferFunction:
    """G_d(s), load force (N) to position (m) with ``y = G_p u - G_d F_L`` (see module notes)."""
    import control
    _, a1, a0 = eq13_coefficients(params)
    den = [1.0, a1, a0, 0.0] if printed else [1.0, a1, a0]
    return control.tf([1.0 / params.load_mass], den)


def markov_tf(a: np.ndarray, b: np.ndarray, c: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Strictly proper transfer function of given minimal ``order`` from Markov parameters.

    With :math:`h_k = C A^{k-1} B` and denominator :math:`s^n + d_{n-1}s^{n-1} + \\dots + d_0`,
    the Hankel system :math:`\\sum_j d_j h_{k+j} = -h_{k+n}` (k = 1..n) gives ``d``, and the
    numerator follows from :math:`n_{n-k} = h_k + \\sum_{j<k} d_{n-k+j} h_j`. Uncontrollable or
    unobservable modes (here the common-mode chamber pressure) do not enter the Markov parameters,
    so no pole-zero cancellation tolerance is needed.

    Returns
    -------
    (num, den)
        Coefficients in descending powers of s; ``den[0] == 1``.
    """
    h = []
    ak = np.eye(a.shape[0])
    for _ in range(2 * order):
        h.append(float(c @ ak @ b))
        ak = ak @ a
    hank = np.array([[h[i + j] for j in range(order)] for i in range(order)])
    rhs = -np.array([h[i + order] for i in range(order)])
    d = np.linalg.solve(hank, rhs)            # d_0 .. d_{n-1}
    den = np.concatenate([[1.0], d[::-1]])
    num = np.zeros(order)
    for k in range(1, order + 1):             # coefficient of s^(order-k)
        num[k - 1] = h[k - 1] + sum(den[j] * h[k - 1 - j] for j in range(1, k))
    return num, den


@dataclass(frozen=True)
class LinearModel:
    """Jacobian linearisation ``dx = A x + B u + E F_L``, ``y = C x`` of the nonlinear model."""

    a: np.ndarray
    b: np.ndarray
    e: np.ndarray
    c: np.ndarray
    x0: np.ndarray

    def plant_tf(self, order: int = 3) -> control.TransferFunction:
        """u -> y transfer function (minimal order 3 with a static valve)."""
        import control
        num, den = markov_tf(self.a, self.b, self.c, order)
        return control.tf(num, den)

    def disturbance_tf(self, order: int = 2) -> control.TransferFunction:
        """F_L -> y transfer function, sign as in ``y = ... - G_d F_L`` (so returns ``G_d``)."""
        import control
        num, den = markov_tf(self.a, -self.e, self.c, order)
        return control.tf(num, den)


def linearize(params: PlantParams, position: float = 0.0, rel_step: float = 1e-6) -> LinearModel:
    """Central-difference Jacobian of :func:`pneuservo_sim.model.derivative` at rest at ``position``.

    The valve state is kept only when the valve has a lag (``valve_time_constant > 0``); states
    are then ``[y, v, P_a, P_b, u_v]``, else ``[y, v, P_a, P_b]``.
    """
    from . import model  # numba: loaded by the linearisation, not by eq (13)'s coefficients
    p = model.pack_params(params)
    x0 = np.array([position, 0.0, params.chamber_pressure, params.chamber_pressure, 0.0])
    lag = params.valve_time_constant > 0.0
    nx = 5 if lag else 4
    scale = np.array([params.half_stroke, 1.0, params.chamber_pressure, params.chamber_pressure, 1.0])

    def f(x: np.ndarray, u: float, fl: float) -> np.ndarray:
        xx = x.copy()
        if not lag:
            xx[4] = u
        return model.derivative(xx, u, fl, p)[:nx]

    a = np.zeros((nx, nx))
    for j in range(nx):
        h = rel_step * scale[j]
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        a[:, j] = (f(xp, 0.0, 0.0) - f(xm, 0.0, 0.0)) / (2 * h)
    hu = rel_step * params.valve_limit
    b = (f(x0, hu, 0.0) - f(x0, -hu, 0.0)) / (2 * hu)
    hf = rel_step * 1e3
    e = (f(x0, 0.0, hf) - f(x0, 0.0, -hf)) / (2 * hf)
    c = np.zeros(nx)
    c[0] = 1.0
    return LinearModel(a, b, e, c, x0[:nx])
