"""Exact step responses of whole families of linear closed loops (zero-order hold is exact for a step)."""
from __future__ import annotations

import control
import numpy as np
import scipy.signal
from pneuservo_sim.analysis.metrics import load_figures

from .freq import PlantSet

__all__ = ['STEADY_ERROR_FLOOR_M', 'step_family', 'closed_loop_matrices', 'filter_family', 'load_closed_loop_matrices',
           'load_step_family', 'expm_batch', 'recovery_times']


#: The accuracy of the exact final value of a load step, m. It is :math:`-C A^{-1} B F` by an LU
#: solve, whose error is about :math:`n \epsilon \kappa(A) |y|` (Higham, "Accuracy and Stability of
#: Numerical Algorithms", 2nd ed., Thm 9.4 and sec. 1.6). For these loops (n <= 9, condition
#: numbers up to ~1e8, 100 N over an air spring of ~1e5 N/m) that is below 1e-13 m, and the noise
#: measured on two CPUs was 1e-17 to 3e-14 m; 1 nm leaves four orders for worse conditioning.
#: A final value below it is 0 to the accuracy of the computation (a type-1 loop's exact value).
STEADY_ERROR_FLOOR_M = 1e-9

# Pade(13) coefficients and the norm bound theta_13 of Higham (2005), "The scaling and squaring
# method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), Table 2.1
_B13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0, 129060195264000.0,
        10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm_batch(a: np.ndarray) -> np.ndarray:
    r""":math:`e^{A_i}` of a stack of square matrices ``a`` (shape ``(N, n, n)``) at once.

    Scaling and squaring with the [13/13] Pade approximant (Higham 2005): each matrix is scaled by
    :math:`2^{-s_i}` so that :math:`\|A_i\|_1 2^{-s_i} \le \theta_{13}`, then squared back
    :math:`s_i` times. The same algorithm as :func:`scipy.linalg.expm` at its highest degree, in
    batched linear algebra instead of a Python loop over the stack.
    """
    a = np.asarray(a, dtype=float)
    n = a.shape[-1]
    norm = np.abs(a).sum(axis=-2).max(axis=-1)
    s = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / _THETA13))).astype(int)
    x = a / (2.0 ** s)[:, None, None]
    eye = np.broadcast_to(np.eye(n), x.shape)
    x2 = x @ x
    x4 = x2 @ x2
    x6 = x4 @ x2
    b = _B13
    u = x @ (x6 @ (b[13] * x6 + b[11] * x4 + b[9] * x2) + b[7] * x6 + b[5] * x4 + b[3] * x2 + b[1] * eye)
    v = x6 @ (b[12] * x6 + b[10] * x4 + b[8] * x2) + b[6] * x6 + b[4] * x4 + b[2] * x2 + b[0] * eye
    r = np.linalg.solve(v - u, v + u)
    for k in range(int(s.max(initial=0))):
        sel = s > k
        r[sel] = r[sel] @ r[sel]
    return r


