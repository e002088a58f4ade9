"""Discretisation (Tustin, optional prewarp) and the discrete two-degree-of-freedom control law.

Loop (see ``config/controllers/paper_small.yaml`` for why K_P sits in the loop)::

    r [m] -> K_P -> F(z) -> r_f [V] -> e = r_f - K_P y_meas -> K(z) -> (-) -> u_unsat -> sat(+/- u_max) -> u [V]
                                                    p_meas [Pa] -> H(z) --'

with the pressure feedback ``H`` only in a controller file that has one (version 2).

Stiff parasitic poles. The paper's prefilters carry poles far beyond the Nyquist frequency
(F_s: -4.9e3 rad/s; F_w: -6e5 rad/s, against pi*f_s = 3.1e3 rad/s at 1 kHz). Tustin maps such a
pole ``p`` to ``z = (1 + pT/2)/(1 - pT/2)``, close to -1 for ``|p| T >> 2`` (F_w: z = -0.9934): a
sign-alternating mode that decays over ~150 samples and puts a 0.3 % ripple on the step response.
Before the transform, real poles faster than ``stiff_factor * pi / T`` are therefore residualised
(singular perturbation): :math:`G(s) = G'(s)/(1 - s/p) \\to G'(s)`, which keeps the DC gain
exactly and changes the response only inside the first sample. ``stiff_factor=None`` disables it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..lti import bilinear, controller_canonical
from .controller_file import ControllerSpec, TransferFunctionSpec
from .errors import DiscretisationError
from .law_kernel import law_step, law_step_batch, pack_law, work_size

__all__ = ['DiscreteSS', 'residualize_fast_poles', 'tustin', 'TwoDofLaw', 'BatchState', 'AUTO_CLAMP_POLE']

# anti_windup='auto' clamps K's state only with a pole this close to the origin (rad/s): integral action
AUTO_CLAMP_POLE = 1e-2


@dataclass(frozen=True)
class DiscreteSS:
    """Discrete state space ``x+ = A x + B e``, ``y = C x + D e`` (SISO), sample time ``dt``."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: float
    dt: float

    @property
    def order(self) -> int:
        return self.a.shape[0]

    def dc_gain(self) -> float:
        """:math:`C (I - A)^{-1} B + D`."""
        if self.order == 0:
            return self.d
        return float(self.c @ np.linalg.solve(np.eye(self.order) - self.a, self.b) + self.d)

    def steady_state(self, e: float) -> np.ndarray:
        """State at rest for constant input ``e``: :math:`(I - A)^{-1} B e`."""
        if self.order == 0:
            return np.zeros(0)
        return np.linalg.solve(np.eye(self.order) - self.a, self.b * e)

    def poles(self) -> np.ndarray:
        return np.linalg.eigvals(self.a) if self.order else np.array([])


def residualize_fast_poles(tf: TransferFunctionSpec, omega_max: float) -> TransferFunctionSpec:
    """Remove real poles with ``|p| > omega_max`` by residualisation, keeping the DC gain.

    Where removing a pole alone would make the transfer function improper, it goes together with
    the fastest real zero beyond ``omega_max``: :math:`(1 - s/z)/(1 - s/p) \\to 1` (a biproper
    H-infinity controller can carry such a far pair, e.g. -8e8 and +2e9 rad/s; Tustin would map
    it to a pole at z = -0.99999995 and a zero next to it, an undamped Nyquist-rate mode). Without
    such a zero the pole is kept.
    """
    poles = list(np.roots(tf.den)) if len(tf.den) > 1 else []
    zeros = list(np.roots(tf.num)) if len(tf.num) > 1 else []
    num_lead, den_lead = tf.num[0], tf.den[0]
    changed = False
    for p in sorted(poles, key=lambda q: -abs(q)):
        if abs(p.imag) > 1e-9 * abs(p) or abs(p) <= omega_max or p.real >= 0:
            continue
        if len(zeros) > len(poles) - 1:   # alone it would leave an improper function
            far = [z for z in zeros if abs(z.imag) <= 1e-9 * abs(z) and abs(z) > omega_max]
            if not far:
                continue
            z = max(far, key=abs)
            zeros.remove(z)
            num_lead = num_lead * (-z.real)   # (s - z) = -z (1 - s/z): the (1 - s/z) factor is dropped
        poles.remove(p)
        den_lead = den_lead * (-p.real)       # (s - p) = -p (1 - s/p): the (1 - s/p) factor is dropped
        changed = True
    if not changed:
        return tf
    num = np.real(num_lead * np.poly(zeros)) if zeros else np.array([np.real(num_lead)])
    den = np.real(den_lead * np.poly(poles)) if poles else np.array([np.real(den_lead)])
    return TransferFunctionSpec(tuple(float(c) for c in num), tuple(float(c) for c in den))


