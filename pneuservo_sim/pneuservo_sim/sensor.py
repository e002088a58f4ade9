"""The sensors: the position potentiometer (``y_m = K_P * y`` plus optional seeded noise and
quantisation) and the two chamber pressure transducers (lag, gain, offset, noise, quantisation)."""
from __future__ import annotations

import math
from collections.abc import Sequence

import numba
import numpy as np

from .params import PlantParams

__all__ = ['Potentiometer', 'measure_volts', 'measure_inline', 'PressureSensors', 'BatchPressureSensors',
           'transducer_step', 'transducer_inline', 'lag_factor', 'pressure_seed']


def _measure(position: float, gain: float, noise_std: float, quantisation: float, z: float) -> float:
    """The reading for ``position`` (m) with the standard normal draw ``z`` (used only when
    ``noise_std > 0``): the one formula of :class:`Potentiometer` and the Monte Carlo kernel."""
    v = gain * position
    v = v + noise_std * z if noise_std > 0.0 else v
    return quantisation * np.rint(v / quantisation) if quantisation > 0.0 else v


# one formula, compiled twice: callable from Python (cached), and inlined into the lane kernels
measure_volts = numba.njit(cache=True, nogil=True, error_model='numpy')(_measure)
measure_inline = numba.njit(inline='always', error_model='numpy')(_measure)


class Potentiometer:
    """Measured piston position in volts.

    .. math:: y_m = q \\,\\mathrm{round}\\big((K_P y + \\sigma \\xi)/q\\big), \\quad \\xi \\sim N(0, 1)

    with quantisation step ``q`` (none when 0) and a seeded generator, so runs repeat exactly.
    """

    def __init__(self, gain: float, noise_std: float = 0.0, quantisation: float = 0.0, seed: int = 0) -> None:
        self.gain = float(gain)
        self.noise_std = float(noise_std)
        self.quantisation = float(quantisation)
        self._rng = np.random.default_rng(seed)

    @classmethod
    def from_params(cls, params: PlantParams) -> Potentiometer:
        return cls(params.sensor_gain, params.sensor_noise_std, params.sensor_quantisation, params.sensor_seed)

    def measure(self, position: float) -> float:
        """Voltage for ``position`` (m)."""
        z = float(self._rng.standard_normal()) if self.noise_std > 0.0 else 0.0
        return measure_volts(float(position), self.gain, self.noise_std, self.quantisation, z)

    def measure_position(self, position: float) -> float:
        """The measured position in metres: :meth:`measure` divided by ``K_P`` (noise and counts kept)."""
        return self.measure(position) / self.gain


def _transducer(q: float, p: float, first: bool, alpha: float, gain: float, offset: float, noise_std: float,
                quantisation: float, full_scale: float, z: float) -> tuple[float, float]:
    """One period of a transducer (:class:`PressureSensors`' formula): its lag state ``q`` moved
    towards the pressure ``p`` (Pa; at rest there on the ``first`` period), and its reading (Pa)
    with the standard normal draw ``z``. Returns ``(q, reading)``: the one definition of
    :class:`PressureSensors` and the Monte Carlo kernel."""
    q = p if first else q + alpha * (p - q)
    v = gain * q + offset
    v = v + noise_std * z if noise_std > 0.0 else v
    v = quantisation * np.rint(v / quantisation) if quantisation > 0.0 else v
    return q, min(max(v, 0.0), full_scale)


# one formula, compiled twice, as the potentiometer's
transducer_step = numba.njit(cache=True, nogil=True, error_model='numpy')(_transducer)
transducer_inline = numba.njit(inline='always', error_model='numpy')(_transducer)


def lag_factor(bandwidth_hz: float, rate_hz: float) -> float:
    r"""The transducer's first-order lag sampled at ``rate_hz``: :math:`q_k = q_{k-1} + \alpha(p_k - q_{k-1})`
    with :math:`\alpha = 1 - e^{-2\pi f_c T}` (the lag's exact response to a pressure held over each
    period); ``bandwidth_hz`` 0 means no lag (:math:`\alpha = 1`)."""
    return 1.0 if bandwidth_hz <= 0.0 else 1.0 - math.exp(-2.0 * math.pi * bandwidth_hz / rate_hz)


