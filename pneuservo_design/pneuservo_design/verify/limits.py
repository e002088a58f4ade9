r"""What the robust-stability certificate leaves for the load channel: a lower estimate of the
load-step recovery time that no certified LTI controller can beat.

With the valve closed the piston of plant :math:`i` rides an air spring,
:math:`G_{d,i} = (1/M_i)/(s^2 + a_{1,i}s + a_{0,i})`: a load step :math:`F` excites its resonance
:math:`\omega_i = \sqrt{a_{0,i}}` with amplitude :math:`A_i = F/(M_i a_{0,i})` (the static
deflection of the spring), which rings out at the natural rate :math:`\sigma_i = a_{1,i}/2 = f/(2M)`
(0.25 s\ :sup:`-1` for 100 kg at 50 N s/m).

Feedback moves that pole. With :math:`D_i(s) = s(s^2 + a_{1,i}s + a_{0,i})` and
:math:`c_i = K_P b_{0,i}` the loop's characteristic polynomial is :math:`D_i d_K + c_i n_K`; to first
order in :math:`K` the resonant pole moves by

.. math:: \delta_i = -\,c_i K(j\omega_i) / D_i'(j\omega_i),

so the decay rate can grow by at most :math:`c_i |K(j\omega_i)| / |D_i'(j\omega_i)|`.

Robust stability as certified here, :math:`\|W_m T_0\|_\infty < 1` with
:math:`|W_m| \ge \ell_m = \max_j |G_j/G_0 - 1|`, caps :math:`|K|` wherever :math:`\ell_m > 1`:
:math:`|T_0| \le 1/\ell_m` and :math:`|T_0| = |L_0|/|1 + L_0| \ge |L_0|/(1 + |L_0|)` give
:math:`|L_0(j\omega)| \le 1/(\ell_m(\omega) - 1)`, i.e.
:math:`|K(j\omega)| \le \bar k(\omega) = 1/((\ell_m(\omega) - 1)|G_0(j\omega)|)`.
The position then swings by at least :math:`A_i e^{-(\sigma_i + \bar\delta_i)t}` about its slow mean,
so it cannot stay inside a band :math:`b` before

.. math:: t_i \ge \ln(A_i/b)\,/\,(\sigma_i + c_i \bar k(\omega_i)/|D_i'(j\omega_i)|).

Inside the set the cap is tight where it matters: at its own resonance plant :math:`i` dominates
the envelope, :math:`\ell_m \approx |G_i/G_0|`, so :math:`|K G_i(j\omega_i)| \lesssim 1` and, with
:math:`|G_i(j\omega_i)| = c_i/(a_{1,i}a_{0,i})` and :math:`|D_i'| \approx 2a_{0,i}`, the extra decay is at
most :math:`\approx a_{1,i}/2 = \sigma_i`: a certified controller can at most double the damping of a
resonance of the set, and :math:`t_i \gtrsim M\ln(A_i/b)/f` (4.5 s for 100 kg at 50 N s/m).

This is an estimate, first order in the controller's effect on the resonance (on the wide set
:math:`|\delta_i| \lesssim 0.3` s\ :sup:`-1` against :math:`\omega_i \ge 23` rad/s); it holds for
every W_m that bounds the set, since it uses the envelope itself. :func:`recovery_bound_any_nominal`
repeats it with every plant of the grid taken as the nominal :math:`G_0`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..freq import PlantSet

__all__ = ['RecoveryBound', 'recovery_bound', 'recovery_bound_any_nominal']


@dataclass(frozen=True)
class RecoveryBound:
    """Per plant of a set (row 0 the nominal): the figures of the module's estimate."""

    resonance_rad_s: np.ndarray     # omega_i
    natural_rate: np.ndarray        # sigma_i (1/s)
    max_extra_rate: np.ndarray      # c_i kbar(omega_i)/|D_i'(j omega_i)| (1/s), inf where no cap
    amplitude_m: np.ndarray         # A_i
    recovery_s: np.ndarray          # lower estimate of the time back inside the band (s)

    @property
    def worst_s(self) -> float:
        return float(self.recovery_s.max())


def _bound(plants: PlantSet, nominal: int, force: float, band: float) -> RecoveryBound:
    w = np.sqrt(plants.a0)
    s = 1j * w
    g = plants.response(w)                          # (plant j, at resonance of plant i)
    g0 = g[nominal]
    env = np.abs(g / g0[None, :] - 1.0).max(axis=0)
    kbar = np.where(env > 1.0, 1.0 / np.maximum(env - 1.0, 1e-300) / np.abs(g0), np.inf)
    c = plants.sensor_gain * plants.b0
    d_prime = np.abs(3.0 * s * s + 2.0 * plants.a1 * s + plants.a0)
    extra = c * kbar / d_prime
    sigma = plants.a1 / 2.0
    amp = force / (np.array([p.load_mass for p in plants.params]) * plants.a0)
    with np.errstate(divide='ignore'):
        rec = np.where(amp > band, np.log(amp / band) / (sigma + extra), 0.0)
    return RecoveryBound(w, sigma, extra, amp, rec)


def recovery_bound(plants: PlantSet, force: float, band: float) -> RecoveryBound:
    r"""The module's lower estimate of the recovery time after a load step of ``force`` N into a
    band of ``band`` m, per plant, for any LTI controller with :math:`\|W_m T_0\|_\infty \le 1`
    about the set's nominal (row 0)."""
    return _bound(plants, 0, force, band)


def recovery_bound_any_nominal(plants: PlantSet, force: float, band: float) -> tuple[float, int]:
    """The least worst-case estimate over every choice of the nominal among the set's plants:
    ``(seconds, index of that nominal)``. Below the goal, some nominal would leave room."""
    worst = [(_bound(plants, i, force, band).worst_s, i) for i in range(len(plants))]
    return min(worst)
