r"""The linear two-loop closed loops of a whole plant set: position and load-pressure feedback.

Plant (linear valve, mid-stroke; :mod:`pneuservo_sim.linear`), per plant :math:`i`, with
:math:`k_q = 2nRTK/V_o` (Pa/(V s)) and :math:`k_c = 2nP_iA/V_o` (Pa/m):

.. math::
    \dot y = v, \quad M\dot v = A P_L - f v - F_L, \quad \dot P_L = k_q u - k_c v,

so :math:`y = G_y u` with :math:`G_y = A k_q / (s(Ms^2 + fs + Ak_c))` (eq 13) and
:math:`P_L = G_p u` with :math:`G_p = k_q(Ms + f)/(Ms^2 + fs + Ak_c)`. The transducers measure
:math:`P_L` through a first-order lag :math:`S = \omega_s/(s + \omega_s)` and a gain error
:math:`\gamma`; the law is

.. math:: u = K(F K_P r - K_P y) - H \gamma S P_L .

Loop-breaking points: at the valve-command input of the position path (pressure loop closed),
:math:`L_y = K K_P G_y/(1 + \gamma H S G_p)`; at the pressure measurement (position loop closed),
:math:`L_p = \gamma H S G_p/(1 + K K_P G_y)`. Both are the return ratios of one loop with the other
closed; their margins (:func:`pneuservo_design.freq.margins`) are the classical cascade margins.
Time responses are exact samples of the state-space loop (:func:`pneuservo_design.timeresp`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pneuservo_sim.analysis.metrics import step_metrics_rows
from pneuservo_sim.loop.controller_file import ControllerSpec, TransferFunctionSpec
from pneuservo_sim.loop.law import residualize_fast_poles
from pneuservo_sim.lti import controller_canonical
from pneuservo_sim.params import PlantParams

from ..freq import margins, poly_response
from ..specs.bounds import TrackingBounds, check_frequency_bounds, check_time_bounds
from ..specs.pressure_settings import MARGIN_KEYS
from ..timeresp import STEADY_ERROR_FLOOR_M, _zoh_steps, recovery_times

__all__ = ['TwoLoopPlants', 'Blocks', 'closed_loop', 'loop_responses', 'evaluate', 'Evaluation', 'SS', 'phase_margins',
           'Tracking']

SS = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True)
class TwoLoopPlants:
    """Physical coefficients of ``N`` plants (row 0 the nominal where a set has one)."""

    kq: np.ndarray
    kc: np.ndarray
    area: np.ndarray
    mass: np.ndarray
    friction: np.ndarray
    sensor_gain: float
    params: tuple[PlantParams, ...]

    @classmethod
    def from_params(cls, params: Sequence[PlantParams]) -> TwoLoopPlants:
        p = tuple(params)
        kq = np.array([2 * q.polytropic_exponent * q.gas_constant * q.temperature * q.valve_gain / q.volume_mid
                       for q in p])
        kc = np.array([2 * q.polytropic_exponent * q.chamber_pressure * q.piston_area / q.volume_mid for q in p])
        return cls(kq, kc, np.array([q.piston_area for q in p]), np.array([q.load_mass for q in p]),
                   np.array([q.viscous_friction for q in p]), float(p[0].sensor_gain), p)

    def __len__(self) -> int:
        return self.kq.size

    def position_response(self, omega: np.ndarray) -> np.ndarray:
        """:math:`G_{y,i}(j\\omega)`, m/V, shape (N, n)."""
        s = 1j * np.asarray(omega, float)[None, :]
        m, f, a = self.mass[:, None], self.friction[:, None], self.area[:, None]
        return a * self.kq[:, None] / (s * (m * s * s + f * s + a * self.kc[:, None]))

    def pressure_response(self, omega: np.ndarray) -> np.ndarray:
        """:math:`G_{p,i}(j\\omega)`, Pa/V, shape (N, n)."""
        s = 1j * np.asarray(omega, float)[None, :]
        m, f, a = self.mass[:, None], self.friction[:, None], self.area[:, None]
        return self.kq[:, None] * (m * s + f) / (m * s * s + f * s + a * self.kc[:, None])


#: Real poles faster than this (rad/s) are residualised before realisation (as the discrete law
#: residualises those beyond pi/T): an H-infinity K carries one at -1e9 rad/s, whose canonical
#: form has entries up to 1e12 and shifted the sampled step by ~2 ms (measured against the
#: residualised form, which agrees with the single-loop verification to 3e-5 s median).
FAST_POLE_RAD_S = 1.0e6


def _ss(tf: TransferFunctionSpec | None) -> SS:
    """A balanced realisation of ``tf`` with its poles beyond :data:`FAST_POLE_RAD_S` residualised."""
    if tf is None:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.zeros((1, 1))
    import scipy.linalg
    tf = residualize_fast_poles(tf, FAST_POLE_RAD_S)
    if len(tf.den) == 1:            # a static gain (a unit F while a prefilter is fitted)
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[tf.num[-1] / tf.den[0]]])
    a, b, c, d = controller_canonical(tf.num, tf.den)
    if a.size:
        _, (scale, _perm) = scipy.linalg.matrix_balance(a, permute=False, separate=True)
        a, b, c = a * scale[None, :] / scale[:, None], b / scale[:, None], c * scale[None, :]
    return (np.asarray(a, float).reshape(len(tf.den) - 1, -1), np.asarray(b, float).reshape(-1, 1),
            np.asarray(c, float).reshape(1, -1), np.asarray(d, float).reshape(1, 1))


@dataclass(frozen=True)
class Blocks:
    """The law's blocks: K, F and H as transfer functions and state spaces."""

    k: TransferFunctionSpec
    f: TransferFunctionSpec
    h: TransferFunctionSpec | None

    @classmethod
    def from_spec(cls, spec: ControllerSpec, h: TransferFunctionSpec | None = None) -> Blocks:
        return cls(spec.K, spec.F, spec.H if h is None else h)

    def state_spaces(self) -> tuple[SS, SS, SS]:
        return _ss(self.k), _ss(self.f), _ss(self.h)


