"""Many plants at once: the batch kernels of :mod:`.model` (eqs 1-11, the same arithmetic).

Plants are laid out in *lanes*: the state of chunk ``c`` is a row of ``(N_STATES, lanes)`` arrays,
so the inner loop over plants has no branches (selects only) and LLVM vectorises it. The results
are bit-identical to :func:`.model.advance` plant by plant (a test checks). Plants the lane kernel
does not cover (valve lag, friction models with state) go through :func:`advance_batch` row by
row, in parallel threads.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .model import (
    I_A,
    I_B,
    I_CRHO,
    I_F,
    I_FC,
    I_FS,
    I_HALF,
    I_INV_M,
    I_INV_TAU,
    I_K,
    I_LEAK,
    I_N,
    I_PATM,
    I_PS,
    I_RLAM,
    I_RT,
    I_UMAX,
    I_V0,
    I_VALVE,
    I_VREG,
    I_VS,
    N_PARAMS,
    _inline,
    _jit,
    advance,
)

__all__ = ['lanes_supported', 'lane_chunks', 'to_lanes', 'from_lanes', 'lane_table', 'advance_chunks', 'advance_lanes',
           'advance_batch']


@_inline
def _flow_lanes(p1: float, p2: float, b: float, r_lam: float, inv: float, slope: float) -> float:
    """``orifice_flow(1.0, p1, p2, b, r_lam)`` written with selects only, so loops over plants vectorise.

    Same operations in the same order as :func:`orifice_flow`, so the result is bit-identical:
    ``hi``/``lo`` are exactly ``p1``/``p2`` or ``p2``/``p1``, and the candidates that are not
    selected are clamped so they stay finite. ``inv = 1/(1-b)``, ``slope`` = the laminar slope.
    """
    hi = max(p1, p2)
    r = min(p1, p2) / hi if hi > 0.0 else 1.0
    q = max((r - b) * inv, 0.0)
    mid = math.sqrt(max(1.0 - q * q, 0.0))
    lam = slope * (1.0 - r)
    val = 1.0 * hi * (1.0 if r <= b else (mid if r <= r_lam else lam))
    return (val if p1 > 0.0 else 0.0) if p1 >= p2 else -val


@_inline
def _rhs_lanes(y: float, v: float, pa: float, pb: float, uv: float, u: float, fl: float, orifice: bool,
               a: float, half: float, v0: float, ps: float, pe: float, k: float, n: float, rt: float,
               ff: float, inv_tau: float, inv_m: float, inv_umax: float, leak: float, g: float, b: float, rl: float,
               inv: float, slope: float) -> tuple[float, float, float, float, float]:
    """:func:`_rhs` branch-free on scalars (rows of :func:`lane_table`), with the friction force
    ``ff`` at this ``v`` (:func:`_friction_lanes`)."""
    yc = min(max(y, -half), half)
    va = v0 + a * yc
    vb = v0 - a * yc
    if orifice:                 # loop-invariant: LLVM unswitches it out of the plant loop
        x = min(max(uv * inv_umax, -1.0), 1.0)
        xp = max(x, 0.0)
        xn = max(-x, 0.0)
        ma = g * (xp + leak) * _flow_lanes(ps, pa, b, rl, inv, slope) - g * (xn + leak) * _flow_lanes(pa, pe, b, rl, inv, slope)
        mb = g * (xn + leak) * _flow_lanes(ps, pb, b, rl, inv, slope) - g * (xp + leak) * _flow_lanes(pb, pe, b, rl, inv, slope)
    else:
        m0 = k * uv
        m1 = -m0
        ma = 0.0 if ((m0 > 0.0 and pa >= ps) or (m0 < 0.0 and pa <= pe)) else m0
        mb = 0.0 if ((m1 > 0.0 and pb >= ps) or (m1 < 0.0 and pb <= pe)) else m1
    dpa = n * (rt * ma - pa * a * v) / va
    dpb = n * (rt * mb + pb * a * v) / vb
    force = a * (pa - pb) - fl - ff
    stop = (y >= half and v >= 0.0 and force > 0.0) or (y <= -half and v <= 0.0 and force < 0.0)
    force = 0.0 if stop else force
    return v, force * inv_m, dpa, dpb, (u - uv) * inv_tau


@_inline
def _friction_lanes(v: float, f: float, fc: float, fs: float, vst: float, vreg: float, friction: bool) -> float:
    """The friction force of :func:`_rhs`: viscous, and with ``friction`` (a compile-time constant)
    Coulomb/Stribeck too, selected per plant with :func:`_rhs`'s operations in their order
    (``tanh`` and ``exp`` are calls, so that loop does not vectorise)."""
    ff = f * v
    if friction:
        sgn = math.tanh(v / vreg)
        ffc = ff + fc * sgn
        q = v / vst
        ffs = ffc + (fs - fc) * math.exp(-q * q) * sgn
        ff = (ffs if fs > 0.0 else ffc) if (fc > 0.0 or fs > 0.0) else ff
    return ff


def _lanes_kernel(orifice: bool):  # noqa: ANN202 - returns a numba dispatcher
    """The plant-lane integrator for one valve model (a compile-time constant, so each kernel is one
    straight-line loop body that LLVM vectorises)."""
    @_jit
    def lanes(ys: np.ndarray, vs: np.ndarray, pas: np.ndarray, pbs: np.ndarray, uvs: np.ndarray,
              us: np.ndarray, fls: np.ndarray, dt: float, nsub: int, c: np.ndarray) -> None:
        _lanes_body(ys, vs, pas, pbs, uvs, us, fls, dt, nsub, orifice, False, c)
    return lanes


@_inline
def _lanes_body(ys: np.ndarray, vs: np.ndarray, pas: np.ndarray, pbs: np.ndarray, uvs: np.ndarray,
                us: np.ndarray, fls: np.ndarray, dt: float, nsub: int, orifice: bool, friction: bool,
                c: np.ndarray) -> None:
    # Plants as lanes: every array is one contiguous 1-D row over plants indexed from 0 (2-D
    # indexing or an offset range defeats LLVM's vectoriser), so the plant loop runs in SIMD.
    h = dt / nsub
    s = h / 6.0
    ca, chalf, cv0, cps, cpe, ck, cn = c[I_A], c[I_HALF], c[I_V0], c[I_PS], c[I_PATM], c[I_K], c[I_N]
    crt, cf, cinv_tau, cinv_m, cleak = c[I_RT], c[I_F], c[I_INV_TAU], c[I_INV_M], c[I_LEAK]
    cg, cb, crl = c[I_CRHO], c[I_B], c[I_RLAM]
    cinv, cslope, cinv_umax = c[N_PARAMS], c[N_PARAMS + 1], c[N_PARAMS + 2]
    cfc, cfs, cvst, cvreg = c[I_FC], c[I_FS], c[I_VS], c[I_VREG]
    for i in range(ys.shape[0]):   # saturate the command (in place); no valve lag: valve = command
        u = min(max(us[i], -c[I_UMAX, i]), c[I_UMAX, i])
        us[i] = u
        if cinv_tau[i] == 0.0:
            uvs[i] = u
    for _ in range(nsub):
        for i in range(ys.shape[0]):
            u, fl = us[i], fls[i]
            y, v, pa, pb, uv = ys[i], vs[i], pas[i], pbs[i], uvs[i]
            a, half, v0, ps, pe, k, n, rt = ca[i], chalf[i], cv0[i], cps[i], cpe[i], ck[i], cn[i], crt[i]
            f, inv_tau, inv_m, inv_umax = cf[i], cinv_tau[i], cinv_m[i], cinv_umax[i]
            leak, g, b, rl = cleak[i], cg[i], cb[i], crl[i]
            inv, slope = cinv[i], cslope[i]
            fc, fs, vst, vreg = cfc[i], cfs[i], cvst[i], cvreg[i]
            ff = _friction_lanes(v, f, fc, fs, vst, vreg, friction)
            k1 = _rhs_lanes(y, v, pa, pb, uv, u, fl, orifice,
                            a, half, v0, ps, pe, k, n, rt, ff, inv_tau, inv_m, inv_umax, leak, g, b, rl, inv, slope)
            v2 = v + 0.5 * h * k1[1]
            ff = _friction_lanes(v2, f, fc, fs, vst, vreg, friction)
            k2 = _rhs_lanes(y + 0.5 * h * k1[0], v2, pa + 0.5 * h * k1[2],
                            pb + 0.5 * h * k1[3], uv + 0.5 * h * k1[4], u, fl, orifice,
                            a, half, v0, ps, pe, k, n, rt, ff, inv_tau, inv_m, inv_umax, leak, g, b, rl, inv, slope)
            v3 = v + 0.5 * h * k2[1]
            ff = _friction_lanes(v3, f, fc, fs, vst, vreg, friction)
            k3 = _rhs_lanes(y + 0.5 * h * k2[0], v3, pa + 0.5 * h * k2[2],
                            pb + 0.5 * h * k2[3], uv + 0.5 * h * k2[4], u, fl, orifice,
                            a, half, v0, ps, pe, k, n, rt, ff, inv_tau, inv_m, inv_umax, leak, g, b, rl, inv, slope)
            v4 = v + h * k3[1]
            ff = _friction_lanes(v4, f, fc, fs, vst, vreg, friction)
            k4 = _rhs_lanes(y + h * k3[0], v4, pa + h * k3[2], pb + h * k3[3],
                            uv + h * k3[4], u, fl, orifice,
                            a, half, v0, ps, pe, k, n, rt, ff, inv_tau, inv_m, inv_umax, leak, g, b, rl, inv, slope)
            y += s * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
            v += s * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
            pa += s * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
            pb += s * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
            uv += s * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
            over = y > half
            under = y < -half
            v = min(v, 0.0) if over else (max(v, 0.0) if under else v)
            ys[i] = half if over else (-half if under else y)
            vs[i] = v
            pas[i] = pa
            pbs[i] = pb
            uvs[i] = uv


@numba.njit(cache=True, nogil=True, parallel=True, error_model='numpy')
def _advance_rows(xs: np.ndarray, us: np.ndarray, fls: np.ndarray, dt: float, nsub: int,
                  ps: np.ndarray) -> None:
    for i in numba.prange(xs.shape[0]):
        advance(xs[i], us[i], fls[i], dt, nsub, ps[i])


_lanes_linear = _lanes_kernel(False)


_lanes_orifice = _lanes_kernel(True)


@numba.njit(cache=True, nogil=True, parallel=True, error_model='numpy')
def advance_chunks(xl: np.ndarray, ul: np.ndarray, fl: np.ndarray, dt: float, nsub: int,
                    orifice: bool, cl: np.ndarray) -> None:
    """Advance lane-layout states ``xl`` (chunks x 5 x L) in place with lane-layout commands ``ul``
    (saturated in place) and loads ``fl`` (chunks x L), parameters ``cl`` from :func:`lane_table`."""
    for k in numba.prange(xl.shape[0]):
        if orifice:
            _lanes_orifice(xl[k, 0], xl[k, 1], xl[k, 2], xl[k, 3], xl[k, 4], ul[k], fl[k], dt, nsub, cl[k])
        else:
            _lanes_linear(xl[k, 0], xl[k, 1], xl[k, 2], xl[k, 3], xl[k, 4], ul[k], fl[k], dt, nsub, cl[k])


def lanes_supported(ps: np.ndarray) -> bool:
    """Whether packed parameters ``ps`` (N x N_PARAMS) can run in the SIMD lane kernel: one valve
    model for all plants and no Coulomb/Stribeck friction."""
    valve = ps[:, I_VALVE]
    return bool(np.all(ps[:, I_FC] <= 0.0) and np.all(ps[:, I_FS] <= 0.0) and np.all(valve == valve[0]))


def to_lanes(rows: np.ndarray, chunks: int) -> np.ndarray:
    """Rows (N x k) -> lanes (chunks x k x L), ``L = ceil(N/chunks)``; padding repeats the last row."""
    n = rows.shape[0]
    width = -(-n // chunks)
    padded = np.concatenate([rows, np.repeat(rows[-1:], chunks * width - n, axis=0)])
    return np.ascontiguousarray(padded.reshape(chunks, width, -1).transpose(0, 2, 1))


def from_lanes(lanes: np.ndarray, n: int) -> np.ndarray:
    """Inverse of :func:`to_lanes`: the first ``n`` rows, shape (n x k)."""
    return lanes.transpose(0, 2, 1).reshape(-1, lanes.shape[1])[:n].copy()


def lane_table(ps: np.ndarray, chunks: int) -> np.ndarray:
    """Packed parameters in lane layout plus the orifice reciprocals as rows ``N_PARAMS..+2``:
    ``1/(1-b)``, the laminar slope and ``1/u_max``, computed exactly as :func:`flow_function`
    and :func:`_flows` compute them."""
    b, rl = ps[:, I_B], ps[:, I_RLAM]
    inv = 1.0 / (1.0 - b)
    q = (rl - b) * inv
    slope = np.sqrt(1.0 - q * q) / (1.0 - rl)
    return to_lanes(np.column_stack([ps, inv, slope, 1.0 / ps[:, I_UMAX]]), chunks)


def advance_lanes(xl: np.ndarray, us: np.ndarray, fls: np.ndarray, dt: float, nsub: int,
                  cl: np.ndarray, orifice: bool) -> None:
    """Advance lane-layout states ``xl`` (chunks x 5 x L) in place; ``us``, ``fls`` have length N.

    The command is saturated per plant as in :func:`advance`; chunks run in parallel over the cores.
    """
    chunks, _, width = xl.shape
    ul = np.zeros((chunks, width))          # padding lanes: zero command and load
    fl = np.zeros((chunks, width))
    ul.reshape(-1)[:us.shape[0]] = us       # row-major (chunk, lane) order is plant order
    fl.reshape(-1)[:fls.shape[0]] = fls
    advance_chunks(xl, ul, fl, dt, nsub, orifice, cl)


def advance_batch(xs: np.ndarray, us: np.ndarray, fls: np.ndarray, dt: float, nsub: int,
                  ps: np.ndarray) -> None:
    """:func:`advance` for every row of ``xs`` (N x 5) with per-plant inputs and parameters (N x N_PARAMS).

    When :func:`lanes_supported`, the plants run as structure-of-arrays lanes through a
    branch-free kernel (SIMD over plants, one chunk per core); otherwise each row runs the
    scalar kernel in parallel. Both give every row bit for bit what :func:`advance` gives the
    single plant. :class:`~pneuservo_sim.plant.BatchPlant` keeps the lane layout between steps.
    """
    if not lanes_supported(ps):
        _advance_rows(xs, np.asarray(us, dtype=float), np.asarray(fls, dtype=float), dt, nsub, ps)
        return
    chunks = lane_chunks(len(xs))
    xl = to_lanes(xs, chunks)
    advance_lanes(xl, np.asarray(us, dtype=float), fls, dt, nsub, lane_table(ps, chunks), bool(ps[0, I_VALVE]))
    xs[:] = from_lanes(xl, len(xs))


def lane_chunks(n: int) -> int:
    """Chunks for ``n`` plants: one per numba thread, at most one per 64 plants."""
    return max(1, min(numba.get_num_threads(), n // 64))
