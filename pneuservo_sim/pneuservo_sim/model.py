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
* load (9): :math:`M \\dot v = F_a - F_f`, :math:`F_a = A (P_a - P_b) - F_L` the applied force.
  Friction beyond the viscous term :math:`f v` follows one of two models (``friction_model``):

  - ``smooth``: :math:`F_f = f v + (F_c + (F_s - F_c) e^{-(v/v_s)^2}) \\tanh(v/v_r)`. Under an
    applied force below the breakaway the piston creeps at :math:`v \\approx v_r F_a/F_s`.
  - ``stick`` (Karnopp's stick/slip switching model): sliding, :math:`|v| \\ge \\eta`,
    :math:`F_f = f v + (F_c + (F_s - F_c) e^{-(v/v_s)^2}) \\operatorname{sgn} v` (the Stribeck curve);
    inside the stick band :math:`|v| < \\eta` friction holds the applied force up to the
    breakaway :math:`F_b` (:math:`F_s`, or :math:`F_c` without a Stribeck peak),
    :math:`F_f = \\operatorname{clamp}(F_a, -F_b, F_b)`, so :math:`\\dot v = 0` there. After every
    sub-step a piston whose velocity entered the band or changed sign while
    :math:`|F_a| \\le F_b` is stopped (:math:`v = 0`): it then stays where it is, not a nanometre
    of creep, until :math:`|F_a|` exceeds :math:`F_b`.
* valve, linear (10)-(11): :math:`\\dot m_a = K u`, :math:`\\dot m_b = -K u`; a chamber is not
  filled above ``P_s`` nor emptied below atmosphere (the real valve cannot), else unchanged.
* valve, orifice (ISO 6358): each edge passes
  :math:`\\dot m = C\\rho_0 x\\, p_1 \\varphi(p_2/p_1)`, :math:`\\varphi = 1` for
  :math:`r \\le b` (choked), :math:`\\sqrt{1-((r-b)/(1-b))^2}` for :math:`b < r \\le r_l`, and
  linear to 0 at :math:`r = 1` (laminar, keeps the flow Lipschitz so RK4 stays stable).
* end stops at ``+/- stroke/2``: a perfectly inelastic stop. The piston is projected back onto the
  stroke after every sub-step and its outward velocity removed, so it never passes a stop.

All kernels are numba-compiled and work on a packed parameter vector (:func:`pack_params`). The
right-hand side and the RK4 sub-step (:func:`rk4_substep`) are written once, branch-free, and
inlined into every integrator: the single plant's :func:`advance`, the batch plant's SIMD lanes
(:mod:`.model_lanes`) and the Monte Carlo kernel, so a batch row or a Monte Carlo lane is the
single plant with the same parameters bit for bit.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numba
import numpy as np

from .params import PlantParams

__all__ = ['N_STATES', 'N_PARAMS', 'pack_params', 'derivative', 'advance', 'param_rows', 'params_at',
           'hold_command', 'rk4_substep', 'own_name', 'orifice_flow', 'flow_function', 'calibrated_conductance']

N_STATES = 5
# indices into the packed parameter vector
# I_INV_M, I_INV_TAU, I_INV_UMAX hold 1/M, 1/tau (0 without valve lag) and 1/u_max, I_INV_B and
# I_LAM_SLOPE the orifice's 1/(1-b) and laminar slope: multiplications instead of divisions,
# which are the bottleneck of the SIMD lane kernels.
I_A, I_HALF, I_RT, I_N, I_V0, I_INV_M, I_F, I_K, I_PS, I_PATM, I_UMAX, I_INV_TAU = range(12)
I_VALVE, I_CRHO, I_B, I_RLAM, I_LEAK, I_FC, I_FS, I_VS, I_VREG, I_INV_B, I_LAM_SLOPE, I_INV_UMAX = range(12, 24)
# I_STICK: the stick band eta (m/s) of the stick/slip model, 0 for the smooth model
I_STICK = 24
N_PARAMS = 25

# error_model='numpy': no Python ZeroDivision checks around the float divisions (volumes and mass
# are validated > 0, so they cannot be zero).
_jit = numba.njit(cache=True, nogil=True, error_model='numpy')
# inlined at numba-IR level into every caller, so the lane kernels see one loop body LLVM can
# vectorise and the single plant runs the very same operations
_inline = numba.njit(inline='always', error_model='numpy')


def own_name(func: Callable, orifice: bool, friction: bool) -> Callable:
    """``func``, a kernel specialised by compile-time flags, under a qualified name of its own per
    (valve model, friction), e.g. ``...run_orifice_friction``.

    numba names a kernel's cache files by the qualified name, so every specialisation of one
    closure shares one cache index. Two processes that save two of them at once (parallel
    precompile groups, Dask workers on a cold cache) read that index, each pick the same free data
    file and write it back: one entry is lost, or a key is left pointing at the other kernel's
    data. A name of its own gives each specialisation its own index and data files."""
    func.__qualname__ = f'{func.__qualname__}_{"orifice" if orifice else "linear"}{"_friction" if friction else ""}'
    return func


@_inline
def _phi(r: float, b: float, r_lam: float, inv: float, slope: float) -> float:
    """ISO 6358 flow function (module notes) with ``inv = 1/(1-b)`` and the laminar ``slope``,
    written with selects only (every candidate finite), so loops over plants vectorise."""
    q = max((r - b) * inv, 0.0)
    mid = math.sqrt(max(1.0 - q * q, 0.0))
    lam = slope * (1.0 - r)
    return 1.0 if r <= b else (mid if r <= r_lam else lam)


@_inline
def _edge(p1: float, p2: float, b: float, r_lam: float, inv: float, slope: float) -> float:
    """Mass flow per unit conductance from ``p1`` to ``p2`` (negative if ``p2 > p1``):
    :math:`p_{hi} \\varphi(p_{lo}/p_{hi})` with the sign of :math:`p_1 - p_2`."""
    hi = max(p1, p2)
    r = min(p1, p2) / hi if hi > 0.0 else 1.0
    val = 1.0 * hi * _phi(r, b, r_lam, inv, slope)
    return (val if p1 > 0.0 else 0.0) if p1 >= p2 else -val


@_jit
def _laminar_slope(b: float, r_lam: float, inv: float) -> float:
    q = (r_lam - b) * inv
    return math.sqrt(1.0 - q * q) / (1.0 - r_lam)


@_jit
def flow_function(r: float, b: float, r_lam: float) -> float:
    """ISO 6358 flow function phi(r) of the downstream/upstream pressure ratio ``r`` in [0, 1]."""
    inv = 1.0 / (1.0 - b)
    return _phi(r, b, r_lam, inv, _laminar_slope(b, r_lam, inv))


@_jit
def orifice_flow(c_rho: float, p1: float, p2: float, b: float, r_lam: float) -> float:
    """Mass flow (kg/s) from ``p1`` to ``p2`` through conductance ``c_rho = C*rho_0``; negative if p2 > p1."""
    inv = 1.0 / (1.0 - b)
    return c_rho * _edge(p1, p2, b, r_lam, inv, _laminar_slope(b, r_lam, inv))


@_inline
def param_rows(c: np.ndarray):  # noqa: ANN201 - a numba tuple of N_PARAMS rows
    """The rows of a parameter table ``c`` (N_PARAMS, L), one 1-D array over plants each (indexed
    from 0 in the lane loop: 2-D indexing there defeats LLVM's vectoriser)."""
    return (c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11],
            c[12], c[13], c[14], c[15], c[16], c[17], c[18], c[19], c[20], c[21], c[22], c[23], c[24])