def closed_loop(plants: TwoLoopPlants, blocks: Blocks, lag_rad_s: float,
                gain_error: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Stacked ``(A, B)`` of the closed loops, inputs ``[r (m), F_L (N)]``, first state the position.

    States ``[y, v, P_L, q, x_H, x_K, x_F]`` with :math:`q` the transducers' lagged load pressure.
    """
    (ak, bk, ck, dk), (af, bf, cf, df), (ah, bh, ch, dh) = blocks.state_spaces()
    nk, nf, nh = ak.shape[0], af.shape[0], ah.shape[0]
    n, kp = len(plants), plants.sensor_gain
    nx = 4 + nh + nk + nf
    ih, ik, i_f = slice(4, 4 + nh), slice(4 + nh, 4 + nh + nk), slice(4 + nh + nk, nx)
    # u = C_K x_K + D_K e - (C_H x_H + D_H g q), e = C_F x_F + D_F K_P r - K_P y
    urow = np.zeros(nx)
    urow[0] = -dk[0, 0] * kp
    urow[3] = -dh[0, 0] * gain_error
    urow[ih] = -ch[0]
    urow[ik] = ck[0]
    urow[i_f] = dk[0, 0] * cf[0]
    ur = dk[0, 0] * df[0, 0] * kp
    a = np.zeros((n, nx, nx))
    b = np.zeros((n, nx, 2))
    a[:, 0, 1] = 1.0
    a[:, 1, 1] = -plants.friction / plants.mass
    a[:, 1, 2] = plants.area / plants.mass
    b[:, 1, 1] = -1.0 / plants.mass
    a[:, 2, :] = plants.kq[:, None] * urow[None, :]
    a[:, 2, 1] -= plants.kc
    b[:, 2, 0] = plants.kq * ur
    a[:, 3, 2], a[:, 3, 3] = lag_rad_s, -lag_rad_s
    a[:, ih, 3] = bh[:, 0] * gain_error
    a[:, ih, ih] = ah
    a[:, ik, ik] = ak
    a[:, ik, 0] = -bk[:, 0] * kp
    a[:, ik, i_f] = bk @ cf
    b[:, ik, 0] = bk[:, 0] * df[0, 0] * kp
    a[:, i_f, i_f] = af
    b[:, i_f, 0] = bf[:, 0] * kp
    return a, b


def loop_responses(plants: TwoLoopPlants, blocks: Blocks, omega: np.ndarray, lag_rad_s: float,
                   gain_error: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """:math:`(L_y, L_p)` of every plant on ``omega`` (module notes), shapes (N, n)."""
    w = np.asarray(omega, float)
    kr = poly_response(blocks.k.num, blocks.k.den, w)[None, :]
    hr = (poly_response(blocks.h.num, blocks.h.den, w) if blocks.h is not None else np.zeros_like(w))[None, :]
    sr = (lag_rad_s / (1j * w + lag_rad_s))[None, :]
    pos = kr * plants.sensor_gain * plants.position_response(w)
    prs = gain_error * hr * sr * plants.pressure_response(w)
    return pos / (1.0 + prs), prs / (1.0 + pos)


def phase_margins(omega: np.ndarray, loop: np.ndarray) -> np.ndarray:
    r"""Per row, the least angular distance of :math:`L(j\omega_c)` from -180 deg over the gain
    crossovers :math:`|L| = 1` (``inf`` without one): :math:`180 - |\angle L|` with the angle in
    (-180, 180]. A pressure loop crosses with phase lead (its H is a high-pass), where
    :func:`~pneuservo_design.freq.margins`' signed :math:`180 + \angle L` would read a loop far from
    -1 as a negative margin."""
    out = np.full(loop.shape[0], np.inf)
    with np.errstate(divide='ignore'):
        d = np.log(np.abs(loop))
    for i in range(loop.shape[0]):
        for j in np.flatnonzero(np.sign(d[i, :-1]) != np.sign(d[i, 1:])):
            f = d[i, j] / (d[i, j] - d[i, j + 1])
            ang = np.angle(loop[i, j]) + f * np.angle(loop[i, j + 1] / loop[i, j])
            ang = (ang + np.pi) % (2 * np.pi) - np.pi
            out[i] = min(out[i], 180.0 - abs(np.degrees(ang)))
    return out


@dataclass(frozen=True)
class Tracking:
    """The tracking bounds a law is checked against (optional in :func:`evaluate`): T_L/T_U in
    frequency and their unit steps ``lower``, ``upper`` on the evaluation's time grid, with the
    design's time tolerance (fractions of the step)."""

    bounds: TrackingBounds
    lower: np.ndarray
    upper: np.ndarray
    tolerance: float


@dataclass(frozen=True)
class Evaluation:
    """Per plant (arrays of length N) and worst case of one law on one plant set."""

    per_plant: dict[str, np.ndarray]
    worst: dict[str, float]

    @property
    def stable(self) -> bool:
        return bool(np.all(self.per_plant['max_pole_real'] < 0))


def evaluate(plants: TwoLoopPlants, blocks: Blocks, omega: np.ndarray, lag_rad_s: float, *, horizon: float,
             dt: float, force_n: float, band_m: float, gain_error: float = 1.0,
             tracking: Tracking | None = None) -> Evaluation:
    r"""Stability, Table 3's step rows, the margins at both loop-breaking points and the load step;
    with ``tracking``, how far :math:`T_{ry} = F L_y/(1 + L_y)` leaves T_L/T_U (dB,
    ``freq_violation_db``) and its step leaves their steps (fractions of the step,
    ``time_violation``), as :func:`pneuservo_design.verify.linear.verify` checks a single loop."""
    a, b = closed_loop(plants, blocks, lag_rad_s, gain_error)
    pole = np.linalg.eigvals(a).real.max(axis=1)
    per: dict[str, np.ndarray] = {'max_pole_real': pole}
    ly, lp = loop_responses(plants, blocks, omega, lag_rad_s, gain_error)
    with np.errstate(divide='ignore'):           # |L_p| = 0 without H
        my, mp = margins(omega, ly), margins(omega, lp, two_sided=True)    # a cascade's L_p: conditionally stable
    per.update(position_gm_db=my.gm_db, position_pm_deg=my.pm_deg, pressure_gm_db=mp.gm_db,
               pressure_pm_deg=phase_margins(omega, lp))
    nan = np.full(len(plants), math.nan)
    if not np.all(pole < 0):
        per.update(rise_time_s=nan, settling_time_s=nan, overshoot_pct=nan, load_peak_m=nan, load_recovery_s=nan,
                   load_steady_error_m=nan)
        if tracking is not None:
            per.update(freq_violation_db=nan, time_violation=nan)
        return Evaluation(per, _worst(per))
    t, y = _zoh_steps(a, b[:, :, :1], horizon, dt)
    if tracking is not None:
        if tracking.lower.shape != t.shape:
            raise ValueError(f'tracking envelopes of {tracking.lower.size} samples: expected {t.size} (horizon '
                             f'{horizon} s at {dt} s)')
        fr = poly_response(blocks.f.num, blocks.f.den, np.asarray(omega, float))[None, :]
        per['freq_violation_db'] = check_frequency_bounds(omega, fr * ly / (1.0 + ly), tracking.bounds).violation
        per['time_violation'] = check_time_bounds(t, y, tracking.lower, tracking.upper, tracking.tolerance).violation
    steps = step_metrics_rows(t, y, 1.0, 0.0)
    per['rise_time_s'] = np.array([m.rise_time_s for m in steps])
    per['settling_time_s'] = np.array([m.settling_time_s for m in steps])
    per['overshoot_pct'] = np.array([m.overshoot_pct for m in steps])
    tl, yl = _zoh_steps(a, b[:, :, 1:] * force_n, horizon, dt)
    final = np.array([-force_n * float(np.linalg.solve(a[i], b[i, :, 1])[0]) for i in range(len(plants))])
    per['load_peak_m'] = np.abs(yl).max(axis=1)
    per['load_recovery_s'] = recovery_times(tl, yl, final, band_m)
    per['load_steady_error_m'] = np.where(np.abs(final) <= STEADY_ERROR_FLOOR_M, 0.0, np.abs(final))
    return Evaluation(per, _worst(per))


def _worst(per: dict[str, np.ndarray]) -> dict[str, float]:
    """Margins (:data:`~.config.MARGIN_KEYS`): the least, NaN ignored; the rest: the largest, NaN
    winning."""
    out = {}
    for key, v in per.items():
        v = np.asarray(v, float)
        if key in MARGIN_KEYS:
            out[key] = math.nan if np.isnan(v).all() else float(np.nanmin(v))
        else:
            out[key] = math.nan if np.isnan(v).any() else float(v.max())
    return out
