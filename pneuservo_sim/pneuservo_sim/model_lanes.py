"""Many plants at once: :mod:`.model`'s one sub-step (:func:`~.model.rk4_substep`) in SIMD lanes.

Plants are laid out in *lanes*: the state of chunk ``c`` is a row of ``(N_STATES, lanes)`` arrays,
so the inner loop over plants has no branches (selects only) and LLVM vectorises it. The results
are bit-identical to :func:`.model.advance` plant by plant (a test checks). Plants the lane kernel
does not cover (valve lag, friction models with state) go through :func:`advance_batch` row by
row, in parallel threads.
"""
from __future__ import annotations

import numba
import numpy as np

from .model import (
    I_FC,
    I_FS,
    I_VALVE,
    _inline,
    _jit,
    advance,
    hold_command,
    own_name,
    param_rows,
    params_at,
    rk4_substep,
)

__all__ = ['lanes_supported', 'lane_chunks', 'to_lanes', 'from_lanes', 'lane_table', 'advance_chunks', 'advance_lanes',
           'advance_batch']


def _lanes_kernel(orifice: bool):  # noqa: ANN202 - returns a numba dispatcher
    """The plant-lane integrator for one valve model (a compile-time constant, so each kernel is one
    straight-line loop body that LLVM vectorises)."""
    def lanes(ys: np.ndarray, vs: np.ndarray, pas: np.ndarray, pbs: np.ndarray, uvs: np.ndarray,
              us: np.ndarray, fls: np.ndarray, dt: float, nsub: int, c: np.ndarray) -> None:
        _lanes_body((ys, vs, pas, pbs, uvs), us, fls, dt, nsub, orifice, False, c)
    return _jit(own_name(lanes, orifice, False))


@_inline
def _lanes_body(xs, us: np.ndarray, fls: np.ndarray, dt: float, nsub: int, orifice: bool,  # noqa: ANN001
                friction: bool, c: np.ndarray) -> None:
    """:func:`~.model.advance` for every lane: states ``xs`` (five rows over plants), commands
    ``us`` (saturated in place), loads ``fls``, parameters ``c`` (:func:`lane_table`, one chunk).

    Every array is one contiguous 1-D row over plants indexed from 0, so the plant loop, the body
    of :func:`~.model.rk4_substep`, runs in SIMD lanes."""
    ys, vs, pas, pbs, uvs = xs
    rows = param_rows(c)
    h = dt / nsub
    for i in range(ys.shape[0]):
        q = params_at(rows, i)
        us[i], uvs[i] = hold_command(us[i], uvs[i], q)
    for _ in range(nsub):
        for i in range(ys.shape[0]):
            s = rk4_substep((ys[i], vs[i], pas[i], pbs[i], uvs[i]), us[i], fls[i], h, params_at(rows, i), orifice,
                            friction)
            ys[i], vs[i], pas[i], pbs[i], uvs[i] = s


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
    """Packed parameters (N x N_PARAMS) in lane layout (chunks x N_PARAMS x L)."""
    return to_lanes(ps, chunks)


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