@_inline
def params_at(r, i: int):  # noqa: ANN001, ANN201 - numba tuples
    """Plant ``i``'s packed parameters, a tuple indexed by the ``I_*`` constants, from :func:`param_rows`."""
    return (r[0][i], r[1][i], r[2][i], r[3][i], r[4][i], r[5][i], r[6][i], r[7][i], r[8][i], r[9][i], r[10][i],
            r[11][i], r[12][i], r[13][i], r[14][i], r[15][i], r[16][i], r[17][i], r[18][i], r[19][i], r[20][i],
            r[21][i], r[22][i], r[23][i], r[24][i])


@_inline
def _breakaway(q) -> float:  # noqa: ANN001 - q: params_at's tuple
    """The largest force friction holds at rest: :math:`F_s`, or :math:`F_c` without a Stribeck peak."""
    return q[I_FS] if q[I_FS] > 0.0 else q[I_FC]


@_inline
def _friction(v: float, fa: float, q, friction: bool) -> float:  # noqa: ANN001 - q: params_at's tuple
    """Eq 9's friction force at velocity ``v`` and applied force ``fa`` (module notes); with
    ``friction`` false only the viscous term (a compile-time constant in the lane kernels; with it
    the Coulomb/Stribeck terms and the model are selected per plant, so a plant without them gets
    :math:`f v` exactly, and a smooth one today's expression)."""
    fc, fs = q[I_FC], q[I_FS]
    ff = q[I_F] * v
    if friction:
        z = v / q[I_VS]
        peak = (fs - fc) * math.exp(-z * z)
        sgn = math.tanh(v / q[I_VREG])
        ffc = ff + fc * sgn
        smooth = (ffc + peak * sgn) if fs > 0.0 else ffc
        eta = q[I_STICK]
        sign = 1.0 if v > 0.0 else -1.0
        slide = ff + sign * ((fc + peak) if fs > 0.0 else fc)
        brk = _breakaway(q)
        held = min(max(fa, -brk), brk)
        stick = held if abs(v) < eta else slide
        coulomb = stick if eta > 0.0 else smooth
        ff = coulomb if (fc > 0.0 or fs > 0.0) else ff
    return ff


