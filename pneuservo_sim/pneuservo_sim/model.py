"""Nonlinear pneumatic cylinder model: the right-hand side and its fixed-step RK4 integrator.

State ``x = [y, v, P_a, P_b, u_v]``: piston position (m, 0 = mid-stroke), velocity (m/s), chamber
pressures (Pa absolute) and the valve's effective input (V; equals the command when the valve has
no lag). Inputs: valve command ``u`` (V) and load force ``F_L`` (N, opposing positive motion, eq 9).

Equations (seed paper numbering; our reading where the OCR'd text is garbled):

* volumes (3)-(4): ``V_a = V_o + A y``, ``V_b = V_o - A y``; ``V_o`` includes the dead volume.
* chambers (7)-(8), polytropic exponent ``n``, supply temperature ``T`` in both chambers (eq 7 as
  printed has ``T_b`` in chamber a: a typo, chamber a uses its own temperature, and both equal T):

  .. math:: \\dot P_a = \\frac{n}{V_a}(R T \\dot m_a - P_a A v), \\qquad
            \\dot P_b = \\frac{n}{V_b}(R T \\dot m_b + P_b A v)

  with ``m_a``, ``m_b`` the mass flows *into* each chamber (eq 2's leading minus is an OCR sign
  slip: with it eq 8 would not follow from eq 6).
* load (9): :math:`M \\dot v = A (P_a - P_b) - F_L - F_f(v)`, with
  :math:`F_f = f v + F_c \\tanh(v/v_r) + (F_s - F_c) e^{-(v/v_s)^2} \\tanh(v/v_r)`.
* valve, linear (10)-(11): :math:`\\dot m_a = K u`, :math:`\\dot m_b = -K u`; a chamber is not
  filled above ``P_s`` nor emptied below atmosphere (the real valve cannot), else unchanged.
* valve, orifice (ISO 6358): each edge passes
  :math:`\\dot m = C\\rho_0 x\\, p_1 \\varphi(p_2/p_1)`, :math:`\\varphi = 1` for
  :math:`r \\le b` (choked), :math:`\\sqrt{1-((r-b)/(1-b))^2}` for :math:`b < r \\le r_l`, and
  linear to 0 at :math:`r = 1` (laminar, keeps the flow Lipschitz so RK4 stays stable).
* end stops at ``+/- stroke/2``: a perfectly inelastic stop. The piston is projected back onto the
  stroke after every sub-step and its outward velocity removed, so it never passes a stop.

All kernels are numba-compiled and work on a packed parameter vector (:func:`pack_params`); the
single-plant and batch integrators run the same scalar kernel, so a batch row is bit-identical to
the single plant with the same parameters.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .params import PlantParams

__all__ = ['N_STATES', 'N_PARAMS', 'pack_params', 'derivative', 'advance',
           'orifice_flow', 'flow_function', 'calibrated_conductance']

N_STATES = 5
# indices into the packed parameter vector
# I_INV_M and I_INV_TAU hold 1/M and 1/tau (0 without valve lag): multiplications instead of
# divisions, which are the bottleneck of the SIMD batch kernel.
I_A, I_HALF, I_RT, I_N, I_V0, I_INV_M, I_F, I_K, I_PS, I_PATM, I_UMAX, I_INV_TAU = range(12)
I_VALVE, I_CRHO, I_B, I_RLAM, I_LEAK, I_FC, I_FS, I_VS, I_VREG = range(12, 21)
N_PARAMS = 21

# error_model='numpy': no Python ZeroDivision checks around the float divisions (volumes and mass
# are validated > 0, so they cannot be zero).
_jit = numba.njit(cache=True, nogil=True, error_model='numpy')
# inlined at numba-IR level into the lane kernels, so LLVM sees one loop body it can vectorise
_inline = numba.njit(inline='always', error_model='numpy')


@_jit
def flow_function(r: float, b: float, r_lam: float) -> float:
    """ISO 6358 flow function phi(r) of the downstream/upstream pressure ratio ``r`` in [0, 1]."""
    # Written with reciprocals (1/(1-b) and the laminar slope) that the batch kernel precomputes
    # per plant, so both evaluate the same floating-point operations.
    if r <= b:
        return 1.0
    inv = 1.0 / (1.0 - b)
    if r <= r_lam:
        q = (r - b) * inv
        return math.sqrt(1.0 - q * q)
    return _laminar_slope(b, r_lam, inv) * (1.0 - r)


@_jit
def _laminar_slope(b: float, r_lam: float, inv: float) -> float:
    q = (r_lam - b) * inv
    return math.sqrt(1.0 - q * q) / (1.0 - r_lam)


@_jit
def orifice_flow(c_rho: float, p1: float, p2: float, b: float, r_lam: float) -> float:
    """Mass flow (kg/s) from ``p1`` to ``p2`` through conductance ``c_rho = C*rho_0``; negative if p2 > p1."""
    if p1 >= p2:
        return c_rho * p1 * flow_function(p2 / p1, b, r_lam) if p1 > 0.0 else 0.0
    return -c_rho * p2 * flow_function(p1 / p2, b, r_lam)


@_jit
def _flows(uv: float, pa: float, pb: float, p: np.ndarray) -> tuple[float, float]:
    if p[I_VALVE] == 0.0:
        ma = p[I_K] * uv
        mb = -ma
        if (ma > 0.0 and pa >= p[I_PS]) or (ma < 0.0 and pa <= p[I_PATM]):
            ma = 0.0
        if (mb > 0.0 and pb >= p[I_PS]) or (mb < 0.0 and pb <= p[I_PATM]):
            mb = 0.0
        return ma, mb
    x = uv * (1.0 / p[I_UMAX])
    x = min(max(x, -1.0), 1.0)
    xp = max(x, 0.0)
    xn = max(-x, 0.0)
    leak = p[I_LEAK]
    c, b, rl, ps, pe = p[I_CRHO], p[I_B], p[I_RLAM], p[I_PS], p[I_PATM]
    ma = c * (xp + leak) * orifice_flow(1.0, ps, pa, b, rl) - c * (xn + leak) * orifice_flow(1.0, pa, pe, b, rl)
    mb = c * (xn + leak) * orifice_flow(1.0, ps, pb, b, rl) - c * (xp + leak) * orifice_flow(1.0, pb, pe, b, rl)
    return ma, mb


@_jit
def _rhs(y: float, v: float, pa: float, pb: float, uv: float, u: float, fl: float,
         p: np.ndarray) -> tuple[float, float, float, float, float]:
    a = p[I_A]
    half = p[I_HALF]
    yc = min(max(y, -half), half)
    va = p[I_V0] + a * yc
    vb = p[I_V0] - a * yc
    ma, mb = _flows(uv, pa, pb, p)
    n = p[I_N]
    rt = p[I_RT]
    dpa = n * (rt * ma - pa * a * v) / va
    dpb = n * (rt * mb + pb * a * v) / vb
    ff = p[I_F] * v
    if p[I_FC] > 0.0 or p[I_FS] > 0.0:
        sgn = math.tanh(v / p[I_VREG])
        ff += p[I_FC] * sgn
        if p[I_FS] > 0.0:
            q = v / p[I_VS]
            ff += (p[I_FS] - p[I_FC]) * math.exp(-q * q) * sgn
    force = a * (pa - pb) - fl - ff
    if (y >= half and v >= 0.0 and force > 0.0) or (y <= -half and v <= 0.0 and force < 0.0):
        force = 0.0  # resting against a stop: the stop takes the load
    dv = force * p[I_INV_M]
    duv = (u - uv) * p[I_INV_TAU]
    return v, dv, dpa, dpb, duv


@_jit
def derivative(x: np.ndarray, u: float, fl: float, p: np.ndarray) -> np.ndarray:
    """Right-hand side ``dx/dt`` at state ``x`` for valve command ``u`` (already saturated) and load ``fl``."""
    d = _rhs(x[0], x[1], x[2], x[3], x[4], u, fl, p)
    out = np.empty(N_STATES)
    for i in range(N_STATES):
        out[i] = d[i]
    return out


@_jit
def advance(x: np.ndarray, u: float, fl: float, dt: float, nsub: int, p: np.ndarray) -> None:
    """Advance ``x`` in place by ``dt`` with ``nsub`` RK4 sub-steps, ``u`` and ``fl`` held (ZOH).

    The command is saturated to ``+/- valve_limit``; with no valve lag the valve state is set to it.
    After each sub-step the piston is projected onto the stroke (inelastic end stops).
    """
    umax = p[I_UMAX]
    u = min(max(u, -umax), umax)
    half = p[I_HALF]
    y, v, pa, pb, uv = x[0], x[1], x[2], x[3], x[4]
    if p[I_INV_TAU] == 0.0:
        uv = u
    h = dt / nsub
    for _ in range(nsub):
        k1 = _rhs(y, v, pa, pb, uv, u, fl, p)
        k2 = _rhs(y + 0.5 * h * k1[0], v + 0.5 * h * k1[1], pa + 0.5 * h * k1[2], pb + 0.5 * h * k1[3],
                  uv + 0.5 * h * k1[4], u, fl, p)
        k3 = _rhs(y + 0.5 * h * k2[0], v + 0.5 * h * k2[1], pa + 0.5 * h * k2[2], pb + 0.5 * h * k2[3],
                  uv + 0.5 * h * k2[4], u, fl, p)
        k4 = _rhs(y + h * k3[0], v + h * k3[1], pa + h * k3[2], pb + h * k3[3], uv + h * k3[4], u, fl, p)
        s = h / 6.0
        y += s * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        v += s * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        pa += s * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
        pb += s * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
        uv += s * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
        if y > half:
            y = half
            v = min(v, 0.0)
        elif y < -half:
            y = -half
            v = max(v, 0.0)
    x[0], x[1], x[2], x[3], x[4] = y, v, pa, pb, uv


def calibrated_conductance(params: PlantParams) -> float:
    """``C*rho_0`` (kg/(s.Pa)) at full opening that gives the orifice valve the linear gain ``K``.

    Small-signal gain at ``u = 0``, ``P_a = P_b = P_i``: a positive command opens supply->a and
    b->exhaust, so :math:`d(\\dot m_a - \\dot m_b)/du = (C\\rho_0/u_{max})(P_s\\varphi(P_i/P_s) +
    P_i\\varphi(P_{atm}/P_i))`; equating it to the linear valve's ``2K`` gives ``C*rho_0``.
    """
    b, rl = params.critical_pressure_ratio, params.laminar_pressure_ratio
    g = (params.supply_pressure * flow_function(params.chamber_pressure / params.supply_pressure, b, rl)
         + params.chamber_pressure * flow_function(params.atmospheric_pressure / params.chamber_pressure, b, rl))
    return 2.0 * params.valve_gain * params.valve_limit / g


def pack_params(params: PlantParams) -> np.ndarray:
    """Pack a :class:`PlantParams` into the float vector the kernels read."""
    p = np.zeros(N_PARAMS)
    p[I_A] = params.piston_area
    p[I_HALF] = params.half_stroke
    p[I_RT] = params.gas_constant * params.temperature
    p[I_N] = params.polytropic_exponent
    p[I_V0] = params.volume_mid
    p[I_INV_M] = 1.0 / params.load_mass
    p[I_F] = params.viscous_friction
    p[I_K] = params.valve_gain
    p[I_PS] = params.supply_pressure
    p[I_PATM] = params.atmospheric_pressure
    p[I_UMAX] = params.valve_limit
    p[I_INV_TAU] = 1.0 / params.valve_time_constant if params.valve_time_constant > 0.0 else 0.0
    p[I_VALVE] = 0.0 if params.valve_model == 'linear' else 1.0
    p[I_CRHO] = calibrated_conductance(params)
    p[I_B] = params.critical_pressure_ratio
    p[I_RLAM] = params.laminar_pressure_ratio
    p[I_LEAK] = params.valve_leakage
    p[I_FC] = params.coulomb_friction
    p[I_FS] = params.static_friction
    p[I_VS] = params.stribeck_velocity
    p[I_VREG] = params.friction_smoothing_velocity
    return p