def tustin(tf: TransferFunctionSpec, dt: float, *, prewarp: float | None = None,
           stiff_factor: float | None = 1.0) -> DiscreteSS:
    """Tustin (bilinear) discretisation, :math:`s = \\frac{2}{T}\\frac{z-1}{z+1}`, or with prewarp at
    :math:`\\omega_p`: :math:`s = \\frac{\\omega_p}{\\tan(\\omega_p T/2)}\\frac{z-1}{z+1}`.

    Parameters
    ----------
    tf
        Continuous transfer function (proper).
    dt
        Sample time (s).
    prewarp
        Frequency (rad/s) matched exactly; must be below the Nyquist frequency pi/dt.
    stiff_factor
        Residualise real poles faster than ``stiff_factor * pi / dt`` first (module notes).

    Returns
    -------
    DiscreteSS
        A balanced-scaled realisation with the same DC gain as ``tf``.
    """
    if not (dt > 0 and math.isfinite(dt)):
        raise DiscretisationError(f'dt: expected a finite sample time > 0 s, got {dt!r}')
    nyquist = math.pi / dt
    if prewarp is not None and not (0 < prewarp < nyquist):
        raise DiscretisationError(f'prewarp: {prewarp!r} rad/s must lie in (0, pi/dt = {nyquist:.6g}) rad/s')
    if stiff_factor is not None:
        tf = residualize_fast_poles(tf, stiff_factor * nyquist)
    # Realise in continuous time (balanced), then map the matrices: better conditioned than
    # transforming polynomial coefficients, whose discrete poles crowd around z = 1.
    if len(tf.den) == 1:                    # a static gain (scipy would realise it with a dummy state)
        return DiscreteSS(np.zeros((0, 0)), np.zeros(0), np.zeros(0), float(tf.num[-1] / tf.den[0]), dt)
    # (scipy's controller canonical form, balanced below: the discrete law equals the one python-
    # control's realisation gives to 1e-9 for every committed controller, without loading it)
    import scipy.linalg
    a, b, c, d = controller_canonical(tf.num, tf.den)
    if a.size == 0:
        return DiscreteSS(np.zeros((0, 0)), np.zeros(0), np.zeros(0), float(d[0, 0]), dt)
    _, (scale, _perm) = scipy.linalg.matrix_balance(a, permute=False, separate=True)
    a = a * scale[None, :] / scale[:, None]
    b = b / scale[:, None]
    c = c * scale[None, :]
    # s = (2/T')(z-1)/(z+1) with T' = T (plain) or 2 tan(w T/2)/w (prewarped at w)
    t_eff = dt if prewarp is None else 2.0 * math.tan(prewarp * dt / 2.0) / prewarp
    ad, bd, cd, dd = bilinear(a, b, c, d, t_eff)
    return DiscreteSS(np.ascontiguousarray(ad, dtype=float), np.asarray(bd)[:, 0].copy(), np.asarray(cd)[0].copy(),
                      float(np.asarray(dd)[0, 0]), dt)