def pressure_seed(seed: int) -> tuple[int, int]:
    """The seed of the pressure transducers' noise: a stream apart from the potentiometer's."""
    return (int(seed), 1)


class PressureSensors:
    r"""The two chamber transducers (0 to ``pressure_full_scale`` Pa absolute), read once per period.

    .. math:: q_k = q_{k-1} + \alpha (P_k - q_{k-1}), \quad
              p_{m,k} = \mathrm{clip}_{[0, P_{FS}]}\big(\delta\,\mathrm{round}((g q_k + o + \sigma\xi_k)/\delta)\big)

    per chamber (``pressure_gain_a``, ``pressure_offset_a``, ...; lag :func:`lag_factor`, step
    ``pressure_quantisation`` :math:`\delta`, noise ``pressure_noise_std`` :math:`\sigma`, seeded by
    :func:`pressure_seed`: chamber a's draw, then b's, each period). The lag starts at rest.
    """

    def __init__(self, params: PlantParams, rate: float) -> None:
        self.rate = float(rate)
        self.set_params(params)
        self._rng = np.random.default_rng(pressure_seed(params.sensor_seed))
        self._q = (0.0, 0.0)
        self._first = True

    def set_params(self, params: PlantParams) -> None:
        """New transducer parameters from the next reading on (lag state and noise stream kept)."""
        self.params = params
        self.alpha = lag_factor(params.pressure_bandwidth, self.rate)

    def measure(self, pa: float, pb: float) -> tuple[float, float]:
        """The readings (Pa) of this period's chamber pressures ``pa``, ``pb`` (Pa)."""
        p = self.params
        za, zb = (float(v) for v in self._rng.standard_normal(2)) if p.pressure_noise_std > 0.0 else (0.0, 0.0)
        fs, sd, dq, first = p.pressure_full_scale, p.pressure_noise_std, p.pressure_quantisation, self._first
        qa, ma = transducer_step(self._q[0], pa, first, self.alpha, p.pressure_gain_a, p.pressure_offset_a, sd, dq, fs,
                                 za)
        qb, mb = transducer_step(self._q[1], pb, first, self.alpha, p.pressure_gain_b, p.pressure_offset_b, sd, dq, fs,
                                 zb)
        self._q, self._first = (qa, qb), False
        return ma, mb


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _transducer_lanes(q: np.ndarray, p: np.ndarray, first: bool, c: np.ndarray, out: np.ndarray) -> None:
    """One period of ``n`` noise-free transducers: lane ``i`` is :func:`transducer_step` with row
    ``i`` of ``c`` = (gain, offset, quantisation, full scale, lag factor)."""
    for i in range(p.size):
        q[i], out[i] = transducer_inline(q[i], p[i], first, c[i, 4], c[i, 0], c[i, 1], 0.0, c[i, 2], c[i, 3], 0.0)


class BatchPressureSensors:
    """The two transducers of many plants, read together without their noise (the nonlinear judge
    reads its sensors noise-free, as :mod:`pneuservo_design.verify.nonlinear` reads the position):
    plant ``i``'s readings are :class:`PressureSensors` of ``params[i]`` with
    ``pressure_noise_std = 0``, lane by lane the one formula (:func:`transducer_step`)."""

    def __init__(self, params: Sequence[PlantParams], rate: float) -> None:
        def rows(chamber: str) -> np.ndarray:
            return np.array([[getattr(p, f'pressure_gain_{chamber}'), getattr(p, f'pressure_offset_{chamber}'),
                              p.pressure_quantisation, p.pressure_full_scale,
                              lag_factor(p.pressure_bandwidth, float(rate))] for p in params])
        self._c = (rows('a'), rows('b'))
        self._q = (np.zeros(len(params)), np.zeros(len(params)))
        self._first = True

    def measure(self, pa: np.ndarray, pb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The readings (Pa) of this period's chamber pressures ``pa``, ``pb`` (Pa, one per plant)."""
        out = (np.empty(len(self._q[0])), np.empty(len(self._q[0])))
        for q, p, c, o in zip(self._q, (pa, pb), self._c, out):
            _transducer_lanes(q, np.ascontiguousarray(p, dtype=float), self._first, c, o)
        self._first = False
        return out