@_inline
def _flows(uv: float, pa: float, pb: float, q, orifice: bool) -> tuple[float, float]:  # noqa: ANN001
    """Mass flows into chambers a and b (eqs 10-11, or the orifice valve of the module notes)."""
    ps, pe = q[I_PS], q[I_PATM]
    if orifice:
        b, rl, inv, slope, g, leak = q[I_B], q[I_RLAM], q[I_INV_B], q[I_LAM_SLOPE], q[I_CRHO], q[I_LEAK]
        x = min(max(uv * q[I_INV_UMAX], -1.0), 1.0)
        xp = max(x, 0.0)
        xn = max(-x, 0.0)
        ma = g * (xp + leak) * _edge(ps, pa, b, rl, inv, slope) - g * (xn + leak) * _edge(pa, pe, b, rl, inv, slope)
        mb = g * (xn + leak) * _edge(ps, pb, b, rl, inv, slope) - g * (xp + leak) * _edge(pb, pe, b, rl, inv, slope)
        return ma, mb
    m0 = q[I_K] * uv
    m1 = -m0
    ma = 0.0 if ((m0 > 0.0 and pa >= ps) or (m0 < 0.0 and pa <= pe)) else m0
    mb = 0.0 if ((m1 > 0.0 and pb >= ps) or (m1 < 0.0 and pb <= pe)) else m1
    return ma, mb


@_inline
def _rhs(s, u: float, fl: float, q, orifice: bool, friction: bool):  # noqa: ANN001, ANN202 - numba tuples
    """The right-hand side (eqs 1-11) at state ``s = (y, v, P_a, P_b, u_v)``: the one definition."""
    y, v, pa, pb, uv = s
    a, half = q[I_A], q[I_HALF]
    yc = min(max(y, -half), half)
    va = q[I_V0] + a * yc
    vb = q[I_V0] - a * yc
    ma, mb = _flows(uv, pa, pb, q, orifice)
    n, rt = q[I_N], q[I_RT]
    dpa = n * (rt * ma - pa * a * v) / va
    dpb = n * (rt * mb + pb * a * v) / vb
    fa = a * (pa - pb) - fl
    force = fa - _friction(v, fa, q, friction)
    stop = (y >= half and v >= 0.0 and force > 0.0) or (y <= -half and v <= 0.0 and force < 0.0)
    force = 0.0 if stop else force          # resting against a stop: the stop takes the load
    return v, force * q[I_INV_M], dpa, dpb, (u - uv) * q[I_INV_TAU]