class TwoDofLaw:
    """Discrete 2-DOF law: prefilter F on the setpoint, K on the error, saturation, anti-windup.

    Parameters
    ----------
    spec
        Controller file contents (continuous K and F, sensor gain K_P).
    rate
        Control rate (Hz), default 1 kHz.
    valve_limit
        Output saturation ``|u| <= valve_limit`` (V).
    prewarp
        Optional Tustin prewarp frequency (rad/s).
    anti_windup
        ``'clamp'``: while the output saturates, K's state is held whenever updating it would push
        the unsaturated output further out (conditional integration). ``'none'``: no protection.
        ``'auto'`` (default): ``'clamp'`` if K has a pole with ``|p| <= AUTO_CLAMP_POLE`` rad/s
        (integral action, whose state can wind up without bound), else ``'none'``. Freezing the
        whole state of a K whose slowest pole is a bounded lag only delays it. Measured: with the
        paper's K_s and a 0.2 V valve limit, clamping turns a 20 mm step with no overshoot into
        one that runs into the end stop; the same with the committed small design (slow pole
        -0.19 rad/s) against a 300 N load and a 0.1 V limit, which without the clamp settles.
    stiff_factor
        See :func:`tustin`.
    load_kernel
        Load the compiled :meth:`step` now (default), not in the first control period. The Monte
        Carlo kernel runs :attr:`packed` through its own lanes and skips it (~0.4 s per worker).
    """

    def __init__(self, spec: ControllerSpec, rate: float = 1000.0, valve_limit: float = 10.0, *,
                 prewarp: float | None = None, anti_windup: str = 'auto',
                 stiff_factor: float | None = 1.0, load_kernel: bool = True) -> None:
        if not (rate > 0 and math.isfinite(rate)):
            raise DiscretisationError(f'rate: expected a finite rate > 0 Hz, got {rate!r}')
        if not (valve_limit > 0 and math.isfinite(valve_limit)):
            raise DiscretisationError(f'valve_limit: expected a finite limit > 0 V, got {valve_limit!r}')
        if anti_windup not in ('auto', 'clamp', 'none'):
            raise DiscretisationError(f"anti_windup: {anti_windup!r} is not one of ('auto', 'clamp', 'none')")
        if anti_windup == 'auto':
            slow = any(abs(p) <= AUTO_CLAMP_POLE for p in spec.K.poles())
            anti_windup = 'clamp' if slow else 'none'
        self.spec = spec
        self.rate = float(rate)
        self.dt = 1.0 / self.rate
        self.valve_limit = float(valve_limit)
        self.anti_windup = anti_windup
        self.k = tustin(spec.K, self.dt, prewarp=prewarp, stiff_factor=stiff_factor)
        self.f = tustin(spec.F, self.dt, prewarp=prewarp, stiff_factor=stiff_factor)
        self.h = None if spec.H is None else tustin(spec.H, self.dt, prewarp=prewarp, stiff_factor=stiff_factor)
        self.sensor_gain = spec.sensor_gain
        hpart = () if self.h is None else (self.h.a, self.h.b, self.h.c, self.h.d)
        self.rest_band = spec.rest_band_m
        self.packed = pack_law(self.f.a, self.f.b, self.f.c, self.f.d, self.k.a, self.k.b, self.k.c, self.k.d,
                               float(self.sensor_gain), self.anti_windup == 'clamp', *hpart,
                               rest=float(self.sensor_gain) * self.rest_band)
        self._work = np.empty(work_size(self.f.order, self.k.order, self.h_order, 1))      # law_step's scratch
        self.saturated = False
        self.last_unsaturated = 0.0
        self.reset()
        if not load_kernel:
            return
        # one period on copies loads the compiled kernel now, not in the first control period
        # (numba's cache load took a real-time controller's first callback past its feedback timeout)
        law_step(self._xf.copy(), self._xk.copy(), self._xh.copy(), self.packed, 0.0, 0.0, 0.0, self.valve_limit,
                 self._work)

    @property
    def uses_pressure(self) -> bool:
        """Whether :meth:`step` reads the measured load pressure."""
        return self.h is not None

    @property
    def h_order(self) -> int:
        """Order of the discrete pressure feedback (0 without one)."""
        return 0 if self.h is None else self.h.order

    def reset(self, position: float = 0.0) -> None:
        """Bumpless (re)start at the measured ``position`` (m): F at rest for ``position``, K at
        rest, H at rest for a load pressure of 0 (:meth:`rest_pressure` puts it at rest elsewhere).

        The prefilter's output then starts at :math:`K_P y` and the error at zero, so K's first
        output is 0 V (the valve-neutral output a stale-feedback stop gave) whatever the setpoint;
        F then carries its output from the position to the setpoint along its own response
        instead of K seeing the whole step at once. With a strictly proper F the first command is
        exactly 0 V; a biproper F passes :math:`D_F D_K K_P (r - y)` at once.
        """
        self._xf = self.f.steady_state(self.sensor_gain * position)
        self._xk = np.zeros(self.k.order)
        self._xh = np.zeros(self.h_order)
        self.saturated = False
        self.last_unsaturated = 0.0

    def rest_pressure(self, pressure: float) -> None:
        """Put the pressure feedback at rest for the load ``pressure`` (Pa), the rest unchanged
        (the bumpless start of a law whose first pressure reading comes with its first step). H
        at rest outputs :math:`H(1) p` (its DC gain times ``pressure``), 0 V for a high-pass H."""
        if self.h is not None:
            self._xh = self.h.steady_state(float(pressure))

    def rest_pressure_batch(self, state: BatchState, pressure: np.ndarray) -> None:
        """:meth:`rest_pressure` for every copy of ``state``, copy ``i`` at ``pressure[i]`` (Pa)."""
        if self.h is not None:
            state.xh[:] = np.stack([self.h.steady_state(float(p)) for p in np.asarray(pressure, float)], axis=1)

    def step(self, setpoint: float, position: float, pressure: float = 0.0) -> float:
        """One control period: setpoint and measured position in metres (and the measured load
        pressure in Pa, read only with H) -> valve command in volts (:func:`~.law_kernel.law_step`)."""
        u, u_unsat = law_step(self._xf, self._xk, self._xh, self.packed, float(setpoint), float(position),
                              float(pressure), self.valve_limit, self._work)
        self.saturated = u != u_unsat
        self.last_unsaturated = u_unsat
        return u

    def batch(self, n: int) -> BatchState:
        """State of ``n`` independent copies of this law, at rest (for :meth:`step_batch`)."""
        return BatchState(np.zeros((self.f.order, n)), np.zeros((self.k.order, n)), np.zeros((self.h_order, n)))

    def step_batch(self, state: BatchState, setpoint: np.ndarray, position: np.ndarray,
                   pressure: np.ndarray | float = 0.0) -> np.ndarray:
        """:meth:`step` for ``n`` loops at once (one column of ``state`` each), the same law kernel
        over lanes, so copy ``i`` follows the scalar law fed with copy ``i``'s signals bit for bit."""
        n = state.xf.shape[1]
        u = np.empty(n)

        def lanes(v: np.ndarray | float) -> np.ndarray:
            return np.ascontiguousarray(np.broadcast_to(np.asarray(v, float), (n,)))
        law_step_batch(state.xf, state.xk, state.xh, self.packed, lanes(setpoint), lanes(position), lanes(pressure),
                       self.valve_limit, u)
        return u


@dataclass
class BatchState:
    """States of many copies of one :class:`TwoDofLaw` in lane layout: prefilter ``xf`` (n_F, N),
    K ``xk`` (n_K, N), pressure feedback ``xh`` (n_H, N)."""

    xf: np.ndarray
    xk: np.ndarray
    xh: np.ndarray