def closed_loop_matrices(plants: PlantSet, k: control.StateSpace,
                         f: control.StateSpace | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stacked ``(A, B, C)`` of :math:`y/r = F T_i` for every plant, :math:`T_i = KG_i/(1 + KG_i)`.

    Plant states ``[y, y', y'']`` (companion form of eq 13, K_P in the input gain), then the
    controller states, then the prefilter's (``f=None``: no prefilter)::

        e = r_f - y,  u = C_K x_K + D_K e,  r_f = C_F x_F + D_F r
    """
    n = len(plants)
    ak, bk, ck, dk = (np.asarray(m, dtype=float) for m in (k.A, k.B, k.C, k.D))
    nk = ak.shape[0]
    if f is None:
        af, bf, cf, df = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    else:
        af, bf, cf, df = (np.asarray(m, dtype=float) for m in (f.A, f.B, f.C, f.D))
    nf = af.shape[0]
    nx = 3 + nk + nf
    a = np.zeros((n, nx, nx))
    bg = plants.sensor_gain * plants.b0
    a[:, 0, 1] = a[:, 1, 2] = 1.0
    a[:, 2, 1], a[:, 2, 2] = -plants.a0, -plants.a1
    a[:, 2, 0] = -bg * dk[0, 0]                 # -B_G D_K C_G
    a[:, 2, 3:3 + nk] = bg[:, None] * ck[0][None, :]
    a[:, 3:3 + nk, 0] = -bk[:, 0][None, :]
    a[:, 3:3 + nk, 3:3 + nk] = ak
    b = np.zeros((n, nx, 1))
    if nf:
        a[:, 3 + nk:, 3 + nk:] = af
        a[:, 2, 3 + nk:] = bg[:, None] * (dk[0, 0] * cf[0])[None, :]
        a[:, 3:3 + nk, 3 + nk:] = (bk @ cf)[None]
        b[:, 3 + nk:, 0] = bf[:, 0]
    b[:, 2, 0] = bg * dk[0, 0] * df[0, 0]
    b[:, 3:3 + nk, 0] = bk[:, 0] * df[0, 0]
    c = np.zeros((n, 1, nx))
    c[:, 0, 0] = 1.0
    return a, b, c


def step_family(plants: PlantSet, k: control.StateSpace, f: control.StateSpace | None,
                t_end: float, dt: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """Unit-step responses of :math:`F T_i` for all plants, sampled exactly every ``dt``.

    With :math:`\\exp\\left(\\begin{bmatrix}A & B\\\\0 & 0\\end{bmatrix}dt\\right) =
    \\begin{bmatrix}A_d & B_d\\\\0 & I\\end{bmatrix}` the samples obey :math:`x_{k+1} = A_d x_k + B_d`
    exactly for a constant input. Returns ``(t, y)`` with ``y`` of shape ``(N, len(t))``.
    """
    a, b, _ = closed_loop_matrices(plants, k, f)
    return _zoh_steps(a, b, t_end, dt)


_BLOCK = 64          # samples per block of _zoh_steps


def _zoh_steps(a: np.ndarray, b: np.ndarray, t_end: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    r"""Exact samples of the first state of :math:`\dot x = A_i x + B_i` from rest (a unit step).

    With :math:`x_{k+1} = A_d x_k + b_d`, the samples of a block of :math:`m` periods follow from
    its first state: :math:`y_{k+j} = r_j x_k + q_j`, :math:`r_j = e_1^T A_d^j`,
    :math:`q_j = \sum_{i<j} r_i b_d` (:math:`j = 1..m`), and :math:`x_{k+m} = A_d^m x_k + s_m`.
    That is the recursion's value to rounding, with ``nx`` times fewer operations per sample and
    one batched product per block instead of one per sample.
    """
    n, nx, _ = a.shape
    m = np.zeros((n, nx + 1, nx + 1))
    m[:, :nx, :nx] = a * dt
    m[:, :nx, nx:] = b * dt
    e = expm_batch(m)
    ad, bd = e[:, :nx, :nx], e[:, :nx, nx]
    steps = int(round(t_end / dt))
    blk = max(1, min(_BLOCK, steps))
    r = np.empty((n, blk, nx))            # r[:, j-1] = e_1^T A_d^j
    q = np.empty((n, blk))                # q[:, j-1] = first state after j periods from rest
    pm = ad.copy()                        # A_d^j
    sm = bd.copy()                        # x after j periods from rest: sum_{i<j} A_d^i b_d
    for j in range(blk):
        r[:, j] = pm[:, 0, :]
        q[:, j] = sm[:, 0]
        if j + 1 < blk:
            sm = np.einsum('nij,nj->ni', ad, sm) + bd
            pm = pm @ ad
    y = np.empty((n, steps + 1))
    y[:, 0] = 0.0
    x = np.zeros((n, nx))
    for k in range(0, steps, blk):
        c = min(blk, steps - k)
        y[:, k + 1:k + 1 + c] = np.einsum('njx,nx->nj', r[:, :c], x) + q[:, :c]
        if k + blk < steps:
            x = np.einsum('nij,nj->ni', pm, x) + sm
    return np.arange(steps + 1) * dt, y


def filter_family(num: np.ndarray, den: np.ndarray, y: np.ndarray, dt: float) -> np.ndarray:
    """Apply :math:`F(s)` = ``num/den`` to sampled signals ``y`` (rows) by Tustin: second-order
    accurate for smooth inputs, used inside the prefilter fit; verification uses :func:`step_family`."""
    bz, az = scipy.signal.bilinear(num, den, fs=1.0 / dt)
    return scipy.signal.lfilter(bz, az, y, axis=-1)


def load_closed_loop_matrices(plants: PlantSet, k: control.StateSpace) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Stacked ``(A, B, C)`` from a load force :math:`F_L` (N) to the piston position (m) with the
    reference at rest, :math:`y = -G_d F_L/(1 + K K_P G_p)` for every plant.

    Plant states :math:`[y, \dot y, z]` with :math:`z = \ddot y + F_L/M` (so that the force enters
    without a derivative): :math:`\dot y = x_2`, :math:`\dot x_2 = z - F_L/M`,
    :math:`\dot z = -a_0 x_2 - a_1 z + a_1 F_L/M + b_0 u`; then K's states, driven by
    :math:`e = -K_P y`. Equivalent to :math:`M\ddot y + f\dot y + k_{air} y = A\Delta P - F_L`
    with :math:`A\Delta P` driven by the valve (eq 13-14, G_d as derived in
    :mod:`pneuservo_sim.linear`).
    """
    n = len(plants)
    ak, bk, ck, dk = (np.asarray(m, dtype=float) for m in (k.A, k.B, k.C, k.D))
    nk = ak.shape[0]
    nx = 3 + nk
    kp = plants.sensor_gain
    inv_m = np.array([1.0 / p.load_mass for p in plants.params])
    a = np.zeros((n, nx, nx))
    a[:, 0, 1] = 1.0
    a[:, 1, 2] = 1.0
    a[:, 2, 1], a[:, 2, 2] = -plants.a0, -plants.a1
    a[:, 2, 0] = -plants.b0 * dk[0, 0] * kp          # u = C_K x_K + D_K (-K_P y)
    a[:, 2, 3:] = plants.b0[:, None] * ck[0][None, :]
    a[:, 3:, 0] = -kp * bk[:, 0][None, :]
    a[:, 3:, 3:] = ak
    b = np.zeros((n, nx, 1))
    b[:, 1, 0] = -inv_m
    b[:, 2, 0] = plants.a1 * inv_m
    c = np.zeros((n, 1, nx))
    c[:, 0, 0] = 1.0
    return a, b, c


def load_step_family(plants: PlantSet, k: control.StateSpace, force: float, t_end: float,
                     dt: float = 1e-3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position (m) after a load-force step of ``force`` N at t = 0, every plant, exact samples.

    Returns ``(t, y, y_final)``: samples of shape ``(N, len(t))`` and the exact final value of
    each loop, :math:`-C A^{-1} B F` (0 when the loop rejects a constant load; ``nan`` if a
    loop has a pole at the origin).
    """
    a, b, c = load_closed_loop_matrices(plants, k)
    t, y = _zoh_steps(a, b * force, t_end, dt)
    return t, y, _final_values(a, b, c, force)


def _final_values(a: np.ndarray, b: np.ndarray, c: np.ndarray, force: float) -> np.ndarray:
    """:math:`-C_i A_i^{-1} B_i F` per loop, one batched solve (each matrix solved alone, as
    :func:`numpy.linalg.solve` does); ``nan`` for a singular :math:`A_i` (a pole at the origin)."""
    try:
        return -force * (c @ np.linalg.solve(a, b))[:, 0, 0]
    except np.linalg.LinAlgError:         # some A_i singular: those alone get nan
        final = np.full(a.shape[0], np.nan)
        for i in range(a.shape[0]):
            try:
                final[i] = -force * float((c[i] @ np.linalg.solve(a[i], b[i]))[0, 0])
            except np.linalg.LinAlgError:
                pass
        return final


def recovery_times(t: np.ndarray, y: np.ndarray, final: np.ndarray, band: float) -> np.ndarray:
    """Per row of ``y``: the time from which ``|y|`` stays within ``band`` (0 if it never leaves
    it; :func:`pneuservo_sim.analysis.metrics.load_figures`); ``inf`` if it is still outside at the
    last sample or its exact ``final`` value is not 0."""
    rec = load_figures(t, y, band).recovery_s
    bad = ~(np.abs(np.nan_to_num(final, nan=np.inf)) <= STEADY_ERROR_FLOOR_M)
    return np.where(bad, np.inf, rec)