@_inline
def _axpy(s, c: float, k):  # noqa: ANN001, ANN202 - numba tuples
    return s[0] + c * k[0], s[1] + c * k[1], s[2] + c * k[2], s[3] + c * k[3], s[4] + c * k[4]


@_inline
def rk4_substep(s, u: float, fl: float, h: float, q, orifice: bool, friction: bool):  # noqa: ANN001, ANN201
    """One RK4 sub-step of length ``h`` from state ``s`` with ``u`` and ``fl`` held, then the piston
    projected onto the stroke (inelastic end stops) and, with the stick/slip model, stopped if it
    came to rest (module notes): the one integrator step of every plant."""
    k1 = _rhs(s, u, fl, q, orifice, friction)
    k2 = _rhs(_axpy(s, 0.5 * h, k1), u, fl, q, orifice, friction)
    k3 = _rhs(_axpy(s, 0.5 * h, k2), u, fl, q, orifice, friction)
    k4 = _rhs(_axpy(s, h, k3), u, fl, q, orifice, friction)
    w = h / 6.0
    y = s[0] + w * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
    v = s[1] + w * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
    pa = s[2] + w * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
    pb = s[3] + w * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
    uv = s[4] + w * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
    half = q[I_HALF]
    over = y > half
    under = y < -half
    v = min(v, 0.0) if over else (max(v, 0.0) if under else v)
    if friction:
        eta = q[I_STICK]
        held = abs(q[I_A] * (pa - pb) - fl) <= _breakaway(q)
        rest = eta > 0.0 and (q[I_FC] > 0.0 or q[I_FS] > 0.0) and held and (abs(v) < eta or v * s[1] < 0.0)
        v = 0.0 if rest else v
    return (half if over else (-half if under else y)), v, pa, pb, uv


@_inline
def hold_command(u: float, uv: float, q) -> tuple[float, float]:  # noqa: ANN001 - q: params_at's tuple
    """The command saturated to :math:`\\pm u_{max}` and held for the period, and the valve state
    at its start (the command itself when the valve has no lag)."""
    u = min(max(u, -q[I_UMAX]), q[I_UMAX])
    return u, (u if q[I_INV_TAU] == 0.0 else uv)


@_inline
def _vector_params(p: np.ndarray):  # noqa: ANN202
    return params_at(param_rows(p.reshape((N_PARAMS, 1))), 0)


@_inline
def _has_friction(p: np.ndarray) -> bool:
    return p[I_FC] > 0.0 or p[I_FS] > 0.0


@_jit
def derivative(x: np.ndarray, u: float, fl: float, p: np.ndarray) -> np.ndarray:
    """Right-hand side ``dx/dt`` at state ``x`` for valve command ``u`` (already saturated) and load ``fl``."""
    d = _rhs((x[0], x[1], x[2], x[3], x[4]), u, fl, _vector_params(p), p[I_VALVE] != 0.0, _has_friction(p))
    out = np.empty(N_STATES)
    for i in range(N_STATES):
        out[i] = d[i]
    return out


@_jit
def advance(x: np.ndarray, u: float, fl: float, dt: float, nsub: int, p: np.ndarray) -> None:
    """Advance ``x`` in place by ``dt`` with ``nsub`` RK4 sub-steps (:func:`rk4_substep`), ``u``
    and ``fl`` held (ZOH, :func:`hold_command`)."""
    q = _vector_params(p)
    orifice, friction = p[I_VALVE] != 0.0, _has_friction(p)
    u, uv = hold_command(u, x[4], q)
    s = (x[0], x[1], x[2], x[3], uv)
    h = dt / nsub
    for _ in range(nsub):
        s = rk4_substep(s, u, fl, h, q, orifice, friction)
    x[0], x[1], x[2], x[3], x[4] = s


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
    p[I_INV_B] = 1.0 / (1.0 - params.critical_pressure_ratio)
    p[I_LAM_SLOPE] = _laminar_slope(params.critical_pressure_ratio, params.laminar_pressure_ratio, p[I_INV_B])
    p[I_INV_UMAX] = 1.0 / params.valve_limit
    p[I_STICK] = params.stick_velocity if params.friction_model == 'stick' else 0.0
    return p
